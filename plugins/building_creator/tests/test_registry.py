"""The roof registry: one entry a shape, and a shape added from outside the plugin builds,
falls back and reports like the built-in ones."""

from __future__ import annotations

import io
import textwrap

import numpy as np
import pytest

from vcm_building_creator import roofs, shapes, tags
from vcm_building_creator.roofs import RoofShape, register, unregister
from vcm_building_creator.shapes import RoofSite, ShapeError
from vcm_building_creator.solid import build
from vcm_core.errors import PluginError
from vcm_core.plugin import hookimpl
from vcm_core.recipe import RecipeError, load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.testing.meshes import is_closed


def tent(site):
    """A steep pyramid, on four-cornered footprints only (a shape as a third party writes it)."""
    if len(site.outline) != 4:
        raise ShapeError("tents need four corners")
    return shapes.pyramidal(RoofSite(site.outline, site.eave, site.height * 1.5, site.holes))


@pytest.fixture
def tent_shape():
    shape = register(RoofShape("tent", tent, fallback="hipped", osm=("tent",)))
    yield shape
    unregister("tent")


RECT = [[0, 0], [10, 0], [10, 6], [0, 6]]
ELL = [[0, 0], [20, 0], [20, 6], [6, 6], [6, 16], [0, 16]]


def test_every_built_in_shape_has_one_entry_with_a_chain_to_flat():
    assert list(roofs.SHAPES)[:1] == ["flat"]
    assert sum(s.paper for s in roofs.SHAPES.values()) == 8
    for name in roofs.SHAPES:
        seen = [name]
        while seen[-1] != roofs.LAST_RESORT:
            seen.append(roofs.SHAPES[seen[-1]].fallback)
            assert len(seen) < 10, f"{name}: the fallback chain loops: {seen}"


@pytest.mark.parametrize("name", sorted(roofs.SHAPES))
def test_the_holes_flag_says_what_happens_over_a_courtyard(name):
    outline = [[0, 0], [30, 0], [30, 24], [0, 24]]
    hole = [[8, 6], [8, 18], [22, 18], [22, 6]]
    built = build(outline, 0.0, 9.0, name, 3.5, holes=[hole])
    if roofs.SHAPES[name].holes:
        assert built.shape == name
    else:
        assert built.shape != name and "not built over courtyards" in built.reason
    assert is_closed(built.primitives)


def test_a_shape_from_outside_the_plugin_builds_and_falls_back(tent_shape):
    on_rect = build(RECT, 0.0, 6.0, "tent", 3.0)
    assert on_rect.shape == "tent" and on_rect.reason is None and on_rect.ridge_z == pytest.approx(10.5)
    assert is_closed(on_rect.primitives)
    on_ell = build(ELL, 0.0, 6.0, "tent", 3.0)
    assert on_ell.shape == "hipped" and on_ell.reason == "tent: tents need four corners"
    assert is_closed(on_ell.primitives)
    assert tags.roof_from_attributes({"roof:shape": "tent"}, "flat") == ("tent", None)


def roofs_recipe(tmp_path, with_lines: str):
    """A recipe of one building_creator.roofs step whose ``with:`` holds ``with_lines``."""
    recipe = tmp_path / "r.yaml"
    recipe.write_text("vcm: 1\nscene: {name: t, location: {lat: 47.17, lon: 8.51}}\nsteps:\n"
                      "  - use: building_creator.roofs\n    with:\n"
                      + textwrap.indent(textwrap.dedent(with_lines), " " * 6) + "outputs: []\n")
    return recipe


def test_a_shape_from_outside_reports_like_the_built_in_ones_in_a_run(tmp_path, tent_shape):
    recipe = roofs_recipe(tmp_path, f"""\
        footprints:
          - {{name: a, points: {RECT}, height_m: 9, roof_shape: tent}}
          - {{name: b, points: {(np.array(ELL) + 40).tolist()}, height_m: 9, roof_shape: tent}}
        """)
    registry = Registry()
    scene, report = run_recipe(load_recipe(recipe, registry), registry, stream=io.StringIO(), tty=False)
    counts = report.entries[0][2]
    assert counts["roof.tent"] == 1 and counts["roof.fallback.tent->hipped"] == 1
    b = next(n for n in scene.nodes if n.name == "b")
    assert b.metadata["roof_fallback"] == "tent: tents need four corners"


