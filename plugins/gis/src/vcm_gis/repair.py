"""Footprint topology checks and safe repairs, vectorised with shapely.

Safe repairs keep the footprint a person would draw: a self-intersection that
``make_valid`` turns into one polygon (or one clearly dominant polygon), a hole
that touches the outline (shrunk by 1 cm, so walls stay manifold). Anything
ambiguous, such as a bow-tie that splits into two equal halves, is skipped. Every
case is counted by reason for the run report.
"""

from __future__ import annotations

import collections

import numpy as np
import shapely
from shapely import GeometryType

from vcm_core.geometry.extrude import Footprints

#: A repaired footprint keeps its largest piece only if that holds this share of the area.
DOMINANT_SHARE = 0.95
#: How far a hole that touches its outline is shrunk.
HOLE_SHRINK_M = 0.01
#: A hole this close to its outline counts as touching it (reprojection moves shared
#: vertices by float noise, so exact tests would miss them).
TOUCH_TOLERANCE_M = 0.001


def to_shapely(fp: Footprints) -> np.ndarray:
    """Footprints to an array of shapely Polygons (closing each ring)."""
    n_rings = len(fp.ring_offsets) - 1
    starts = fp.ring_offsets[:-1]
    closed = np.insert(fp.coords, fp.ring_offsets[1:], fp.coords[starts], axis=0)
    ring_offsets = fp.ring_offsets + np.arange(n_rings + 1)
    return shapely.from_ragged_array(GeometryType.POLYGON, closed, (ring_offsets, fp.poly_offsets))


def from_shapely(geoms: np.ndarray) -> Footprints:
    """Polygons to footprints, exteriors counter-clockwise, closing repeats dropped."""
    if len(geoms) == 0:
        return Footprints(np.zeros((0, 2)), np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64))
    geoms = shapely.orient_polygons(geoms, exterior_cw=False)
    _, coords, (ring_offsets, poly_offsets) = shapely.to_ragged_array(geoms)
    coords = np.asarray(coords[:, :2], dtype=np.float64)
    keep = np.ones(len(coords), dtype=bool)
    keep[ring_offsets[1:] - 1] = False
    n_rings = len(ring_offsets) - 1
    return Footprints(coords[keep], (ring_offsets - np.arange(n_rings + 1)).astype(np.int64),
                      np.asarray(poly_offsets, dtype=np.int64))


def _reason(text: str) -> str:
    text = text.lower()
    if "self-intersection" in text:
        return "self_intersection"
    if "hole lies outside" in text:
        return "hole_outside_shell"
    if "nested" in text:
        return "nested_holes"
    if "disconnected" in text:
        return "hole_touching_shell"
    if "too few" in text:
        return "too_few_points"
    return "invalid"


def _dominant(geom):
    """The single polygon standing for ``geom``'s polygonal parts, or None if ambiguous."""
    parts = [g for g in shapely.get_parts(geom) if isinstance(g, shapely.Polygon) and g.area > 0]
    if not parts:
        polys = [g for g in shapely.get_parts(geom) if isinstance(g, shapely.MultiPolygon)]
        parts = [p for m in polys for p in m.geoms]
    if not parts:
        return None
    parts.sort(key=lambda g: g.area, reverse=True)
    total = sum(g.area for g in parts)
    return parts[0] if parts[0].area >= DOMINANT_SHARE * total else None


def _shrink_touching_holes(poly: shapely.Polygon) -> tuple[shapely.Polygon, bool]:
    shell = shapely.LinearRing(poly.exterior.coords)
    holes, changed = [], False
    for ring in poly.interiors:
        if shapely.dwithin(shapely.LinearRing(ring.coords), shell, TOUCH_TOLERANCE_M):
            shrunk = shapely.Polygon(ring.coords).buffer(-HOLE_SHRINK_M, join_style="mitre")
            changed = True
            if isinstance(shrunk, shapely.Polygon) and not shrunk.is_empty:
                holes.append(shrunk.exterior.coords)
        else:
            holes.append(ring.coords)
    return (shapely.Polygon(poly.exterior.coords, holes) if changed else poly), changed


def repair(geoms: np.ndarray, counts: collections.Counter, min_area_m2: float = 1.0) -> np.ndarray:
    """Return repaired polygons; ``None`` marks a footprint to skip (counted)."""
    out = np.array(geoms, dtype=object)
    # Holes touching the outline first: they are often "invalid" only by float noise.
    for i in np.flatnonzero(shapely.get_num_interior_rings(geoms) > 0):
        fixed, changed = _shrink_touching_holes(out[i])
        if changed:
            counts["repaired.hole_touching_shell"] += 1
            out[i] = fixed
    valid = shapely.is_valid(out)
    for i in np.flatnonzero(~valid):
        kind = _reason(shapely.is_valid_reason(out[i]))
        fixed = _dominant(shapely.make_valid(out[i]))
        if fixed is None or not fixed.is_valid:
            counts[f"skipped.{kind}"] += 1
            out[i] = None
        else:
            counts[f"repaired.{kind}"] += 1
            out[i] = fixed
    present = np.array([g is not None for g in out], dtype=bool)
    areas = np.zeros(len(out))
    if present.any():
        areas[present] = shapely.area(np.array(list(out[present]), dtype=object))
    tiny = present & (areas < min_area_m2)
    counts["skipped.zero_area"] += int(tiny.sum())
    out[tiny] = None
    if not counts["skipped.zero_area"]:
        del counts["skipped.zero_area"]
    return out
