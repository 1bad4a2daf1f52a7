"""The main job and the shipped recipes: they run, validate, and give the same bytes twice."""

from __future__ import annotations

import json
import struct
import subprocess
import sys
from pathlib import Path

import pytest

from vcm_core.testing.data import shared_file
from vcm_core.testing.gltf import assert_valid_gltf

ROOT = Path(__file__).resolve().parents[1]


def vcm(*args):
    return subprocess.run([sys.executable, "-m", "vcm_core.cli", *args], capture_output=True, text=True,
                          timeout=600, check=False)


@pytest.fixture(scope="module")
def default_runs(tmp_path_factory):
    """The default recipe, run twice into two folders, on the Helsinki extract."""
    source = ROOT / "recipes" / "data" / "helsinki.osm.pbf"
    override = [] if source.exists() else ["--set", f"steps[0].with.source={shared_file('osm/Helsinki.osm.pbf')}"]
    outs = []
    for name in ("a", "b"):
        out = tmp_path_factory.mktemp(name)
        done = vcm("run", str(ROOT / "recipes" / "default.yaml"), "-o", str(out), *override)
        assert done.returncode == 0, done.stderr
        outs.append((out, done))
    return outs


@pytest.mark.shared
def test_default_recipe_glb_validates(default_runs):
    (out, done), _ = default_runs
    glb = out / "out" / "helsinki.glb"
    assert_valid_gltf(glb)
    data = glb.read_bytes()
    (jlen,) = struct.unpack_from("<I", data, 12)
    doc = json.loads(data[20:20 + jlen])
    extras = doc["scenes"][0]["extras"]
    assert extras["origin"]["lat"] == 60.1716 and extras["plugins"]["vcm-gis"] == "0.1.0"
    assert extras["plugins"]["vcm-building-creator"] == "0.1.0"
    assert doc["asset"]["copyright"].startswith("© OpenStreetMap contributors")
    buildings = [n for n in doc["nodes"] if n.get("extras", {}).get("source") == "osm"]
    assert len(buildings) > 300
    assert all({"height_m", "height_source", "min_height_m", "attributes"} <= set(n["extras"]) for n in buildings)
    shapes = {n["extras"].get("roof_shape") for n in buildings}
    assert {"gabled", "pyramidal"} <= shapes  # real roofs: from roof:shape tags, gabled elsewhere
    assert "run report" in done.stdout and "buildings" in done.stdout


@pytest.mark.shared
def test_default_recipe_is_deterministic(default_runs):
    (a, _), (b, _) = default_runs
    for name in ("helsinki.glb", "helsinki.png"):
        assert (a / "out" / name).read_bytes() == (b / "out" / name).read_bytes(), name


@pytest.mark.shared
def test_default_recipe_picture(default_runs):
    import numpy as np
    from PIL import Image

    (out, _), _ = default_runs
    img = np.asarray(Image.open(out / "out" / "helsinki.png").convert("RGB")).astype(int)
    assert img.shape == (1000, 1600, 3)
    # Walls, roofs, ground, shadows and sky: a picture, not a flat fill.
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 200


@pytest.mark.shared
def test_merged_layout_of_a_city_validates(tmp_path):
    pbf = shared_file("osm/Helsinki.osm.pbf")
    done = vcm("run", str(ROOT / "recipes" / "default.yaml"), "-o", str(tmp_path),
               "--set", f"steps[0].with.source={pbf}",
               "--set", "outputs[0].with.layout=merged", "--set", "outputs[1].with.width=320",
               "--set", "outputs[1].with.height=200")
    assert done.returncode == 0, done.stderr
    glb = tmp_path / "out" / "helsinki.glb"
    assert_valid_gltf(glb)
    data = glb.read_bytes()
    (jlen,) = struct.unpack_from("<I", data, 12)
    doc = json.loads(data[20:20 + jlen])
    table = doc["extensions"]["EXT_structural_metadata"]["propertyTables"][0]
    assert table["count"] > 300 and "height_m" in table["properties"]
    # Tiles, and the trees, which stay instanced nodes of their own, and the sky's dome.
    assert all(n["name"].startswith("tile_") or "EXT_mesh_gpu_instancing" in n.get("extensions", {})
               or n["name"] == "sky" for n in doc["nodes"] if "mesh" in n)


@pytest.mark.parametrize("recipe", ["default.yaml", "roof_gallery.yaml", "roof_gallery_s3db.yaml", "heads.yaml"])
def test_validate_command_on_the_shipped_recipes(recipe):
    if recipe == "default.yaml" and not (ROOT / "recipes" / "data" / "helsinki.osm.pbf").exists():
        pytest.skip("the default recipe's extract is fetched by scripts/setup.sh (vcm gis fetch-sample)")
    done = vcm("validate", str(ROOT / "recipes" / recipe))
    assert done.returncode == 0, done.stderr


def test_validate_command_on_the_zug_recipe():
    """Its inputs are third-party data, which validation now requires to exist."""
    zone = shared_file("shp/cea/zone.shp")
    overrides = [f"steps[0].with.source={zone}", f"steps[0].with.join.table={zone.with_name('typology.dbf')}",
                 f"steps[1].with.source={zone.with_name('surroundings.shp')}",
                 f"steps[2].with.source={zone.with_name('terrain.tif')}"]
    done = vcm("validate", str(ROOT / "recipes" / "zug.yaml"), *(f"--set={o}" for o in overrides))
    assert done.returncode == 0, done.stderr
