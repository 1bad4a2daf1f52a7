"""Faults: a worker killed mid-run, and a whole run interrupted and started again."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from .conftest import property_names, tiles_of, write_recipe

pytestmark = pytest.mark.slow

VCM = str(Path(sys.executable).with_name("vcm"))


def _interruptible() -> None:
    """In the child: SIGINT at its default, as in a terminal. A suite started in the
    background (``cmd &`` in a script) has SIGINT ignored, which children inherit, and
    Python then installs no KeyboardInterrupt for it."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(recipe: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen([VCM, "tiles", "run", str(recipe), "--out", str(out), "--workers", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_interruptible)


def _wait_for_tiles(out: Path, n: int, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if len(list((out / "content").glob("*.json"))) >= n:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    pytest.fail(f"fewer than {n} tiles after {timeout} s")


def _workers(proc: subprocess.Popen) -> list[psutil.Process]:
    """The Dask worker processes the run's LocalCluster started."""
    return [p for p in psutil.Process(proc.pid).children(recursive=True)
            if any("spawn_main" in part for part in p.cmdline())]


def _buildings(out: Path) -> list[str]:
    tileset = json.loads((out / "tileset.json").read_text())
    return [n for t, _ in tiles_of(tileset) if "children" not in t for n in property_names(out / t["content"]["uri"])]


def test_a_killed_worker_s_tiles_are_built_elsewhere(tmp_path):
    recipe = write_recipe(tmp_path, 24_000, 200, seed=5)
    out = tmp_path / "out"
    proc = _start(recipe, out)
    _wait_for_tiles(out, 5, proc)
    victims = _workers(proc)
    assert len(victims) == 2, [p.cmdline() for p in victims]
    victims[0].send_signal(signal.SIGKILL)
    stdout, stderr = proc.communicate(timeout=600)
    assert proc.returncode == 0, stderr[-3000:]
    names = _buildings(out)
    assert len(names) == len(set(names)) == 24_000
    assert "built" in stdout


def test_an_interrupted_run_started_again_finishes_the_rest(tmp_path):
    recipe = write_recipe(tmp_path, 24_000, 200, seed=6)
    out = tmp_path / "out"
    proc = _start(recipe, out)
    _wait_for_tiles(out, 5, proc)
    os.kill(proc.pid, signal.SIGINT)
    proc.communicate(timeout=120)
    assert proc.returncode != 0
    assert not (out / "tileset.json").exists()
    done = len(list((out / "content").glob("*.json")))
    again = subprocess.run([VCM, "tiles", "run", str(recipe), "--out", str(out), "--workers", "2",
                            "--report-json", str(tmp_path / "report.json")], capture_output=True, text=True,
                           timeout=600)
    assert again.returncode == 0, again.stderr[-3000:]
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["reused"] >= done >= 5 and report["built"] == report["tiles"] - report["reused"]
    names = _buildings(out)
    assert len(names) == len(set(names)) == 24_000


def test_an_existing_cluster_runs_the_tiles(tmp_path):
    """--scheduler tcp://HOST:PORT: the tasks go to a cluster this run did not start."""
    from distributed import LocalCluster

    from vcm_tiles.region import run_region

    recipe = write_recipe(tmp_path, 600, 150, seed=7)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        report = run_region(recipe, tmp_path / "out", scheduler=cluster.scheduler_address)
        assert report.workers == 1 and report.buildings == 600
        again = run_region(recipe, tmp_path / "out2", scheduler=cluster.scheduler_address,
                           overrides=["tiling.max_buildings=300"])  # the same workers, another plan
        assert again.buildings == 600
    names = _buildings(tmp_path / "out2")
    assert len(names) == len(set(names)) == 600
