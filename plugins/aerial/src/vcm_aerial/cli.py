"""``vcm aerial render``: an aerial GeoTIFF of a known city, with its answers beside it.

The image carries the sun and the view in its metadata (the DigitalGlobe/Maxar
IMD tags the step reads), and ``<name>.truth.geojson`` the footprints and heights
it was rendered from, in the image's CRS.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from vcm_core.cli_command import Command, number_in
from vcm_core.errors import VcmError

DEFAULT_DEST = Path("recipes/data/aerial_city.tif")
#: The steepest view rendered, as aerial.rooftops' view accepts (degrees off nadir).
MAX_OFF_NADIR_DEG = 60.0


def truth_path(dest: Path) -> Path:
    """Where the answers to the image ``dest`` are written: beside it."""
    return dest.with_suffix(".truth.geojson")


def render_sample(dest: Path, *, truth: Path | None = None, size_m: float = 500.0, count: int = 60, seed: int = 1,
                  gsd: float = 0.5, sun_azimuth_deg: float = 150.0, sun_elevation_deg: float = 40.0,
                  off_nadir_deg: float = 12.0, view_azimuth_deg: float = 100.0) -> tuple[Path, Path]:
    """Write the image and its truth (by default :func:`truth_path`); returns both paths."""
    from vcm_aerial.synthetic import CRS, ORIGIN, random_city, render, write_geotiff
    from vcm_aerial.viewing import Geometry

    geometry = Geometry(sun_azimuth_deg, sun_elevation_deg, off_nadir_deg, view_azimuth_deg)
    city = random_city(size_m, count, seed)
    image = render(city, geometry, gsd, seed=seed)
    tags = {"MEANSUNAZ": f"{sun_azimuth_deg:g}", "MEANSUNEL": f"{sun_elevation_deg:g}",
            "MEANOFFNADIRVIEWANGLE": f"{off_nadir_deg:g}", "MEANSATAZ": f"{view_azimuth_deg:g}"}
    dest.parent.mkdir(parents=True, exist_ok=True)
    write_geotiff(dest, image, gsd, CRS, ORIGIN, tags)
    features = []
    for i, b in enumerate(city.buildings):
        ring = [[round(x + ORIGIN[0], 3), round(y + ORIGIN[1], 3)] for x, y in b.footprint().exterior.coords]
        features.append({"type": "Feature", "id": f"b{i + 1}", "properties": {"height_m": round(b.height_m, 3)},
                         "geometry": {"type": "Polygon", "coordinates": [ring]}})
    truth = truth if truth is not None else truth_path(dest)
    truth.write_text(json.dumps({"type": "FeatureCollection", "crs": {"type": "name", "properties": {
        "name": CRS}}, "features": features}) + "\n", encoding="utf-8")
    return dest, truth


def _configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("action", choices=["render"], help="render: an aerial image of a known city, with its truth")
    p.add_argument("--dest", type=Path, default=DEFAULT_DEST, help=f"the GeoTIFF to write (default {DEFAULT_DEST})")
    p.add_argument("--seed", type=number_in(int, 0), default=1, help="which city")
    p.add_argument("--off-nadir", type=number_in(float, 0.0, MAX_OFF_NADIR_DEG), default=12.0,
                   help=f"the sensor's angle from straight down (deg, 0 to {MAX_OFF_NADIR_DEG:g})")


def _run(args: argparse.Namespace) -> int:
    from vcm_core.atomic import destination_problem, is_stream, staged_outputs

    truth = truth_path(args.dest)
    problem = destination_problem(args.dest, ".tif") or destination_problem(truth, ".geojson")
    if problem is None and is_stream(args.dest):
        problem = "the answers are written beside the image, so name a file, not a stream"
    if problem is not None:
        raise VcmError(f"--dest {args.dest}: {problem}")
    try:
        with staged_outputs() as stage:  # the image and its answers appear together, or neither
            render_sample(stage(args.dest), truth=stage(truth), seed=args.seed, off_nadir_deg=args.off_nadir)
    except OSError as exc:  # rasterio's write errors are OSErrors too
        raise VcmError(f"--dest {args.dest}: cannot write it: {exc}") from None
    print(f"{args.dest}: a rendered city with its sun and view in the metadata; its answers in {truth}")
    return 0


COMMAND = Command("aerial", "aerial images: render writes one of a known city (GeoTIFF) with its answers",
                  _configure, _run)
