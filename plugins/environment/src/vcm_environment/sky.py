"""The recipe step ``environment.sky``: the real sun for the scene's place and a time,
its light and colour, the sky, clouds, fog, lights at night, and named views."""

from __future__ import annotations

import dataclasses
import re
from datetime import date, datetime, time, timedelta, timezone
from typing import Any, ClassVar
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError, available_timezones

import numpy as np

from vcm_core.colour import hex_to_linear, is_hex
from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.framing import frame_camera
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import Atmosphere, Fog, Scene, Sun
from vcm_environment import clouds, night, views
from vcm_environment.daylight import Daylight, daylight
from vcm_environment.solar import STANDARD_PRESSURE_HPA, STANDARD_TEMPERATURE_C, solar_day, solar_position

#: Material IDs this step adds (the sky dome, then three for street lamps).
SKY_MATERIAL = 90
LAMP_MATERIALS = 91
#: Lights at night come on with the sun this far below the horizon (civil dusk's middle).
LIGHTS_ON_BELOW_DEG = -3.0
#: The sky dome's radius: this many times the framed city's and the farthest camera's
#: distance, and no less than the minimum.
DOME_SCALE, DOME_MIN_RADIUS_M = 1.25, 600.0
#: The extras key holding a time-lapse's frames for the ``gif`` exporter: each frame's
#: ``time``, its ``sun`` (a :class:`Sun`'s fields) and its ``sky`` (the
#: :class:`Atmosphere`'s, but its fog, which the whole day shares).
FRAMES_KEY = "environment.frames"

FOG = Schema(
    mode=Param("choice", "exponential", "exponential: a surface d metres away keeps exp(-density d) of "
               "its colour; linear: all of it to start_m, none from end_m", choices=("exponential", "linear")),
    density=Param("float", 0.002, "exponential fog's density", unit="1/m", min=0, max=1),
    start_m=Param("float", 0.0, "linear fog: where it begins", unit="m", min=0),
    end_m=Param("float", 2000.0, "linear fog: where nothing is seen any more", unit="m", min=1),
    color=Param("str", "", "fog colour #rrggbb (default: the sky's horizon)"),
)
CLOUDS = Schema(
    cover=Param("float", 0.35, "share of the sky clouded (density)", min=0, max=1),
    size_m=Param("float", 900.0, "a cloud's typical width on its layer", unit="m", min=50, max=20_000),
    quality=Param("int", 5, "detail: octaves of the cloud noise (more: finer edges, and a larger texture "
                  "from 5)", min=1, max=8),
    seed=Param("int", 0, "seed of the cloud pattern", min=0),
)
WINDOWS = Schema(
    share=Param("float", 0.35, "share of window bays lit", min=0, max=1),
    seed=Param("int", 0, "seed of which windows are lit", min=0),
    storey_height_m=Param("float", 3.2, "storey height the bays follow on facades without texture "
                          "coordinates", unit="m", min=1, max=20),
    materials=Param("list", None, "facade material IDs (default: every material whose faces on "
                    "buildings are walls)", item=Param("int")),
)
FRAMES = Schema(
    start=Param("str", "05:00", "first frame, local time HH:MM"),
    end=Param("str", "22:00", "last frame at or before, local time HH:MM"),
    every_min=Param("float", 30.0, "minutes between frames", unit="min", min=1, max=720),
)

_TIME = re.compile(r"^([01]\d|2[0-3]):([0-5]\d)(?::([0-5]\d))?$")


def _clock(text: str) -> time | None:
    m = _TIME.match(text)
    return None if m is None else time(int(m.group(1)), int(m.group(2)), int(m.group(3) or 0))


