"""OpenStreetMap: Simple 3D Buildings counts, tagged heights, ids, parts (Helsinki extract)."""

from __future__ import annotations

import numpy as np
import osmium
import pytest
import shapely
from gis_helpers import counts_of, geojson_recipe, run_recipe_text

from vcm_core.testing.data import shared_file
from vcm_gis.heights import parse_length

pytestmark = pytest.mark.shared


def s3db_expected(path):
    """Independent count: building and building:part areas; outlines with a part inside dropped."""
    areas = {}
    for obj in osmium.FileProcessor(str(path)).with_areas():
        if not obj.is_area():
            continue
        tags = dict(obj.tags)
        part = tags.get("building:part", "no") != "no"
        building = tags.get("building", "no") != "no"
        if not (part or building):
            continue
        polys = []
        for outer in obj.outer_rings():
            shell = [(n.lon, n.lat) for n in outer]
            holes = [[(n.lon, n.lat) for n in inner] for inner in obj.inner_rings(outer)]
            polys.append(shapely.Polygon(shell, holes))
        fid = f"{'w' if obj.from_way() else 'r'}{obj.orig_id()}"
        areas[fid] = (part, shapely.MultiPolygon(polys) if len(polys) > 1 else polys[0], tags)
    parts = [shapely.make_valid(g).point_on_surface() for p, g, _ in areas.values() if p]
    keep = {}
    for fid, (is_part, geom, tags) in areas.items():
        if not is_part and any(shapely.make_valid(geom).contains(pt) for pt in parts):
            continue
        keep[fid] = (geom, tags)
    return keep


@pytest.fixture(scope="module")
def helsinki(tmp_path_factory):
    path = shared_file("osm/Helsinki.osm.pbf")
    tmp = tmp_path_factory.mktemp("helsinki")
    scene, report = run_recipe_text(tmp, geojson_recipe(path))
    return path, scene, counts_of(report)


def test_node_count_matches_simple_3d_buildings_rules(helsinki):
    path, scene, counts = helsinki
    expected = s3db_expected(path)
    names = [n.name for n in scene.nodes]
    assert len(names) == len(set(names))
    assert set(names) <= set(expected)
    skipped = sum(v for k, v in counts.items() if k.startswith("skipped.") and k != "skipped.broken_multipolygon")
    assert len(expected) - len(names) == skipped
    assert skipped <= 10  # a handful of zero-area and inverted-height features, no more


def test_outlines_with_parts_are_not_drawn(helsinki):
    path, scene, counts = helsinki
    roles = {n.name: n.metadata["role"] for n in scene.nodes}
    assert sum(r == "part" for r in roles.values()) > 100
    assert counts["s3db.outlines_replaced_by_parts"] > 20
    expected = s3db_expected(path)
    outlines_drawn = {fid for fid, role in roles.items() if role == "building"}
    assert outlines_drawn <= set(expected)


def test_tagged_heights_are_node_heights_within_a_centimetre(helsinki):
    _, scene, _ = helsinki
    checked = 0
    for node in scene.nodes:
        tags = node.metadata["attributes"]
        height = parse_length(tags.get("height"))
        if height is None or not 0 < height < 1000:
            continue
        top = max(float(p.vertices[:, 2].max()) for p in node.primitives)
        assert node.metadata["height_m"] == pytest.approx(height, abs=0.01)
        assert top == pytest.approx(height, abs=0.01), node.name
        assert node.metadata["height_source"] == "tag:height"
        if parse_length(tags.get("min_height")) is not None:
            bottom = min(float(p.vertices[:, 2].min()) for p in node.primitives)
            assert bottom == pytest.approx(parse_length(tags["min_height"]), abs=0.01)
        checked += 1
    assert checked >= 15


def test_levels_and_defaults_record_their_rule(helsinki):
    _, scene, _ = helsinki
    sources = {n.metadata["height_source"].split(":")[0] for n in scene.nodes}
    assert {"tag", "levels"} <= sources
    levels = next(n for n in scene.nodes if n.metadata["height_source"] == "levels:building:levels")
    expected = float(levels.metadata["attributes"]["building:levels"]) * 3.0
    roof_levels = levels.metadata["attributes"].get("roof:levels")
    expected += float(roof_levels) * 3.0 if roof_levels else 0.0
    assert levels.metadata["height_m"] == pytest.approx(expected)


