"""A building as a closed solid: floor, walls split into storeys, and its roof."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
from librt.strings import BytesWriter, write_f32_le
from librt.vecs import append, vec
from mypy_extensions import i64

from vcm_building_creator.kernel import (
    NO_AREA_M2,
    NO_HEIGHT_M,
    SAME_PLACE_DIGITS,
    SAME_PLACE_M,
    SLIVER_M2,
    cross3,
    same_place,
    twice_area,
)
from vcm_building_creator.roofs import LAST_RESORT, SHAPES
from vcm_building_creator.shapes import (
    Roof,
    RoofSite,
    ShapeError,
    _flat_triangles,
    _ring,
    _with_holes,
    _xyz,
)
from vcm_building_creator.skeleton import Ring, SkeletonError, clean_rings, edges_of
from vcm_building_creator.speed import with_point
from vcm_building_creator.texturing import metre_uvs, wall_uvs
from vcm_core.scene import ROOF_MATERIAL, Primitive

_F32: Final = np.dtype(np.float32)

#: Material IDs: the ground slab, the roof (the core's shared ROOF_MATERIAL), and storey ``i``
#: (0 = ground floor) at FLOOR + i.
SLAB, INSET, FLOOR = 3, 4, 10
ROOF = ROOF_MATERIAL
MAX_FLOORS = 40
ROOF_TILE_M = 3.0  # a roof image covers this many metres of slope
BAND_EMBED_M = 0.001  # how far cornice and plinth bands reach into the wall


@dataclass(frozen=True)
class Insets:
    """Set-offs from the plain block, in metres (0 leaves each out)."""

    cornice_m: float = 0.0  # how far a band at each storey line and at the eaves stands out
    cornice_height_m: float = 0.3
    plinth_m: float = 0.0  # a ground ring standing out at the foot of the walls
    plinth_height_m: float = 0.6
    terrace_m: float = 0.0  # how far the top storey (with the roof) is set back


def _offset(outline: np.ndarray, distance: float) -> np.ndarray | None:
    """The outline moved outward (positive) or inward by ``distance``, corner for corner."""
    import shapely

    grown = shapely.Polygon(outline).buffer(distance, join_style="mitre", mitre_limit=10.0)
    if not isinstance(grown, shapely.Polygon) or grown.is_empty:
        return None
    ring = np.asarray(shapely.orient_polygons(grown).exterior.coords)[:-1, :2]
    return ring if len(ring) >= 3 else None


def _band(mesh: FlatMesh, inner: np.ndarray, outer: np.ndarray, z0: float, z1: float) -> None:
    """Add to ``mesh`` a closed ring solid between two outlines (counter-clockwise), from z0 to z1."""
    import mapbox_earcut

    xy = np.vstack([outer, inner[::-1]])  # earcut wants the hole clockwise
    t = mapbox_earcut.triangulate_float64(xy, np.array([len(outer), len(xy)], dtype=np.uint32)).reshape(-1, 3)
    for a, b, c in t:
        pa, pb, pc = xy[a], xy[b], xy[c]
        cross = twice_area(pa[0], pa[1], pb[0], pb[1], pc[0], pc[1])
        if abs(cross) < NO_AREA_M2:
            continue
        p, q, r = (pa, pb, pc) if cross > 0 else (pa, pc, pb)
        mesh.add(float(p[0]), float(p[1]), z1, float(q[0]), float(q[1]), z1, float(r[0]), float(r[1]), z1)
        mesh.add(float(r[0]), float(r[1]), z0, float(q[0]), float(q[1]), z0, float(p[0]), float(p[1]), z0)
    # The inner ring's walls face the courtyard: its edges run the other way round.
    mesh.walls([_ring(outer), _ring(inner)[::-1]], z0, z1)


@dataclass
class Built:
    primitives: list[Primitive]
    shape: str  # the shape built (may differ from the one asked, after a fallback)
    reason: str | None  # why the asked shape fell back
    ridge_z: float


@dataclass(frozen=True)
class Orientation:
    """Where a roof looks: ``direction_deg`` (OSM roof:direction, the way a shed roof
    faces, clockwise from north) and ``across`` (roof:orientation=across)."""

    direction_deg: float | None = None
    across: bool = False


def roof_for(shape: str, outline: Ring, eave: float, height: float, holes: list[Ring] | None = None,
             orientation: Orientation | None = None, clean: bool = False) -> tuple[Roof, str, str | None]:
    """Build ``shape``, or where it cannot be built here the shapes of its fallback chain
    (:mod:`vcm_building_creator.roofs`); return the roof, the shape built and why the
    asked one fell back. ``clean``: the rings are as :func:`clean_rings` gives them (the
    skeleton shapes then do not clean them again)."""
    reason = None
    current = shape
    holes = holes or []
    orientation = orientation or Orientation()
    while True:
        entry = SHAPES[current]
        try:
            if height <= NO_HEIGHT_M and current != LAST_RESORT:
                raise ShapeError("no roof height")
            if holes and not entry.holes:
                raise ShapeError(f"{current.replace('_', '-')} roofs are not built over courtyards")
            site = RoofSite(outline, eave, height, holes, across=orientation.across and entry.orientable,
                            direction_deg=orientation.direction_deg if entry.directed else None, clean=clean)
            return entry.build(site), current, reason
        except ShapeError as exc:
            reason = reason or f"{current}: {exc}"
            current = entry.fallback
            if current == LAST_RESORT:
                return SHAPES[LAST_RESORT].build(RoofSite(outline, eave, 0.0, holes, clean=clean)), LAST_RESORT, reason


def _triangles(tris: Any) -> list[Any]:
    """Triangles as a list of three-point rows: tuples as the skeleton roofs give them, or
    lists from an array (the numpy builders' (3, 3) arrays, or one (n, 3, 3) array)."""
    if isinstance(tris, list) and (not tris or isinstance(tris[0], tuple)):
        return tris
    return np.asarray(tris, dtype=np.float64).reshape(-1, 3, 3).tolist()


class FlatMesh:
    """Faces gathered into one flat-shaded primitive: triangles, and quads (walls) as two
    triangles on four vertices; each face has vertices of its own, so it keeps its normal.

    Coordinates and normals go straight into unboxed buffers (``librt.vecs``, mypyc's
    native vectors), which numpy then reads without a copy (speed: unboxed vectors).
    """

    def __init__(self, material: int) -> None:
        self.material = material
        self.coords: vec[float] = vec[float]()
        self.normals: vec[float] = vec[float]()  # per face, not unit length
        self.lengths: vec[float] = vec[float]()
        self.corners: vec[i64] = vec[i64]()  # per face: 3 or 4
        self.quads = 0
        self.any_flat = False

    def _face(self, nx: float, ny: float, nz: float, corners: i64) -> None:
        length = math.sqrt(nx * nx + ny * ny + nz * nz)
        if length <= SLIVER_M2:
            self.any_flat = True
        n = self.normals
        n = append(n, nx)
        n = append(n, ny)
        n = append(n, nz)
        self.normals = n
        self.lengths = append(self.lengths, length)
        self.corners = append(self.corners, corners)

    def add(self, ax: float, ay: float, az: float, bx: float, by: float, bz: float,
            cx: float, cy: float, cz: float) -> None:
        """One triangle, counter-clockwise seen from outside."""
        self.coords = with_point(with_point(with_point(self.coords, ax, ay, az), bx, by, bz), cx, cy, cz)
        nx, ny, nz = cross3(bx - ax, by - ay, bz - az, cx - ax, cy - ay, cz - az)
        self._face(nx, ny, nz, 3)

    def wall(self, ax: float, ay: float, bx: float, by: float, z0: float, z1: float) -> None:
        """The upright quad from (a, z0) to (b, z1), facing right of a -> b; none where it
        has no width or height (to a nanometre: both its triangles would be dropped)."""
        if max(abs(bx - ax), abs(by - ay)) < SAME_PLACE_M or abs(z1 - z0) < SAME_PLACE_M:
            return
        c = with_point(with_point(self.coords, ax, ay, z0), bx, by, z0)
        self.coords = with_point(with_point(c, bx, by, z1), ax, ay, z1)
        # its first triangle's normal, as add() finds it: (b - a) x (b' - a), where b' is
        # b at z1 (so a face's normal has the same bits, signed zeros too, either way)
        ex, ey = bx - ax, by - ay
        nx, ny, nz = cross3(ex, ey, 0.0, ex, ey, z1 - z0)
        self._face(nx, ny, nz, 4)
        self.quads += 1

    def extend(self, tris: Any) -> None:
        """Triangles of three points each: tuples as the skeleton roofs give them, or an
        array (the numpy builders' (3, 3) arrays, or one (n, 3, 3) array)."""
        for tri in _triangles(tris):
            # speed: each corner unboxed at once
            a, b, c = _xyz(tri[0]), _xyz(tri[1]), _xyz(tri[2])
            self.add(a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2])

    def walls(self, rings: list[list[tuple[float, float]]], z0: float, z1: float) -> None:
        """A quad per edge of ``rings``: the walls from z0 to z1."""
        for ring in rings:
            m = len(ring)
            for i in range(m):
                ax, ay = ring[i]  # speed: a pair at a time
                bx, by = ring[(i + 1) % m]
                self.wall(ax, ay, bx, by, z0, z1)

    def _drop_coincident(self) -> None:
        """Drop the triangles with two corners in one place (to a nanometre): they join
        nothing up (:func:`_coincident_at`). Quads never have such corners."""
        c, n, lengths, corners = self.coords, self.normals, self.lengths, self.corners
        keep: vec[i64] = vec[i64]()
        starts: vec[i64] = vec[i64]()
        at: i64 = 0
        for q in range(len(lengths)):
            if corners[q] == 4 or not _coincident_at(c, at):
                keep = append(keep, q)
                starts = append(starts, at)
            at += 3 * corners[q]
        if len(keep) == len(lengths):
            return
        c2, n2, l2, k2 = vec[float](), vec[float](), vec[float](), vec[i64]()
        for j in range(len(keep)):
            q, at = keep[j], starts[j]
            for k in range(3 * corners[q]):
                c2 = append(c2, c[at + k])
            for k in range(3):
                n2 = append(n2, n[3 * q + k])
            l2 = append(l2, lengths[q])
            k2 = append(k2, corners[q])
        self.coords, self.normals, self.lengths, self.corners = c2, n2, l2, k2

    def primitive(self) -> Primitive:
        """The gathered faces as a primitive.

        Where any face has no area, the triangles with two corners in one place (to a
        nanometre) are dropped. Slivers of no area over collinear corners stay, since
        they join the mesh up, with the primitive's mean normal: they show nothing,
        and their neighbours' edges meet theirs.
        """
        if self.any_flat:
            self._drop_coincident()
        n, lengths, corners = self.normals, self.lengths, self.corners
        count = len(lengths)
        if self.any_flat:
            mx = my = mz = 0.0
            for q in range(count):
                mx, my, mz = mx + n[3 * q], my + n[3 * q + 1], mz + n[3 * q + 2]
            size = math.sqrt(mx * mx + my * my + mz * mz)
            if size > SLIVER_M2:
                mx, my, mz = mx / size, my / size, mz / size
            else:
                mx, my, mz = 0.0, 0.0, 1.0
            for q in range(count):
                if lengths[q] <= SLIVER_M2:
                    n[3 * q], n[3 * q + 1], n[3 * q + 2] = mx, my, mz
                    lengths[q] = 1.0
        per_vertex = BytesWriter()
        for q in range(count):
            length = lengths[q]
            ux, uy, uz = n[3 * q] / length, n[3 * q + 1] / length, n[3 * q + 2] / length
            for _turn in range(corners[q]):
                write_f32_le(per_vertex, ux)
                write_f32_le(per_vertex, uy)
                write_f32_le(per_vertex, uz)
        # speed: arrays straight over the buffers
        rows = len(self.coords) // 3
        vertices = np.ndarray((rows, 3), np.float64, self.coords)  # type: ignore[arg-type]
        normals = np.ndarray((rows, 3), np.float32, per_vertex.getvalue())
        if not self.quads:
            faces = _sequence(count)
        elif self.quads == count:
            faces = _quad_faces(count)
        else:
            faces = self._faces()
        return Primitive.of_arrays(vertices, faces, self.material, normals)

    def _faces(self) -> np.ndarray:
        """Triangles of mixed triangles and quads (a quad's two share its diagonal)."""
        out: vec[i64] = vec[i64]()
        v: i64 = 0
        for q in range(len(self.corners)):
            out = append(out, v)
            out = append(out, v + 1)
            out = append(out, v + 2)
            if self.corners[q] == 4:
                out = append(out, v)
                out = append(out, v + 2)
                out = append(out, v + 3)
            v += self.corners[q]
        return np.frombuffer(out, dtype=np.int64).astype(np.uint32).reshape(-1, 3)  # type: ignore[call-overload]


