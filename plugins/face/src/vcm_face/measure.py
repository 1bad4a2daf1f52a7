"""FACS landmarks of a head and how far an expression moves them.

The landmarks are the points whose motion FACS describes an action unit by: the
inner and outer ends of each brow, the top of each upper lid's margin, the lip
corners, the middle of the upper lip and the chin. Each is a vertex of the head,
found from its parts and rig, so every head with the rig (varied, transferred) has
them. Displacements are in millimetres, signed so that positive is *up* (brows, lid,
upper lip, jaw) or *outward from the midline* (lip corners' ``_out``).
"""

from __future__ import annotations

import numpy as np

from vcm_face.head import HeadModel

#: landmark -> what its motion says (the FACS units that move it)
LANDMARKS = {
    "brow_inner": "AU1 raises it, AU4 lowers it",
    "brow_outer": "AU2 raises it",
    "upper_lid": "AU5 raises it, AU7/AU43 lower it",
    "lip_corner_up": "AU12 raises the corners, AU15 pulls them down",
    "lip_corner_out": "AU12 and AU20 pull the corners out",
    "upper_lip": "AU10 raises it",
    "jaw": "AU26/AU27 drop it (negative)",
}


def landmark_vertices(head: HeadModel) -> dict[str, tuple[int, int]]:
    """Vertex indices (left, right) of each landmark; the midline ones repeat one index."""
    v = head.vertices
    out: dict[str, tuple[int, int]] = {}
    brow = np.unique(head.parts["brow"])
    lid = np.unique(head.parts["lid"])
    mouth = np.unique(head.parts["mouth"])
    skin = np.unique(head.parts["skin"])
    lips = head.rig.rest[head.rig.index("oris01")]
    # The lips' edge: skin vertices shared with the mouth's lining, at the front of the mouth.
    edge = np.intersect1d(skin, mouth)
    edge = edge[v[edge, 1] < lips[1] + 0.015]
    sides = []
    for joint, sign in (("eye.L", 1.0), ("eye.R", -1.0)):
        eye = head.rig.rest[head.rig.index(joint)]
        mine = brow[np.sign(v[brow, 0]) == sign]
        inner, outer = _brow_end(v, mine, -1.0), _brow_end(v, mine, 1.0)
        # The upper lid's edge over the iris: the lowest point of the lid line above the eye.
        lids = lid[(np.sign(v[lid, 0]) == sign) & (v[lid, 2] > eye[2])]
        near = lids[np.abs(v[lids, 0] - eye[0]) < 0.004]
        edge_over_iris = near if len(near) else lids
        upper = edge_over_iris[np.argmin(v[edge_over_iris, 2])]
        mine_edge = edge[np.sign(v[edge, 0]) == sign]
        corner = mine_edge[np.argmax(np.abs(v[mine_edge, 0]))]
        sides.append((inner, outer, upper, corner))
    for k, name in enumerate(("brow_inner", "brow_outer", "upper_lid")):
        out[name] = (int(sides[0][k]), int(sides[1][k]))
    out["lip_corner"] = (int(sides[0][3]), int(sides[1][3]))
    midline = skin[np.abs(v[skin, 0]) < 0.002]
    front = midline[(v[midline, 2] > lips[2]) & (v[midline, 2] < lips[2] + 0.012)]
    upper_lip = front[np.argmin(v[front, 1])]
    out["upper_lip"] = (int(upper_lip), int(upper_lip))
    below = midline[v[midline, 2] < lips[2] - 0.015]
    chin = below[np.argmin(v[below, 1])]
    out["jaw"] = (int(chin), int(chin))
    return out


def _brow_end(v: np.ndarray, brow: np.ndarray, toward: float) -> int:
    """The brow vertex nearest the middle of its inner (``toward`` -1) or outer (+1) end:
    the centroid of the sixth of its vertices furthest that way (a brow's very tip moves
    less than the brow does)."""
    out = toward * np.abs(v[brow, 0])
    end = brow[out >= np.quantile(out, 5.0 / 6.0)]
    return int(end[np.argmin(np.linalg.norm(v[end] - v[end].mean(axis=0), axis=1))])


