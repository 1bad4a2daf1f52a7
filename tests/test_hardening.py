"""Bad inputs and bad output paths get a named error before any work; a run is all or nothing.

Each test reproduces a failure a user or a plugin author met (a traceback, a partial
output, an exit status of 0 for an empty city, a message without file:line or
plugin name) and checks what happens now.
"""

from __future__ import annotations

import io
import json
import os
import stat
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest
from example_plugins import EXAMPLE, Boxes

from vcm_core import atomic
from vcm_core.components import SceneGenerator
from vcm_core.params import Param, Schema
from vcm_core.plugin import hookimpl
from vcm_core.recipe import RecipeError, load_recipe
from vcm_core.run import EmptySceneError, run_recipe
from vcm_core.scene import Node, Primitive

VCM = [sys.executable, "-m", "vcm_core.cli"]

RECIPE = """\
vcm: 1
scene:
  name: t
  location: {lat: 51.5, lon: -0.12}
steps:
  - use: example.boxes
    with: {count: 2}
outputs:
  - {format: glb, path: out/t.glb}
  - {format: gltf, path: out/t.gltf}
"""


@pytest.fixture
def registry(vcm_registry):
    return vcm_registry("core", extra=[EXAMPLE])


def generators(*classes: type) -> object:
    """A plugin whose ``vcm_scene_generators`` gives ``classes``."""

    class Plugin:
        @hookimpl
        def vcm_scene_generators(self):
            return list(classes)

    return Plugin()


class Reads(Boxes):
    """Boxes, and a file it must be given."""

    name = "reads.file"
    params: ClassVar[Schema] = Schema(source=Param("path", help="the input", must_exist=True), **Boxes.params.params)


