"""Rig transfer onto another head mesh, and per-user variants of the default head."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from vcm_core.errors import InputError
from vcm_face.controls import control_weights
from vcm_face.head import default_head
from vcm_face.landmarks import find_landmarks
from vcm_face.pose import pose
from vcm_face.transfer import load_head_mesh, transfer_rig
from vcm_face.variation import Look, vary

SCALE = np.array([1.15, 0.9, 1.25]) * 1.3  # wider, shallower, longer, and bigger overall


@pytest.fixture(scope="module")
def head():
    return default_head()


def _other_head(head, tmp_path):
    """A second head: other proportions and scale, another topology, written as a y-up OBJ."""
    outer = np.concatenate([head.parts["skin"], head.parts["hair"], head.parts["mouth"]])
    skin = np.unique(outer)
    faces = np.searchsorted(skin, outer)
    v, f = trimesh.remesh.subdivide(head.vertices[skin], faces)
    v = v * SCALE
    v[:, 1] += 0.01 * np.sin(v[:, 2] * 20)  # a non-affine bulge
    y_up = np.column_stack([v[:, 0], v[:, 2], -v[:, 1]])
    path = tmp_path / "other.obj"
    trimesh.Trimesh(y_up, f, process=False).export(path)
    return path


def test_rig_transfers_to_a_head_of_other_scale_and_proportions(head, tmp_path):
    vertices, faces = load_head_mesh(_other_head(head, tmp_path))
    other = transfer_rig(head, vertices, faces, name="other")
    size = vertices[:, 2].max() - vertices[:, 2].min()
    error = np.linalg.norm(other.rig.rest - head.rig.rest * SCALE, axis=1)
    bulge = 0.01  # the non-affine part, which the expected positions leave out
    assert np.median(error) < 0.01 * size + bulge and error.max() < 0.04 * size + bulge
    assert np.allclose(other.skin_weights.sum(axis=1), 1.0, atol=1e-5)
    n = len(vertices)
    assert np.array_equal(other.vertices[:n], vertices)  # the user's mesh itself is driven, not replaced
    # The same controls drive it: the jaw drops by about the scaled amount.
    chin_src = np.argmin(np.linalg.norm(head.vertices - head.landmarks["chin"], axis=1))
    chin = np.argmin(np.linalg.norm(vertices - head.landmarks["chin"] * SCALE, axis=1))
    drop_src = head.targets["jawOpen"][chin_src, 2]
    assert other.targets["jawOpen"][chin, 2] == pytest.approx(drop_src * SCALE[2], rel=0.35)
    smile = pose(other, control_weights({"happy": 10}))[:n] - vertices
    assert np.abs(smile).max() > 0.003
    jaw = other.rig.index("jaw")
    assert jaw in other.skin_joints[chin][other.skin_weights[chin] > 0.2]


def test_given_landmarks_override_found_ones(head, tmp_path):
    vertices, faces = load_head_mesh(_other_head(head, tmp_path))
    found = find_landmarks(vertices)
    nudged = dict(found, crown=found["crown"] + np.array([0.0, 0.0, 0.02]))
    a = transfer_rig(head, vertices, faces)
    b = transfer_rig(head, vertices, faces, landmarks={"crown": nudged["crown"]})
    assert not np.allclose(a.rig.rest, b.rig.rest)
    with pytest.raises(InputError, match="unknown landmark"):
        transfer_rig(head, vertices, faces, landmarks={"left_ear": found["ear_l"]})


def test_bad_head_meshes_are_refused(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("this is not a mesh\n")
    with pytest.raises(InputError, match="bad.obj"):
        load_head_mesh(bad)
    with pytest.raises(InputError, match="non-finite"):
        transfer_rig(default_head(), np.full((10, 3), np.nan), np.zeros((1, 3), int))


def test_seeded_variants_differ_and_keep_their_rig(head):
    a, b = vary(head, Look.from_seed(1)), vary(head, Look.from_seed(2))
    assert Look.from_seed(1) == Look.from_seed(1)
    assert a.skin_rgb != b.skin_rgb or a.hair_rgb != b.hair_rgb
    assert not np.allclose(a.vertices, b.vertices)
    for variant in (a, b):
        eye = variant.rig.rest[variant.rig.index("eye.L")]
        ball = variant.vertices[np.unique(variant.parts["eye_white"])]
        ball = ball[ball[:, 0] > 0]  # the left eye (east of the midline)
        assert np.linalg.norm(ball.mean(axis=0) - eye) < 0.004  # the joint stays in the eyeball
    wide = vary(head, Look(width=1.2))
    w0 = np.ptp(head.vertices[:, 0])
    assert np.ptp(wide.vertices[:, 0]) == pytest.approx(1.2 * w0, rel=0.05)
    with pytest.raises(ValueError, match="proportions"):
        vary(head, Look(height=3.0))