def landmark_motion(head: HeadModel, posed: np.ndarray, where: dict[str, tuple[int, int]] | None = None
                    ) -> dict[str, float]:
    """Each of :data:`LANDMARKS`' displacement (mm, averaged over both sides) from ``head``'s
    rest to ``posed`` vertices."""
    where = where or landmark_vertices(head)
    d = (posed - head.vertices) * 1000.0
    out = {}
    for name in ("brow_inner", "brow_outer", "upper_lid", "upper_lip", "jaw"):
        left, right = where[name]
        out[name] = float((d[left, 2] + d[right, 2]) / 2.0)
    left, right = where["lip_corner"]
    out["lip_corner_up"] = float((d[left, 2] + d[right, 2]) / 2.0)
    out["lip_corner_out"] = float((d[left, 0] - d[right, 0]) / 2.0)
    return out


def motion_vector(motion: dict[str, float]) -> np.ndarray:
    """A motion as a vector in :data:`LANDMARKS` order (for distances between expressions)."""
    return np.array([motion[k] for k in LANDMARKS])


#: How far the Face Units' shapes that are too timid move their landmark at weight 1, as
#: ARKit means it (the unit's extreme), in mm: the pack raises the inner brows 3 mm where
#: faces raise them 8-10, opens the lids 1.4 mm where AU5 shows white above the iris at
#: 3-4, and stretches or turns down the lip corners 4 mm where AU20 and AU15 reach 6-7.
#: (Name, landmark, side (0 left, 1 right, None both), "up" or "out", reach.)
TARGET_REACH_MM = (
    ("browInnerUp", "brow_inner", None, "up", 9.0),
    ("browOuterUpLeft", "brow_outer", 0, "up", 8.0), ("browOuterUpRight", "brow_outer", 1, "up", 8.0),
    ("browDownLeft", "brow_inner", 0, "up", -8.0), ("browDownRight", "brow_inner", 1, "up", -8.0),
    ("eyeWideLeft", "upper_lid", 0, "up", 3.5), ("eyeWideRight", "upper_lid", 1, "up", 3.5),
    ("mouthStretchLeft", "lip_corner", 0, "out", 7.0), ("mouthStretchRight", "lip_corner", 1, "out", 7.0),
    ("mouthFrownLeft", "lip_corner", 0, "up", -6.0), ("mouthFrownRight", "lip_corner", 1, "up", -6.0),
)

#: the most the skin's part of a shape is scaled by: beyond it the forehead's skin folds
#: over the brows. The brows themselves move the whole way, sliding a little on the skin.
MAX_BOOST = 2.2
MAX_BROW_BOOST = 4.0


def calibrate(head: HeadModel) -> None:
    """Scale the shapes of :data:`TARGET_REACH_MM` so each moves its landmark that far
    (the skin by :data:`MAX_BOOST` at most, the brows by :data:`MAX_BROW_BOOST`)."""
    where = landmark_vertices(head)
    brow = np.unique(head.parts["brow"])
    for name, landmark, side, direction, reach in TARGET_REACH_MM:
        idx = list(where[landmark]) if side is None else [where[landmark][side]]
        axis = 2 if direction == "up" else 0
        outward = 1.0 if axis == 2 or side == 0 else -1.0  # out from the midline is -x on the right
        moved = outward * float(np.mean(head.targets[name][idx, axis])) * 1000.0
        if moved * reach > 0:
            boost = reach / moved
            delta = head.targets[name] * min(MAX_BOOST, boost)
            if landmark.startswith("brow"):
                delta[brow] = head.targets[name][brow] * min(MAX_BROW_BOOST, boost)
            head.targets[name] = delta.astype(np.float32)
