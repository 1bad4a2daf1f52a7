"""Running recipes: outputs appear whole or not at all, with a report and progress."""

from __future__ import annotations

import io
from typing import ClassVar

import pytest
from example_plugins import EXAMPLE

from vcm_core.components import Exporter, SceneGenerator
from vcm_core.errors import StepError
from vcm_core.params import Schema
from vcm_core.plugin import hookimpl
from vcm_core.progress import Progress
from vcm_core.recipe import load_recipe
from vcm_core.run import run_recipe


class Broken(Exporter):
    """Writes half a file, then fails."""

    name = "broken.half"
    format = "half"
    params: ClassVar[Schema] = Schema()

    def write(self, scene, path, ctx):
        path.write_bytes(b"partial")
        raise RuntimeError("disk on fire")


class BrokenPlugin:
    @hookimpl
    def vcm_exporters(self):
        return [Broken]


class Seen(SceneGenerator):
    """Notes the rebuilt_later its step was given."""

    name = "seen.note"
    params: ClassVar[Schema] = Schema()
    given: ClassVar[list[frozenset[str]]] = []

    def generate(self, scene, ctx):
        Seen.given.append(ctx.rebuilt_later)


class Rebuilder(Seen):
    """Claims to rebuild every building from its footprint."""

    name = "seen.rebuilder"
    rebuilds: ClassVar[frozenset[str]] = frozenset({"building"})


class SeenPlugin:
    @hookimpl
    def vcm_scene_generators(self):
        return [Seen, Rebuilder]


RECIPE = """vcm: 1
scene: {name: t}
steps:
  - use: example.boxes
outputs:
  - {format: glb, path: out/t.glb}
"""


@pytest.fixture
def registry(vcm_registry):
    return vcm_registry("core", extra=[EXAMPLE, ("broken", BrokenPlugin()), ("seen", SeenPlugin())])


def test_failed_output_leaves_no_partial_file_and_keeps_the_old_one(tmp_path, registry):
    path = tmp_path / "r.yaml"
    path.write_text(RECIPE)
    run_recipe(load_recipe(path, registry), registry, stream=io.StringIO(), tty=False)
    old = (tmp_path / "out" / "t.glb").read_bytes()
    path.write_text(RECIPE.replace("count", "x") + "  - {format: half, path: out/h.bin}\n")
    recipe = load_recipe(path, registry, overrides=["steps[0].with.count=7"])
    with pytest.raises(StepError, match=r"outputs\[1\] \(half .*disk on fire"):
        run_recipe(recipe, registry, stream=io.StringIO(), tty=False)
    assert (tmp_path / "out" / "t.glb").read_bytes() == old
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["t.glb"]


def test_failing_step_is_named_and_writes_nothing(tmp_path, vcm_registry):
    class Explodes(SceneGenerator):
        """Fails halfway."""

        name = "explodes.now"
        params: ClassVar[Schema] = Schema()

        def generate(self, scene, ctx):
            raise ValueError("bad data")

    class Plugin:
        @hookimpl
        def vcm_scene_generators(self):
            return [Explodes]

    registry = vcm_registry("core", extra=[EXAMPLE, ("explodes", Plugin())])
    path = tmp_path / "r.yaml"
    path.write_text(RECIPE.replace("  - use: example.boxes", "  - use: example.boxes\n  - use: explodes.now"))
    with pytest.raises(StepError, match=r"steps\[1\] \(explodes.now\) failed: ValueError: bad data"):
        run_recipe(load_recipe(path, registry), registry, stream=io.StringIO(), tty=False)
    assert not (tmp_path / "out").exists()


def test_report_counts_and_timings(tmp_path, registry):
    path = tmp_path / "r.yaml"
    path.write_text(RECIPE)
    scene, report = run_recipe(load_recipe(path, registry), registry, stream=io.StringIO(), tty=False)
    text = report.format()
    assert "boxes" in text and "wrote" in text and "total" in text
    assert report.stats["nodes"] == 3 and report.outputs == [tmp_path / "out" / "t.glb"]
    assert scene.cameras and scene.cameras[0].name == "preview"


def test_progress_plain_lines_and_bar():
    plain = io.StringIO()
    with Progress("work", 100, stream=plain, tty=False) as p:
        for _ in range(100):
            p.advance()
    lines = plain.getvalue().splitlines()
    assert lines[0] == "  work: 0/100 (0%)" and lines[-1] == "  work: 100/100 (100%)"
    assert len(lines) == 5
    bar = io.StringIO()
    with Progress("work", 10, stream=bar, tty=True) as p:
        p.advance(5)
    assert "\r" in bar.getvalue() and "[" in bar.getvalue() and bar.getvalue().endswith("\n")


def test_earlier_steps_are_told_what_later_ones_rebuild(tmp_path, registry):
    path = tmp_path / "r.yaml"
    path.write_text("vcm: 1\nscene: {name: t}\nsteps:\n  - use: seen.note\n  - use: seen.rebuilder\n"
                    "  - use: seen.note\n")
    Seen.given.clear()
    run_recipe(load_recipe(path, registry), registry, stream=io.StringIO(), tty=False, allow_empty=True)
    assert Seen.given == [frozenset({"building"}), frozenset(), frozenset()]


