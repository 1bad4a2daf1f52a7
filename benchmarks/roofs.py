"""Roofs per second for each shape family on mixed footprints, the straight skeleton against
CGAL's, and a whole tag-driven city run with its time and peak memory.

    .venv/bin/python benchmarks/roofs.py [--count 100000] [--city 100000]

Footprints are rectangles, L, T and U shapes and random star polygons (5-16
vertices), scaled and turned at random. For each roof shape it times building the
closed solid (storeys, walls, roof) for every footprint on one core.

The peer is CGAL's straight skeleton, compiled to WebAssembly in the npm package
``straight-skeleton`` (``npm install --no-save straight-skeleton@3.0.0`` in the
repository root), timed inside node on the same footprints in the same run.
``--city N`` writes an N-building shapefile whose ``roof:shape`` attributes mix the
shapes as tagged cities do (most untagged, which take the recipe's default) and
times ``vcm run`` on it: read, reproject, repair, extrude, roofs, GLB (``--layout
merged`` writes merged tiles with per-building feature IDs, the layout for real-time
viewers, instead of a node per building).
"""

from __future__ import annotations

import argparse
import json
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from vcm_building_creator.roofs import SHAPES as REGISTRY
from vcm_building_creator.solid import build

#: The paper's eight shapes (the mixed figure is theirs); the others are timed too.
PAPER = tuple(name for name, shape in REGISTRY.items() if shape.paper)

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


ROOT = Path(__file__).resolve().parents[1]
#: roof:shape values of the city run and their shares (None: untagged, the recipe's default)
CITY_TAGS = ((None, 0.55), ("gabled", 0.12), ("hipped", 0.1), ("flat", 0.08), ("skillion", 0.05),
             ("pyramidal", 0.03), ("mansard", 0.03), ("cross_gabled", 0.02), ("dome", 0.01), ("round", 0.01))


def _ccw(p: np.ndarray) -> np.ndarray:
    from vcm_gis.rings import signed_area

    return p if signed_area(p) > 0 else p[::-1]


def skeleton_vs_cgal(polys: list[np.ndarray]) -> None:
    from vcm_building_creator.skeleton import SkeletonError, straight_skeleton

    rings = [_ccw(p) for p in polys]
    if not rings:
        return
    for r in rings[:200]:
        straight_skeleton(r)
    t0 = time.perf_counter()
    failed = 0
    for r in rings:
        try:
            straight_skeleton(r)
        except SkeletonError:
            failed += 1
    ours = time.perf_counter() - t0
    print(f"straight skeleton, vcm:  {ours / len(rings) * 1e6:7.0f} us per footprint ({failed} failed)")
    node = shutil.which("node")
    if node is None or not (ROOT / "node_modules" / "straight-skeleton").exists():
        print("straight skeleton, CGAL: not measured (npm install --no-save straight-skeleton@3.0.0)")
        return
    done = subprocess.run([node, str(ROOT / "benchmarks" / "peers" / "cgal_skeleton.mjs")], cwd=ROOT,
                          input=json.dumps([r.tolist() for r in rings]), capture_output=True, text=True, check=True)
    peer = json.loads(done.stdout.strip().splitlines()[-1])
    print(f"straight skeleton, CGAL: {peer['seconds'] / len(rings) * 1e6:7.0f} us per footprint "
          f"({peer['failed']} failed; CGAL 5 in WebAssembly, npm straight-skeleton 3.0.0)")
    print(f"ratio: CGAL takes {peer['seconds'] / ours:,.0f}x vcm's time")


