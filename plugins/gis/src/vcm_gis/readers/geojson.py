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


def _close_rings(geometry: dict, counts: collections.Counter) -> dict:
    """Close open rings ourselves (shapely would do it silently), counting each."""
    kind = geometry.get("type")
    if kind not in ("Polygon", "MultiPolygon"):
        return geometry
    polygons = geometry.get("coordinates") or []
    polygons = [polygons] if kind == "Polygon" else polygons
    fixed = []
    for rings in polygons:
        out = []
        for ring in rings:
            ring = list(ring)
            if len(ring) >= 3 and list(ring[0]) != list(ring[-1]):
                counts["repaired.unclosed_ring"] += 1
                ring.append(ring[0])
            out.append(ring)
        fixed.append(out)
    return {"type": kind, "coordinates": fixed[0] if kind == "Polygon" else fixed}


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
            raw = item.get("geometry")
            geom = shapely.geometry.shape(_close_rings(raw, counts)) if raw else None
        except (KeyError, TypeError, ValueError, AttributeError, shapely.errors.GEOSException) as exc:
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
    if not legacy and features:
        _check_degrees(path, features)
    return Layer(path, "geojson", crs, features, counts)


def _check_degrees(path: Path, features: list[Feature]) -> None:
    """RFC 7946 coordinates are longitude and latitude: metres from a projected CRS written
    without a ``crs`` member would otherwise fail deep inside the run."""
    for f in features:
        for polygon in f.polygons:
            ring = polygon[0]
            if (abs(ring[:, 0]) > 180.0).any() or (abs(ring[:, 1]) > 90.0).any():
                raise InputError(f"{path}: feature {f.id} has coordinates beyond longitude and latitude "
                                 f"({ring[0, 0]:.1f}, {ring[0, 1]:.1f}); RFC 7946 GeoJSON is in WGS 84 degrees. "
                                 "Projected coordinates need a crs member, e.g. "
                                 '"crs": {"type": "name", "properties": {"name": "EPSG:32635"}}')
