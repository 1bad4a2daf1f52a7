"""A tiled run end to end: every building once, the same buildings as a plain run,
placed right on the globe, valid content and tileset, resumable."""

from __future__ import annotations

import json
import os
import shutil
import subprocess

import numpy as np
import pytest
import trimesh
from pyproj import Transformer

from vcm_core.errors import VcmError
from vcm_core.recipe import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.testing.gltf import assert_valid_gltf, require_node_package
from vcm_tiles.plan import Plan
from vcm_tiles.region import run_region

from .conftest import property_names, tiles_of

pytestmark = pytest.mark.slow


def leaf_features(region) -> dict[str, dict]:
    """Every building of every leaf's own GeoJSON output, by id; duplicates fail."""
    found: dict[str, dict] = {}
    for path in sorted((region.out / "tiles").glob("*/buildings.geojson")):
        for f in json.loads(path.read_text())["features"]:
            assert f["id"] not in found, f"building {f['id']} in two tiles"
            found[f["id"]] = f
    return found


def test_every_building_is_in_exactly_one_leaf(region):
    leaves = [t for t, _ in tiles_of(region.tileset) if "children" not in t]
    names = [n for t in leaves for n in property_names(region.out / t["content"]["uri"])]
    assert len(names) == len(set(names)) == 2500
    assert region.report.buildings == 2500
    assert len(leaf_features(region)) == 2500


def test_the_tiles_hold_what_a_plain_run_builds(region, tmp_path):
    """No gap and no clipping at tile borders: each footprint whole, where a run without tiles puts it."""
    registry = Registry()
    recipe = load_recipe(region.recipe, registry, out_dir=tmp_path)
    run_recipe(recipe, registry, stream=open("/dev/null", "w"))  # noqa: SIM115
    plain = {f["id"]: f for f in json.loads((tmp_path / "buildings.geojson").read_text())["features"]}
    tiled = leaf_features(region)
    assert tiled.keys() == plain.keys()
    worst = 0.0
    for key, f in plain.items():
        a = np.array(f["geometry"]["coordinates"][0])
        b = np.array(tiled[key]["geometry"]["coordinates"][0])
        assert a.shape == b.shape
        worst = max(worst, float(np.abs(a - b).max()))
        assert f["properties"]["height_m"] == tiled[key]["properties"]["height_m"]
    assert worst < 1e-7  # degrees: about a centimetre


def test_content_is_placed_on_the_globe_where_its_buildings_are(region):
    """Each leaf's GLB, through the tileset's composed transforms and glTF's y-up to
    z-up turn, lands on its buildings' longitudes, latitudes and heights."""
    to_geodetic = Transformer.from_crs("EPSG:4978", "EPSG:4979", always_xy=True)
    features = leaf_features(region)
    checked = 0
    for tile, above in tiles_of(region.tileset):
        if "children" in tile:
            continue
        world = np.eye(4)
        for t in [*above, tile]:
            world = world @ np.array(t["transform"]).reshape(4, 4).T
        mesh = trimesh.load(region.out / tile["content"]["uri"], force="mesh")
        gltf = np.asarray(mesh.vertices)
        enu = np.column_stack([gltf[:, 0], -gltf[:, 2], gltf[:, 1], np.ones(len(gltf))])
        ecef = enu @ world.T
        lon, lat, h = to_geodetic.transform(ecef[:, 0], ecef[:, 1], ecef[:, 2])
        names = property_names(region.out / tile["content"]["uri"])
        rings = np.concatenate([np.array(features[n]["geometry"]["coordinates"][0]) for n in names])
        assert lon.min() == pytest.approx(rings[:, 0].min(), abs=2e-7)
        assert lon.max() == pytest.approx(rings[:, 0].max(), abs=2e-7)
        assert lat.min() == pytest.approx(rings[:, 1].min(), abs=2e-7)
        assert lat.max() == pytest.approx(rings[:, 1].max(), abs=2e-7)
        top = max(features[n]["properties"]["height_m"] for n in names)
        assert h.min() == pytest.approx(0.0, abs=0.1) and h.max() == pytest.approx(top, abs=0.1)
        region_rad = tile["boundingVolume"]["region"]
        assert np.radians(lon.min()) >= region_rad[0] and np.radians(lon.max()) <= region_rad[2]
        assert np.radians(lat.min()) >= region_rad[1] and np.radians(lat.max()) <= region_rad[3]
        assert h.min() >= region_rad[4] and h.max() <= region_rad[5]
        checked += 1
    assert checked >= 8


