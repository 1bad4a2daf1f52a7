"""OpenStreetMap buildings (.osm.pbf, .osm XML) through pyosmium's area assembler.

Buildings are closed ways and multipolygon relations tagged ``building`` or
``building:part``; osmium assembles both into areas with their holes.
"""

from __future__ import annotations

import collections
from pathlib import Path

import numpy as np
import osmium
from pyproj import CRS

from vcm_core.errors import InputError
from vcm_gis.features import Feature, Layer
from vcm_gis.rings import clean_ring, signed_area

ATTRIBUTION = "© OpenStreetMap contributors, ODbL 1.0"


def osm_record(from_way: bool, osm_id: int) -> int:
    """A building's record number from its OSM id, the same in every file that holds it
    (an extract of a tile included): ways even, relations odd."""
    return 2 * osm_id + (0 if from_way else 1)


def _is_building(tags) -> str | None:
    part = tags.get("building:part")
    if part is not None and part != "no":
        return "part"
    building = tags.get("building")
    if building is not None and building != "no":
        return "building"
    return None


def _ring(nodes, counts) -> np.ndarray | None:
    pts = [(n.lon, n.lat) for n in nodes if n.location.valid()]
    if len(pts) != len(nodes):
        counts["skipped.missing_node_locations"] += 1
        return None
    return clean_ring(np.array(pts, dtype=np.float64), counts)


def read_osm(path: Path) -> Layer:
    counts: collections.Counter = collections.Counter()
    features: list[Feature] = []
    wanted = osmium.filter.KeyFilter("building", "building:part")
    relation_buildings = 0
    try:
        fp = osmium.FileProcessor(str(path)).with_areas(wanted).with_filter(wanted)
        for obj in fp:
            if isinstance(obj, osmium.osm.Way):
                if _is_building(obj.tags) and not obj.is_closed():
                    counts["skipped.unclosed_way"] += 1
                continue
            if isinstance(obj, osmium.osm.Relation):
                if _is_building(obj.tags) and obj.tags.get("type") == "multipolygon":
                    relation_buildings += 1
                continue
            if not isinstance(obj, osmium.osm.Area):
                continue
            role = _is_building(obj.tags)
            if role is None:
                continue
            polygons = []
            for outer in obj.outer_rings():
                shell = _ring(outer, counts)
                if shell is None:
                    continue
                rings = [shell if signed_area(shell) > 0 else shell[::-1]]
                for inner in obj.inner_rings(outer):
                    hole = _ring(inner, counts)
                    if hole is not None:
                        rings.append(hole if signed_area(hole) < 0 else hole[::-1])
                polygons.append(rings)
            if not polygons:
                continue
            if not obj.from_way():
                relation_buildings -= 1
            fid = f"{'w' if obj.from_way() else 'r'}{obj.orig_id()}"
            record = osm_record(obj.from_way(), obj.orig_id())
            features.append(Feature(fid, polygons, dict(obj.tags), role, record=record))
    except RuntimeError as exc:
        raise InputError(f"{path}: cannot read OSM data (truncated or corrupt?): {exc}") from None
    if relation_buildings > 0:
        counts["skipped.broken_multipolygon"] += relation_buildings
    features.sort(key=lambda f: (f.id[0], int(f.id[1:])))
    return Layer(path, "osm", CRS.from_epsg(4326), features, counts, attribution=ATTRIBUTION)
