"""Roof shapes on a footprint, as 3D triangles and wall tops: the builders the roof
registry (:mod:`vcm_building_creator.roofs`) names.

Every builder takes a counter-clockwise outline (k, 2), the eave height and the
roof height, and returns a :class:`Roof`: the roof's triangles, and for each
outline edge the polyline its wall's top follows (more than two points where a
gable rises above the eaves). Walls built to those tops, a floor and the roof
close a watertight solid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Final

import mapbox_earcut
import numpy as np
from librt.vecs import append, vec
from mypy_extensions import i64

from vcm_building_creator.kernel import same_place_xy
from vcm_building_creator.skeleton import (
    Face,
    Point,
    Ring,
    SkeletonError,
    clean_rings,
    edges_of,
    points_of,
    ring_faces,
    zeros,
)

P3 = tuple[float, float, float]
Tri = tuple[P3, P3, P3]


class ShapeError(ValueError):
    """This shape cannot be built on this footprint (the caller falls back)."""


@dataclass
class Roof:
    # Points are (x, y, z) tuples or arrays: the skeleton roofs, most of a city, are built
    # in plain floats; the rarer shapes in numpy.
    triangles: list[Any] = field(default_factory=list)  # each three points, counter-clockwise from above
    tops: list[list[Any]] = field(default_factory=list)  # per edge: points from its start to its end
    ridge_z: float = 0.0


#: Polygons up to this many corners (without holes) are ear-clipped here, not by mapbox.
_EAR_CLIP_MAX: Final = 24
#: Twice a triangle's area (m²) below which a corner is flat (no ear, and a point this
#: close to an ear's side counts as on it).
_EAR_TOL: Final = 1e-9


def _ear_clip(xy: list[Point]) -> list[tuple[int, int, int]] | None:
    """Triangles (indices into ``xy``) of a small simple polygon, counter-clockwise, by ear
    clipping; None where a corner is flat or repeated, or no ear is found (mapbox earcut
    then takes the polygon).

    Every building's floor is one such polygon: here it costs a fraction of a call
    into earcut through numpy arrays. An ear is a convex corner whose triangle holds no
    other corner, not even on its sides, so no cut runs through a corner.
    """
    n = len(xy)
    x0, y0 = xy[0]
    xs = [p[0] - x0 for p in xy]  # about the first corner, as earcut is given them
    ys = [p[1] - y0 for p in xy]
    area = 0.0
    for i in range(n):
        j = (i + 1) % n
        area += xs[i] * ys[j] - ys[i] * xs[j]
    if area == 0.0:
        return None
    sign = 1.0 if area > 0 else -1.0
    for i in range(n):
        a, c = (i - 1) % n, (i + 1) % n
        if abs((xs[i] - xs[a]) * (ys[c] - ys[a]) - (ys[i] - ys[a]) * (xs[c] - xs[a])) <= _EAR_TOL:
            return None
    left = list(range(n))
    out: list[tuple[int, int, int]] = []
    at = 0
    while len(left) > 3:
        m = len(left)
        clipped = False
        for _turn in range(m):
            ia, ib, ic = left[(at - 1) % m], left[at % m], left[(at + 1) % m]
            ax, ay, bx, by, cx, cy = xs[ia], ys[ia], xs[ib], ys[ib], xs[ic], ys[ic]
            if sign * ((bx - ax) * (cy - ay) - (by - ay) * (cx - ax)) > _EAR_TOL:
                inside = False
                for q in left:
                    if q == ia or q == ib or q == ic:
                        continue
                    px, py = xs[q], ys[q]
                    if sign * ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) >= -_EAR_TOL and \
                            sign * ((cx - bx) * (py - by) - (cy - by) * (px - bx)) >= -_EAR_TOL and \
                            sign * ((ax - cx) * (py - cy) - (ay - cy) * (px - cx)) >= -_EAR_TOL:
                        inside = True
                        break
                if not inside:
                    out.append((ia, ib, ic) if sign > 0 else (ic, ib, ia))
                    del left[at % m]
                    at = (at % m - 1) % (m - 1)  # the corner before may be an ear now
                    clipped = True
                    break
            at += 1
        if not clipped:
            return None
    ia, ib, ic = left[0], left[1], left[2]
    if sign * ((xs[ib] - xs[ia]) * (ys[ic] - ys[ia]) - (ys[ib] - ys[ia]) * (xs[ic] - xs[ia])) <= _EAR_TOL:
        return None
    out.append((ia, ib, ic) if sign > 0 else (ic, ib, ia))
    return out


def _flat_triangles(xy: list[Point], ends: list[int] | None = None) -> list[tuple[int, int, int]]:
    """:func:`_earcut` for a flat polygon (a floor, a flat or shed roof), whose every
    triangulation is the same surface: small ones without holes are ear-clipped here.
    (Not for skeleton faces, which need not be flat once gables move their apexes.)"""
    if (not ends or len(ends) == 1) and 3 <= len(xy) <= _EAR_CLIP_MAX:
        clipped = _ear_clip(xy)
        if clipped is not None:
            return clipped
    return _earcut(xy, ends)


def _earcut(xy: list[Point], ends: list[int] | None = None) -> list[tuple[int, int, int]]:
    """Triangles (indices into ``xy``) counter-clockwise; ``ends`` closes rings (holes after the first)."""
    x0, y0 = xy[0]
    # Unboxed, then one copy (earcut wants a writable array): on a footprint's few
    # corners, making the array from tuples cost as much as the triangulation.
    shifted: vec[float] = vec[float]()
    for x, y in xy:
        shifted = append(shifted, x - x0)
        shifted = append(shifted, y - y0)
    flat = np.frombuffer(shifted, dtype=np.float64).reshape(-1, 2).copy()  # type: ignore[call-overload]
    ends_arr = np.array(ends if ends else [len(xy)], dtype=np.uint32)
    found = mapbox_earcut.triangulate_float64(flat, ends_arr).reshape(-1, 3).tolist()
    tris: list[tuple[int, int, int]] = []
    crosses: list[float] = []
    slivers = False
    for a, b, c in found:
        ax, ay = xy[a]
        bx, by = xy[b]
        cx, cy = xy[c]
        cross = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
        slivers = slivers or abs(cross) <= 1e-12
        tris.append((a, b, c))
        crosses.append(cross)
    # Slivers over collinear outline corners (a T's straight side) have no area but
    # join the corner in the middle to the rest: they stay, or the floor has a crack;
    # those with two corners in one place (to a nanometre) join nothing and go.
    if slivers:
        keep = [q for q in range(len(tris)) if not _has_two_corners_in_one_place(xy, tris[q])]
        tris = [tris[q] for q in keep]
        crosses = [crosses[q] for q in keep]
    # Earcut winds all its triangles one way, so the total area says which.
    if sum(crosses) < 0:
        tris = [(c, b, a) for a, b, c in tris]
    return tris


def _has_two_corners_in_one_place(xy: list[Point], tri: tuple[int, int, int]) -> bool:
    """Whether two of the triangle's corners (indices into ``xy``) are one place
    (:func:`kernel.same_place_xy`): such a triangle joins nothing up."""
    for i in range(3):
        ax, ay = xy[tri[i]]
        bx, by = xy[tri[(i + 1) % 3]]
        if same_place_xy(ax, ay, bx, by):
            return True
    return False


def _with_holes(outline: Any, holes: Any) -> tuple[list[Point], list[int]]:
    rings = [_ring(outline), *(_ring(h) for h in holes)]
    ends = []
    total = 0
    joined: list[Any] = []
    for ring in rings:
        total += len(ring)
        ends.append(total)
        joined.extend(ring)  # (the very point objects: a comprehension, compiled, would box each afresh)
    return joined, ends


def _ring(points: Any) -> Ring:
    """An outline (a list of points or an array) as a list of (x, y) floats."""
    if isinstance(points, list) and (not points or isinstance(points[0], tuple)):
        return points
    return points_of(points)


def _flat_tops(outline: Any, z: float, holes: Any = ()) -> list[list[Any]]:
    """Wall tops at ``z`` for every edge, outline first, then each hole."""
    tops: list[list[Any]] = []
    for ring in [_ring(outline), *(_ring(h) for h in holes)]:
        m = len(ring)
        for i in range(m):
            # (a pair at a time: compiled, nested unpacking goes through iterators)
            ax, ay = ring[i]
            bx, by = ring[(i + 1) % m]
            tops.append([(ax, ay, z), (bx, by, z)])
    return tops


def flat(outline: Any, eave: float, height: float, holes: Any = ()) -> Roof:
    xy, ends = _with_holes(outline, holes)
    pts = [(x, y, eave) for x, y in xy]
    return Roof([(pts[a], pts[b], pts[c]) for a, b, c in _flat_triangles(xy, ends)], _flat_tops(outline, eave, holes),
                eave)


def shed(outline: Any, eave: float, height: float, holes=(), direction_deg: float | None = None) -> Roof:
    """A single sloped plane, lowest along the longest edge (or falling towards ``direction_deg``)."""
    ring = _ring(outline)
    n = len(ring)
    if direction_deg is None:
        longest, best = 0, -1.0
        for i in range(n):
            size = _length(ring[i], ring[(i + 1) % n])
            if size > best:  # the first of equals, as argmax
                longest, best = i, size
        (ax, ay), (bx, by) = ring[longest], ring[(longest + 1) % n]
        dx, dy = bx - ax, by - ay
        size = math.sqrt(dx * dx + dy * dy)
        down = (dy / size, -dx / size)  # outward normal of the longest edge
    else:
        az = math.radians(direction_deg)
        down = (math.sin(az), math.cos(az))  # the way the roof faces (downhill), clockwise from north
    # Height follows the distance up the slope, -down . p, from the lowest corner.
    up = [-x * down[0] - y * down[1] for x, y in ring]
    lo = min(up)
    span = max(max(up) - lo, 1e-9)
    xy, ends = _with_holes(outline, holes)
    pts = [(x, y, eave + height * ((-x * down[0] - y * down[1]) - lo) / span) for x, y in xy]
    tops: list[list[Any]] = []
    at = 0
    for end in ends:  # each ring's edges, the outline's first
        for i in range(at, end):
            tops.append([pts[i], pts[i + 1 if i + 1 < end else at]])
        at = end
    return Roof([(pts[a], pts[b], pts[c]) for a, b, c in _flat_triangles(xy, ends)], tops, max(p[2] for p in pts))


def _faces(outline: Any, holes: Any = (), clean: bool = False) -> tuple[list[Ring], list[Face], float]:
    """The skeleton's cleaned rings, roof faces and highest t (ShapeError where there is no
    skeleton, or it has no height). ``clean`` says the rings already are (as
    :func:`clean_rings` gives them: lists, holes clockwise), as build() passes them."""
    try:
        rings = [outline, *holes] if clean else clean_rings(outline, holes)
        faces = ring_faces(rings)
    except SkeletonError as exc:
        raise ShapeError(f"no straight skeleton: {exc}") from None
    top = max(t for ring in faces for _, t in ring)
    if top <= 0:
        raise ShapeError("degenerate footprint")
    return rings, faces, top


def _skeleton(outline: Any, eave: float, height: float, holes: Any = (),
              clean: bool = False) -> tuple[list[Ring], list[Face], float]:
    rings, faces, top = _faces(outline, holes, clean)
    return rings, faces, height / top


def _face_triangles(xy: list[Point], ring_z: list[float]) -> list[Any]:
    """Triangles (counter-clockwise from above) of one roof face, three (x, y, z) corners
    each: the face's corner objects, shared (compiled, a typed corner would be boxed
    afresh in every triangle that has it)."""
    n = len(xy)
    xs: vec[float] = vec[float]()
    ys: vec[float] = vec[float]()
    pts: list[Any] = []
    for i in range(n):
        x, y = xy[i]
        xs, ys = append(xs, x), append(ys, y)
        pts.append((x, y, ring_z[i]))
    # Most skeleton faces are convex (hip ends, the slopes of rectangles and L shapes):
    # a fan does for them what earcut does, several times faster.
    crosses: vec[float] = vec[float]()
    lowest, highest = math.inf, -math.inf
    for i in range(n):
        i1, i2 = (i + 1) % n, (i + 2) % n
        cross = (xs[i1] - xs[i]) * (ys[i2] - ys[i]) - (ys[i1] - ys[i]) * (xs[i2] - xs[i])
        crosses = append(crosses, cross)
        if cross < lowest:
            lowest = cross
        if cross > highest:
            highest = cross
    if lowest >= -1e-12 and highest > 1e-14:
        # Fanned from a corner where the ring runs straight on (if there is one), no fan
        # triangle lies along a side; fanned from beside it, one would, with no area,
        # and the face would need it to close.
        apex = 0
        for i in range(n):
            if abs(crosses[i]) <= 1e-14:
                apex = (i + 1) % n
                break
        fan: list[Any] = []
        for k in range(1, n - 1):
            fan.append((pts[apex], pts[(apex + k) % n], pts[(apex + k + 1) % n]))
        return fan
    return [(pts[a], pts[b], pts[c]) for a, b, c in _earcut(xy)]


def hipped(outline: Any, eave: float, height: float, holes=(), clean: bool = False) -> Roof:
    rings, faces, slope = _skeleton(outline, eave, height, holes, clean)
    tris: list[Tri] = []
    for ring in faces:
        if len(ring) >= 3:
            nodes: list[Any] = ring  # (the nodes' points as they are: typed, each is boxed afresh)
            tris += _face_triangles([node[0] for node in nodes], [eave + slope * t for _, t in ring])
    # Checked as the gabled roofs are: where near-antiparallel edges meet in one event
    # (a T whose stem is as wide as its bar is deep), a wavefront corner can shoot off
    # along the ridge and leave it open (3 of the benchmark city's 10,000; the building
    # falls back to a flat top, counted).
    return _closed(Roof(tris, _flat_tops(rings[0], eave, rings[1:]), eave + height))


def gabled(outline: Any, eave: float, height: float, holes=(), across: bool = False, clean: bool = False) -> Roof:
    """Hipped, with each hip-end triangle turned into a vertical gable above its edge.

    A hip end is an edge whose skeleton face is a triangle; its apex moves out onto
    the edge's line at the same height, so the neighbouring faces reach the gable.
    On a rectangle this is the classic gabled roof, on L, T and U footprints the
    cross-gabled one. ``across`` (OSM ``roof:orientation=across``) turns the ridge of
    a rectangle's roof to run along its short side.
    """
    if _rectangular(outline, holes):
        # A rectangle's gabled roof in closed form (the skeleton would give the same
        # ridge along the long side, at several times the cost); across turns it.
        return _vault(outline, eave, height, holes, "gabled", [(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)], across)
    return _skeleton_gabled(outline, eave, height, holes, 1.0, clean)


def _skeleton_gabled(outline: Any, eave: float, height: float, holes, share: float, clean: bool = False) -> Roof:
    """The gabled (``share`` 1) or half-hipped roof of any footprint from its skeleton."""
    rings, polygons, gables, top = _gabled_faces(outline, holes, share, clean)
    slope = height / top
    tris: list[Tri] = []
    for xy, t in polygons:
        tris += _face_triangles(xy, [eave + slope * ti for ti in t])
    tops = _flat_tops(rings[0], eave, rings[1:])
    for k, points in gables.items():
        wall_top = [tops[k][0]]
        for point, t_point in points:
            x, y = point  # (a pair at a time: compiled, nested unpacking goes through iterators)
            wall_top.append((x, y, eave + slope * t_point))
        tops[k] = [*wall_top, tops[k][1]]
    return _closed(Roof(tris, tops, eave + height))


def _closed(roof: Roof) -> Roof:
    """``roof`` if its faces and wall tops close up (every edge met exactly twice), else
    ShapeError. Moving hip apexes out to gables can leave a face short of a corner where
    skeleton events coincide; the building then falls back to hipped, checked the same
    way, and to a flat top where that does not close either."""
    # Every corner of every triangle and wall top, unboxed; corners are then numbered by
    # their exact values (ties, not a tolerance; -0.0 == 0.0) through one sort of them,
    # rather than a dict keyed by value, whose tuple hashing cost a thousand instructions
    # a corner. Each edge becomes one number a * count + b from its corners' numbers
    # (a < b), all in a list that is then sorted: every number must come exactly twice.
    # (Sorting small ints costs less than counting them in a dict, which boxes every count.)
    xs: vec[float] = vec[float]()
    ys: vec[float] = vec[float]()
    zs: vec[float] = vec[float]()
    ends: vec[i64] = vec[i64]()  # corner pairs, one edge each
    n: i64 = 0
    for tri in roof.triangles:
        for k in range(3):
            x, y, z = _xyz(tri[k])
            xs, ys, zs = append(xs, x), append(ys, y), append(zs, z)
        ends = append(append(ends, n), n + 1)
        ends = append(append(ends, n + 1), n + 2)
        ends = append(append(ends, n + 2), n)
        n += 3
    for top in roof.tops:
        for q in range(len(top)):
            x, y, z = _xyz(top[q])
            xs, ys, zs = append(xs, x), append(ys, y), append(zs, z)
            if q:
                ends = append(append(ends, n - 1), n)
            n += 1
    order = _lexical_order(xs, ys, zs)
    number = zeros(n)
    count: i64 = 0
    for r in range(n):
        i = order[r]
        if r:
            j = order[r - 1]
            if xs[i] != xs[j] or ys[i] != ys[j] or zs[i] != zs[j]:
                count += 1
        number[i] = count
    count += 1
    edges: list[int] = []
    for e in range(0, len(ends), 2):
        a, b = number[ends[e]], number[ends[e + 1]]
        edges.append(a * count + b if a < b else b * count + a)
    edges.sort()
    n_edges = len(edges)
    closes = n_edges % 2 == 0
    i = 0
    while closes and i < n_edges:
        closes = edges[i] == edges[i + 1] and (i + 2 == n_edges or edges[i + 2] != edges[i])
        i += 2
    if not closes:
        # (the caller's fallback names the shape)
        raise ShapeError("the roof does not close over this footprint's skeleton")
    return roof


def _xyz(p: Any) -> P3:
    """A corner's coordinates as three floats: a tuple of floats (the skeleton roofs'
    corners) is read as it is, anything else (an array row, ints) converted item by item.

    The test is written out rather than left to a typed assignment, which only compiled
    code checks: both builds take the same path for the same corner.
    """
    if type(p) is tuple and len(p) == 3:
        x: Any = p[0]
        y: Any = p[1]
        z: Any = p[2]
        if type(x) is float and type(y) is float and type(z) is float:
            return x, y, z
    return float(p[0]), float(p[1]), float(p[2])


def _lexical_order(xs: vec[float], ys: vec[float], zs: vec[float]) -> vec[i64]:
    """The indices of the points (``xs[i]``, ``ys[i]``, ``zs[i]``) sorted by x, then y,
    then z: a merge sort, bottom up, on unboxed values."""
    n = len(xs)
    a: vec[i64] = vec[i64]()
    b: vec[i64] = vec[i64]()
    for i in range(n):
        a, b = append(a, i), append(b, i)
    width: i64 = 1
    while width < n:
        lo: i64 = 0
        while lo < n:
            mid, hi = min(lo + width, n), min(lo + 2 * width, n)
            i, j, k = lo, mid, lo
            while i < mid and j < hi:
                p, q = a[i], a[j]
                if xs[q] < xs[p] or (xs[q] == xs[p] and (ys[q] < ys[p] or (ys[q] == ys[p] and zs[q] < zs[p]))):
                    b[k] = q
                    j += 1
                else:
                    b[k] = p
                    i += 1
                k += 1
            while i < mid:
                b[k] = a[i]
                i += 1
                k += 1
            while j < hi:
                b[k] = a[j]
                j += 1
                k += 1
            lo = hi
        a, b = b, a
        width *= 2
    return a


#: A gabled face: its corners and their wavefront times.
Polygon = tuple[list[Point], list[float]]


def _length(a: Point, b: Point) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    return math.sqrt(dx * dx + dy * dy)


def _gabled_faces(outline: Any, holes: Any = (), share: float = 1.0, clean: bool = False) \
        -> tuple[list[Ring], list[Polygon], dict[int, list[tuple[Point, float]]], float]:
    """The faces of a gabled roof on any footprint, before heights are given.

    Returns the skeleton's rings; each face as (points, t) polygons, t being the
    wavefront time (the distance from its edge) at each corner; the gables, edge
    index -> the points its wall's top passes between its corners, as (point, t); and
    the skeleton's highest t.

    A hip end is an edge whose skeleton face is a triangle. Its apex moves toward the
    edge by ``share`` of its distance, keeping its t, so the neighbouring faces reach
    the wall: all the way (1, a gable), or part of the way (a half-hip: the wall rises
    to ``share`` of the apex's height, and a small hip of the slopes' pitch runs on
    from its top to the ridge).
    """
    rings, faces, top = _faces(outline, holes, clean)
    edges = edges_of(rings)
    ends = [k for k in range(len(faces)) if len(faces[k]) == 3]
    # Each corner's two edges (within its own ring, holes included), for half-hips.
    ending_at: dict[Any, int] = {}
    starting_at: dict[Any, int] = {}
    if share < 1.0:
        ending_at = {e[1]: j for j, e in enumerate(edges)}
        starting_at = {e[0]: j for j, e in enumerate(edges)}
    # Corners are keyed by their exact values: the skeleton gives every face of a node
    # the same point. (Held as objects, not typed pairs: compiled, a typed pair would be
    # boxed afresh for every look-up and every list it goes into.)
    apex_users: dict[Any, list[int]] = {}
    for k in ends:
        apex_node: Any = faces[k][2]
        apex_users.setdefault(apex_node[0], []).append(k)
    moved: dict[Any, Any] = {}
    gables: dict[int, list[tuple[Point, float]]] = {}
    hips: list[Polygon] = []
    inserts: dict[tuple[Point, Point], tuple[Point, float]] = {}
    for apex, users in apex_users.items():
        if len(users) > 2:
            raise ShapeError("hip ends meet at one point (a pyramid): no ridge to gable")
        if len(users) == 2:  # a square-ish end: gable only one of the two, the shorter edge
            users = [min(users, key=lambda q: _length(edges[q][0], edges[q][1]))]
        k = users[0]
        a, b = edges[k]
        p, t_apex = faces[k][2]
        length = _length(a, b)
        dx, dy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
        along = (p[0] - a[0]) * dx + (p[1] - a[1]) * dy
        foot = (a[0] + dx * along, a[1] + dy * along)
        if share >= 1.0:
            moved[apex] = foot
            gables[k] = [(foot, t_apex)]
            continue
        moved[apex] = (p[0] + (foot[0] - p[0]) * share, p[1] + (foot[1] - p[1]) * share)
        # Where the wall's top meets the slopes either side: on the edge's line, at the
        # height the slope reaches there (t = share of the apex's).
        t_wall = share * t_apex
        side: list[Point] = []
        for neighbour, corner, sign in ((ending_at[a], a, 1.0), (starting_at[b], b, -1.0)):
            na, nb = edges[neighbour]
            nx, ny = nb[0] - na[0], nb[1] - na[1]
            sine = abs(dx * ny - dy * nx) / _length(na, nb)
            if sine < 1e-9:
                raise ShapeError("half-hip beside a straight corner")
            reach = sign * (t_wall / sine)  # t_wall from the neighbour's edge
            side.append((corner[0] + dx * reach, corner[1] + dy * reach))
        g_a, g_b = side
        if (g_b[0] - g_a[0]) * dx + (g_b[1] - g_a[1]) * dy <= 1e-9:
            raise ShapeError("the end is too narrow for a half-hip")
        gables[k] = [(g_a, t_wall), (g_b, t_wall)]
        hips.append(([g_a, g_b, moved[apex]], [t_wall, t_wall, t_apex]))
        inserts[(a, apex)] = (g_a, t_wall)
        inserts[(apex, b)] = (g_b, t_wall)
    polygons: list[Polygon] = []
    for k in range(len(faces)):
        ring: list[Any] = faces[k]
        if k in gables or len(ring) < 3:
            continue
        xy: list[Any] = []
        ts: list[Any] = []
        n = len(ring)
        for i in range(n):
            node = ring[i]
            p = node[0]
            xy.append(moved.get(p, p))
            ts.append(node[1])
            if inserts:  # (half-hips only)
                extra = inserts.get((p, ring[(i + 1) % n][0]))
                if extra is not None:  # the wall's top point between a corner and a moved apex
                    xy.append(extra[0])
                    ts.append(extra[1])
        polygons.append((xy, ts))
    return rings, polygons + hips, gables, top


def _split_at(a: Any, ta: float, b: Any, tb: float, level: float) -> Point:
    """The point where t = ``level`` on segment a-b (t linear along it). Computed from the
    lower endpoint, so the two faces sharing the segment get the same bits."""
    if (ta, a[0], a[1]) > (tb, b[0], b[1]):
        a, ta, b, tb = b, tb, a, ta
    f = (level - ta) / (tb - ta)
    return (a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f)


def _interp(x: float, xs: list[float], ys: list[float]) -> float:
    """``np.interp(x, xs, ys)`` for one value, in its very arithmetic (so the same bits),
    without an array round trip: a round roof calls this for every corner."""
    if x <= xs[0]:
        return ys[0]
    last = len(xs) - 1
    if x >= xs[last]:
        return ys[last]
    j = 0
    while xs[j + 1] <= x:
        j += 1
    if x == xs[j]:
        return ys[j]
    slope = (ys[j + 1] - ys[j]) / (xs[j + 1] - xs[j])
    return slope * (x - xs[j]) + ys[j]


def _profiled(outline: Any, eave: float, height: float, holes, profile, clean: bool = False) -> Roof:
    """A gabled roof on any footprint whose slopes follow ``profile``: (share of the way
    in to the highest ridge, share of the height) pairs from (0, 0) to (1, 1).

    The gabled roof's faces are cut into bands at the profile's breaks (lines parallel
    to their eaves), each band a plane; gables follow the profile too. Wings narrower
    than the widest stop lower on the profile, as their gabled ridges stop lower.
    """
    rings, polygons, gables, top = _gabled_faces(outline, holes, clean=clean)
    shares = [float(s) for s, _ in profile]
    heights = [float(z) for _, z in profile]
    levels = [s * top for s in shares[1:-1]]

    def z_of(t: float) -> float:
        return eave + height * _interp(t / top, shares, heights)

    bounds = [0.0, *levels, top]
    tris: list[Tri] = []
    for xy, t in polygons:
        for tri in _face_triangles(xy, t):  # (x, y, t) triangles, counter-clockwise from above
            corners = [((tri[i][0], tri[i][1]), tri[i][2]) for i in range(3)]
            ts = [c[1] for c in corners]
            for lo, hi in zip(bounds[:-1], bounds[1:]):
                if hi < min(ts) or lo > max(ts):
                    continue
                # The triangle's part with lo <= t <= hi, walked along its edges. Each
                # crossing is computed on the triangle's own edge, so the face beside it
                # (and a gable's top) gets the very same point.
                piece = []
                for i in range(3):
                    (p, tp), (q, tq) = corners[i], corners[(i + 1) % 3]
                    if lo <= tp <= hi:
                        piece.append((p, tp))
                    crossings = sorted((lv for lv in (lo, hi) if min(tp, tq) < lv < max(tp, tq)),
                                       reverse=tq < tp)
                    piece += [(_split_at(p, tp, q, tq, lv), lv) for lv in crossings]
                if len(piece) >= 3:
                    pts = [(p[0], p[1], z_of(pt)) for p, pt in piece]
                    for k in range(1, len(pts) - 1):
                        a, b, c = pts[0], pts[k], pts[k + 1]
                        if abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) > 1e-14:
                            tris.append((a, b, c))
    tops = _flat_tops(rings[0], eave, rings[1:])
    for k, ((foot, t_foot),) in gables.items():
        start, end = tops[k][0][:2], tops[k][1][:2]
        inner = [lv for lv in levels if lv < t_foot]
        rise = [(*_split_at(start, 0.0, foot, t_foot, lv), z_of(lv)) for lv in inner]
        fall = [(*_split_at(foot, t_foot, end, 0.0, lv), z_of(lv)) for lv in reversed(inner)]
        tops[k] = [tops[k][0], *rise, (foot[0], foot[1], z_of(t_foot)), *fall, tops[k][1]]
    if not tris:
        raise ShapeError("no roof faces")
    return _closed(Roof(tris, tops, eave + height))


def pyramidal(outline: Any, eave: float, height: float, holes=()) -> Roof:
    """All faces meet at one apex above the centroid (the footprint must be star-shaped around it)."""
    cx, cy = _star_centre(outline)
    ring = _ring(outline)
    n = len(ring)
    apex = (cx, cy, eave + height)
    tris = [((*ring[i], eave), (*ring[(i + 1) % n], eave), apex) for i in range(n)]
    return Roof(tris, _flat_tops(ring, eave), eave + height)


def _centroid(outline: Any) -> Point:
    ring = _ring(outline)
    n = len(ring)
    twice_area = sx = sy = 0.0
    for i in range(n):
        (x, y), (xn, yn) = ring[i], ring[(i + 1) % n]
        cross = x * yn - xn * y
        twice_area += cross
        sx += (x + xn) * cross
        sy += (y + yn) * cross
    return (sx / (3 * twice_area), sy / (3 * twice_area))


def _star_centre(outline: Any) -> Point:
    """The centroid, when every edge sees it on its inner side (else ShapeError)."""
    cx, cy = _centroid(outline)
    ring = _ring(outline)
    n = len(ring)
    for i in range(n):
        (ax, ay), (bx, by) = ring[i], ring[(i + 1) % n]
        if (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) <= 1e-9:
            raise ShapeError("the footprint is not star-shaped around its centroid")
    return (cx, cy)


def _lofted(outline: Any, eave: float, height: float, holes, profile, shape: str) -> Roof:
    """Rings of the outline scaled about its centroid, stacked up to an apex.

    ``profile`` lists (height share, scale) from the eaves (0, 1) to the top (1, 0);
    the footprint must be star-shaped around its centroid.
    """
    cx, cy = _star_centre(outline)
    ring = _ring(outline)
    n = len(ring)
    rings: list[list[P3]] = []
    for share, scale in profile[:-1]:
        z, f = eave + height * float(share), float(scale)
        # At scale 1 the corners themselves, so the lowest ring meets the walls' tops exactly.
        rings.append([(x, y, z) if f == 1.0 else (cx + (x - cx) * f, cy + (y - cy) * f, z) for x, y in ring])
    apex = (cx, cy, eave + height)
    tris: list[Tri] = []
    for lower, upper in zip(rings[:-1], rings[1:]):
        for i in range(n):
            j = (i + 1) % n
            tris += [(lower[i], lower[j], upper[j]), (lower[i], upper[j], upper[i])]
    top = rings[-1]
    tris += [(top[i], top[(i + 1) % n], apex) for i in range(n)]
    return Roof(tris, _flat_tops(ring, eave), eave + height)


def dome(outline: Any, eave: float, height: float, holes=()) -> Roof:
    """A dome: a quarter circle in profile."""
    angles = np.linspace(0, np.pi / 2, 9)
    return _lofted(outline, eave, height, holes, list(zip(np.sin(angles), np.cos(angles))), "dome")


def onion(outline: Any, eave: float, height: float, holes=()) -> Roof:
    """An onion dome: it swells past the walls, then draws to a point."""
    profile = [(0.0, 1.0), (0.12, 1.16), (0.3, 1.24), (0.48, 1.12), (0.63, 0.82), (0.78, 0.45), (0.9, 0.18),
               (1.0, 0.0)]
    return _lofted(outline, eave, height, holes, profile, "onion")


def _upward(tris: list[Any]) -> list[Any]:
    """Triangles wound so that they face up (every roof face here does)."""
    out: list[Any] = []
    for t in tris:
        a, b, c = t
        cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        out.append(t if cross >= 0 else (a, c, b))
    return out


def _rectangle(outline: Any, holes: Any, shape: str, across: bool = False) -> tuple[int, list[Point]]:
    """Corners a, b, c, d with a-b a short side (a long one when ``across``), counter-clockwise,
    for rectangle-only shapes: their ridge runs from a-b to c-d."""
    if not _rectangular(outline, holes):
        raise ShapeError(f"{shape} roofs need a rectangular footprint")
    ring = _ring(outline)
    k = 0 if _length(ring[0], ring[1]) <= _length(ring[1], ring[2]) else 1
    if across:
        k = 1 - k
    return k, [ring[(k + i) % 4] for i in range(4)]


def _along(p: Point, q: Point, s: float) -> Point:
    """The point ``s`` of the way from p to q; the corners themselves at the ends (p + (q - p)
    need not be q)."""
    if s == 0:
        return p
    if s == 1:
        return q
    return (p[0] + (q[0] - p[0]) * s, p[1] + (q[1] - p[1]) * s)


def _vault(outline: Any, eave: float, height: float, holes: Any, shape: str, profile: list[tuple[float, float]],
           across: bool = False) -> Roof:
    """A roof whose cross-section ``profile`` (share across the short side, share of the
    height) runs the length of a rectangle (its width when ``across``), with gable walls at both ends."""
    k, (a, b, c, d) = _rectangle(outline, holes, shape, across)
    arc_ab: list[P3] = [(*_along(a, b, s), eave + height * z) for s, z in profile]
    arc_dc: list[P3] = [(*_along(d, c, s), eave + height * z) for s, z in profile]
    tris: list[Tri] = []
    for i in range(len(profile) - 1):
        p0, p1, q0, q1 = arc_ab[i], arc_ab[i + 1], arc_dc[i], arc_dc[i + 1]
        tris += [(p0, p1, q0), (q0, p1, q1)]
    tops = _flat_tops(outline, eave)
    tops[k % 4] = list(arc_ab)  # the end over a-b, from a to b
    tops[(k + 2) % 4] = arc_dc[::-1]  # over c-d, from c to d
    return Roof(_upward(tris), tops, eave + height * max(z for _, z in profile))


def _rectangular(outline: Any, holes: Any) -> bool:
    """Whether the footprint is a rectangle without courtyards (closed-form roofs)."""
    if len(holes) or len(outline) != 4:
        return False
    ring = _ring(outline)
    sides = [(ring[(i + 1) % 4][0] - ring[i][0], ring[(i + 1) % 4][1] - ring[i][1]) for i in range(4)]
    for i in range(4):
        (ux, uy), (vx, vy) = sides[i], sides[(i + 1) % 4]
        if abs(ux * vx + uy * vy) > 1e-6 * (ux * ux + uy * uy):
            return False
    return True


def round_roof(outline: Any, eave: float, height: float, holes=(), segments: int = 10,
               across: bool = False, clean: bool = False) -> Roof:
    """A barrel vault (OSM roof:shape=round): along the longer side of a rectangle, and on
    other footprints over each wing of their gabled roof."""
    angles = np.linspace(0.0, np.pi, segments + 1)
    if _rectangular(outline, holes):
        return _vault(outline, eave, height, holes, "round", list(zip((1 - np.cos(angles)) / 2, np.sin(angles))),
                      across)
    half = angles[: segments // 2 + 1]
    return _profiled(outline, eave, height, holes, list(zip(1 - np.cos(half), np.sin(half))), clean)


#: The gambrel's cross-section: the lower slope takes 68% of the height in 36% of the run.
_GAMBREL = [(0.0, 0.0), (0.36, 0.68), (1.0, 1.0)]


def gambrel(outline: Any, eave: float, height: float, holes=(), across: bool = False, clean: bool = False) -> Roof:
    """Two slopes a side, the lower steep: a barn roof along the longer side of a rectangle,
    and on other footprints over each wing of their gabled roof."""
    if _rectangular(outline, holes):
        half = [(s / 2, z) for s, z in _GAMBREL]
        return _vault(outline, eave, height, holes, "gambrel", half + [(1 - s, z) for s, z in half[-2::-1]], across)
    return _profiled(outline, eave, height, holes, _GAMBREL, clean)


def saltbox(outline: Any, eave: float, height: float, holes=(), across: bool = False) -> Roof:
    """A gabled roof whose ridge stands off-centre: one slope short and steep, one long."""
    return _vault(outline, eave, height, holes, "saltbox", [(0.0, 0.0), (0.35, 1.0), (1.0, 0.0)], across)


def half_hipped(outline: Any, eave: float, height: float, holes=(), gable_share: float = 0.5,
                across: bool = False, clean: bool = False) -> Roof:
    """A gabled roof whose gables stop at ``gable_share`` of the height, with small hips
    above at the slopes' pitch: in closed form on a rectangle, and from the skeleton on
    other footprints (each wing's end half-hipped)."""
    if not _rectangular(outline, holes):
        return _skeleton_gabled(outline, eave, height, holes, gable_share, clean)
    k, corners = _rectangle(outline, holes, "half-hipped", across)
    a, b, c, d = (np.array(p, dtype=np.float64) for p in corners)
    width, length = float(np.linalg.norm(b - a)), float(np.linalg.norm(c - b))
    ey, ex = (b - a) / width, (c - b) / length
    run = (width / 2) * (1 - gable_share)  # the hips keep the long slopes' pitch
    if 2 * run >= length:
        raise ShapeError("too short for half-hips")

    def at(x, y, z):
        return np.array([*(a + ex * x + ey * y), eave + height * z])

    y1 = (width / 2) * gable_share
    # The corners as given, not rebuilt from the axes: the walls meet them exactly.
    A, B, C, D = (np.array([*p, eave]) for p in (a, b, c, d))
    p1, p2 = at(0, y1, gable_share), at(0, width - y1, gable_share)
    q1, q2 = at(length, y1, gable_share), at(length, width - y1, gable_share)
    r1, r2 = at(run, width / 2, 1.0), at(length - run, width / 2, 1.0)
    tris = [np.array([A, D, q1]), np.array([A, q1, r2]), np.array([A, r2, r1]), np.array([A, r1, p1]),
            np.array([C, B, p2]), np.array([C, p2, r1]), np.array([C, r1, r2]), np.array([C, r2, q2]),
            np.array([p1, r1, p2]), np.array([q2, r2, q1])]
    tops = _flat_tops(outline, eave)
    tops[k % 4] = [A, p1, p2, B]
    tops[(k + 2) % 4] = [C, q2, q1, D]
    return Roof(_upward(tris), tops, eave + height)


def _is_convex(outline: Any) -> bool:
    d = np.roll(outline, -1, axis=0) - outline
    cross = d[:, 0] * np.roll(d[:, 1], -1) - d[:, 1] * np.roll(d[:, 0], -1)
    return bool((cross > -1e-12).all())


def _cross(outline: Any, eave: float, height: float, hips: bool) -> Roof:
    """Ridges from the centre to every edge, with a gable (or a hip) at each end.

    For convex footprints; on footprints with inner corners the skeleton roofs
    already cross (``gabled`` and ``hipped`` give the cross forms there).
    """
    outline = np.asarray(outline, dtype=np.float64)
    n = len(outline)
    c = outline.mean(axis=0)
    centre = np.array([*c, eave + height])
    inset = 0.0
    if hips:  # hip ends set in by a third of the centre's distance to the nearest edge
        gaps = []
        for i in range(n):
            e = outline[(i + 1) % n] - outline[i]
            normal = np.array([-e[1], e[0]]) / np.linalg.norm(e)
            gaps.append(abs(float(np.dot(c - outline[i], normal))))
        inset = 0.35 * min(gaps)
    tris, tops = [], _flat_tops(outline, eave)
    for i in range(n):
        a, b = outline[i], outline[(i + 1) % n]
        m = (a + b) / 2
        d = (b - a) / np.linalg.norm(b - a)
        normal = np.array([-d[1], d[0]])
        top = np.array([*(m + normal * inset), eave + height])
        A, B = np.array([*a, eave]), np.array([*b, eave])
        tris += [np.array([A, top, centre]), np.array([top, B, centre])]
        if hips:
            tris.append(np.array([A, B, top]))
        else:
            tops[i] = [A, top, B]
    return Roof(tris, tops, eave + height)


def cross_gabled(outline: Any, eave: float, height: float, holes=(), clean: bool = False) -> Roof:
    return _cross(outline, eave, height, hips=False) if _is_convex(outline) else \
        gabled(outline, eave, height, clean=clean)


def cross_hipped(outline: Any, eave: float, height: float, holes=(), clean: bool = False) -> Roof:
    return _cross(outline, eave, height, hips=True) if _is_convex(outline) else \
        hipped(outline, eave, height, clean=clean)


def mansard(outline: Any, eave: float, height: float, holes=(), lower_share: float = 0.7,
            clean: bool = False) -> Roof:
    """A steep lower slope up to a break line set in from the walls, then a low hipped top."""
    rings, faces, slope = _skeleton(outline, eave, height, clean=clean)
    pts = rings[0]
    first_event = min(t for ring in faces for _, t in ring if t > 0)
    inset = min(0.6 * first_event, 0.25 * max(t for ring in faces for _, t in ring))
    n = len(pts)
    normals: list[Point] = []
    for i in range(n):
        (ax, ay), (bx, by) = pts[i], pts[(i + 1) % n]
        size = _length(pts[i], pts[(i + 1) % n])
        normals.append((-(by - ay) / size, (bx - ax) / size))
    inner: list[Point] = []
    for i in range(n):  # the wavefront at time ``inset``: each vertex along its bisector
        (nax, nay), (nbx, nby) = normals[i - 1], normals[i]
        det = nax * nby - nay * nbx
        vx, vy = ((nby - nay) / det, (nax - nbx) / det) if abs(det) > 1e-12 else (nax, nay)
        inner.append((pts[i][0] + vx * inset, pts[i][1] + vy * inset))
    z_break = eave + lower_share * height
    tris: list[Any] = []
    for i in range(n):
        j = (i + 1) % n
        A, B = (*pts[i], eave), (*pts[j], eave)
        C, D = (*inner[j], z_break), (*inner[i], z_break)
        tris += [(A, B, C), (A, C, D)]
    upper = hipped(inner, z_break, height * (1 - lower_share))
    return Roof(tris + upper.triangles, _flat_tops(pts, eave), eave + height)