def write(tmp_path: Path, text: str, name: str = "r.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def problems(path: Path, registry, **kw) -> str:
    with pytest.raises(RecipeError) as exc:
        load_recipe(path, registry, **kw)
    return str(exc.value)


def test_a_recipe_that_never_ends_is_a_recipe_problem_not_read_into_memory(registry):
    assert "/dev/zero:1:1: error: not a recipe: over 16 MiB (it is a character device)" in \
        problems(Path("/dev/zero"), registry)


def test_a_recipe_that_is_a_folder_is_a_recipe_problem(tmp_path, registry):
    (tmp_path / "r.yaml").mkdir()
    assert f"{tmp_path / 'r.yaml'}:1:1: error: cannot read the recipe: Is a directory" in \
        problems(tmp_path / "r.yaml", registry)


# -- outputs: checked first, written all or nothing ---------------------------------------


def test_an_output_path_that_is_a_folder_is_a_recipe_problem(tmp_path, registry):
    (tmp_path / "out" / "t.gltf").mkdir(parents=True)
    text = problems(write(tmp_path, RECIPE), registry)
    assert f"{tmp_path / 'r.yaml'}:10:" in text and "==> At key: outputs[1].path" in text
    assert "is a folder; name a file in it" in text


def test_an_unwritable_output_folder_is_a_recipe_problem(tmp_path, registry):
    if not Path("/sys/kernel").is_dir():
        pytest.skip("needs /sys, a file system where no one, root included, can create files")
    text = problems(write(tmp_path, RECIPE), registry, out_dir="/sys/vcm-out")
    assert "==> At key: outputs[0].path" in text and "==> At key: outputs[1].path" in text
    assert "cannot write in /sys (permission denied); choose another folder (vcm run -o DIR)" in text


def test_two_outputs_to_one_file_are_refused(tmp_path, registry):
    text = problems(write(tmp_path, RECIPE.replace("out/t.gltf", "out/t.glb").replace("gltf,", "glb,")), registry)
    assert "is also outputs[0]; give each output its own file" in text


def test_an_output_name_too_long_for_its_temporary_name_is_a_recipe_problem(tmp_path, registry):
    # 245 bytes is a name the file system takes, but not with the 15 that the staged
    # write adds to it (vcm_core.atomic.temp_path_for): the run would fail at the end.
    text = problems(write(tmp_path, RECIPE.replace("out/t.glb", "out/" + "n" * 241 + ".glb")), registry)
    assert "==> At key: outputs[0].path" in text
    assert "names are at most 240 here (the file system allows 255, less 15 for the name it is first written under)" \
        in text


def test_a_folder_name_too_long_is_named_without_the_temporary_names_share(tmp_path, registry):
    text = problems(write(tmp_path, RECIPE), registry, out_dir=str(tmp_path / ("d" * 300)))
    assert "is a name of 300 bytes: names are at most 255 here\n" in text


def test_input_names_no_file_can_have_and_inputs_that_are_no_files_are_recipe_problems(tmp_path):
    from vcm_core.plugin.manager import get_plugin_manager
    from vcm_core.registry import Registry

    registry = Registry(get_plugin_manager(only=["core"], plugins=[("reads", generators(Reads))]))
    long = RECIPE.replace("example.boxes", "reads.file").replace("{count: 2}", "{source: " + "x" * 300 + ".pbf}")
    assert "r.yaml:7:20: error: " + "x" * 40 + "... is a name of 304 bytes: names are at most 255 here" in \
        problems(write(tmp_path, long), registry)
    nul = RECIPE.replace("example.boxes", "reads.file").replace("{count: 2}", '{source: "a\\0b.pbf"}')
    assert "holds a NUL character, which no file name can" in problems(write(tmp_path, nul), registry)
    os.mkfifo(tmp_path / "pipe.pbf")  # a reader would wait on it: not "file not found" either
    pipe = RECIPE.replace("example.boxes", "reads.file").replace("{count: 2}", "{source: pipe.pbf}")
    assert f"r.yaml:7:20: error: {tmp_path / 'pipe.pbf'} is a named pipe, not a file" in \
        problems(write(tmp_path, pipe), registry)


def test_the_system_refusing_a_file_mid_run_is_a_message_not_a_traceback(tmp_path, monkeypatch, capsys):
    from vcm_core import cli

    def refuse(args):
        raise OSError(28, "No space left on device", str(tmp_path / "out.glb"))

    monkeypatch.setattr(cli, "build_parser", lambda *a, **k: _parser_running(refuse))
    assert cli.main(["anything"]) == 1
    assert capsys.readouterr().err == f"vcm: {tmp_path / 'out.glb'}: no space left on device\n"


def _parser_running(run):
    import argparse

    parser = argparse.ArgumentParser()
    parser.add_argument("word")
    parser.set_defaults(_run=run)
    return parser


def one_building(tmp_path: Path) -> Path:
    """A recipe of one GeoJSON building, for runs of the real ``vcm`` command."""
    pytest.importorskip("vcm_gis", reason="these runs read a GeoJSON file with vcm-gis")
    (tmp_path / "one.geojson").write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"height": 10},
         "geometry": {"type": "Polygon", "coordinates": [[[-0.12, 51.5], [-0.1199, 51.5], [-0.1199, 51.5001],
                                                          [-0.12, 51.5]]]}}]}))
    return write(tmp_path, """\
        vcm: 1
        scene: {name: t, location: {lat: 51.5, lon: -0.12}}
        steps:
          - use: gis.buildings
            with: {source: one.geojson}
        outputs:
          - {format: glb, path: out/city.glb}
        """)


