"""One test per hook spec (the meta-test in test_meta.py checks that each exists)."""

from __future__ import annotations

import argparse

import pytest
from example_plugins import EXAMPLE, Boxes, Keywords

from vcm_core.errors import PluginError
from vcm_core.plugin import hookimpl, hookspec
from vcm_core.plugin.manager import Hooks
from vcm_core.recipe import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe


def recipe(tmp_path, steps: str, extra_scene: str = "") -> object:
    path = tmp_path / "r.yaml"
    lines = ["vcm: 1", "scene:", "  name: hooks", extra_scene, "steps:", steps,
             "outputs:", "  - {format: glb, path: out.glb}", ""]
    path.write_text("\n".join(line for line in lines if line))
    return path


@pytest.fixture
def registry(vcm_registry):
    return vcm_registry("core", extra=[EXAMPLE])


def run(path, registry):
    return run_recipe(load_recipe(path, registry), registry, stream=open("/dev/null", "w"), tty=False)


def test_hook_vcm_scene_generators(tmp_path, registry):
    info = registry.components["example.boxes"]
    assert info.kind == "generator" and info.plugin == "example" and info.cls is Boxes
    scene, report = run(recipe(tmp_path, "  - use: example.boxes\n    with: {count: 4}"), registry)
    assert [n.name for n in scene.nodes] == ["box0", "box1", "box2", "box3"]
    assert report.entries[0][2] == {"boxes": 4}


def test_hook_vcm_shaders(tmp_path, registry):
    steps = "  - use: example.boxes\n  - use: example.tint\n    with: {red: 0.25}"
    scene, _ = run(recipe(tmp_path, steps), registry)
    assert registry.components["example.tint"].kind == "shader"
    assert scene.materials[1].color[0] == 0.25


def test_hook_vcm_reducers(tmp_path, registry):
    base, _ = run(recipe(tmp_path, "  - use: example.boxes"), registry)
    reduced, _ = run(recipe(tmp_path, "  - use: example.boxes\n  - use: example.keep_half"), registry)
    assert registry.components["example.keep_half"].kind == "reducer"
    assert reduced.stats()["triangles"] == base.stats()["triangles"] // 2


def test_hook_vcm_text_analysers(registry):
    info = registry.components["example.keywords"]
    assert info.kind == "text_analyser" and info.cls is Keywords
    assert info.cls.configured({}).analyse("I am happy")["emotion"] == "happy"


def test_hook_vcm_text_analysers_cannot_be_steps(tmp_path, registry):
    from vcm_core.recipe import RecipeError

    with pytest.raises(RecipeError, match="is a text_analyser, not a recipe step"):
        load_recipe(recipe(tmp_path, "  - use: example.keywords"), registry)


def test_hook_vcm_exporters(registry):
    assert {"glb", "gltf", "png"} <= set(registry.formats)
    assert registry.formats["glb"].plugin == "core"


def test_hook_vcm_geocode(tmp_path, registry):
    path = recipe(tmp_path, "  - use: example.boxes", extra_scene='  location: {postcode: "EX 1"}')
    scene, _ = run(path, registry)
    assert (scene.frame.origin.lat, scene.frame.origin.lon) == (50.72, -3.53)


def test_hook_vcm_geocode_unanswered(tmp_path, registry):
    from vcm_core.errors import LocationError

    path = recipe(tmp_path, "  - use: example.boxes", extra_scene='  location: {postcode: "ZZ 9"}')
    with pytest.raises(LocationError, match="no installed plugin can look up postcode 'ZZ 9'"):
        run(path, registry)


def test_hook_vcm_cli_commands(registry, capsys):
    owner, cmd = registry.commands["shout"]
    assert owner == "example"
    parser = argparse.ArgumentParser()
    cmd.configure(parser)
    assert cmd.run(parser.parse_args(["hello"])) == 0
    assert capsys.readouterr().out == "HELLO\n"
    assert {"plugins", "validate", "run"} <= set(registry.commands)


