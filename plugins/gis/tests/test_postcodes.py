"""Postcodes, offline: OS Code-Point Open, and a source's own addr:postcode tags."""

from __future__ import annotations

import pytest
from gis_helpers import geojson_recipe, run_recipe_text

from vcm_core.errors import LocationError
from vcm_core.testing.data import shared_file
from vcm_gis.postcodes import compact, lookup_codepoint, lookup_in_source, normalise_gb


@pytest.mark.parametrize("raw,norm", [("ec1a1bb", "EC1A 1BB"), (" EC1A   1bb ", "EC1A 1BB"),
                                      ("n11aa", "N1 1AA"), ("sw1a2aa", "SW1A 2AA")])
def test_normalisation(raw, norm):
    assert normalise_gb(raw) == norm and compact(raw) == norm.replace(" ", "")


@pytest.mark.shared
def test_codepoint_lookup():
    zip_path = shared_file("postcode/codepo_gb.zip")
    point = lookup_codepoint(zip_path, "ec1a 1bb")
    # The table gives EC1A 1BB at 531073 E, 182317 N on the British National Grid.
    from pyproj import Transformer

    lon, lat = Transformer.from_crs(27700, 4326, always_xy=True).transform(531073, 182317)
    assert point.lat == pytest.approx(lat, abs=1e-7) and point.lon == pytest.approx(lon, abs=1e-7)
    assert 51.4 < point.lat < 51.6 and -0.2 < point.lon < 0.0
    assert point.label == "EC1A 1BB"


@pytest.mark.shared
def test_codepoint_unknown_postcode_names_the_nearest():
    zip_path = shared_file("postcode/codepo_gb.zip")
    pattern = r"unknown postcode 'EC1A 1BX' in codepo_gb.zip; nearest valid: (EC\w+ \w+(, )?)+$"
    with pytest.raises(LocationError, match=pattern):
        lookup_codepoint(zip_path, "EC1A1BX")
    with pytest.raises(LocationError, match="'QQ' is not a postcode area"):
        lookup_codepoint(zip_path, "QQ1 1AA")


@pytest.mark.shared
def test_recipe_with_codepoint_postcode(tmp_path, write_geojson):
    from gis_helpers import feature, square, to_lonlat

    zip_path = shared_file("postcode/codepo_gb.zip")
    # A building at EC1A 1BB's grid reference, 531073 E 182317 N, and one 2 km away.
    src = write_geojson([feature(to_lonlat(square(531070.0, 182310.0, 12)), height=20),
                         feature(to_lonlat(square(533070.0, 182310.0, 12)), height=20)])
    text = geojson_recipe(src).replace(
        "scene: {name: t}",
        f"scene: {{name: t, location: {{postcode: ec1a1bb, gazetteer: {zip_path}, radius_m: 300}}}}")
    scene, _ = run_recipe_text(tmp_path, text)
    assert len(scene.nodes) == 1
    assert scene.frame.origin.label == "EC1A 1BB"


@pytest.mark.shared
def test_postcode_from_osm_addr_tags(tmp_path):
    pbf = shared_file("osm/Helsinki.osm.pbf")
    point = lookup_in_source(pbf, "00530")
    assert point.lat == pytest.approx(60.18, abs=0.02) and point.lon == pytest.approx(24.95, abs=0.02)
    with pytest.raises(LocationError, match=r"unknown postcode '00150' in Helsinki.osm.pbf; nearest valid: .*00130"):
        lookup_in_source(pbf, "00150")
    text = geojson_recipe(pbf).replace("scene: {name: t}",
                                       'scene: {name: t, location: {postcode: "00100", radius_m: 250}}')
    scene, _ = run_recipe_text(tmp_path, text)
    assert 0 < len(scene.nodes) < 400