BRANCHED = """vcm: 1
scene: {name: t}
steps:
  - use: example.boxes
outputs:
  - {format: glb, path: out/plain.glb}
  - {format: glb, path: out/red.glb, steps: [{use: example.tint, with: {red: 1.0}}]}
  - {format: gltf, path: out/red.gltf, steps: [{use: example.tint, with: {red: 1.0}}]}
  - {format: glb, path: out/dark.glb, steps: [{use: example.tint, with: {red: 0.0}}]}
"""


def test_an_outputs_own_steps_run_on_a_copy_shared_by_outputs_with_the_same_steps(tmp_path, registry):
    import json

    from vcm_core.testing.gltf import read_glb

    (tmp_path / "r.yaml").write_text(BRANCHED)
    scene, report = run_recipe(load_recipe(tmp_path / "r.yaml", registry), registry, stream=io.StringIO())
    reds = {}
    for name in ("plain", "red", "dark"):
        doc, _ = read_glb((tmp_path / "out" / f"{name}.glb").read_bytes())
        reds[name] = doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"][0]
    assert reds["red"] == 1.0 and reds["dark"] == 0.0 and reds["plain"] not in (0.0, 1.0)
    assert scene.materials[min(scene.materials)].color[0] == reds["plain"]  # the scene itself is untouched
    gltf = json.loads((tmp_path / "out" / "red.gltf").read_text())
    assert gltf["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"][0] == 1.0
    branch_steps = [label for label, *_ in report.entries if label.startswith("outputs[")]
    assert branch_steps == ["outputs[1] example.tint", "outputs[3] example.tint"]  # red.gltf shared red.glb's copy


def test_an_outputs_steps_are_checked_before_anything_runs(tmp_path, registry):
    from vcm_core.recipe.errors import RecipeError

    bad = BRANCHED.replace("red: 0.0", "red: 7.0")
    bad = bad.replace("example.tint, with: {red: 1.0}}]}\n  - {format: gltf", "example.tnt}]}\n  - {format: gltf")
    (tmp_path / "r.yaml").write_text(bad)
    with pytest.raises(RecipeError) as err:
        load_recipe(tmp_path / "r.yaml", registry)
    text = str(err.value)
    assert "outputs[1].steps[0].use" in text and "example.tint" in text  # the closest name
    assert "outputs[3].steps[0].with.red" in text
    assert not (tmp_path / "out").exists()


class Borrowing(SceneGenerator):
    """Builds boxes numbered 0-5, and tells a tile's window which are its neighbours'."""

    name = "seen.borrowing"
    params: ClassVar[Schema] = Schema()

    def generate(self, scene, ctx):
        import numpy as np

        from vcm_core.scene import Node, Primitive

        box = Primitive(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float), np.array([[0, 1, 2]]))
        nodes = [scene.add(Node(f"b{i}", [box], kind="building")) for i in range(6)]
        if ctx.window is not None:
            owned = ctx.window.owns(ctx.base_dir / "src", np.arange(6))
            ctx.window.borrowed.extend(n for n, own in zip(nodes, owned) if not own)


def test_a_tile_window_s_borrowed_nodes_are_taken_out_before_the_outputs(tmp_path, vcm_registry):
    import numpy as np

    from vcm_core.context import TileWindow
    from vcm_core.testing.gltf import read_glb

    class Plugin:
        @hookimpl
        def vcm_scene_generators(self):
            return [Borrowing]

    registry = vcm_registry("core", extra=[("borrowing", Plugin())])
    path = tmp_path / "r.yaml"
    path.write_text("vcm: 1\nscene: {name: t}\nsteps:\n  - use: seen.borrowing\n"
                    "outputs:\n  - {format: glb, path: out/t.glb}\n")
    key = str((tmp_path / "src").resolve())
    window = TileWindow("1/0/1", records={key: np.arange(6)}, owned={key: np.array([1, 4])})
    scene, report = run_recipe(load_recipe(path, registry), registry, stream=io.StringIO(), tty=False,
                               allow_empty=True, window=window)
    assert [n.name for n in scene.nodes] == ["b1", "b4"]
    assert ("tile", 0.0, {"borrowed_from_neighbours": 4}, []) in report.entries
    assert report.stats["nodes"] == 2
    doc, _ = read_glb((tmp_path / "out" / "t.glb").read_bytes())
    assert [n["name"] for n in doc["nodes"] if "mesh" in n] == ["b1", "b4"]


def test_the_tiling_section_is_validated_with_the_recipe(tmp_path, registry):
    from vcm_core.recipe.errors import RecipeError

    path = tmp_path / "r.yaml"
    path.write_text("vcm: 1\nscene: {name: t}\ntiling: {max_buildings: 50, margin: 3}\n"
                    "steps:\n  - use: example.boxes\n")
    with pytest.raises(RecipeError) as err:
        load_recipe(path, registry)
    assert "r.yaml:3:" in str(err.value) and "margin" in str(err.value)
    path.write_text("vcm: 1\nscene: {name: t}\ntiling: {max_buildings: 50}\nsteps:\n  - use: example.boxes\n")
    assert load_recipe(path, registry).tiling == {"max_buildings": 50, "margin_m": 30.0, "max_depth": 16}