class _GreetingSpecs:
    """A hook one plugin defines for others (a hookspec class, as pluggy allows)."""

    @hookspec
    def vcm_greetings(self):
        """Return greetings."""


def test_hook_vcm_configure(vcm_plugin_manager):
    # One plugin adds a hook of its own and gathers what the others give through it; a
    # plugin implementing that hook marks it optional, since its spec comes only now.
    gathered = []

    class Host:
        @hookimpl
        def vcm_configure(self, pluginmanager):
            pluginmanager.add_hookspecs(_GreetingSpecs)
            gathered.extend((p.plugin, p.value) for p in Hooks(pluginmanager).collect("vcm_greetings"))

    class Guest:
        @hookimpl(optionalhook=True)
        def vcm_greetings(self):
            return ["hello"]

    class Broken:
        @hookimpl
        def vcm_configure(self, pluginmanager):
            raise RuntimeError("no configuration today")

        @hookimpl
        def vcm_scene_generators(self):
            return [Boxes]

    registry = Registry(vcm_plugin_manager("core", extra=[("guest", Guest()), ("host", Host()),
                                                          ("broken", Broken())]))
    assert gathered == [("guest", "hello")]
    # the plugin that raised is left out, its components with it, and named with its error
    assert registry.broken["broken"].stage == "vcm_configure"
    assert "no configuration today" in registry.broken["broken"].error
    assert "example.boxes" not in registry.components and "core.glb" in registry.components
    with pytest.raises(PluginError, match="failed in vcm_configure"):
        Registry(vcm_plugin_manager("core", extra=[("broken", Broken())]), strict=True)


def test_duplicate_component_names_are_refused(vcm_plugin_manager):
    class Again:
        @hookimpl
        def vcm_scene_generators(self):
            return [Boxes]

    pm = vcm_plugin_manager("core", extra=[EXAMPLE, ("again", Again())])
    with pytest.raises(PluginError, match="'example.boxes' is provided twice"):
        Registry(pm, strict=True)
    lenient = Registry(vcm_plugin_manager("core", extra=[EXAMPLE, ("again", Again())]))
    assert lenient.components["example.boxes"].plugin == "example"
    assert "provided twice (example and again)" in str(lenient.broken["again"])


def test_malformed_components_are_refused(vcm_plugin_manager):
    class NoDoc(Boxes):
        name = "bad.nodoc"

    NoDoc.__doc__ = None

    class BadName(Boxes):
        """Has a doc."""

        name = "NoDot"

    for cls, message in ((NoDoc, "has no docstring"), (BadName, "is not '<plugin>.<component>'")):
        class Plugin:
            @hookimpl
            def vcm_scene_generators(self, cls=cls):
                return [cls]

        with pytest.raises(PluginError, match=message):
            Registry(vcm_plugin_manager("core", extra=[("bad", Plugin())]), strict=True)
        lenient = Registry(vcm_plugin_manager("core", extra=[("bad", Plugin())]))
        assert message in lenient.broken["bad"].error and "core.glb" in lenient.components


def test_unknown_hook_is_refused(vcm_plugin_manager):
    class Typo:
        @hookimpl
        def vcm_scene_generatorz(self):
            return []

    from pluggy import PluginValidationError

    with pytest.raises(PluginValidationError):
        vcm_plugin_manager("core", extra=[("typo", Typo())])


def test_entry_points_load_once_each_with_their_distribution(monkeypatch):
    """Each plugin's entry point is imported directly: pluggy's loader, which scans every
    installed distribution again for each plugin, is not used (those scans would be most of
    a short command's start-up)."""
    import pluggy

    from vcm_core.plugin.manager import Hooks, get_plugin_manager

    def refuse(*args, **kwargs):
        raise AssertionError("load_setuptools_entrypoints scans every distribution")

    monkeypatch.setattr(pluggy.PluginManager, "load_setuptools_entrypoints", refuse)
    pm = get_plugin_manager()
    assert not pm.broken
    dists = Hooks(pm).distributions()
    assert dists["gis"][0] == "vcm-gis" and dists["aerial"][0] == "vcm-aerial"
