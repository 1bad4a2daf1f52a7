"""The straight skeleton of a simple polygon: the faces a hipped roof is made of.

Each edge of the footprint moves inward at unit speed; the polygon's vertices
slide along the angle bisectors. Two kinds of events change the wavefront: an edge
shrinks to nothing (its two vertices meet), or a reflex vertex runs into an edge
and splits the polygon in two. The traces of the vertices are the skeleton's arcs;
every original edge sweeps one face, and a point's distance from its face's edge
is the time the wavefront reached it, so a roof of pitch ``p`` has height
``t * tan(p)`` there.

Event-driven, after Felkel and Obdrzalek (1998), recomputing all candidate events
after each one: O(n^3) for n vertices, a fraction of a millisecond for a building
footprint. Plain floats and lists throughout, typed for mypyc, which compiles this
module when the plugin is installed (speed: loops, not numpy, on a footprint's few
corners; ``docs/speed.md``). Tolerances come from :mod:`vcm_building_creator.kernel`.
"""

from __future__ import annotations

import math
from typing import Any, Final

import numpy as np
from librt.vecs import append, vec
from mypy_extensions import i64

from vcm_building_creator import kernel
from vcm_building_creator.kernel import (
    COLLAPSED_M,
    NEGLIGIBLE,
    PARALLEL_SINE,
    SAME_PLACE_DIGITS,
    SAME_PLACE_M,
    SKELETON_SNAP_M,
    TIE_M,
    collinear,
    longer_than,
    repeats_first,
    shorter_than,
)
from vcm_building_creator.speed import has, identity, order_by, root, zeros

Point = tuple[float, float]
Ring = list[Point]


class SkeletonError(ValueError):
    """The polygon is not simple enough (or too degenerate) for a straight skeleton."""


class _Vertex:
    """A wavefront vertex: where it set out (``ox``, ``oy`` at time ``t0``), its velocity,
    and the original edges arriving at it (``left``) and leaving it (``right``)."""

    __slots__ = ("ox", "oy", "t0", "vx", "vy", "left", "right")

    def __init__(self, ox: float, oy: float, t0: float, left: int, right: int) -> None:
        self.ox = ox
        self.oy = oy
        self.t0 = t0
        self.vx = 0.0
        self.vy = 0.0
        self.left = left
        self.right = right

    def x_at(self, t: float) -> float:
        return self.ox + self.vx * (t - self.t0)

    def y_at(self, t: float) -> float:
        return self.oy + self.vy * (t - self.t0)

    def base_x(self) -> float:
        """Where its current path was at t = 0."""
        return self.ox - self.vx * self.t0

    def base_y(self) -> float:
        return self.oy - self.vy * self.t0


class Arc:
    """A skeleton arc from (start, t_start) to (end, t_end), between two edges' faces."""

    __slots__ = ("start", "t_start", "end", "t_end", "left", "right")

    def __init__(self, start: Point, t_start: float, end: Point, t_end: float, left: int, right: int) -> None:
        self.start = start
        self.t_start = t_start
        self.end = end
        self.t_end = t_end
        self.left = left
        self.right = right


class _Polygon:
    """The cleaned rings' corners and edge normals, edges numbered ring after ring."""

    def __init__(self, rings: list[Ring]) -> None:
        self.rings = rings
        self.pts: list[Point] = [p for ring in rings for p in ring]
        self.normals: list[Point] = []
        for ring in rings:
            m = len(ring)
            for i in range(m):
                ax, ay = ring[i]
                bx, by = ring[(i + 1) % m]
                dx, dy = bx - ax, by - ay
                length = math.sqrt(dx * dx + dy * dy)
                dx, dy = dx / length, dy / length
                self.normals.append((-dy, dx))  # to the left: into the polygon's material

    def steer(self, v: _Vertex) -> None:
        """Give ``v`` the velocity that keeps both its edges moving inward at unit speed."""
        nax, nay = self.normals[v.left]
        nbx, nby = self.normals[v.right]
        det = nax * nby - nay * nbx
        dot = nax * nbx + nay * nby
        if abs(det) < PARALLEL_SINE and dot > 0:
            v.vx, v.vy = nax, nay  # collinear edges: the vertex moves with them
            return
        if abs(det) < kernel.ANTIPARALLEL_SINE and dot < 0:
            # Antiparallel edges whose wavefronts have met: the region between them has
            # no width left, so the vertex stays where it is while the rest of its
            # wavefront collapses onto it (a ridge's end). Nearly antiparallel, too:
            # the bisector's speed, 2 / det, would carry the vertex metres in the
            # rounding of the next event's time (a T whose arms are equally wide meets
            # such edges where they all collapse at once).
            v.vx, v.vy = 0.0, 0.0
            return
        # Solve v . na = 1, v . nb = 1.
        v.vx, v.vy = (nby - nay) / det, (nax - nbx) / det


