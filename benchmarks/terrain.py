"""Terrain meshing against pymartini (RTIN) at the same error, on the same height field.

    .venv/bin/python benchmarks/terrain.py [--size 4097] [--error 1.0] [--repeat 3]

The height field is the Rocky Mountain National Park DEM from ``../shared/data``
resampled (bicubic) to ``--size`` × ``--size`` samples at 1 m spacing, so that its
relief (2,281-4,261 m) becomes steep, detailed ground, or, where the data is absent,
OpenSimplex hills. vcm's mesher is ``vcm_terrain.meshing.error_bounded`` (pydelatin);
the peer is pymartini (Mapbox's Martini, RTIN), which needs a 2^k + 1 grid. Both are
asked for ``--error`` metres; the maximum error of each mesh is then measured against
every sample. Times are medians of ``--repeat`` runs, one core each.
"""

from __future__ import annotations

import argparse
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


def vcm(heights: np.ndarray, error: float):
    from vcm_terrain.heights import HeightGrid
    from vcm_terrain.meshing import error_bounded

    return error_bounded(HeightGrid(heights.astype(np.float64), 0.0, 0.0, 1.0), error)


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
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    heights = height_field(args.size)
    print(f"{args.size} x {args.size} samples, {heights.min():.0f}-{heights.max():.0f} m, error {args.error} m\n")
    print("| mesher | triangles | measured max error (m) | time (median) |\n| --- | --- | --- | --- |")
    for name, run in (("vcm (pydelatin)", vcm), ("pymartini (RTIN)", martini)):
        times, mesh = [], None
        for _ in range(args.repeat):
            t = time.perf_counter()
            try:
                mesh = run(heights, args.error)
            except ImportError as exc:
                print(f"| {name} | not installed ({exc}) | | |")
                break
            times.append(time.perf_counter() - t)
        if mesh is None or not times:
            continue
        rc, faces = mesh
        print(f"| {name} | {len(faces):,} | {max_error(heights, rc, faces):.3f} | {statistics.median(times):.2f} s |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
