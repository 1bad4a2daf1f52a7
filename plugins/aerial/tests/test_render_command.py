"""``vcm aerial render``: its arguments are checked before anything is drawn."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest


@pytest.mark.parametrize("args,message", [
    (["--seed", "-1"], "argument --seed: must be 0 or more, got -1"),
    (["--off-nadir", "95"], "argument --off-nadir: must be 0 to 60, got 95"),
    (["--off-nadir", "nan"], "argument --off-nadir: must be 0 to 60, got nan"),
    (["--dest", "{tmp}"], "is a folder; name a file in it, e.g. {tmp}/out.tif"),
    (["--dest", "{tmp}/file.txt/city.tif"], "file.txt is a file, so the folder"),
    # The answers go beside the image: a stream (/dev/null, a pipe) has no "beside".
    (["--dest", "{tmp}/pipe"], "the answers are written beside the image, so name a file, not a stream"),
])
def test_bad_arguments_are_clear_errors(tmp_path, args, message):
    (tmp_path / "file.txt").write_text("a file, not a folder")
    os.mkfifo(tmp_path / "pipe")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in args]
    done = subprocess.run([sys.executable, "-m", "vcm_core.cli", "aerial", "render", *argv], capture_output=True,
                          text=True, timeout=120, check=False)
    usage = message.startswith("argument")  # argparse's usage error: status 2
    message = message.replace("{tmp}", str(tmp_path))
    assert done.returncode == (2 if usage else 1) and message in done.stderr and "Traceback" not in done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file.txt", "pipe"]  # nothing written
