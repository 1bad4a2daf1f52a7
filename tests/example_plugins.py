"""Tiny plugins used by the core tests: one component per hook family."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import trimesh

from vcm_core.cli_command import Command
from vcm_core.components import Reducer, SceneGenerator, Shader, TextAnalyser
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.params import Param, Schema
from vcm_core.plugin import hookimpl
from vcm_core.scene import Node, Primitive


class Boxes(SceneGenerator):
    """A row of boxes east of the origin."""

    name = "example.boxes"
    params: ClassVar[Schema] = Schema(
        count=Param("int", 3, "how many boxes", min=1, max=100),
        size_m=Param("float", 10.0, "box edge", unit="m", min=0.1, max=1000),
    )

    def generate(self, scene, ctx) -> None:
        if scene.frame is None:
            scene.frame = GeoFrame(GeoPoint(51.5, -0.12))
        scene.material(1, "box", color=(0.7, 0.3, 0.2, 1.0))
        size = self.options["size_m"]
        for i in range(self.options["count"]):
            box = trimesh.creation.box(extents=(size, size, size))
            box.apply_translation((i * size * 2, 0.0, size / 2))
            scene.add(Node(f"box{i}", [Primitive(box.vertices, box.faces, 1)], metadata={"index": i}))
        ctx.count("boxes", self.options["count"])


class Tint(Shader):
    """Recolour every material."""

    name = "example.tint"
    params: ClassVar[Schema] = Schema(red=Param("float", 1.0, "red channel", min=0, max=1))

    def shade(self, scene, ctx) -> None:
        for mat in scene.materials.values():
            mat.color = (self.options["red"], mat.color[1], mat.color[2], mat.color[3])


class KeepHalf(Reducer):
    """Keep every other triangle (a deliberately crude reducer for tests)."""

    name = "example.keep_half"
    params: ClassVar[Schema] = Schema()

    def reduce_primitive(self, primitive, target_faces):
        step = max(1, int(np.ceil(primitive.triangle_count / max(target_faces, 1))))
        return Primitive(primitive.vertices, primitive.faces[::step], primitive.material)

    def reduce(self, scene, ctx) -> None:
        for node in scene.nodes:
            node.primitives = [self.reduce_primitive(p, p.triangle_count // 2) for p in node.primitives]


class Keywords(TextAnalyser):
    """Emotion from a handful of keywords."""

    name = "example.keywords"
    params: ClassVar[Schema] = Schema()
    words: ClassVar[dict[str, str]] = {"happy": "happy", "scared": "fear", "sad": "sad"}

    def analyse(self, text: str, speaker: str = "user") -> dict[str, Any]:
        found = [self.words[w] for w in text.lower().replace("!", " ").split() if w in self.words]
        emotion = found[0] if found else None
        return {"text": text, "emotion": emotion, "intensity": 1 if emotion else 0,
                "sentences": [{"text": text, "emotion": emotion}], "mood": emotion}


class ExamplePlugin:
    """Hook implementations as methods of one object, as pluggy allows."""

    @hookimpl
    def vcm_scene_generators(self):
        return [Boxes]

    @hookimpl
    def vcm_shaders(self):
        return [Tint]

    @hookimpl
    def vcm_reducers(self):
        return [KeepHalf]

    @hookimpl
    def vcm_text_analysers(self):
        return [Keywords]

    @hookimpl
    def vcm_geocode(self, query):
        if query.postcode == "EX 1":
            return GeoPoint(50.72, -3.53, label="EX 1")
        return None

    @hookimpl
    def vcm_cli_commands(self):
        def configure(p):
            p.add_argument("word")

        def run(args):
            print(args.word.upper())
            return 0

        return [Command("shout", "print a word in capitals", configure, run)]


EXAMPLE = ("example", ExamplePlugin())
