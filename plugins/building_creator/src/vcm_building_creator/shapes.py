"""Roof shapes on a footprint, as 3D triangles and wall tops: the builders the roof
registry (:mod:`vcm_building_creator.roofs`) names.

Every builder takes a :class:`RoofSite` (the counter-clockwise outline, its
courtyards, the eave height, the roof's height and its orientation) and returns a
:class:`Roof`: the roof's triangles, and for each outline edge the polyline its
wall's top follows (more than two points where a gable rises above the eaves).
Walls built to those tops, a floor and the roof close a watertight solid. A builder
raises :class:`ShapeError` where the footprint does not take its shape.

Tolerances come from :mod:`vcm_building_creator.kernel`; comments marked "speed:"
name a trick that ``docs/speed.md`` explains.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Final

import mapbox_earcut
import numpy as np
from librt.vecs import append, vec
from mypy_extensions import i64

from vcm_building_creator.kernel import (
    FLAT_CORNER_M2,
    NEGLIGIBLE,
    NO_AREA_M2,
    PARALLEL_SINE,
    RIGHT_ANGLE_COS,
    SAME_PLACE_M,
    SLIVER_M2,
    same_place_xy,
    twice_area,
)
from vcm_building_creator.skeleton import (
    Face,
    Point,
    Ring,
    SkeletonError,
    clean_rings,
    edges_of,
    points_of,
    ring_faces,
)
from vcm_building_creator.speed import each_twice, number_points

P3 = tuple[float, float, float]
Tri = tuple[P3, P3, P3]


class ShapeError(ValueError):
    """This shape cannot be built on this footprint (the caller falls back)."""


@dataclass(frozen=True)
class RoofSite:
    """What a roof builder is given: where the roof goes and which way it looks."""

    #: the outline, counter-clockwise, as (x, y) pairs
    outline: Ring
    #: the height of the eaves, where the walls end
    eave: float
    #: the roof's height above the eaves
    height: float
    #: the courtyards' rings, clockwise
    holes: list[Ring] = field(default_factory=list)
    #: OSM roof:orientation=across: a ridge along the short side (orientable shapes)
    across: bool = False
    #: OSM roof:direction: the way the roof faces, clockwise from north (directed shapes)
    direction_deg: float | None = None
    #: the rings are cleaned already (as ``skeleton.clean_rings`` gives them)
    clean: bool = False


@dataclass
class Roof:
    """A built roof. Points are (x, y, z) tuples or arrays: the skeleton roofs, most of a
    city, are built in plain floats; the rarer shapes in numpy."""

    #: each three points, counter-clockwise from above
    triangles: list[Any] = field(default_factory=list)
    #: per outline edge (then per hole edge): the points of its wall's top, start to end
    tops: list[list[Any]] = field(default_factory=list)
    #: the height of the roof's top
    ridge_z: float = 0.0


#: Polygons up to this many corners (without holes) are ear-clipped here, not by mapbox.
_EAR_CLIP_MAX: Final = 24


def _ear_clip(xy: list[Point]) -> list[tuple[int, int, int]] | None:
    """Triangles (indices into ``xy``) of a small simple polygon, counter-clockwise, by ear
    clipping; None where a corner is flat or repeated, or no ear is found (mapbox earcut
    then takes the polygon).

    Every building's floor is one such polygon (speed: ear clipping small floors). An
    ear is a convex corner whose triangle holds no other corner, not even on its sides
    (to :data:`~vcm_building_creator.kernel.FLAT_CORNER_M2`), so no cut runs through a
    corner.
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
        if abs((xs[i] - xs[a]) * (ys[c] - ys[a]) - (ys[i] - ys[a]) * (xs[c] - xs[a])) <= FLAT_CORNER_M2:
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
            if sign * ((bx - ax) * (cy - ay) - (by - ay) * (cx - ax)) > FLAT_CORNER_M2:
                inside = False
                for q in left:
                    if q == ia or q == ib or q == ic:
                        continue
                    px, py = xs[q], ys[q]
                    if sign * ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) >= -FLAT_CORNER_M2 and \
                            sign * ((cx - bx) * (py - by) - (cy - by) * (px - bx)) >= -FLAT_CORNER_M2 and \
                            sign * ((ax - cx) * (py - cy) - (ay - cy) * (px - cx)) >= -FLAT_CORNER_M2:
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
    if sign * ((xs[ib] - xs[ia]) * (ys[ic] - ys[ia]) - (ys[ib] - ys[ia]) * (xs[ic] - xs[ia])) <= FLAT_CORNER_M2:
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
    # speed: an unboxed vector, then one copy (earcut wants a writable array)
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
        cross = twice_area(ax, ay, bx, by, cx, cy)
        slivers = slivers or abs(cross) <= SLIVER_M2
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