def test_cli_names_the_output_problem_before_any_step_runs(tmp_path):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "city.glb").mkdir()
    recipe = one_building(tmp_path)
    done = subprocess.run([*VCM, "run", str(recipe)], capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 1
    assert "Traceback" not in done.stderr and "[1/1]" not in done.stderr
    assert f"{recipe}:7:" in done.stderr and "city.glb is a folder" in done.stderr


def test_a_rename_failing_half_way_puts_every_file_back(tmp_path, monkeypatch):
    first, second = tmp_path / "a.glb", tmp_path / "b.png"
    first.write_bytes(b"old a")
    real = os.replace
    calls = []

    def flaky(src, dst):
        calls.append(Path(dst))
        if Path(dst) == second:
            raise PermissionError(13, "Permission denied", str(dst))
        return real(src, dst)

    monkeypatch.setattr(atomic.os, "replace", flaky)
    with pytest.raises(PermissionError), atomic.staged_outputs() as stage:
        stage(first).write_bytes(b"new a")
        stage(second).write_bytes(b"new b")
    assert first in calls, "the first file was renamed before the second failed"
    assert first.read_bytes() == b"old a" and not second.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.glb"]


def test_an_output_to_a_named_pipe_is_written_into_it_not_renamed_over(tmp_path):
    # Renaming a staged file over /dev/null (-o /dev/null, to discard) put a plain file
    # in the device's place. A named pipe is the same kind of stream, safe to test with.
    import threading

    pipe, plain = tmp_path / "pipe", tmp_path / "a.glb"
    os.mkfifo(pipe)
    got = []
    reader = threading.Thread(target=lambda: got.append(pipe.read_bytes()))
    reader.start()
    assert atomic.destination_problem(pipe) is None
    with atomic.staged_outputs() as stage:
        stage(plain).write_bytes(b"file")
        stage(pipe).write_bytes(b"streamed")
    reader.join(timeout=10)
    assert got == [b"streamed"] and plain.read_bytes() == b"file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.glb", "pipe"]
    assert stat.S_ISFIFO(os.stat(pipe).st_mode)


def test_an_output_through_a_symbolic_link_replaces_the_file_and_keeps_the_link(tmp_path):
    target, link = tmp_path / "v3.glb", tmp_path / "city.glb"
    target.write_bytes(b"old")
    link.symlink_to(target)
    atomic.write_bytes_atomic(link, b"new")
    assert link.is_symlink() and target.read_bytes() == b"new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["city.glb", "v3.glb"]


def test_outputs_to_a_socket_are_refused_before_any_work(tmp_path):
    import socket

    path = tmp_path / "s"
    with socket.socket(socket.AF_UNIX) as sock:
        sock.bind(str(path))
        assert atomic.destination_problem(path) == f"{path} is a socket, not a file"


def test_an_output_that_became_a_folder_during_the_run_writes_nothing(tmp_path, vcm_registry):
    class MakesAFolder(SceneGenerator):
        """Makes the second output's destination a folder while the run is going."""

        name = "folder.maker"
        params: ClassVar[Schema] = Schema()

        def generate(self, scene, ctx):
            (ctx.base_dir / "out" / "t.gltf").mkdir(parents=True)

    registry = vcm_registry("core", extra=[EXAMPLE, ("folder", generators(MakesAFolder))])
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "t.glb").write_bytes(b"the last good city")
    path = write(tmp_path, RECIPE.replace("    with: {count: 2}\n", "    with: {count: 2}\n  - use: folder.maker\n"))
    recipe = load_recipe(path, registry)
    with pytest.raises(OSError, match="is a folder"):
        run_recipe(recipe, registry, stream=io.StringIO(), tty=False)
    assert (tmp_path / "out" / "t.glb").read_bytes() == b"the last good city"
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["t.glb", "t.gltf"]


# -- empty and unplaced scenes --------------------------------------------------------------


class Nothing(SceneGenerator):
    """Reads a source and keeps none of it."""

    name = "nothing.here"
    params: ClassVar[Schema] = Schema()

    def generate(self, scene, ctx):
        ctx.count("read.features", 12)
        ctx.count("skipped.outside_area", 12)


EMPTY = RECIPE.replace("example.boxes", "nothing.here").replace("    with: {count: 2}\n", "")


def test_an_empty_scene_fails_with_the_counts_that_explain_it(tmp_path, vcm_registry):
    registry = vcm_registry("core", extra=[("nothing", generators(Nothing))])
    recipe = load_recipe(write(tmp_path, EMPTY), registry)
    with pytest.raises(EmptySceneError) as exc:
        run_recipe(recipe, registry, stream=io.StringIO(), tty=False)
    assert "nothing.here: read.features 12, skipped.outside_area 12" in str(exc.value)
    assert "--allow-empty" in str(exc.value)
    assert not (tmp_path / "out").exists()


