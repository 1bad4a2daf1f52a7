"""Tiled regions on Dask: wall time on 1 and 2 workers, peak memory per worker, tiles/s.

    .venv/bin/python benchmarks/tiles.py [--buildings 1000000] [--also 100000] [--repeat 1]

- **Regions**: a synthetic shapefile of ``--buildings`` footprints in towns
  (``vcm_tiles.synthetic``), the same generator at ``--also`` buildings (to show that
  the memory per worker does not grow with the region), and the largest real
  sources in ``../shared/data``: the Helsinki OpenStreetMap extract and the
  Washington DC shapefile. Buildings are extruded with their heights
  (``gis.buildings``), tiled at ``max_buildings: 2000`` (100 for the real sources,
  which are small: a few thousand buildings).
- **Peers**: the ideal two-worker speed-up (2x) for the ratio of 1 to 2 workers, and a
  plain ``vcm run`` of the same recipe (one process, one GLB) for time and memory, up
  to ``--plain-limit`` buildings.
- Every run is a fresh process into a fresh folder; the figures are medians of
  ``--repeat`` runs. Peak memory per worker is the largest peak resident set of any
  worker process (Linux's ``VmHWM``), as each tile's summary records it; the
  planner's (the ``vcm tiles run`` process, which indexes every building) is shown
  apart.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VCM = str(Path(sys.executable).with_name("vcm"))

RECIPE = """\
vcm: 1
scene: {{name: {name}}}
tiling: {{max_buildings: {max_buildings}, margin_m: 30}}
steps:
  - use: gis.buildings
    with: {{source: {source}{extra}}}
"""


def recipe(folder: Path, name: str, source: Path, extra: str = "", max_buildings: int = 2000) -> Path:
    path = folder / f"{name}.yaml"
    path.write_text(RECIPE.format(name=name, source=source, extra=extra, max_buildings=max_buildings))
    return path


def plain_recipe(folder: Path, tiled: Path) -> Path:
    """The same recipe run whole, writing one GLB."""
    path = tiled.with_name(tiled.stem + "-plain.yaml")
    text = "".join(line for line in tiled.read_text().splitlines(keepends=True) if not line.startswith("tiling:"))
    path.write_text(text + "outputs:\n  - {format: glb, path: plain.glb, with: {layout: merged}}\n")
    return path


def child_peak_mb(argv: list[str]) -> tuple[float, float, str]:
    """Run ``argv`` in a wrapper process; its wall time, its peak RSS (MB) and stdout."""
    wrapper = ("import resource, subprocess, sys, time\n"
               "t = time.perf_counter()\n"
               "done = subprocess.run(sys.argv[1:], capture_output=True, text=True)\n"
               "sys.stderr.write(done.stderr[-4000:] if done.returncode else '')\n"
               "print(time.perf_counter() - t)\n"
               "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024)\n"
               "print(done.returncode)\n"
               "sys.stdout.write(done.stdout)\n")
    done = subprocess.run([sys.executable, "-c", wrapper, *argv], capture_output=True, text=True, check=True)
    lines = done.stdout.splitlines()
    if int(lines[2]) != 0:
        raise SystemExit(f"{' '.join(argv)} failed:\n{done.stderr}")
    return float(lines[0]), float(lines[1]), "\n".join(lines[3:])


def tiled(path: Path, workers: int, scratch: Path) -> dict:
    out = Path(tempfile.mkdtemp(dir=scratch))
    report_path = out / "report.json"
    wall, main_mb, _ = child_peak_mb([VCM, "tiles", "run", str(path), "--out", str(out / "tiles"),
                                      "--workers", str(workers), "--report-json", str(report_path)])
    report = json.loads(report_path.read_text())
    subprocess.run(["rm", "-rf", str(out)], check=True)
    return {"wall_s": wall, "tiles": report["tiles"], "buildings": report["buildings"],
            "worker_peak_mb": max(report["peak_rss_mb_per_worker"].values()),
            "planner_peak_mb": report["planner_peak_mb"], "all_peak_mb": main_mb,
            "content_mb": report["content_bytes"] / 1e6}


def plain(path: Path, scratch: Path) -> dict:
    out = Path(tempfile.mkdtemp(dir=scratch))
    wall, peak, _ = child_peak_mb([VCM, "run", str(path), "-o", str(out)])
    subprocess.run(["rm", "-rf", str(out)], check=True)
    return {"wall_s": wall, "peak_mb": peak}


def median_of(runs: list[dict]) -> dict:
    return {k: statistics.median(r[k] for r in runs) for k in runs[0]}


def measure(name: str, path: Path, buildings: int, args, scratch: Path) -> dict:
    print(f"{name}: {buildings} buildings", file=sys.stderr, flush=True)
    row: dict = {"region": name, "buildings": buildings}
    for workers in (1, 2):
        runs = [tiled(path, workers, scratch) for _ in range(args.repeat)]
        row[f"w{workers}"] = median_of(runs)
        print(f"  {workers} worker(s): {row[f'w{workers}']}", file=sys.stderr, flush=True)
    row["speedup"] = row["w1"]["wall_s"] / row["w2"]["wall_s"]
    row["tiles_per_s_2w"] = row["w2"]["tiles"] / row["w2"]["wall_s"]
    if buildings <= args.plain_limit:
        row["plain"] = median_of([plain(plain_recipe(scratch, path), scratch) for _ in range(args.repeat)])
        print(f"  plain vcm run: {row['plain']}", file=sys.stderr, flush=True)
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--buildings", type=int, default=1_000_000)
    parser.add_argument("--also", type=int, nargs="*", default=[100_000])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--plain-limit", type=int, default=1_000_000)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    from vcm_core.testing.data import shared_data_dir
    from vcm_tiles.synthetic import write_region

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        for n in sorted({args.buildings, *args.also}):
            t0 = time.perf_counter()
            shp = write_region(scratch / f"region{n}" / "region.shp", n)
            print(f"wrote {n} buildings in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
            rows.append(measure(f"synthetic {n:,}", recipe(scratch, f"synthetic{n}", shp, ", height_field: height"),
                                n, args, scratch))
        shared = shared_data_dir()
        if shared is None:
            print("../shared/data is absent: the real regions are left out", file=sys.stderr)
        else:
            from vcm_gis.index import index_source

            for name, rel in (("Helsinki OSM", "osm/Helsinki.osm.pbf"), ("Washington DC", "shp/dcbuildings.shp")):
                source = shared / rel
                if source.exists():
                    count = len(index_source(source).records)
                    rows.append(measure(name, recipe(scratch, name.replace(" ", "_"), source, max_buildings=100),
                                        count, args, scratch))
    print()
    print("| region | buildings | tiles | 1 worker s | 2 workers s | speed-up (ideal 2x) | tiles/s (2 w) "
          "| peak MB/worker | planner peak MB | plain `vcm run` s | plain peak MB |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        p = r.get("plain", {})
        print(f"| {r['region']} | {r['buildings']:,} | {r['w2']['tiles']:.0f} | {r['w1']['wall_s']:.1f} | "
              f"{r['w2']['wall_s']:.1f} | {r['speedup']:.2f}x | {r['tiles_per_s_2w']:.1f} | "
              f"{max(r['w1']['worker_peak_mb'], r['w2']['worker_peak_mb']):.0f} | {r['w2']['planner_peak_mb']:.0f} | "
              f"{p.get('wall_s', float('nan')):.1f} | {p.get('peak_mb', float('nan')):.0f} |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    sys.exit(main())
