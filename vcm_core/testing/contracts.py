"""Contract suites: the behaviour every component of a hook family must show.

Each suite is a plain class whose ``test_*`` methods pytest collects in a subclass
that sets ``component`` (the registered name) and overrides the input hooks
(``valid_params``, ``make_scene``, ...).
"""

from __future__ import annotations

import argparse
import hashlib
import json
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import pytest

from vcm_core.components import Exporter, Reducer, SceneGenerator, Shader, TextAnalyser, run_step
from vcm_core.context import StepContext
from vcm_core.export.gltf_scene import build
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.params import Param
from vcm_core.registry import Registry
from vcm_core.scene import Node, Primitive, Scene


def run_component(cls: type, options: dict[str, Any], scene: Scene, base_dir: Path) -> StepContext:
    """Run a step component on ``scene`` as the runner would; return its context."""
    checked, issues = cls.params.validate(options, (), base_dir)
    assert not issues, f"valid_params() did not validate: {issues}"
    ctx = StepContext(label=cls.name, base_dir=base_dir, tty=False)
    run_step(cls.configured(checked), scene, ctx)
    return ctx


def scene_digest(scene: Scene) -> str:
    """SHA-256 of the scene's GLB bytes: equal digests mean identical output."""
    return hashlib.sha256(build(scene).glb()).hexdigest()


def sample_scene() -> Scene:
    """A small geo-referenced scene with two boxes, for shaders, reducers and exporters."""
    import trimesh

    scene = Scene(name="contract", frame=GeoFrame(GeoPoint(60.17, 24.94)))
    scene.material(1, "wall")
    for i, size in enumerate((10.0, 6.0)):
        box = trimesh.creation.box(extents=(size, size, size * 1.5))
        box.apply_translation((i * 20.0, 0.0, size * 0.75))
        subdivided = box.subdivide().subdivide()
        scene.add(Node(f"box{i}", [Primitive(subdivided.vertices, subdivided.faces, 1)],
                       metadata={"size_m": size}))
    return scene


class ComponentContract:
    """What every component must satisfy, whatever its kind."""

    component: ClassVar[str] = ""
    kind: ClassVar[str] = ""

    def valid_params(self, tmp_path: Path) -> dict[str, Any]:
        """Parameters for a small, fast, valid run (override)."""
        return {}

    @pytest.fixture
    def registry(self) -> Registry:
        return Registry()

    @pytest.fixture
    def info(self, registry):
        broken = "".join(f"; {b}" for b in registry.broken.values())
        assert self.component in registry.components, (
            f"{self.component!r} is not registered; installed: {sorted(registry.components)}{broken}")
        return registry.components[self.component]

    def test_registered_with_kind(self, info) -> None:
        assert info.kind == self.kind

    def test_name_is_namespaced(self, info) -> None:
        plugin, _, local = info.name.partition(".")
        assert plugin and local and plugin.isidentifier() and local.isidentifier()

    def test_has_docstring(self, info) -> None:
        assert info.cls.summary(), f"{info.name} needs a docstring whose first line says what it does"

    def test_schema_is_documented(self, info) -> None:
        for name, param in info.cls.params.params.items():
            assert isinstance(param, Param)
            assert param.help, f"{info.name}: parameter {name!r} has no help text"
            if not param.required and param.default is not None and param.type in ("int", "float"):
                if param.min is not None:
                    assert param.default >= param.min, f"{name}: default below min"
                if param.max is not None:
                    assert param.default <= param.max, f"{name}: default above max"
            if param.type == "choice" and not param.required:
                assert param.default in param.choices

    def test_valid_params_validate(self, info, tmp_path) -> None:
        _, issues = info.cls.params.validate(self.valid_params(tmp_path), (), tmp_path)
        assert issues == []

    def test_unknown_param_is_rejected(self, info, tmp_path) -> None:
        params = {**self.valid_params(tmp_path), "no_such_option_xyz": 1}
        _, issues = info.cls.params.validate(params, ("with",), tmp_path)
        assert any(i.path == ("with", "no_such_option_xyz") for i in issues)


