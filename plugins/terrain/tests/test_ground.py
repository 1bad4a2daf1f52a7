"""terrain.ground: CRS handling, hills, grids, skirts, drapes and output."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from vcm_core.components import run_step
from vcm_core.context import StepContext
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.recipe.load import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.scene import Scene
from vcm_core.testing import GeneratorContract, recipe_error
from vcm_core.testing.data import shared_file
from vcm_core.testing.gltf import assert_valid_gltf, read_glb
from vcm_terrain import heights as H
from vcm_terrain.ground import Ground

ROOT = Path(__file__).resolve().parents[3]


def ctx() -> StepContext:
    return StepContext(label="t", base_dir=Path("."), tty=False)


@pytest.fixture(scope="module")
def rmnp():
    return shared_file("dem/rmnp-dem.tif")


@pytest.mark.shared
def test_a_dem_reads_the_same_in_another_crs(rmnp, tmp_path):
    """The Rocky Mountain DEM (EPSG:4326) and the same DEM warped to UTM 13N give the
    same heights at the same places of the scene's frame."""
    import rasterio
    from rasterio.warp import Resampling, calculate_default_transform, reproject

    utm = tmp_path / "utm.tif"
    with rasterio.open(rmnp) as src:
        transform, width, height = calculate_default_transform(src.crs, "EPSG:32613", src.width, src.height,
                                                               *src.bounds, resolution=100)
        profile = src.profile | {"crs": "EPSG:32613", "transform": transform, "width": width, "height": height,
                                 "dtype": "float32", "nodata": -9999.0}
        with rasterio.open(utm, "w", **profile) as dst:
            reproject(rasterio.band(src, 1), rasterio.band(dst, 1), resampling=Resampling.bilinear)
    frame = GeoFrame(GeoPoint(40.35, -105.7))
    box = (-8000.0, -8000.0, 8000.0, 8000.0)
    a = H.read_dem(rmnp, frame, box, 200.0)
    b = H.read_dem(utm, frame, box, 200.0)
    assert a.heights.shape == b.heights.shape
    assert 2281 <= a.heights.min() and a.heights.max() <= 4261
    assert np.median(np.abs(a.heights - b.heights)) < 10.0  # two bilinear resamplings of 234 m pixels


@pytest.mark.shared
def test_the_recipe_drapes_the_orthophoto_and_writes_levels(tmp_path):
    registry = Registry()
    recipe = load_recipe(ROOT / "recipes" / "terrain.yaml", registry, [], out_dir=tmp_path)
    scene, report = run_recipe(recipe, registry, stream=io.StringIO(), tty=False)
    glb = tmp_path / "out" / "terrain.glb"
    assert_valid_gltf(glb)
    doc, _ = read_glb(glb.read_bytes())
    (node,) = [n for n in doc["nodes"] if n.get("name") == "terrain"]
    assert len(node["extensions"]["MSFT_lod"]["ids"]) == 2
    assert doc["images"] and doc["textures"]
    terrain = scene.nodes[0]
    # The origin stands at height 0: heights are above the ground at the scene origin.
    datum = scene.extras["terrain"]["datum_m"]
    assert 2281 <= datum <= 4261
    counts = [sum(p.triangle_count for p in prims) for prims in [terrain.primitives] + [p for _, p in terrain.lods]]
    assert counts == sorted(counts, reverse=True)
    assert (tmp_path / "out" / "terrain.png").stat().st_size > 100_000


def test_hills_stand_where_and_as_high_as_they_are_told():
    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    step = Ground(size_m=800.0, cell_m=4.0, hills=[{"position": [100.0, -50.0], "radius_m": 150.0,
                                                     "height_m": 60.0, "noise": 0.0}], max_error_m=0.5)
    run_step(step, scene, ctx())
    (prim,) = scene.nodes[0].primitives
    surface = prim.vertices[prim.vertices[:, 2] > -1.0]  # not the skirts
    top = surface[np.argmax(surface[:, 2])]
    assert abs(top[0] - 100.0) <= 4.0 and abs(top[1] + 50.0) <= 4.0
    assert abs(top[2] - 60.0) <= 0.5
    far = surface[np.hypot(surface[:, 0] - 100, surface[:, 1] + 50) > 160]
    assert np.abs(far[:, 2]).max() <= 0.5


def test_the_same_seed_gives_the_same_noisy_hills_and_another_seed_others():
    def heights(seed: int) -> np.ndarray:
        scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
        run_step(Ground(size_m=400.0, cell_m=5.0, seed=seed, segments=40,
                        hills=[{"position": [0.0, 0.0], "radius_m": 180.0, "height_m": 40.0, "noise": 0.5}]),
                 scene, ctx())
        return scene.nodes[0].primitives[0].vertices[:, 2]

    assert np.array_equal(heights(1), heights(1))
    assert not np.array_equal(heights(1), heights(2))


