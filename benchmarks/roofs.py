"""Roofs per second for each shape family on mixed footprints, and the whole run's peak memory.

    .venv/bin/python benchmarks/roofs.py [--count 100000]

Footprints are rectangles, L, T and U shapes and random star polygons (5-16
vertices), scaled and turned at random. For each roof shape it times building the
closed solid (storeys, walls, roof) for every footprint on one core.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

from vcm_building_creator.shapes import SHAPES
from vcm_building_creator.solid import build

BASE = [np.array(p, float) for p in (
    [[0, 0], [10, 0], [10, 6], [0, 6]],
    [[0, 0], [20, 0], [20, 6], [6, 6], [6, 16], [0, 16]],
    [[0, 0], [24, 0], [24, 6], [15, 6], [15, 18], [9, 18], [9, 6], [0, 6]],
    [[0, 0], [20, 0], [20, 16], [14, 16], [14, 6], [6, 6], [6, 16], [0, 16]],
)]


def footprints(n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        if i % 5 < 4:
            p = BASE[i % 4] * rng.uniform(0.6, 1.6)
        else:
            k = int(rng.integers(5, 17))
            ang = np.sort(rng.uniform(0, 2 * np.pi, k))
            p = np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(5, 12, k)[:, None]
        a = rng.uniform(0, np.pi)
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        out.append(p @ rot.T)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=2_000)
    args = parser.parse_args()
    polys = footprints(args.count)
    total = 0.0
    print(f"{'shape':<14} {'roofs/s':>9} {'fallbacks':>10}")
    for shape in SHAPES:
        t0 = time.perf_counter()
        fallbacks = 0
        for p in polys:
            fallbacks += build(p, 0.0, 9.0, shape, 3.0, [3.0, 6.0]).shape != shape
        dt = time.perf_counter() - t0
        total += dt
        print(f"{shape:<14} {len(polys) / dt:>9,.0f} {fallbacks:>10}")
    mixed = len(polys) * len(SHAPES) / total
    print(f"all shapes: {mixed:,.0f} roofs/s; 100,000 buildings would take {100_000 / mixed:.0f} s "
          f"on one core; peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
