"""GeoJSON (RFC 7946, WGS 84), with the legacy ``crs`` member honoured when present."""

from __future__ import annotations

import collections
import json
from pathlib import Path

import shapely
from pyproj import CRS
from pyproj.exceptions import CRSError
from vcm_core.errors import InputError

from vcm_gis.features import Feature, Layer
from vcm_gis.readers.shapes import polygons_of


def read_geojson(path: Path, *, id_field: str | None = None) -> Layer:
    counts: collections.Counter = collections.Counter()
    try:
        doc = json.loads(path.read_bytes())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(doc, dict) or doc.get("type") not in ("FeatureCollection", "Feature"):
        raise InputError(f"{path}: not a GeoJSON FeatureCollection or Feature")
    crs = CRS.from_epsg(4326)
    legacy = (doc.get("crs") or {}).get("properties", {}).get("name") if isinstance(doc.get("crs"), dict) else None
    if legacy:
        try:
            crs = CRS.from_user_input(legacy)
        except CRSError as exc:
            raise InputError(f"{path}: unknown crs {legacy!r}: {exc}") from None
    items = doc["features"] if doc["type"] == "FeatureCollection" else [doc]
    features = []
    for i, item in enumerate(items):
        props = dict(item.get("properties") or {})
        try:
            geom = shapely.geometry.shape(item["geometry"]) if item.get("geometry") else None
        except (KeyError, TypeError, ValueError, shapely.errors.GEOSException) as exc:
            raise InputError(f"{path}: features[{i}] has a malformed geometry: {exc}") from None
        polygons = polygons_of(geom, counts, winding_rule=True)
        if not polygons:
            continue
        if id_field:
            fid = str(props.get(id_field, i))
        else:
            fid = str(item.get("id", i))
        role = "part" if str(props.get("building:part", "no")) != "no" and "building:part" in props else "building"
        features.append(Feature(fid, polygons, props, role))
    return Layer(path, "geojson", crs, features, counts)