def test_allow_empty_writes_the_empty_scene_with_a_warning(tmp_path, vcm_registry):
    registry = vcm_registry("core", extra=[("nothing", generators(Nothing))])
    recipe = load_recipe(write(tmp_path, EMPTY), registry)
    stream = io.StringIO()
    _, report = run_recipe(recipe, registry, stream=stream, tty=False, allow_empty=True)
    assert "the scene is empty" in stream.getvalue() and "the scene is empty" in report.format()
    assert (tmp_path / "out" / "t.glb").exists()


def test_a_recipe_without_a_place_warns_that_outputs_have_no_geo_reference(tmp_path, vcm_registry):
    class Unplaced(Boxes):
        """Boxes that leave the scene where it was."""

        name = "unplaced.boxes"

        def generate(self, scene, ctx):
            scene.material(1, "box")
            import trimesh

            box = trimesh.creation.box(extents=(1, 1, 1))
            scene.add(Node("box", [Primitive(box.vertices, box.faces, 1)]))

    registry = vcm_registry("core", extra=[("unplaced", generators(Unplaced))])
    text = RECIPE.replace("  location: {lat: 51.5, lon: -0.12}\n", "").replace("example.boxes", "unplaced.boxes")
    recipe = load_recipe(write(tmp_path, text.replace("    with: {count: 2}\n", "")), registry)
    stream = io.StringIO()
    _, report = run_recipe(recipe, registry, stream=stream, tty=False)
    assert "no place on Earth" in stream.getvalue() and "give scene.location" in report.format()


# -- recipe files ---------------------------------------------------------------------------


def test_a_missing_input_file_is_found_by_validation_at_its_line(tmp_path):
    from vcm_core.plugin.manager import get_plugin_manager
    from vcm_core.registry import Registry

    registry = Registry(get_plugin_manager(only=["core"], plugins=[("reads", generators(Reads))]))
    (tmp_path / "city.osm.pbf").write_bytes(b"x")
    text = RECIPE.replace("example.boxes", "reads.file").replace("{count: 2}", "{source: cty.osm.pbf}")
    message = problems(write(tmp_path, text), registry)
    assert f"r.yaml:7:20: error: file not found: {tmp_path / 'cty.osm.pbf'}" in message
    assert "==> At key: steps[0].with.source" in message and "did you mean: city.osm.pbf?" in message


def test_a_yaml_syntax_error_points_at_the_unclosed_line_in_plain_words(tmp_path, registry):
    path = write(tmp_path, """\
        vcm: 1
        scene:
          name: t
        steps:
          - use: example.boxes
            with: {count: 2
        outputs:
          - {format: glb, path: out/t.glb}
        """)
    message = problems(path, registry)
    assert f"{path}:6:11: error: YAML syntax error: this mapping is not closed; add the missing '}}'" in message
    assert "while while" not in message


def test_a_yaml_error_elsewhere_keeps_its_position_and_says_what_it_was_parsing(tmp_path, registry):
    message = problems(write(tmp_path, "vcm: 1\nscene:\n  name: a\n   x: 2\n"), registry)
    assert "r.yaml:4:5: error: YAML syntax error: mapping values are not allowed here" in message
    assert "while while" not in message
    assert "YAML indents with spaces, not tabs" in problems(write(tmp_path, "vcm: 1\nscene:\n\tname: a\n"), registry)


# -- plugin authors ---------------------------------------------------------------------------


def test_an_unknown_param_type_lists_the_valid_ones():
    with pytest.raises(ValueError) as exc:
        Param("dict", {}, "a mapping")
    assert "unknown parameter type 'dict'" in str(exc.value)
    assert "str, int, float, bool, path, choice, list, mapping, any" in str(exc.value)