def write_city(path: Path, n: int) -> None:
    import shapefile
    from pyproj import CRS

    rng = np.random.default_rng(3)
    tags = [t for t, _ in CITY_TAGS]
    shares = np.array([w for _, w in CITY_TAGS])
    picks = rng.choice(len(tags), size=n, p=shares / shares.sum())
    with shapefile.Writer(str(path), shapeType=shapefile.POLYGON) as w:
        w.field("id", "N", 10)
        w.field("height", "N", 8, 2)
        w.field("roof:shape", "C", 16)  # OSM's tag name fits a dBASE field name
        for i, poly in enumerate(footprints(n, seed=4)):
            ring = _ccw(poly) + (385000.0 + (i % 300) * 40.0, 6672000.0 + (i // 300) * 40.0)
            w.poly([ring[::-1].tolist()])  # shapefile exteriors run clockwise
            w.record(i, float(rng.uniform(6, 40)), tags[picks[i]] or "")
    path.with_suffix(".prj").write_text(CRS.from_epsg(3067).to_wkt("WKT1_ESRI"))


def city_run(n: int, layout: str = "nodes") -> None:
    with tempfile.TemporaryDirectory() as tmp:
        shp = Path(tmp) / "city.shp"
        write_city(shp, n)
        recipe = Path(tmp) / "city.yaml"
        recipe.write_text(
            "vcm: 1\nscene: {name: bench}\nsteps:\n"
            f"  - use: gis.buildings\n    with: {{source: {shp}}}\n"
            "  - use: building_creator.roofs\n    with: {default_shape: gabled}\n"
            f"outputs:\n  - {{format: glb, path: city.glb, with: {{layout: {layout}}}}}\n")
        code = ("import resource, sys, time; from vcm_core.cli import main; t = time.perf_counter(); "
                f"rc = main(['run', {str(recipe)!r}]); "
                "print('ELAPSED', time.perf_counter() - t, file=sys.stderr); "
                "print('MAXRSS', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr); sys.exit(rc)")
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
        if done.returncode != 0:
            print(done.stderr[-3000:])
            raise SystemExit(done.returncode)
        lines = dict(line.split(" ", 1) for line in done.stderr.splitlines() if line.startswith(("ELAPSED", "MAXRSS")))
        report = (done.stdout + done.stderr).splitlines()
        steps = [line.strip() for line in report if line.strip().startswith(("gis.buildings", "building_creator.roofs",
                                                                             "glb ->"))]
        size = (Path(tmp) / "city.glb").stat().st_size
    print(f"whole city run, {n:,} buildings with tag-driven roofs (read shapefile, reproject, repair, extrude, "
          f"roofs, write GLB, {layout} layout): {float(lines['ELAPSED']):.1f} s, "
          f"peak RSS {int(lines['MAXRSS']) / 1024:,.0f} MB, GLB {size / 1e6:.0f} MB (goal: 30 s, 3 GB)")
    for line in steps:
        print(f"  {line}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=2_000)
    parser.add_argument("--city", type=int, default=0, help="buildings in the whole-city run (0: skip)")
    parser.add_argument("--layout", choices=("nodes", "merged"), default="nodes",
                        help="the city GLB's layout: a node per building, or merged tiles (real-time use)")
    parser.add_argument("--peer-count", type=int, default=2_000,
                        help="footprints for the skeleton comparison (CGAL takes about 14 ms each)")
    args = parser.parse_args()
    polys = footprints(args.count)
    total = 0.0
    print(f"{'shape':<14} {'roofs/s':>9} {'fallbacks':>10}")
    for shape in REGISTRY:
        t0 = time.perf_counter()
        fallbacks = 0
        for p in polys:
            # Without UVs, as the step builds an untextured city.
            fallbacks += build(p, 0.0, 9.0, shape, 3.0, [3.0, 6.0], uvs=False).shape != shape
        dt = time.perf_counter() - t0
        if shape in PAPER:
            total += dt
        print(f"{shape:<14} {len(polys) / dt:>9,.0f} {fallbacks:>10}")
    mixed = len(polys) * len(PAPER) / total
    print(f"the paper's eight shapes: {mixed:,.0f} roofs/s; 100,000 buildings would take {100_000 / mixed:.0f} s "
          f"on one core; peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    skeleton_vs_cgal(polys[: args.peer_count])
    if args.city:
        city_run(args.city, args.layout)


if __name__ == "__main__":
    main()
