"""Terrain meshing against pydelatin and pymartini at the same error, on the same height field.

    .venv/bin/python benchmarks/terrain.py [--size 4097] [--error 1.0] [--repeat 5]

The height field is the Rocky Mountain National Park DEM from ``../shared/data``
resampled (bicubic) to ``--size`` × ``--size`` samples at 1 m spacing, so that its
relief (2,281-4,261 m) becomes steep, detailed ground, or, where the data is absent,
OpenSimplex hills. vcm's mesher is ``vcm_terrain.meshing.error_bounded`` (greedy
insertion in tiles, on every core, and on one); the peers are pydelatin (the same
greedy insertion, Garland and Heckbert's, in C++ on one core) and pymartini (Mapbox's
Martini, RTIN, which needs a 2^k + 1 grid). All are asked for ``--error`` metres; the
maximum error of each mesh is then measured against every sample. The meshers take
turns, ``--repeat`` rounds; times are medians, and the ratio to pydelatin is the median
of each round's own pair. vcm's compiled code is loaded (or compiled) once before.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def height_field(size: int) -> np.ndarray:
    from vcm_core.testing.data import shared_data_dir

    shared = shared_data_dir()
    dem = shared / "dem" / "rmnp-dem.tif" if shared else None
    if dem is not None and dem.exists():
        import rasterio
        from rasterio.enums import Resampling

        with rasterio.open(dem) as src:
            return src.read(1, out_shape=(size, size), resampling=Resampling.cubic).astype(np.float32)
    from opensimplex import OpenSimplex

    print("no ../shared/data: OpenSimplex hills instead of the DEM", file=sys.stderr)
    axis = np.arange(size) / 300.0
    return (200.0 * np.array(OpenSimplex(0).noise2array(axis, axis))).astype(np.float32)


def max_error(heights: np.ndarray, rc: np.ndarray, faces: np.ndarray) -> float:
    """The largest difference between the mesh and any sample (barycentric per triangle)."""
    from matplotlib.tri import LinearTriInterpolator, Triangulation

    z = heights[np.round(rc[:, 0]).astype(int), np.round(rc[:, 1]).astype(int)]
    interp = LinearTriInterpolator(Triangulation(rc[:, 1], rc[:, 0], faces), z)
    worst = 0.0
    rows = heights.shape[0]
    cols = np.arange(heights.shape[1])
    for start in range(0, rows, 512):  # in bands, to bound memory
        rr, cc = np.meshgrid(np.arange(start, min(rows, start + 512)), cols, indexing="ij")
        worst = max(worst, float(np.nanmax(np.abs(np.asarray(interp(cc, rr)) - heights[start:start + 512]))))
    return worst


def vcm(heights: np.ndarray, error: float, workers: int | None = None):
    from vcm_terrain.heights import HeightGrid
    from vcm_terrain.meshing import error_bounded

    return error_bounded(HeightGrid(heights.astype(np.float64), 0.0, 0.0, 1.0), error, workers=workers)


def delatin(heights: np.ndarray, error: float):
    from pydelatin import Delatin

    rows, cols = heights.shape
    tin = Delatin(heights.astype(np.float32), width=cols, height=rows, max_error=error)
    xyz = np.asarray(tin.vertices, dtype=np.float64)  # x = col, y = rows - 1 - row
    return np.column_stack([(rows - 1) - xyz[:, 1], xyz[:, 0]]), np.asarray(tin.triangles, dtype=np.int64)


def martini(heights: np.ndarray, error: float):
    from pymartini import Martini

    tile = Martini(heights.shape[0]).create_tile(heights)
    vertices, triangles = tile.get_mesh(error)
    xy = np.asarray(vertices, dtype=np.float64).reshape(-1, 2)  # (x = col, y = row)
    return np.column_stack([xy[:, 1], xy[:, 0]]), np.asarray(triangles, dtype=np.int64).reshape(-1, 3)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=4097, help="samples a side (2^k + 1 for pymartini)")
    parser.add_argument("--error", type=float, default=1.0, help="the error bound (m)")
    parser.add_argument("--repeat", type=int, default=5, help="rounds, each mesher once a round")
    args = parser.parse_args()
    heights = height_field(args.size)
    cores = os.cpu_count() or 1
    t = time.perf_counter()
    vcm(heights[:65, :65].copy(), args.error)
    print(f"{args.size} x {args.size} samples, {heights.min():.0f}-{heights.max():.0f} m, error {args.error} m; "
          f"{cores} cores; vcm's compiled mesher loaded in {time.perf_counter() - t:.2f} s\n")
    meshers = {f"vcm ({cores} threads)": lambda: vcm(heights, args.error),
               "vcm (1 thread)": lambda: vcm(heights, args.error, workers=1),
               "pydelatin": lambda: delatin(heights, args.error),
               "pymartini (RTIN)": lambda: martini(heights, args.error)}
    times: dict[str, list[float]] = {name: [] for name in meshers}
    meshes: dict[str, tuple] = {}
    missing: set[str] = set()
    for _ in range(args.repeat):
        for name, run in meshers.items():
            if name in missing:
                continue
            t = time.perf_counter()
            try:
                meshes[name] = run()
            except ImportError as exc:
                print(f"{name}: not installed ({exc})", file=sys.stderr)
                missing.add(name)
                continue
            times[name].append(time.perf_counter() - t)
    print("| mesher | triangles | measured max error (m) | time (median) | time / pydelatin's |\n"
          "| --- | --- | --- | --- | --- |")
    peer = times["pydelatin"]
    for name, took in times.items():
        if not took:
            continue
        rc, faces = meshes[name]
        ratio = f"{statistics.median(a / b for a, b in zip(took, peer)):.2f}" if peer else ""
        print(f"| {name} | {len(faces):,} | {max_error(heights, rc, faces):.3f} | "
              f"{statistics.median(took):.2f} s ({min(took):.2f}-{max(took):.2f}) | {ratio} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
