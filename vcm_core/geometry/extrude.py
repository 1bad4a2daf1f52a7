"""Batched prism extrusion: many footprints to flat-roofed meshes in a few numpy passes.

Footprints arrive as one flat coordinate array with ring and polygon offsets, the
layout GeoArrow and shapely's ``to_ragged_array`` use. Walls, roofs and floors of
all footprints are built at once; only the roof triangulation (earcut) loops, and
that loop does nothing but call earcut.
"""

from __future__ import annotations

from dataclasses import dataclass

import mapbox_earcut
import numpy as np

from vcm_core.scene import Primitive


@dataclass
class Footprints:
    """Polygons as flat arrays.

    ``coords`` (N, 2) holds every ring's vertices without the closing repeat;
    ring ``r`` is ``coords[ring_offsets[r]:ring_offsets[r + 1]]``; polygon ``p`` owns
    rings ``poly_offsets[p]:poly_offsets[p + 1]``, the first being its exterior.
    Exteriors must run counter-clockwise and holes clockwise.
    """

    coords: np.ndarray
    ring_offsets: np.ndarray
    poly_offsets: np.ndarray

    @property
    def count(self) -> int:
        return len(self.poly_offsets) - 1

    @classmethod
    def from_rings(cls, polygons: list[list[np.ndarray]]) -> Footprints:
        """From a list of polygons, each a list of (k, 2) rings (exterior first).

        Rings may run either way: each is turned to the winding :func:`extrude` needs
        (exteriors counter-clockwise, holes clockwise), since a ring the wrong way round
        would give a solid that does not close.
        """
        rings = [wound(np.asarray(r, dtype=np.float64).reshape(-1, 2), exterior=k == 0)
                 for poly in polygons for k, r in enumerate(poly)]
        ring_sizes = np.array([len(r) for r in rings], dtype=np.int64)
        poly_sizes = np.array([len(p) for p in polygons], dtype=np.int64)
        coords = np.concatenate(rings) if rings else np.zeros((0, 2))
        return cls(coords, np.concatenate([[0], np.cumsum(ring_sizes)]),
                   np.concatenate([[0], np.cumsum(poly_sizes)]))


def wound(ring: np.ndarray, *, exterior: bool) -> np.ndarray:
    """``ring`` counter-clockwise for an exterior, clockwise for a hole (shoelace sign)."""
    x, y = ring[:, 0], ring[:, 1]
    twice_area = float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    return ring[::-1].copy() if (twice_area > 0) != exterior else ring


@dataclass
class Extruded:
    """Walls and caps (roof and floor) of every footprint, sliceable per footprint.

    Wall vertices come four per footprint edge, in footprint order, so footprint
    ``p`` owns wall vertices ``4 * coord_offsets[p]`` to ``4 * coord_offsets[p + 1]``.
    Cap vertices are the footprint's outline twice, at the top then at the bottom.
    Wall indices and cap normals depend only on a footprint's vertex count and are
    made once per count (see :meth:`_pattern`).
    """

    wall_vertices: np.ndarray  # (4n, 3)
    wall_normals: np.ndarray  # (4n, 3) float32
    cap_vertices: np.ndarray  # (2n, 3)
    cap_faces: np.ndarray  # (2t, 3) uint32, local to each footprint's slice
    coord_offsets: np.ndarray
    tri_offsets: np.ndarray

    def __post_init__(self) -> None:
        self._shared: dict[tuple[str, int], np.ndarray] = {}

    def _pattern(self, kind: str, k: int) -> np.ndarray:
        """Arrays that depend only on a footprint's vertex count, made once per count, so
        that exporters can write them once (wall indices, cap normals)."""
        found = self._shared.get((kind, k))
        if found is None:
            if kind == "wall_faces":
                found = (np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
                         + (4 * np.arange(k, dtype=np.uint32))[:, None, None]).reshape(-1, 3)
            else:
                found = np.zeros((2 * k, 3), dtype=np.float32)
                found[:k, 2], found[k:, 2] = 1.0, -1.0
            self._shared[(kind, k)] = found
        return found

    def primitives(self, p: int, wall_material: int, roof_material: int) -> list[Primitive]:
        """Footprint ``p`` as two primitives: its walls, and its roof with the floor."""
        c0, c1 = int(self.coord_offsets[p]), int(self.coord_offsets[p + 1])
        t0, t1 = int(self.tri_offsets[p]), int(self.tri_offsets[p + 1])
        k = c1 - c0
        return [
            Primitive(self.wall_vertices[4 * c0:4 * c1], self._pattern("wall_faces", k), wall_material,
                      normals=self.wall_normals[4 * c0:4 * c1], check=False),
            Primitive(self.cap_vertices[2 * c0:2 * c1], self.cap_faces[2 * t0:2 * t1], roof_material,
                      normals=self._pattern("cap_normals", k), check=False),
        ]


