"""The ``building_creator.roofs`` step on drawn footprints and on OSM buildings."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from vcm_core.recipe import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.testing import GeneratorContract
from vcm_core.testing.data import shared_file
from vcm_core.testing.gltf import assert_valid_gltf
from vcm_core.testing.meshes import is_closed

ROOT = Path(__file__).resolve().parents[3]


class TestRoofs(GeneratorContract):
    component = "building_creator.roofs"

    def valid_params(self, tmp_path):
        return {"origin": [60.17, 24.94], "footprints": [
            {"name": "a", "points": [[0, 0], [10, 0], [10, 6], [0, 6]], "height_m": 9, "roof_shape": "hipped"},
            {"name": "b", "points": [[20, 0], [40, 0], [40, 6], [26, 6], [26, 16], [20, 16]], "height_m": 12,
             "roof_shape": "gabled", "levels": 3}]}


def run(path, *overrides, out=None):
    registry = Registry()
    recipe = load_recipe(path, registry, list(overrides), out_dir=out)
    return run_recipe(recipe, registry, stream=io.StringIO(), tty=False)


def counts(report):
    out = {}
    for _, _, c, _ in report.entries:
        out.update(c)
    return out


def test_roof_gallery_recipe(tmp_path):
    scene, report = run(ROOT / "recipes" / "roof_gallery.yaml", out=tmp_path)
    assert len(scene.nodes) == 16
    assert {n.metadata["roof_shape"] for n in scene.nodes} == {
        "flat", "gabled", "cross_gabled", "hipped", "cross_hipped", "pyramidal", "mansard", "shed"}
    assert_valid_gltf(tmp_path / "out" / "roof_gallery.glb")


def test_s3db_roof_gallery_recipe(tmp_path):
    scene, report = run(ROOT / "recipes" / "roof_gallery_s3db.yaml", out=tmp_path)
    built = {n.name: n.metadata["roof_shape"] for n in scene.nodes}
    assert all(built[name] == name.rsplit("_", 1)[0] for name in built)  # each its own form, no fallback
    assert {"round_L", "gambrel_T", "round_U"} <= set(built)
    assert all(is_closed(n.primitives) for n in scene.nodes)
    assert_valid_gltf(tmp_path / "out" / "roof_gallery_s3db.glb")


def test_osm_roof_tags_decide_the_shape(tmp_path):
    pbf = shared_file("osm/Helsinki.osm.pbf")
    scene, report = run(ROOT / "recipes" / "default.yaml", f"steps[0].with.source={pbf}",
                        "outputs[1].with.width=320", "outputs[1].with.height=200", out=tmp_path)
    scene.nodes[:] = [n for n in scene.nodes if n.kind == "building"]  # the recipe plants trees too
    c = counts(report)
    by_tag = {}
    for n in scene.nodes:
        tag = n.metadata["attributes"].get("roof:shape")
        if tag and "roof_shape" in n.metadata:
            by_tag.setdefault(tag, set()).add(n.metadata["roof_shape_asked"])
    from vcm_building_creator.roofs import osm_shape

    assert {"gabled", "pyramidal", "dome"} <= set(by_tag)
    for tag, asked in by_tag.items():  # each tag asked for the shape it maps to (unknown: the default)
        assert asked == {osm_shape(tag)[0] if osm_shape(tag) else "gabled"}, tag
    assert c["roof.courtyards"] > 20 and c["roof.gabled"] > 100 and c["roof.unknown_shape"] >= 1
    for value in ("dome", "round"):  # built as their own forms now
        tagged = [n for n in scene.nodes if n.metadata["attributes"].get("roof:shape") == value]
        assert tagged and all(n.metadata["roof_shape_asked"] == value for n in tagged)
    assert_valid_gltf(tmp_path / "out" / "helsinki.glb")
    # Roof heights are kept below the building's top: every node still tops out at its height.
    for n in scene.nodes:
        top = max(float(p.vertices[:, 2].max()) for p in n.primitives)
        assert top == np.float32(n.metadata["height_m"]) or abs(top - n.metadata["height_m"]) < 0.01
    # Every building closes as stored (float32), its corners joined only where they are
    # the same bits: real footprints have collinear corners and near-simultaneous
    # skeleton events, which once left 16 of these roofs open.
    open_ones = [n.name for n in scene.nodes if n.kind == "building" and not is_closed(n.primitives)]
    assert not open_ones


def test_drawn_footprints_take_roof_direction_and_orientation():
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_core.scene import Scene

    step_cls = Registry().components["building_creator.roofs"].cls
    rect = [[0, 0], [10, 0], [10, 6], [0, 6]]
    step = step_cls(origin=[60.17, 24.94], footprints=[
        {"name": "across", "points": rect, "height_m": 9, "roof_shape": "gabled", "roof_orientation": "across"},
        {"name": "shed_east", "points": rect, "height_m": 9, "roof_shape": "shed", "roof_direction_deg": 90}])
    scene = Scene()
    ctx = StepContext(label="t", base_dir=Path("."), tty=False)
    run_step(step, scene, ctx)
    across, shed = scene.nodes
    assert across.metadata["attributes"]["roof:orientation"] == "across"
    roof = next(p for p in across.primitives if p.material == 2).vertices
    ridge = roof[np.abs(roof[:, 2] - roof[:, 2].max()) < 1e-6]
    assert np.ptp(ridge[:, 1]) > 5.9 and np.ptp(ridge[:, 0]) < 1e-6  # the ridge runs north-south
    roof = next(p for p in shed.primitives if p.material == 2).vertices
    assert roof[np.argmin(roof[:, 2]), 0] == pytest.approx(10.0)  # lowest on the east side
    assert ctx.counts["roof.direction"] == 1 and ctx.counts["roof.orientation_across"] == 1


def test_gis_leaves_the_extrusion_to_the_roofs_step(tmp_path, monkeypatch):
    # The roofs step builds every building anew, so gis.buildings need not extrude them;
    # the result is the very same file as when it does.
    from vcm_building_creator.component import Roofs

    pbf = shared_file("osm/Helsinki.osm.pbf")
    files = []
    for claim in (Roofs.rebuilds, frozenset()):
        monkeypatch.setattr(Roofs, "rebuilds", claim)
        out = tmp_path / str(len(files))
        _, report = run(ROOT / "recipes" / "default.yaml", f"steps[0].with.source={pbf}",
                        "outputs[1].with.width=96", "outputs[1].with.height=64", out=out)
        files.append((out / "out" / "helsinki.glb").read_bytes())
        assert ("extrusion.left_to_a_later_step" in counts(report)) == bool(claim)
    assert files[0] == files[1]
