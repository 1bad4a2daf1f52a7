"""Landmarks of a head found from its geometry: the points that place a rig on it."""

from __future__ import annotations

import numpy as np

from vcm_core.errors import InputError

#: the parts of the default head that make its outer surface (what a user's head mesh is;
#: the hair and brows are shells over it)
OUTER_PARTS = ("skin", "lid", "mouth")


def outer_indices(head) -> np.ndarray:
    """Vertex indices of a head's outer surface (skin, lid margins and lips' lining)."""
    return np.unique(np.concatenate([head.parts[p] for p in OUTER_PARTS if p in head.parts]))


def find_landmarks(vertices: np.ndarray) -> dict[str, np.ndarray]:
    """Surface landmarks of an upright head facing -n (ENU), found from its geometry alone.

    The crown is the highest point; the nose tip the most forward point of the
    midline band; the chin the most forward midline point well below the nose; the
    back of the head and the ears are the extremes of a band at the nose's height;
    the neck's front and back are the extremes of the lowest band.
    """
    v = np.asarray(vertices, dtype=np.float64)
    lo, hi = v.min(axis=0), v.max(axis=0)
    size = hi - lo
    mid_x = (lo[0] + hi[0]) / 2.0
    midline = v[np.abs(v[:, 0] - mid_x) < 0.06 * size[0]]
    upper = midline[midline[:, 2] > lo[2] + 0.3 * size[2]]
    if not len(upper):
        raise InputError("cannot find landmarks: the head has no midline (is it upright and centred?)")
    nose = upper[np.argmin(upper[:, 1])]
    crown = v[np.argmax(v[:, 2])]
    span = crown[2] - nose[2]
    below = midline[(midline[:, 2] < nose[2] - 0.35 * span) & (midline[:, 2] > nose[2] - 0.9 * span)]
    chin = below[np.argmin(below[:, 1])] if len(below) else nose - np.array([0.0, 0.0, 0.6 * span])
    band = v[np.abs(v[:, 2] - (nose[2] + 0.25 * span)) < 0.04 * size[2]]
    back = band[np.argmax(band[:, 1])]
    ear_l = band[np.argmax(band[:, 0])]
    ear_r = band[np.argmin(band[:, 0])]
    bottom = v[v[:, 2] < lo[2] + 0.06 * size[2]]
    bottom_mid = bottom[np.abs(bottom[:, 0] - mid_x) < 0.15 * size[0]]
    if not len(bottom_mid):
        bottom_mid = bottom
    return {"nose_tip": nose, "crown": crown, "chin": chin, "back": back, "ear_l": ear_l, "ear_r": ear_r,
            "neck_front": bottom_mid[np.argmin(bottom_mid[:, 1])], "neck_back": bottom_mid[np.argmax(bottom_mid[:, 1])]}
