"""Posing a head on the CPU: blendshapes, then linear blend skinning, as a glTF viewer does.

The skinning is the core's (:mod:`vcm_core.posing`). Rotations are unit quaternions
``(x, y, z, w)`` in ENU axes, local to each joint, about its rest position.
"""

from __future__ import annotations

import numpy as np

from vcm_core.posing import quat_to_matrix, skin, skinning_matrices
from vcm_face.head import HeadModel

__all__ = ["joint_matrices", "pose", "quat_from_axis_angle", "quat_mul", "quat_to_matrix", "yaw_pitch_roll"]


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
    return skinning_matrices(rig.parents, rig.rest, {rig.index(n): q for n, q in rotations.items()})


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
    return skin(v, head.skin_joints, head.skin_weights, joint_matrices(head, rotations))