def test_every_tile_content_passes_the_khronos_validator(region):
    contents = sorted((region.out / "content").glob("*.glb"))
    assert len(contents) == region.report.tiles
    assert_valid_gltf(*contents)


def test_the_tileset_follows_3d_tiles_1_1(region):
    """The rules of the 3D Tiles 1.1 tileset schema and spec that this tileset exercises."""
    doc = region.tileset
    assert doc["asset"]["version"] == "1.1"
    assert doc["geometricError"] >= doc["root"]["geometricError"] > 0
    for tile, above in tiles_of(doc):
        assert set(tile) <= {"boundingVolume", "geometricError", "refine", "content", "children", "transform"}
        assert tile["refine"] in ("ADD", "REPLACE")
        assert len(tile["transform"]) == 16 and tile["transform"][15] == 1.0
        west, south, east, north, low, high = tile["boundingVolume"]["region"]
        assert -np.pi <= west < east <= np.pi and -np.pi / 2 <= south < north <= np.pi / 2 and low < high
        assert (region.out / tile["content"]["uri"]).exists()
        if above:
            parent = above[-1]
            assert tile["geometricError"] <= parent["geometricError"]
            p = parent["boundingVolume"]["region"]
            assert p[0] <= west and p[1] <= south and east <= p[2] and north <= p[3] and p[4] <= low and high <= p[5]
    leaves = [t for t, _ in tiles_of(doc) if "children" not in t]
    assert all(t["geometricError"] == 0.0 for t in leaves)


def test_parents_show_the_most_prominent_buildings_coarsened(region):
    """A parent holds at most a quarter of max_buildings of its descendants' buildings,
    and its geometric error is at least the size of the largest one it leaves out."""
    summaries = {p.stem: json.loads(p.read_text()) for p in (region.out / "content").glob("*.json")}
    parents = [s for s in summaries.values() if not s["leaf"]]
    assert parents
    for s in parents:
        assert 0 < s["buildings"] <= 250 // 4
        assert s["geometric_error_m"] >= s["left_out_m"] >= 0.0
    root = region.tileset["root"]
    assert root["geometricError"] > 0  # 2,500 buildings do not fit 250: some are left out at the top


