"""Features from shapely geometries (GeoJSON and GeoPackage both end up here)."""

from __future__ import annotations

import collections

import numpy as np
import shapely

from vcm_gis.rings import clean_ring, signed_area


def polygons_of(geom, counts: collections.Counter, winding_rule: bool) -> list[list[np.ndarray]]:
    """Rings of a (Multi)Polygon, cleaned, wound CCW outside and CW inside.

    The geometry's own exterior/interior split is trusted. ``winding_rule``: the
    format prescribes exteriors counter-clockwise (GeoJSON, RFC 7946), so a ring
    wound the other way is counted as repaired.
    """
    if geom is None or geom.is_empty:
        counts["skipped.empty_geometry"] += 1
        return []
    if isinstance(geom, shapely.MultiPolygon):
        out = []
        for part in geom.geoms:
            out.extend(polygons_of(part, counts, winding_rule))
        return out
    if not isinstance(geom, shapely.Polygon):
        counts[f"skipped.not_a_polygon.{geom.geom_type}"] += 1
        return []
    shell = clean_ring(np.asarray(geom.exterior.coords)[:, :2], counts)
    if shell is None:
        return []
    rings = [shell if signed_area(shell) > 0 else shell[::-1]]
    wrong = signed_area(shell) < 0
    for interior in geom.interiors:
        hole = clean_ring(np.asarray(interior.coords)[:, :2], counts)
        if hole is None:
            continue
        wrong |= signed_area(hole) > 0
        rings.append(hole if signed_area(hole) < 0 else hole[::-1])
    if wrong and winding_rule:
        counts["repaired.winding"] += 1
    return [rings]
