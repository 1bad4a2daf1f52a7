"""terrain.landcover: OSM's land cover, flat on the plane or draped on the terrain."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from vcm_core.components import run_step
from vcm_core.context import StepContext
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.recipe.model import LocationQuery
from vcm_core.scene import Scene
from vcm_terrain.ground import Ground
from vcm_terrain.landcover import CLASSES, LandCover, drape

ROOT = Path(__file__).resolve().parents[3]
SAMPLE = ROOT / "recipes" / "data" / "helsinki.osm.pbf"


def ctx(radius: float | None = None) -> StepContext:
    location = LocationQuery(lat=60.1716, lon=24.9443, radius_m=radius) if radius else None
    return StepContext(label="t", base_dir=Path("."), tty=False, location=location)


@pytest.fixture(scope="module")
def helsinki():
    if not SAMPLE.exists():
        pytest.skip("the Helsinki sample is fetched by scripts/setup.sh (vcm gis fetch-sample)")
    scene = Scene(frame=GeoFrame(GeoPoint(60.1716, 24.9443)))
    run_step(LandCover(source=SAMPLE), scene, ctx(400.0))
    return scene


def test_osm_land_cover_lies_flat_on_the_plane_inside_the_area(helsinki):
    kinds = {n.metadata["class"]: n for n in helsinki.nodes}
    assert {"road", "park", "grass"} <= set(kinds)
    for name, node in kinds.items():
        v = node.primitives[0].vertices
        assert np.allclose(v[:, 2], CLASSES[name].lift_m)
        assert np.hypot(v[:, 0], v[:, 1]).max() <= 400.0 + 1e-3
        tri = v[node.primitives[0].faces.astype(int)]
        up = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2]
        # Facing up; slivers of a square millimetre may tip over when stored as float32.
        assert (up > -1e-3).all() and (up > 0).mean() > 0.99, name
        assert abs(0.5 * up.sum() - node.metadata["area_m2"]) < 0.01 * node.metadata["area_m2"] + 1


def test_draped_land_cover_lies_on_the_terrain_as_drawn():
    import shapely

    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    run_step(Ground(size_m=300.0, cell_m=2.0, max_error_m=0.2,
                    hills=[{"position": [0.0, 0.0], "radius_m": 120.0, "height_m": 25.0}]), scene, ctx())
    park = shapely.Polygon([(-60, -50), (70, -40), (60, 60), (-50, 45)])
    vertices, faces = drape(park, scene, 0.04)
    assert len(faces) > 50  # cut along the terrain's triangles
    ground = scene.ground.heights(vertices[:, 0], vertices[:, 1])
    assert np.allclose(vertices[:, 2], ground + 0.04, atol=1e-4)
    tri = vertices[faces]
    area = 0.5 * np.cross(tri[:, 1, :2] - tri[:, 0, :2], tri[:, 2, :2] - tri[:, 0, :2]).sum()
    assert area == pytest.approx(park.area, rel=1e-6)


def test_trees_keep_off_the_roads(helsinki):
    from vcm_tree_maker.trees import Trees

    step_ctx = ctx(400.0)
    run_step(Trees(rows=40, columns=40, spacing_m=20.0, origin=[-390.0, -390.0]), helsinki, step_ctx)
    assert step_ctx.counts["trees.skipped.on_road_or_water"] > 50
    road = next(n for n in helsinki.nodes if n.metadata.get("class") == "road")
    import shapely

    shape = shapely.union_all([shapely.Polygon(r[0], r[1:]) for r in road.footprint])
    where = np.concatenate([n.instances.translations for n in helsinki.nodes if n.kind == "trees"])
    assert not shapely.contains_xy(shape, where[:, 0], where[:, 1]).any()