def _with_holes(outline: Ring, holes: Sequence[Ring]) -> tuple[list[Point], list[int]]:
    rings = [_ring(outline), *(_ring(h) for h in holes)]
    ends = []
    total = 0
    joined: list[Any] = []
    for ring in rings:
        total += len(ring)
        ends.append(total)
        joined.extend(ring)  # speed: the points as held, not boxed afresh
    return joined, ends


def _ring(points: Any) -> Ring:
    """An outline (a list of points or an array) as a list of (x, y) floats."""
    if isinstance(points, list) and (not points or isinstance(points[0], tuple)):
        return points
    return points_of(points)


def _flat_tops(outline: Ring, z: float, holes: Sequence[Ring] = ()) -> list[list[Any]]:
    """Wall tops at ``z`` for every edge, outline first, then each hole."""
    tops: list[list[Any]] = []
    for ring in [_ring(outline), *(_ring(h) for h in holes)]:
        m = len(ring)
        for i in range(m):
            ax, ay = ring[i]  # speed: a pair at a time
            bx, by = ring[(i + 1) % m]
            tops.append([(ax, ay, z), (bx, by, z)])
    return tops


def flat(site: RoofSite) -> Roof:
    """A flat top at the eaves, over courtyards too."""
    outline, eave, holes = site.outline, site.eave, site.holes
    xy, ends = _with_holes(outline, holes)
    pts = [(x, y, eave) for x, y in xy]
    return Roof([(pts[a], pts[b], pts[c]) for a, b, c in _flat_triangles(xy, ends)], _flat_tops(outline, eave, holes),
                eave)


def shed(site: RoofSite) -> Roof:
    """A single sloped plane, lowest along the longest edge (or falling towards the site's
    ``direction_deg``)."""
    outline, eave, height, holes, direction_deg = site.outline, site.eave, site.height, site.holes, site.direction_deg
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
    span = max(max(up) - lo, SAME_PLACE_M)
    xy, ends = _with_holes(outline, holes)
    pts = [(x, y, eave + height * ((-x * down[0] - y * down[1]) - lo) / span) for x, y in xy]
    tops: list[list[Any]] = []
    at = 0
    for end in ends:  # each ring's edges, the outline's first
        for i in range(at, end):
            tops.append([pts[i], pts[i + 1 if i + 1 < end else at]])
        at = end
    return Roof([(pts[a], pts[b], pts[c]) for a, b, c in _flat_triangles(xy, ends)], tops, max(p[2] for p in pts))


def _faces(outline: Ring, holes: Sequence[Ring], clean: bool) -> tuple[list[Ring], list[Face], float]:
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


def _skeleton(outline: Ring, eave: float, height: float, holes: Sequence[Ring],
              clean: bool = False) -> tuple[list[Ring], list[Face], float]:
    rings, faces, top = _faces(outline, holes, clean)
    return rings, faces, height / top


def _face_triangles(xy: list[Point], ring_z: list[float]) -> list[Any]:
    """Triangles (counter-clockwise from above) of one roof face, three (x, y, z) corners
    each: the face's corner objects, shared (speed: not boxed afresh)."""
    n = len(xy)
    xs: vec[float] = vec[float]()
    ys: vec[float] = vec[float]()
    pts: list[Any] = []
    for i in range(n):
        x, y = xy[i]
        xs, ys = append(xs, x), append(ys, y)
        pts.append((x, y, ring_z[i]))
    # Most skeleton faces are convex (hip ends, the slopes of rectangles and L shapes):
    # a fan does for them what earcut does (speed: fans before earcut).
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
    if lowest >= -SLIVER_M2 and highest > NO_AREA_M2:
        # Fanned from a corner where the ring runs straight on (if there is one), no fan
        # triangle lies along a side; fanned from beside it, one would, with no area,
        # and the face would need it to close.
        apex = 0
        for i in range(n):
            if abs(crosses[i]) <= NO_AREA_M2:
                apex = (i + 1) % n
                break
        fan: list[Any] = []
        for k in range(1, n - 1):
            fan.append((pts[apex], pts[(apex + k) % n], pts[(apex + k + 1) % n]))
        return fan
    return [(pts[a], pts[b], pts[c]) for a, b, c in _earcut(xy)]


