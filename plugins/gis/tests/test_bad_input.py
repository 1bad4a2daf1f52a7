"""Broken footprints and heights: repaired where safe, skipped otherwise, always counted."""

from __future__ import annotations

import math

import pytest
import shapefile
from gis_helpers import counts_of, feature, geojson_recipe, run_recipe_text, square, to_lonlat

from vcm_core.errors import InputError
from vcm_core.recipe import RecipeError
from vcm_core.run import EmptySceneError

BASE = (530000.0, 180000.0)


def ll(ring):
    return to_lonlat(ring)


def run(tmp_path, write_geojson, features, outputs=""):
    src = write_geojson(features)
    return run_recipe_text(tmp_path, geojson_recipe(src, outputs=outputs))


def test_good_footprint_builds(tmp_path, write_geojson):
    scene, report = run(tmp_path, write_geojson, [feature(ll(square(*BASE, 10)), height=12)])
    assert [n.name for n in scene.nodes] == ["0"]
    assert counts_of(report)["buildings"] == 1


def test_self_intersecting_bow_tie_is_skipped(tmp_path, write_geojson):
    x, y = BASE
    bow = [[x, y], [x + 10, y + 10], [x + 10, y], [x, y + 10], [x, y]]
    scene, report = run(tmp_path, write_geojson, [feature(ll(bow)), feature(ll(square(x + 50, y, 10)))])
    assert [n.name for n in scene.nodes] == ["1"]
    assert counts_of(report)["skipped.self_intersection"] == 1


def test_self_intersecting_with_a_small_loop_is_repaired(tmp_path, write_geojson):
    x, y = BASE
    # A 20 m square whose last edge dips below the first: make_valid keeps the square.
    ring = [[x, y], [x + 20, y], [x + 20, y + 20], [x, y + 20], [x + 1, y - 1], [x, y]]
    scene, report = run(tmp_path, write_geojson, [feature(ll(ring))])
    assert len(scene.nodes) == 1
    assert counts_of(report)["repaired.self_intersection"] == 1
    mesh = scene.nodes[0].primitives[1].to_trimesh()
    assert mesh.bounds[1][0] - mesh.bounds[0][0] == pytest.approx(20.0, abs=0.05)


def test_unclosed_ring_is_closed(tmp_path, write_geojson):
    ring = ll(square(*BASE, 10))[:-1]
    scene, report = run(tmp_path, write_geojson, [feature(ring)])
    assert len(scene.nodes) == 1 and counts_of(report)["repaired.unclosed_ring"] == 1


def test_duplicate_points_are_dropped(tmp_path, write_geojson):
    ring = ll(square(*BASE, 10))
    ring = [ring[0], ring[1], ring[1], ring[2], ring[2], ring[3], ring[4]]
    scene, report = run(tmp_path, write_geojson, [feature(ring)])
    assert counts_of(report)["repaired.duplicate_points"] == 1
    assert scene.nodes[0].primitives[0].triangle_count == 8  # four walls, no zero-width ones


def test_wrongly_wound_ring_is_rewound(tmp_path, write_geojson):
    scene, report = run(tmp_path, write_geojson, [feature(ll(square(*BASE, 10))[::-1])])
    assert counts_of(report)["repaired.winding"] == 1
    walls, roof = scene.nodes[0].primitives
    mesh = walls.to_trimesh()
    mesh = type(mesh)(vertices=list(walls.vertices) + list(roof.vertices),
                      faces=list(walls.faces) + list(roof.faces + len(walls.vertices)))
    mesh.merge_vertices()
    assert mesh.is_watertight and mesh.volume > 0


def test_zero_area_and_too_few_points_are_skipped(tmp_path, write_geojson):
    x, y = BASE
    line = [[x, y], [x + 10, y], [x + 20, y], [x, y]]
    scene, report = run(tmp_path, write_geojson, [feature(ll(line)), feature(ll(square(x, y + 50, 0.5))),
                                                  feature(ll(square(x, y + 100, 10)))])
    counts = counts_of(report)
    assert [n.name for n in scene.nodes] == ["2"]
    assert counts.get("skipped.zero_area", 0) + counts.get("skipped.invalid", 0) \
        + counts.get("skipped.self_intersection", 0) + counts.get("skipped.too_few_points", 0) == 2


