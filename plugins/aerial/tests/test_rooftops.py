"""aerial.rooftops as a recipe step: contract, outputs, CRS handling, the sun, GIS, errors."""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely

from vcm_aerial import synthetic
from vcm_aerial.viewing import Geometry
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.recipe.load import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.testing import CommandContract, ExporterContract, GeneratorContract, recipe_error
from vcm_core.testing.data import shared_file
from vcm_core.testing.gltf import assert_valid_gltf

from .conftest import NADIR, OFF_NADIR, UTM, render_to, sun_tags

ROOT = Path(__file__).resolve().parents[3]


def small_image(tmp_path: Path) -> Path:
    """A rendered image of four buildings with the sun in its metadata (made once per folder)."""
    path = tmp_path / "small.tif"
    if not path.exists():
        render_to(path, synthetic.random_city(160.0, 4, seed=11), NADIR, tags=sun_tags(NADIR))
    return path


class TestRooftopsContract(GeneratorContract):
    component = "aerial.rooftops"

    def valid_params(self, tmp_path):
        return {"image": str(small_image(tmp_path)), "drape": False}


def run(tmp_path: Path, steps: str, outputs: str = "", files: dict | None = None):
    for name, text in (files or {}).items():
        (tmp_path / name).write_text(text)
    recipe = tmp_path / "r.yaml"
    recipe.write_text("vcm: 1\nscene: {name: t}\nsteps:\n" + steps + "outputs:\n"
                      + (outputs or "  - {format: glb, path: o.glb}\n"))
    registry = Registry()
    scene, report = run_recipe(load_recipe(recipe, registry, []), registry, stream=io.StringIO(), tty=False)
    return scene, report


@pytest.fixture(scope="module")
def city():
    return synthetic.random_city(300.0, 16, seed=7)


