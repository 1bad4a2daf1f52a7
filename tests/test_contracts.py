"""The contract suites applied to the core's exporters and to the example components."""

from __future__ import annotations

import json
import struct

import pytest
from example_plugins import EXAMPLE
from PIL import Image

from vcm_core.registry import Registry
from vcm_core.testing import (
    CommandContract,
    ExporterContract,
    GeneratorContract,
    ReducerContract,
    ShaderContract,
    TextAnalyserContract,
)
from vcm_core.testing.gltf import assert_valid_gltf


class TestGlb(ExporterContract):
    component = "core.glb"

    def check_file(self, path):
        assert path.read_bytes()[:4] == b"glTF"
        assert_valid_gltf(path)


class TestMergedGlb(TestGlb):
    def valid_params(self, tmp_path):
        return {"layout": "merged", "tile_size_m": 50.0}


class TestGltf(ExporterContract):
    component = "core.gltf"

    def check_file(self, path):
        assert json.loads(path.read_text())["asset"]["version"] == "2.0"
        assert_valid_gltf(path)


class TestPng(ExporterContract):
    component = "core.png"

    def valid_params(self, tmp_path):
        return {"width": 160, "height": 100}

    def check_file(self, path):
        assert Image.open(path).size == (160, 100)
        assert struct.unpack(">I", path.read_bytes()[16:20])[0] == 160


class TestGeoJson(ExporterContract):
    component = "core.geojson"

    def make_scene(self, tmp_path):
        import numpy as np

        from vcm_core.testing.contracts import sample_scene

        scene = sample_scene()
        for i, node in enumerate(scene.nodes):
            node.kind = "building"
            square = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]) + 20.0 * i
            hole = np.array([[2.0, 2.0], [2.0, 4.0], [4.0, 4.0], [4.0, 2.0]]) + 20.0 * i
            node.footprint = [[square, hole]] if i == 0 else [[square], [square + 12.0]]
            node.metadata["height_m"] = np.float64(9.5)
        return scene

    def check_file(self, path):
        import shapely

        doc = json.loads(path.read_text())
        assert doc["type"] == "FeatureCollection" and len(doc["features"]) == 2
        first, second = doc["features"]
        assert first["geometry"]["type"] == "Polygon" and second["geometry"]["type"] == "MultiPolygon"
        exterior, hole = first["geometry"]["coordinates"]
        assert shapely.LinearRing(exterior).is_ccw and not shapely.LinearRing(hole).is_ccw  # RFC 7946
        lon, lat = exterior[0]
        assert lon == pytest.approx(24.94, abs=1e-3) and lat == pytest.approx(60.17, abs=1e-3)
        assert first["properties"]["height_m"] == 9.5 and first["properties"]["kind"] == "building"


class _WithExamples:
    @pytest.fixture
    def registry(self, vcm_registry) -> Registry:
        return vcm_registry("core", extra=[EXAMPLE])


class TestExampleGenerator(_WithExamples, GeneratorContract):
    component = "example.boxes"

    def valid_params(self, tmp_path):
        return {"count": 2}


class TestExampleShader(_WithExamples, ShaderContract):
    component = "example.tint"


class TestExampleReducer(_WithExamples, ReducerContract):
    component = "example.keep_half"


class TestExampleTextAnalyser(_WithExamples, TextAnalyserContract):
    component = "example.keywords"


class TestPluginsCommand(CommandContract):
    command = "plugins"


class TestRunCommand(CommandContract):
    command = "run"


class TestValidateCommand(CommandContract):
    command = "validate"