def _clean(points: list[Point]) -> Ring:
    """Counter-clockwise, without repeated or collinear vertices."""
    pts = list(points)
    if len(pts) > 1 and repeats_first(pts[0], pts[-1]):
        pts = pts[:-1]
    n = len(pts)
    area = 0.0
    for i in range(n):
        area += pts[i][0] * pts[(i + 1) % n][1] - pts[i][1] * pts[(i + 1) % n][0]
    if area < 0:
        pts = pts[::-1]
    changed = True
    while changed and len(pts) >= 3:
        changed = False
        keep: list[Any] = []
        given: list[Any] = pts  # speed: the points as held, not boxed afresh (docs/speed.md)
        n = len(pts)
        for i in range(n):
            ax, ay = pts[i - 1]
            bx, by = pts[i]
            cx, cy = pts[(i + 1) % n]
            abx, aby, bcx, bcy = bx - ax, by - ay, cx - bx, cy - by
            repeated = shorter_than(abx, aby, SAME_PLACE_M)
            straight_on = collinear(abx, aby, bcx, bcy) and abx * bcx + aby * bcy > 0
            if repeated or straight_on:
                changed = True
                continue
            keep.append(given[i])
        pts = keep
    if len(pts) < 3:
        raise SkeletonError("fewer than three distinct vertices")
    return pts


def points_of(points: Any) -> list[Point]:
    """A ring of points (an array or a sequence of pairs) as a list of (x, y) floats."""
    if isinstance(points, list) and points and isinstance(points[0], tuple):
        return [(float(p[0]), float(p[1])) for p in points]  # as the shapes give them: no array round trip
    return [(float(p[0]), float(p[1])) for p in np.asarray(points, dtype=np.float64).reshape(-1, 2).tolist()]


def clean_rings(points: Any, holes: Any = ()) -> list[Ring]:
    """The outline counter-clockwise first, then each hole clockwise, cleaned."""
    return [_clean(points_of(points))] + [_clean(points_of(h))[::-1] for h in holes]


def straight_skeleton(points: Any, holes: Any = ()) -> tuple[list[np.ndarray], list[Arc]]:
    """The cleaned rings (outline counter-clockwise first, then holes clockwise) and the
    skeleton arcs of a polygon. Edges are numbered ring after ring."""
    rings = clean_rings(points, holes)
    return [np.array(r, dtype=np.float64) for r in rings], skeleton_arcs(rings)


def skeleton_arcs(rings: list[Ring]) -> list[Arc]:
    """The skeleton arcs of cleaned rings (:func:`clean_rings`)."""
    poly = _Polygon(rings)
    lavs = _wavefronts(rings, poly)
    n = len(poly.pts)
    arcs: list[Arc] = []
    now = 0.0
    # A straight skeleton has O(n) events; more means degenerate input going round in circles.
    for _turn in range(12 * n + 50):
        lavs = [lav for lav in lavs if _finish_small(lav, now, arcs)]
        if not lavs:
            return arcs
        event = _next_event(lavs, poly, now)
        if event is None:
            raise SkeletonError("no next event: the polygon may self-intersect")
        t, kind, li, i, j, lj = event
        now = max(now, t)
        if kind == MERGE:
            _merge(lavs, li, i, j, lj, poly, now, arcs)
        elif kind == EDGE:
            _collapse_edge(lavs, li, i, poly, now, arcs)
        else:
            _split(lavs, li, i, j, poly, now, arcs)
    raise SkeletonError("too many events")


