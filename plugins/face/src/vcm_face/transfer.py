"""Moving the rig, skin weights and blendshapes from the default head onto another head.

Landmarks on both heads (given, or found from the geometry of an upright head
looking along -n, see :func:`vcm_face.landmarks.find_landmarks`) fit a thin-plate-spline warp
with an affine part (scipy's ``RBFInterpolator``), which carries the default head
onto the other: joints are warped, blendshape offsets are warped as displaced
points (``W(v + d) - W(v)``), and each vertex of the other head takes its skin
weights and offsets from the nearest vertices of the warped default head. The
other head then gets brows, lid lines and (optionally) hair of its own, laid on its
skin as on the default head's (:func:`vcm_face.features.dress`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vcm_core.errors import InputError
from vcm_face.head import MAX_INFLUENCES, HeadModel, Rig, top_influences
from vcm_face.landmarks import find_landmarks, outer_indices

#: parts laid on the skin, made anew on the other head rather than carried over
FEATURE_PARTS = ("hair", "brow", "lid")
SURFACE_LANDMARKS = ("nose_tip", "crown", "chin", "back", "ear_l", "ear_r", "neck_front", "neck_back")
NEIGHBOURS = 4


def fit_warp(src: np.ndarray, dst: np.ndarray):
    """A smooth map of R^3 taking each ``src`` landmark to its ``dst`` (TPS plus affine)."""
    from scipy.interpolate import RBFInterpolator

    src = np.asarray(src, dtype=np.float64)
    dst = np.asarray(dst, dtype=np.float64)
    if len(src) < 5:
        raise ValueError("a warp needs at least five landmarks")
    rbf = RBFInterpolator(src, dst - src, kernel="thin_plate_spline", degree=1)

    def warp(points: np.ndarray) -> np.ndarray:
        points = np.asarray(points, dtype=np.float64)
        return points + rbf(points) if len(points) else points.copy()

    return warp


def warp_head(head: HeadModel, warp, name: str | None = None) -> HeadModel:
    """The head carried by ``warp``: geometry, joints, landmarks and blendshape offsets."""
    v = head.vertices
    new_v = warp(v)
    targets = {}
    for t, delta in head.targets.items():
        moved = np.flatnonzero(np.any(delta != 0, axis=1))
        out = np.zeros_like(delta)
        if len(moved):
            out[moved] = (warp(v[moved] + delta[moved]) - new_v[moved]).astype(delta.dtype)
        targets[t] = out
    rig = Rig(list(head.rig.names), list(head.rig.parents), warp(head.rig.rest))
    landmarks = {k: warp(p[None, :])[0] for k, p in head.landmarks.items()}
    return head.copy(vertices=new_v, targets=targets, rig=rig, landmarks=landmarks, name=name or head.name,
                     parts={k: f.copy() for k, f in head.parts.items()})


def transfer_rig(head: HeadModel, vertices: np.ndarray, faces: np.ndarray,
                 landmarks: dict[str, np.ndarray] | None = None, keep_inner: bool = True,
                 name: str = "head", hair: bool = True) -> HeadModel:
    """The rig of ``head`` on another head mesh (ENU, upright, facing -n), so the same controls drive it.

    ``landmarks`` (any of :data:`SURFACE_LANDMARKS`, at least five) place the rig;
    missing ones are found from the geometry. With ``keep_inner`` the default head's
    eyes, teeth and tongue, warped to fit, are added to the new head, and brows and lid
    lines are laid on it (with ``hair``, a hair shell too: leave it out for a mesh that
    has hair of its own).
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) < 8:
        raise InputError("the head mesh needs at least 8 vertices")
    if not np.isfinite(vertices).all():
        raise InputError("the head mesh has non-finite vertex coordinates")
    src = find_landmarks(head.vertices[outer_indices(head)])
    dst = find_landmarks(vertices)
    dst.update({k: np.asarray(p, dtype=np.float64) for k, p in (landmarks or {}).items()})
    unknown = sorted(set(dst) - set(SURFACE_LANDMARKS))
    if unknown:
        raise InputError(f"unknown landmark(s) {', '.join(unknown)}; known: {', '.join(SURFACE_LANDMARKS)}")
    keys = [k for k in SURFACE_LANDMARKS if k in dst]
    warp = fit_warp(np.array([src[k] for k in keys]), np.array([dst[k] for k in keys]))
    warped = warp_head(head, warp, name)
    out = _resample(warped, vertices, faces, keep_inner)
    if not keep_inner:
        return out
    from vcm_face.features import dress

    return dress(out, hair=hair)


def _resample(warped: HeadModel, vertices: np.ndarray, faces: np.ndarray, keep_inner: bool) -> HeadModel:
    from scipy.spatial import cKDTree

    skin_idx = outer_indices(warped)
    tree = cKDTree(warped.vertices[skin_idx])
    dist, near = tree.query(vertices, k=NEIGHBOURS)
    w = 1.0 / np.maximum(dist, 1e-9) ** 2
    w /= w.sum(axis=1, keepdims=True)
    src = skin_idx[near]  # (n, k) source vertices
    n_joints = len(warped.rig.names)
    dense = np.zeros((len(vertices), n_joints))
    for k in range(NEIGHBOURS):
        for m in range(MAX_INFLUENCES):
            np.add.at(dense, (np.arange(len(vertices)), warped.skin_joints[src[:, k], m]),
                      w[:, k] * warped.skin_weights[src[:, k], m])
    joints, weights = top_influences(dense)
    targets = {t: np.einsum("nk,nkd->nd", w, d[src]).astype(np.float32) for t, d in warped.targets.items()}
    parts = {"skin": faces.copy()}
    out_v = vertices
    if keep_inner:
        inner = [p for p in warped.parts if p not in ("skin", "mouth", *FEATURE_PARTS)]
        used = np.unique(np.concatenate([warped.parts[p] for p in inner]))
        remap = np.full(len(warped.vertices), -1, dtype=np.int64)
        remap[used] = np.arange(len(used)) + len(vertices)
        out_v = np.concatenate([vertices, warped.vertices[used]])
        for p in inner:
            parts[p] = remap[warped.parts[p]]
        joints = np.concatenate([joints, warped.skin_joints[used]])
        weights = np.concatenate([weights, warped.skin_weights[used]])
        targets = {t: np.concatenate([d, warped.targets[t][used]]) for t, d in targets.items()}
    head = warped.copy(vertices=out_v, parts=parts, targets=targets, skin_joints=joints, skin_weights=weights)
    head.landmarks = {**warped.landmarks, **find_landmarks(vertices)}
    return head


def load_head_mesh(path: Path, up: str = "y") -> tuple[np.ndarray, np.ndarray]:
    """Vertices (ENU, facing -n) and triangles of a head in an OBJ, GLB, glTF, PLY or STL file.

    ``up="y"`` is the convention of OBJ and glTF heads (y up, face toward +z);
    ``up="z"`` takes the file's axes as ENU already.
    """
    import trimesh

    try:
        mesh = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:  # trimesh raises many kinds for broken files
        raise InputError(f"{path}: not a readable mesh: {exc}") from None
    v = np.asarray(mesh.vertices, dtype=np.float64)
    f = np.asarray(mesh.faces, dtype=np.int64)
    if not len(v) or not len(f):
        raise InputError(f"{path}: the mesh is empty")
    if up == "y":
        v = np.column_stack([v[:, 0], -v[:, 2], v[:, 1]])
    elif up != "z":
        raise ValueError("up must be 'y' or 'z'")
    return v, f
