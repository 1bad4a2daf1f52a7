"""A scene at one moment of an animation clip, posed on the CPU as a glTF viewer shows it.

Morph weights first, then linear blend skinning. Rotations are unit quaternions
``(x, y, z, w)`` in ENU axes, local to each joint and applied about the joint's rest
position (a :class:`~vcm_core.scene.Skeleton`'s joints carry no rest rotation). Keys
are interpolated linearly (weights, translations) or spherically (rotations), and a
time outside a channel's keys holds its first or last, as glTF's ``LINEAR`` does.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from vcm_core.geometry.normals import vertex_normals
from vcm_core.scene import Animation, Node, Primitive, Scene, Skeleton


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """The 3x3 rotation of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(c) for c in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def skinning_matrices(parents: list[int], rest: np.ndarray, rotations: dict[int, np.ndarray]) -> np.ndarray:
    """(joints, 4, 4) matrices, world pose times inverse bind, for joints (parents before
    children) at ``rest`` positions turned by ``rotations`` (joint index -> quaternion)."""
    n = len(parents)
    world = np.zeros((n, 4, 4))
    for i in range(n):
        local = np.eye(4)
        parent = parents[i]
        local[:3, 3] = rest[i] - (rest[parent] if parent >= 0 else 0.0)
        q = rotations.get(i)
        if q is not None:
            local[:3, :3] = quat_to_matrix(q)
        world[i] = world[parent] @ local if parent >= 0 else local
    inverse_bind = np.tile(np.eye(4), (n, 1, 1))
    inverse_bind[:, :3, 3] = -rest
    return world @ inverse_bind


def skin(vertices: np.ndarray, joints: np.ndarray, weights: np.ndarray, matrices: np.ndarray) -> np.ndarray:
    """``vertices`` moved by their joints' ``matrices``, blended by ``weights``."""
    homo = np.column_stack([vertices, np.ones(len(vertices))])
    out = np.zeros((len(vertices), 3))
    for k in range(joints.shape[1]):
        w = weights[:, k].astype(np.float64)
        live = w > 0
        if live.any():
            m = matrices[joints[live, k]]
            out[live] += w[live, None] * np.einsum("nij,nj->ni", m[:, :3, :], homo[live])
    return out


def sample(times: np.ndarray, values: np.ndarray, t: float, rotation: bool = False) -> np.ndarray:
    """A channel's value at ``t``: its keys interpolated (rotations along the shorter arc)."""
    times = np.asarray(times, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64).reshape(len(times), -1)
    if t <= times[0]:
        return values[0]
    if t >= times[-1]:
        return values[-1]
    k = int(np.searchsorted(times, t, side="right")) - 1
    share = (t - times[k]) / (times[k + 1] - times[k])
    a, b = values[k], values[k + 1]
    if not rotation:
        return a + share * (b - a)
    if float(a @ b) < 0.0:
        b = -b
    angle = float(np.arccos(np.clip(a @ b, -1.0, 1.0)))
    if angle < 1e-6:
        return a
    return (np.sin((1.0 - share) * angle) * a + np.sin(share * angle) * b) / np.sin(angle)


def clip_named(scene: Scene, name: str | None) -> Animation:
    """The scene's clip called ``name``, or its first one with ``None``."""
    if not scene.animations:
        raise KeyError("the scene has no animation")
    if name is None:
        return scene.animations[0]
    for anim in scene.animations:
        if anim.name == name:
            return anim
    raise KeyError(f"no animation {name!r}; the scene has {', '.join(a.name for a in scene.animations)}")


def posed_scene(scene: Scene, time_s: float, clip: str | None = None) -> Scene:
    """A copy of ``scene`` whose animated nodes stand as ``clip`` has them at ``time_s``;
    nodes the clip does not drive are shared with ``scene``, not copied."""
    anim = clip_named(scene, clip)
    weights: dict[str, np.ndarray] = {}
    rotations: dict[str, dict[str, np.ndarray]] = {}
    moves: dict[str, np.ndarray] = {}
    for target, path, times, values in anim.channels:
        node, _, joint = target.partition(":")
        if path == "weights" and not joint:
            weights[node] = sample(times, values, time_s)
        elif path == "rotation" and joint:
            rotations.setdefault(node, {})[joint] = sample(times, values, time_s, rotation=True)
        elif path == "translation" and not joint:
            moves[node] = sample(times, values, time_s)
    nodes = []
    for node in scene.nodes:
        if node.name in weights or node.name in rotations or node.name in moves:
            node = _posed_node(node, weights.get(node.name), rotations.get(node.name, {}), moves.get(node.name))
        nodes.append(node)
    return replace(scene, nodes=nodes)


def _posed_node(node: Node, weights: np.ndarray | None, rotations: dict[str, np.ndarray],
                translation: np.ndarray | None) -> Node:
    matrices = None
    if node.skeleton is not None and rotations:
        bones: Skeleton = node.skeleton
        index = {name: i for i, name in enumerate(bones.names)}
        matrices = skinning_matrices(bones.parents, np.asarray(bones.rest, dtype=np.float64),
                                     {index[j]: q for j, q in rotations.items() if j in index})
    prims = []
    for prim in node.primitives:
        v = prim.vertices.astype(np.float64)
        if weights is not None:
            for w, delta in zip(weights, prim.morph_targets.values(), strict=False):
                if w:
                    v = v + w * delta
        if matrices is not None and prim.joints is not None and prim.weights is not None:
            v = skin(v, prim.joints, prim.weights, matrices)
        normals = None if prim.normals is None else vertex_normals(v, prim.faces.astype(np.int64)).astype(np.float32)
        prims.append(Primitive(v, prim.faces, prim.material, normals=normals, uvs=prim.uvs, colors=prim.colors,
                               joints=prim.joints, weights=prim.weights))
    moved = node.translation if translation is None else tuple(float(x) for x in translation)
    return replace(node, primitives=prims, translation=moved)