def _coincident_at(c: vec[float], at: i64) -> bool:
    """Whether two corners of the triangle whose nine coordinates start at ``at`` are one
    place (:func:`kernel.same_place`)."""
    for i in range(3):
        p, q = at + 3 * i, at + 3 * ((i + 1) % 3)
        if same_place(c[p], c[p + 1], c[p + 2], c[q], c[q + 1], c[q + 2]):
            return True
    return False


def _distinct(loop: list[Any]) -> list[Any]:
    """A fan's outline without repeated points (:func:`kernel.same_place`), so the fan
    from its first point has no triangles to drop: of two in a row the later stays, as
    the fan's kept triangle would have it; one like the first goes."""
    out = [loop[0]]
    lx, ly, lz = _xyz(loop[0])
    for p in loop[1:]:
        x, y, z = _xyz(p)
        if not same_place(x, y, z, lx, ly, lz):
            out.append(p)
        elif len(out) > 1:
            out[-1] = p
        else:
            continue  # a repeat of the first point: dropped, and the first stays the last
        lx, ly, lz = x, y, z
    fx, fy, fz = _xyz(out[0])
    if len(out) > 1 and same_place(fx, fy, fz, lx, ly, lz):
        out.pop()
    return out


def _flat_primitive(tris: Any, material: int) -> Primitive:
    """Triangles (a list of three points each, or an (n, 3, 3) array) as a flat-shaded
    primitive (see :class:`FlatMesh`)."""
    mesh = FlatMesh(material)
    mesh.extend(tris)
    return mesh.primitive()


