"""Faces that read: brows, eyes and hair on the skin, expressions measured on FACS landmarks,
normals that follow the shapes, and looks that vary in proportion."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from vcm_face.controls import EMOTIONS, control_weights
from vcm_face.features import HAIR_THICKNESS_M, hairline_field
from vcm_face.head import default_head, first_hits
from vcm_face.measure import LANDMARKS, landmark_motion, landmark_vertices, motion_vector
from vcm_face.pose import pose
from vcm_face.variation import BROW_RAISE_M, Look, vary

#: What each expression's characteristic units must do (EMFACS), as (landmark, sign, the
#: least it moves at level 10 in mm): the oblique brow and turned-down corners of sadness,
#: the raised brows, lids and dropped jaw of surprise, the stretched lips of fear, the
#: lowered brows, raised lids and bared teeth of (open-mouthed) anger, disgust's raised
#: upper lip and lowered corners.
EXPECTED = {
    "happy": [("lip_corner_up", 1, 6.0), ("lip_corner_out", 1, 4.0)],
    "sad": [("brow_inner", 1, 4.0), ("brow_outer", -1, 1.0), ("lip_corner_up", -1, 4.0)],
    "surprise": [("brow_inner", 1, 6.0), ("brow_outer", 1, 5.0), ("upper_lid", 1, 2.5), ("jaw", -1, 15.0)],
    "fear": [("brow_inner", 1, 0.5), ("upper_lid", 1, 2.0), ("lip_corner_out", 1, 5.0), ("jaw", -1, 5.0)],
    "anger": [("brow_inner", -1, 6.0), ("upper_lid", 1, 1.5), ("upper_lip", 1, 2.5)],
    "disgust": [("upper_lip", 1, 5.0), ("lip_corner_up", -1, 3.0)],
}
#: No two expressions at level 6 may be closer than this on the landmarks (Euclidean, mm).
DISTINCT_AT_6_MM = 5.0


@pytest.fixture(scope="module")
def head():
    return default_head()


@pytest.fixture(scope="module")
def motions(head):
    where = landmark_vertices(head)
    return {(e, level): landmark_motion(head, pose(head, control_weights({e: level})), where)
            for e in EMOTIONS for level in (3, 6, 10)}


@pytest.mark.parametrize("emotion", EMOTIONS)
def test_characteristic_units_move_the_right_way_and_grow_with_the_level(motions, emotion):
    for landmark, sign, least in EXPECTED[emotion]:
        moved = [sign * motions[(emotion, level)][landmark] for level in (3, 6, 10)]
        assert moved[0] > 0.0 and moved[0] < moved[1] < moved[2], (landmark, moved)
        assert moved[2] >= least, (landmark, moved)


def test_level_three_is_subtle_but_visible(motions):
    for emotion in EMOTIONS:
        at3 = np.abs(motion_vector(motions[(emotion, 3)]))
        at10 = np.abs(motion_vector(motions[(emotion, 10)]))
        assert at3.max() >= 2.0, emotion  # some landmark moves 2 mm: visible at a glance
        assert at3.max() <= 0.75 * at10.max(), emotion  # and clearly less than the full expression


def test_expressions_at_six_are_pairwise_distinct(motions):
    for a, b in itertools.combinations(EMOTIONS, 2):
        distance = np.linalg.norm(motion_vector(motions[(a, 6)]) - motion_vector(motions[(b, 6)]))
        assert distance >= DISTINCT_AT_6_MM, (a, b, distance)


def test_landmarks_are_where_faces_have_them(head):
    where = landmark_vertices(head)
    assert set(LANDMARKS) >= {"brow_inner", "brow_outer", "upper_lid", "upper_lip", "jaw"}
    v = head.vertices
    eye_l = head.rig.rest[head.rig.index("eye.L")]
    inner, outer = v[where["brow_inner"][0]], v[where["brow_outer"][0]]
    assert 0.012 < inner[2] - eye_l[2] < 0.030 and 0.010 < outer[2] - eye_l[2] < 0.030  # brows over the eye
    assert abs(inner[0]) < eye_l[0] < abs(outer[0])
    assert v[where["lip_corner"][0], 0] == pytest.approx(-v[where["lip_corner"][1], 0], abs=0.002)  # symmetric
    assert v[where["jaw"][0], 2] < v[where["upper_lip"][0], 2] < head.landmarks["nose_tip"][2]


def test_brows_ride_the_skin_and_keep_their_shape(head):
    brow = np.unique(head.parts["brow"])
    raised = pose(head, control_weights({"surprise": 10}))
    lift = (raised[brow] - head.vertices[brow])[:, 2]
    assert np.median(lift) > 0.005  # the whole brow goes up
    # Each cross-section moves as one piece: the brow neither thins nor thickens.
    rest_h = np.ptp(head.vertices[brow, 2])
    assert np.ptp(raised[brow, 2]) == pytest.approx(rest_h, rel=0.5)
    lowered = pose(head, control_weights({"anger": 10}))
    assert np.median((lowered[brow] - head.vertices[brow])[:, 2]) < -0.003


def _visible_iris_share(head, vertices):
    """The share of the left iris's centres that a viewer straight in front can see past the skin."""
    iris = head.parts["iris"]
    c = vertices[iris].mean(axis=1)
    c = c[c[:, 0] > 0]
    skin = np.concatenate([head.parts["skin"], head.parts["lid"]])
    toward_viewer = np.array([0.0, -1.0, 0.0])
    dist, _ = first_hits(c + 1e-4 * toward_viewer, toward_viewer, vertices[skin])
    return float(np.mean(~np.isfinite(dist)))