def test_mapping_items_are_checked_and_paths_resolved(tmp_path):
    (tmp_path / "roof.png").write_bytes(b"png")
    schema = Schema(textures=Param("mapping", {}, "images", item=Param("path", must_exist=True)))
    values, issues = schema.validate({"textures": {2: "roof.png", 10: "wall.png"}}, ("with",), tmp_path)
    assert values["textures"][2] == tmp_path / "roof.png"
    assert [(i.path, i.message.split(":")[0]) for i in issues] == [(("with", "textures", 10), "file not found")]


def test_configured_goes_through_the_components_own_init():
    class Counts(Boxes):
        """Counts its instances."""

        name = "count.me"
        made: ClassVar[list] = []

        def __init__(self, **values):
            super().__init__(**values)
            self.made.append(self.options["count"])

    Counts.configured(Counts.params.validate({"count": 4})[0])
    assert Counts.made == [4]


def test_hooks_go_through_pluggy_so_its_monitoring_sees_them(vcm_plugin_manager):
    from vcm_core.registry import Registry

    pm = vcm_plugin_manager("core", extra=[EXAMPLE])
    seen = []
    undo = pm.add_hookcall_monitoring(lambda name, impls, kwargs: seen.append(name), lambda *a: None)
    Registry(pm)
    undo()
    assert {"vcm_scene_generators", "vcm_exporters", "vcm_cli_commands"} <= set(seen)


def test_a_step_sees_the_place_but_not_the_recipe(tmp_path, vcm_registry):
    seen = {}

    class Looks(Boxes):
        """Looks at its context."""

        name = "looks.around"

        def generate(self, scene, ctx):
            seen["location"] = ctx.location
            seen["has_recipe"] = hasattr(ctx, "recipe")
            super().generate(scene, ctx)

    registry = vcm_registry("core", extra=[("looks", generators(Looks))])
    text = RECIPE.replace("example.boxes", "looks.around").replace("{lat: 51.5, lon: -0.12}",
                                                                  "{lat: 51.5, lon: -0.12, radius_m: 300}")
    run_recipe(load_recipe(write(tmp_path, text), registry), registry, stream=io.StringIO(), tty=False)
    assert seen["location"].radius_m == 300 and not seen["has_recipe"]
    assert not hasattr(seen["location"], "recipe")


def test_a_geocoder_is_given_the_steps_input_files(tmp_path, vcm_registry):
    asked = []

    class Plugin:
        @hookimpl
        def vcm_scene_generators(self):
            return [Reads]

        @hookimpl
        def vcm_geocode(self, query):
            asked.append(query.sources)
            from vcm_core.geo import GeoPoint

            return GeoPoint(51.5, -0.1)

    registry = vcm_registry("core", extra=[("reads", Plugin())])
    (tmp_path / "a.osm").write_text("x")
    text = RECIPE.replace("{lat: 51.5, lon: -0.12}", '{postcode: "EC1A 1BB"}').replace(
        "example.boxes", "reads.file").replace("{count: 2}", "{source: a.osm}")
    run_recipe(load_recipe(write(tmp_path, text), registry), registry, stream=io.StringIO(), tty=False)
    assert asked == [(tmp_path / "a.osm",)]


def test_the_roof_material_is_a_named_core_convention():
    from vcm_core.scene import ROOF_MATERIAL, WALL_MATERIAL

    assert (WALL_MATERIAL, ROOF_MATERIAL) == (1, 2)


def test_footprint_rings_wound_either_way_extrude_to_closed_solids():
    from vcm_core.geometry.extrude import Footprints, extrude
    from vcm_core.testing.meshes import is_closed, signed_volume

    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=float)
    hole = np.array([[3, 3], [3, 6], [6, 6], [6, 3]], dtype=float)
    for outer, inner in ((square, hole), (square[::-1], hole[::-1])):
        solids = extrude(Footprints.from_rings([[outer, inner]]), np.zeros(1), np.full(1, 5.0))
        prims = solids.primitives(0, 1, 2)
        assert is_closed(prims) and signed_volume(prims) == pytest.approx((100 - 9) * 5.0)


