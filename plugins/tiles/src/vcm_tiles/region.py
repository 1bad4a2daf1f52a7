"""A tiled run on Dask: plan the tiles, build the leaves, then the parents level by
level, then ``tileset.json``.

The tasks run on a ``distributed.LocalCluster`` (one single-threaded worker process
per core by default) or on an existing cluster (``scheduler``). Workers write their
tiles straight into the output folder, which they must share with this process.
Dask retries a task whose worker died; a tile whose summary is already there (from
an interrupted run of the same recipe) is not built again.
"""

from __future__ import annotations

import collections
import contextlib
import json
import logging
import os
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from vcm_core.atomic import folder_problem
from vcm_core.errors import VcmError
from vcm_core.progress import Progress
from vcm_core.recipe import load_recipe
from vcm_core.registry import Registry
from vcm_tiles import build, tileset
from vcm_tiles.plan import Plan, make_plan

#: How often Dask may retry a tile whose worker died or whose task failed.
RETRIES = 3


@dataclass
class RegionReport:
    """What a tiled run did, the tiles' own run reports summed."""

    out: Path
    tiles: int = 0
    leaves: int = 0
    built: int = 0
    reused: int = 0
    buildings: int = 0
    triangles: int = 0
    content_bytes: int = 0
    seconds: float = 0.0
    workers: int = 0
    peak_rss_mb_per_worker: dict[int, float] = field(default_factory=dict)
    #: This process's peak: the plan's index of every building (it grows with the region).
    planner_peak_mb: float = 0.0
    notes: list[str] = field(default_factory=list)
    counts: collections.Counter = field(default_factory=collections.Counter)
    warnings: collections.Counter = field(default_factory=collections.Counter)

    def format(self) -> str:
        lines = [f"tiled run into {self.out}",
                 f"  tiles {self.tiles} ({self.leaves} leaves): built {self.built}, reused {self.reused}",
                 f"  buildings {self.buildings}, triangles {self.triangles}, "
                 f"content {self.content_bytes / 1e6:.1f} MB",
                 f"  workers {self.workers}, peak memory per worker "
                 + (f"{max(self.peak_rss_mb_per_worker.values()):.0f} MB" if self.peak_rss_mb_per_worker else "n/a")
                 + f", of the planner {self.planner_peak_mb:.0f} MB",
                 "  steps, summed over the leaves:"]
        lines += [f"      {k:<44} {v:>10}" for k, v in sorted(self.counts.items())]
        lines += [f"      warning ({n} tiles): {w}" for w, n in sorted(self.warnings.items())]
        lines += [f"  note: {note}" for note in self.notes]
        lines += [f"  wrote {self.out / 'tileset.json'}", f"  total {self.seconds:.2f} s"]
        return "\n".join(lines)

    def as_dict(self) -> dict:
        return {"out": str(self.out), "tiles": self.tiles, "leaves": self.leaves, "built": self.built,
                "reused": self.reused, "buildings": self.buildings, "triangles": self.triangles,
                "content_bytes": self.content_bytes, "seconds": self.seconds, "workers": self.workers,
                "peak_rss_mb_per_worker": {str(k): v for k, v in sorted(self.peak_rss_mb_per_worker.items())},
                "planner_peak_mb": self.planner_peak_mb,
                "counts": dict(sorted(self.counts.items())), "warnings": dict(self.warnings), "notes": self.notes}


#: How long to wait for an existing Dask scheduler to answer (seconds).
SCHEDULER_TIMEOUT_S = 10


@contextlib.contextmanager
def _client(scheduler: str | None, workers: int):
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT_S)
        except (OSError, TimeoutError) as exc:
            raise VcmError(f"--scheduler {scheduler}: no Dask scheduler answers there ({exc})") from None
        with client:
            yield client, len(client.scheduler_info().get("workers", {}))
        return
    n = workers or os.cpu_count() or 1
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.CRITICAL) as cluster, Client(cluster) as client:
        yield client, n


def _check_scheduler(address: str) -> None:
    """Fail, before any planning, where ``address`` is no scheduler address (tcp://HOST:PORT)."""
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        _, where = parse_address(address, strict=True)
        parse_host_port(where)
    except ValueError as exc:
        raise VcmError(f"--scheduler {address}: {exc}; give tcp://HOST:PORT") from None