#: Faces arrays kept for triangle counts up to this (12 bytes a triangle: 1.5 MB for all).
_SHARED_UP_TO: Final = 512
_SEQUENCES: dict[int, np.ndarray] = {}


def _sequence(count: int) -> np.ndarray:
    """Faces 0, 1, 2 / 3, 4, 5 / ... of ``count`` flat-shaded triangles (uint32, read-only).

    One array per count up to :data:`_SHARED_UP_TO`, shared by every primitive of that
    many triangles: the glTF writer then finds it by identity and stores it once, and
    being read-only, no caller can change it under the others.
    """
    found = _SEQUENCES.get(count)
    if found is None:
        found = np.arange(count * 3, dtype=np.uint32).reshape(-1, 3)
        found.flags.writeable = False
        if count <= _SHARED_UP_TO:
            _SEQUENCES[count] = found
    return found


_QUAD_FACES: dict[int, np.ndarray] = {}


def _quad_faces(count: int) -> np.ndarray:
    """Faces 0, 1, 2 / 0, 2, 3 / 4, 5, 6 / ... of ``count`` quads (uint32, read-only), one
    array per count up to :data:`_SHARED_UP_TO`, shared as :func:`_sequence`'s are."""
    found = _QUAD_FACES.get(count)
    if found is None:
        base = np.arange(count, dtype=np.uint32)[:, None] * np.uint32(4)
        found = (base + np.array([0, 1, 2, 0, 2, 3], dtype=np.uint32)).reshape(-1, 3)
        found.flags.writeable = False
        if count <= _SHARED_UP_TO:
            _QUAD_FACES[count] = found
    return found