def test_the_generator_contract_notices_an_open_solid(tmp_path, vcm_registry):
    from vcm_core.testing import GeneratorContract

    class Open(Boxes):
        """A box with its lid missing."""

        name = "open.box"

        def generate(self, scene, ctx):
            super().generate(scene, ctx)
            for node in scene.nodes:
                prim = node.primitives[0]
                node.primitives = [Primitive(prim.vertices, prim.faces[:-2], prim.material)]

    class Suite(GeneratorContract):
        component = "open.box"

    registry = vcm_registry("core", extra=[("open", generators(Open))])
    info = registry.components["open.box"]
    with pytest.raises(AssertionError, match="do not close into a consistently wound solid"):
        Suite().test_solids_are_closed(info, tmp_path)
    Suite().test_adds_nodes(info, tmp_path)  # the rest of the contract still passes


def test_the_generator_contract_gives_a_location_when_asked(tmp_path, vcm_registry):
    from vcm_core.testing import GeneratorContract

    class AroundOrigin(Boxes):
        """Boxes around the recipe's place; sets no frame of its own."""

        name = "around.origin"

        def generate(self, scene, ctx):
            frame = scene.frame
            super().generate(scene, ctx)
            scene.frame = frame

    class Unplaced(GeneratorContract):
        component = "around.origin"

    class Placed(Unplaced):
        location = (51.5, -0.12)

    info = vcm_registry("core", extra=[("around", generators(AroundOrigin))]).components["around.origin"]
    with pytest.raises(AssertionError, match=r"needs `location = \(lat, lon\)`"):
        Unplaced().test_adds_nodes(info, tmp_path)
    Placed().test_adds_nodes(info, tmp_path)


# -- the command line -------------------------------------------------------------------------


