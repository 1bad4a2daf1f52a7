"""Shapefiles and GeoPackage: attributes, encodings, joined tables, geo-reference."""

from __future__ import annotations

import numpy as np
import pytest
import shapefile
from gis_helpers import BNG_ORIGIN, counts_of, geojson_recipe, run_recipe_text, square
from pyproj import CRS, Transformer

from vcm_core.testing.data import shared_file

ROOT = __import__("pathlib").Path(__file__).resolve().parents[3]


@pytest.mark.shared
def test_zug_recipe_keeps_heights_ages_and_uses(tmp_path):
    zone = shared_file("shp/cea/zone.shp")
    typology = shared_file("shp/cea/typology.dbf")
    recipe = (ROOT / "recipes" / "zug.yaml").read_text()
    recipe = recipe.replace("../../shared/data/shp/cea/zone.shp", str(zone))
    recipe = recipe.replace("../../shared/data/shp/cea/typology.dbf", str(typology))
    recipe = recipe.replace("../../shared/data/shp/cea/surroundings.shp", str(zone.with_name("surroundings.shp")))
    recipe = recipe.replace("../../shared/data/shp/cea/terrain.tif", str(zone.with_name("terrain.tif")))
    scene, report = run_recipe_text(tmp_path, recipe.replace("  - {format: png, path: out/zug.png}\n", ""))
    counts = counts_of(report)
    assert counts["join.matched"] == 15 and counts["buildings"] == 15 + 184

    zone_rows = {r["Name"]: r for r in shapefile.Reader(str(zone)).records()}
    types = {r["Name"]: r for r in shapefile.Reader(dbf=open(typology, "rb")).records()}
    zone_nodes = [n for n in scene.nodes if n.name in zone_rows and "YEAR" in n.metadata["attributes"]]
    assert len(zone_nodes) == 15
    for node in zone_nodes:
        row, typ = zone_rows[node.name], types[node.name]
        assert node.metadata["height_m"] == pytest.approx(row["height_ag"], abs=0.01)
        assert node.metadata["height_source"] == "field:height_ag"
        top = max(float(p.vertices[:, 2].max()) for p in node.primitives)
        assert top == pytest.approx(row["height_ag"], abs=0.01)
        assert node.translation[2] == pytest.approx(0.0, abs=0.01)  # the case's terrain is flat
        assert node.metadata["year_built"] == typ["YEAR"]
        assert node.metadata["use"] == typ["1ST_USE"]
        assert node.metadata["attributes"]["2ND_USE"] == typ["2ND_USE"]
        assert node.metadata["levels"] == row["floors_ag"]


@pytest.mark.shared
def test_shapefile_vertices_go_back_to_their_source_crs_within_a_centimetre(tmp_path):
    zone = shared_file("shp/cea/zone.shp")
    scene, _ = run_recipe_text(tmp_path, geojson_recipe(zone))
    crs = CRS.from_wkt(zone.with_suffix(".prj").read_text())
    source_points = np.concatenate([np.array(s.points)[:, :2] for s in shapefile.Reader(str(zone)).shapes()])
    for node in scene.nodes:
        roof = node.primitives[1]
        local = roof.vertices.astype(np.float64)
        x, y = scene.frame.from_local(crs, local[:, 0], local[:, 1])
        back = np.column_stack([x, y])
        # Every roof vertex lands on a source vertex, within 1 cm.
        d = np.min(np.linalg.norm(back[:, None, :] - source_points[None, :, :], axis=2), axis=1)
        assert d.max() < 0.01, node.name


@pytest.mark.shared
def test_dc_shapefile_without_heights_uses_defaults(tmp_path):
    dc = shared_file("shp/dcbuildings.shp")
    scene, report = run_recipe_text(tmp_path, geojson_recipe(dc))
    assert len(scene.nodes) > 1200
    assert {n.metadata["height_source"] for n in scene.nodes} == {"default"}
    assert abs(scene.frame.origin.lat - 38.9) < 0.2 and abs(scene.frame.origin.lon + 77.0) < 0.2


