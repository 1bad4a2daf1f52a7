"""Greedy half-edge collapse with Hoppe's energy: the whole sequence, finest to coarsest.

A half-edge collapse ``a -> b`` moves vertex ``a`` onto its neighbour ``b``: every face
holding ``a`` then holds ``b``, and the two faces holding both vanish. No vertex ever
takes a new position, so every level's corners are the input's own (bit for bit), and
per-vertex attributes (normals, UVs, morph targets, skin weights) carry over unchanged;
the inverse, a vertex split, is cheap to record and to replay (:mod:`.record`).

The energy of a collapse, after Hoppe's *Progressive Meshes* (1996), in the order its
terms are added:

- ``E_dist``: the squared distance of ``b`` to the planes of the faces ``a`` and ``b``
  have held, weighted by their areas (Garland and Heckbert's quadrics, which stand in
  for Hoppe's point samples);
- ``E_spring``: :data:`~.kernel.SPRING` times the edge's squared length;
- ``E_scalar``: the squared change of ``a``'s attributes (morph target offsets),
  weighted by the caller;
- ``E_disc``: constraint planes along material boundaries, and
  :data:`~.kernel.DISCONTINUITY_PENALTY` for a collapse that changes the topology of the
  discontinuity curves (material boundaries and creases);
- for buildings, :data:`~.kernel.FOOTPRINT_PENALTY` for moving a wall's vertex sideways
  (the footprint changes) and :data:`~.kernel.MATERIAL_LOSS_PENALTY` for a collapse that
  removes the last faces of a material (a storey, a roof);
- the height term for buildings, :data:`~.kernel.HEIGHT_PENALTY`.

A vertex's cost is multiplied by its weight (a recipe's protected regions). Collapses
that would break the mesh are never made: they must keep it manifold (the link
condition) and every face unfolded and with area, move a vertex only within its class
(a building's base stays on the ground) and leave each class its least number of
vertices. Locked vertices (on open or non-manifold edges) never move.

Written in plain typed Python on lists of floats and compiled by mypyc at install.
"""

from __future__ import annotations

import heapq
import math

from vcm_polygon_reductor import kernel

#: Edge flags in :attr:`_Mesh.edges`.
SHARP = 1


class Energy:
    """How much each term of the energy weighs (the caller's options)."""

    def __init__(self, crease_cos: float = kernel.CREASE_COS, attribute_weight: float = 0.0,
                 keep_height: bool = False, keep_volume: bool = False) -> None:
        self.crease_cos = crease_cos
        self.attribute_weight = attribute_weight
        self.keep_height = keep_height
        #: A closed solid keeps at least kernel.MIN_VOLUME_SHARE of its volume.
        self.keep_volume = keep_volume


class Sequence:
    """The collapses made, in order, and when each face vanished.

    ``moved[k] -> onto[k]`` is the k-th collapse, ``energy[k]`` its energy and
    ``deviation[k]`` the distance (metres) it stands for; ``dies[f]`` is the collapse
    at which face ``f`` vanished, -1 for faces of the coarsest mesh.
    """

    def __init__(self, faces: int) -> None:
        self.moved: list[int] = []
        self.onto: list[int] = []
        self.energy: list[float] = []
        self.deviation: list[float] = []
        self.dies: list[int] = [-1] * faces


def _plane_quadric(q: list[float], at: int, a: float, b: float, c: float, d: float, w: float) -> None:
    """Add ``w`` times the quadric of the plane ``ax + by + cz + d = 0`` to ``q[at:at+10]``."""
    q[at] += w * a * a
    q[at + 1] += w * a * b
    q[at + 2] += w * a * c
    q[at + 3] += w * a * d
    q[at + 4] += w * b * b
    q[at + 5] += w * b * c
    q[at + 6] += w * b * d
    q[at + 7] += w * c * c
    q[at + 8] += w * c * d
    q[at + 9] += w * d * d


def _quadric_at(q: list[float], i: int, j: int, x: float, y: float, z: float) -> float:
    """The sum of quadrics ``i`` and ``j`` evaluated at the point (x, y, z)."""
    a2 = q[i] + q[j]
    ab = q[i + 1] + q[j + 1]
    ac = q[i + 2] + q[j + 2]
    ad = q[i + 3] + q[j + 3]
    b2 = q[i + 4] + q[j + 4]
    bc = q[i + 5] + q[j + 5]
    bd = q[i + 6] + q[j + 6]
    c2 = q[i + 7] + q[j + 7]
    cd = q[i + 8] + q[j + 8]
    d2 = q[i + 9] + q[j + 9]
    return (a2 * x * x + 2.0 * ab * x * y + 2.0 * ac * x * z + 2.0 * ad * x + b2 * y * y
            + 2.0 * bc * y * z + 2.0 * bd * y + c2 * z * z + 2.0 * cd * z + d2)