def _triangulate(fp: Footprints) -> tuple[np.ndarray, np.ndarray]:
    """Earcut every polygon; return triangles (indices local to each polygon) and counts."""
    coords, rings, polys = fp.coords, fp.ring_offsets, fp.poly_offsets
    ends_all = rings.astype(np.uint32)
    earcut = mapbox_earcut.triangulate_float64
    out: list[np.ndarray] = []
    counts = np.zeros(fp.count, dtype=np.int64)
    for p in range(fp.count):
        r0, r1 = polys[p], polys[p + 1]
        v0 = rings[r0]
        t = earcut(coords[v0:rings[r1]], ends_all[r0 + 1:r1 + 1] - ends_all[r0])
        counts[p] = len(t)
        out.append(t)
    tris = np.concatenate(out).reshape(-1, 3) if out else np.zeros((0, 3), dtype=np.uint32)
    return tris, counts // 3


def _cross(coords: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Twice the signed area of each triangle (rows of global vertex indices)."""
    p0, p1, p2 = coords[tri[:, 0]], coords[tri[:, 1]], coords[tri[:, 2]]
    return (p1[:, 0] - p0[:, 0]) * (p2[:, 1] - p0[:, 1]) - (p1[:, 1] - p0[:, 1]) * (p2[:, 0] - p0[:, 0])


def extrude(fp: Footprints, bottoms: np.ndarray, tops: np.ndarray) -> Extruded:
    """Extrude each footprint from ``bottoms[p]`` to ``tops[p]`` (metres, up)."""
    coords = fp.coords
    n = len(coords)
    ring_sizes = np.diff(fp.ring_offsets)
    poly_of_ring = np.repeat(np.arange(fp.count), np.diff(fp.poly_offsets))
    poly_of_vertex = np.repeat(poly_of_ring, ring_sizes)
    coord_offsets = fp.ring_offsets[fp.poly_offsets]
    local_i = np.arange(n) - coord_offsets[poly_of_vertex]
    nxt = np.arange(1, n + 1)
    nxt[fp.ring_offsets[1:] - 1] = fp.ring_offsets[:-1]
    z0 = bottoms[poly_of_vertex]
    z1 = tops[poly_of_vertex]

    # Four vertices per edge a->b: a-bottom, b-bottom, b-top, a-top (counter-clockwise
    # seen from outside, since exteriors run counter-clockwise and holes clockwise).
    b = coords[nxt]
    wall = np.empty((n, 4, 3), dtype=np.float32)
    wall[:, 0, :2] = coords
    wall[:, 1, :2] = b
    wall[:, 2, :2] = b
    wall[:, 3, :2] = coords
    wall[:, :2, 2] = z0[:, None]
    wall[:, 2:, 2] = z1[:, None]
    d = b - coords
    length = np.hypot(d[:, 0], d[:, 1])
    length[length == 0] = 1.0
    normals = np.zeros((n, 4, 3), dtype=np.float32)
    normals[:, :, 0] = (d[:, 1] / length)[:, None]
    normals[:, :, 1] = (-d[:, 0] / length)[:, None]

    tris, tri_counts = _triangulate(fp)
    tri_poly = np.repeat(np.arange(fp.count), tri_counts)
    # Earcut's output winding is not documented (mapbox_earcut gives counter-clockwise
    # here); it is the same for all triangles of one polygon, so test each polygon's
    # first triangle and flip whole polygons, falling back to a per-triangle test where
    # that first triangle is degenerate.
    if len(tris):
        tri_start = np.concatenate([[0], np.cumsum(tri_counts)])[:-1]
        has = tri_counts > 0
        cross = np.zeros(fp.count)
        cross[has] = _cross(coords, tris[tri_start[has]].astype(np.int64) + coord_offsets[:-1][has][:, None])
        flat = has & (np.abs(cross) < 1e-9)
        if flat.any():
            sel = np.flatnonzero(flat[tri_poly])
            c = _cross(coords, tris[sel].astype(np.int64) + coord_offsets[tri_poly[sel]][:, None])
            np.add.at(cross, tri_poly[sel], c)
        flip = (cross < 0)[tri_poly]
        if flip.any():
            tris[flip] = tris[flip][:, ::-1]

    # Caps per footprint: its outline at the top, then again at the bottom.
    k_of_vertex = np.diff(coord_offsets)[poly_of_vertex]
    top_pos = 2 * coord_offsets[poly_of_vertex] + local_i
    caps = np.empty((2 * n, 3), dtype=np.float32)
    caps[top_pos, :2] = coords
    caps[top_pos, 2] = z1
    caps[top_pos + k_of_vertex, :2] = coords
    caps[top_pos + k_of_vertex, 2] = z0
    k_of_tri = np.diff(coord_offsets)[tri_poly].astype(np.uint32)
    t = len(tris)
    tri_offsets = np.concatenate([[0], np.cumsum(tri_counts)])
    rank = np.arange(t) - tri_offsets[:-1][tri_poly]
    roof_pos = 2 * tri_offsets[:-1][tri_poly] + rank
    cap_faces = np.empty((2 * t, 3), dtype=np.uint32)
    cap_faces[roof_pos] = tris
    cap_faces[roof_pos + tri_counts[tri_poly]] = tris[:, ::-1] + k_of_tri[:, None]
    return Extruded(wall.reshape(-1, 3), normals.reshape(-1, 3), caps, cap_faces, coord_offsets, tri_offsets)
