"""Features that carry expression, attached to a head's skin: eyebrows, lid lines and hair.

A feature's vertices take their blendshape offsets and skin weights from the skin
under them (barycentric on the triangle they sit on, or linear along the edge a
hairline cuts), so the brows rise with ``browInnerUp``, the lid line closes with
``eyeBlink`` and everything turns with the head. Features are built from the skin's
geometry and the rig's eye joints alone, so :func:`dress` gives any head that carries
the rig (the default one, a transferred one, a varied one) its own brows and hair.

Coordinates are relative to the eyes: ``x`` out from the midline, ``z`` up from the
eyes' centres, measured in metres on an adult head (eye centres 58 mm apart).
"""

from __future__ import annotations

import numpy as np

from vcm_core.geometry.normals import vertex_normals
from vcm_face.head import HeadModel, first_hits, top_influences

#: brow shape along its length, inner end (0) to tail (1): height of its centre line above
#: the eye centre and its half thickness, in metres (a natural adult brow: thick head, arch
#: at two thirds, thin tail that drops a little)
BROW_ALONG = (0.0, 0.2, 0.45, 0.68, 0.85, 1.0)
BROW_HEIGHT_M = (0.0165, 0.0200, 0.0232, 0.0240, 0.0222, 0.0186)
BROW_HALF_M = (0.0052, 0.0050, 0.0042, 0.0034, 0.0024, 0.0011)
#: the brow's inner end and tail, measured out from the eye centre along x
BROW_INNER_M, BROW_TAIL_M = -0.0185, 0.0255
BROW_LIFT_M = 0.0010  # standing off the skin, so it never sinks into it when the skin bends
BROW_SAMPLES = (40, 5)  # vertices along and across each brow
#: lid line: the skin within this distance of the eyeball's surface, in front of the eye
#: (nearer the front than this share of its radius) and no lower than this below its centre
LID_REACH_M = 0.0016
LID_FRONT_SHARE = 0.5
LID_LOW_M = 0.001
#: hairline height above the eye centres by azimuth around the head (0 = front, 180 = nape)
HAIRLINE_DEG = (0.0, 30.0, 55.0, 80.0, 100.0, 125.0, 150.0, 180.0)
HAIRLINE_M = (0.074, 0.070, 0.056, 0.042, 0.034, 0.000, -0.045, -0.062)
HAIR_THICKNESS_M = 0.006
HAIR_RAMP_M = 0.012  # the shell thins to nothing over this distance below the hairline


def dress(head: HeadModel, hair: bool = True) -> HeadModel:
    """``head`` with eyebrows, lid lines and (with ``hair``) a hair shell over its scalp."""
    out = head.copy(parts={k: f.copy() for k, f in head.parts.items()}, targets=dict(head.targets))
    for part in ("brow", "lid"):
        out.parts.pop(part, None)
    _mark_lids(out)
    for side in (1.0, -1.0):
        _add_brow(out, side)
    if hair:
        _add_hair(out)
    return out


# -- attaching new vertices to the skin ------------------------------------------------------

def _append(head: HeadModel, part: str, points: np.ndarray, faces: np.ndarray,
            corners: np.ndarray, shares: np.ndarray) -> None:
    """Add ``points`` as new vertices of ``part``, each following the skin vertices
    ``corners`` (n, k) blended by ``shares`` (n, k, rows summing to 1)."""
    base = len(head.vertices)
    head.vertices = np.concatenate([head.vertices, points])
    for name, delta in head.targets.items():
        moved = np.einsum("nk,nkd->nd", shares, delta[corners]).astype(delta.dtype)
        head.targets[name] = np.concatenate([delta, moved])
    n_joints = len(head.rig.names)
    dense = np.zeros((len(points), n_joints))
    rows = np.arange(len(points))
    for k in range(corners.shape[1]):
        for m in range(head.skin_joints.shape[1]):
            np.add.at(dense, (rows, head.skin_joints[corners[:, k], m]),
                      shares[:, k] * head.skin_weights[corners[:, k], m])
    joints, weights = top_influences(dense)
    head.skin_joints = np.concatenate([head.skin_joints, joints])
    head.skin_weights = np.concatenate([head.skin_weights, weights])
    new_faces = np.asarray(faces, dtype=np.int64) + base
    head.parts[part] = np.concatenate([head.parts[part], new_faces]) if part in head.parts else new_faces


def _eye_frame(head: HeadModel) -> tuple[np.ndarray, float]:
    """The midpoint of the eye centres, and their distance apart."""
    left = head.rig.rest[head.rig.index("eye.L")]
    right = head.rig.rest[head.rig.index("eye.R")]
    return (left + right) / 2.0, float(np.linalg.norm(left - right))