def build(outline: Any, base: float, eave: float, shape: str, roof_height: float,
          floor_heights: list[float] | None = None, insets: Insets | None = None, holes=(),
          orientation: Orientation | None = None, uvs: bool = True, float32: bool = False) -> Built:
    """The solid for one outline (counter-clockwise) and its courtyards (``holes``).

    ``floor_heights`` are the heights above ``base`` where storeys end (the last
    one at the eaves); each storey's walls get their own material ID. ``insets``
    add cornice bands, a plinth and a set-back top storey; each is its own closed
    shell beside the main one. ``uvs`` gives every part metre-based texture
    coordinates (facades tile per storey, roofs along their slope). ``float32`` gives
    the vertices as float32, each the float64 one rounded (as a scene keeps a city).
    """
    rings, cleaned = _cleaned(outline, holes)
    ring, hole_rings = rings[0], rings[1:]
    insets = insets or Insets()
    cuts = _storey_cuts(base, eave, floor_heights)
    if insets.terrace_m > 0 and len(cuts) >= 3 and not hole_rings:
        terraced = _terraced(ring, cuts, shape, roof_height, insets, orientation, uvs, float32)
        if terraced is not None:
            return terraced
    roof, built_shape, reason = roof_for(shape, ring, eave, roof_height, hole_rings, orientation, clean=cleaned)
    if built_shape == "flat" and shape != "flat" and roof_height > 0:
        # Fell back all the way: a flat top at the building's full height, not at the eaves.
        flat_top = build(ring, base, eave + roof_height, "flat", 0.0, floor_heights, insets, hole_rings, uvs=uvs,
                         float32=float32)
        return Built(flat_top.primitives, "flat", reason, flat_top.ridge_z)
    gables = _gable_fans(rings, roof.tops, eave)
    prims = [_slab(rings, base)]
    prims += _storeys(rings, cuts, gables, uvs, float32)
    bands = _bands(ring, cuts, insets, base, eave)
    if bands is not None:
        prims.append(bands)
    prims.append(_flat_primitive(roof.triangles, ROOF))
    if uvs:
        for part in prims[-2:] if bands is not None else prims[-1:]:
            part.uvs = metre_uvs(part, ROOF_TILE_M)
        prims[0].uvs = (prims[0].vertices[:, :2] * np.array([1.0, -1.0]) / ROOF_TILE_M).astype(np.float32)
    out = [p for p in prims if len(p.faces)]
    if float32:
        for p in out:
            kind = p.vertices.dtype
            if kind is not _F32 and kind != _F32:  # speed: identity first
                p.vertices = p.vertices.astype(np.float32)
    return Built(out, built_shape, reason, roof.ridge_z)


