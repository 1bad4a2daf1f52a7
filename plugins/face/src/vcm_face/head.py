"""The default head: the MakeHuman base mesh cropped to head and neck, with its facial rig.

Coordinates are the scene's ENU metres with the head looking south (-n), so that in
glTF (x, y, z) = (east, up, -north) it looks down +z as viewers expect. The origin
is the centre of the neck cut. The source mesh is in decimetres with y up and the
face along +z; the rig file's positions are Blender's (x, y back, z up) in metres,
which are already ENU with the face along -y.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from vcm_core.errors import InputError
from vcm_face.arkit import ARKIT_NAMES
from vcm_face.assets import ensure_assets
from vcm_face.obj import read_obj

NECK_CUT_M = 0.585  # height of the crop plane in the source body (below the jaw, above the shoulders)
ROOT_JOINT = "neck01"
MAX_INFLUENCES = 4
#: a head's parts, one material each (ten at most: a variant's materials take ten IDs)
PARTS = ("skin", "mouth", "hair", "eye_white", "iris", "pupil", "teeth", "tongue", "brow", "lid")
_HELPERS = {"helper-upper-teeth": "teeth", "helper-lower-teeth": "teeth", "helper-tongue": "tongue"}
_EYES = {"eye.L": "helper-l-eye", "eye.R": "helper-r-eye"}
#: sRGB colours of the parts every head shares (skin, hair and iris are each head's own)
PART_RGB = {"eye_white": (0.93, 0.92, 0.90), "pupil": (0.03, 0.03, 0.03), "teeth": (0.94, 0.92, 0.84),
            "tongue": (0.72, 0.36, 0.38), "mouth": (0.35, 0.12, 0.12)}
IRIS_RADIUS_M, PUPIL_RADIUS_M = 0.0060, 0.0022  # an adult's iris, 12 mm across; a pupil in daylight
EYE_SUBDIVISIONS = 4
#: The base mesh's lids rest half closed, which reads as sleepy or sly: they are opened by
#: this share of the blink, reversed, and the blink deepened to close them from there.
LIDS_OPENED = 0.15
IRIS_TUCK_M = 0.002  # the iris sits this far above the opening's middle, under the upper lid


@dataclass
class Rig:
    """Joints with their parents (index, -1 for the root) and rest positions (ENU metres)."""

    names: list[str]
    parents: list[int]
    rest: np.ndarray

    def index(self, name: str) -> int:
        return self.names.index(name)

    def children(self, i: int) -> list[int]:
        return [k for k, p in enumerate(self.parents) if p == i]


@dataclass
class HeadModel:
    """A head's geometry, blendshapes, rig and skin weights.

    ``parts`` maps a part name (see :data:`PARTS`) to triangles into ``vertices``;
    ``targets`` maps each ARKit blendshape name to per-vertex offsets; every vertex
    has up to four joint influences (``skin_joints``/``skin_weights``, rows sum to 1).
    """

    vertices: np.ndarray
    parts: dict[str, np.ndarray]
    targets: dict[str, np.ndarray]
    rig: Rig
    skin_joints: np.ndarray
    skin_weights: np.ndarray
    landmarks: dict[str, np.ndarray] = field(default_factory=dict)
    skin_rgb: tuple[float, float, float] = (0.80, 0.60, 0.50)
    iris_rgb: tuple[float, float, float] = (0.30, 0.20, 0.12)
    hair_rgb: tuple[float, float, float] = (0.18, 0.12, 0.08)
    name: str = "head"

    def copy(self, **changes) -> HeadModel:
        return replace(self, **changes)

    def part_rgb(self, part: str) -> tuple[float, float, float]:
        """A part's sRGB colour: brows are the hair's colour, deeper (they read darker than
        the hair on most people), and the lid line is lashes, near black with the hair's tint."""
        hair = self.hair_rgb
        own = {"skin": self.skin_rgb, "iris": self.iris_rgb, "hair": hair,
               "brow": (hair[0] * 0.7, hair[1] * 0.7, hair[2] * 0.7),
               "lid": (0.04 + hair[0] * 0.2, 0.03 + hair[1] * 0.2, 0.03 + hair[2] * 0.2)}
        return own.get(part) or PART_RGB[part]


def default_head() -> HeadModel:
    """The default head, built once per process from the fetched CC0 assets."""
    return _default_head(str(ensure_assets()))