class Sky(SceneGenerator):
    """The sun for the scene's place at a date, time and time zone (NREL SPA), as a glTF
    light with a clear-sky colour and strength; the sky's gradient, a cloud dome, fog,
    lit windows and street lamps at night, and named cameras."""

    name = "environment.sky"
    params: ClassVar[Schema] = Schema(
        date=Param("str", help="the day, YYYY-MM-DD; \"now\": the moment the recipe runs (then time is "
                   "ignored and the output changes from run to run)"),
        time=Param("str", "12:00", "local time HH:MM or HH:MM:SS"),
        timezone=Param("str", "UTC", "IANA time zone of date and time, e.g. Europe/Helsinki"),
        pressure_hpa=Param("float", STANDARD_PRESSURE_HPA, "air pressure, for refraction", unit="hPa",
                           min=0, max=1200),
        temperature_c=Param("float", STANDARD_TEMPERATURE_C, "air temperature, for refraction", unit="°C",
                            min=-90, max=60),
        fog=Param("mapping", None, "distance fog (in the scene extras; renders apply it)", fields=FOG),
        clouds=Param("mapping", None, "a sky dome with the sky's gradient and seeded clouds", fields=CLOUDS),
        lights=Param("choice", "auto", "lit windows and street lamps: auto (when the sun is 3° or more "
                     "below the horizon), on, off", choices=("auto", "on", "off")),
        windows=Param("mapping", {}, "lit windows at night", fields=WINDOWS),
        street_lamps=Param("path", None, "an OpenStreetMap file whose highway=street_lamp nodes light "
                           "the streets at night", must_exist=True),
        views=Param("list", [], "named cameras: overview, street or orbit", item=Param("mapping", fields=views.VIEW)),
        frames=Param("mapping", None, "a time-lapse of the day: the gif output renders one frame each "
                     "every_min from start to end", fields=FRAMES),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list[Issue]:
        issues = []
        if options["date"] != "now":
            try:
                date.fromisoformat(options["date"])
            except ValueError:
                issues.append(Issue(("date",), f"{options['date']!r} is not a date YYYY-MM-DD (or \"now\")"))
        if _clock(options["time"]) is None:
            issues.append(Issue(("time",), f"{options['time']!r} is not a time HH:MM or HH:MM:SS"))
        try:
            ZoneInfo(options["timezone"])
        except (ZoneInfoNotFoundError, ValueError):
            import difflib

            close = difflib.get_close_matches(options["timezone"], sorted(available_timezones()), n=3)
            issues.append(Issue(("timezone",), f"{options['timezone']!r} is not an IANA time zone",
                                hints=tuple(f"did you mean {c}?" for c in close)))
        fog = options.get("fog") or {}
        if fog.get("color") and not is_hex(fog["color"]):
            issues.append(Issue(("fog", "color"), f"{fog['color']!r} is not a #rrggbb colour"))
        if fog.get("mode") == "linear" and fog.get("end_m", 2000.0) <= fog.get("start_m", 0.0):
            issues.append(Issue(("fog", "end_m"), "linear fog must end beyond where it starts"))
        frames = options.get("frames")
        if frames:
            for key in ("start", "end"):
                if _clock(frames[key]) is None:
                    issues.append(Issue(("frames", key), f"{frames[key]!r} is not a time HH:MM"))
        names = [v["name"] for v in options["views"]]
        for i, name in enumerate(names):
            if name in names[:i]:
                issues.append(Issue(("views", i, "name"), f"a second view named {name!r}"))
        return issues

    def moment(self) -> datetime:
        """The configured moment, aware of its time zone."""
        o = self.options
        zone = ZoneInfo(o["timezone"])
        if o["date"] == "now":
            return datetime.now(timezone.utc).astimezone(zone)
        clock = _clock(o["time"])
        assert clock is not None
        return datetime.combine(date.fromisoformat(o["date"]), clock, tzinfo=zone)

    def light_at(self, scene: Scene, when: datetime) -> tuple[Sun, Daylight]:
        """The sun and the clear-sky light at ``when`` over the scene's origin."""
        assert scene.frame is not None
        o, origin = self.options, scene.frame.origin
        pos = solar_position(when.timestamp(), origin.lat, origin.lon, origin.height,
                             pressure_hpa=o["pressure_hpa"], temperature_c=o["temperature_c"])
        az, el = float(pos.azimuth_deg[0]), float(pos.elevation_deg[0])
        light = daylight(el, float(pos.distance_au[0]))
        return Sun(azimuth_deg=round(az, 6), elevation_deg=round(el, 6), intensity_lux=round(light.viewer_sun, 6),
                   color=light.sun_color, illuminance_lux=round(light.sun_lux, 3)), light

    def atmosphere(self, light: Daylight) -> Atmosphere:
        fog = None
        if self.options["fog"] is not None:
            f = self.options["fog"]
            colour = hex_to_linear(f["color"]) if f["color"] else light.sky_horizon
            fog = Fog(mode=f["mode"], color=colour, density=f["density"], start_m=f["start_m"], end_m=f["end_m"])
        return Atmosphere(sky_zenith=light.sky_zenith, sky_horizon=light.sky_horizon,
                          sun_strength=light.sun_strength, sky_strength=light.sky_strength,
                          sky_light=light.sky_light,
                          sky_lux=light.sky_lux, sky_intensity=light.viewer_sky, fog=fog)

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        if scene.frame is None:
            raise InputError(f"{self.name}: the sun's position needs the scene's place on Earth; give "
                             "scene.location {lat, lon} (or run a step that sets it from its data first)")
        o = self.options
        when = self.moment()
        scene.sun, light = self.light_at(scene, when)
        scene.atmosphere = self.atmosphere(light)
        origin = scene.frame.origin
        ctx.facts["time"] = when.isoformat()
        ctx.facts["sun"] = f"azimuth {scene.sun.azimuth_deg:.2f}°, elevation {scene.sun.elevation_deg:.2f}°, " \
                           f"{light.sun_lux:,.0f} lux direct, {light.sky_lux:,.1f} lux from the sky"
        day = solar_day(when.date(), when.tzinfo or timezone.utc, origin.lat, origin.lon, origin.height)
        ctx.facts["day"] = (f"polar {day.polar}" if day.polar else
                            f"sunrise {_hm(day.sunrise)}, solar noon {_hm(day.noon)}, sunset {_hm(day.sunset)}")
        lights_on = o["lights"] == "on" or (o["lights"] == "auto" and scene.sun.elevation_deg < LIGHTS_ON_BELOW_DEG)
        if lights_on:
            self._night(scene, ctx)
        for cam in views.cameras(scene, o["views"], self.name):
            scene.cameras.append(cam)
        ctx.count("cameras", len(o["views"]))
        if o["clouds"] is not None:
            self._clouds(scene, light, ctx)
        if o["frames"] is not None:
            self._frames(scene, when, ctx)

    def _clouds(self, scene: Scene, light: Daylight, ctx: StepContext) -> None:
        c = self.options["clouds"]
        centre, radius = views.framed_radius(scene)
        # Large enough to hold every camera, the default overview's too, so that each
        # sees the dome from inside, as a sky.
        eyes = [np.asarray(c.position) for c in scene.cameras] + [np.asarray(frame_camera(scene).position)]
        reach = max(float(np.linalg.norm(e - np.asarray(centre))) for e in eyes)
        radius = max(radius * DOME_SCALE, reach * DOME_SCALE, DOME_MIN_RADIUS_M)
        # Clouds are lit by the sun's colour by day and grey-blue at night.
        strength = max(light.sky_strength, 0.25)
        sun = light.sun_color if light.sun_lux > 0 else (0.5, 0.55, 0.7)
        cloud_colour = tuple(min(1.0, 0.9 * strength * (0.55 + 0.45 * s)) for s in sun)
        texture, clouded = clouds.sky_texture(light.sky_zenith, light.sky_horizon, cloud_colour,  # type: ignore[arg-type]
                                              cover=c["cover"], size_m=c["size_m"], octaves=c["quality"],
                                              seed=c["seed"], pixels=1024 if c["quality"] >= 5 else 512)
        clouds.add_sky_dome(scene, SKY_MATERIAL, radius, centre, texture, clouded)
        ctx.count("sky.cloud_cover_percent", int(round(clouded * 100)))

    def _night(self, scene: Scene, ctx: StepContext) -> None:
        w = self.options["windows"]
        materials = set(w["materials"]) if w["materials"] else night.facade_materials(scene)
        lit = night.light_windows(scene, materials, w["share"], w["seed"], w["storey_height_m"])
        ctx.count("night.buildings_with_windows", lit)
        if self.options["street_lamps"] is not None:
            points = night.osm_lamps(self.options["street_lamps"], scene, ctx)
            night.add_lamps(scene, points, LAMP_MATERIALS)
            ctx.count("night.street_lamps", len(points))

    def _frames(self, scene: Scene, when: datetime, ctx: StepContext) -> None:
        f = self.options["frames"]
        start, end = _clock(f["start"]), _clock(f["end"])
        assert start is not None and end is not None
        moment = datetime.combine(when.date(), start, tzinfo=when.tzinfo)
        last = datetime.combine(when.date(), end, tzinfo=when.tzinfo)
        frames, lines = [], []
        while moment <= last:
            sun, light = self.light_at(scene, moment)
            sky = {k: v for k, v in dataclasses.asdict(self.atmosphere(light)).items() if k != "fog"}
            frames.append({"time": moment.isoformat(), "sun": dataclasses.asdict(sun), "sky": sky})
            lines.append(f"{moment.strftime('%H:%M')} azimuth {sun.azimuth_deg:7.2f}°, elevation "
                         f"{sun.elevation_deg:6.2f}°")
            moment += timedelta(minutes=f["every_min"])
        scene.extras[FRAMES_KEY] = frames
        ctx.facts["frames"] = lines
        ctx.count("frames", len(frames))


def _hm(moment: datetime | None) -> str:
    return "-" if moment is None else moment.strftime("%H:%M:%S")
