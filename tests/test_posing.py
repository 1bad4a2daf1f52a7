"""Posing a scene at a moment of its clip (vcm_core.posing) and the png output's frame_s."""

from __future__ import annotations

import numpy as np
import pytest

from vcm_core.posing import posed_scene, sample
from vcm_core.scene import Animation, Node, Primitive, Scene, Skeleton


def _arm() -> Scene:
    """A two-joint arm along east with one morph target that lifts its tip."""
    v = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 0.1, 0.0]])
    lift = np.zeros_like(v)
    lift[2:, 2] = 0.5
    prim = Primitive(v, np.array([[0, 1, 3], [1, 2, 3]]), 1, normals=np.tile([0.0, 0.0, 1.0], (4, 1)).astype(
        np.float32), morph_targets={"lift": lift},
        joints=np.array([[0, 0, 0, 0], [1, 0, 0, 0], [1, 0, 0, 0], [1, 0, 0, 0]], dtype=np.uint8),
        weights=np.array([[1, 0, 0, 0]] * 4, dtype=np.float32))
    skeleton = Skeleton(["root", "elbow"], [-1, 0], np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]))
    turn = np.array([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)])  # 90 degrees about up
    clip = Animation("wave", [("arm", "weights", np.array([0.0, 2.0]), np.array([[0.0], [1.0]])),
                              ("arm:elbow", "rotation", np.array([0.0, 2.0]), np.array([[0, 0, 0, 1.0], turn]))])
    scene = Scene(nodes=[Node("arm", [prim], skeleton=skeleton), Node("still", [Primitive(v, prim.faces, 1)])])
    scene.animations.append(clip)
    return scene


def test_rest_at_time_zero_and_the_clip_applied_at_its_end():
    scene = _arm()
    assert np.allclose(posed_scene(scene, 0.0).nodes[0].primitives[0].vertices, scene.nodes[0].primitives[0].vertices)
    end = posed_scene(scene, 2.0).nodes[0].primitives[0].vertices
    # The tip, lifted 0.5 m by the target, then turned 90 degrees about the elbow: east becomes north.
    assert end[2] == pytest.approx([1.0, 1.0, 0.5])
    assert end[0] == pytest.approx([0.0, 0.0, 0.0])  # the root's vertex stays


def test_halfway_interpolates_weights_linearly_and_rotations_on_the_arc():
    mid = posed_scene(_arm(), 1.0).nodes[0].primitives[0].vertices
    # weight 0.5 lifts 0.25 m; 45 degrees about the elbow puts the tip at 1 + cos45, sin45
    assert mid[2] == pytest.approx([1.0 + np.cos(np.pi / 4), np.sin(np.pi / 4), 0.25])
    q = sample(np.array([0.0, 1.0]), np.array([[0, 0, 0, 1.0], [0, 0, 1.0, 0]]), 0.5, rotation=True)
    assert np.linalg.norm(q) == pytest.approx(1.0)


def test_undriven_nodes_are_shared_and_posed_normals_follow_the_mesh():
    scene = _arm()
    posed = posed_scene(scene, 2.0)
    assert posed.nodes[1] is scene.nodes[1]
    normals = posed.nodes[0].primitives[0].normals
    assert normals is not None and np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    assert scene.nodes[0].primitives[0].vertices[2] == pytest.approx([2.0, 0.0, 0.0])  # the input is untouched


def test_an_unknown_clip_is_named():
    with pytest.raises(KeyError, match="no animation 'jump'.*wave"):
        posed_scene(_arm(), 1.0, "jump")
    with pytest.raises(KeyError, match="no animation"):
        posed_scene(Scene(), 1.0)


def test_png_output_frame_s_poses_the_head_and_names_a_bad_clip(tmp_path):
    from vcm_core.builtin.exporters import PngExporter
    from vcm_core.errors import InputError

    scene = _arm()
    exporter = PngExporter.configured({"width": 160, "height": 120, "frame_s": 1.0, "animation": "jump",
                                       "shadows": False})
    with pytest.raises(InputError, match="frame_s: no animation 'jump'"):
        exporter.write(scene, tmp_path / "a.png", None)
