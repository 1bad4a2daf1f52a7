"""Global selection among overlapping hypotheses, and joining them into composite roofs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
import shapely.affinity

from vcm_aerial.kernel import JOIN_GAP_M, PARALLEL_DEG, SELECTION_INSIDE, SELECTION_INSIDE_ACROSS, SELECTION_IOU

#: Hypotheses scoring below this are not considered at all.
MIN_SCORE = 0.2
#: A kept hypothesis is a roof's wall when this share of it lies in the roof's wall zone.
WALL_SHARE = 0.7


@dataclass
class Roof:
    """A selected roof in pixel coordinates: one or more parallelograms joined."""

    outline: shapely.Polygon
    parts: list[int]  # the hypotheses it is made of
    score: float
    brightness: float  # mean grey inside, over its parts


def orientation_deg(corners: np.ndarray) -> np.ndarray:
    """Each parallelogram's first side as an angle modulo 90 (a right angle's two sides agree)."""
    d = corners[:, 1] - corners[:, 0]
    return np.degrees(np.arctan2(d[:, 1], d[:, 0])) % 90.0


def select(corners: np.ndarray, scores: np.ndarray, min_score: float = MIN_SCORE) -> list[int]:
    """Greedy selection by score: a hypothesis is kept unless a kept one overlaps it by
    more than SELECTION_IOU, or holds SELECTION_INSIDE of its area, or
    SELECTION_INSIDE_ACROSS of it at another orientation (aligned overlaps may be the
    wings of one composite roof; crossed ones are rival readings of the same edges)."""
    candidates = np.nonzero(scores >= min_score)[0]
    if len(candidates) == 0:
        return []
    order = candidates[np.argsort(-scores[candidates], kind="stable")]
    polygons = shapely.polygons(corners[order])
    areas = shapely.area(polygons)
    angles = orientation_deg(corners[order])
    tree = shapely.STRtree(polygons)
    kept = np.zeros(len(order), dtype=bool)
    blocked = np.zeros(len(order), dtype=bool)
    for i in range(len(order)):
        if blocked[i]:
            continue
        kept[i] = True
        near = tree.query(polygons[i], predicate="intersects")
        near = near[near > i]
        if len(near) == 0:
            continue
        overlap = shapely.area(shapely.intersection(polygons[i], polygons[near]))
        iou = overlap / (areas[i] + areas[near] - overlap)
        inside = overlap / areas[near]
        turn = np.abs(angles[near] - angles[i]) % 90.0
        across = np.minimum(turn, 90.0 - turn) > PARALLEL_DEG
        blocked[near[(iou > SELECTION_IOU) | (inside > SELECTION_INSIDE)
                     | (across & (inside > SELECTION_INSIDE_ACROSS))]] = True
    return [int(k) for k in order[kept]]


#: Parts of one composite roof differ in mean grey by at most this (0-1 scale).
JOIN_GREY = 0.08


def join(corners: np.ndarray, chosen: list[int], scores: np.ndarray, brightness: np.ndarray,
         gap_px: float) -> list[Roof]:
    """Kept parallelograms that overlap or touch within ``gap_px``, share an orientation and
    look alike (mean grey within JOIN_GREY) become one composite roof (an L, a T, a wing):
    their union."""
    if not chosen:
        return []
    polygons = shapely.polygons(corners[chosen])
    angles = orientation_deg(corners[chosen])
    parent = list(range(len(chosen)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    tree = shapely.STRtree(polygons)
    left, right = tree.query(shapely.buffer(polygons, gap_px / 2), predicate="intersects")
    for a, b in zip(left, right):
        if a >= b:
            continue
        diff = abs(angles[a] - angles[b]) % 90.0
        alike = abs(float(brightness[chosen[a]] - brightness[chosen[b]])) <= JOIN_GREY
        if min(diff, 90.0 - diff) <= PARALLEL_DEG and alike:
            parent[root(int(a))] = root(int(b))
    groups: dict[int, list[int]] = {}
    for i in range(len(chosen)):
        groups.setdefault(root(i), []).append(i)
    roofs = []
    for members in sorted(groups.values(), key=lambda m: -max(scores[chosen[i]] for i in m)):
        parts = [chosen[i] for i in members]
        shape = shapely.union_all(shapely.buffer(polygons[members], gap_px / 2, join_style="mitre"))
        shape = shapely.buffer(shape, -gap_px / 2, join_style="mitre")
        if shape.geom_type == "MultiPolygon":
            shape = max(shape.geoms, key=lambda g: g.area)
        if shape.is_empty:
            continue
        outline = shapely.Polygon(shape.exterior)
        roofs.append(Roof(outline, parts, float(max(scores[p] for p in parts)),
                          float(np.mean([brightness[p] for p in parts]))))
    return roofs


def swept_hull(shape: shapely.Geometry, offset: np.ndarray) -> shapely.Geometry:
    """The convex hull of ``shape`` and its copy moved by ``offset``: where a roof's shadow
    falls, or where its walls show, along that offset."""
    return shapely.convex_hull(shapely.union(shape, shapely.affinity.translate(shape, *offset)))


def join_gap_px(gsd: float) -> float:
    return JOIN_GAP_M / gsd


def drop_walls(corners: np.ndarray, chosen: list[int], lean_px: np.ndarray, max_wall_px: float,
               share: float = WALL_SHARE) -> list[int]:
    """Off nadir, the walls facing the sensor show between a roof and its footprint: on the
    roof's sensor side, within ``max_wall_px`` (the tallest building's lean). A kept
    hypothesis smaller than a roof and lying there (``share`` of its area) is that roof's
    wall, not a roof, whichever scored better. Returns the roofs kept, best first."""
    if max_wall_px <= 0 or not chosen:
        return chosen
    polygons = shapely.polygons(corners[chosen])
    areas = shapely.area(polygons)
    tree = shapely.STRtree(polygons)
    dropped = np.zeros(len(chosen), dtype=bool)
    towards_sensor = -np.asarray(lean_px, dtype=np.float64) * max_wall_px
    for i, roof in enumerate(polygons):  # best first, as select() returns them
        if dropped[i]:
            continue
        wall_zone = shapely.difference(swept_hull(roof, towards_sensor), roof)
        for j in tree.query(wall_zone, predicate="intersects"):
            if j == i or dropped[j] or areas[j] >= areas[i]:
                continue
            if polygons[j].intersection(wall_zone).area >= share * areas[j]:
                dropped[j] = True
    return [c for c, d in zip(chosen, dropped) if not d]