def test_geojson_and_glb_out(tmp_path, city):
    render_to(tmp_path / "city.tif", city, OFF_NADIR, tags=sun_tags(OFF_NADIR))
    scene, _ = run(tmp_path, "  - use: aerial.rooftops\n    with: {image: city.tif}\n",
                   "  - {format: geojson, path: roofs.geojson}\n  - {format: glb, path: roofs.glb}\n"
                   "  - {format: aerial_debug, path: debug.png}\n")
    assert_valid_gltf(tmp_path / "roofs.glb")
    collection = json.loads((tmp_path / "roofs.geojson").read_text())
    features = collection["features"]
    assert len(features) == len([n for n in scene.nodes if n.kind == "building"]) >= 12
    for f in features:
        props = f["properties"]
        assert props["height_source"] in ("shadow", "default") and 0 < props["confidence"] <= 1
        assert props["height_m"] > 0
        ring = np.asarray(f["geometry"]["coordinates"][0])
        assert (ring[0] == ring[-1]).all()
        assert shapely.Polygon(ring).exterior.is_ccw  # RFC 7946: exteriors counter-clockwise
        assert 24.9 < ring[:, 0].min() < 25.0 and 60.1 < ring[:, 1].min() < 60.2  # central Helsinki
    # Most heights come from shadows (test_detection checks them against the answers).
    assert sum(f["properties"]["height_source"] == "shadow" for f in features) >= 2 / 3 * len(features)
    assert (tmp_path / "debug.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    extras = scene.extras["aerial"]
    assert extras["sun"]["from"] == "image metadata" and extras["view"]["off_nadir_deg"] == 15.0


def test_the_same_city_in_another_crs_lands_in_the_same_place(tmp_path, city):
    """The city's image in UTM, and the same image warped to Web Mercator: one set of footprints."""
    import rasterio
    from rasterio.warp import Resampling, calculate_default_transform, reproject

    render_to(tmp_path / "utm.tif", city, NADIR, tags=sun_tags(NADIR))
    with rasterio.open(tmp_path / "utm.tif") as src:
        transform, width, height = calculate_default_transform(src.crs, "EPSG:3857", src.width, src.height,
                                                               *src.bounds)
        profile = dict(src.profile, crs="EPSG:3857", transform=transform, width=width, height=height)
        with rasterio.open(tmp_path / "merc.tif", "w", **profile) as dst:
            reproject(rasterio.band(src, 1), rasterio.band(dst, 1), resampling=Resampling.bilinear)
            dst.update_tags(**src.tags())
    found = {}
    for name in ("utm", "merc"):
        run(tmp_path, f"  - use: aerial.rooftops\n    with: {{image: {name}.tif}}\n",
            f"  - {{format: geojson, path: {name}.geojson}}\n")
        found[name] = [shapely.Polygon(f["geometry"]["coordinates"][0])
                       for f in json.loads((tmp_path / f"{name}.geojson").read_text())["features"]]
    frame = GeoFrame(GeoPoint(60.17, 24.94))
    local = {k: [shapely.Polygon(np.column_stack(frame.lonlat_to_local(*np.asarray(p.exterior.coords).T)))
                 for p in v] for k, v in found.items()}
    from vcm_aerial.scoring import score

    agree = score(local["merc"], local["utm"], iou_at=0.7)
    assert agree.recall >= 0.8 and agree.median_iou >= 0.85, agree
    offsets = [local["merc"][a].centroid.distance(local["utm"][b].centroid) for a, b, _ in agree.pairs]
    assert np.median(offsets) < 0.5


def test_the_sun_from_the_acquisition_time(tmp_path, city):
    from datetime import datetime

    from vcm_environment.solar import solar_position

    moment = datetime.fromisoformat("2026-06-21T09:00:00+00:00")
    sun = solar_position(moment.timestamp(), 60.166, 24.95)
    geometry = Geometry(float(sun.azimuth_deg[0]), float(sun.elevation_deg[0]))
    render_to(tmp_path / "city.tif", city, geometry, tags={"TIFFTAG_DATETIME": "2026:06:21 09:00:00"})
    scene, report = run(tmp_path, "  - use: aerial.rooftops\n    with: {image: city.tif}\n")
    extras = scene.extras["aerial"]
    assert extras["sun"]["from"].startswith("acquired")
    assert extras["sun"]["azimuth_deg"] == pytest.approx(geometry.sun_azimuth_deg, abs=0.05)
    assert extras["sun"]["elevation_deg"] == pytest.approx(geometry.sun_elevation_deg, abs=0.05)
    heights = [n.metadata["height_source"] for n in scene.nodes if n.kind == "building"]
    assert heights.count("shadow") >= 0.8 * len(heights)
    # The recipe's time wins over the tag's.
    scene, _ = run(tmp_path, "  - use: aerial.rooftops\n"
                   "    with: {image: city.tif, acquired: '2026-06-21T12:00:00+03:00'}\n")
    assert scene.extras["aerial"]["sun"]["from"] == "acquired 2026-06-21T12:00:00+03:00"


def test_a_gis_step_gives_heights_where_shadows_cannot_and_is_replaced(tmp_path):
    tower = synthetic.Building([(60.0, 40.0, 75.0, 55.0)], 24.0, 0.8)
    hall = synthetic.Building([(50.0, 62.0, 85.0, 100.0)], 10.0, 0.7)
    city = synthetic.City([tower, hall], 160.0)
    render_to(tmp_path / "tower.tif", city, Geometry(180.0, 40.0), tags=sun_tags(Geometry(180.0, 40.0)))
    from .conftest import ORIGIN

    features = [{"type": "Feature", "properties": {"height": b.height_m, "name": name},
                 "geometry": {"type": "Polygon", "coordinates": [[[x + ORIGIN[0], y + ORIGIN[1]]
                                                                  for x, y in b.footprint().exterior.coords]]}}
                for b, name in ((tower, "tower"), (hall, "hall"))]
    geojson = json.dumps({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": UTM}},
                          "features": features})
    scene, report = run(tmp_path, "  - use: gis.buildings\n    with: {source: plan.geojson, "
                        "id_field: name, height_field: height}\n"
                        "  - use: aerial.rooftops\n    with: {image: tower.tif}\n",
                        files={"plan.geojson": geojson})
    buildings = [n for n in scene.nodes if n.kind == "building"]
    assert all(n.metadata["source"] == "aerial" for n in buildings), "the GIS buildings the roofs overlap are replaced"
    sources = {n.metadata["height_source"] for n in buildings}
    assert "gis:tower" in sources, sources
    tower_node = [n for n in buildings if n.metadata["height_source"] == "gis:tower"][0]
    assert tower_node.metadata["height_m"] == pytest.approx(24.0)
    assert "another building" in tower_node.metadata["shadow_note"]


def test_runs_are_byte_identical(tmp_path, city):
    render_to(tmp_path / "city.tif", city, NADIR, tags=sun_tags(NADIR))
    outputs = []
    for _ in range(2):
        run(tmp_path, "  - use: aerial.rooftops\n    with: {image: city.tif}\n",
            "  - {format: glb, path: o.glb}\n  - {format: geojson, path: o.geojson}\n"
            "  - {format: aerial_debug, path: d.png}\n")
        outputs.append([(tmp_path / name).read_bytes() for name in ("o.glb", "o.geojson", "d.png")])
    assert outputs[0] == outputs[1]


class TestBadInput:
    def test_an_image_without_a_crs(self, tmp_path):
        import rasterio

        with rasterio.open(tmp_path / "bare.tif", "w", driver="GTiff", width=64, height=64, count=1,
                           dtype="uint8") as out:
            out.write(np.zeros((1, 64, 64), dtype=np.uint8))
        message = recipe_error(tmp_path, "- use: aerial.rooftops\n  with: {image: bare.tif}")
        assert "bare.tif: the image has no coordinate reference system" in message
        assert "==> At key: steps[0].with.image" in message or "image" in message

    def test_an_image_too_small_to_hold_a_roof(self, tmp_path):
        synthetic.write_geotiff(tmp_path / "sliver.tif", np.full((8, 300), 0.5, dtype=np.float32), 0.5)
        message = recipe_error(tmp_path, "- use: aerial.rooftops\n  with: {image: sliver.tif}")
        assert "sliver.tif: the image is 300 x 8 pixels; rooftops are looked for in images of at least 16" in message

    def test_a_file_that_is_not_an_image(self, tmp_path):
        message = recipe_error(tmp_path, "- use: aerial.rooftops\n  with: {image: x.tif}", {"x.tif": "text"})
        assert "x.tif: not an image GDAL can read" in message

    def test_a_time_without_its_offset(self, tmp_path, small_city):
        render_to(tmp_path / "c.tif", small_city, NADIR)
        message = recipe_error(tmp_path, "- use: aerial.rooftops\n  with: {image: c.tif, acquired: '2026-06-21 09:00'}")
        assert "has no UTC offset" in message

    def test_a_sun_without_its_azimuth(self, tmp_path, small_city):
        render_to(tmp_path / "c.tif", small_city, NADIR)
        message = recipe_error(tmp_path, "- use: aerial.rooftops\n  with: {image: c.tif, sun: {elevation_deg: 40}}")
        assert "azimuth_deg" in message

    def test_an_unknown_sun_in_an_image_without_shadows(self, tmp_path):
        from vcm_core.errors import VcmError

        flat = np.clip(np.full((200, 200), 0.5) + np.random.default_rng(1).normal(0, 0.02, (200, 200)), 0, 1)
        synthetic.write_geotiff(tmp_path / "flat.tif", flat.astype(np.float32), 0.5)
        with pytest.raises(VcmError, match=r"flat.tif: the sun is unknown .* give sun"):
            run(tmp_path, "  - use: aerial.rooftops\n    with: {image: flat.tif}\n")
        assert not (tmp_path / "o.glb").exists()

    def test_a_sun_below_the_horizon(self, tmp_path, small_city):
        from vcm_core.errors import VcmError

        render_to(tmp_path / "c.tif", small_city, NADIR)
        with pytest.raises(VcmError, match="below the horizon"):
            run(tmp_path, "  - use: aerial.rooftops\n    with: {image: c.tif, acquired: '2026-12-21T23:00:00Z'}\n")


def test_the_atlanta_recipe(tmp_path):
    """The SpaceNet chip: found roofs over the labelled area, the sun's direction estimated."""
    chip = shared_file("aerial/sample_geotiff.tif")
    text = (ROOT / "recipes" / "aerial.yaml").read_text().replace("../../shared/data/aerial/sample_geotiff.tif",
                                                                  str(chip))
    (tmp_path / "aerial.yaml").write_text(text)
    registry = Registry()
    scene, report = run_recipe(load_recipe(tmp_path / "aerial.yaml", registry, []), registry,
                               stream=io.StringIO(), tty=False)
    assert_valid_gltf(tmp_path / "out" / "aerial.glb")
    roofs = json.loads((tmp_path / "out" / "aerial_roofs.geojson").read_text())["features"]
    assert roofs and all(f["properties"]["height_source"] == "default" for f in roofs)
    assert scene.extras["aerial"]["sun"]["from"].startswith("estimated from the image")
    assert (tmp_path / "out" / "aerial_debug.png").stat().st_size > 100_000
    assert math.isfinite(scene.extras["aerial"]["sun"]["azimuth_deg"])


def test_a_debug_picture_needs_an_aerial_step(tmp_path):
    from vcm_core.errors import VcmError

    with pytest.raises(VcmError, match="aerial_debug draws what an aerial.rooftops step found"):
        run(tmp_path, "  - use: gis.buildings\n    with: {source: b.geojson}\n",
            "  - {format: aerial_debug, path: d.png}\n",
            files={"b.geojson": json.dumps({"type": "FeatureCollection", "features": [
                {"type": "Feature", "properties": {"height": 9}, "geometry": {"type": "Polygon", "coordinates": [
                    [[24.94, 60.17], [24.9402, 60.17], [24.9402, 60.1701], [24.94, 60.17]]]}}]})})
    assert not (tmp_path / "d.png").exists()


class TestDebugPictureContract(ExporterContract):
    component = "aerial.debug"

    def make_scene(self, tmp_path):
        from vcm_core.components import run_step
        from vcm_core.context import StepContext
        from vcm_core.scene import Scene

        info = Registry().components["aerial.rooftops"]
        options, _ = info.cls.params.validate({"image": str(small_image(tmp_path))}, (), tmp_path)
        scene = Scene(name="debug")
        run_step(info.cls.configured(options), scene, StepContext(label="t", base_dir=tmp_path, tty=False))
        return scene

    def valid_params(self, tmp_path):
        return {"scale": 1}

    def check_file(self, path):
        from PIL import Image

        picture = Image.open(path)
        assert picture.size[0] >= 300 and picture.mode == "RGB"


class TestAerialCommand(CommandContract):
    command = "aerial"


def test_the_rendered_recipe_against_its_answers(tmp_path):
    """recipes/aerial_rendered.yaml on a fresh `vcm aerial render`: its GeoJSON against the truth."""
    from pyproj import Transformer

    from vcm_aerial.cli import render_sample
    from vcm_aerial.scoring import score

    (tmp_path / "data").mkdir()
    image, truth_path = render_sample(tmp_path / "data" / "aerial_city.tif")
    (tmp_path / "aerial_rendered.yaml").write_text((ROOT / "recipes" / "aerial_rendered.yaml").read_text())
    registry = Registry()
    run_recipe(load_recipe(tmp_path / "aerial_rendered.yaml", registry, []), registry, stream=io.StringIO(),
               tty=False)
    assert_valid_gltf(tmp_path / "out" / "aerial_rendered.glb")
    found = json.loads((tmp_path / "out" / "aerial_rendered.geojson").read_text())["features"]
    truth = json.loads(truth_path.read_text())
    to_utm = Transformer.from_crs("EPSG:4326", truth["crs"]["properties"]["name"], always_xy=True)
    detected = [shapely.Polygon(np.column_stack(to_utm.transform(*np.asarray(f["geometry"]["coordinates"][0]).T)))
                for f in found]
    labelled = [shapely.Polygon(f["geometry"]["coordinates"][0]) for f in truth["features"]]
    scores = score(detected, labelled)
    assert scores.f1 >= 0.85 and scores.median_iou >= 0.8, scores
    errors = [abs(found[d]["properties"]["height_m"] - truth["features"][t]["properties"]["height_m"])
              / truth["features"][t]["properties"]["height_m"]
              for d, t, _ in scores.pairs if found[d]["properties"]["height_source"] == "shadow"]
    assert len(errors) >= 0.8 * scores.matched and np.median(errors) < 0.05


def test_over_a_terrain_the_image_is_not_laid_flat(tmp_path):
    path = small_image(tmp_path)
    recipe = tmp_path / "t.yaml"
    recipe.write_text("vcm: 1\nscene: {name: t, location: {lat: 60.1658, lon: 24.9312, radius_m: 150}}\nsteps:\n"
                      "  - use: terrain.ground\n    with: {segments: 8}\n"
                      f"  - use: aerial.rooftops\n    with: {{image: {path.name}}}\n"
                      "outputs:\n  - {format: glb, path: o.glb}\n")
    registry = Registry()
    scene, report = run_recipe(load_recipe(recipe, registry, []), registry, stream=io.StringIO(), tty=False)
    assert not [n for n in scene.nodes if n.name == "aerial-image"]
    warnings = [w for _, _, _, ws in report.entries for w in ws]
    assert any("not laid on the ground" in w for w in warnings), warnings
    assert any(n.kind == "building" for n in scene.nodes)


def test_the_recipes_acquisition_time_wins_over_the_images_sun(tmp_path, small_city):
    from datetime import datetime

    from vcm_environment.solar import solar_position

    render_to(tmp_path / "c.tif", small_city, NADIR, tags=sun_tags(NADIR))  # the tags say 150/40 deg
    scene, _ = run(tmp_path, "  - use: aerial.rooftops\n    with: {image: c.tif, acquired: '2026-06-21T09:00:00Z'}\n")
    sun = scene.extras["aerial"]["sun"]
    assert sun["from"] == "acquired 2026-06-21T09:00:00Z"
    frame = scene.frame
    expected = solar_position(datetime.fromisoformat("2026-06-21T09:00:00+00:00").timestamp(),
                              frame.origin.lat, frame.origin.lon)
    assert sun["azimuth_deg"] == pytest.approx(float(expected.azimuth_deg[0]), abs=0.05)


def test_a_bad_time_in_the_metadata_is_named(tmp_path, small_city):
    from vcm_core.errors import VcmError

    render_to(tmp_path / "c.tif", small_city, NADIR, tags={"TIFFTAG_DATETIME": "yesterday"})
    with pytest.raises(VcmError, match=r"c.tif: metadata acquisition time: 'yesterday' is not an ISO 8601 time"):
        run(tmp_path, "  - use: aerial.rooftops\n    with: {image: c.tif}\n")
