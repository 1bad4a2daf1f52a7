"""A node's primitives as one indexed mesh for the collapse loop, and back.

Two kinds of mesh, by what their vertices carry:

- **Solids** (buildings, and any node asked to be one): flat-shaded, so each corner of
  the primitives is split by face. The vertices are welded by exact position into one
  closed mesh; each face keeps its material and, where the primitives have UVs, the
  affine map from position to UV of its own plane. A level's primitives are rebuilt
  flat, with each face's UVs from its map: coplanar merges lose no texture placement.
- **Surfaces** (heads, terrain): smooth, with per-vertex attributes (normals, UVs,
  morph targets, skin). Their vertices stay as they are, one mesh part per primitive
  with its own vertex range; a level keeps a subset of each primitive's vertices, with
  every attribute intact. Open edges and attribute seams stay put (their vertices are
  locked by the loop).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fnmatch import fnmatchcase

import numpy as np

from vcm_core.scene import Node, Primitive

#: Morph-target offsets below this (metres) leave a vertex out of a protected region.
MOVES_M = 1e-3


@dataclass
class Welded:
    """A node's geometry as one indexed mesh.

    ``positions`` (n, 3) float64 hold the input's values exactly; ``faces`` (m, 3)
    index them; ``material`` is each face's material ID and ``key`` its material key
    for the loop (material and UV map for solids, the primitive for surfaces).
    """

    solid: bool
    positions: np.ndarray
    faces: np.ndarray
    material: np.ndarray
    key: np.ndarray
    dtype: np.dtype
    uv_maps: np.ndarray | None = None  # solids: (m, 2, 4) maps from (x, y, z, 1) to UV
    parts: list[Primitive] = field(default_factory=list)  # surfaces: the primitives
    starts: np.ndarray | None = None  # surfaces: each primitive's first vertex
    dropped: int = 0  # faces that closed up on welding (no area)


def weld(node: Node, solid: bool) -> Welded:
    """``node``'s primitives as one mesh (see the module docstring)."""
    prims = [p for p in node.primitives if len(p.faces)]
    dtype = np.result_type(*[p.vertices.dtype for p in prims]) if prims else np.dtype(np.float64)
    sizes = np.array([len(p.vertices) for p in prims], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
    positions = np.concatenate([p.vertices.astype(np.float64) for p in prims]) if prims else np.zeros((0, 3))
    faces = np.concatenate([p.faces.astype(np.int64) + s for p, s in zip(prims, starts)]) if prims \
        else np.zeros((0, 3), np.int64)
    material = np.concatenate([np.full(len(p.faces), p.material, np.int64) for p in prims]) if prims \
        else np.zeros(0, np.int64)
    if not solid:
        part = np.concatenate([np.full(len(p.faces), i, np.int64) for i, p in enumerate(prims)]) if prims \
            else np.zeros(0, np.int64)
        return Welded(False, positions, faces, material, part, dtype, parts=prims, starts=starts)
    maps = None
    if prims and all(p.uvs is not None for p in prims):
        uvs = np.concatenate([np.asarray(p.uvs, np.float64) for p in prims])
        maps = uv_maps(positions[faces], uvs[faces])
    unique, inverse = np.unique(positions, axis=0, return_inverse=True)
    faces = inverse.reshape(-1)[faces]
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 2] != faces[:, 0])
    faces, material = faces[keep], material[keep]
    maps = maps[keep] if maps is not None else None
    return Welded(True, unique, faces, material, _keys(material, maps), dtype, uv_maps=maps,
                  dropped=int((~keep).sum()))


def uv_maps(corners: np.ndarray, corner_uvs: np.ndarray) -> np.ndarray:
    """Per face, the affine map ``uv = M @ (x, y, z, 1)`` that its corners' UVs follow.

    ``corners`` (m, 3, 3), ``corner_uvs`` (m, 3, 2). The map is the face's own: it
    holds in the face's plane and ignores the distance off it. A face with no area
    maps everything to its first corner's UV.
    """
    e1, e2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    n = np.cross(e1, e2)
    basis = np.stack([e1, e2, n], axis=2)  # columns e1, e2, n
    du = np.stack([corner_uvs[:, 1] - corner_uvs[:, 0], corner_uvs[:, 2] - corner_uvs[:, 0],
                   np.zeros_like(corner_uvs[:, 0])], axis=2)
    det = np.linalg.det(basis)
    ok = np.abs(det) > 1e-18
    linear = np.zeros((len(corners), 2, 3))
    if ok.any():
        linear[ok] = du[ok] @ np.linalg.inv(basis[ok])
    offset = corner_uvs[:, 0] - np.einsum("mij,mj->mi", linear, corners[:, 0])
    return np.concatenate([linear, offset[:, :, None]], axis=2)


