"""Textures by material ID: embedded images and metre-based UVs, validator-clean."""

from __future__ import annotations

import io
import json
import struct

import numpy as np
from PIL import Image

from vcm_building_creator.solid import FLOOR, ROOF
from vcm_core.recipe import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.testing.gltf import assert_valid_gltf


def test_textured_buildings(tmp_path):
    Image.new("RGB", (64, 64), (180, 60, 40)).save(tmp_path / "tiles.png")
    Image.new("RGB", (64, 64), (220, 210, 190)).save(tmp_path / "facade.jpg")
    (tmp_path / "r.yaml").write_text(
        "vcm: 1\nscene: {name: t, location: {lat: 60.17, lon: 24.94}}\nsteps:\n"
        "  - use: building_creator.roofs\n    with:\n"
        "      textures: {2: tiles.png, 10: facade.jpg, 11: facade.jpg}\n"
        "      footprints:\n"
        "        - {name: a, points: [[0, 0], [12, 0], [12, 8], [0, 8]], height_m: 10, levels: 2,"
        " roof_shape: gabled}\n"
        "outputs:\n  - {format: glb, path: t.glb}\n")
    registry = Registry()
    scene, report = run_recipe(load_recipe(tmp_path / "r.yaml", registry), registry, stream=io.StringIO(),
                               tty=False)
    assert report.entries[0][2]["textures.materials"] == 3
    assert scene.materials[ROOF].texture_png[:4] == b"\x89PNG"
    ground = next(p for p in scene.nodes[0].primitives if p.material == FLOOR)
    # Facades tile once per storey: the ground storey's v runs from 0 to 1.
    assert ground.uvs[:, 1].min() == np.float32(0.0) and abs(float(ground.uvs[:, 1].max()) - 1.0) < 1e-6
    glb = tmp_path / "t.glb"
    assert_valid_gltf(glb)
    data = glb.read_bytes()
    (jlen,) = struct.unpack_from("<I", data, 12)
    doc = json.loads(data[20:20 + jlen])
    assert len(doc["images"]) == 3 and all(i["mimeType"] == "image/png" for i in doc["images"])
    assert all("TEXCOORD_0" in p["attributes"] for m in doc["meshes"] for p in m["primitives"]
               if "baseColorTexture" in doc["materials"][p["material"]]["pbrMetallicRoughness"])
