"""Offline postcode look-up: OS Code-Point Open, and a source's own addr:postcode tags."""

from __future__ import annotations

import csv
import difflib
import io
import re
import zipfile
from functools import lru_cache
from pathlib import Path

import numpy as np
from pyproj import CRS, Transformer

from vcm_core.errors import InputError, LocationError
from vcm_core.geo import GeoPoint

_GB = re.compile(r"^([A-Z]{1,2}[0-9][A-Z0-9]?)([0-9][A-Z]{2})$")


def compact(postcode: str) -> str:
    """Upper case with all white space removed: the key postcodes are compared by."""
    return "".join(str(postcode).split()).upper()


def normalise_gb(postcode: str) -> str:
    """``"ec1a1bb"`` -> ``"EC1A 1BB"`` (outward code, one space, inward code)."""
    key = compact(postcode)
    m = _GB.match(key)
    return f"{m.group(1)} {m.group(2)}" if m else key


def _nearest(key: str, known: list[str], n: int = 5) -> list[str]:
    return difflib.get_close_matches(key, known, n=n, cutoff=0.6)


@lru_cache(maxsize=8)
def _codepoint_area(zip_path: str, area: str) -> dict[str, tuple[float, float]]:
    with zipfile.ZipFile(zip_path) as zf:
        name = f"Data/CSV/{area.lower()}.csv"
        if name not in zf.namelist():
            return {}
        with zf.open(name) as raw:
            rows = csv.reader(io.TextIOWrapper(raw, encoding="utf-8"))
            return {compact(r[0]): (float(r[2]), float(r[3])) for r in rows if len(r) >= 4 and r[2]}


@lru_cache(maxsize=4)
def _codepoint_areas(zip_path: str) -> list[str]:
    with zipfile.ZipFile(zip_path) as zf:
        return sorted(n[len("Data/CSV/"):-4].upper() for n in zf.namelist()
                      if n.startswith("Data/CSV/") and n.endswith(".csv"))


def lookup_codepoint(zip_path: Path, postcode: str) -> GeoPoint:
    """A GB postcode's position from an OS Code-Point Open zip (EPSG:27700 to WGS 84)."""
    if not zip_path.exists():
        raise InputError(f"{zip_path}: gazetteer not found")
    try:
        areas = _codepoint_areas(str(zip_path))
    except zipfile.BadZipFile as exc:
        raise InputError(f"{zip_path}: not a readable zip: {exc}") from None
    if not areas:
        raise InputError(f"{zip_path}: no Data/CSV/*.csv tables; is this OS Code-Point Open?")
    key = compact(postcode)
    m = re.match(r"^[A-Z]{1,2}", key)
    area = m.group(0) if m else ""
    if area not in areas and area[:1] in areas:
        area = area[:1]
    table = _codepoint_area(str(zip_path), area) if area in areas else {}
    if key not in table:
        near = [normalise_gb(k) for k in _nearest(key, list(table))]
        hint = f"; nearest valid: {', '.join(near)}" if near else (
            f"; {area or key[:2]!r} is not a postcode area in this table" if not table else "")
        raise LocationError(f"unknown postcode {normalise_gb(postcode)!r} in {zip_path.name}{hint}")
    easting, northing = table[key]
    t = Transformer.from_crs(CRS.from_epsg(27700), CRS.from_epsg(4326), always_xy=True)
    lon, lat = t.transform(easting, northing)
    return GeoPoint(lat=float(lat), lon=float(lon), label=normalise_gb(postcode))


def lookup_in_source(path: Path, postcode: str) -> GeoPoint:
    """The centre of the features whose ``addr:postcode`` (or ``postcode``) matches."""
    from vcm_gis.readers import read_source, source_kind

    key = compact(postcode)
    if source_kind(path) == "osm":
        points, known = _osm_postcodes(path)
    else:
        layer = read_source(path)
        points, known = {}, set()
        for f in layer.features:
            value = f.attributes.get("addr:postcode") or f.attributes.get("postcode")
            if value:
                k = compact(value)
                known.add(k)
                ring = f.polygons[0][0]
                points.setdefault(k, []).append(ring.mean(axis=0))
        if points and not layer.crs.is_geographic:
            t = Transformer.from_crs(layer.crs, CRS.from_epsg(4326), always_xy=True)
            points = {k: [np.array(t.transform(*p)) for p in v] for k, v in points.items()}
    if key not in points:
        near = _nearest(key, sorted(known))
        hint = f"; nearest valid: {', '.join(near)}" if near else (
            "; the source has no addr:postcode tags" if not known else "")
        raise LocationError(f"unknown postcode {postcode!r} in {path.name}{hint}")
    lon, lat = np.mean(np.array(points[key]), axis=0)
    return GeoPoint(lat=float(lat), lon=float(lon), label=postcode)


@lru_cache(maxsize=4)
def _osm_postcodes(path: Path) -> tuple[dict[str, list[np.ndarray]], set[str]]:
    import osmium

    points: dict[str, list[np.ndarray]] = {}
    try:
        fp = (osmium.FileProcessor(str(path)).with_locations()
              .with_filter(osmium.filter.KeyFilter("addr:postcode")))
        for obj in fp:
            value = obj.tags.get("addr:postcode")
            if not value:
                continue
            if isinstance(obj, osmium.osm.Node):
                xy = [(obj.location.lon, obj.location.lat)] if obj.location.valid() else []
            elif isinstance(obj, osmium.osm.Way):
                xy = [(n.lon, n.lat) for n in obj.nodes if n.location.valid()]
            else:
                continue  # relations: their member ways carry the geometry
            if xy:
                points.setdefault(compact(value), []).append(np.mean(np.array(xy), axis=0))
    except RuntimeError as exc:
        raise InputError(f"{path}: cannot read OSM data: {exc}") from None
    return points, set(points)
