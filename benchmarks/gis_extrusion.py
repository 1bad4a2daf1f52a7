"""Extrusion speed and a whole 100k-building recipe run, against trimesh in the same run.

    .venv/bin/python benchmarks/gis_extrusion.py [--sizes 10000 100000] [--peer-limit N]

Prints buildings/s for vcm's batched extrusion and for trimesh.creation.extrude_polygon
called per footprint (the peer), their ratio, and the time and peak memory of a whole
`vcm run` on a 100,000-building shapefile (read, reproject, repair, extrude, write GLB).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def random_footprints(n: int, seed: int = 0) -> list[np.ndarray]:
    """Star-shaped simple polygons of 5-20 vertices, 5-15 m across, scattered over 4 km."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        k = int(rng.integers(5, 21))
        angles = np.sort(rng.uniform(0, 2 * np.pi, k))
        radii = rng.uniform(5, 15, k)
        out.append(np.column_stack([np.cos(angles) * radii, np.sin(angles) * radii]) + rng.uniform(-2000, 2000, 2))
    return out


def bench_vcm(polys: list[np.ndarray]) -> float:
    from vcm_core.geometry.extrude import Footprints, extrude

    fp = Footprints.from_rings([[p] for p in polys])
    t0 = time.perf_counter()
    extrude(fp, np.zeros(len(polys)), np.full(len(polys), 10.0))
    return time.perf_counter() - t0


def bench_trimesh(polys: list[np.ndarray]) -> float:
    import shapely
    import trimesh

    t0 = time.perf_counter()
    for p in polys:
        trimesh.creation.extrude_polygon(shapely.Polygon(p), 10.0)
    return time.perf_counter() - t0


def write_shapefile(path: Path, n: int) -> None:
    import shapefile
    from pyproj import CRS

    with shapefile.Writer(str(path), shapeType=shapefile.POLYGON) as w:
        w.field("id", "N", 10)
        w.field("height", "N", 8, 2)
        rng = np.random.default_rng(1)
        for i, poly in enumerate(random_footprints(n, seed=2)):
            ring = poly + (385000.0, 6672000.0)  # Helsinki, ETRS-TM35FIN metres
            w.poly([ring[::-1].tolist()])  # shapefile exteriors run clockwise
            w.record(i, float(rng.uniform(3, 60)))
    path.with_suffix(".prj").write_text(CRS.from_epsg(3067).to_wkt("WKT1_ESRI"))


def whole_run(n: int) -> tuple[float, float, int]:
    with tempfile.TemporaryDirectory() as tmp:
        shp = Path(tmp) / "city.shp"
        write_shapefile(shp, n)
        recipe = Path(tmp) / "city.yaml"
        recipe.write_text(f"vcm: 1\nscene: {{name: bench}}\nsteps:\n  - use: gis.buildings\n"
                          f"    with: {{source: {shp}}}\noutputs:\n  - {{format: glb, path: city.glb}}\n")
        code = ("import resource, sys, time; from vcm_core.cli import main; t = time.perf_counter(); "
                f"rc = main(['run', {str(recipe)!r}]); "
                "print('ELAPSED', time.perf_counter() - t, file=sys.stderr); "
                "print('MAXRSS', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr); sys.exit(rc)")
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
        lines = dict(line.split(" ", 1) for line in done.stderr.splitlines() if line.startswith(("ELAPSED", "MAXRSS")))
        size = (Path(tmp) / "city.glb").stat().st_size
        return float(lines["ELAPSED"]), int(lines["MAXRSS"]) / 1024.0, size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000])
    parser.add_argument("--peer-limit", type=int, default=None,
                        help="time trimesh on at most this many footprints (it is slow)")
    parser.add_argument("--whole", type=int, default=100_000, help="buildings in the whole-run test (0: skip)")
    args = parser.parse_args()

    print(f"{'footprints':>10} {'vcm bldg/s':>12} {'trimesh bldg/s':>15} {'ratio':>7}")
    for n in args.sizes:
        polys = random_footprints(n)
        bench_vcm(polys[:1000])  # warm-up
        t_vcm = bench_vcm(polys)
        peer = polys[: args.peer_limit] if args.peer_limit else polys
        t_peer = bench_trimesh(peer)
        vcm_rate, peer_rate = n / t_vcm, len(peer) / t_peer
        print(f"{n:>10} {vcm_rate:>12,.0f} {peer_rate:>15,.0f} {vcm_rate / peer_rate:>6.1f}x", flush=True)
    if args.whole:
        seconds, peak_mb, size = whole_run(args.whole)
        print(f"whole recipe run, {args.whole:,} buildings (read shapefile, reproject, repair, extrude, write GLB): "
              f"{seconds:.2f} s, peak RSS {peak_mb:,.0f} MB, GLB {size / 1e6:.1f} MB")


if __name__ == "__main__":
    main()