def test_describe_prints_one_components_parameters():
    done = subprocess.run([*VCM, "describe", "core.png"], capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("core.png  (exporter of format 'png', from plugin core: vcm-core")
    assert "parameters, in an output's `with:`" in done.stdout and "width" in done.stdout
    same = subprocess.run([*VCM, "plugins", "core.png"], capture_output=True, text=True, timeout=120, check=False)
    assert same.stdout == done.stdout
    typo = subprocess.run([*VCM, "describe", "core.pgn"], capture_output=True, text=True, timeout=120, check=False)
    assert typo.returncode == 1 and "did you mean: core.png" in typo.stderr and "Traceback" not in typo.stderr


def test_report_json_destination_is_checked_before_the_run(tmp_path):
    recipe = one_building(tmp_path)
    done = subprocess.run([*VCM, "run", str(recipe), "--report-json", str(tmp_path)], capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 1 and "--report-json" in done.stderr and "is a folder" in done.stderr


def test_printable_escapes_terminal_control_bytes():
    from vcm_core.cli_command import printable

    assert printable("I am \x1b[31mred\x07 and happy") == "I am \\x1b[31mred\\x07 and happy"
    assert printable("ok: é, 😀") == "ok: é, 😀"


def test_plugins_json_is_unchanged_in_shape():
    listing = json.loads(subprocess.run([*VCM, "plugins", "--json"], capture_output=True, text=True,
                                        timeout=120, check=True).stdout)
    assert all({"name", "distribution", "version", "hooks", "components", "commands"} <= set(p) for p in listing)


# -- a broken plugin is left out, named --------------------------------------------------------


def installed_plugin(site: Path, name: str, source: str) -> None:
    """A distribution ``vcm-<name>`` in ``site`` whose ``vcm`` entry point is the module ``source``."""
    site.mkdir(parents=True, exist_ok=True)
    (site / f"vcm_{name}.py").write_text(textwrap.dedent(source))
    info = site / f"vcm_{name}-0.3.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: vcm-{name}\nVersion: 0.3\n")
    (info / "entry_points.txt").write_text(f"[vcm]\n{name} = vcm_{name}\n")


def vcm_with(site: Path, *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run([*VCM, *args], capture_output=True, text=True, env=env, cwd=cwd, timeout=120,
                          check=False)


def test_a_plugin_that_raises_at_import_is_left_out_and_named(tmp_path):
    site = tmp_path / "site"
    installed_plugin(site, "crashes", """\
        import no_such_module_for_vcm_tests  # the plugin's bug
        """)
    done = vcm_with(site, "plugins")
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert "vcm: warning: plugin 'crashes' (vcm-crashes 0.3) failed to load and is left out: " \
           "ModuleNotFoundError: No module named 'no_such_module_for_vcm_tests'" in done.stderr
    assert "vcm_crashes.py:1" in done.stderr
    assert "crashes  vcm-crashes 0.3\n  BROKEN (import): ModuleNotFoundError" in done.stdout
    assert "core  vcm-core" in done.stdout and "core.glb" in done.stdout
    listing = json.loads(vcm_with(site, "plugins", "--json").stdout)
    broken = next(p for p in listing if p["name"] == "crashes")
    assert broken["broken"]["stage"] == "import" and broken["distribution"] == "vcm-crashes"

    recipe = write(tmp_path, """\
        vcm: 1
        scene: {name: t, location: {lat: 51.5, lon: -0.12}}
        steps:
          - use: crashes.things
        outputs:
          - {format: glb, path: out/t.glb}
        """)
    failed = vcm_with(site, "validate", str(recipe))
    assert failed.returncode == 1 and "Traceback" not in failed.stderr
    assert "unknown component 'crashes.things'" in failed.stderr
    assert "plugin 'crashes' (vcm-crashes 0.3) failed to load" in failed.stderr.split("==> At key")[1]


def test_a_plugin_whose_hook_raises_is_left_out_and_the_others_work(tmp_path):
    site = tmp_path / "site"
    installed_plugin(site, "hookfails", """\
        from vcm_core.plugin import hookimpl

        @hookimpl
        def vcm_scene_generators():
            raise RuntimeError("the plugin's own bug")
        """)
    done = vcm_with(site, "plugins")
    assert done.returncode == 0 and "Traceback" not in done.stderr
    assert "plugin 'hookfails' (vcm-hookfails 0.3) failed in vcm_scene_generators and is left out: " \
           "RuntimeError: the plugin's own bug" in done.stderr
    assert "hookfails  vcm-hookfails 0.3\n  BROKEN (vcm_scene_generators)" in done.stdout
    assert vcm_with(site, "describe", "core.glb").returncode == 0


def test_a_plugin_that_takes_a_taken_name_is_left_out_with_both_named(tmp_path):
    site = tmp_path / "site"
    installed_plugin(site, "clash", """\
        from typing import ClassVar

        from vcm_core.components import Exporter
        from vcm_core.params import Schema
        from vcm_core.plugin import hookimpl


        class Glb(Exporter):
            \"\"\"Another GLB writer.\"\"\"

            name = "core.glb"
            format = "glb2"
            params: ClassVar[Schema] = Schema()

            def write(self, scene, path, ctx):
                path.write_bytes(b"")


        @hookimpl
        def vcm_exporters():
            return [Glb]
        """)
    done = vcm_with(site, "plugins")
    assert done.returncode == 0
    assert "plugin 'clash' (vcm-clash 0.3) broke the plugin contract and is left out: component " \
           "'core.glb' is provided twice (core and clash)" in done.stderr


def test_the_strict_registry_raises_for_a_broken_plugin(vcm_registry):
    from vcm_core.errors import PluginError

    class Fails:
        @hookimpl
        def vcm_shaders(self):
            raise RuntimeError("boom")

    with pytest.raises(PluginError, match="plugin 'fails' failed in vcm_shaders and is left out: RuntimeError: boom"):
        vcm_registry("core", extra=[("fails", Fails())])
    lenient = vcm_registry("core", extra=[("fails", Fails()), EXAMPLE], strict=False)
    assert "fails" in lenient.broken and "example.boxes" in lenient.components
