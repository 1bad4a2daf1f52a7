"""Mesh checks for plugin tests: whether generated primitives close into a solid."""

from __future__ import annotations

import numpy as np

from vcm_core.scene import Primitive


def is_closed(primitives: list[Primitive], *, float32: bool = True) -> bool:
    """Whether ``primitives`` together are watertight and consistently wound.

    Corners join only where their positions are the same bits, with no tolerance;
    with ``float32`` (the default) the positions are first cast as glTF stores them,
    so a crack or a sliver that only shows there counts.
    """
    import trimesh

    if not primitives:
        return False
    verts = np.concatenate([p.vertices for p in primitives])
    verts = verts.astype(np.float32) if float32 else verts.astype(np.float64)
    offsets = np.cumsum([0] + [len(p.vertices) for p in primitives[:-1]])
    faces = np.concatenate([p.faces.astype(np.int64) + o for p, o in zip(primitives, offsets)])
    unique, inverse = np.unique(verts, axis=0, return_inverse=True)
    mesh = trimesh.Trimesh(unique.astype(np.float64), inverse.reshape(-1)[faces], process=False)
    return bool(mesh.is_watertight and mesh.is_winding_consistent)


def signed_volume(primitives: list[Primitive]) -> float:
    """The volume the primitives enclose, negative when their faces point inwards."""
    total = 0.0
    for p in primitives:
        tri = np.asarray(p.vertices, dtype=np.float64)[np.asarray(p.faces, dtype=np.int64)]
        total += float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum()) / 6.0
    return total
