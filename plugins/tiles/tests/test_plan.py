"""The quadtree: a partition of the buildings, bounded per tile, with margins."""

from __future__ import annotations

import numpy as np
import pytest

from vcm_core.errors import VcmError
from vcm_core.recipe import load_recipe
from vcm_core.registry import Registry
from vcm_gis.index import index_source
from vcm_tiles.plan import make_plan, split

from .conftest import write_recipe


def test_split_partitions_the_points_and_bounds_each_leaf():
    rng = np.random.default_rng(3)
    dense = rng.normal([8.5, 47.2], 0.002, (5000, 2))
    sparse = rng.uniform([8.4, 47.1], [8.6, 47.3], (500, 2))
    points = np.concatenate([dense, sparse])
    tiles, members = split(points, (8.39, 47.09, 8.61, 47.31), 300, 16)
    leaves = [t for t in tiles.values() if t.is_leaf]
    owned = np.concatenate([members[t.key] for t in leaves])
    assert np.array_equal(np.sort(owned), np.arange(len(points)))  # each point once: no gap, no duplicate
    assert max(t.buildings for t in leaves) <= 300
    for t in leaves:  # each owns what lies in its box, lower edges closed, upper ones open
        west, south, east, north = t.bbox
        p = points[members[t.key]]
        assert ((p[:, 0] >= west) & (p[:, 0] < east) & (p[:, 1] >= south) & (p[:, 1] < north)).all()
    depths = {t.z for t in leaves}
    assert len(depths) > 2  # by density: deep where dense, shallow where sparse
    for t in tiles.values():  # children sum to their parent and lie inside it
        if t.children:
            assert sum(tiles[k].buildings for k in t.children) == t.buildings
            for k in t.children:
                c = tiles[k].bbox
                assert t.bbox[0] <= c[0] < c[2] <= t.bbox[2] and t.bbox[1] <= c[1] < c[3] <= t.bbox[3]


def test_a_point_on_a_split_line_goes_to_one_side_only():
    points = np.array([[0.5, 0.5], [0.25, 0.25], [0.75, 0.75], [0.5, 0.25]])
    tiles, members = split(points, (0.0, 0.0, 1.0, 1.0), 1, 4)
    owned = np.concatenate([members[t.key] for t in tiles.values() if t.is_leaf])
    assert sorted(owned.tolist()) == [0, 1, 2, 3]


def test_the_plan_windows_own_every_record_once_and_read_their_margins(tmp_path):
    recipe_path = write_recipe(tmp_path, 1200, 150)
    registry = Registry()
    recipe = load_recipe(recipe_path, registry)
    plan = make_plan(recipe, registry, tmp_path / "plan")
    source = plan.sources[0]
    owned, read = [], []
    for leaf in plan.leaves():
        window = plan.window(leaf.key)
        assert set(window.owned[source]) <= set(window.records[source])
        owned.append(window.owned[source])
        read.append(window.records[source])
    owned_all = np.concatenate(owned)
    assert len(owned_all) == len(set(owned_all.tolist())) == 1200
    assert sum(len(r) for r in read) > 1200  # neighbours within the margin are read too


def test_the_index_of_a_shapefile_matches_its_footprints(tmp_path):
    write_recipe(tmp_path, 300, 100)
    ix = index_source(tmp_path / "region.shp")
    assert len(ix.records) == 300
    from vcm_gis.readers import read_source

    layer = read_source(tmp_path / "region.shp")
    from pyproj import Transformer

    t = Transformer.from_crs(layer.crs, "EPSG:4326", always_xy=True)
    for f in layer.features[:20]:
        ring = f.polygons[0][0]
        lon, lat = t.transform((ring[:, 0].min() + ring[:, 0].max()) / 2, (ring[:, 1].min() + ring[:, 1].max()) / 2)
        assert ix.points[f.record] == pytest.approx([lon, lat], abs=1e-9)


def test_a_recipe_without_buildings_cannot_be_tiled(tmp_path):
    write_recipe(tmp_path, 10, 5)
    recipe = tmp_path / "r.yaml"
    recipe.write_text("vcm: 1\nscene: {location: {lat: 47.2, lon: 8.5, radius_m: 100}}\n"
                      "steps:\n  - use: terrain.ground\n    with: {}\n")
    registry = Registry()
    with pytest.raises(VcmError, match="no gis.buildings step"):
        make_plan(load_recipe(recipe, registry), registry, tmp_path / "plan")


def test_an_area_without_buildings_is_a_clear_error(tmp_path):
    recipe_path = write_recipe(tmp_path, 50, 10)
    text = recipe_path.read_text().replace("scene: {name: synthetic-region}",
                                           "scene: {name: x, location: {lat: 10, lon: 10, radius_m: 100}}")
    recipe_path.write_text(text)
    registry = Registry()
    with pytest.raises(VcmError, match="no building of region.shp lies in the recipe's area"):
        make_plan(load_recipe(recipe_path, registry), registry, tmp_path / "plan")


def test_the_box_index_finds_what_a_plain_test_finds():
    from vcm_tiles.plan import BoxIndex

    rng = np.random.default_rng(9)
    centre = rng.uniform([8.0, 47.0], [8.2, 47.2], (4000, 2))
    half = rng.uniform(0.00001, 0.0002, (4000, 2))
    half[:5] = 0.01  # a few large ones
    boxes = np.column_stack([centre - half, centre + half])
    index = BoxIndex(boxes)
    for query in rng.uniform([8.0, 47.0], [8.2, 47.2], (50, 2)):
        box = (query[0], query[1], query[0] + 0.003, query[1] + 0.002)
        plain = np.flatnonzero((boxes[:, 0] <= box[2]) & (boxes[:, 2] >= box[0]) & (boxes[:, 1] <= box[3])
                               & (boxes[:, 3] >= box[1]))
        assert np.array_equal(index.meeting(box), plain)