def hipped(site: RoofSite) -> Roof:
    """A slope up from every edge, along the straight skeleton's faces."""
    eave, height = site.eave, site.height
    rings, faces, slope = _skeleton(site.outline, eave, height, site.holes, site.clean)
    tris: list[Tri] = []
    for ring in faces:
        if len(ring) >= 3:
            nodes: list[Any] = ring  # speed: the nodes' points as held, not boxed afresh
            tris += _face_triangles([node[0] for node in nodes], [eave + slope * t for _, t in ring])
    # Checked as the gabled roofs are: where near-antiparallel edges meet in one event
    # (a T whose stem is as wide as its bar is deep), a wavefront corner can shoot off
    # along the ridge and leave it open; the building then falls back, counted.
    return _closed(Roof(tris, _flat_tops(rings[0], eave, rings[1:]), eave + height))


def gabled(site: RoofSite) -> Roof:
    """Hipped, with each hip-end triangle turned into a vertical gable above its edge.

    A hip end is an edge whose skeleton face is a triangle; its apex moves out onto
    the edge's line at the same height, so the neighbouring faces reach the gable.
    On a rectangle this is the classic gabled roof, on L, T and U footprints the
    cross-gabled one. ``across`` (OSM ``roof:orientation=across``) turns the ridge of
    a rectangle's roof to run along its short side.
    """
    outline, eave, height, holes = site.outline, site.eave, site.height, site.holes
    if _rectangular(outline, holes):
        # The skeleton's roof in closed form, which ``across`` can turn (speed: closed forms).
        return _vault(outline, eave, height, holes, "gabled", [(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)], site.across)
    return _skeleton_gabled(outline, eave, height, holes, 1.0, site.clean)


def _skeleton_gabled(outline: Ring, eave: float, height: float, holes: list[Ring], share: float,
                     clean: bool = False) -> Roof:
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
            x, y = point  # speed: a pair at a time
            wall_top.append((x, y, eave + slope * t_point))
        tops[k] = [*wall_top, tops[k][1]]
    return _closed(Roof(tris, tops, eave + height))


def _closed(roof: Roof) -> Roof:
    """``roof`` if its faces and wall tops close up (every edge met exactly twice), else
    ShapeError. Moving hip apexes out to gables can leave a face short of a corner where
    skeleton events coincide; the building then falls back to hipped, checked the same
    way, and to a flat top where that does not close either."""
    if not each_twice(_edge_keys(roof)):
        raise ShapeError("the roof does not close over this footprint's skeleton")  # the fallback names the shape
    return roof


def _edge_keys(roof: Roof) -> list[int]:
    """One number per edge of the roof's triangles and wall tops, equal for edges between
    the same two corners: corners are the same where their coordinates are (ties, not a
    tolerance; -0.0 == 0.0), and an edge between corners a < b is a * count + b
    (speed: sort, don't hash)."""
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
    number = number_points(xs, ys, zs)
    keys: list[int] = []
    for e in range(0, len(ends), 2):
        a, b = number[ends[e]], number[ends[e + 1]]
        keys.append(a * n + b if a < b else b * n + a)
    return keys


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


#: A gabled face: its corners and their wavefront times.
Polygon = tuple[list[Point], list[float]]


def _length(a: Point, b: Point) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    return math.sqrt(dx * dx + dy * dy)


def _gabled_faces(outline: Ring, holes: list[Ring], share: float = 1.0, clean: bool = False) \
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
    gabled_end = _GabledEnds(edges, share)
    for k in _hip_ends(faces, edges):
        gabled_end.add(k, faces[k][2])
    return rings, _moved_faces(faces, gabled_end) + gabled_end.hips, gabled_end.gables, top


def _hip_ends(faces: list[Face], edges: list[tuple[Point, Point]]) -> list[int]:
    """The edges to gable: those whose face is a triangle, one a ridge end (the shorter
    where two share an apex), none where more meet at one (a pyramid: no ridge)."""
    # Apexes are keyed by their exact values: the skeleton gives every face of a node the
    # same point (speed: held as objects, not boxed afresh).
    by_apex: dict[Any, list[int]] = {}
    for k in range(len(faces)):
        if len(faces[k]) == 3:
            apex_node: Any = faces[k][2]
            by_apex.setdefault(apex_node[0], []).append(k)
    ends: list[int] = []
    for users in by_apex.values():
        if len(users) > 2:
            raise ShapeError("hip ends meet at one point (a pyramid): no ridge to gable")
        ends.append(min(users, key=lambda q: _length(edges[q][0], edges[q][1])))
    return ends