class _Mesh:
    """The mesh as the loop changes it: faces, incidence, sharp edges, quadrics."""

    def __init__(self, xyz: list[float], tri: list[int], key: list[int]) -> None:
        self.xyz = xyz
        self.tri = list(tri)
        self.key = key
        n = len(xyz) // 3
        self.n = n
        self.faces_of: list[list[int]] = [[] for _ in range(n)]
        for f in range(len(tri) // 3):
            for c in range(3):
                self.faces_of[tri[3 * f + c]].append(f)
        self.edges: dict[int, int] = {}
        self.sharp: list[int] = []  # each vertex's sharp edges (count_sharp)
        self.quadric = [0.0] * (10 * n)  # the energy's: face planes and constraint planes
        self.shape = [0.0] * (10 * n)  # the geometry's: face planes only, for the deviation
        self.area = [0.0] * n  # the number of planes in the shape quadric

    def edge_key(self, u: int, v: int) -> int:
        return u * self.n + v if u < v else v * self.n + u

    def normal(self, f: int, moved: int, to: int) -> tuple[float, float, float]:
        """Face ``f``'s unnormalised normal, with vertex ``moved`` taken to ``to``."""
        xyz, tri = self.xyz, self.tri
        i, j, k = tri[3 * f], tri[3 * f + 1], tri[3 * f + 2]
        if i == moved:
            i = to
        elif j == moved:
            j = to
        elif k == moved:
            k = to
        ux, uy, uz = xyz[3 * j] - xyz[3 * i], xyz[3 * j + 1] - xyz[3 * i + 1], xyz[3 * j + 2] - xyz[3 * i + 2]
        vx, vy, vz = xyz[3 * k] - xyz[3 * i], xyz[3 * k + 1] - xyz[3 * i + 1], xyz[3 * k + 2] - xyz[3 * i + 2]
        return uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx

    def ring(self, v: int) -> list[int]:
        """``v``'s neighbours, in increasing order."""
        seen: set[int] = set()
        tri = self.tri
        for f in self.faces_of[v]:
            for c in range(3):
                w = tri[3 * f + c]
                if w != v:
                    seen.add(w)
        return sorted(seen)

    def around(self, v: int) -> dict[int, list[int]]:
        """``v``'s neighbours, each with the faces that hold both (one pass over ``v``'s faces)."""
        out: dict[int, list[int]] = {}
        tri = self.tri
        for f in self.faces_of[v]:
            for c in range(3):
                w = tri[3 * f + c]
                if w != v:
                    if w in out:
                        out[w].append(f)
                    else:
                        out[w] = [f]
        return out

    def holds(self, f: int, v: int) -> bool:
        tri = self.tri
        return tri[3 * f] == v or tri[3 * f + 1] == v or tri[3 * f + 2] == v

    def third(self, f: int, u: int, v: int) -> int:
        tri = self.tri
        for c in range(3):
            w = tri[3 * f + c]
            if w != u and w != v:
                return w
        return -1

    def count_sharp(self) -> None:
        """Each vertex's number of sharp edges, from :attr:`edges` (kept up by collapses)."""
        self.sharp = [0] * self.n
        for e, flags in self.edges.items():
            if flags & SHARP:
                self.sharp[e // self.n] += 1
                self.sharp[e % self.n] += 1


def _unit_normal(mesh: _Mesh, f: int) -> tuple[float, float, float, float]:
    """Face ``f``'s unit normal and twice its area."""
    nx, ny, nz = mesh.normal(f, -1, -1)
    length = math.sqrt(nx * nx + ny * ny + nz * nz)
    if length <= kernel.NO_AREA_M2:
        return 0.0, 0.0, 0.0, 0.0
    return nx / length, ny / length, nz / length, length


def _plane_quadrics(mesh: _Mesh, units: list[tuple[float, float, float, float]]) -> None:
    """Each vertex's quadrics from the planes of its faces, each plane once.

    The energy's quadric weighs a plane by the area of all the faces that lie in it (a
    wall, however many storey strips and triangles it is made of), so that moving a
    corner off a wall costs what it does to the wall, not to the sliver of it the
    corner's own faces happen to be. The shape quadric weighs each plane 1, for the
    root-mean-square distance to the planes (:meth:`_Loop.deviation`).
    """
    xyz, tri = mesh.xyz, mesh.tri
    faces = len(tri) // 3
    region_of: dict[tuple[int, int, int, int], int] = {}
    planes: list[tuple[float, float, float, float]] = []
    region_area: list[float] = []
    face_region = [0] * faces
    for f in range(faces):
        nx, ny, nz, twice = units[f]
        i = tri[3 * f]
        d = -(nx * xyz[3 * i] + ny * xyz[3 * i + 1] + nz * xyz[3 * i + 2])
        key = (round(nx * kernel.PLANE_NORMAL_STEPS), round(ny * kernel.PLANE_NORMAL_STEPS),
               round(nz * kernel.PLANE_NORMAL_STEPS), round(d / kernel.PLANE_OFFSET_M))
        region = region_of.get(key, -1)
        if region < 0:
            region = region_of[key] = len(planes)
            planes.append((nx, ny, nz, d))
            region_area.append(0.0)
        region_area[region] += 0.5 * twice
        face_region[f] = region
    for v in range(mesh.n):
        seen: list[int] = []
        for f in mesh.faces_of[v]:
            region = face_region[f]
            if region in seen:
                continue
            seen.append(region)
            a, b, c, d = planes[region]
            _plane_quadric(mesh.quadric, 10 * v, a, b, c, d, region_area[region])
            _plane_quadric(mesh.shape, 10 * v, a, b, c, d, 1.0)
            mesh.area[v] += 1.0


def _set_up(mesh: _Mesh, crease_cos: float) -> list[bool]:
    """Face quadrics, sharp edges and their constraint planes; returns which vertices must
    stay (on an open or non-manifold edge, or where faces meet at one vertex only)."""
    tri = mesh.tri
    faces = len(tri) // 3
    units: list[tuple[float, float, float, float]] = [_unit_normal(mesh, f) for f in range(faces)]
    _plane_quadrics(mesh, units)
    # Each undirected edge with the faces on it, from the directed edges of every face.
    on_edge: dict[int, list[int]] = {}
    directed: dict[int, int] = {}
    locked = [False] * mesh.n
    for f in range(faces):
        for c in range(3):
            u, v = tri[3 * f + c], tri[3 * f + (c + 1) % 3]
            on_edge.setdefault(mesh.edge_key(u, v), []).append(f)
            directed[u * mesh.n + v] = directed.get(u * mesh.n + v, 0) + 1
    for e, held in on_edge.items():
        u, v = e // mesh.n, e % mesh.n
        if len(held) != 2 or directed.get(u * mesh.n + v, 0) != 1 or directed.get(v * mesh.n + u, 0) != 1:
            locked[u] = locked[v] = True  # open, non-manifold or inconsistently wound
            mesh.edges[e] = SHARP
            continue
        f, g = held[0], held[1]
        a, b = units[f], units[g]
        boundary = mesh.key[f] != mesh.key[g]
        crease = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < crease_cos
        mesh.edges[e] = SHARP if boundary or crease else 0
        if boundary:
            _boundary_planes(mesh, u, v, a, b)
    for v in range(mesh.n):
        if not locked[v] and not _one_fan(mesh, v):
            locked[v] = True
    mesh.count_sharp()
    return locked


def _boundary_planes(mesh: _Mesh, u: int, v: int, a: tuple[float, float, float, float],
                     b: tuple[float, float, float, float]) -> None:
    """Constraint planes through the boundary edge (u, v), perpendicular to each face."""
    xyz = mesh.xyz
    ex, ey, ez = xyz[3 * v] - xyz[3 * u], xyz[3 * v + 1] - xyz[3 * u + 1], xyz[3 * v + 2] - xyz[3 * u + 2]
    length2 = ex * ex + ey * ey + ez * ez
    for n in (a, b):
        px, py, pz = ey * n[2] - ez * n[1], ez * n[0] - ex * n[2], ex * n[1] - ey * n[0]
        norm = math.sqrt(px * px + py * py + pz * pz)
        if norm <= kernel.NO_AREA_M2:
            continue
        px, py, pz = px / norm, py / norm, pz / norm
        d = -(px * xyz[3 * u] + py * xyz[3 * u + 1] + pz * xyz[3 * u + 2])
        w = kernel.BOUNDARY_PLANE_WEIGHT * length2
        _plane_quadric(mesh.quadric, 10 * u, px, py, pz, d, w)
        _plane_quadric(mesh.quadric, 10 * v, px, py, pz, d, w)


def _cross(xyz: list[float], j: int, k: int) -> tuple[float, float, float]:
    """The cross product of the position vectors of vertices ``j`` and ``k``."""
    return (xyz[3 * j + 1] * xyz[3 * k + 2] - xyz[3 * j + 2] * xyz[3 * k + 1],
            xyz[3 * j + 2] * xyz[3 * k] - xyz[3 * j] * xyz[3 * k + 2],
            xyz[3 * j] * xyz[3 * k + 1] - xyz[3 * j + 1] * xyz[3 * k])


def _volume(mesh: _Mesh) -> float:
    """The volume the faces enclose (meaningful for closed solids only): over the faces
    (i, j, k), the sum of i . (j x k) / 6."""
    xyz, tri = mesh.xyz, mesh.tri
    total = 0.0
    for f in range(len(tri) // 3):
        i = tri[3 * f]
        cx, cy, cz = _cross(xyz, tri[3 * f + 1], tri[3 * f + 2])
        total += xyz[3 * i] * cx + xyz[3 * i + 1] * cy + xyz[3 * i + 2] * cz
    return total / 6.0


def _one_fan(mesh: _Mesh, v: int) -> bool:
    """Whether the faces around ``v`` form one closed fan (a manifold vertex)."""
    after: dict[int, int] = {}
    tri = mesh.tri
    for f in mesh.faces_of[v]:
        c = 0 if tri[3 * f] == v else (1 if tri[3 * f + 1] == v else 2)
        after[tri[3 * f + (c + 1) % 3]] = tri[3 * f + (c + 2) % 3]
    if len(after) != len(mesh.faces_of[v]) or not after:
        return False
    start = next(iter(after))
    w, steps = after[start], 1
    while w != start and w in after and steps <= len(after):
        w, steps = after[w], steps + 1
    return w == start and steps == len(after)


class _Loop:
    """One simplification: the mesh, the vertices' classes and weights, and the queue."""

    def __init__(self, xyz: list[float], tri: list[int], key: list[int], vclass: list[int],
                 floors: list[int], top: list[bool], weight: list[float], attrs: list[float],
                 attr_dim: int, energy: Energy) -> None:
        self.mesh = _Mesh(xyz, tri, key)
        self.locked = _set_up(self.mesh, energy.crease_cos)
        self.first_normal = [self.mesh.normal(f, -1, -1) for f in range(len(tri) // 3)]
        self.on_wall = [False] * self.mesh.n  # on a vertical face: its sideways moves change the footprint
        for f in range(len(tri) // 3):
            nx, ny, nz = self.first_normal[f]
            if nz * nz <= kernel.WALL_SINE2 * (nx * nx + ny * ny + nz * nz):
                for c in range(3):
                    self.on_wall[tri[3 * f + c]] = True
        self.volume = _volume(self.mesh)
        self.least_volume = kernel.MIN_VOLUME_SHARE * self.volume
        self.vclass, self.floors, self.top, self.weight = vclass, floors, top, weight
        self.attrs, self.attr_dim, self.energy = attrs, attr_dim, energy
        self.left = [0] * len(floors)
        for c in vclass:
            self.left[c] += 1
        self.key_left: dict[int, int] = {}  # faces left of each material key
        for k in key:
            self.key_left[k] = self.key_left.get(k, 0) + 1
        self.alive = [True] * self.mesh.n
        self.stamp = [0] * self.mesh.n
        self.queue: list[tuple[float, int, int, int]] = []

    def cost(self, a: int, b: int, closing: list[int]) -> float:
        """The energy of collapsing ``a`` onto ``b`` (validity aside); ``closing`` holds the
        faces that would close up (those holding both)."""
        mesh = self.mesh
        xyz = mesh.xyz
        x, y, z = xyz[3 * b], xyz[3 * b + 1], xyz[3 * b + 2]
        dx, dy, dz = xyz[3 * a] - x, xyz[3 * a + 1] - y, xyz[3 * a + 2] - z
        e = max(_quadric_at(mesh.quadric, 10 * a, 10 * b, x, y, z), 0.0)
        if self.energy.keep_height and self.on_wall[a] and e > kernel.NO_FOOTPRINT_CHANGE \
                and dx * dx + dy * dy > kernel.NO_FOOTPRINT_CHANGE:
            e += kernel.FOOTPRINT_PENALTY * (dx * dx + dy * dy)  # a wall's corner moves sideways
        e += kernel.SPRING * (dx * dx + dy * dy + dz * dz)
        if self.attr_dim:
            dim = self.attr_dim
            change = 0.0
            for k in range(dim):
                d = self.attrs[a * dim + k] - self.attrs[b * dim + k]
                change += d * d
            e += self.energy.attribute_weight * change
        if self.changes_curves(a, b):
            e += kernel.DISCONTINUITY_PENALTY * (dx * dx + dy * dy + dz * dz)
        if self.ends_a_material(closing):
            e += kernel.MATERIAL_LOSS_PENALTY
        if self.energy.keep_height and self.top[a] and not self.top[b]:
            e += kernel.HEIGHT_PENALTY
        return e * self.weight[a]

    def ends_a_material(self, closing: list[int]) -> bool:
        """Whether the faces that close up are the last of their material key."""
        gone: dict[int, int] = {}
        for f in closing:
            k = self.mesh.key[f]
            gone[k] = gone.get(k, 0) + 1
        for k, n in gone.items():
            if self.key_left[k] <= n:
                return True
        return False

    def changes_curves(self, a: int, b: int) -> bool:
        """Whether moving ``a`` to ``b`` changes the discontinuity curves' topology: ``a``
        is on sharp edges, and is not an inner point of one curve moving along it."""
        mesh = self.mesh
        sharp = mesh.sharp[a]
        if sharp == 0:
            return False
        return sharp != 2 or not (mesh.edges.get(mesh.edge_key(a, b), 0) & SHARP)

    def valid(self, a: int, b: int, around: dict[int, list[int]]) -> bool:
        """Whether collapsing ``a`` onto ``b`` keeps the mesh manifold, unfolded and whole
        (``around``: :meth:`_Mesh.around` of ``a``)."""
        if self.locked[a] or self.vclass[a] != self.vclass[b]:
            return False
        if self.left[self.vclass[a]] <= self.floors[self.vclass[a]]:
            return False
        mesh = self.mesh
        closing = around.get(b)
        if closing is None or len(closing) != 2:
            return False
        shared = [mesh.third(f, a, b) for f in closing]
        ring_b = set(mesh.ring(b))
        common = sorted(w for w in around if w in ring_b)
        if len(common) != 2 or sorted(shared) != common:
            return False  # the link condition: the result would not be manifold
        for w in shared:
            if len(mesh.ring(w)) <= kernel.MIN_VALENCE:
                return False
        return self.unfolded(a, b)

    def unfolded(self, a: int, b: int) -> bool:
        """Whether every face that stays keeps its area and turns by less than 90 degrees."""
        mesh = self.mesh
        for f in mesh.faces_of[a]:
            if mesh.holds(f, b):
                continue
            ox, oy, oz = mesh.normal(f, -1, -1)
            nx, ny, nz = mesh.normal(f, a, b)
            new_len = math.sqrt(nx * nx + ny * ny + nz * nz)
            if new_len <= kernel.NO_AREA_M2:
                return False
            old_len = math.sqrt(ox * ox + oy * oy + oz * oz)
            if ox * nx + oy * ny + oz * nz <= kernel.FOLD_COS * old_len * new_len:
                return False
            fx, fy, fz = self.first_normal[f]  # nor may a face come to face away from where it did
            if fx * nx + fy * ny + fz * nz <= 0.0:
                return False
        if self.energy.keep_volume and self.volume + self.volume_change(a, b) < self.least_volume:
            return False
        return True

    def volume_change(self, a: int, b: int) -> float:
        """How much moving ``a`` to ``b`` changes the enclosed volume: over the faces (a, j, k)
        around ``a``, the sum of (b - a) . (j x k) / 6 (faces closing up count too)."""
        mesh = self.mesh
        xyz, tri = mesh.xyz, mesh.tri
        dx, dy, dz = xyz[3 * b] - xyz[3 * a], xyz[3 * b + 1] - xyz[3 * a + 1], xyz[3 * b + 2] - xyz[3 * a + 2]
        total = 0.0
        for f in mesh.faces_of[a]:
            c = 0 if tri[3 * f] == a else (1 if tri[3 * f + 1] == a else 2)
            cx, cy, cz = _cross(xyz, tri[3 * f + (c + 1) % 3], tri[3 * f + (c + 2) % 3])
            total += dx * cx + dy * cy + dz * cz
        return total / 6.0

    def offer(self, a: int) -> None:
        """Queue ``a``'s cheapest valid collapse, if it has one."""
        if self.locked[a]:
            return
        options: list[tuple[float, int]] = []
        around = self.mesh.around(a)
        for b, closing in around.items():
            if self.vclass[b] == self.vclass[a]:
                options.append((self.cost(a, b, closing), b))
        options.sort()
        for e, b in options:
            if self.valid(a, b, around):
                heapq.heappush(self.queue, (e, a, b, self.stamp[a]))
                return

    def collapse(self, a: int, b: int, k: int, out: Sequence) -> None:
        """Move ``a`` onto ``b``: the ``k``-th collapse."""
        mesh = self.mesh
        if self.energy.keep_volume:
            self.volume += self.volume_change(a, b)
        sharp = mesh.sharp
        for w in mesh.ring(a):  # a's edges become b's, keeping their sharpness
            flags = mesh.edges.pop(mesh.edge_key(a, w), 0) & SHARP
            sharp[w] -= flags
            if w != b:
                kb = mesh.edge_key(b, w)
                before = mesh.edges.get(kb, 0)
                after = before | flags
                mesh.edges[kb] = after
                gained = (after & SHARP) - (before & SHARP)
                sharp[b] += gained
                sharp[w] += gained
        tri = mesh.tri
        for f in mesh.faces_of[a]:
            if mesh.holds(f, b):
                out.dies[f] = k
                self.key_left[mesh.key[f]] -= 1
                for c in range(3):
                    w = tri[3 * f + c]
                    if w != a:
                        mesh.faces_of[w].remove(f)
            else:
                for c in range(3):
                    if tri[3 * f + c] == a:
                        tri[3 * f + c] = b
                mesh.faces_of[b].append(f)
        mesh.faces_of[a] = []
        for i in range(10):
            mesh.quadric[10 * b + i] += mesh.quadric[10 * a + i]
            mesh.shape[10 * b + i] += mesh.shape[10 * a + i]
        mesh.area[b] += mesh.area[a]
        self.alive[a] = False
        self.left[self.vclass[a]] -= 1

    def run(self) -> Sequence:
        mesh = self.mesh
        out = Sequence(len(mesh.tri) // 3)
        for v in range(mesh.n):
            if mesh.faces_of[v]:
                self.offer(v)
            else:
                self.alive[v] = False
        while self.queue:
            e, a, b, stamp = heapq.heappop(self.queue)
            if stamp != self.stamp[a] or not self.alive[a] or not self.alive[b]:
                continue
            if not self.valid(a, b, mesh.around(a)):
                self.stamp[a] += 1
                self.offer(a)
                continue
            deviation = self.deviation(a, b)
            k = len(out.moved)
            self.collapse(a, b, k, out)
            out.moved.append(a)
            out.onto.append(b)
            out.energy.append(e)
            out.deviation.append(deviation)
            for v in [b] + mesh.ring(b):
                self.stamp[v] += 1
                self.offer(v)
        return out

    def deviation(self, a: int, b: int) -> float:
        """The root-mean-square distance (metres) of ``b`` from the face planes ``a`` and
        ``b`` stand for: their shape quadric's value over the number of planes in it."""
        mesh = self.mesh
        xyz = mesh.xyz
        e = _quadric_at(mesh.shape, 10 * a, 10 * b, xyz[3 * b], xyz[3 * b + 1], xyz[3 * b + 2])
        area = mesh.area[a] + mesh.area[b]
        if e <= kernel.NO_ENERGY or area <= kernel.NO_AREA_M2:
            return 0.0
        return math.sqrt(e / area)


def simplify(xyz: list[float], tri: list[int], key: list[int], vclass: list[int], floors: list[int],
             top: list[bool], weight: list[float], attrs: list[float], attr_dim: int,
             energy: Energy) -> Sequence:
    """Collapse the mesh as far as it validly goes, cheapest first.

    ``xyz`` holds the vertices' coordinates (x, y, z each), ``tri`` the faces' corners
    (three each, counter-clockwise seen from outside), ``key`` each face's material key
    (faces of different keys meet at a material boundary). ``vclass`` puts each vertex
    in a class (a vertex moves only onto one of its own class) that keeps at least
    ``floors[class]`` vertices; ``top`` marks a building's vertices at its full height;
    ``weight`` scales each vertex's energies; ``attrs`` holds ``attr_dim`` attribute
    values per vertex for ``E_scalar``.
    """
    return _Loop(xyz, tri, key, vclass, floors, top, weight, attrs, attr_dim, energy).run()