def _keys(material: np.ndarray, maps: np.ndarray | None) -> np.ndarray:
    """One key per distinct (material, UV map): faces of different keys meet at a boundary."""
    if maps is None:
        return material.copy()
    rows = np.concatenate([material[:, None].astype(np.float64), np.round(maps.reshape(len(maps), -1), 9)], axis=1)
    _, key = np.unique(rows, axis=0, return_inverse=True)
    return key.reshape(-1)


def protected(welded: Welded, patterns: list[str]) -> np.ndarray:
    """Which vertices a morph target matching one of ``patterns`` moves (surfaces only)."""
    hit = np.zeros(len(welded.positions), bool)
    if welded.solid or not patterns:
        return hit
    for prim, start in zip(welded.parts, welded.starts if welded.starts is not None else []):
        for name, offsets in prim.morph_targets.items():
            if any(fnmatchcase(name, p) for p in patterns):
                moved = np.linalg.norm(offsets, axis=1) > MOVES_M
                hit[start:start + len(prim.vertices)] |= moved
    return hit


def morph_attributes(welded: Welded) -> np.ndarray:
    """Per vertex, every morph target's offset side by side (n, 3 × targets), for E_scalar."""
    if welded.solid or not welded.parts:
        return np.zeros((len(welded.positions), 0))
    names = sorted({name for p in welded.parts for name in p.morph_targets})
    if not names:
        return np.zeros((len(welded.positions), 0))
    out = np.zeros((len(welded.positions), 3 * len(names)))
    for prim, start in zip(welded.parts, welded.starts if welded.starts is not None else []):
        for k, name in enumerate(names):
            if name in prim.morph_targets:
                out[start:start + len(prim.vertices), 3 * k:3 * k + 3] = prim.morph_targets[name]
    return out


def primitives(welded: Welded, positions: np.ndarray, faces: np.ndarray, face_index: np.ndarray) -> list[Primitive]:
    """A level's primitives: ``faces`` (k, 3) index ``positions`` (welded order) and
    ``face_index`` names each one's face of ``welded`` (for its material and UVs)."""
    if welded.solid:
        return _solid_primitives(welded, positions, faces, face_index)
    return _surface_primitives(welded, faces, face_index)


def _solid_primitives(welded: Welded, positions: np.ndarray, faces: np.ndarray,
                      face_index: np.ndarray) -> list[Primitive]:
    out = []
    material = welded.material[face_index]
    for mat in np.unique(material):
        pick = material == mat
        corners = positions[faces[pick]]  # (k, 3, 3)
        normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-30)
        columns = [corners.reshape(-1, 3), np.repeat(normal, 3, axis=0)]
        if welded.uv_maps is not None:
            maps = welded.uv_maps[face_index[pick]]
            homogeneous = np.concatenate([corners, np.ones(corners.shape[:2] + (1,))], axis=2)
            columns.append(np.einsum("kij,kcj->kci", maps, homogeneous).reshape(-1, 2))
        rows = np.concatenate([c.astype(welded.dtype) for c in columns], axis=1)
        unique, inverse = np.unique(rows, axis=0, return_inverse=True)
        out.append(Primitive(np.ascontiguousarray(unique[:, :3]), inverse.reshape(-1, 3).astype(np.uint32),
                             int(mat), normals=np.ascontiguousarray(unique[:, 3:6], dtype=np.float32),
                             uvs=np.ascontiguousarray(unique[:, 6:8], dtype=np.float32)
                             if welded.uv_maps is not None else None))
    return out


def _surface_primitives(welded: Welded, faces: np.ndarray, face_index: np.ndarray) -> list[Primitive]:
    out = []
    part = welded.key[face_index]
    assert welded.starts is not None
    for i, prim in enumerate(welded.parts):
        local = faces[part == i] - welded.starts[i]
        if not len(local):
            continue
        used, inverse = np.unique(local, return_inverse=True)
        new = Primitive(prim.vertices[used], inverse.reshape(-1, 3).astype(np.uint32), prim.material,
                        normals=None if prim.normals is None else prim.normals[used],
                        uvs=None if prim.uvs is None else prim.uvs[used],
                        joints=None if prim.joints is None else prim.joints[used],
                        weights=None if prim.weights is None else prim.weights[used])
        new.morph_targets = {name: offsets[used] for name, offsets in prim.morph_targets.items()}
        new.morph_normals = {name: offsets[used] for name, offsets in prim.morph_normals.items()}
        out.append(new)
    return out
