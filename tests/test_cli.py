"""The ``vcm`` command line, run as a user would."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

VCM = [sys.executable, "-m", "vcm_core.cli"]


def vcm(*args, cwd=None):
    return subprocess.run([*VCM, *args], capture_output=True, text=True, cwd=cwd, timeout=300, check=False)


def test_plugins_lists_names_versions_and_components():
    done = vcm("plugins")
    assert done.returncode == 0, done.stderr
    assert "core  vcm-core 0.1.0" in done.stdout and "core.glb" in done.stdout


def test_plugins_json_gives_kinds():
    listing = json.loads(vcm("plugins", "--json").stdout)
    core = next(p for p in listing if p["name"] == "core")
    assert core["distribution"] == "vcm-core" and core["version"]
    kinds = {c["name"]: c["kind"] for p in listing for c in p["components"]}
    assert kinds["core.glb"] == "exporter" and kinds["core.png"] == "exporter"
    glb = next(c for c in core["components"] if c["name"] == "core.glb")
    assert glb["params"]["layout"]["choices"] == ["nodes", "merged"]
    assert "vcm_exporters" in core["hooks"]


def test_validate_reports_errors_with_exit_status(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("vcm: 1\nsteps:\n  - use: nothing.here\n")
    done = vcm("validate", str(bad))
    assert done.returncode == 1
    assert f"{bad}:3:10: error: unknown component 'nothing.here'" in done.stderr
    assert "==> At key: steps[0].use" in done.stderr


def test_no_command_prints_help():
    done = vcm()
    assert done.returncode == 2 and "COMMAND" in done.stdout


def test_number_in_reads_numbers_in_range_and_names_the_option_otherwise(capsys):
    import argparse

    import pytest

    from vcm_core.cli_command import number_in

    parser = argparse.ArgumentParser(prog="t")
    parser.add_argument("--port", type=number_in(int, 0, 65535))
    parser.add_argument("--rate", type=number_in(float, 1.0))
    assert parser.parse_args(["--port", "0", "--rate", "2.5"]) == argparse.Namespace(port=0, rate=2.5)
    for argv, message in ((["--port", "65536"], "argument --port: must be 0 to 65535, got 65536"),
                          (["--port", "1.5"], "argument --port: must be an integer, got '1.5'"),
                          (["--rate", "0.5"], "argument --rate: must be 1 or more, got 0.5"),
                          (["--rate", "inf"], "argument --rate: must be 1 or more, got inf"),
                          (["--rate", "nan"], "argument --rate: must be 1 or more, got nan")):
        with pytest.raises(SystemExit) as exc:
            parser.parse_args(argv)
        assert exc.value.code == 2 and message in capsys.readouterr().err