class _SceneStepContract(ComponentContract):
    def make_scene(self, tmp_path: Path) -> Scene:
        """The scene the step runs on (override; generators start from an empty one)."""
        return sample_scene()

    def run(self, info, tmp_path: Path) -> tuple[Scene, StepContext]:
        scene = self.make_scene(tmp_path)
        ctx = run_component(info.cls, self.valid_params(tmp_path), scene, tmp_path)
        return scene, ctx

    def test_is_deterministic(self, info, tmp_path) -> None:
        first, _ = self.run(info, tmp_path)
        second, _ = self.run(info, tmp_path)
        assert scene_digest(first) == scene_digest(second)

    def test_nodes_are_well_formed(self, info, tmp_path) -> None:
        scene, _ = self.run(info, tmp_path)
        for node in scene.nodes:
            assert node.name
            json.dumps(node.metadata, default=str)
            for prim in node.primitives:
                assert np.isfinite(prim.vertices).all()
                if prim.triangle_count:
                    assert int(prim.faces.max()) < len(prim.vertices)
                if prim.normals is not None:
                    assert prim.normals.shape == prim.vertices.shape


class GeneratorContract(_SceneStepContract):
    """Scene generators add geo-referenced nodes with geometry, as closed solids.

    Set ``location = (lat, lon)`` for a generator that builds around the recipe's
    ``scene.location`` (the run gives the scene that origin before the first step);
    leave it None for one that sets ``scene.frame`` from its data. Set
    ``closed_solids = False`` for a generator of open surfaces (terrain, billboards,
    heads); otherwise every node must close into an outward-facing solid.
    """

    kind = "generator"
    location: ClassVar[tuple[float, float] | None] = None
    closed_solids: ClassVar[bool] = True

    def make_scene(self, tmp_path: Path) -> Scene:
        frame = GeoFrame(GeoPoint(*self.location)) if self.location is not None else None
        return Scene(name="contract", frame=frame)

    def test_adds_nodes(self, info, tmp_path) -> None:
        scene, _ = self.run(info, tmp_path)
        assert scene.nodes, f"{info.name} added no nodes"
        assert scene.frame is not None, (
            "a generator must leave the scene geo-referenced: one that builds around the recipe's "
            "scene.location needs `location = (lat, lon)` on its contract class, as a run would give it")
        assert any(n.triangle_count for n in scene.nodes)

    def test_solids_are_closed(self, info, tmp_path) -> None:
        if not self.closed_solids:
            pytest.skip(f"{info.name} makes open surfaces (closed_solids = False)")
        from vcm_core.testing.meshes import is_closed, signed_volume

        scene, _ = self.run(info, tmp_path)
        for node in scene.nodes:
            if not node.triangle_count:
                continue
            assert is_closed(node.primitives), (
                f"{node.name}: its primitives do not close into a consistently wound solid once stored "
                "as float32 (a ring wound the wrong way, a gap, a sliver); set closed_solids = False "
                "for a generator of open surfaces")
            assert signed_volume(node.primitives) > 0, f"{node.name}: the solid is inside out"

    def test_is_a_generator(self, info) -> None:
        assert issubclass(info.cls, SceneGenerator)


class ShaderContract(_SceneStepContract):
    """Shaders change looks as geometry and materials, and keep every node."""

    kind = "shader"

    def test_keeps_nodes_and_materials_resolve(self, info, tmp_path) -> None:
        before = [n.name for n in self.make_scene(tmp_path).nodes]
        scene, _ = self.run(info, tmp_path)
        assert [n.name for n in scene.nodes][: len(before)] == before
        used = {p.material for n in scene.nodes for p in n.primitives}
        assert used <= set(scene.materials), f"materials used but not defined: {used - set(scene.materials)}"

    def test_is_a_shader(self, info) -> None:
        assert issubclass(info.cls, Shader)


class ReducerContract(_SceneStepContract):
    """Reducers lower triangle counts and honour a target."""

    kind = "reducer"

    def test_reduces(self, info, tmp_path) -> None:
        before = self.make_scene(tmp_path).stats()["triangles"]
        scene, _ = self.run(info, tmp_path)
        after = sum(p.triangle_count for n in scene.nodes for p in n.primitives)
        assert after < before

    def test_reduce_primitive_meets_target(self, info, tmp_path) -> None:
        prim = sample_scene().nodes[0].primitives[0]
        target = prim.triangle_count // 2
        out = info.cls.configured(info.cls.params.validate(self.valid_params(tmp_path), (), tmp_path)[0]) \
            .reduce_primitive(prim, target)
        assert out.triangle_count <= max(target, 4) * 1.1

    def test_is_a_reducer(self, info) -> None:
        assert issubclass(info.cls, Reducer)