def _wavefronts(rings: list[Ring], poly: _Polygon) -> list[list[_Vertex]]:
    """The starting wavefronts (lists of active vertices): one per ring, at its corners."""
    lavs: list[list[_Vertex]] = []
    a = 0
    for ring in rings:
        b = a + len(ring)
        ring_lav: list[_Vertex] = []
        for i in range(a, b):
            prev = i - 1 if i > a else b - 1
            x, y = poly.pts[i]
            v = _Vertex(x, y, 0.0, prev, i)
            poly.steer(v)
            ring_lav.append(v)
        lavs.append(ring_lav)
        a = b
    return lavs


def _merge(lavs: list[list[_Vertex]], li: int, i: int, j: int, lj: int, poly: _Polygon, now: float,
           arcs: list[Arc]) -> None:
    """A reflex vertex of one wavefront meets an edge of another (a hole's): the two
    become one."""
    lav, other = lavs[li], lavs[lj]
    r = lav[i]
    hx, hy = r.x_at(now), r.y_at(now)
    _arc(arcs, r, hx, hy, now)
    e = other[j].right
    n2 = _Vertex(hx, hy, now, r.left, e)
    n1 = _Vertex(hx, hy, now, e, r.right)
    m = len(other)
    merged = [n2] + [other[(j + 1 + q) % m] for q in range(m)] + [n1] + \
        [lav[(i + 1 + q) % len(lav)] for q in range(len(lav) - 1)]
    poly.steer(n1)
    poly.steer(n2)
    lavs[li] = merged
    del lavs[lj]


def _collapse_edge(lavs: list[list[_Vertex]], li: int, i: int, poly: _Polygon, now: float, arcs: list[Arc]) -> None:
    """The edge from vertex ``i`` of wavefront ``li`` shrinks to nothing: its two vertices
    meet at its midpoint and go on as one."""
    lav = lavs[li]
    va, vb = lav[i], lav[(i + 1) % len(lav)]
    px = (va.x_at(now) + vb.x_at(now)) / 2.0
    py = (va.y_at(now) + vb.y_at(now)) / 2.0
    _arc(arcs, va, px, py, now)
    _arc(arcs, vb, px, py, now)
    joined = _Vertex(px, py, now, va.left, vb.right)
    if len(lav) > 3:
        poly.steer(joined)
    if (i + 1) % len(lav) == 0:  # vb is lav[0]
        lavs[li] = [joined] + lav[1:i]
    else:
        lavs[li] = lav[:i] + [joined] + lav[i + 2:]


def _split(lavs: list[list[_Vertex]], li: int, i: int, j: int, poly: _Polygon, now: float, arcs: list[Arc]) -> None:
    """Reflex vertex ``i`` of wavefront ``li`` reaches the edge from its vertex ``j``: the
    wavefront splits in two, each with a copy of the vertex."""
    lav = lavs[li]
    r = lav[i]
    hx, hy = r.x_at(now), r.y_at(now)
    _arc(arcs, r, hx, hy, now)
    e = lav[j].right
    n1 = _Vertex(hx, hy, now, e, r.right)
    n2 = _Vertex(hx, hy, now, r.left, e)
    m = len(lav)
    # The first: n1, the vertices after r up to j; the second: n2, those after j up to before r.
    first, second = [n1], [n2]
    k = (i + 1) % m
    while True:
        first.append(lav[k])
        if k == j:
            break
        k = (k + 1) % m
    k = (j + 1) % m
    while k != i:
        second.append(lav[k])
        k = (k + 1) % m
    if len(first) > 2:
        poly.steer(n1)
    if len(second) > 2:
        poly.steer(n2)
    lavs[li] = first
    lavs.append(second)


EDGE: Final = 0
SPLIT: Final = 1
MERGE: Final = 2
#: (time, kind, wavefront, vertex, edge's start vertex (split, merge), the edge's wavefront (merge))
Event = tuple[float, int, int, int, int, int]


def _arc(arcs: list[Arc], v: _Vertex, px: float, py: float, t: float) -> None:
    """Add the arc ``v`` traced from where it set out to (px, py) at time ``t``, unless it
    has neither length nor duration."""
    if t - v.t0 > SAME_PLACE_M or longer_than(px - v.ox, py - v.oy, SAME_PLACE_M):
        arcs.append(Arc((v.ox, v.oy), v.t0, (px, py), t, v.left, v.right))


