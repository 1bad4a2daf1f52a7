"""DXF ground plans: closed polylines on a layer become buildings, in the drawing's units."""

from __future__ import annotations

import io

import ezdxf
import pytest

from vcm_building_creator.plans import read_dxf_footprints
from vcm_core.errors import InputError
from vcm_core.recipe import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe


def drawing(path, units=6):
    doc = ezdxf.new()
    doc.header["$INSUNITS"] = units
    msp = doc.modelspace()
    doc.layers.add("BUILDINGS")
    msp.add_lwpolyline([(0, 0), (10, 0), (10, 6), (0, 6)], close=True, dxfattribs={"layer": "BUILDINGS"})
    msp.add_lwpolyline([(20, 0), (40, 0), (40, 6), (26, 6), (26, 16), (20, 16)], close=True,
                       dxfattribs={"layer": "BUILDINGS"})
    msp.add_lwpolyline([(0, 30), (5, 30), (5, 35)], close=False, dxfattribs={"layer": "BUILDINGS"})  # open: skipped
    msp.add_lwpolyline([(50, 50), (60, 50), (60, 60)], close=True, dxfattribs={"layer": "TREES"})
    doc.saveas(path)
    return path


def test_footprints_from_a_layer(tmp_path):
    outlines, scale = read_dxf_footprints(drawing(tmp_path / "plan.dxf"), "BUILDINGS")
    assert scale == 1.0 and len(outlines) == 2 and [len(o) for o in outlines] == [4, 6]


def test_drawing_units_become_metres(tmp_path):
    outlines, scale = read_dxf_footprints(drawing(tmp_path / "mm.dxf", units=4), "BUILDINGS")
    assert scale == pytest.approx(0.001) and outlines[0][:, 0].max() == pytest.approx(0.01)


def test_errors_name_the_file_and_layers(tmp_path):
    with pytest.raises(InputError, match=r"plan\.dxf: no polylines on layer 'WALLS'; layers with polylines: "
                                         r"BUILDINGS, TREES"):
        read_dxf_footprints(drawing(tmp_path / "plan.dxf"), "WALLS")
    bad = tmp_path / "bad.dxf"
    bad.write_text("not a dxf")
    with pytest.raises(InputError, match=r"bad\.dxf: not a readable DXF"):
        read_dxf_footprints(bad)


def test_plan_in_a_recipe(tmp_path):
    drawing(tmp_path / "plan.dxf")
    recipe = tmp_path / "r.yaml"
    recipe.write_text("vcm: 1\nscene: {name: plan, location: {lat: 60.17, lon: 24.94}}\nsteps:\n"
                      "  - use: building_creator.roofs\n    with:\n      plans:\n"
                      "        - {path: plan.dxf, layer: BUILDINGS, height_m: 10, roof_shape: hipped, levels: 2}\n"
                      "outputs: []\n")
    registry = Registry()
    scene, report = run_recipe(load_recipe(recipe, registry), registry, stream=io.StringIO(), tty=False)
    assert [n.name for n in scene.nodes] == ["plan:0", "plan:1"]
    assert all(n.metadata["roof_shape"] == "hipped" for n in scene.nodes)
    assert report.entries[0][2]["plans.footprints"] == 2