class _GabledEnds:
    """The hip ends turned into gables (or half-hips): where each apex moves, the points
    each gable wall's top passes, and a half-hip's small hip faces."""

    def __init__(self, edges: list[tuple[Point, Point]], share: float) -> None:
        self.edges = edges
        self.share = share
        self.moved: dict[Any, Any] = {}  # apex -> where it moves
        self.gables: dict[int, list[tuple[Point, float]]] = {}  # edge -> its wall top's points, with t
        self.hips: list[Polygon] = []  # a half-hip's small hip faces
        self.inserts: dict[tuple[Any, Any], tuple[Point, float]] = {}  # (corner, apex) -> the point between
        self.ending_at: dict[Any, int] = {}  # corner -> the edge that ends there (half-hips only)
        self.starting_at: dict[Any, int] = {}
        if share < 1.0:
            self.ending_at = {e[1]: j for j, e in enumerate(edges)}
            self.starting_at = {e[0]: j for j, e in enumerate(edges)}

    def add(self, k: int, apex_node: Any) -> None:
        """Gable edge ``k``, whose face's apex is ``apex_node`` (point, t)."""
        a, b = self.edges[k]
        apex, t_apex = apex_node
        length = _length(a, b)
        dx, dy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
        along = (apex[0] - a[0]) * dx + (apex[1] - a[1]) * dy
        foot = (a[0] + dx * along, a[1] + dy * along)  # the apex seen square onto the edge
        if self.share >= 1.0:
            self.moved[apex] = foot
            self.gables[k] = [(foot, t_apex)]
            return
        share = self.share
        moved = (apex[0] + (foot[0] - apex[0]) * share, apex[1] + (foot[1] - apex[1]) * share)
        self.moved[apex] = moved
        # Where the wall's top meets the slopes either side: on the edge's line, at the
        # height the slope reaches there (t = share of the apex's).
        t_wall = share * t_apex
        g_a = self._wall_corner(self.ending_at[a], a, dx, dy, t_wall)
        g_b = self._wall_corner(self.starting_at[b], b, -dx, -dy, t_wall)
        if (g_b[0] - g_a[0]) * dx + (g_b[1] - g_a[1]) * dy <= SAME_PLACE_M:
            raise ShapeError("the end is too narrow for a half-hip")
        self.gables[k] = [(g_a, t_wall), (g_b, t_wall)]
        self.hips.append(([g_a, g_b, moved], [t_wall, t_wall, t_apex]))
        self.inserts[(a, apex)] = (g_a, t_wall)
        self.inserts[(apex, b)] = (g_b, t_wall)

    def _wall_corner(self, neighbour: int, corner: Point, dx: float, dy: float, t_wall: float) -> Point:
        """The point from ``corner`` along (dx, dy) that is ``t_wall`` from the neighbouring
        edge's line: where a half-hip's wall top meets that slope."""
        na, nb = self.edges[neighbour]
        nx, ny = nb[0] - na[0], nb[1] - na[1]
        sine = abs(dx * ny - dy * nx) / _length(na, nb)
        if sine < NEGLIGIBLE:
            raise ShapeError("half-hip beside a straight corner")
        reach = t_wall / sine
        return (corner[0] + dx * reach, corner[1] + dy * reach)


def _moved_faces(faces: list[Face], ends: _GabledEnds) -> list[Polygon]:
    """The faces that are not gabled away, with their apexes moved (and a half-hip's wall
    top points put in between a corner and a moved apex)."""
    polygons: list[Polygon] = []
    for k in range(len(faces)):
        ring: list[Any] = faces[k]
        if k in ends.gables or len(ring) < 3:
            continue
        xy: list[Any] = []
        ts: list[Any] = []
        n = len(ring)
        for i in range(n):
            node = ring[i]
            p = node[0]
            xy.append(ends.moved.get(p, p))
            ts.append(node[1])
            if ends.inserts:
                extra = ends.inserts.get((p, ring[(i + 1) % n][0]))
                if extra is not None:
                    xy.append(extra[0])
                    ts.append(extra[1])
        polygons.append((xy, ts))
    return polygons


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


