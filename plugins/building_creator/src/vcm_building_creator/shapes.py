"""Roof shapes on a simple footprint (no holes), as 3D triangles and wall tops.

Every builder takes a counter-clockwise outline (k, 2), the eave height and the
roof height, and returns a :class:`Roof`: the roof's triangles, and for each
outline edge the polyline its wall's top follows (more than two points where a
gable rises above the eaves). Walls built to those tops, a floor and the roof
close a watertight solid.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mapbox_earcut
import numpy as np

from vcm_core.geometry.skeleton import SkeletonError, edges_of, hipped_faces

SHAPES = ("flat", "gabled", "cross_gabled", "hipped", "cross_hipped", "pyramidal", "mansard", "shed")
#: Simple 3D Buildings shapes beyond the paper's eight that are built as their own forms.
EXTRA_SHAPES = ("dome", "onion", "round", "gambrel", "saltbox", "half_hipped")


class ShapeError(ValueError):
    """This shape cannot be built on this footprint (the caller falls back)."""


@dataclass
class Roof:
    triangles: list[np.ndarray] = field(default_factory=list)  # each (3, 3), counter-clockwise from above
    tops: list[list[np.ndarray]] = field(default_factory=list)  # per edge: points from its start to its end
    ridge_z: float = 0.0


def _earcut(xy: np.ndarray, ends: list[int] | None = None) -> np.ndarray:
    """Triangles (indices into ``xy``) counter-clockwise; ``ends`` closes rings (holes after the first)."""
    ends_arr = np.array(ends if ends else [len(xy)], dtype=np.uint32)
    t = mapbox_earcut.triangulate_float64(xy - xy[0], ends_arr).reshape(-1, 3)
    a, b, c = xy[t[:, 0]], xy[t[:, 1]], xy[t[:, 2]]
    cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    t = t[np.abs(cross) > 1e-14]
    flip = cross[np.abs(cross) > 1e-14] < 0
    t[flip] = t[flip][:, ::-1]
    return t


def _flat_tops(outline: np.ndarray, z: float, holes=()) -> list[list[np.ndarray]]:
    """Wall tops at ``z`` for every edge, outline first, then each hole."""
    return [[np.array([*a, z]), np.array([*b, z])] for a, b in edges_of([outline, *holes])]


def _with_holes(outline: np.ndarray, holes) -> tuple[np.ndarray, list[int]]:
    xy = np.vstack([outline, *holes]) if holes else outline
    ends = list(np.cumsum([len(outline)] + [len(h) for h in holes]))
    return xy, ends


def _no_holes(holes, shape: str) -> None:
    if len(holes):
        raise ShapeError(f"{shape} roofs are not built over courtyards")


def _lift(xy: np.ndarray, z: np.ndarray) -> np.ndarray:
    return np.column_stack([xy, z])


def flat(outline: np.ndarray, eave: float, height: float, holes=()) -> Roof:
    xy, ends = _with_holes(outline, holes)
    pts = _lift(xy, np.full(len(xy), eave))
    return Roof([pts[t] for t in _earcut(xy, ends)], _flat_tops(outline, eave, holes), eave)


def shed(outline: np.ndarray, eave: float, height: float, holes=(), direction_deg: float | None = None) -> Roof:
    """A single sloped plane, lowest along the longest edge (or falling towards ``direction_deg``)."""
    n = len(outline)
    if direction_deg is None:
        lengths = np.linalg.norm(np.roll(outline, -1, axis=0) - outline, axis=1)
        i = int(np.argmax(lengths))
        d = outline[(i + 1) % n] - outline[i]
        down = np.array([d[1], -d[0]]) / np.linalg.norm(d)  # outward normal of the longest edge
    else:
        az = np.radians(direction_deg)
        down = np.array([np.sin(az), np.cos(az)])  # the way the roof faces (downhill), clockwise from north
    s0 = outline @ -down
    lo, span = s0.min(), max(s0.max() - s0.min(), 1e-9)
    xy, ends = _with_holes(outline, holes)
    z = eave + height * (xy @ -down - lo) / span
    pts = _lift(xy, z)

    def at(p):
        return np.array([*p, eave + height * (float(p @ -down) - lo) / span])

    tops = [[at(a), at(b)] for a, b in edges_of([outline, *holes])]
    return Roof([pts[t] for t in _earcut(xy, ends)], tops, float(z.max()))


def _skeleton(outline: np.ndarray, eave: float, height: float, holes=()):
    try:
        rings, faces = hipped_faces(outline, holes)
    except SkeletonError as exc:
        raise ShapeError(f"no straight skeleton: {exc}") from None
    top = max(t for ring in faces for _, t in ring)
    if top <= 0:
        raise ShapeError("degenerate footprint")
    return rings, faces, height / top


def _face_triangles(ring_xy: np.ndarray, ring_z: np.ndarray) -> list[np.ndarray]:
    """Triangles (counter-clockwise from above) of one roof face."""
    pts = _lift(ring_xy, ring_z)
    xy = ring_xy.tolist()
    n = len(xy)
    # Most skeleton faces are convex (hip ends, the slopes of rectangles and L shapes):
    # a fan does for them what earcut does, several times faster.
    crosses = [(xy[(i + 1) % n][0] - xy[i][0]) * (xy[(i + 2) % n][1] - xy[i][1])
               - (xy[(i + 1) % n][1] - xy[i][1]) * (xy[(i + 2) % n][0] - xy[i][0]) for i in range(n)]
    if min(crosses) >= -1e-12 and max(crosses) > 1e-14:
        return [pts[[0, k, k + 1]] for k in range(1, n - 1)
                if (xy[k][0] - xy[0][0]) * (xy[k + 1][1] - xy[0][1])
                - (xy[k][1] - xy[0][1]) * (xy[k + 1][0] - xy[0][0]) > 1e-14]
    return [pts[t] for t in _earcut(ring_xy)]


def hipped(outline: np.ndarray, eave: float, height: float, holes=()) -> Roof:
    rings, faces, slope = _skeleton(outline, eave, height, holes)
    tris = []
    for ring in faces:
        if len(ring) >= 3:
            xy = np.array([p for p, _ in ring])
            tris += _face_triangles(xy, eave + slope * np.array([t for _, t in ring]))
    return Roof(tris, _flat_tops(rings[0], eave, rings[1:]), eave + height)


def gabled(outline: np.ndarray, eave: float, height: float, holes=(), across: bool = False) -> Roof:
    """Hipped, with each hip-end triangle turned into a vertical gable above its edge.

    A hip end is an edge whose skeleton face is a triangle; its apex moves out onto
    the edge's line at the same height, so the neighbouring faces reach the gable.
    On a rectangle this is the classic gabled roof, on L, T and U footprints the
    cross-gabled one. ``across`` (OSM ``roof:orientation=across``) turns the ridge of
    a rectangle's roof to run along its short side.
    """
    if len(outline) == 4 and not holes:
        # A rectangle's gabled roof in closed form (the skeleton would give the same
        # ridge along the long side, at several times the cost); across turns it.
        try:
            return _vault(outline, eave, height, holes, "gabled", [(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)], across)
        except ShapeError:
            pass  # not a rectangle: the skeleton decides the ridge
    rings, faces, slope = _skeleton(outline, eave, height, holes)
    edges = edges_of(rings)

    def key(p):
        return (round(p[0] * 1e6), round(p[1] * 1e6))

    ends = [k for k, ring in enumerate(faces) if len(ring) == 3]
    apex_users: dict[tuple[int, int], list[int]] = {}
    for k in ends:
        apex_users.setdefault(key(faces[k][2][0]), []).append(k)
    moved: dict[tuple[int, int], np.ndarray] = {}
    gables: dict[int, np.ndarray] = {}
    for apex, users in apex_users.items():
        if len(users) > 2:
            raise ShapeError("hip ends meet at one point (a pyramid): no ridge to gable")
        if len(users) == 2:  # a square-ish end: gable only one of the two, the shorter edge
            users = [min(users, key=lambda k: np.linalg.norm(edges[k][1] - edges[k][0]))]
        k = users[0]
        a, b = edges[k]
        p = np.array(faces[k][2][0])
        d = (b - a) / np.linalg.norm(b - a)
        foot = a + d * float(np.dot(p - a, d))
        moved[apex] = foot
        gables[k] = np.array([*foot, eave + slope * faces[k][2][1]])
    tris = []
    for k, ring in enumerate(faces):
        if k in gables or len(ring) < 3:
            continue
        xy = np.array([moved.get(key(p), np.array(p)) for p, _ in ring])
        tris += _face_triangles(xy, eave + slope * np.array([t for _, t in ring]))
    tops = _flat_tops(rings[0], eave, rings[1:])
    for k, apex in gables.items():
        tops[k] = [tops[k][0], apex, tops[k][1]]
    return Roof(tris, tops, eave + height)


def pyramidal(outline: np.ndarray, eave: float, height: float, holes=()) -> Roof:
    """All faces meet at one apex above the centroid (the footprint must be star-shaped around it)."""
    _no_holes(holes, "pyramidal")
    c = _star_centre(outline)
    n = len(outline)
    apex = np.array([*c, eave + height])
    tris = [np.array([[*outline[i], eave], [*outline[(i + 1) % n], eave], apex]) for i in range(n)]
    return Roof(tris, _flat_tops(outline, eave), eave + height)


def _centroid(outline: np.ndarray) -> np.ndarray:
    x, y = outline[:, 0], outline[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * float(cross.sum())
    return np.array([float(np.sum((x + xn) * cross)) / (6 * area), float(np.sum((y + yn) * cross)) / (6 * area)])


def _star_centre(outline: np.ndarray) -> np.ndarray:
    """The centroid, when every edge sees it on its inner side (else ShapeError)."""
    c = _centroid(outline)
    n = len(outline)
    for i in range(n):
        a, b = outline[i], outline[(i + 1) % n]
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 1e-9:
            raise ShapeError("the footprint is not star-shaped around its centroid")
    return c


def _lofted(outline: np.ndarray, eave: float, height: float, holes, profile, shape: str) -> Roof:
    """Rings of the outline scaled about its centroid, stacked up to an apex.

    ``profile`` lists (height share, scale) from the eaves (0, 1) to the top (1, 0);
    the footprint must be star-shaped around its centroid.
    """
    _no_holes(holes, shape)
    c = _star_centre(outline)
    n = len(outline)
    rings = [np.column_stack([c + (outline - c) * scale, np.full(n, eave + height * share)])
             for share, scale in profile[:-1]]
    apex = np.array([*c, eave + height])
    tris = []
    for lower, upper in zip(rings[:-1], rings[1:]):
        for i in range(n):
            j = (i + 1) % n
            tris += [np.array([lower[i], lower[j], upper[j]]), np.array([lower[i], upper[j], upper[i]])]
    top = rings[-1]
    tris += [np.array([top[i], top[(i + 1) % n], apex]) for i in range(n)]
    return Roof(tris, _flat_tops(outline, eave), eave + height)


def dome(outline: np.ndarray, eave: float, height: float, holes=()) -> Roof:
    """A dome: a quarter circle in profile."""
    angles = np.linspace(0, np.pi / 2, 9)
    return _lofted(outline, eave, height, holes, list(zip(np.sin(angles), np.cos(angles))), "dome")


def onion(outline: np.ndarray, eave: float, height: float, holes=()) -> Roof:
    """An onion dome: it swells past the walls, then draws to a point."""
    profile = [(0.0, 1.0), (0.12, 1.16), (0.3, 1.24), (0.48, 1.12), (0.63, 0.82), (0.78, 0.45), (0.9, 0.18),
               (1.0, 0.0)]
    return _lofted(outline, eave, height, holes, profile, "onion")


def _upward(tris: list[np.ndarray]) -> list[np.ndarray]:
    """Triangles wound so that they face up (every roof face here does)."""
    out = []
    for t in tris:
        e1, e2 = t[1] - t[0], t[2] - t[0]
        out.append(t if e1[0] * e2[1] - e1[1] * e2[0] >= 0 else t[[0, 2, 1]])
    return out


def _rectangle(outline: np.ndarray, holes, shape: str, across: bool = False):
    """Corners a, b, c, d with a-b a short side (a long one when ``across``), counter-clockwise,
    for rectangle-only shapes: their ridge runs from a-b to c-d."""
    _no_holes(holes, shape)
    if len(outline) != 4:
        raise ShapeError(f"{shape} roofs need a rectangular footprint")
    sides = [outline[(i + 1) % 4] - outline[i] for i in range(4)]
    for i in range(4):
        if abs(float(np.dot(sides[i], sides[(i + 1) % 4]))) > 1e-6 * np.linalg.norm(sides[i]) ** 2:
            raise ShapeError(f"{shape} roofs need a rectangular footprint")
    k = 0 if np.linalg.norm(sides[0]) <= np.linalg.norm(sides[1]) else 1
    if across:
        k = 1 - k
    return k, [outline[(k + i) % 4] for i in range(4)]


def _vault(outline, eave, height, holes, shape, profile, across: bool = False) -> Roof:
    """A roof whose cross-section ``profile`` (share across the short side, share of the
    height) runs the length of a rectangle (its width when ``across``), with gable walls at both ends."""
    k, (a, b, c, d) = _rectangle(outline, holes, shape, across)
    arc_ab = [np.array([*(a + (b - a) * s), eave + height * z]) for s, z in profile]
    arc_dc = [np.array([*(d + (c - d) * s), eave + height * z]) for s, z in profile]
    tris = []
    for i in range(len(profile) - 1):
        p0, p1, q0, q1 = arc_ab[i], arc_ab[i + 1], arc_dc[i], arc_dc[i + 1]
        tris += [np.array([p0, p1, q0]), np.array([q0, p1, q1])]
    tops = _flat_tops(outline, eave)
    tops[k % 4] = arc_ab  # the end over a-b, from a to b
    tops[(k + 2) % 4] = arc_dc[::-1]  # over c-d, from c to d
    return Roof(_upward(tris), tops, eave + height * max(z for _, z in profile))


def round_roof(outline: np.ndarray, eave: float, height: float, holes=(), segments: int = 10,
               across: bool = False) -> Roof:
    """A barrel vault along the longer side of a rectangular footprint (OSM roof:shape=round)."""
    angles = np.linspace(0.0, np.pi, segments + 1)
    return _vault(outline, eave, height, holes, "round", list(zip((1 - np.cos(angles)) / 2, np.sin(angles))),
                  across)


def gambrel(outline: np.ndarray, eave: float, height: float, holes=(), across: bool = False) -> Roof:
    """Two slopes a side, the lower steep: a barn roof along the longer side of a rectangle."""
    return _vault(outline, eave, height, holes, "gambrel",
                  [(0.0, 0.0), (0.18, 0.68), (0.5, 1.0), (0.82, 0.68), (1.0, 0.0)], across)


def saltbox(outline: np.ndarray, eave: float, height: float, holes=(), across: bool = False) -> Roof:
    """A gabled roof whose ridge stands off-centre: one slope short and steep, one long."""
    return _vault(outline, eave, height, holes, "saltbox", [(0.0, 0.0), (0.35, 1.0), (1.0, 0.0)], across)


def half_hipped(outline: np.ndarray, eave: float, height: float, holes=(), gable_share: float = 0.5,
                across: bool = False) -> Roof:
    """A gabled roof whose gables stop at ``gable_share`` of the height, with small hips above."""
    k, (a, b, c, d) = _rectangle(outline, holes, "half-hipped", across)
    width, length = float(np.linalg.norm(b - a)), float(np.linalg.norm(c - b))
    ey, ex = (b - a) / width, (c - b) / length
    run = (width / 2) * (1 - gable_share)  # the hips keep the long slopes' pitch
    if 2 * run >= length:
        raise ShapeError("too short for half-hips")

    def at(x, y, z):
        return np.array([*(a + ex * x + ey * y), eave + height * z])

    y1 = (width / 2) * gable_share
    A, B, C, D = at(0, 0, 0), at(0, width, 0), at(length, width, 0), at(length, 0, 0)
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


def _is_convex(outline: np.ndarray) -> bool:
    d = np.roll(outline, -1, axis=0) - outline
    cross = d[:, 0] * np.roll(d[:, 1], -1) - d[:, 1] * np.roll(d[:, 0], -1)
    return bool((cross > -1e-12).all())


def _cross(outline: np.ndarray, eave: float, height: float, hips: bool) -> Roof:
    """Ridges from the centre to every edge, with a gable (or a hip) at each end.

    For convex footprints; on footprints with inner corners the skeleton roofs
    already cross (``gabled`` and ``hipped`` give the cross forms there).
    """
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


def cross_gabled(outline: np.ndarray, eave: float, height: float, holes=()) -> Roof:
    _no_holes(holes, "cross-gabled")
    return _cross(outline, eave, height, hips=False) if _is_convex(outline) else gabled(outline, eave, height)


def cross_hipped(outline: np.ndarray, eave: float, height: float, holes=()) -> Roof:
    _no_holes(holes, "cross-hipped")
    return _cross(outline, eave, height, hips=True) if _is_convex(outline) else hipped(outline, eave, height)


def mansard(outline: np.ndarray, eave: float, height: float, holes=(), lower_share: float = 0.7) -> Roof:
    """A steep lower slope up to a break line set in from the walls, then a low hipped top."""
    _no_holes(holes, "mansard")
    rings, faces, slope = _skeleton(outline, eave, height)
    pts = rings[0]
    first_event = min(t for ring in faces for _, t in ring if t > 0)
    inset = min(0.6 * first_event, 0.25 * max(t for ring in faces for _, t in ring))
    n = len(pts)
    d = np.roll(pts, -1, axis=0) - pts
    d /= np.linalg.norm(d, axis=1)[:, None]
    normals = np.column_stack([-d[:, 1], d[:, 0]])
    inner = []
    for i in range(n):  # the wavefront at time ``inset``: each vertex along its bisector
        na, nb = normals[i - 1], normals[i]
        det = na[0] * nb[1] - na[1] * nb[0]
        v = np.array([(nb[1] - na[1]) / det, (na[0] - nb[0]) / det]) if abs(det) > 1e-12 else na
        inner.append(pts[i] + v * inset)
    inner = np.array(inner)
    z_break = eave + lower_share * height
    tris = []
    for i in range(n):
        j = (i + 1) % n
        A, B = np.array([*pts[i], eave]), np.array([*pts[j], eave])
        C, D = np.array([*inner[j], z_break]), np.array([*inner[i], z_break])
        tris += [np.array([A, B, C]), np.array([A, C, D])]
    upper = hipped(inner, z_break, height * (1 - lower_share))
    return Roof(tris + upper.triangles, _flat_tops(pts, eave), eave + height)


BUILDERS = {"flat": flat, "gabled": gabled, "cross_gabled": cross_gabled, "hipped": hipped,
            "cross_hipped": cross_hipped, "pyramidal": pyramidal, "mansard": mansard, "shed": shed,
            "dome": dome, "onion": onion, "round": round_roof, "gambrel": gambrel, "saltbox": saltbox,
            "half_hipped": half_hipped}
#: Shapes whose ridge can be turned across a rectangle (OSM roof:orientation=across).
ACROSS = frozenset({"gabled", "round", "gambrel", "saltbox", "half_hipped"})
#: What to try when a shape cannot be built on a footprint.
FALLBACK = {"dome": "pyramidal", "onion": "dome", "round": "gabled", "gambrel": "gabled", "saltbox": "gabled",
            "half_hipped": "hipped",
            "pyramidal": "hipped", "gabled": "hipped", "cross_gabled": "gabled", "cross_hipped": "hipped",
            "mansard": "hipped", "hipped": "flat", "shed": "flat"}