def prepare(recipe_path: Path, out: Path, overrides: list[str], *, restart: bool = False) -> Plan:
    """The plan for ``out``: the one there if it was made from this very recipe, else a new one."""
    registry = Registry()
    recipe = load_recipe(recipe_path, registry, overrides)
    problem = folder_problem(out)
    if problem is not None:
        raise VcmError(f"{problem}; the tiles go in a folder that is new, or one an earlier run of this "
                       "recipe wrote")
    try:
        plan = Plan.load(out / build.PLAN)
    except VcmError:
        if not restart:
            raise
        plan = None
    if plan is not None and plan.recipe_digest != recipe.digest:
        if not restart:
            raise VcmError(f"{out}: holds the tiles of another recipe, or of an earlier version of this one; "
                           "give another folder, or --restart to build it afresh")
        plan = None
    if plan is None:
        (out / "tileset.json").unlink(missing_ok=True)
        for sub in (build.PLAN, build.CONTENT, build.LOGS, build.OUTPUTS):
            shutil.rmtree(out / sub, ignore_errors=True)
        plan = make_plan(recipe, registry, out / build.PLAN)
    (out / build.CONTENT).mkdir(parents=True, exist_ok=True)
    return plan


def run_region(recipe_path: Path, out: Path, *, overrides: list[str] | None = None, workers: int = 0,
               scheduler: str | None = None, restart: bool = False, stream: TextIO | None = None,
               tty: bool | None = None) -> RegionReport:
    """Build ``recipe_path`` tile by tile into ``out``; see the module's description."""
    started = time.perf_counter()
    overrides = list(overrides or [])
    out = out.resolve()
    if scheduler:
        _check_scheduler(scheduler)
    plan = prepare(recipe_path, out, overrides, restart=restart)
    report = RegionReport(out, tiles=len(plan.tiles), leaves=len(plan.leaves()), notes=list(plan.notes))
    summaries: dict[str, dict] = {}
    for key, tile in plan.tiles.items():
        path = build.summary_path(out, tile)
        if path.exists():
            with contextlib.suppress(ValueError):  # unreadable (edited): the tile is built again
                summaries[key] = json.loads(path.read_text(encoding="utf-8"))
    report.reused = len(summaries)
    levels = [[t for t in plan.leaves()]] + plan.parents_deepest_first()
    todo = [[t for t in level if t.key not in summaries] for level in levels]
    if any(todo):
        with _client(scheduler, workers) as (client, n_workers):
            report.workers = n_workers
            progress = Progress("tiles", sum(len(level) for level in todo), stream=stream, tty=tty)
            for level, task in zip(todo, [build.build_leaf] + [build.build_parent] * (len(todo) - 1)):
                _run_level(client, task, level, plan, str(recipe_path.resolve()), overrides, out, summaries,
                           progress, report)
            progress.close()
    for s in summaries.values():
        _add(report, s)
    if summaries[plan.root]["region"] is None:
        raise VcmError(f"{recipe_path}: the tiles hold nothing to draw (see {out / build.LOGS})")
    tileset.write(plan, summaries, out)
    report.planner_peak_mb = build.peak_rss_mb()
    report.seconds = time.perf_counter() - started
    return report


def _run_level(client, task, level, plan, recipe, overrides, out, summaries, progress, report) -> None:
    from distributed import as_completed

    if not level:
        return
    jobs = [build.Job(recipe, tuple(overrides), str(out), t.key, plan.recipe_digest) for t in level]
    keys = [f"{task.__name__}-{plan.recipe_digest[:12]}-{t.file_stem}" for t in level]
    futures = client.map(task, jobs, key=keys, retries=RETRIES, pure=False)
    buildings = 0
    try:
        for future in as_completed(futures):
            s = future.result()
            summaries[s["key"]] = s
            report.built += 1
            if s["leaf"]:
                buildings += s["buildings"]
                progress.label = f"tiles ({buildings} buildings)"
            progress.advance()
    except Exception as exc:
        client.cancel(futures)
        if isinstance(exc, VcmError):
            raise
        raise VcmError(f"a tile failed: {type(exc).__name__}: {exc}") from exc


def _add(report: RegionReport, s: dict) -> None:
    report.content_bytes += s["content_bytes"]
    pid = s["worker_pid"]
    report.peak_rss_mb_per_worker[pid] = max(report.peak_rss_mb_per_worker.get(pid, 0.0), s["worker_peak_rss_mb"])
    if not s["leaf"]:
        return
    report.buildings += s["buildings"]
    report.triangles += s["triangles"]
    for entry in s["report"]["entries"]:
        for k, v in entry["counts"].items():
            report.counts[f"{entry['label']}: {k}"] += v
        for w in entry["warnings"]:
            report.warnings[f"{entry['label']}: {w}"] += 1