def test_hole_touching_the_outline_is_repaired(tmp_path, write_geojson):
    x, y = BASE
    hole = [[x, y + 5], [x + 5, y + 8], [x + 5, y + 2], [x, y + 5]]  # one vertex on the left wall
    scene, report = run(tmp_path, write_geojson, [feature(ll(square(x, y, 10)), holes=[ll(hole)])])
    assert counts_of(report)["repaired.hole_touching_shell"] == 1
    walls, roof = scene.nodes[0].primitives
    import numpy as np
    import trimesh

    m = trimesh.Trimesh(np.concatenate([walls.vertices, roof.vertices]),
                        np.concatenate([walls.faces, roof.faces + len(walls.vertices)]), process=False)
    m.merge_vertices()
    assert m.is_watertight


@pytest.mark.parametrize("value,reason", [(float("nan"), "nan"), (-5, "negative"), (5000, "absurd"),
                                          ("tall", "unreadable")])
def test_bad_heights_fall_back_and_are_counted(tmp_path, write_geojson, value, reason):
    scene, report = run(tmp_path, write_geojson, [feature(ll(square(*BASE, 10)), height=value,
                                                          **{"building:levels": 4})])
    meta = scene.nodes[0].metadata
    assert meta["height_source"] == "levels:building:levels" and meta["height_m"] == 12.0
    assert counts_of(report)[f"height_rejected.{reason}"] == 1
    assert not math.isnan(meta["height_m"])


def test_base_above_top_is_skipped(tmp_path, write_geojson):
    src = write_geojson([feature(ll(square(*BASE, 10)), height=5, min_height=8)])
    with pytest.raises(EmptySceneError) as exc:  # every feature skipped: the run fails, saying why
        run_recipe_text(tmp_path, geojson_recipe(src))
    assert "gis.buildings: buildings 0, read.features 1, skipped.min_height_not_below_height 1" in str(exc.value)
    assert "no buildings were kept of 1 read (skipped.min_height_not_below_height 1)" in str(exc.value)
    scene, report = run_recipe_text(tmp_path, geojson_recipe(src), allow_empty=True)
    assert not scene.nodes and counts_of(report)["skipped.min_height_not_below_height"] == 1


def test_truncated_shapefile_is_a_clear_error_and_writes_nothing(tmp_path):
    base = tmp_path / "b"
    w = shapefile.Writer(str(base), shapeType=shapefile.POLYGON)
    w.field("height", "N", decimal=2)
    for i in range(50):
        w.poly([square(BASE[0] + i * 20, BASE[1], 10)])
        w.record(10)
    w.close()
    (tmp_path / "b.prj").write_text(__import__("pyproj").CRS.from_epsg(27700).to_wkt("WKT1_ESRI"))
    data = (tmp_path / "b.shp").read_bytes()
    (tmp_path / "b.shp").write_bytes(data[: len(data) // 2])
    out = "  - {format: glb, path: out/b.glb}\n"
    with pytest.raises(InputError, match=r"b\.shp: corrupt or truncated shapefile"):
        run_recipe_text(tmp_path, geojson_recipe(tmp_path / "b.shp", outputs=out))
    assert not (tmp_path / "out").exists()


def test_missing_prj_is_a_clear_error(tmp_path):
    w = shapefile.Writer(str(tmp_path / "n"), shapeType=shapefile.POLYGON)
    w.field("x", "N")
    w.poly([square(0, 0, 10)])
    w.record(1)
    w.close()
    with pytest.raises(InputError, match=r"n\.shp: no \.prj file"):
        run_recipe_text(tmp_path, geojson_recipe(tmp_path / "n.shp"))
    scene, _ = run_recipe_text(tmp_path, geojson_recipe(tmp_path / "n.shp", extra="      crs: EPSG:27700\n"))
    assert len(scene.nodes) == 1


def test_corrupt_osm_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "broken.osm.pbf"
    bad.write_bytes(b"\x00\x00\x00\x0dnot really a pbf file at all" * 10)
    with pytest.raises(InputError, match=r"broken\.osm\.pbf: cannot read OSM data"):
        run_recipe_text(tmp_path, geojson_recipe(bad))


def test_broken_json_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.geojson"
    bad.write_text('{"type": "FeatureCollection", "features": [')
    with pytest.raises(InputError, match=r"bad\.geojson: not valid JSON"):
        run_recipe_text(tmp_path, geojson_recipe(bad))


def test_missing_source_is_a_clear_error(tmp_path):
    """Found by validation, at the recipe's line and key, before any step runs."""
    with pytest.raises(RecipeError) as exc:
        run_recipe_text(tmp_path, geojson_recipe(tmp_path / "nowhere.osm.pbf"))
    text = str(exc.value)
    assert f"r.yaml:6:15: error: file not found: {tmp_path / 'nowhere.osm.pbf'}" in text
    assert "==> At key: steps[0].with.source" in text