def test_3d_tiles_tools_read_the_tileset_without_complaint(region, tmp_path):
    modules = require_node_package("3d-tiles-tools", "3d-tiles-tools")
    tool = modules / ".bin" / "3d-tiles-tools"
    done = subprocess.run([str(tool), "convert", "-i", str(region.out / "tileset.json"), "-o",
                           str(tmp_path / "region.3tz"), "-f"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr + done.stdout
    assert "WARN" not in done.stdout + done.stderr and "ERROR" not in done.stdout + done.stderr
    assert (tmp_path / "region.3tz").stat().st_size > region.report.content_bytes // 2
    done = subprocess.run([str(tool), "upgrade", "-i", str(region.out / "tileset.json"), "-o",
                           str(tmp_path / "up" / "tileset.json"), "--targetVersion", "1.1", "-f"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr + done.stdout
    # Nothing to upgrade: the tools find it 3D Tiles 1.1 already.
    assert json.loads((tmp_path / "up" / "tileset.json").read_text()) == region.tileset


def test_an_interrupted_run_builds_only_the_missing_tiles(region, tmp_path):
    copy = tmp_path / "out"
    shutil.copytree(region.out, copy)
    (copy / "tileset.json").unlink()
    summaries = sorted((copy / "content").glob("*.json"))
    leaf = next(p for p in summaries if json.loads(p.read_text())["leaf"])
    root = copy / "content" / "0_0_0.json"
    leaf.unlink()
    root.unlink()
    report = run_region(region.recipe, copy, workers=1)
    assert report.built == 2 and report.reused == report.tiles - 2
    assert json.loads((copy / "tileset.json").read_text()) == region.tileset
    glb = leaf.with_suffix(".glb").name
    assert (copy / "content" / glb).read_bytes() == (region.out / "content" / glb).read_bytes()


def test_the_output_of_another_recipe_is_not_mixed_in(region, tmp_path):
    copy = tmp_path / "out"
    shutil.copytree(region.out, copy)
    with pytest.raises(VcmError, match="holds the tiles of another recipe"):
        run_region(region.recipe, copy, overrides=["tiling.max_buildings=400"], workers=1)
    report = run_region(region.recipe, copy, overrides=["tiling.max_buildings=400"], workers=1, restart=True)
    assert report.reused == 0 and report.buildings == 2500


def test_an_out_that_is_a_file_is_a_clear_error_before_any_work(region, tmp_path):
    (tmp_path / "out").write_text("not a folder")
    with pytest.raises(VcmError, match="out is a file, not a folder; the tiles go in a folder"):
        run_region(region.recipe, tmp_path / "out", workers=1)
    with pytest.raises(VcmError, match="out is a file, so the folder .*inside cannot be made"):
        run_region(region.recipe, tmp_path / "out" / "inside", workers=1)
    assert (tmp_path / "out").read_text() == "not a folder"


def test_an_unreadable_plan_is_named_and_restart_builds_afresh(region, tmp_path):
    from vcm_tiles import build
    from vcm_tiles.plan import PLAN_FILE

    copy = tmp_path / "out"
    shutil.copytree(region.out, copy)
    (copy / build.PLAN / PLAN_FILE).write_text('{"tiles": [')  # cut short
    with pytest.raises(VcmError, match="not a tile plan this vcm can read; .* or --restart"):
        run_region(region.recipe, copy, workers=1)
    report = run_region(region.recipe, copy, workers=1, restart=True)
    assert report.reused == 0 and report.built == region.report.tiles


def test_tiles_are_byte_identical_across_runs(region, tmp_path):
    report = run_region(region.recipe, tmp_path / "again", workers=1)
    assert report.built == region.report.tiles
    for path in sorted((region.out / "content").glob("*.glb")):
        assert (tmp_path / "again" / "content" / path.name).read_bytes() == path.read_bytes(), path.name
    assert (tmp_path / "again" / "tileset.json").read_text() == (region.out / "tileset.json").read_text()


def test_the_region_recipe_tiles_the_embedded_helsinki_extract(tmp_path):
    """recipes/region.yaml: the sample extract's buildings, roofs included, once each."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[3]
    recipe = root / "recipes" / "region.yaml"
    if not (root / "recipes" / "data" / "helsinki.osm.pbf").exists():
        pytest.skip("the sample extract is not fetched (vcm gis fetch-sample)")
    report = run_region(recipe, tmp_path / "out", workers=2)
    registry = Registry()
    scene, _ = run_recipe(load_recipe(recipe, registry, out_dir=tmp_path / "plain"), registry,
                          stream=open("/dev/null", "w"))  # noqa: SIM115
    plain = sorted(n.name for n in scene.nodes if n.kind == "building")
    tileset = json.loads((tmp_path / "out" / "tileset.json").read_text())
    tiled = sorted(n for t, _ in tiles_of(tileset) if "children" not in t
                   for n in property_names(tmp_path / "out" / t["content"]["uri"]))
    assert tiled == plain and report.buildings == len(plain) > 400
    assert report.leaves > 4 and report.counts["building_creator.roofs: roof.gabled"] > 300
    assert not report.notes  # a small OSM file: read whole by every tile, as it should be


def test_a_large_osm_file_is_cut_by_osmium_extract(tmp_path, monkeypatch):
    """The same buildings as a plain run, each leaf reading an extract of its part."""
    from pathlib import Path

    from vcm_tiles import kernel

    if shutil.which("osmium") is None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("osmium-tool is not installed under CI")
        pytest.skip("osmium-tool is not installed (apt install osmium-tool)")
    root = Path(__file__).resolve().parents[3]
    source = root / "recipes" / "data" / "helsinki.osm.pbf"
    if not source.exists():
        pytest.skip("the sample extract is not fetched (vcm gis fetch-sample)")
    monkeypatch.setattr(kernel, "OSM_WHOLE_FILE_BYTES", 0)  # as if it were large
    monkeypatch.setattr(kernel, "OSM_BUILDINGS_PER_EXTRACT", 150)
    recipe = tmp_path / "r.yaml"
    recipe.write_text(f"vcm: 1\nscene: {{name: h}}\ntiling: {{max_buildings: 60}}\nsteps:\n"
                      f"  - use: gis.buildings\n    with: {{source: {source}}}\n")
    report = run_region(recipe, tmp_path / "out", workers=1)
    plan = Plan.load(tmp_path / "out" / "plan")
    assert len(plan.extract_of[0]) == report.leaves and not report.notes
    extracts = sorted((tmp_path / "out" / "plan").glob("*.osm.pbf"))
    assert 1 < len(extracts) < report.leaves
    assert all(e.stat().st_size < source.stat().st_size for e in extracts)
    registry = Registry()
    scene, _ = run_recipe(load_recipe(recipe, registry), registry, stream=open("/dev/null", "w"))  # noqa: SIM115
    tileset = json.loads((tmp_path / "out" / "tileset.json").read_text())
    tiled = sorted(n for t, _ in tiles_of(tileset) if "children" not in t
                   for n in property_names(tmp_path / "out" / t["content"]["uri"]))
    assert tiled == sorted(n.name for n in scene.nodes if n.kind == "building")


def test_without_osmium_every_tile_reads_the_whole_osm_file(tmp_path, monkeypatch):
    from pathlib import Path

    from vcm_tiles import kernel
    from vcm_tiles import plan as plan_module

    root = Path(__file__).resolve().parents[3]
    if not (root / "recipes" / "data" / "helsinki.osm.pbf").exists():
        pytest.skip("the sample extract is not fetched (vcm gis fetch-sample)")
    monkeypatch.setattr(kernel, "OSM_WHOLE_FILE_BYTES", 0)
    monkeypatch.setattr(plan_module.shutil, "which", lambda name: None)
    report = run_region(root / "recipes" / "region.yaml", tmp_path / "out", workers=1,
                        overrides=["tiling.max_buildings=200"])
    assert report.buildings > 400
    assert any("osmium-tool is not installed" in note for note in report.notes)
    assert not list((tmp_path / "out" / "plan").glob("*.osm.pbf"))


@pytest.mark.shared
def test_a_geopackage_is_tiled_through_its_r_tree(tmp_path):
    from vcm_core.testing.data import shared_file

    source = shared_file("shp/bubenec.gpkg")
    recipe = tmp_path / "gpkg.yaml"
    recipe.write_text(f"vcm: 1\nscene: {{name: bubenec}}\ntiling: {{max_buildings: 40}}\nsteps:\n"
                      f"  - use: gis.buildings\n    with: {{source: {source}}}\n")
    report = run_region(recipe, tmp_path / "out", workers=1)
    registry = Registry()
    scene, _ = run_recipe(load_recipe(recipe, registry), registry, stream=open("/dev/null", "w"))  # noqa: SIM115
    plain = sorted(n.name for n in scene.nodes if n.kind == "building")
    tileset = json.loads((tmp_path / "out" / "tileset.json").read_text())
    tiled = sorted(n for t, _ in tiles_of(tileset) if "children" not in t
                   for n in property_names(tmp_path / "out" / t["content"]["uri"]))
    assert tiled == plain and report.leaves > 3
    reads = [len(np.load(w)["read_0"]) for w in (tmp_path / "out" / "plan").glob("*.npz")]
    assert max(reads) < len(plain) / 2  # each tile read its own rows and a margin's, not the table