def test_an_unknown_shape_is_a_recipe_problem_with_close_matches(tmp_path, tent_shape):
    recipe = roofs_recipe(tmp_path, f"""\
        default_shape: gabeld
        footprints:
          - {{name: a, points: {RECT}, height_m: 9, roof_shape: tnet}}
        """)
    with pytest.raises(RecipeError) as exc:
        load_recipe(recipe, Registry())
    text = str(exc.value)
    assert "r.yaml:6:" in text and "==> At key: steps[0].with.default_shape" in text
    assert "unknown roof shape 'gabeld'; did you mean: gabled, " in text
    assert "==> At key: steps[0].with.footprints[0].roof_shape" in text and "did you mean: tent?" in text


def test_the_registry_refuses_a_taken_name_an_unknown_fallback_and_a_taken_tag(tent_shape):
    with pytest.raises(ValueError, match="'tent' is registered already"):
        register(RoofShape("tent", tent))
    with pytest.raises(ValueError, match="its fallback 'hiped' is not a registered shape"):
        register(RoofShape("tipi", tent, fallback="hiped"))
    with pytest.raises(ValueError, match="roof:shape=tent is built as 'tent' already"):
        register(RoofShape("tipi", tent, osm=("tent",)))
    with pytest.raises(ValueError, match="'hipped' is the fallback of"):
        unregister("hipped")
    assert "tipi" not in roofs.SHAPES


class TentPlugin:
    """A third party's plugin giving the tent through the Building Creator's hook."""

    @hookimpl(optionalhook=True)
    def vcm_roof_shapes(self):
        return [RoofShape("tent", tent, fallback="hipped", osm=("tent",))]


class ClashingPlugin:
    """A plugin whose second shape takes the name of a built-in one."""

    @hookimpl(optionalhook=True)
    def vcm_roof_shapes(self):
        return [RoofShape("tipi", tent), RoofShape("gabled", tent)]


def test_hook_vcm_roof_shapes_registers_a_plugins_shapes_for_as_long_as_it_is_loaded(tmp_path, vcm_registry):
    recipe = roofs_recipe(tmp_path, f"""\
        footprints:
          - {{name: a, points: {RECT}, height_m: 9, roof_shape: tent}}
        """)
    try:
        registry = vcm_registry("core", "gis", "building_creator", extra=[("tent", TentPlugin())])
        assert roofs.FROM_PLUGINS == {"tent": "tent"}
        scene, report = run_recipe(load_recipe(recipe, registry), registry, stream=io.StringIO(), tty=False)
        assert report.entries[0][2]["roof.tent"] == 1
        # a registry without the plugin has no tent
        without = vcm_registry("core", "gis", "building_creator")
        assert "tent" not in roofs.SHAPES and roofs.FROM_PLUGINS == {}
        with pytest.raises(RecipeError, match="unknown roof shape 'tent'"):
            load_recipe(recipe, without)
    finally:
        vcm_registry("core", "gis", "building_creator")  # leaves the registry as built in


def test_a_plugin_whose_shape_is_refused_is_left_out_whole(vcm_registry):
    try:
        registry = vcm_registry("core", "gis", "building_creator", extra=[("clash", ClashingPlugin())],
                                strict=False)
        assert "tipi" not in roofs.SHAPES and roofs.SHAPES["gabled"].build is shapes.gabled
        broken = registry.broken["clash"]
        assert broken.stage == "vcm_roof_shapes" and "'gabled' is registered already" in broken.error
        with pytest.raises(PluginError, match="failed in vcm_roof_shapes"):
            vcm_registry("core", "gis", "building_creator", extra=[("clash", ClashingPlugin())])
    finally:
        vcm_registry("core", "gis", "building_creator")
