"""The Environment Maker: the sun against pvlib's SPA, and the cost of shadows, fog and
clouds in a picture against a plain render, in the same run.

    .venv/bin/python benchmarks/environment.py [--timestamps 1000000] [--city 100000] [--repeat 3]

Solar position: the largest error in azimuth and elevation against pvlib's SPA
(``spa_python``, numpy) over a year at six places from the equator to both polar
regions (full and interpolated SPA), and the time for ``--timestamps`` timestamps: vcm's full SPA, vcm with the
hourly grid of time-only terms (the default from 20,000 timestamps), and pvlib.

Render: one 1600 x 1000 picture of the default city (its recipe's steps; needs
``recipes/data/helsinki.osm.pbf``) and of ``--city`` box buildings, plain (no shadow,
no fog, no sky dome) and with everything (shadows, exponential fog, a cloud dome),
taken in turn ``--repeat`` times; the medians and their ratio.
"""

from __future__ import annotations

import argparse
import dataclasses
import io
import statistics
import time
from pathlib import Path

import numpy as np
from cities import box_city

from vcm_core.export.png import Renderer, RenderOptions
from vcm_core.scene import Atmosphere, Fog, Scene
from vcm_environment.solar import delta_t_seconds, solar_position

ROOT = Path(__file__).resolve().parents[1]
PLACES = [(60.17, 24.94), (78.22, 15.65), (-33.92, 18.42), (0.18, -78.47), (-77.85, 166.67), (35.68, 139.69)]


def median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def solar(timestamps: int, repeat: int) -> None:
    import pandas as pd
    import pvlib

    # Off the hour, so that the interpolated path is measured between its grid's nodes.
    times = pd.date_range("2026-01-01 00:07", "2027-01-01", freq="37min", tz="UTC")
    unix = np.array([t.timestamp() for t in times])
    dt = delta_t_seconds(2026)
    worst_el = worst_az = 0.0
    for lat, lon in PLACES:
        ref = pvlib.solarposition.spa_python(times, lat, lon, delta_t=dt, how="numpy")
        for interpolate in (False, True):
            ours = solar_position(unix, lat, lon, delta_t=dt, interpolate=interpolate)
            worst_el = max(worst_el, float(np.abs(ours.elevation_deg - ref["apparent_elevation"].to_numpy()).max()))
            az = (ours.azimuth_deg - ref["azimuth"].to_numpy() + 180.0) % 360.0 - 180.0
            worst_az = max(worst_az, float(np.abs(az).max()))
    print(f"solar position against pvlib {pvlib.__version__} SPA, a year every 37 min at {len(PLACES)} places: "
          f"largest error {worst_az:.1e} deg azimuth, {worst_el:.1e} deg elevation")

    many = 1.77e9 + np.arange(timestamps) * 31.5  # a year, every 31.5 s
    index = pd.to_datetime(many, unit="s", utc=True)
    full = median_time(lambda: solar_position(many, 60.17, 24.94, delta_t=dt, interpolate=False), repeat)
    grid = median_time(lambda: solar_position(many, 60.17, 24.94, delta_t=dt), repeat)
    peer = median_time(lambda: pvlib.solarposition.spa_python(index, 60.17, 24.94, delta_t=dt, how="numpy"), repeat)
    print(f"{timestamps:,} timestamps: vcm {grid:.2f} s (full SPA {full:.2f} s), pvlib {peer:.2f} s: "
          f"pvlib takes {peer / grid:.1f}x vcm's time ({peer / full:.1f}x the full SPA's)")


def default_city() -> Scene:
    from vcm_core.recipe.load import load_recipe
    from vcm_core.registry import Registry
    from vcm_core.run import run_recipe

    registry = Registry()
    recipe = load_recipe(ROOT / "recipes" / "default.yaml", registry, [])
    recipe.outputs = []
    scene, _ = run_recipe(recipe, registry, stream=io.StringIO())
    return scene


def with_environment(scene: Scene) -> Scene:
    """The scene under the default recipe's sun with fog and a cloud dome added."""
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_environment.sky import Sky

    lit = dataclasses.replace(scene, nodes=[n for n in scene.nodes if n.kind != "sky"], extras=dict(scene.extras))
    run_step(Sky(date="2026-06-21", time="10:00", timezone="Europe/Helsinki", fog={"density": 0.0002},
                 clouds={"cover": 0.3, "quality": 4}), lit, StepContext(label="sky", base_dir=ROOT, tty=False))
    return lit


def plain(scene: Scene) -> Scene:
    return dataclasses.replace(scene, nodes=[n for n in scene.nodes if n.kind != "sky"], atmosphere=Atmosphere())


def render_ratio(label: str, scene: Scene, repeat: int) -> None:
    full_scene, plain_scene = with_environment(scene), plain(scene)
    assert isinstance(full_scene.atmosphere.fog, Fog)
    plain_times, full_times = [], []
    for _ in range(repeat):  # in turn, so that the machine's drift touches both alike
        t0 = time.perf_counter()
        Renderer(plain_scene, RenderOptions(shadows=False)).render()
        plain_times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        Renderer(full_scene, RenderOptions(shadows=True)).render()
        full_times.append(time.perf_counter() - t0)
    p, f = statistics.median(plain_times), statistics.median(full_times)
    triangles = sum(n.triangle_count for n in plain_scene.nodes)
    print(f"render 1600x1000, {label} ({triangles:,} triangles): plain {p:.2f} s, with shadows, fog and clouds "
          f"{f:.2f} s: {f / p:.2f}x the plain render")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timestamps", type=int, default=1_000_000)
    parser.add_argument("--city", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    solar(args.timestamps, args.repeat)
    if (ROOT / "recipes" / "data" / "helsinki.osm.pbf").exists():
        render_ratio("the default city", default_city(), args.repeat)
    else:
        print("render: the default city skipped (run scripts/setup.sh to fetch recipes/data/helsinki.osm.pbf)")
    if args.city:
        render_ratio(f"{args.city:,} box buildings", box_city(args.city), args.repeat)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
