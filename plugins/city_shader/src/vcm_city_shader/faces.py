"""Face-level geometry the styles share: flat faces, their light, their planes and
texture coordinates in metres, and a node's welded mesh for its edges."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vcm_city_shader.kernel import (
    FACET_NORMAL_DIGITS,
    FACET_PLANE_M,
    KEY_LIGHT_AZIMUTH_DEG,
    KEY_LIGHT_ELEVATION_DEG,
    LEVEL_SLOPE,
    WELD_DIGITS,
)
from vcm_core.geometry.normals import face_normals
from vcm_core.scene import Node, Primitive, Scene, Sun


@dataclass
class Flat:
    """Many primitives' faces, each face with corners of its own: ``corners`` (3m, 3),
    face ``normals`` (m, 3), ``uvs`` (3m, 2) where every primitive had them, and where
    each primitive's faces start (``starts``, p + 1 entries), so that per-face results
    go back to their primitives as slices. One batch takes a whole city in a few numpy
    passes instead of a few per primitive."""

    corners: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray | None
    starts: np.ndarray

    @property
    def count(self) -> int:
        return len(self.normals)

    @property
    def primitive_of_face(self) -> np.ndarray:
        return np.repeat(np.arange(len(self.starts) - 1), np.diff(self.starts))


def flat(prims: list[Primitive]) -> Flat:
    """The faces of ``prims``, in order, as one :class:`Flat` batch."""
    counts = np.array([p.triangle_count for p in prims], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)])
    corners = np.concatenate([p.vertices.astype(np.float64)[p.faces.ravel()] for p in prims]) if prims \
        else np.zeros((0, 3))
    normals = np.cross(corners[1::3] - corners[0::3], corners[2::3] - corners[0::3])
    normals /= np.maximum(np.linalg.norm(normals, axis=1), 1e-12)[:, None]
    uvs = None
    if prims and all(p.uvs is not None for p in prims):
        uvs = np.concatenate([np.asarray(p.uvs, dtype=np.float32)[p.faces.ravel()] for p in prims])
    return Flat(corners, normals, uvs, starts)


_OWN_FACES: dict[int, np.ndarray] = {}


def own_faces(count: int) -> np.ndarray:
    """Faces ``(0, 1, 2), (3, 4, 5), ...`` for ``count`` faces with corners of their own:
    one array per count, shared (so the glTF exporter writes it once)."""
    found = _OWN_FACES.get(count)
    if found is None:
        found = _OWN_FACES[count] = np.arange(3 * count, dtype=np.uint32).reshape(-1, 3)
    return found


def part(faces: Flat, first: int, last: int, material: int, *, uvs: np.ndarray | None = None,
         colors: np.ndarray | None = None) -> Primitive:
    """Faces ``first`` to ``last`` of the batch as a primitive of ``material``; ``uvs`` and
    ``colors`` are per corner of the whole batch. Styled materials are unlit, so the
    part carries no normals (a viewer that wants them makes flat ones, as glTF asks)."""
    a, b = 3 * first, 3 * last
    prim = Primitive.of_arrays(faces.corners[a:b], own_faces(last - first), material,
                               uvs=None if uvs is None else uvs[a:b])
    prim.colors = None if colors is None else colors[a:b]
    return prim


def light_direction(scene: Scene) -> np.ndarray:
    """Towards the light the styles shade by: the scene's sun, or a key light when it is down."""
    sun = scene.sun if scene.sun.up else Sun(azimuth_deg=KEY_LIGHT_AZIMUTH_DEG,
                                             elevation_deg=KEY_LIGHT_ELEVATION_DEG)
    return sun.direction_to_sun()


def lambert(normals: np.ndarray, towards_light: np.ndarray) -> np.ndarray:
    """Lambert's cosine per face, 0 for faces turned away."""
    return np.clip(normals @ towards_light, 0.0, 1.0)


