"""Greedy insertion of a height grid's worst sample into a Delaunay triangulation, until
no sample is further than the error bound from the mesh (Garland and Heckbert 1995,
"Fast polygonal approximation of terrains and height fields"; the data layout follows
Mapbox's Delatin).

The mesh lives in flat arrays, as in Delaunator: triangle ``t`` has the corners
``tri[3t:3t+3]``, and ``half[e]`` is the half-edge opposite half-edge ``e`` in the
neighbouring triangle (-1 on the outside). Every triangle keeps its worst sample (the
candidate) and that sample's error, and a max-heap orders the triangles by it. A step
inserts the worst triangle's candidate, splits that triangle (or the edge the candidate
lies on), restores the Delaunay property by flipping edges, and rasterises the new
triangles for their candidates.

Points are grid samples, so every orientation test is exact integer arithmetic. A tile
of a larger grid is meshed with its shared edges' points given (``fixed``): they lie on
the tile's outline, so no flip ever removes those edges, and neighbouring tiles meet
vertex for vertex.

Compiled by numba (``nogil``, so tiles mesh on threads side by side); with
``NUMBA_DISABLE_JIT=1`` the same code runs as plain Python, which the tests compare.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

# A mesh under construction: its points (column, row, height), triangles and half-edges,
# each triangle's candidate, the heap (triangles and their errors), the triangles awaiting
# rasterising, and the flips' stack. ``n`` counts what is used of the arrays.
Mesh = namedtuple("Mesh", "xs ys zs tri half cand_x cand_y heap heap_err heap_at pending stack n")
POINTS, TRIANGLES, HEAP, PENDING = 0, 1, 2, 3
# Where a triangle's edge crosses a row, in columns: exact crossings are fractions k / d
# with d at most the tile's height in samples, so at least 1 / d from any other column.
SPAN_SLACK = 1e-7
# How much tighter than the bound the lines between tiles are simplified, so that no
# sample on them can be found over the bound by the rasteriser's own rounding.
LINE_SLACK = 1e-6
# What one insertion adds at most: a point, and two triangles (a split edge's four
# triangles reuse the two slots of the pair they replace).
STEP_POINTS, STEP_TRIANGLES = 1, 2

_jit = njit(cache=True, nogil=True)


@_jit
def _new_mesh(points: int, triangles: int) -> Mesh:
    return Mesh(np.empty(points, np.int64), np.empty(points, np.int64), np.empty(points, np.float64),
                np.empty(3 * triangles, np.int64), np.empty(3 * triangles, np.int64),
                np.empty(triangles, np.int64), np.empty(triangles, np.int64),
                np.empty(triangles, np.int64), np.empty(triangles, np.float64), np.empty(triangles, np.int64),
                np.empty(triangles, np.int64), np.empty(2 * points + 8, np.int64), np.zeros(4, np.int64))


@_jit
def _has_room(m: Mesh, points: int, triangles: int) -> bool:
    return m.n[POINTS] + points <= len(m.xs) and m.n[TRIANGLES] + triangles <= len(m.cand_x)


@_jit
def _grown(m: Mesh, points: int, triangles: int) -> Mesh:
    """A copy of ``m`` with twice the room, and at least ``points`` more points and
    ``triangles`` more triangles."""
    out = _new_mesh(2 * len(m.xs) + points, 2 * len(m.cand_x) + triangles)
    p, t = m.n[POINTS], m.n[TRIANGLES]
    out.xs[:p] = m.xs[:p]
    out.ys[:p] = m.ys[:p]
    out.zs[:p] = m.zs[:p]
    out.tri[:3 * t] = m.tri[:3 * t]
    out.half[:3 * t] = m.half[:3 * t]
    out.cand_x[:t] = m.cand_x[:t]
    out.cand_y[:t] = m.cand_y[:t]
    out.heap_at[:t] = m.heap_at[:t]
    q = m.n[HEAP]
    out.heap[:q] = m.heap[:q]
    out.heap_err[:q] = m.heap_err[:q]
    out.pending[:m.n[PENDING]] = m.pending[:m.n[PENDING]]
    out.n[:] = m.n
    return out


# Geometry on grid points (integers, exact) ---------------------------------------------

@_jit
def _orient(m: Mesh, a: int, b: int, x: int, y: int) -> int:
    """Twice the signed area of (a, b, (x, y)): zero where the point is on the line ab."""
    return (m.xs[b] - m.xs[a]) * (y - m.ys[a]) - (m.ys[b] - m.ys[a]) * (x - m.xs[a])


@_jit
def _in_circle(m: Mesh, a: int, b: int, c: int, p: int) -> bool:
    """Whether p is inside the circle through a, b and c (as Delatin orients them)."""
    dx, dy = m.xs[a] - m.xs[p], m.ys[a] - m.ys[p]
    ex, ey = m.xs[b] - m.xs[p], m.ys[b] - m.ys[p]
    fx, fy = m.xs[c] - m.xs[p], m.ys[c] - m.ys[p]
    ap, bp, cp = dx * dx + dy * dy, ex * ex + ey * ey, fx * fx + fy * fy
    return dx * (ey * cp - bp * fy) - dy * (ex * cp - bp * fx) + ap * (ex * fy - ey * fx) < 0


# The heap of triangles by error -----------------------------------------------------------

@_jit
def _heap_swap(m: Mesh, i: int, j: int) -> None:
    ti, tj = m.heap[i], m.heap[j]
    m.heap[i], m.heap[j] = tj, ti
    m.heap_err[i], m.heap_err[j] = m.heap_err[j], m.heap_err[i]
    m.heap_at[ti], m.heap_at[tj] = j, i


@_jit
def _heap_up(m: Mesh, j: int) -> None:
    while j > 0:
        i = (j - 1) >> 1
        if not m.heap_err[j] > m.heap_err[i]:
            break
        _heap_swap(m, i, j)
        j = i


@_jit
def _heap_down(m: Mesh, i0: int, n: int) -> bool:
    """Sift position ``i0`` down among the first ``n``; whether it moved."""
    i = i0
    while True:
        j = 2 * i + 1
        if j >= n:
            break
        if j + 1 < n and m.heap_err[j + 1] > m.heap_err[j]:
            j += 1
        if not m.heap_err[j] > m.heap_err[i]:
            break
        _heap_swap(m, i, j)
        i = j
    return i > i0


@_jit
def _heap_push(m: Mesh, t: int, error: float) -> None:
    i = m.n[HEAP]
    m.n[HEAP] += 1
    m.heap[i], m.heap_err[i], m.heap_at[t] = t, error, i
    _heap_up(m, i)


@_jit
def _heap_pop_back(m: Mesh) -> int:
    m.n[HEAP] -= 1
    t = m.heap[m.n[HEAP]]
    m.heap_at[t] = -1
    return t


@_jit
def _heap_pop(m: Mesh) -> int:
    last = m.n[HEAP] - 1
    _heap_swap(m, 0, last)
    _heap_down(m, 0, last)
    return _heap_pop_back(m)


@_jit
def _detach(m: Mesh, t: int) -> None:
    """Take triangle ``t`` out of the heap, or out of the triangles awaiting rasterising."""
    i = m.heap_at[t]
    if i < 0:
        for k in range(m.n[PENDING]):
            if m.pending[k] == t:
                m.n[PENDING] -= 1
                m.pending[k] = m.pending[m.n[PENDING]]
                return
        raise AssertionError("a triangle neither in the heap nor pending")
    last = m.n[HEAP] - 1
    if last != i:
        _heap_swap(m, i, last)
        if not _heap_down(m, i, last):
            _heap_up(m, i)
    _heap_pop_back(m)


# Building the triangulation ---------------------------------------------------------------

@_jit
def _add_point(m: Mesh, x: int, y: int, z: float) -> int:
    i = m.n[POINTS]
    m.n[POINTS] += 1
    m.xs[i], m.ys[i], m.zs[i] = x, y, z
    return i


@_jit
def _add_triangle(m: Mesh, a: int, b: int, c: int, ab: int, bc: int, ca: int, e: int) -> int:
    """Triangle (a, b, c) with the opposite half-edges given, in the slot of half-edge
    ``e`` (-1: a new slot). Returns its first half-edge; it awaits rasterising."""
    if e < 0:
        e = 3 * m.n[TRIANGLES]
        m.n[TRIANGLES] += 1
    m.tri[e], m.tri[e + 1], m.tri[e + 2] = a, b, c
    m.half[e], m.half[e + 1], m.half[e + 2] = ab, bc, ca
    if ab >= 0:
        m.half[ab] = e
    if bc >= 0:
        m.half[bc] = e + 1
    if ca >= 0:
        m.half[ca] = e + 2
    t = e // 3
    m.heap_at[t] = -1
    m.pending[m.n[PENDING]] = t
    m.n[PENDING] += 1
    return e


@_jit
def _legalize(m: Mesh, first: int) -> None:
    """Flip half-edge ``first``, and then the new triangles' far edges, while the far
    point lies inside the circle of the near triangle (Lawson's flips), depth first."""
    stack = m.stack
    stack[0] = first
    depth = 1
    while depth:
        depth -= 1
        a = stack[depth]
        b = m.half[a]
        if b < 0:
            continue
        a0, b0 = a - a % 3, b - b % 3
        al, ar = a0 + (a + 1) % 3, a0 + (a + 2) % 3
        bl, br = b0 + (b + 2) % 3, b0 + (b + 1) % 3
        p0, pr, pl, p1 = m.tri[ar], m.tri[a], m.tri[al], m.tri[bl]
        if not _in_circle(m, p0, pr, pl, p1):
            continue
        hal, har, hbl, hbr = m.half[al], m.half[ar], m.half[bl], m.half[br]
        _detach(m, a0 // 3)
        _detach(m, b0 // 3)
        t0 = _add_triangle(m, p0, p1, pl, -1, hbl, hal, a0)
        t1 = _add_triangle(m, p1, p0, pr, t0, har, hbr, b0)
        stack[depth] = t1 + 2
        stack[depth + 1] = t0 + 1
        depth += 2


@_jit
def _split_edge(m: Mesh, pn: int, a: int) -> None:
    """Insert point ``pn``, which lies on half-edge ``a``: two triangles become four
    (two where the edge is on the outline)."""
    a0 = a - a % 3
    al, ar = a0 + (a + 1) % 3, a0 + (a + 2) % 3
    p0, pr, pl = m.tri[ar], m.tri[a], m.tri[al]
    hal, har = m.half[al], m.half[ar]
    b = m.half[a]
    if b < 0:
        t0 = _add_triangle(m, pn, p0, pr, -1, har, -1, a0)
        t1 = _add_triangle(m, p0, pn, pl, t0, -1, hal, -1)
        _legalize(m, t0 + 1)
        _legalize(m, t1 + 2)
        return
    b0 = b - b % 3
    bl, br = b0 + (b + 2) % 3, b0 + (b + 1) % 3
    p1 = m.tri[bl]
    hbl, hbr = m.half[bl], m.half[br]
    _detach(m, b0 // 3)
    t0 = _add_triangle(m, p0, pr, pn, har, -1, -1, a0)
    t1 = _add_triangle(m, pr, p1, pn, hbr, -1, t0 + 1, b0)
    t2 = _add_triangle(m, p1, pl, pn, hbl, -1, t1 + 1, -1)
    t3 = _add_triangle(m, pl, p0, pn, hal, t0 + 2, t2 + 1, -1)
    _legalize(m, t0)
    _legalize(m, t1)
    _legalize(m, t2)
    _legalize(m, t3)


@_jit
def _insert(m: Mesh, t: int, x: int, y: int, z: float) -> None:
    """Insert sample (x, y), which lies in triangle ``t`` (taken out of the heap)."""
    e0 = 3 * t
    p0, p1, p2 = m.tri[e0], m.tri[e0 + 1], m.tri[e0 + 2]
    pn = _add_point(m, x, y, z)
    if _orient(m, p0, p1, x, y) == 0:
        _split_edge(m, pn, e0)
    elif _orient(m, p1, p2, x, y) == 0:
        _split_edge(m, pn, e0 + 1)
    elif _orient(m, p2, p0, x, y) == 0:
        _split_edge(m, pn, e0 + 2)
    else:
        h0, h1, h2 = m.half[e0], m.half[e0 + 1], m.half[e0 + 2]
        t0 = _add_triangle(m, p0, p1, pn, h0, -1, -1, e0)
        t1 = _add_triangle(m, p1, p2, pn, h1, -1, t0 + 1, -1)
        t2 = _add_triangle(m, p2, p0, pn, h2, t0 + 2, t1 + 1, -1)
        _legalize(m, t0)
        _legalize(m, t1)
        _legalize(m, t2)


# Rasterising: each triangle's worst sample ----------------------------------------------

@_jit
def _worst_sample(m: Mesh, heights: np.ndarray, t: int) -> None:
    """Scan the samples of triangle ``t`` (its edges included) against the plane through
    its corners; keep the furthest as its candidate, and push it on the heap."""
    a, b, c = m.tri[3 * t], m.tri[3 * t + 1], m.tri[3 * t + 2]
    xa, ya, xb, yb, xc, yc = m.xs[a], m.ys[a], m.xs[b], m.ys[b], m.xs[c], m.ys[c]
    za, zb, zc = m.zs[a], m.zs[b], m.zs[c]
    area = (xb - xa) * (yc - ya) - (xc - xa) * (yb - ya)
    dzdx = ((zb - za) * (yc - ya) - (zc - za) * (yb - ya)) / area
    dzdy = ((xb - xa) * (zc - za) - (xc - xa) * (zb - za)) / area
    sign = 1 if area > 0 else -1
    ab, bc, ca = _edge_side(xa, ya, xb, yb, sign), _edge_side(xb, yb, xc, yc, sign), _edge_side(xc, yc, xa, ya, sign)
    left, right = min(xa, xb, xc), max(xa, xb, xc)
    worst, wx, wy = 0.0, xa, ya
    for y in range(min(ya, yb, yc), max(ya, yb, yc) + 1):
        lo, hi = _clip_span(left, right, xa, ya, xb, yb, ab, y)
        lo, hi = _clip_span(lo, hi, xb, yb, xc, yc, bc, y)
        lo, hi = _clip_span(lo, hi, xc, yc, xa, ya, ca, y)
        row = heights[y]
        z = za + dzdy * (y - ya) + dzdx * (lo - xa)
        for x in range(lo, hi + 1):
            error = abs(z + dzdx * (x - lo) - row[x])
            if error > worst:
                worst, wx, wy = error, x, y
    if (wx == xa and wy == ya) or (wx == xb and wy == yb) or (wx == xc and wy == yc):
        worst = 0.0
    m.cand_x[t], m.cand_y[t] = wx, wy
    _heap_push(m, t, worst)


@_jit
def _edge_side(px: int, py: int, qx: int, qy: int, sign: int) -> int:
    """Which bound edge p→q sets on a row: 1 the last column, -1 the first, 0 none (a
    row edge: within the triangle's rows every sample is on its inner side)."""
    d = sign * (qy - py)
    return 1 if d > 0 else (-1 if d < 0 else 0)


@_jit
def _clip_span(lo: int, hi: int, px: int, py: int, qx: int, qy: int, side: int, y: int) -> tuple[int, int]:
    """Narrow [lo, hi] on row ``y`` to the inner side of edge p→q. The edge crosses the
    row at a fraction whose denominator is at most the tile's height, so a float within
    SPAN_SLACK of it rounds to the right column."""
    if side == 0:
        return lo, hi
    x = px + (qx - px) * (y - py) / (qy - py)
    if side > 0:
        return lo, min(hi, int(np.floor(x + SPAN_SLACK)))
    return max(lo, int(np.ceil(x - SPAN_SLACK))), hi


@_jit
def _rasterise_pending(m: Mesh, heights: np.ndarray) -> None:
    for k in range(m.n[PENDING]):
        _worst_sample(m, heights, m.pending[k])
    m.n[PENDING] = 0


# The whole: a tile of the grid, refined to the error bound -----------------------------

@_jit
def greedy_mesh(heights: np.ndarray, row0: int, col0: int, row1: int, col1: int,
                fixed: np.ndarray, max_error: float) -> tuple[np.ndarray, np.ndarray]:
    """Mesh rows ``row0..row1`` and columns ``col0..col1`` (inclusive) of ``heights``
    until every sample is within ``max_error`` of it. ``fixed`` (k, 2) holds (row, col)
    points on the tile's outline that must be vertices. Returns the vertices (n, 2) as
    (row, col) and the triangles (m, 3)."""
    m = _new_mesh(1024, 2048)
    a = _add_point(m, col0, row0, heights[row0, col0])
    b = _add_point(m, col1, row0, heights[row0, col1])
    c = _add_point(m, col0, row1, heights[row1, col0])
    d = _add_point(m, col1, row1, heights[row1, col1])
    first = _add_triangle(m, d, a, c, -1, -1, -1, -1)
    _add_triangle(m, a, d, b, first, -1, -1, -1)
    for k in range(len(fixed)):
        if not _has_room(m, STEP_POINTS, STEP_TRIANGLES):
            m = _grown(m, STEP_POINTS, STEP_TRIANGLES)
        y, x = fixed[k, 0], fixed[k, 1]
        _insert_fixed(m, x, y, heights[y, x])
    _rasterise_pending(m, heights)
    while m.n[HEAP] > 0 and m.heap_err[0] > max_error:
        if not _has_room(m, STEP_POINTS, STEP_TRIANGLES):
            m = _grown(m, STEP_POINTS, STEP_TRIANGLES)
        t = _heap_pop(m)
        x, y = m.cand_x[t], m.cand_y[t]
        _insert(m, t, x, y, heights[y, x])
        _rasterise_pending(m, heights)
    p, t = m.n[POINTS], m.n[TRIANGLES]
    points = np.empty((p, 2), np.int64)
    points[:, 0], points[:, 1] = m.ys[:p], m.xs[:p]
    return points, m.tri[:3 * t].copy().reshape(t, 3)


@_jit
def _insert_fixed(m: Mesh, x: int, y: int, z: float) -> None:
    """Insert an outline point: it lies on an outline edge of some triangle, found by
    looking through them all (a tile has a few hundred such points, before its interior
    is meshed)."""
    for t in range(m.n[TRIANGLES]):
        e0 = 3 * t
        for k in range(3):
            e = e0 + k
            if m.half[e] >= 0:
                continue
            p, q = m.tri[e], m.tri[e0 + (k + 1) % 3]
            if _orient(m, p, q, x, y) != 0:
                continue
            if min(m.xs[p], m.xs[q]) <= x <= max(m.xs[p], m.xs[q]) and \
                    min(m.ys[p], m.ys[q]) <= y <= max(m.ys[p], m.ys[q]) and \
                    not (x == m.xs[p] and y == m.ys[p]) and not (x == m.xs[q] and y == m.ys[q]):
                _detach(m, t)
                _split_edge(m, _add_point(m, x, y, z), e)
                return
    raise AssertionError("a fixed point off the tile's outline, or given twice")


@_jit
def simplified_profile(z: np.ndarray, tolerance: float) -> np.ndarray:
    """The indices of a polyline through (i, z[i]) that keeps every sample within
    ``tolerance`` (Douglas and Peucker, vertical distance): the ends and the splits."""
    keep = np.zeros(len(z), np.bool_)
    keep[0] = keep[len(z) - 1] = True
    stack = [(0, len(z) - 1)]
    while stack:
        i, j = stack.pop()
        worst, at = tolerance, -1
        slope = (z[j] - z[i]) / (j - i)
        for k in range(i + 1, j):
            error = abs(z[i] + slope * (k - i) - z[k])
            if error > worst:
                worst, at = error, k
        if at >= 0:
            keep[at] = True
            stack.append((at, j))
            stack.append((i, at))
    return np.flatnonzero(keep)


def compile_now() -> None:
    """Compile (or load from numba's cache) the mesher, on a grid of 3 x 3 samples."""
    greedy_mesh(np.arange(9, dtype=np.float64).reshape(3, 3) ** 2, 0, 0, 2, 2,
                np.array([[0, 1]], np.int64), 0.1)
    simplified_profile(np.zeros(3), 1.0)


if __name__ == "__main__":
    compile_now()