def _profiled(outline: Ring, eave: float, height: float, holes: list[Ring], profile: list[tuple[float, float]],
              clean: bool = False) -> Roof:
    """A gabled roof on any footprint whose slopes follow ``profile``: (share of the way
    in to the highest ridge, share of the height) pairs from (0, 0) to (1, 1).

    The gabled roof's faces are cut into bands at the profile's breaks (lines parallel
    to their eaves), each band a plane; gables follow the profile too. Wings narrower
    than the widest stop lower on the profile, as their gabled ridges stop lower.
    """
    rings, polygons, gables, top = _gabled_faces(outline, holes, 1.0, clean)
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
                        if abs(twice_area(a[0], a[1], b[0], b[1], c[0], c[1])) > NO_AREA_M2:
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


def pyramidal(site: RoofSite) -> Roof:
    """All faces meet at one apex above the centroid (the footprint must be star-shaped around it)."""
    outline, eave, height = site.outline, site.eave, site.height
    cx, cy = _star_centre(outline)
    ring = _ring(outline)
    n = len(ring)
    apex = (cx, cy, eave + height)
    tris = [((*ring[i], eave), (*ring[(i + 1) % n], eave), apex) for i in range(n)]
    return Roof(tris, _flat_tops(ring, eave), eave + height)


def _centroid(outline: Ring) -> Point:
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


def _star_centre(outline: Ring) -> Point:
    """The centroid, when every edge sees it on its inner side (else ShapeError)."""
    cx, cy = _centroid(outline)
    ring = _ring(outline)
    n = len(ring)
    for i in range(n):
        (ax, ay), (bx, by) = ring[i], ring[(i + 1) % n]
        if twice_area(ax, ay, bx, by, cx, cy) <= FLAT_CORNER_M2:
            raise ShapeError("the footprint is not star-shaped around its centroid")
    return (cx, cy)


def _lofted(outline: Ring, eave: float, height: float, profile: list[tuple[float, float]]) -> Roof:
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


def dome(site: RoofSite) -> Roof:
    """A dome: a quarter circle in profile."""
    angles = np.linspace(0, np.pi / 2, 9)
    return _lofted(site.outline, site.eave, site.height, list(zip(np.sin(angles), np.cos(angles))))


#: The onion dome's profile: (height share, scale) pairs.
_ONION = [(0.0, 1.0), (0.12, 1.16), (0.3, 1.24), (0.48, 1.12), (0.63, 0.82), (0.78, 0.45), (0.9, 0.18), (1.0, 0.0)]


def onion(site: RoofSite) -> Roof:
    """An onion dome: it swells past the walls, then draws to a point."""
    return _lofted(site.outline, site.eave, site.height, _ONION)


def _upward(tris: list[Any]) -> list[Any]:
    """Triangles wound so that they face up (every roof face here does)."""
    out: list[Any] = []
    for t in tris:
        a, b, c = t
        cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        out.append(t if cross >= 0 else (a, c, b))
    return out


def _rectangle(outline: Ring, holes: Sequence[Ring], shape: str, across: bool = False) -> tuple[int, list[Point]]:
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


def _vault(outline: Ring, eave: float, height: float, holes: Sequence[Ring], shape: str,
           profile: list[tuple[float, float]], across: bool = False) -> Roof:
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


def _rectangular(outline: Ring, holes: Sequence[Ring]) -> bool:
    """Whether the footprint is a rectangle without courtyards (closed-form roofs)."""
    if len(holes) or len(outline) != 4:
        return False
    ring = _ring(outline)
    sides = [(ring[(i + 1) % 4][0] - ring[i][0], ring[(i + 1) % 4][1] - ring[i][1]) for i in range(4)]
    for i in range(4):
        (ux, uy), (vx, vy) = sides[i], sides[(i + 1) % 4]
        if abs(ux * vx + uy * vy) > RIGHT_ANGLE_COS * (ux * ux + uy * uy):
            return False
    return True


#: Straight pieces a round roof's cross-section is made of.
ROUND_SEGMENTS: Final = 10