def _finish_small(lav: list[_Vertex], now: float, arcs: list[Arc]) -> bool:
    """Close a wavefront that has no area left (two vertices, or all on one line).

    Returns whether the wavefront still moves. A flat wavefront is a ridge: each
    stretch of it lies between the face of an edge seen from one side and the face
    of an edge seen from the other.
    """
    m = len(lav)
    if m < 2:
        return False
    if m >= 3 and _encloses_area(lav, now):
        return True
    xs = [v.base_x() + v.vx * now for v in lav]
    ys = [v.base_y() + v.vy * now for v in lav]
    ux, uy = _ridge_direction(xs, ys)
    bx, by = xs[0], ys[0]
    if m >= 3:
        off = 0.0  # how far the corners spread off the ridge's line
        for q in range(m):
            off = max(off, abs((xs[q] - bx) * uy - (ys[q] - by) * ux))
        if off > COLLAPSED_M:
            return True
    for q in range(m):  # vertices created at ``now`` are already where they stop
        if now - lav[q].t0 > TIE_M:
            _arc(arcs, lav[q], xs[q], ys[q], now)
    _ridge_arcs(lav, xs, ys, ux, uy, now, arcs)
    return False


def _encloses_area(lav: list[_Vertex], now: float) -> bool:
    """Whether the wavefront still encloses area at ``now`` (relative to its extent).
    Every event asks this of every wavefront, so it walks the corners without making
    lists."""
    first = lav[0]
    x0, y0 = first.base_x() + first.vx * now, first.base_y() + first.vy * now
    px, py = x0, y0
    lo_x = hi_x = x0
    lo_y = hi_y = y0
    area = 0.0
    for q in range(1, len(lav)):
        v = lav[q]
        x, y = v.base_x() + v.vx * now, v.base_y() + v.vy * now
        area += px * y - py * x
        lo_x, hi_x, lo_y, hi_y = min(lo_x, x), max(hi_x, x), min(lo_y, y), max(hi_y, y)
        px, py = x, y
    area += px * y0 - py * x0
    area *= 0.5
    extent = max(hi_x - lo_x, hi_y - lo_y)
    return abs(area) > COLLAPSED_M * max(extent, 1.0)


def _ridge_direction(xs: list[float], ys: list[float]) -> Point:
    """The unit direction of a flat wavefront's line: from its two corners farthest apart."""
    m = len(xs)
    i, j = 0, 1
    if m >= 3:
        far = -1.0
        for qa in range(m):
            for qb in range(m):
                dx, dy = xs[qa] - xs[qb], ys[qa] - ys[qb]
                if far < 0.0 or longer_than(dx, dy, far):
                    far, i, j = math.hypot(dx, dy), qa, qb
        sx, sy = xs[i] - xs[j], ys[i] - ys[j]
    else:
        sx, sy = xs[1] - xs[0], ys[1] - ys[0]
    length = math.hypot(sx, sy)
    return (sx / length, sy / length) if length > TIE_M else (1.0, 0.0)


def _ridge_arcs(lav: list[_Vertex], xs: list[float], ys: list[float], ux: float, uy: float, now: float,
                arcs: list[Arc]) -> None:
    """The arcs of a flat wavefront: cut at every corner along its line (direction ux,
    uy), each stretch between the edge passing it one way and the edge passing it the
    other."""
    m = len(lav)
    bx, by = xs[0], ys[0]
    coord = [(xs[q] - bx) * ux + (ys[q] - by) * uy for q in range(m)]
    forward: list[tuple[float, float, int]] = []
    backward: list[tuple[float, float, int]] = []
    for q in range(m):
        ca, cb, e = coord[q], coord[(q + 1) % m], lav[q].right
        if cb > ca + SAME_PLACE_M:
            forward.append((ca, cb, e))
        elif ca > cb + SAME_PLACE_M:
            backward.append((cb, ca, e))
    exact: dict[float, Point] = {}
    for q in range(m):  # the last corner at a cut gives its position
        exact[round(coord[q], SAME_PLACE_DIGITS)] = (xs[q], ys[q])
    cuts = sorted(exact)
    for k in range(len(cuts) - 1):
        c0, c1 = cuts[k], cuts[k + 1]
        mid = (c0 + c1) / 2
        f, g = _edge_over(forward, mid), _edge_over(backward, mid)
        if f >= 0 and g >= 0:
            arcs.append(Arc(exact[c0], now, exact[c1], now, f, g))