def _cleaned(outline: Any, holes: Any) -> tuple[list[Ring], bool]:
    """The rings every part follows, and whether they are cleaned (:func:`clean_rings`).

    Walls, floor and roof all follow the cleaned rings: a skeleton roof's wall tops are
    per edge of them, so a corner on a straight side (common in OSM, where neighbours
    share nodes) would otherwise leave the walls one edge out of step. Rings too
    degenerate to clean are kept as given, for the flat fallback.
    """
    try:
        return clean_rings(outline, holes), True
    except SkeletonError:
        return [_ring(outline), *(_ring(h) for h in holes)], False


def _storey_cuts(base: float, eave: float, floor_heights: list[float] | None) -> list[float]:
    """The heights where storeys meet, from the base to the eaves (at most MAX_FLOORS storeys)."""
    levels = sorted({float(h) for h in (floor_heights or []) if 0 < h < eave - base - NO_HEIGHT_M})
    return [base] + [base + h for h in levels][: MAX_FLOORS - 1] + [eave]


def _terraced(ring: Ring, cuts: list[float], shape: str, roof_height: float, insets: Insets,
              orientation: Orientation | None, uvs: bool, float32: bool) -> Built | None:
    """The building with its top storey (and the roof) set back by ``insets.terrace_m``:
    two solids, the lower storeys with a flat top and the set-back one on it; None
    where the outline has no room for the set-back."""
    inner = _offset(np.array(ring, dtype=np.float64), -insets.terrace_m)
    if inner is None:
        return None
    base, top_floor, eave = cuts[0], cuts[-2], cuts[-1]
    below = build(ring, base, top_floor, "flat", 0.0, [c - base for c in cuts[1:-2]],
                  Insets(insets.cornice_m, insets.cornice_height_m, insets.plinth_m, insets.plinth_height_m),
                  uvs=uvs, float32=float32)
    above = build(inner, top_floor, eave, shape, roof_height, None, Insets(insets.cornice_m, insets.cornice_height_m),
                  orientation=orientation, uvs=uvs, float32=float32)
    last = len(cuts) - 2
    for p in above.primitives:  # the set-back storey keeps its own storey material
        if p.material == FLOOR:
            p.material = FLOOR + last
    return Built(below.primitives + above.primitives, above.shape, above.reason, above.ridge_z)


def _gable_fans(rings: list[Ring], tops: list[list[Any]], eave: float) -> list[Any]:
    """The triangles of the walls above the eaves (gables, a shed roof's high side): a fan
    over each edge whose wall top leaves the eave line (convex for gables and sheds)."""
    fans: list[Any] = []
    edges = edges_of(rings)
    for e in range(min(len(edges), len(tops))):
        start, end = edges[e]
        top = tops[e]
        if len(top) > 2 or abs(_xyz(top[0])[2] - eave) > SAME_PLACE_M or abs(_xyz(top[-1])[2] - eave) > SAME_PLACE_M:
            upper = _distinct([(*start, eave), (*end, eave), *reversed(top)])
            fans += [(upper[0], upper[j], upper[j + 1]) for j in range(1, len(upper) - 1)]
    return fans


