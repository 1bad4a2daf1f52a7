"""glTF output: validator-clean, y-up, deterministic, with geo-reference and metadata."""

from __future__ import annotations

import numpy as np
import pytest

from vcm_core.export.gltf_scene import build
from vcm_core.scene import Animation, Node, Primitive
from vcm_core.testing.contracts import sample_scene
from vcm_core.testing.gltf import assert_valid_gltf, read_glb


def accessor_array(doc, binary, index):
    acc = doc["accessors"][index]
    view = doc["bufferViews"][acc["bufferView"]]
    dtype = {5126: "<f4", 5123: "<u2", 5125: "<u4"}[acc["componentType"]]
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[acc["type"]]
    start = view["byteOffset"] + acc.get("byteOffset", 0)
    return np.frombuffer(binary, dtype=dtype, count=acc["count"] * width, offset=start).reshape(acc["count"], width)


def morph_scene():
    scene = sample_scene()
    prim = scene.nodes[0].primitives[0]
    up = np.zeros_like(prim.vertices)
    up[:, 2] = 1.0
    prim.morph_targets = {"jawOpen": up, "eyeBlinkLeft": -up}
    lod = Primitive(prim.vertices, prim.faces[: len(prim.faces) // 2], prim.material)
    scene.nodes[1].lods = [(0.25, [lod])]
    scene.animations.append(Animation("talk", [("box0", "weights", np.array([0.0, 0.5, 1.0]),
                                                np.array([0, 0, 1, 0.2, 0, 0]))]))
    return scene


@pytest.mark.parametrize("layout", ["nodes", "merged"])
def test_glb_passes_the_khronos_validator(tmp_path, layout):
    path = tmp_path / f"{layout}.glb"
    path.write_bytes(build(sample_scene(), layout).glb())
    gltf = tmp_path / f"{layout}.gltf"
    gltf.write_bytes(build(sample_scene(), layout).gltf())
    assert_valid_gltf(path, gltf)


def test_morph_targets_animation_and_lods_validate(tmp_path):
    path = tmp_path / "morph.glb"
    path.write_bytes(build(morph_scene()).glb())
    (report,) = assert_valid_gltf(path)
    assert report["warnings"] == 0
    doc, _ = read_glb(path.read_bytes())
    mesh = doc["meshes"][doc["nodes"][0]["mesh"]]
    assert mesh["extras"]["targetNames"] == ["jawOpen", "eyeBlinkLeft"]
    assert len(mesh["primitives"][0]["targets"]) == 2
    assert doc["animations"][0]["channels"][0]["target"]["path"] == "weights"
    assert "MSFT_lod" in doc["nodes"][1]["extensions"]


def test_axes_are_enu_to_y_up():
    scene = sample_scene()
    scene.nodes = [Node("north", [Primitive([[0, 100, 0], [1, 100, 0], [0, 101, 5]], [[0, 1, 2]])])]
    doc, binary = read_glb(build(scene).glb())
    pos = accessor_array(doc, binary, doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"])
    # 100 m north becomes -z; 5 m up becomes +y.
    assert pos[0].tolist() == [0.0, 0.0, -100.0]
    assert pos[2].tolist() == [0.0, 5.0, -101.0]


def test_scene_extras_carry_georeference_and_provenance():
    scene = sample_scene()
    scene.extras.update({"recipe_digest": "abc", "plugins": {"vcm-core": "0.1.0"}})
    doc, _ = read_glb(build(scene).glb())
    extras = doc["scenes"][0]["extras"]
    assert extras["origin"] == {"lat": 60.17, "lon": 24.94, "height_m": 0.0}
    assert "+proj=tmerc" in extras["crs"] and extras["crs_wkt"].startswith("PROJCRS")
    assert extras["recipe_digest"] == "abc" and extras["plugins"] == {"vcm-core": "0.1.0"}
    assert doc["nodes"][0]["extras"] == {"size_m": 10.0}
    sun = next(n for n in doc["nodes"] if n["name"] == "sun")
    assert "KHR_lights_punctual" in sun["extensions"]


def test_sun_node_points_its_light_away_from_the_sun():
    scene = sample_scene()
    scene.sun.azimuth_deg, scene.sun.elevation_deg = 180.0, 30.0  # low in the south
    doc, _ = read_glb(build(scene).glb())
    x, y, z, w = next(n for n in doc["nodes"] if n["name"] == "sun")["rotation"]
    # Rotate the light's -Z axis by the quaternion.
    v = np.array([0.0, 0.0, -1.0])
    q = np.array([x, y, z])
    light = v + 2 * np.cross(q, np.cross(q, v) + w * v)
    # The light travels north (glTF -z) and down (-y).
    assert light[2] < -0.8 and light[1] < -0.4 and abs(light[0]) < 1e-6


def test_same_scene_same_bytes():
    assert build(morph_scene()).glb() == build(morph_scene()).glb()
    assert build(sample_scene(), "merged").glb() == build(sample_scene(), "merged").glb()


def test_merged_layout_feature_ids_index_the_property_table():
    scene = sample_scene()
    doc, binary = read_glb(build(scene, "merged", tile_size_m=1000).glb())
    assert {"EXT_mesh_features", "EXT_structural_metadata"} <= set(doc["extensionsUsed"])
    meta = doc["extensions"]["EXT_structural_metadata"]
    table = meta["propertyTables"][0]
    assert table["count"] == len(scene.nodes)
    # Decode the node names from the STRING property.
    names_prop = table["properties"]["name"]
    values = doc["bufferViews"][names_prop["values"]]
    offsets_view = doc["bufferViews"][names_prop["stringOffsets"]]
    offsets = np.frombuffer(binary, "<u4", table["count"] + 1, offsets_view["byteOffset"])
    raw = binary[values["byteOffset"]:values["byteOffset"] + values["byteLength"]]
    names = [raw[a:b].decode() for a, b in zip(offsets[:-1], offsets[1:])]
    assert names == [n.name for n in scene.nodes]
    sizes_view = doc["bufferViews"][table["properties"]["size_m"]["values"]]
    assert np.frombuffer(binary, "<f8", 2, sizes_view["byteOffset"]).tolist() == [10.0, 6.0]
    prim = doc["meshes"][0]["primitives"][0]
    fids = accessor_array(doc, binary, prim["attributes"]["_FEATURE_ID_0"]).ravel()
    assert set(fids.tolist()) == {0.0, 1.0}
    assert prim["extensions"]["EXT_mesh_features"]["featureIds"][0]["featureCount"] == 2
    # Each feature's vertices are where that node's were.
    pos = accessor_array(doc, binary, prim["attributes"]["POSITION"])
    assert pos[fids == 1][:, 0].min() > 10  # box1 stands 20 m east


def test_big_documents_are_written_in_pieces_with_the_same_bytes(monkeypatch):
    import vcm_core.export.gltf as gltf

    whole = build(morph_scene()).glb()
    monkeypatch.setattr(gltf, "_JSON_BATCH", 2)  # every scene is "big" now
    monkeypatch.setattr(gltf, "_ENU_CHUNK_ROWS", 50)  # and positions come in many chunks
    batched = build(morph_scene()).glb()
    assert batched == whole
    doc, _ = read_glb(batched)
    assert len(doc["accessors"]) >= 8


def city_scene(n: int = 30):
    scene = sample_scene()
    box = scene.nodes[1].primitives[0]
    for i in range(n):  # nodes and meshes enough to be written a batch at a time
        scene.add(Node(f"house{i}", [Primitive(box.vertices + (i * 15.0, 30.0, 0.0), box.faces, 1)],
                       metadata={"storeys": i % 4, "name": f"house {i}"}))
    return scene


def test_long_node_and_mesh_lists_are_streamed_with_the_same_bytes(monkeypatch, tmp_path):
    import io

    import vcm_core.export.gltf as gltf

    whole = build(city_scene()).glb()
    monkeypatch.setattr(gltf, "_JSON_BATCH", 3)
    builder = build(city_scene())
    builder._binary()  # lays out the buffer and computes the bounds, as write_glb does first
    parts = list(builder._json_parts(builder._finish_json()))
    assert len(parts) > 3 * 3  # nodes, meshes and accessors each came in several batches
    assert build(city_scene()).glb() == whole  # a seekable stream: the header is patched afterwards

    class Pipe(io.RawIOBase):  # a stream that cannot seek: the JSON is joined first
        def __init__(self):
            self.data = bytearray()

        def writable(self):
            return True

        def write(self, b):
            self.data += bytes(b)
            return len(b)

    pipe = Pipe()
    build(city_scene()).write_glb(pipe)
    assert bytes(pipe.data) == whole
    path = tmp_path / "city.glb"
    path.write_bytes(whole)
    assert_valid_gltf(path)