def _edge_over(spans: list[tuple[float, float, int]], at: float) -> int:
    """The edge of the first (low, high, edge) span that covers ``at``; -1 if none does."""
    for lo, hi, e in spans:
        if lo - SAME_PLACE_M <= at <= hi + SAME_PLACE_M:
            return e
    return -1


#: A wavefront edge (from vertex k to k + 1) as a row of _ROW numbers in an event
#: search's table: its normal, the offset of its line at t = 0, and its end vertices'
#: paths (where each was at t = 0, and its velocity). The names are offsets in the row.
_NX: Final = 0
_NY: Final = 1
_OFFSET: Final = 2
_AX: Final = 3
_AY: Final = 4
_AVX: Final = 5
_AVY: Final = 6
_BX: Final = 7
_BY: Final = 8
_BVX: Final = 9
_BVY: Final = 10
_ROW: Final = 11


def _next_event(lavs: list[list[_Vertex]], poly: _Polygon, now: float) -> Event | None:
    """The earliest event: the first edge to shrink to nothing or reflex vertex to reach
    an edge, over every wavefront."""
    nrm, pts = poly.normals, poly.pts
    tables = [_edge_table(lav, nrm, pts) for lav in lavs]
    best: Event | None = None
    best_t = math.inf
    low = now - SAME_PLACE_M
    for li in range(len(lavs)):
        lav = lavs[li]
        m = len(lav)
        table = tables[li]
        for i in range(m):
            at = _ROW * i
            nex, ney = table[at + _NX], table[at + _NY]
            ax, ay, avx, avy = table[at + _AX], table[at + _AY], table[at + _AVX], table[at + _AVY]
            bx, by, bvx, bvy = table[at + _BX], table[at + _BY], table[at + _BVX], table[at + _BVY]
            dx, dy = ney, -nex  # the edge's direction
            cx, cy = bx - ax, by - ay
            wx, wy = bvx - avx, bvy - avy
            if (cx + wx * now) * dx + (cy + wy * now) * dy <= SAME_PLACE_M:
                # Already of no length (several events at one instant): collapse it now.
                if best is None or now < best_t - TIE_M:
                    best, best_t = (now, EDGE, li, i, -1, -1), now
                continue
            wd = wx * dx + wy * dy  # how fast it grows
            if wd < -NEGLIGIBLE:
                t = -(cx * dx + cy * dy) / wd
                if t >= low and (best is None or t < best_t - TIE_M):
                    best_t = max(t, now)
                    best = (best_t, EDGE, li, i, -1, -1)
        # Then this wavefront's splits (after its edge events, so an edge event wins a tie).
        for i in range(m):
            r = lav[i]
            nax, nay = nrm[r.left]
            nbx, nby = nrm[r.right]
            if nax * nby - nay * nbx >= -NEGLIGIBLE:
                continue  # not a reflex vertex
            rx, ry, rvx, rvy = r.base_x(), r.base_y(), r.vx, r.vy
            for lj in range(len(tables)):
                target = tables[lj]
                mt = len(target) // _ROW
                own = lj == li
                for k in range(mt):
                    if own and (k == i or (k + 1) % mt == i):
                        continue
                    at = _ROW * k
                    nex, ney, pd = target[at + _NX], target[at + _NY], target[at + _OFFSET]
                    xx, xy, xvx, xvy = target[at + _AX], target[at + _AY], target[at + _AVX], target[at + _AVY]
                    yx, yy, yvx, yvy = target[at + _BX], target[at + _BY], target[at + _BVX], target[at + _BVY]
                    denom = 1.0 - (rvx * nex + rvy * ney)  # how fast the vertex nears the edge's line
                    if denom <= NEGLIGIBLE:
                        continue
                    t = (rx * nex + ry * ney - pd) / denom
                    if t < low or (best is not None and t >= best_t - TIE_M):
                        continue
                    hx, hy = rx + rvx * t, ry + rvy * t
                    sx, sy = xx + xvx * t, xy + xvy * t
                    length = (yx + yvx * t - sx) * ney - (yy + yvy * t - sy) * nex
                    along = (hx - sx) * ney - (hy - sy) * nex
                    if -SAME_PLACE_M <= along <= length + SAME_PLACE_M and length > SAME_PLACE_M:
                        best_t = max(t, now)
                        best = (best_t, SPLIT if own else MERGE, li, i, k, lj)
    return best