def _slab(rings: list[Ring], base: float) -> Primitive:
    """The ground slab: the floor polygon at ``base``, facing down."""
    corners, ends = _with_holes(rings[0], rings[1:])
    slab = FlatMesh(SLAB)
    for i, j, k in _flat_triangles(corners, ends):  # facing down: the triangles' order reversed
        px, py = corners[i]
        ux, uy = corners[j]
        xx, xy = corners[k]
        slab.add(xx, xy, base, ux, uy, base, px, py, base)
    return slab.primitive()


def _storeys(rings: list[Ring], cuts: list[float], gables: list[Any], uvs: bool, float32: bool) -> list[Primitive]:
    """Each storey's walls, storey ``k`` of material FLOOR + k; the top storey with the
    gables above it where there are any.

    Every storey's walls are the same triangles at another height: they are built
    once at unit height, and every storey reuses the faces, normals and (for equal
    storey heights) UVs, which the glTF writer then stores once for all storeys.
    """
    storeys = list(zip(cuts[:-1], cuts[1:]))
    walls = FlatMesh(FLOOR)
    walls.walls(rings, 0.0, 1.0)
    unit = walls.primitive()
    # All storeys' vertices in one block (each storey's rows a view of it), each at its
    # storey's very heights, so storeys and the roof meet on the same bits; the top
    # storey is not in it where it is built with its gables (the block outlives the step).
    plain = storeys[:-1] if gables else storeys
    block = unit.vertices[None].repeat(len(plain), axis=0)  # speed: the method, not np.repeat
    block[:, :, 2] = np.where(unit.vertices[None, :, 2] > 0.5, np.array([z1 for _, z1 in plain])[:, None],
                              np.array([z0 for z0, _ in plain])[:, None])
    kept = block.astype(np.float32) if float32 else block  # rounded at once, for all storeys
    out: list[Primitive] = []
    uvs_by_height: dict[float, np.ndarray] = {}
    for k in range(len(storeys)):
        z0, z1 = storeys[k]  # speed: a pair at a time
        if gables and k == len(storeys) - 1:
            crown = FlatMesh(FLOOR + k)  # the top storey and the gables above it, as one
            crown.walls(rings, z0, z1)
            crown.extend(gables)
            crowned = crown.primitive()
            if uvs:
                crowned.uvs = wall_uvs(crowned, z1 - z0, base_z=z0)
            out.append(crowned)
            continue
        storey_uvs = None
        if uvs:
            height = round(z1 - z0, SAME_PLACE_DIGITS)
            if height not in uvs_by_height:
                # A facade image tiles once per storey: v runs 0..1 up each storey (on into
                # a gable above the eaves), u the same metres along the wall.
                uvs_by_height[height] = wall_uvs(Primitive(block[k], unit.faces, FLOOR, normals=unit.normals,
                                                           check=False), z1 - z0, base_z=z0)
            storey_uvs = uvs_by_height[height]
        out.append(Primitive.of_arrays(kept[k], unit.faces, FLOOR + k, unit.normals, storey_uvs))
    return out


def _bands(ring: Ring, cuts: list[float], insets: Insets, base: float, eave: float) -> Primitive | None:
    """The cornice bands (at every storey line and the eaves) and the plinth, as one
    primitive; None without either.

    Bands reach BAND_EMBED_M into the wall, so they are shells of their own rather than
    sharing (and doubling) the wall's edges.
    """
    if not (insets.cornice_m > 0 or insets.plinth_m > 0):
        return None
    drawn = np.array(ring, dtype=np.float64)
    embedded = _offset(drawn, -BAND_EMBED_M)
    if embedded is None:
        return None
    bands = FlatMesh(INSET)
    if insets.cornice_m > 0:
        outer = _offset(drawn, insets.cornice_m)
        if outer is not None:
            for z in cuts[1:]:
                _band(bands, embedded, outer, z - insets.cornice_height_m, z)
    if insets.plinth_m > 0:
        outer = _offset(drawn, insets.plinth_m)
        if outer is not None:
            _band(bands, embedded, outer, base, base + min(insets.plinth_height_m, eave - base))
    return bands.primitive() if len(bands.lengths) > 0 else None