def round_roof(site: RoofSite) -> Roof:
    """A barrel vault (OSM roof:shape=round): along the longer side of a rectangle, and on
    other footprints over each wing of their gabled roof."""
    outline, eave, height, holes = site.outline, site.eave, site.height, site.holes
    angles = np.linspace(0.0, np.pi, ROUND_SEGMENTS + 1)
    if _rectangular(outline, holes):
        return _vault(outline, eave, height, holes, "round", list(zip((1 - np.cos(angles)) / 2, np.sin(angles))),
                      site.across)
    half = angles[: ROUND_SEGMENTS // 2 + 1]
    return _profiled(outline, eave, height, holes, list(zip(1 - np.cos(half), np.sin(half))), site.clean)


#: The gambrel's cross-section: the lower slope takes 68% of the height in 36% of the run.
_GAMBREL = [(0.0, 0.0), (0.36, 0.68), (1.0, 1.0)]


def gambrel(site: RoofSite) -> Roof:
    """Two slopes a side, the lower steep: a barn roof along the longer side of a rectangle,
    and on other footprints over each wing of their gabled roof."""
    outline, eave, height, holes = site.outline, site.eave, site.height, site.holes
    if _rectangular(outline, holes):
        half = [(s / 2, z) for s, z in _GAMBREL]
        return _vault(outline, eave, height, holes, "gambrel", half + [(1 - s, z) for s, z in half[-2::-1]],
                      site.across)
    return _profiled(outline, eave, height, holes, _GAMBREL, site.clean)


def saltbox(site: RoofSite) -> Roof:
    """A gabled roof whose ridge stands off-centre: one slope short and steep, one long."""
    return _vault(site.outline, site.eave, site.height, site.holes, "saltbox", [(0.0, 0.0), (0.35, 1.0), (1.0, 0.0)],
                  site.across)


#: The share of the roof's height a half-hipped roof's gables rise to.
HALF_HIP_GABLE_SHARE: Final = 0.5


def half_hipped(site: RoofSite) -> Roof:
    """A gabled roof whose gables stop at :data:`HALF_HIP_GABLE_SHARE` of the height, with
    small hips above at the slopes' pitch: in closed form on a rectangle, and from the
    skeleton on other footprints (each wing's end half-hipped)."""
    outline, eave, height, holes, gable_share = site.outline, site.eave, site.height, site.holes, HALF_HIP_GABLE_SHARE
    if not _rectangular(outline, holes):
        return _skeleton_gabled(outline, eave, height, holes, gable_share, site.clean)
    k, corners = _rectangle(outline, holes, "half-hipped", site.across)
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


def _is_convex(outline: Ring) -> bool:
    d = np.roll(outline, -1, axis=0) - outline
    cross = d[:, 0] * np.roll(d[:, 1], -1) - d[:, 1] * np.roll(d[:, 0], -1)
    return bool((cross > -SLIVER_M2).all())


def _cross(ring: Ring, eave: float, height: float, hips: bool) -> Roof:
    """Ridges from the centre to every edge, with a gable (or a hip) at each end.

    For convex footprints; on footprints with inner corners the skeleton roofs
    already cross (``gabled`` and ``hipped`` give the cross forms there).
    """
    outline = np.asarray(ring, dtype=np.float64)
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
    tris, tops = [], _flat_tops(ring, eave)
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


def cross_gabled(site: RoofSite) -> Roof:
    """Gabled ridges from the centre to every side of a convex footprint; the gabled roof
    on others (whose inner corners already cross its ridges)."""
    return _cross(site.outline, site.eave, site.height, hips=False) if _is_convex(site.outline) else gabled(site)


def cross_hipped(site: RoofSite) -> Roof:
    """Hipped ridges from the centre to every side of a convex footprint; the hipped roof
    on others."""
    return _cross(site.outline, site.eave, site.height, hips=True) if _is_convex(site.outline) else hipped(site)


#: The share of a mansard roof's height its steep lower slopes take.
MANSARD_LOWER_SHARE: Final = 0.7


def mansard(site: RoofSite) -> Roof:
    """A steep lower slope up to a break line set in from the walls, then a low hipped top."""
    outline, eave, height, lower_share = site.outline, site.eave, site.height, MANSARD_LOWER_SHARE
    rings, faces, slope = _skeleton(outline, eave, height, [], site.clean)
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
        vx, vy = ((nby - nay) / det, (nax - nbx) / det) if abs(det) > PARALLEL_SINE else (nax, nay)
        inner.append((pts[i][0] + vx * inset, pts[i][1] + vy * inset))
    z_break = eave + lower_share * height
    tris: list[Any] = []
    for i in range(n):
        j = (i + 1) % n
        A, B = (*pts[i], eave), (*pts[j], eave)
        C, D = (*inner[j], z_break), (*inner[i], z_break)
        tris += [(A, B, C), (A, C, D)]
    upper = hipped(RoofSite(inner, z_break, height * (1 - lower_share)))
    return Roof(tris + upper.triangles, _flat_tops(pts, eave), eave + height)