def _edge_table(lav: list[_Vertex], normals: list[Point], pts: list[Point]) -> vec[float]:
    """The wavefront's edges as rows of :data:`_ROW` unboxed numbers (speed: an unboxed
    vector, not a tuple per edge; every event makes them afresh)."""
    m = len(lav)
    table: vec[float] = vec[float]()
    for k in range(m):
        a, b = lav[k], lav[(k + 1) % m]
        e = a.right
        nex, ney = normals[e]
        px, py = pts[e]
        table = append(append(append(table, nex), ney), px * nex + py * ney)  # _NX, _NY, _OFFSET
        table = append(append(append(append(table, a.base_x()), a.base_y()), a.vx), a.vy)  # _AX .. _AVY
        table = append(append(append(append(table, b.base_x()), b.base_y()), b.vx), b.vy)  # _BX .. _BVY
    return table


def edges_of(rings: Any) -> list[tuple[Any, Any]]:
    """(start, end) of every edge of ``rings`` (arrays or lists of points), numbered as
    :func:`straight_skeleton` numbers them."""
    return [(ring[i], ring[(i + 1) % len(ring)]) for ring in rings for i in range(len(ring))]


Face = list[tuple[Point, float]]  # a ring of (point, time)


def _clusters(xs: vec[float], ys: vec[float], tol: float) -> vec[i64]:
    """For each point (``xs[i]``, ``ys[i]``), the index of the first point of its cluster:
    points closer than ``tol`` (in x and in y) are one, transitively.

    A sweep over x finds the close pairs and a union-find joins them; a cluster's root
    is its lowest index, whatever the order the pairs are found in. Exact repeats (arcs
    share their ends) are pairs at distance 0 (speed: no dict keyed by points).
    """
    n = len(xs)
    order = order_by(xs)
    roots = identity(n)
    for a in range(n):
        i = order[a]
        xi, yi = xs[i], ys[i]
        for b in range(a + 1, n):
            j = order[b]
            if xs[j] - xi >= tol:
                break
            if abs(ys[j] - yi) < tol:
                ri, rj = root(roots, i), root(roots, j)
                if ri != rj:
                    roots[max(ri, rj)] = min(ri, rj)
    for i in range(n):
        roots[i] = root(roots, i)
    return roots


def hipped_faces(points: Any, holes: Any = ()) -> tuple[list[np.ndarray], list[Face]]:
    """The cleaned rings and, per edge, its roof face as a ring of (point, time)."""
    rings = clean_rings(points, holes)
    return [np.array(r, dtype=np.float64) for r in rings], ring_faces(rings)


def ring_faces(rings: list[Ring]) -> list[Face]:
    """Per edge of cleaned rings (:func:`clean_rings`), its roof face as a ring of (point, time).

    Nodes are matched by position: positions closer than
    :data:`~vcm_building_creator.kernel.SKELETON_SNAP_M` count as one node and take its
    first position and time, or a face could miss a corner its neighbour has, and the
    roof would not close.
    """
    arcs = skeleton_arcs(rings)
    graph = _SkeletonGraph(rings, arcs)
    faces: list[Face] = []
    start = 0
    for ring in rings:
        m = len(ring)
        for i in range(m):
            faces.append(graph.face(start + i, start + (i + 1) % m))
        start += m
    return faces