def plane_axes(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per face, two unit axes in its plane: along (horizontal, along a wall or a roof's
    eave) and up (up the wall or the slope); level faces take east and north."""
    along = np.column_stack([-normals[:, 1], normals[:, 0], np.zeros(len(normals))])
    length = np.linalg.norm(along, axis=1)
    level = (np.abs(normals[:, 2]) > LEVEL_SLOPE) | (length < 1e-9)
    along[level] = (1.0, 0.0, 0.0)
    along /= np.maximum(np.linalg.norm(along, axis=1), 1e-12)[:, None]
    up = np.cross(normals, along)
    up[level] = (0.0, 1.0, 0.0)
    return along, up


def metre_uvs(faces: Flat, tile_m: float) -> np.ndarray:
    """Texture coordinates of every corner in metres along its face's plane axes, over
    ``tile_m``: a texture tiles once per ``tile_m`` everywhere, on walls and roofs alike."""
    along, up = plane_axes(faces.normals)
    a, u = np.repeat(along, 3, axis=0), np.repeat(up, 3, axis=0)
    return np.column_stack([(faces.corners * a).sum(axis=1), (faces.corners * u).sum(axis=1)]) / tile_m


def facet_ids(faces: Flat) -> np.ndarray:
    """Per face, which flat facet (faces of one plane, of one primitive) it belongs to."""
    normals = np.round(faces.normals, FACET_NORMAL_DIGITS)
    offsets = np.round((faces.normals * faces.corners[0::3]).sum(axis=1) / FACET_PLANE_M)
    keys = np.column_stack([faces.primitive_of_face, normals, offsets])
    _, ids = np.unique(keys, axis=0, return_inverse=True)
    return ids.ravel()


def facet_uvs(faces: Flat) -> np.ndarray:
    """Texture coordinates running 0-1 over each facet's extent in its plane, so that one
    image covers each wall or roof plane once."""
    along, up = plane_axes(faces.normals)
    a, u = np.repeat(along, 3, axis=0), np.repeat(up, 3, axis=0)
    coords = np.column_stack([(faces.corners * a).sum(axis=1), (faces.corners * u).sum(axis=1)])
    ids = np.repeat(facet_ids(faces), 3)
    count = int(ids.max()) + 1 if len(ids) else 0
    lo = np.full((count, 2), np.inf)
    hi = np.full((count, 2), -np.inf)
    np.minimum.at(lo, ids, coords)
    np.maximum.at(hi, ids, coords)
    span = np.maximum(hi - lo, 1e-6)
    return (coords - lo[ids]) / span[ids]


@dataclass
class Welded:
    """Nodes' triangles with corners merged by position (for their edges), in each
    node's own frame (as its primitives are). Node k's corners are rows
    ``vertex_starts[k]:vertex_starts[k + 1]``, its faces ``face_starts[k]:...``."""

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    vertex_starts: np.ndarray
    face_starts: np.ndarray

    def node_of_vertex(self) -> np.ndarray:
        return np.repeat(np.arange(len(self.vertex_starts) - 1), np.diff(self.vertex_starts))


def welded(nodes: list[Node]) -> Welded:
    """The welded meshes of ``nodes``, in one batch; corners of different nodes never merge."""
    prims = [(k, p) for k, node in enumerate(nodes) for p in node.primitives if p.triangle_count]
    empty = np.zeros(len(nodes) + 1, dtype=np.int64)
    if not prims:
        return Welded(np.zeros((0, 3)), np.zeros((0, 3), np.int64), np.zeros((0, 3)), empty, empty)
    sizes = np.array([len(p.vertices) for _, p in prims])
    owners = np.array([k for k, _ in prims])
    bases = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    v = np.concatenate([p.vertices for _, p in prims]).astype(np.float64)
    f = np.concatenate([p.faces for _, p in prims]).astype(np.int64)
    f += np.repeat(bases, [p.triangle_count for _, p in prims])[:, None]
    node_of_vertex = np.repeat(owners, sizes)
    node_of_face = np.repeat(owners, [p.triangle_count for _, p in prims])
    # Sort corners by node, then position; a run of equal keys is one welded corner.
    grid = np.round(v * 10 ** WELD_DIGITS).astype(np.int64)
    order = np.lexsort((grid[:, 2], grid[:, 1], grid[:, 0], node_of_vertex))
    keys = np.column_stack([node_of_vertex, grid])[order]
    new = np.r_[True, (keys[1:] != keys[:-1]).any(axis=1)]
    welded_id = np.empty(len(v), dtype=np.int64)
    welded_id[order] = np.cumsum(new) - 1
    corners = v[order[new]]
    faces = welded_id[f]
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    faces, face_nodes = faces[keep], node_of_face[keep]
    vertex_starts = np.searchsorted(keys[new][:, 0], np.arange(len(nodes) + 1))
    face_starts = np.searchsorted(face_nodes, np.arange(len(nodes) + 1))
    return Welded(corners, faces, face_normals(corners, faces), vertex_starts, face_starts)


def edge_faces(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every undirected edge once, (e, 2) sorted pairs, with for each of its faces' rows
    (``edge_of`` and ``face_of``, aligned)."""
    pairs = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    face_of = np.tile(np.arange(len(faces)), 3)
    span = int(pairs.max()) + 1 if len(pairs) else 1
    codes, edge_of = np.unique(pairs[:, 0] * span + pairs[:, 1], return_inverse=True)
    return np.column_stack([codes // span, codes % span]), edge_of.ravel(), face_of


def dihedral_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The angle between face normals ``a`` and ``b`` (rows), degrees."""
    return np.degrees(np.arccos(np.clip((a * b).sum(axis=1), -1.0, 1.0)))


def tone_levels(tones: int, floor: float) -> np.ndarray:
    """``tones`` brightnesses from ``floor`` to 1, darkest first."""
    return floor + (1.0 - floor) * np.arange(tones) / max(tones - 1, 1)