def test_ids_tags_and_relations(helsinki):
    _, scene, _ = helsinki
    assert all(n.name[0] in "wr" and n.name[1:].isdigit() for n in scene.nodes)
    relations = [n for n in scene.nodes if n.name.startswith("r")]
    assert relations, "multipolygon relations become buildings"
    # A cap of k outline vertices with h holes has 2 * (k - 2 + 2h) triangles (roof and floor).
    with_holes = [n for n in relations
                  if n.primitives[1].triangle_count > 2 * (len(n.primitives[1].vertices) // 2 - 2)]
    assert with_holes, "relations with inner rings keep their courtyards"
    assert any("roof:shape" in n.metadata["attributes"] for n in scene.nodes)
    assert scene.extras["attribution"].startswith("© OpenStreetMap contributors")


def test_osm_xml_gives_the_same_buildings(tmp_path, helsinki):
    path, scene, _ = helsinki
    xml = tmp_path / "helsinki.osm"
    with osmium.SimpleWriter(str(xml)) as writer:
        for obj in osmium.FileProcessor(str(path)):
            writer.add(obj)
    xml_scene, _ = run_recipe_text(tmp_path, geojson_recipe(xml))
    assert [n.name for n in xml_scene.nodes] == [n.name for n in scene.nodes]


def test_unclosed_building_way_is_counted(tmp_path):
    xml = tmp_path / "open.osm"
    nodes = "".join(f'<node id="{i}" version="1" lat="{60.17 + i * 1e-4}" lon="{24.94 + (i % 2) * 1e-4}"/>'
                    for i in range(1, 5))
    way = ('<way id="7" version="1"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="4"/>'
           '<tag k="building" v="yes"/></way>')
    closed = ('<way id="8" version="1"><nd ref="1"/><nd ref="2"/><nd ref="4"/><nd ref="1"/>'
              '<tag k="building" v="yes"/></way>')
    xml.write_text(f"<?xml version='1.0'?><osm version='0.6'>{nodes}{way}{closed}</osm>")
    scene, report = run_recipe_text(tmp_path, geojson_recipe(xml))
    assert [n.name for n in scene.nodes] == ["w8"]
    assert counts_of(report)["skipped.unclosed_way"] == 1


def test_radius_clips_the_selection(tmp_path):
    path = shared_file("osm/Helsinki.osm.pbf")
    text = geojson_recipe(path).replace("scene: {name: t}",
                                         "scene: {name: t, location: {lat: 60.1699, lon: 24.9384, radius_m: 150}}")
    scene, report = run_recipe_text(tmp_path, text)
    assert 0 < len(scene.nodes) < 150
    assert counts_of(report)["clipped.outside_area"] > 100
    for node in scene.nodes:
        v = np.concatenate([p.vertices[:, :2] for p in node.primitives])
        assert np.hypot(v[:, 0], v[:, 1]).min() <= 150.0 + 1e-6


def test_kouvola_extract(tmp_path):
    path = shared_file("osm/test.osm.pbf")
    scene, report = run_recipe_text(tmp_path, geojson_recipe(path))
    counts = counts_of(report)
    assert len(scene.nodes) >= 2100
    assert counts["buildings"] == len(scene.nodes)


def test_bounding_box_clips_the_selection(tmp_path):
    path = shared_file("osm/Helsinki.osm.pbf")
    west, south, east, north = 24.940, 60.168, 24.946, 60.171
    text = geojson_recipe(path).replace(
        "scene: {name: t}", f"scene: {{name: t, location: {{bbox: [{west}, {south}, {east}, {north}]}}}}")
    scene, report = run_recipe_text(tmp_path, text)
    assert 0 < len(scene.nodes) < 200 and counts_of(report)["clipped.outside_area"] > 100
    (x0, x1), (y0, y1) = scene.frame.lonlat_to_local(np.array([west, east]), np.array([south, north]))
    box = shapely.box(x0 - 1, y0 - 1, x1 + 1, y1 + 1)  # the box's edges bow by well under 1 m
    for node in scene.nodes:
        roof = node.primitives[1].vertices[:, :2]
        assert shapely.intersects(shapely.MultiPoint(roof).convex_hull, box), node.name
