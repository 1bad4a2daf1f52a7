"""Posing a head on the CPU: blendshapes, then linear blend skinning, as a glTF viewer does.

Rotations are unit quaternions ``(x, y, z, w)`` in ENU axes, local to each joint and
applied about the joint's rest position (joints carry no rest rotation).
"""

from __future__ import annotations

import numpy as np

from vcm_face.head import HeadModel


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    x, y, z, w = (float(c) for c in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def quat_from_axis_angle(axis, angle_rad: float) -> np.ndarray:
    axis = np.asarray(axis, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    s = np.sin(angle_rad / 2.0)
    return np.array([axis[0] * s, axis[1] * s, axis[2] * s, np.cos(angle_rad / 2.0)])


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz])


def yaw_pitch_roll(yaw: float, pitch: float, roll: float = 0.0) -> np.ndarray:
    """A head-style rotation (radians): yaw about up, pitch about east (nod), roll about north."""
    q = quat_from_axis_angle((0, 0, 1), yaw)
    q = quat_mul(q, quat_from_axis_angle((1, 0, 0), pitch))
    return quat_mul(q, quat_from_axis_angle((0, 1, 0), roll))


def joint_matrices(head: HeadModel, rotations: dict[str, np.ndarray]) -> np.ndarray:
    """(joints, 4, 4) skinning matrices: world pose times inverse bind, per joint."""
    rig = head.rig
    n = len(rig.names)
    world = np.zeros((n, 4, 4))
    for i in range(n):  # parents come before children in the rig's order
        local = np.eye(4)
        parent = rig.parents[i]
        local[:3, 3] = rig.rest[i] - (rig.rest[parent] if parent >= 0 else 0.0)
        q = rotations.get(rig.names[i])
        if q is not None:
            local[:3, :3] = quat_to_matrix(q)
        world[i] = world[parent] @ local if parent >= 0 else local
    inverse_bind = np.tile(np.eye(4), (n, 1, 1))
    inverse_bind[:, :3, 3] = -rig.rest
    return world @ inverse_bind


def pose(head: HeadModel, weights: dict[str, float] | None = None,
         rotations: dict[str, np.ndarray] | None = None, targets: dict[str, np.ndarray] | None = None) -> np.ndarray:
    """Vertices with morph ``weights`` (0-1, by target name) and joint ``rotations`` applied.

    ``targets`` adds morph targets beyond the head's own (the ``viseme_*`` shapes).
    """
    v = head.vertices.copy()
    for name, w in (weights or {}).items():
        if w:
            delta = head.targets.get(name)
            if delta is None and targets is not None:
                delta = targets[name]
            v += w * delta
    if not rotations:
        return v
    mats = joint_matrices(head, rotations)
    homo = np.column_stack([v, np.ones(len(v))])
    out = np.zeros_like(v)
    for k in range(head.skin_joints.shape[1]):
        w = head.skin_weights[:, k].astype(np.float64)
        live = w > 0
        if not live.any():
            continue
        m = mats[head.skin_joints[live, k]]
        out[live] += w[live, None] * np.einsum("nij,nj->ni", m[:, :3, :], homo[live])
    return out