def test_segments_give_the_papers_regular_grid_with_skirts_and_uvs():
    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    run_step(Ground(size_m=500.0, segments=16), scene, ctx())
    (prim,) = scene.nodes[0].primitives
    edge = 4 * 16
    assert len(prim.vertices) == 17 * 17 + 2 * edge  # the skirts' own top and bottom vertices
    assert prim.triangle_count == 2 * 16 * 16 + 2 * edge
    assert prim.uvs.min() >= 0 and prim.uvs.max() <= 1
    assert prim.vertices[:, 2].min() <= -5.0  # the skirts hang below the edges
    east = prim.vertices[:, 0]
    assert east.min() == pytest.approx(-250.0) and east.max() == pytest.approx(250.0)
    normals = prim.normals[:17 * 17]
    assert (normals[:, 2] > 0.99).all()  # flat ground faces up


def test_a_file_that_is_not_a_raster_is_refused_at_validation(tmp_path):
    message = recipe_error(tmp_path, "- use: terrain.ground\n  with: {source: dem.tif}", {"dem.tif": "not a raster"})
    assert "dem.tif is not a raster GDAL can read" in message
    assert "r.yaml:5" in message and "==> At key: steps[0].with.source" in message


class TestGroundContract(GeneratorContract):
    component = "terrain.ground"
    closed_solids = False  # a terrain is an open surface with skirts
    location = (60.17, 24.94)

    def valid_params(self, tmp_path):
        return {"size_m": 300.0, "segments": 8, "hills": [{"position": [0.0, 0.0], "radius_m": 100.0,
                                                           "height_m": 20.0}]}


HILL_SPEC = [{"position": [0.0, 0.0], "radius_m": 120.0, "height_m": 30.0, "noise": 0.3}]
HOUSES = [{"name": "slope", "points": [[20, 10], [44, 10], [44, 26], [20, 26]], "height_m": 9.0, "levels": 3},
          {"name": "ell", "points": [[-60, -40], [-30, -40], [-30, -25], [-45, -25], [-45, -10], [-60, -10]],
           "height_m": 12.0, "levels": 4, "roof_shape": "hipped"},
          {"name": "flat", "points": [[150, 150], [165, 150], [165, 162], [150, 162]], "height_m": 6.0}]


def on_hills(terrain_first: bool) -> Scene:
    from vcm_building_creator.component import Roofs

    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    steps = [Ground(size_m=400.0, cell_m=2.0, max_error_m=0.2, hills=HILL_SPEC, seed=3), Roofs(footprints=HOUSES)]
    for step in steps if terrain_first else steps[::-1]:
        run_step(step, scene, ctx())
    return scene


def inside(ring: np.ndarray, step: float) -> np.ndarray:
    import shapely

    poly = shapely.Polygon(ring)
    lo, hi = ring.min(axis=0), ring.max(axis=0)
    e, n = np.meshgrid(np.arange(lo[0], hi[0] + step, step), np.arange(lo[1], hi[1] + step, step))
    pts = np.column_stack([e.ravel(), n.ravel()])
    keep = shapely.contains_xy(poly, pts[:, 0], pts[:, 1]) | shapely.intersects_xy(poly.boundary, pts[:, 0], pts[:, 1])
    return np.concatenate([pts[keep], ring])


@pytest.mark.parametrize("terrain_first", [True, False])
def test_buildings_meet_the_ground_neither_floating_nor_buried(terrain_first):
    scene = on_hills(terrain_first)
    buildings = [n for n in scene.nodes if n.kind == "building"]
    assert len(buildings) == 3
    for node in buildings:
        base = node.translation[2] + min(p.vertices[:, 2].min() for p in node.primitives)
        top = node.translation[2] + max(p.vertices[:, 2].max() for p in node.primitives)
        pts = inside(node.footprint[0][0], 0.25)
        ground = scene.ground.heights(pts[:, 0], pts[:, 1])
        assert ground.min() >= base - 0.01, node.name  # nothing floats: no ground below the base
        assert ground.min() <= base + 0.01, node.name  # and the base is not sunk below the lowest ground
        assert top - base >= node.metadata["height_m"] - 0.01  # heights are above the ground
    slope = next(n for n in buildings if n.name == "slope")
    assert slope.translation[2] > 1.0  # on the hillside, raised
    flat = next(n for n in buildings if n.name == "flat")
    assert abs(flat.translation[2]) < 0.01  # beyond the hill, on the plain


def test_the_ground_is_the_terrain_as_drawn():
    scene = on_hills(True)
    (terrain,) = [n for n in scene.nodes if n.kind == "terrain"]
    prim = terrain.primitives[0]
    top = prim.vertices[prim.vertices[:, 2] > prim.vertices[:, 2].min() + 1.0][:200]
    assert np.allclose(scene.ground.heights(top[:, 0].astype(float), top[:, 1].astype(float)), top[:, 2], atol=1e-4)