def test_eyes_rest_open_and_a_blink_closes_them(head):
    assert _visible_iris_share(head, head.vertices) > 0.6
    closed = pose(head, {"eyeBlinkLeft": 1.0, "eyeBlinkRight": 1.0})
    assert _visible_iris_share(head, closed) < 0.05


def test_hairline_is_smooth_and_the_shell_lies_over_the_scalp(head):
    hair = head.parts["hair"]
    edges = np.sort(np.concatenate([hair[:, [0, 1]], hair[:, [1, 2]], hair[:, [2, 0]]]), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    rim = np.unique(unique[count == 1])
    # The rim lies on the hairline itself (the skin cut along the field's zero, to within
    # the field's curvature along an edge), not on the skin's triangle edges, which are
    # 5-10 mm long here: that is what makes it smooth.
    assert np.abs(hairline_field(head, head.vertices[rim])).max() < 0.002
    from scipy.spatial import cKDTree

    from vcm_core.geometry.normals import vertex_normals

    skin_idx = np.unique(head.parts["skin"])
    normals = vertex_normals(head.vertices, head.parts["skin"])[skin_idx]
    shell = head.vertices[np.unique(hair)]
    _, near = cKDTree(head.vertices[skin_idx]).query(shell)
    above = np.einsum("ij,ij->i", shell - head.vertices[skin_idx][near], normals[near])
    # Nothing of the shell sinks into the scalp it grows on (measured against the nearest
    # skin vertex's tangent plane, which the rim's points on the skin's chords lie 1 mm under).
    assert above.min() > -0.0015
    assert shell[:, 2].max() - head.vertices[skin_idx, 2].max() == pytest.approx(HAIR_THICKNESS_M, abs=0.001)


def test_morph_targets_carry_normal_offsets(head):
    from vcm_core.scene import Scene
    from vcm_face.scene_parts import add_materials, head_node

    scene = Scene()
    node = head_node(head, "face", add_materials(scene, head))
    skin = next(p for p in node.primitives if p.material == add_materials(scene, head)["skin"])
    assert set(skin.morph_normals) == set(skin.morph_targets)
    frown = skin.morph_normals["browDownLeft"]
    assert np.abs(frown).max() > 0.05  # the brow's furrow turns the normals
    moved = np.any(skin.morph_targets["browDownLeft"] != 0, axis=1)
    touched = np.zeros(len(moved), dtype=bool)  # moved, or sharing a triangle with a vertex that moved
    touched[np.unique(skin.faces[moved[skin.faces].any(axis=1)])] = True
    assert np.any(frown[touched]) and not np.any(frown[~touched])


def test_seeded_looks_vary_in_proportions_not_only_colour(head):
    def proportions(h):
        eye_l, eye_r = (h.rig.rest[h.rig.index(j)] for j in ("eye.L", "eye.R"))
        skin = h.vertices[np.unique(h.parts["skin"])]
        width = np.ptp(skin[:, 0])
        brow = h.vertices[np.unique(h.parts["brow"])]
        return np.array([np.linalg.norm(eye_l - eye_r) / width, brow[:, 2].mean() - eye_l[2],
                         np.ptp(skin[:, 2]) / width])

    looks = [proportions(vary(head, Look.from_seed(seed))) for seed in range(6)]
    for a, b in itertools.combinations(looks, 2):
        assert np.abs(a - b).max() > 0.003  # no two of a room of six share their proportions
    for p in looks:  # and all stay human: eyes 0.35-0.5 of the face's width apart, brows 12-35 mm up
        assert 0.3 < p[0] < 0.5 and 0.012 < p[1] < 0.035


def test_eye_spacing_and_brow_height_do_what_they_say(head):
    def eyes(h):
        return np.linalg.norm(h.rig.rest[h.rig.index("eye.L")] - h.rig.rest[h.rig.index("eye.R")])

    def brow_over_eye(h):
        return h.vertices[np.unique(h.parts["brow"]), 2].mean() - h.rig.rest[h.rig.index("eye.L")][2]

    assert eyes(vary(head, Look(eye_spacing=1.06))) == pytest.approx(1.06 * eyes(head), rel=0.01)
    higher = vary(head, Look(brow_height=1.15))
    assert brow_over_eye(higher) - brow_over_eye(head) == pytest.approx(0.15 * BROW_RAISE_M, abs=0.0008)


def test_clipping_a_mesh_along_a_field_keeps_exactly_the_positive_side():
    from vcm_face.features import clip_where_positive

    v = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    field = v[:, 0] - 0.25  # positive east of x = 0.25
    corners, shares, clipped = clip_where_positive(faces, field)
    points = np.einsum("nk,nkd->nd", shares, v[corners])
    tris = points[clipped]
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    assert np.all(normals[:, 2] > 0)  # windings kept
    assert 0.5 * np.linalg.norm(normals, axis=1).sum() == pytest.approx(0.75)  # the area east of the line
    assert points[:, 0].min() == pytest.approx(0.25)
