"""Skinned nodes, rotation channels and sparse morph targets in the glTF writer."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from vcm_core.export.gltf_scene import build
from vcm_core.scene import Animation, Node, Primitive, Scene, Skeleton
from vcm_core.testing.gltf import assert_valid_gltf, load_in_three, read_glb


def arm_scene() -> Scene:
    """A 2 m bar along east, skinned to two joints, with a bend and a sparse morph target."""
    bar = trimesh.creation.box(extents=(2.0, 0.2, 0.2))
    bar = bar.subdivide().subdivide()
    v = np.asarray(bar.vertices) + [1.0, 0.0, 0.0]
    w_far = np.clip(v[:, 0] / 2.0, 0, 1)
    joints = np.zeros((len(v), 4), np.uint8)
    joints[:, 1] = 1
    weights = np.zeros((len(v), 4), np.float32)
    weights[:, 0], weights[:, 1] = 1 - w_far, w_far
    tip = np.zeros_like(v)
    tip[v[:, 0] > 1.9, 2] = 0.1  # only the tip moves: a sparse target
    scene = Scene(name="arm")
    scene.material(1, "arm")
    prim = Primitive(v, bar.faces, 1, morph_targets={"lift": tip}, joints=joints, weights=weights)
    scene.add(Node("arm", [prim], translation=(10.0, 20.0, 1.0),
                   skeleton=Skeleton(["shoulder", "elbow"], [-1, 0], np.array([[0.0, 0, 0], [1.0, 0, 0]]))))
    quarter = [0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]  # 90 degrees about up (ENU z)
    scene.animations.append(Animation("bend", [
        ("arm:elbow", "rotation", np.array([0.0, 1.0]), np.array([[0, 0, 0, 1.0], quarter])),
        ("arm", "weights", np.array([0.0, 1.0]), np.array([0.0, 1.0]))]))
    return scene


def test_skinned_node_validates_with_no_warnings(tmp_path):
    path = tmp_path / "arm.glb"
    path.write_bytes(build(arm_scene()).glb())
    (report,) = assert_valid_gltf(path)
    assert report["warnings"] == 0, report["messages"]


def test_joints_hierarchy_bind_matrices_and_rotation_axes():
    doc, binary = read_glb(build(arm_scene()).glb())
    nodes = {n["name"]: n for n in doc["nodes"]}
    mesh_node = nodes["arm"]
    assert "translation" not in mesh_node and mesh_node["skin"] == 0
    shoulder, elbow = nodes["arm_shoulder"], nodes["arm_elbow"]
    assert shoulder["translation"] == [10.0, 1.0, -20.0]  # ENU (10, 20, 1) in glTF axes
    assert elbow["translation"] == [1.0, 0.0, 0.0]
    assert doc["nodes"].index(elbow) in shoulder["children"]
    skin = doc["skins"][0]
    acc = doc["accessors"][skin["inverseBindMatrices"]]
    view = doc["bufferViews"][acc["bufferView"]]
    ibm = np.frombuffer(binary, "<f4", 32, view["byteOffset"] + acc.get("byteOffset", 0)).reshape(2, 4, 4)
    assert np.allclose(ibm[1][3, :3], [-11.0, -1.0, 20.0])  # column-major: translation in the last column
    channel = next(c for c in doc["animations"][0]["channels"] if c["target"]["path"] == "rotation")
    sampler = doc["animations"][0]["samplers"][channel["sampler"]]
    out = doc["accessors"][sampler["output"]]
    q = np.frombuffer(binary, "<f4", 8, doc["bufferViews"][out["bufferView"]]["byteOffset"] + out["byteOffset"])
    assert np.allclose(q[4:], [0.0, np.sin(np.pi / 4), 0.0, np.cos(np.pi / 4)])  # about glTF's y (up)


def test_sparse_morph_target_holds_only_moving_vertices():
    doc, _ = read_glb(build(arm_scene()).glb())
    target = doc["meshes"][0]["primitives"][0]["targets"][0]["POSITION"]
    acc = doc["accessors"][target]
    moving = int(np.sum(arm_scene().nodes[0].primitives[0].morph_targets["lift"][:, 2] != 0))
    assert "bufferView" not in acc and acc["sparse"]["count"] == moving < acc["count"]
    assert acc["max"][1] == pytest.approx(0.1)


def test_three_js_binds_the_skin_and_the_clip(tmp_path):
    path = tmp_path / "arm.glb"
    path.write_bytes(build(arm_scene()).glb())
    (report,) = load_in_three(path)
    assert report["ok"], report.get("error")
    (mesh,) = report["meshes"]
    assert mesh["skinned"] and mesh["bones"] == 2 and mesh["morphTargets"] == ["lift"]
    (clip,) = report["clips"]
    assert clip["bound"] == clip["tracks"] == 2
