"""``vcm tiles`` as a command: its contract, and its errors at the command line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from vcm_core.testing import CommandContract

from .conftest import write_recipe

VCM = str(Path(sys.executable).with_name("vcm"))


class TestTilesCommand(CommandContract):
    command = "tiles"


def test_a_bad_tiling_option_is_named_with_its_line(tmp_path):
    recipe = write_recipe(tmp_path, 10, 5)
    recipe.write_text(recipe.read_text().replace("max_buildings: 5", "max_buildings: 0"))
    done = subprocess.run([VCM, "tiles", "run", str(recipe), "--out", str(tmp_path / "out")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 1
    assert "region.yaml:3:" in done.stderr and "==> At key: tiling.max_buildings" in done.stderr
    assert "Traceback" not in done.stderr
    assert not (tmp_path / "out").exists()


def test_the_run_report_sums_the_tiles(tmp_path):
    recipe = write_recipe(tmp_path, 400, 100)
    done = subprocess.run([VCM, "tiles", "run", str(recipe), "--out", str(tmp_path / "out"), "--workers", "1"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "buildings 400" in done.stdout
    assert "gis.buildings: buildings " in done.stdout and " 400\n" in done.stdout
    assert "tiles (400 buildings)" in done.stderr  # the progress counts tiles and buildings


def test_vcm_run_with_tiles_hands_the_recipe_to_the_tiler(tmp_path):
    recipe = write_recipe(tmp_path, 300, 100)
    done = subprocess.run([VCM, "run", str(recipe), "--tiles", str(tmp_path / "out"),
                           "--set", "tiling.max_buildings=150"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (tmp_path / "out" / "tileset.json").exists() and "buildings 300" in done.stdout
    plain = subprocess.run([VCM, "run", str(recipe), "-o", str(tmp_path / "plain")], capture_output=True,
                           text=True, timeout=300)
    assert plain.returncode == 0 and "has a tiling section" in plain.stderr


def test_a_tile_that_fails_fails_the_run_with_the_step_s_own_message(tmp_path):
    """The shapefile's .dbf gone after planning: the tiles' error names it, and no tileset is written."""
    from vcm_core.errors import VcmError
    from vcm_tiles.region import prepare, run_region

    recipe = write_recipe(tmp_path, 200, 100)
    prepare(recipe, tmp_path / "out", [])
    (tmp_path / "region.dbf").unlink()
    try:
        run_region(recipe, tmp_path / "out", workers=1)
    except VcmError as exc:
        assert "region.shp" in str(exc) and "region.dbf" in str(exc)
    else:
        raise AssertionError("the run did not fail")
    assert not (tmp_path / "out" / "tileset.json").exists()


def test_a_port_out_of_range_is_a_usage_error(tmp_path):
    done = subprocess.run([VCM, "tiles", "serve", str(tmp_path), "--port", "70000"], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and "argument --port: must be 0 to 65535, got 70000" in done.stderr


def test_a_report_or_screenshot_that_cannot_be_written_is_named_before_any_work(tmp_path):
    recipe = write_recipe(tmp_path, 10, 5)
    (tmp_path / "folder").mkdir()
    done = subprocess.run([VCM, "tiles", "run", str(recipe), "--out", str(tmp_path / "out"), "--report-json",
                           str(tmp_path / "folder")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 1 and "--report-json:" in done.stderr and "folder/out.json" in done.stderr
    assert not (tmp_path / "out").exists() and "Traceback" not in done.stderr
    done = subprocess.run([VCM, "tiles", "serve", str(tmp_path / "out"), "--screenshot", str(tmp_path / "folder")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 1 and "--screenshot:" in done.stderr and "folder/out.png" in done.stderr


def test_a_scheduler_address_that_is_none_is_named_before_planning(tmp_path):
    recipe = write_recipe(tmp_path, 10, 5)
    for address, message in (("notaurl", "Invalid url scheme"), ("tcp://host", "missing port number")):
        done = subprocess.run([VCM, "tiles", "run", str(recipe), "--out", str(tmp_path / "out"), "--scheduler",
                               address], capture_output=True, text=True, timeout=120)
        assert done.returncode == 1 and f"--scheduler {address}: " in done.stderr and message in done.stderr
        assert "give tcp://HOST:PORT" in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "out").exists()


def test_a_scheduler_that_does_not_answer_is_named(tmp_path):
    import socket

    recipe = write_recipe(tmp_path, 10, 5)
    with socket.socket() as closed:
        closed.bind(("127.0.0.1", 0))
        port = closed.getsockname()[1]
    done = subprocess.run([VCM, "tiles", "run", str(recipe), "--out", str(tmp_path / "out"), "--scheduler",
                           f"tcp://127.0.0.1:{port}"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 1 and "no Dask scheduler answers there" in done.stderr
    assert "Traceback" not in done.stderr
