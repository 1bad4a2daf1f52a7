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
from vcm_core.scene import Node, Primitive, Scene, Sun


@dataclass
class Flat:
    """A primitive's faces each with corners of their own: ``corners`` (3m, 3), face
    ``normals`` (m, 3) and, where the primitive had them, ``uvs`` (3m, 2)."""

    corners: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray | None

    @property
    def count(self) -> int:
        return len(self.normals)


def face_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1), 1e-12)[:, None]


def flat(prim: Primitive) -> Flat:
    f = prim.faces.astype(np.int64)
    corners = prim.vertices.astype(np.float64)[f.ravel()]
    uvs = None if prim.uvs is None else np.asarray(prim.uvs, dtype=np.float32)[f.ravel()]
    return Flat(corners, face_normals(prim.vertices, prim.faces), uvs)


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
    """Per face, which flat facet (faces of one plane) it belongs to."""
    normals = np.round(faces.normals, FACET_NORMAL_DIGITS)
    offsets = np.round((faces.normals * faces.corners[0::3]).sum(axis=1) / FACET_PLANE_M)
    keys = np.column_stack([normals, offsets])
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
    """A node's triangles with corners merged by position (for its edges), in the
    node's own frame (as its primitives are)."""

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray


def welded(node: Node) -> Welded:
    prims = [p for p in node.primitives if p.triangle_count]
    if not prims:
        return Welded(np.zeros((0, 3)), np.zeros((0, 3), np.int64), np.zeros((0, 3)))
    offsets = np.cumsum([0] + [len(p.vertices) for p in prims[:-1]])
    vertices = np.concatenate([p.vertices.astype(np.float64) for p in prims])
    faces = np.concatenate([p.faces.astype(np.int64) + o for p, o in zip(prims, offsets)])
    unique, inverse = np.unique(np.round(vertices, WELD_DIGITS), axis=0, return_inverse=True)
    faces = inverse.ravel()[faces]
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    faces = faces[keep]
    return Welded(unique, faces, face_normals(unique, faces))


def edge_faces(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every undirected edge once, (e, 2) sorted pairs, with for each of its faces' rows
    (``edge_of`` and ``face_of``, aligned)."""
    pairs = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    face_of = np.tile(np.arange(len(faces)), 3)
    pairs = np.sort(pairs, axis=1)
    edges, edge_of = np.unique(pairs, axis=0, return_inverse=True)
    return edges, edge_of.ravel(), face_of


def dihedral_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The angle between face normals ``a`` and ``b`` (rows), degrees."""
    return np.degrees(np.arccos(np.clip((a * b).sum(axis=1), -1.0, 1.0)))


def tone_levels(tones: int, floor: float) -> np.ndarray:
    """``tones`` brightnesses from ``floor`` to 1, darkest first."""
    return floor + (1.0 - floor) * np.arange(tones) / max(tones - 1, 1)