# -- eyebrows --------------------------------------------------------------------------------

def _add_brow(head: HeadModel, side: float) -> None:
    """One brow (``side`` +1 left, -1 right) as a strip lying on the skin above the eye."""
    eye = head.rig.rest[head.rig.index("eye.L" if side > 0 else "eye.R")]
    _, spacing = _eye_frame(head)
    scale = spacing / 0.058  # brows scale with the face
    n_along, n_across = BROW_SAMPLES
    t = np.linspace(0.0, 1.0, n_along)
    x = eye[0] + side * scale * (BROW_INNER_M + (BROW_TAIL_M - BROW_INNER_M) * t)
    mid = eye[2] + scale * np.interp(t, BROW_ALONG, BROW_HEIGHT_M)
    half = scale * np.interp(t, BROW_ALONG, BROW_HALF_M)
    # The upper edge is a little fuller than the lower one, as brows grow.
    across = np.linspace(-0.9, 1.1, n_across)
    outline = np.column_stack([np.repeat(x, n_across), np.full(n_along * n_across, eye[1]),
                               (mid[:, None] + half[:, None] * across[None, :]).ravel()])
    laid = _on_skin(head, outline)
    if laid is None:
        return  # a head without skin under the brow (a user's mesh cut short) gets none
    points, corners, shares = laid
    # Every vertex of a cross-section follows the skin under the brow's centre line, so the
    # brow moves as one piece of hair and never thins where the skin under it stretches.
    centre = np.arange(n_along) * n_across + n_across // 2
    corners, shares = np.repeat(corners[centre], n_across, axis=0), np.repeat(shares[centre], n_across, axis=0)
    _append(head, "brow", points, _strip_faces(points, n_along, n_across), corners, shares)