class TextAnalyserContract(ComponentContract):
    """Text analysers return explainable emotion markup, the same for the same text."""

    kind = "text_analyser"
    emotions: ClassVar[tuple[str, ...]] = ("happy", "sad", "anger", "fear", "disgust", "surprise")

    def sample_texts(self) -> list[str]:
        return ["I am so happy to see you!", "This is a table.", "I'm really scared :("]

    def analyser(self, info, tmp_path):
        checked, _ = info.cls.params.validate(self.valid_params(tmp_path), (), tmp_path)
        return info.cls.configured(checked)

    def test_markup_shape(self, info, tmp_path) -> None:
        analyser = self.analyser(info, tmp_path)
        for text in self.sample_texts():
            out = analyser.analyse(text)
            assert out["text"] == text
            assert out["emotion"] is None or out["emotion"] in self.emotions
            assert 0 <= out["intensity"] <= 3
            assert isinstance(out["sentences"], list)

    def test_deterministic(self, info, tmp_path) -> None:
        texts = self.sample_texts()
        a = [self.analyser(info, tmp_path).analyse(t) for t in texts]
        b = [self.analyser(info, tmp_path).analyse(t) for t in texts]
        assert a == b

    def test_is_a_text_analyser(self, info) -> None:
        assert issubclass(info.cls, TextAnalyser)


class ExporterContract(ComponentContract):
    """Exporters write a complete file, identical for the same scene."""

    kind = "exporter"

    def make_scene(self, tmp_path: Path) -> Scene:
        return sample_scene()

    def check_file(self, path: Path) -> None:
        """Format-specific checks of a written file (override)."""

    def write(self, info, tmp_path: Path, name: str) -> Path:
        checked, issues = info.cls.params.validate(self.valid_params(tmp_path), (), tmp_path)
        assert not issues
        path = tmp_path / f"{name}.{info.cls.format}"
        info.cls.configured(checked).write(self.make_scene(tmp_path), path,
                                           StepContext(label=info.name, base_dir=tmp_path, tty=False))
        return path

    def test_writes_a_checked_file(self, info, tmp_path) -> None:
        path = self.write(info, tmp_path, "a")
        assert path.stat().st_size > 0
        self.check_file(path)

    def test_deterministic_bytes(self, info, tmp_path) -> None:
        assert self.write(info, tmp_path, "a").read_bytes() == self.write(info, tmp_path, "b").read_bytes()

    def test_is_an_exporter(self, info) -> None:
        assert issubclass(info.cls, Exporter) and info.cls.format

    def test_suffixes_are_file_suffixes(self, info) -> None:
        """Where given, each is a lower-case suffix with its dot (``.glb``), as recipes'
        output paths are checked against them."""
        for suffix in info.cls.suffixes:
            assert suffix.startswith(".") and suffix == suffix.lower() and len(suffix) > 1, suffix


class CommandContract:
    """A CLI sub-command has a unique name, help, and a parser that builds."""

    command: ClassVar[str] = ""

    @pytest.fixture
    def entry(self):
        registry = Registry()
        assert self.command in registry.commands, f"no command {self.command!r}"
        return registry.commands[self.command][1]

    def test_has_help(self, entry) -> None:
        assert entry.help

    def test_parser_builds_and_helps(self, entry, capsys) -> None:
        parser = argparse.ArgumentParser(prog=f"vcm {entry.name}")
        entry.configure(parser)
        with pytest.raises(SystemExit) as exc:
            parser.parse_args(["--help"])
        assert exc.value.code == 0
        assert capsys.readouterr().out


def recipe_error(tmp_path: Path, step: str, files: dict[str, str] | None = None) -> str:
    """What ``vcm validate`` says of a one-step recipe: the message of its
    :class:`~vcm_core.recipe.errors.RecipeError`. ``step`` is the step's YAML lines
    (``"- use: a.b\\n  with: {x: 1}"``); ``files`` are written beside the recipe first.
    The recipe is ``r.yaml`` in ``tmp_path``, its step at line 4."""
    from vcm_core.recipe.errors import RecipeError
    from vcm_core.recipe.load import load_recipe

    for name, text in (files or {}).items():
        (tmp_path / name).write_text(text)
    body = "".join(f"  {line}\n" for line in step.strip("\n").splitlines())
    recipe = tmp_path / "r.yaml"
    recipe.write_text("vcm: 1\nscene: {name: t, location: {lat: 60.17, lon: 24.94}}\nsteps:\n" + body
                      + "outputs:\n  - {format: glb, path: o.glb}\n")
    with pytest.raises(RecipeError) as err:
        load_recipe(recipe, Registry(), [])
    return str(err.value)
