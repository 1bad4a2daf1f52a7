"""environment.sky: the sun against pvlib's SPA, daylight, sky, clouds, fog, night
lights, views, the time-lapse, and a validator-clean GLB."""

from __future__ import annotations

import dataclasses
import io
import json
import math
from datetime import date, datetime, timezone
from pathlib import Path
from zoneinfo import ZoneInfo

import numpy as np
import pandas as pd
import pvlib
import pytest

from vcm_core.recipe.load import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.scene import Sun
from vcm_core.testing import ExporterContract, GeneratorContract, recipe_error
from vcm_core.testing.gltf import assert_valid_gltf, read_glb
from vcm_environment.clouds import sky_texture
from vcm_environment.daylight import daylight, sun_colour, twilight_lux
from vcm_environment.night import WINDOW_CELLS, window_image
from vcm_environment.solar import SUNRISE_ALTITUDE_DEG, delta_t_seconds, solar_day, solar_position

#: Places from the equator to both polar circles and beyond (polar day and night).
PLACES = [(60.1716, 24.9443, 20.0), (78.22, 15.65, 10.0), (-33.92, 18.42, 5.0), (0.18, -78.47, 2850.0),
          (-77.85, 166.67, 30.0), (35.68, 139.69, 40.0)]


def _year(step_min: int) -> tuple[pd.DatetimeIndex, np.ndarray]:
    times = pd.date_range("2026-01-01", "2027-01-01", freq=f"{step_min}min", tz="UTC")
    return times, np.array([t.timestamp() for t in times])