@lru_cache(maxsize=2)
def _default_head(root: str) -> HeadModel:
    return build_head(Path(root) / "head")


def build_head(src: Path) -> HeadModel:
    """Crop the base mesh in ``src`` to the head and attach its targets, rig and weights."""
    vertices, groups = read_obj(src / "base.obj")
    enu = np.column_stack([vertices[:, 0], -vertices[:, 2], vertices[:, 1]]) * 0.1
    body = groups.get("body")
    if body is None:
        raise InputError(f"{src / 'base.obj'}: no 'body' group")
    # Faces reaching above the cut are kept and their lower corners moved onto it,
    # which gives the neck a clean edge instead of a zigzag.
    skin = _largest_piece(body[np.any(enu[body][:, :, 2] > NECK_CUT_M, axis=1)])
    low = np.unique(skin[enu[skin][:, :, 2] < NECK_CUT_M])
    enu[low, 2] = NECK_CUT_M
    keep_faces = {"skin": skin}
    for group, part in _HELPERS.items():
        if group in groups:
            keep_faces[part] = np.concatenate([keep_faces.get(part, np.zeros((0, 3), np.int64)), groups[group]])
    used = np.unique(np.concatenate(list(keep_faces.values())))
    remap = np.full(len(enu), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    rig, bone_set = _read_rig(src / "rig.default.json")
    origin = np.array([0.0, rig.rest[0, 1], NECK_CUT_M])
    verts = enu[used] - origin
    rig.rest -= origin
    parts = {name: remap[f] for name, f in keep_faces.items()}
    targets = _read_targets(src / "targets", remap, len(used))
    joints, weights = _read_weights(src / "weights.default.json", rig, bone_set, used, remap)
    for blink in ("eyeBlinkLeft", "eyeBlinkRight"):
        verts -= LIDS_OPENED * targets[blink]
        targets[blink] = (targets[blink] * (1.0 + LIDS_OPENED)).astype(np.float32)
    head = HeadModel(verts, parts, targets, rig, joints, weights)
    _split_mouth(head)
    for joint, group in _EYES.items():
        _add_eyeball(head, enu[np.unique(groups[group])] - origin, rig.index(joint))
    head.landmarks = landmarks_of(head)
    from vcm_face.features import dress
    from vcm_face.measure import calibrate

    head = dress(head)
    calibrate(head)
    return head


def _largest_piece(faces: np.ndarray) -> np.ndarray:
    """The faces of the largest edge-connected piece (drops slivers the crop cuts off)."""
    import trimesh

    pieces = trimesh.graph.connected_components(trimesh.graph.face_adjacency(faces), nodes=np.arange(len(faces)))
    return faces[np.sort(max(pieces, key=len))]


def _split_mouth(head: HeadModel) -> None:
    """Move the skin lining the mouth cavity (behind the lips) to its own darker part."""
    rig = head.rig
    lips = rig.rest[rig.index("oris01")]
    jaw = rig.rest[rig.index("jaw")]
    skin = head.parts["skin"]
    c = head.vertices[skin].mean(axis=1)
    inside = ((np.abs(c[:, 0]) < 0.028) & (c[:, 1] > lips[1] + 0.007) & (c[:, 1] < jaw[1] + 0.01)
              & (c[:, 2] > lips[2] - 0.02) & (c[:, 2] < lips[2] + 0.015))
    # The box also catches the outside of the chin below the lower lip: a face is only
    # lining if it cannot see out, forward or sideways, past the rest of the skin.
    idx = np.flatnonzero(inside)
    tris = head.vertices[skin]
    # Only skin in front of the candidates and at their height can block their view.
    lo, hi = c[idx].min(axis=0), c[idx].max(axis=0)
    near = (np.all(np.abs(tris[:, :, 0]) < 0.07, axis=1) & np.any(tris[:, :, 1] < hi[1], axis=1)
            & np.any(tris[:, :, 2] > lo[2] - 0.06, axis=1) & np.any(tris[:, :, 2] < hi[2] + 0.01, axis=1))
    escapes = np.zeros(len(idx), dtype=bool)
    for d in ((0.0, -1.0, 0.0), (0.0, -0.8, -0.6), (0.6, -0.8, 0.0), (-0.6, -0.8, 0.0)):
        escapes |= ~_hits_any(c[idx], np.array(d), tris[near])
    inside[idx[escapes]] = False
    head.parts["mouth"] = skin[inside]
    head.parts["skin"] = skin[~inside]


def _hits_any(origins: np.ndarray, direction: np.ndarray, tris: np.ndarray) -> np.ndarray:
    """Whether a ray from each origin along ``direction`` hits any of ``tris``, ignoring hits
    closer than 0.1 mm (the face the ray starts on)."""
    return np.isfinite(first_hits(origins, direction, tris, 1e-4)[0])


def first_hits(origins: np.ndarray, direction: np.ndarray, tris: np.ndarray,
               min_t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The nearest hit of a ray from each origin along ``direction`` with ``tris`` (n, 3, 3),
    beyond ``min_t`` (Moller-Trumbore): its distance along the ray (inf for a miss) and the
    triangle's index (-1)."""
    a, e1, e2 = tris[:, 0], tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    p = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.flatnonzero(np.abs(det) > 1e-12)
    a, e1, e2, p, inv = a[ok], e1[ok], e2[ok], p[ok], 1.0 / det[ok]
    dist = np.full(len(origins), np.inf)
    which = np.full(len(origins), -1, dtype=np.int64)
    for k in range(0, len(origins), 64):  # 64 rays against every triangle at once
        s = origins[k:k + 64, None, :] - a[None]
        u = np.einsum("rij,ij->ri", s, p) * inv
        q = np.cross(s, e1[None])
        v = (q @ direction) * inv
        t = np.einsum("ij,rij->ri", e2, q) * inv
        t = np.where((u >= 0) & (v >= 0) & (u + v <= 1) & (t > min_t), t, np.inf)
        best = np.argmin(t, axis=1)
        dist[k:k + 64] = t[np.arange(len(t)), best]
        which[k:k + 64] = np.where(np.isfinite(dist[k:k + 64]), ok[best], -1)
    return dist, which


def _read_rig(path: Path) -> tuple[Rig, set[str]]:
    try:
        bones = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: not a readable rig: {exc}") from None
    kids: dict[str, list[str]] = {}
    for name in sorted(bones):
        kids.setdefault(bones[name].get("parent") or "", []).append(name)
    order: list[str] = []
    chain = []
    b = "head"
    while b != ROOT_JOINT:
        b = bones[b]["parent"]
        chain.append(b)
    order += reversed(chain)

    def walk(name: str) -> None:
        order.append(name)
        for child in kids.get(name, []):
            walk(child)

    walk("head")
    parents = [-1] + [order.index(bones[n]["parent"]) for n in order[1:]]
    rest = np.array([bones[n]["head"]["default_position"] for n in order], dtype=np.float64)
    return Rig(order, parents, rest), set(order)


def _read_targets(folder: Path, remap: np.ndarray, n: int) -> dict[str, np.ndarray]:
    targets = {}
    for name in ARKIT_NAMES:
        path = folder / f"{name}.target"
        if not path.exists():
            raise InputError(f"{path}: missing blendshape")
        rows = np.loadtxt(path, dtype=np.float64, comments="#", ndmin=2)
        delta = np.zeros((n, 3), dtype=np.float32)
        idx = remap[rows[:, 0].astype(np.int64)]
        ok = idx >= 0
        d = rows[ok, 1:4] * 0.1
        delta[idx[ok]] = np.column_stack([d[:, 0], -d[:, 2], d[:, 1]])
        targets[name] = delta
    return targets


def _read_weights(path: Path, rig: Rig, bone_set: set[str], used: np.ndarray,
                  remap: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    try:
        table = json.loads(path.read_text())["weights"]
    except (OSError, ValueError, KeyError) as exc:
        raise InputError(f"{path}: not a readable weight table: {exc}") from None
    dense = np.zeros((len(used), len(rig.names)), dtype=np.float64)
    for bone, pairs in table.items():
        if not pairs:
            continue
        arr = np.asarray(pairs, dtype=np.float64)
        idx = remap[arr[:, 0].astype(np.int64)]
        ok = idx >= 0
        # Weights of bones below the neck (shoulders, spine) go to the root joint.
        column = rig.index(bone) if bone in bone_set else 0
        np.add.at(dense[:, column], idx[ok], arr[ok, 1])
    return top_influences(dense)


def top_influences(dense: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The four largest weights per row of a (vertices, joints) matrix, normalised."""
    dense = np.asarray(dense, dtype=np.float64)
    k = min(MAX_INFLUENCES, dense.shape[1])
    order = np.argsort(-dense, axis=1, kind="stable")[:, :k]
    w = np.take_along_axis(dense, order, axis=1)
    total = w.sum(axis=1, keepdims=True)
    empty = total[:, 0] <= 0
    w[empty] = 0.0
    w[empty, 0] = 1.0
    order[empty] = 0
    w /= w.sum(axis=1, keepdims=True)
    joints = np.zeros((len(dense), MAX_INFLUENCES), dtype=np.uint8)
    weights = np.zeros((len(dense), MAX_INFLUENCES), dtype=np.float32)
    joints[:, :k] = order
    weights[:, :k] = w
    joints[weights == 0] = 0
    return joints, weights


def _add_eyeball(head: HeadModel, helper: np.ndarray, joint: int) -> None:
    """Replace the proxy eye by a smooth ball with iris and pupil, rigid on its eye joint."""
    import trimesh

    centre = head.rig.rest[joint]
    radius = float(np.median(np.linalg.norm(helper - centre, axis=1)))
    ball = trimesh.creation.icosphere(subdivisions=EYE_SUBDIVISIONS, radius=radius)
    v = np.asarray(ball.vertices) + centre
    f = np.asarray(ball.faces, dtype=np.int64)
    forward = _gaze_through_lids(head, v, centre)
    angle = np.degrees(np.arccos(np.clip((v[f].mean(axis=1) - centre) @ forward / radius, -1, 1)))
    # The iris and pupil as angular radii seen from the ball's centre (the base mesh's eye
    # is larger than a real one, which the lids are shaped for; the iris keeps its size).
    iris_deg = np.degrees(np.arcsin(min(1.0, IRIS_RADIUS_M / radius)))
    pupil_deg = np.degrees(np.arcsin(min(1.0, PUPIL_RADIUS_M / radius)))
    base = len(head.vertices)
    n = len(v)
    head.vertices = np.concatenate([head.vertices, v])
    for part, sel in (("eye_white", angle >= iris_deg), ("iris", (angle < iris_deg) & (angle >= pupil_deg)),
                      ("pupil", angle < pupil_deg)):
        head.parts[part] = np.concatenate([head.parts.get(part, np.zeros((0, 3), np.int64)), f[sel] + base])
    for name in head.targets:
        head.targets[name] = np.concatenate([head.targets[name], np.zeros((n, 3), np.float32)])
    joints = np.zeros((n, MAX_INFLUENCES), dtype=np.uint8)
    joints[:, 0] = joint
    weights = np.zeros((n, MAX_INFLUENCES), dtype=np.float32)
    weights[:, 0] = 1.0
    head.skin_joints = np.concatenate([head.skin_joints, joints])
    head.skin_weights = np.concatenate([head.skin_weights, weights])


def _gaze_through_lids(head: HeadModel, ball: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Where the eye looks at rest: toward the middle of the part of the ball a viewer in
    front sees between the lids, so the iris sits in the opening whatever its shape,
    raised by :data:`IRIS_TUCK_M` so the upper lid rests on it, as on a relaxed face
    (white above the iris reads as alarm)."""
    ahead = np.array([0.0, -1.0, 0.0])
    front = ball[(ball - centre) @ ahead > 0.3 * np.linalg.norm(ball - centre, axis=1)]
    skin = head.parts["skin"]
    near = skin[np.linalg.norm(head.vertices[skin].mean(axis=1) - centre, axis=1) < 0.04]
    dist, _ = first_hits(front + 1e-4 * ahead, ahead, head.vertices[near])
    seen = front[~np.isfinite(dist)]
    if not len(seen):
        return ahead
    gaze = seen.mean(axis=0) + np.array([0.0, 0.0, IRIS_TUCK_M]) - centre
    return gaze / np.linalg.norm(gaze)


#: landmark -> joint whose rest position marks it, for rig transfer and checks
LANDMARK_JOINTS = {"eye_l": "eye.L", "eye_r": "eye.R", "jaw": "jaw", "head": "head", "neck": ROOT_JOINT}


def landmarks_of(head: HeadModel) -> dict[str, np.ndarray]:
    """Named points of the head: joint landmarks plus those of its outer surface."""
    from vcm_face.landmarks import find_landmarks, outer_indices

    out = {name: head.rig.rest[head.rig.index(j)].copy() for name, j in LANDMARK_JOINTS.items()}
    out.update(find_landmarks(head.vertices[outer_indices(head)]))
    return out