class _SkeletonGraph:
    """The skeleton's nodes (the rings' corners, then every arc's two ends, merged where
    closer than the snap) and, per edge, the arcs bounding its face."""

    def __init__(self, rings: list[Ring], arcs: list[Arc]) -> None:
        self.arcs = arcs
        # Every node position, the rings' corners first (so they stay exactly as given),
        # as unboxed coordinates for the clustering.
        xs: vec[float] = vec[float]()
        ys: vec[float] = vec[float]()
        self.corners: list[Any] = []  # the rings' own point objects (speed: not boxed afresh)
        for ring in rings:
            given: list[Any] = ring
            for q in range(len(ring)):
                x, y = ring[q]
                xs, ys = append(xs, x), append(ys, y)
                self.corners.append(given[q])
        self.base: i64 = len(xs)
        for arc in arcs:
            sx, sy = arc.start  # speed: a pair at a time
            ex, ey = arc.end
            xs, ys = append(append(xs, sx), ex), append(append(ys, sy), ey)
        self.rep = _clusters(xs, ys, SKELETON_SNAP_M)
        # Each node's (point, time), made once and shared by every face that has it: the
        # same values, so the roof builders can key corners by value (speed: held as
        # objects, not boxed afresh).
        self.nodes: list[Any] = [None] * len(xs)
        self._index_arcs()

    def _index_arcs(self) -> None:
        """Each edge's arcs as their ends' node ids, in the arcs' order, packed edge after
        edge: slots[k] to slots[k + 1] are edge k's (speed: unboxed vectors)."""
        arcs, rep, base = self.arcs, self.rep, self.base
        slots = zeros(base + 1)
        for q in range(len(arcs)):
            arc = arcs[q]
            if rep[base + 2 * q] != rep[base + 2 * q + 1]:  # else an arc shorter than the snap: a node to itself
                slots[arc.left + 1] += 1
                if arc.right != arc.left:
                    slots[arc.right + 1] += 1
        for k in range(base):
            slots[k + 1] += slots[k]
        fill: vec[i64] = vec[i64]()
        for k in range(base):
            fill = append(fill, slots[k])
        firsts, seconds = zeros(slots[base]), zeros(slots[base])
        for q in range(len(arcs)):
            ks, ke = rep[base + 2 * q], rep[base + 2 * q + 1]
            if ks == ke:
                continue
            left, right = arcs[q].left, arcs[q].right
            firsts[fill[left]], seconds[fill[left]] = ks, ke
            fill[left] += 1
            if right != left:
                firsts[fill[right]], seconds[fill[right]] = ks, ke
                fill[right] += 1
        self.slots, self.firsts, self.seconds = slots, firsts, seconds

    def node(self, k: i64) -> Any:
        """Node ``k``'s (point, time), made once."""
        found = self.nodes[k]
        if found is None:
            found = self.nodes[k] = _node(self.corners, self.arcs, k, self.base)
        return found

    def face(self, k: i64, k_next: i64) -> Face:
        """The face of edge ``k`` (from corner ``k`` to ``k_next``): its two corners, then
        the nodes its arcs lead through, back to the first."""
        rep = self.rep
        face: list[Any] = [self.node(k), self.node(k_next)]
        current = rep[k_next]
        seen: vec[i64] = append(append(vec[i64](), rep[k]), current)
        for _turn in range(len(self.arcs) + 2):
            step = self._next_node(k, current, seen)
            if step < 0:
                break
            face.append(self.node(step))
            seen = append(seen, step)
            current = step
        return face

    def _next_node(self, k: i64, current: i64, seen: vec[i64]) -> i64:
        """The first unseen node that an arc of edge ``k``'s face joins to ``current``, in
        the arcs' order (a face has a handful to scan); -1 where there is none."""
        for slot in range(self.slots[k], self.slots[k + 1]):
            ks, ke = self.firsts[slot], self.seconds[slot]
            if ks == current and not has(seen, ke):
                return ke
            if ke == current and not has(seen, ks):
                return ks
        return -1


def _node(corners: list[Any], arcs: list[Arc], k: i64, base: i64) -> tuple[Any, float]:
    """Node ``k``'s (point, time): a ring's corner (``k`` < ``base``), else an arc's end."""
    if k < base:
        return corners[k], 0.0
    arc = arcs[(k - base) // 2]
    if (k - base) % 2 == 0:
        return arc.start, arc.t_start
    return arc.end, arc.t_end