def _on_skin(head: HeadModel, outline: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """``outline``'s points (x and z kept) carried along +n onto the skin seen from the front,
    then lifted :data:`BROW_LIFT_M` off it: the points, and the skin triangles' corners and
    barycentric shares under them. None if a point misses the skin."""
    import trimesh

    skin = head.parts["skin"]
    forward = np.array([0.0, 1.0, 0.0])  # from in front of the face, toward it
    origins = outline - np.array([0.0, 0.25, 0.0])
    dist, tri = first_hits(origins, forward, head.vertices[skin])
    if not np.isfinite(dist).all():
        return None
    hits = origins + dist[:, None] * forward
    corners = skin[tri]
    shares = np.clip(trimesh.triangles.points_to_barycentric(head.vertices[corners], hits), 0.0, None)
    shares /= shares.sum(axis=1, keepdims=True)
    normals = vertex_normals(head.vertices, skin)
    lift = np.einsum("nk,nkd->nd", shares, normals[corners])
    lift /= np.linalg.norm(lift, axis=1, keepdims=True)
    return hits + BROW_LIFT_M * lift, corners, shares


def _strip_faces(points: np.ndarray, n_along: int, n_across: int) -> np.ndarray:
    """Two triangles per cell of a grid of points, turned toward a viewer in front (-n)."""
    grid = np.arange(n_along * n_across).reshape(n_along, n_across)
    a, b = grid[:-1, :-1].ravel(), grid[1:, :-1].ravel()
    c, d = grid[1:, 1:].ravel(), grid[:-1, 1:].ravel()
    faces = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    facing = np.cross(points[faces[:, 1]] - points[faces[:, 0]], points[faces[:, 2]] - points[faces[:, 0]])
    return faces[:, ::-1] if np.sum(facing[:, 1]) > 0 else faces


# -- lid lines -------------------------------------------------------------------------------

def _mark_lids(head: HeadModel) -> None:
    """The skin of the upper lids' margins, where lashes grow, becomes the dark ``lid`` part."""
    skin = head.parts["skin"]
    centres = head.vertices[skin].mean(axis=1)
    lid = np.zeros(len(skin), dtype=bool)
    for joint in ("eye.L", "eye.R"):
        eye = head.rig.rest[head.rig.index(joint)]
        radius = _eyeball_radius(head, eye)
        if radius is None:
            continue
        gap = np.abs(np.linalg.norm(head.vertices[skin] - eye, axis=2) - radius).max(axis=1)
        lid |= ((gap < LID_REACH_M) & (centres[:, 1] < eye[1] - LID_FRONT_SHARE * radius)
                & (centres[:, 2] > eye[2] - LID_LOW_M))
    if lid.any():
        head.parts["lid"] = skin[lid]
        head.parts["skin"] = skin[~lid]


def _eyeball_radius(head: HeadModel, eye: np.ndarray) -> float | None:
    faces = head.parts.get("eye_white")
    if faces is None or not len(faces):
        return None
    v = head.vertices[np.unique(faces)]
    d = np.linalg.norm(v - eye, axis=1)
    near = d < 0.03
    return float(np.median(d[near])) if near.any() else None


# -- hair ------------------------------------------------------------------------------------

def hairline_field(head: HeadModel, points: np.ndarray) -> np.ndarray:
    """Height of ``points`` above the hairline (metres; positive where hair grows)."""
    centre, spacing = _eye_frame(head)
    scale = spacing / 0.058
    back = head.landmarks.get("back", centre + np.array([0.0, 0.15, 0.0]))
    axis_y = (centre[1] + back[1]) / 2.0
    azimuth = np.degrees(np.abs(np.arctan2(points[:, 0] - centre[0], -(points[:, 1] - axis_y))))
    return points[:, 2] - centre[2] - scale * np.interp(azimuth, HAIRLINE_DEG, HAIRLINE_M)


def _add_hair(head: HeadModel) -> None:
    """A hair shell over the scalp: the skin above a smooth hairline, cut along it (not
    along the skin's triangles, which would leave a jagged edge) and raised along the
    normals, thinning to nothing at the hairline."""
    skin = head.parts["skin"]
    used = np.unique(skin)
    field = np.zeros(len(head.vertices))
    field[used] = hairline_field(head, head.vertices[used])
    corners, shares, faces = clip_where_positive(skin, field)
    on_skin = np.einsum("nk,nkd->nd", shares, head.vertices[corners])
    normals = vertex_normals(head.vertices, skin)
    lift = np.einsum("nk,nkd->nd", shares, normals[corners])
    lift /= np.linalg.norm(lift, axis=1, keepdims=True)
    height = np.clip(np.einsum("nk,nk->n", shares, field[corners]), 0.0, None)
    ramp = np.clip(height / HAIR_RAMP_M, 0.0, 1.0)
    thickness = HAIR_THICKNESS_M * ramp * ramp * (3.0 - 2.0 * ramp)  # smoothstep
    head.parts.pop("hair", None)
    _append(head, "hair", on_skin + thickness[:, None] * lift, faces, corners, shares)


def clip_where_positive(faces: np.ndarray, field: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The part of a triangle mesh where a per-vertex ``field`` is positive, cut along its
    zero (linear along each edge), as new vertices and their triangles: each new vertex is
    an old one (``corners`` (n, 2) repeating it, ``shares`` (1, 0)) or a point on an edge
    the zero crosses (its two ends and where along it)."""
    inside = field[faces] > 0
    keep = faces[inside.all(axis=1)]
    crossed = inside.any(axis=1) & ~inside.all(axis=1)
    cut = faces[crossed]
    edges = np.concatenate([cut[:, [0, 1]], cut[:, [1, 2]], cut[:, [2, 0]]])
    edges = np.unique(np.sort(edges[(field[edges[:, 0]] > 0) != (field[edges[:, 1]] > 0)], axis=1), axis=0)
    share = field[edges[:, 0]] / (field[edges[:, 0]] - field[edges[:, 1]])  # where along a -> b it is zero
    edge_id = {(int(a), int(b)): i for i, (a, b) in enumerate(edges)}

    def on_edge(a: int, b: int) -> int:
        return -1 - edge_id[(min(a, b), max(a, b))]  # negative: the i-th point on an edge

    pieces: list[tuple[int, int, int]] = []
    for tri, ins in zip(cut, inside[crossed], strict=True):
        # Turn the triangle (keeping its winding) so that its odd corner comes first.
        odd = int(np.flatnonzero(ins != (ins.sum() == 2))[0])
        a, b, c = (int(tri[(odd + k) % 3]) for k in range(3))
        ab, ca = on_edge(a, b), on_edge(c, a)
        if ins.sum() == 1:  # only a is inside
            pieces.append((a, ab, ca))
        else:  # b and c are inside
            pieces += [(ab, b, c), (ab, c, ca)]
    old = np.unique(np.concatenate([keep.ravel(), np.array([p for t in pieces for p in t if p >= 0], np.int64)]))
    local = {int(v): i for i, v in enumerate(old)}

    def index(p: int) -> int:
        return local[p] if p >= 0 else len(old) + (-1 - p)

    new_faces = np.array([[local[int(v)] for v in t] for t in keep] + [[index(p) for p in t] for t in pieces],
                         dtype=np.int64).reshape(-1, 3)
    corners = np.concatenate([np.column_stack([old, old]), edges])
    shares = np.concatenate([np.column_stack([np.ones(len(old)), np.zeros(len(old))]),
                             np.column_stack([1.0 - share, share])])
    return corners, shares, new_faces