def _angle_error(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs((a - b + 180.0) % 360.0 - 180.0)


@pytest.mark.parametrize("lat, lon, height", PLACES)
@pytest.mark.parametrize("interpolate", [False, True])
def test_the_sun_matches_pvlibs_spa_within_a_hundredth_of_a_degree_over_a_year(lat, lon, height, interpolate):
    times, unix = _year(53)
    dt = delta_t_seconds(2026)
    ref = pvlib.solarposition.spa_python(times, lat, lon, altitude=height, pressure=101325.0, temperature=12.0,
                                         delta_t=dt, how="numpy")
    ours = solar_position(unix, lat, lon, height, delta_t=dt, interpolate=interpolate)
    assert np.max(np.abs(ours.elevation_deg - ref["apparent_elevation"].to_numpy())) < 0.01
    assert np.max(_angle_error(ours.azimuth_deg, ref["azimuth"].to_numpy())) < 0.01
    if abs(lat) > 70:  # polar day and polar night both happen in the year
        assert (ours.elevation_deg > 0).any() and (ours.elevation_deg < 0).any()


def test_delta_t_is_todays():
    assert 68.0 < delta_t_seconds(2026) < 76.0
    assert delta_t_seconds(1975) == pytest.approx(45.45)


@pytest.mark.parametrize("place, zone", [(PLACES[0], "Europe/Helsinki"), (PLACES[2], "Africa/Johannesburg"),
                                         (PLACES[5], "Asia/Tokyo")])
def test_at_sunrise_and_sunset_pvlibs_sun_stands_at_the_sunrise_altitude(place, zone):
    lat, lon, height = place
    for day in (date(2026, 3, 20), date(2026, 6, 21), date(2026, 12, 21)):
        ours = solar_day(day, ZoneInfo(zone), lat, lon, height)
        moments = pd.DatetimeIndex([pd.Timestamp(ours.sunrise), pd.Timestamp(ours.sunset)])
        ref = pvlib.solarposition.spa_python(moments, lat, lon, altitude=height, delta_t=delta_t_seconds(2026))
        # pvlib's "elevation" is the geometric one, without refraction; the altitude changes
        # by about 0.25° a minute at these latitudes, so 0.01° is well under a minute.
        assert np.allclose(ref["elevation"].to_numpy(), SUNRISE_ALTITUDE_DEG, atol=0.01), (day, ref["elevation"])


@pytest.mark.parametrize("place, zone", [(PLACES[0], "Europe/Helsinki"), (PLACES[2], "Africa/Johannesburg")])
def test_sunrise_and_sunset_match_pvlibs_spa_sunrise_within_a_minute(place, zone):
    # (pvlib's SPA sunrise, which interpolates from 0h UT, drifts by over a minute far
    # east of Greenwich, as in Tokyo; the test above checks there instead.)
    lat, lon, height = place
    for day in (date(2026, 3, 20), date(2026, 6, 21), date(2026, 12, 21)):
        ours = solar_day(day, ZoneInfo(zone), lat, lon, height)
        local_day = pd.DatetimeIndex([pd.Timestamp(day.isoformat()).tz_localize(zone)])
        ref = pvlib.solarposition.sun_rise_set_transit_spa(local_day, lat, lon, delta_t=delta_t_seconds(2026))
        for key, value in (("sunrise", ours.sunrise), ("sunset", ours.sunset), ("transit", ours.noon)):
            expected = ref[key].iloc[0].to_pydatetime(warn=False)
            assert abs((expected - value).total_seconds()) < 60, (day, key)


def test_helsinkis_longest_day_and_svalbards_polar_day_and_night():
    helsinki = solar_day(date(2026, 6, 21), ZoneInfo("Europe/Helsinki"), 60.1716, 24.9443)
    assert helsinki.sunrise.strftime("%H:%M") in ("03:53", "03:54")
    assert helsinki.sunset.strftime("%H:%M") in ("22:50", "22:51")
    zone = ZoneInfo("Arctic/Longyearbyen")
    assert solar_day(date(2026, 6, 21), zone, 78.22, 15.65).polar == "day"
    winter = solar_day(date(2026, 12, 21), zone, 78.22, 15.65)
    assert winter.polar == "night" and winter.sunrise is None and winter.sunset is None


def test_daylight_grows_with_the_sun_and_reddens_near_the_horizon():
    lux = [daylight(e).sun_lux for e in (2, 10, 30, 60, 90)]
    assert lux == sorted(lux) and 70_000 < lux[-1] < 130_000
    noon = sun_colour(1.0)
    assert noon == pytest.approx((1.0, 1.0, 1.0))
    low = daylight(3.0).sun_color
    assert low[0] == 1.0 and low[0] > low[1] > low[2]
    assert daylight(-1.0).sun_lux == 0.0
    twilight = [twilight_lux(e) for e in (0, -3, -6, -12, -18)]
    assert twilight == sorted(twilight, reverse=True) and twilight[-1] < 0.001


def test_the_sky_texture_covers_the_share_of_sky_asked_for_and_is_seeded():
    from PIL import Image

    args = dict(cover=0.4, size_m=800.0, octaves=5, pixels=256)
    png, clouded = sky_texture((0.1, 0.2, 0.6), (0.7, 0.8, 0.9), (0.9, 0.9, 0.9), seed=3, **args)
    assert 0.25 < clouded < 0.45  # the horizon's haze hides a little
    assert png == sky_texture((0.1, 0.2, 0.6), (0.7, 0.8, 0.9), (0.9, 0.9, 0.9), seed=3, **args)[0]
    assert png != sky_texture((0.1, 0.2, 0.6), (0.7, 0.8, 0.9), (0.9, 0.9, 0.9), seed=4, **args)[0]
    clear = sky_texture((0.1, 0.2, 0.6), (0.7, 0.8, 0.9), (0.9, 0.9, 0.9), seed=3, **{**args, "cover": 0.0})
    assert clear[1] == 0.0
    assert Image.open(io.BytesIO(png)).size == (256, 256)


def test_the_window_image_lights_the_share_of_bays_asked_for():
    from PIL import Image

    image = np.asarray(Image.open(io.BytesIO(window_image(0.3, seed=1))).convert("L"))
    cells = image.reshape(WINDOW_CELLS, image.shape[0] // WINDOW_CELLS, WINDOW_CELLS, -1).max(axis=(1, 3))
    assert (cells > 0).mean() == pytest.approx(0.3, abs=0.06)


# -- the step in recipes ------------------------------------------------------------

BUILDINGS = """
  - use: building_creator.roofs
    with:
      footprints:
        - {name: tower, points: [[-10, -10], [10, -10], [10, 10], [-10, 10]], height_m: 26, levels: 8,
           roof_shape: flat}
        - {name: Old Hall, points: [[20, -5], [45, -5], [45, 15], [20, 15]], height_m: 14, levels: 3,
           roof_shape: gabled}
"""


def _recipe(tmp_path: Path, sky: str, outputs: str = "  - {format: glb, path: out.glb}\n") -> Path:
    path = tmp_path / "r.yaml"
    path.write_text("vcm: 1\nscene: {name: t, location: {lat: 60.1716, lon: 24.9443}}\nsteps:\n" + BUILDINGS
                    + sky + "outputs:\n" + outputs)
    return path


def _run(path: Path):
    registry = Registry()
    return run_recipe(load_recipe(path, registry, []), registry, stream=io.StringIO())


SUMMER_MORNING = """
  - use: environment.sky
    with:
      date: "2026-06-21"
      time: "09:30"
      timezone: Europe/Helsinki
      fog: {density: 0.002}
      clouds: {cover: 0.3, seed: 2}
      views:
        - {name: overview, kind: overview, azimuth_deg: 160}
        - {name: street, kind: street, place: Old Hall}
        - {name: around, kind: orbit, period_s: 20}
"""


def test_a_summer_morning_is_a_validator_clean_glb_with_sun_fog_sky_and_cameras(tmp_path):
    scene, report = _run(_recipe(tmp_path, SUMMER_MORNING))
    expected = solar_position(datetime(2026, 6, 21, 6, 30, tzinfo=timezone.utc).timestamp(), 60.1716, 24.9443)
    assert scene.sun.azimuth_deg == pytest.approx(float(expected.azimuth_deg[0]), abs=1e-5)
    assert scene.sun.elevation_deg == pytest.approx(float(expected.elevation_deg[0]), abs=1e-5)
    path = tmp_path / "out.glb"
    assert_valid_gltf(path)
    doc, _ = read_glb(path.read_bytes())
    light = doc["extensions"]["KHR_lights_punctual"]["lights"][0]
    assert light["name"] == "sun" and light["type"] == "directional"
    assert light["intensity"] == pytest.approx(3.0 * scene.atmosphere.sun_strength)  # a viewer's sun
    sun_node = next(n for n in doc["nodes"] if n.get("name") == "sun")
    assert 40_000 < sun_node["extras"]["illuminance_lux"] < 110_000  # lux, at 36°
    assert light["color"][0] == 1.0 and light["color"][2] < light["color"][0]  # warmer than noon
    extras = doc["scenes"][0]["extras"]["environment"]
    assert extras["fog"] == {"mode": "exponential", "color": extras["sky"]["horizon"], "density": 0.002}
    assert set(extras["sky"]) == {"zenith", "horizon", "lux"}
    cameras = {c["name"] for c in doc["cameras"]}
    assert cameras == {"overview", "street", "around"}
    orbit = [a for a in doc["animations"] if a["name"] == "orbit:around"]
    assert len(orbit) == 1 and {c["target"]["path"] for c in orbit[0]["channels"]} == {"translation", "rotation"}
    sky = [m for m in doc["materials"] if m["name"] == "sky"]
    assert sky and "KHR_materials_unlit" in sky[0]["extensions"]
    assert "baseColorTexture" in sky[0]["pbrMetallicRoughness"]
    facts = {label: f for label, f in report.facts.items() if "environment" in label}
    (sky_facts,) = facts.values()
    assert sky_facts["day"].startswith("sunrise 03:5") and "sunset 22:5" in sky_facts["day"]


def test_the_street_view_stands_outside_the_buildings_at_eye_height_looking_at_its_place(tmp_path):
    scene, _ = _run(_recipe(tmp_path, SUMMER_MORNING))
    street = next(c for c in scene.cameras if c.name == "street")
    assert street.position[2] == pytest.approx(1.7)
    hall_centre = (32.5, 5.0)
    bearing = math.degrees(math.atan2(hall_centre[0] - street.position[0], hall_centre[1] - street.position[1]))
    looks = math.degrees(math.atan2(street.target[0] - street.position[0], street.target[1] - street.position[1]))
    assert abs((bearing - looks + 180) % 360 - 180) < 1.0
    for node in scene.nodes:
        if node.kind == "building":
            v = np.concatenate([p.vertices for p in node.primitives])
            inside = (v[:, 0].min() <= street.position[0] <= v[:, 0].max()) and \
                (v[:, 1].min() <= street.position[1] <= v[:, 1].max())
            assert not inside, node.name


NIGHT = """
  - use: environment.sky
    with: {date: "2026-12-18", time: "21:00", timezone: Europe/Helsinki, windows: {share: 0.5, seed: 4}}
"""


def test_at_night_the_sun_is_gone_and_facades_have_lit_windows(tmp_path):
    scene, report = _run(_recipe(tmp_path, NIGHT, "  - {format: glb, path: out.glb}\n"
                                              "  - {format: png, path: out.png, with: {width: 320, height: 200}}\n"))
    assert scene.sun.elevation_deg < -30
    doc, _ = read_glb((tmp_path / "out.glb").read_bytes())
    assert_valid_gltf(tmp_path / "out.glb")
    lights = doc["extensions"]["KHR_lights_punctual"]["lights"]
    assert [light["name"] for light in lights] == ["sky"] and lights[0]["intensity"] < 0.01
    assert next(n for n in doc["nodes"] if n.get("name") == "sky")["extras"]["illuminance_lux"] < 0.01
    lit = [m for m in doc["materials"] if "emissiveTexture" in m]
    assert lit, "no facade material got windows"
    transform = lit[0]["emissiveTexture"]["extensions"]["KHR_texture_transform"]
    assert transform["scale"] == [1.0 / WINDOW_CELLS] * 2
    counts = dict(next(c for label, _, c, _ in report.entries if "environment" in label))
    assert counts["night.buildings_with_windows"] == 2
    from PIL import Image

    picture = np.asarray(Image.open(tmp_path / "out.png").convert("RGB")).astype(float)
    warm = (picture[..., 0] > 150) & (picture[..., 0] > picture[..., 2] + 30)
    assert warm.sum() > 20, "no lit window shows in the night picture"


def test_street_lamps_come_from_osm_at_night(tmp_path):
    osm = tmp_path / "lamps.osm"
    osm.write_text("<?xml version='1.0'?><osm version='0.6'>"
                   "<node id='1' lat='60.1717' lon='24.9444' version='1'><tag k='highway' v='street_lamp'/></node>"
                   "<node id='2' lat='60.1719' lon='24.9448' version='1'><tag k='highway' v='street_lamp'/></node>"
                   "<node id='3' lat='60.1719' lon='24.9449' version='1'><tag k='highway' v='crossing'/></node>"
                   "</osm>")
    sky = NIGHT.replace("windows: {share: 0.5, seed: 4}}", "street_lamps: lamps.osm}")
    scene, _ = _run(_recipe(tmp_path, sky))
    lamps = [n for n in scene.nodes if n.kind == "street_lamps"]
    assert len(lamps) == 1 and len(lamps[0].instances) == 2
    assert_valid_gltf(tmp_path / "out.glb")


def test_the_same_recipe_gives_the_same_bytes(tmp_path):
    path = _recipe(tmp_path, SUMMER_MORNING)
    _run(path)
    first = (tmp_path / "out.glb").read_bytes()
    _run(path)
    assert (tmp_path / "out.glb").read_bytes() == first


def test_a_days_time_lapse_is_a_gif_with_the_suns_position_for_each_frame(tmp_path):
    from PIL import Image

    sky = """
  - use: environment.sky
    with: {date: "2026-06-21", timezone: Europe/Helsinki, frames: {start: "06:00", end: "18:00", every_min: 240}}
"""
    scene, report = _run(_recipe(tmp_path, sky, "  - {format: gif, path: day.gif, with: {width: 200, height: 120}}\n"))
    gif = Image.open(tmp_path / "day.gif")
    assert gif.n_frames == 4
    frames = next(f for label, f in report.facts.items() if "environment" in label)["frames"]
    assert len(frames) == 4 and frames[0].startswith("06:00 azimuth")
    azimuths = [float(line.split("azimuth")[1].split("°")[0]) for line in frames]
    assert azimuths == sorted(azimuths)  # the sun goes round from east to west
    assert "frames" in report.format()


def test_a_gif_without_frames_is_refused_before_anything_is_written(tmp_path):
    from vcm_core.errors import VcmError

    sky = '\n  - use: environment.sky\n    with: {date: "2026-06-21"}\n'
    with pytest.raises(VcmError, match="needs an environment.sky step with frames"):
        _run(_recipe(tmp_path, sky, "  - {format: gif, path: day.gif}\n"))
    assert not (tmp_path / "day.gif").exists()


@pytest.mark.parametrize("options, message", [
    ('{date: "2026-13-01"}', "is not a date YYYY-MM-DD"),
    ('{date: "2026-06-21", time: "25:00"}', "is not a time HH:MM"),
    ('{date: "2026-06-21", timezone: Europe/Helsinky}', "did you mean Europe/Helsinki"),
    ('{date: "2026-06-21", fog: {color: blue}}', "is not a #rrggbb colour"),
    ('{time: "12:00"}', "date"),
])
def test_bad_options_are_named_with_the_recipes_line(tmp_path, options, message):
    error = recipe_error(tmp_path, f"- use: environment.sky\n  with: {options}")
    assert "r.yaml:5" in error and message in error


def test_an_unknown_place_names_the_ones_it_nearly_matches(tmp_path):
    from vcm_core.errors import VcmError

    sky = '\n  - use: environment.sky\n    with:\n      date: "2026-06-21"\n' \
          '      views: [{name: s, kind: street, place: Old Hal}]\n'
    with pytest.raises(VcmError, match="did you mean 'Old Hall'"):
        _run(_recipe(tmp_path, sky))


def test_a_named_camera_is_rendered(tmp_path):
    from PIL import Image

    outputs = ("  - {format: png, path: a.png, with: {width: 160, height: 100, camera: street}}\n"
               "  - {format: png, path: b.png, with: {width: 160, height: 100}}\n")
    _run(_recipe(tmp_path, SUMMER_MORNING, outputs))
    a = np.asarray(Image.open(tmp_path / "a.png"))
    b = np.asarray(Image.open(tmp_path / "b.png"))
    assert a.shape == b.shape and not np.array_equal(a, b)
    with pytest.raises(Exception, match="not a camera of the scene"):
        _run(_recipe(tmp_path, SUMMER_MORNING, "  - {format: png, path: c.png, with: {camera: nowhere}}\n"))
    assert not (tmp_path / "c.png").exists()


class TestSkyContract(GeneratorContract):
    component = "environment.sky"
    closed_solids = False  # a dome, seen from inside
    location = (60.17, 24.94)

    def valid_params(self, tmp_path):
        return {"date": "2026-06-21", "time": "09:00", "timezone": "Europe/Helsinki", "clouds": {"cover": 0.3}}


class TestGifContract(ExporterContract):
    component = "environment.gif"

    def valid_params(self, tmp_path):
        return {"width": 96, "height": 64}

    def make_scene(self, tmp_path):
        from vcm_core.testing.contracts import sample_scene
        from vcm_environment.sky import FRAMES_KEY

        scene = sample_scene()
        sun = dataclasses.asdict(Sun(azimuth_deg=180.0, elevation_deg=50.0, intensity_lux=2.7))
        sky = {"sky_zenith": (0.2, 0.3, 0.6), "sky_horizon": (0.7, 0.8, 0.9), "sun_strength": 0.9, "sky_strength": 1.0,
               "sky_lux": 10000.0}
        frame = {"time": "2026-06-21T12:00:00+03:00", "sun": sun, "sky": sky}
        scene.extras[FRAMES_KEY] = [frame, {**frame, "sun": {**sun, "azimuth_deg": 200.0}}]
        return scene

    def check_file(self, path):
        from PIL import Image

        assert Image.open(path).n_frames == 2


def test_extras_are_json(tmp_path):
    scene, _ = _run(_recipe(tmp_path, SUMMER_MORNING))
    json.dumps(scene.atmosphere.describe())


def test_a_night_city_in_the_merged_layout_keeps_its_windows_and_validates(tmp_path):
    _run(_recipe(tmp_path, NIGHT.replace("seed: 4}}", "seed: 4}, clouds: {cover: 0.2, quality: 2}}"),
                 "  - {format: glb, path: out.glb, with: {layout: merged}}\n"))
    assert_valid_gltf(tmp_path / "out.glb")
    doc, _ = read_glb((tmp_path / "out.glb").read_bytes())
    lit = {i for i, m in enumerate(doc["materials"]) if "emissiveTexture" in m}
    tiles = [n for n in doc["nodes"] if n.get("name", "").startswith("tile_")]
    prims = [p for n in tiles for p in doc["meshes"][n["mesh"]]["primitives"] if p.get("material") in lit]
    assert prims and all("TEXCOORD_0" in p["attributes"] for p in prims)
    assert any(n.get("name") == "sky" for n in doc["nodes"])