@pytest.mark.shared
def test_geopackage(tmp_path):
    gpkg = shared_file("shp/bubenec.gpkg")
    scene, _ = run_recipe_text(tmp_path, geojson_recipe(gpkg))
    assert len(scene.nodes) == 144
    assert abs(scene.frame.origin.lat - 50.1) < 0.1 and abs(scene.frame.origin.lon - 14.4) < 0.1
    plots, _ = run_recipe_text(tmp_path, geojson_recipe(gpkg, extra="      layer: plots\n"))
    assert len(plots.nodes) > 0 and plots.nodes[0].metadata["source"] == "geopackage"


def test_cpg_encoding_is_honoured(tmp_path):
    base = tmp_path / "enc"
    w = shapefile.Writer(str(base), shapeType=shapefile.POLYGON, encoding="latin-1")
    w.field("name", "C", 40)
    w.field("HEIGHT", "N", 10, 2)
    w.poly([square(*BNG_ORIGIN, 10)[::-1]])  # shapefile exteriors run clockwise
    w.record("Zürich Straße", 14.5)
    w.close()
    (tmp_path / "enc.cpg").write_text("ISO-8859-1")
    (tmp_path / "enc.prj").write_text(CRS.from_epsg(27700).to_wkt("WKT1_ESRI"))
    scene, report = run_recipe_text(tmp_path, geojson_recipe(tmp_path / "enc.shp"))
    (node,) = scene.nodes
    assert node.metadata["attributes"]["name"] == "Zürich Straße"
    assert node.metadata["height_m"] == 14.5 and node.metadata["height_source"] == "field:HEIGHT"
    assert "repaired.winding" not in counts_of(report)


def test_shapefile_holes_and_wrong_winding(tmp_path):
    x, y = BNG_ORIGIN
    w = shapefile.Writer(str(tmp_path / "h"), shapeType=shapefile.POLYGON)
    w.field("height", "N", 10, 2)
    shell = square(x, y, 30)[::-1]  # clockwise: an exterior
    hole = square(x + 10, y + 10, 10)  # counter-clockwise: a hole
    w.poly([shell, hole])
    w.record(10)
    w.poly([square(x + 100, y, 10)])  # counter-clockwise alone: a wrongly wound exterior
    w.record(10)
    w.close()
    (tmp_path / "h.prj").write_text(CRS.from_epsg(27700).to_wkt("WKT1_ESRI"))
    scene, report = run_recipe_text(tmp_path, geojson_recipe(tmp_path / "h.shp"))
    assert [n.name for n in scene.nodes] == ["0", "1"]
    assert counts_of(report)["repaired.winding"] == 1
    courtyard = scene.nodes[0].primitives[1].to_trimesh(merge=False)
    assert courtyard.area == pytest.approx(2 * (900 - 100), rel=1e-3)  # roof and floor, minus the hole


def test_geojson_in_a_projected_crs_and_the_origin_from_lat_lon(tmp_path, write_geojson):
    from gis_helpers import feature

    src = write_geojson([feature(square(*BNG_ORIGIN, 10), height=20)], crs="urn:ogc:def:crs:EPSG::27700")
    lon, lat = Transformer.from_crs(27700, 4326, always_xy=True).transform(BNG_ORIGIN[0], BNG_ORIGIN[1])
    text = geojson_recipe(src).replace("scene: {name: t}", f"scene: {{name: t, location: {{lat: {lat}, lon: {lon}}}}}")
    scene, _ = run_recipe_text(tmp_path, text)
    roof = scene.nodes[0].primitives[1]
    corner = roof.vertices[np.argmin(roof.vertices[:, 0] + roof.vertices[:, 1])]
    assert corner[:2] == pytest.approx([0.0, 0.0], abs=0.01)  # the footprint's corner is the origin
    # Grid north is 1.5 degrees off true north here, so compare edge lengths, not extents.
    top = roof.vertices[: len(roof.vertices) // 2, :2].astype(float)
    edges = np.linalg.norm(np.roll(top, -1, axis=0) - top, axis=1)
    assert edges == pytest.approx([10.0] * 4, abs=0.01)
