"""The plugin guide, run as printed: a third-party plugin written from docs/plugins.md alone.

Every fenced block of the guide is either a file (``<!-- file: PATH -->`` before it),
written into an empty folder, or a console session whose ``$`` commands run there, in
order, and must print what the guide shows (``...`` stands for any lines; ``[exit N]``
for a command that must fail with status N). The plugin is installed with the
guide's own pip command, into a folder of its own put on ``PYTHONPATH``, so the
project's environment is left as it was.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GUIDE = ROOT / "docs" / "plugins.md"
BLOCK = re.compile(r"(?:<!-- file: (?P<file>\S+) -->\n)?```(?P<lang>\w*)\n(?P<body>.*?)```", re.DOTALL)


def guide_blocks() -> list[tuple[str | None, str, str]]:
    """``(file or None, language, body)`` for every fenced block, in page order."""
    return [(m["file"], m["lang"], m["body"]) for m in BLOCK.finditer(GUIDE.read_text())]


def sessions(body: str) -> list[tuple[str, list[str], int]]:
    """``(command, expected lines, expected exit status)`` for each ``$`` line of a console block."""
    out: list[tuple[str, list[str], int]] = []
    for line in body.splitlines():
        if line.startswith("$ "):
            out.append((line[2:], [], 0))
        elif (m := re.fullmatch(r"\[exit (\d+)\]", line)) is not None:
            command, expected, _ = out[-1]
            out[-1] = (command, expected, int(m[1]))
        else:
            out[-1][1].append(line)
    return out


def matches(expected: list[str], actual: list[str]) -> bool:
    """Whether ``actual`` is ``expected`` line for line, each ``...`` standing for any lines."""
    if not expected:
        return not actual
    head, rest = expected[0], expected[1:]
    if head == "...":
        return any(matches(rest, actual[i:]) for i in range(len(actual) + 1))
    return bool(actual) and actual[0] == head and matches(rest, actual[1:])


def test_guide_blocks_are_all_files_or_sessions():
    blocks = guide_blocks()
    assert blocks, "docs/plugins.md has no code blocks"
    for file, lang, body in blocks:
        assert file is not None or lang == "console", f"a {lang or 'plain'} block with no file marker:\n{body}"
    files = {file for file, _, _ in blocks if file}
    assert {"vcm-pavilion/pyproject.toml", "vcm-pavilion/vcm_pavilion.py", "vcm-pavilion/test_pavilion.py",
            "vcm-tent/vcm_tent.py", "tents.yaml",
            "pavilions.yaml"} <= files


def test_matching_reads_ellipses_as_any_lines():
    assert matches(["a", "...", "c"], ["a", "b", "b", "c"])
    assert matches(["...", "c", "..."], ["c"])
    assert not matches(["a", "c"], ["a", "b", "c"])
    assert not matches(["a"], ["a", "b"])


@pytest.mark.slow
def test_guide_runs_as_printed(tmp_path):
    """Written from the guide alone, the plugin installs, is listed, validates, runs and
    passes the contract suite."""
    work = tmp_path / "work"
    work.mkdir()
    site = tmp_path / "site"
    bin_dir = Path(sys.executable).parent
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}",
           "PYTHONPATH": str(site), "PIP_TARGET": str(site), "PIP_UPGRADE": "1", "PIP_NO_DEPS": "1",
           "PIP_DISABLE_PIP_VERSION_CHECK": "1", "COLUMNS": "120"}
    env.pop("VCM_PURE", None)
    ran = []
    for file, _, body in guide_blocks():
        if file is not None:
            target = work / file
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(body)
            continue
        for command, expected, status in sessions(body):
            argv = shlex.split(command)
            if argv[0] in ("pip", "python"):  # the project's own interpreter
                argv = [sys.executable, *(["-m", "pip"] if argv[0] == "pip" else []), *argv[1:]]
            done = subprocess.run(argv, cwd=work, env=env, capture_output=True, text=True, timeout=600,
                                  check=False)
            shown = (done.stdout + done.stderr).splitlines()
            assert done.returncode == status, f"$ {command}\nexit {done.returncode}\n{done.stdout}\n{done.stderr}"
            assert matches(expected, shown), (
                f"$ {command} printed:\n" + "\n".join(shown) + "\n\nthe guide shows:\n" + "\n".join(expected))
            ran.append(argv[0] if argv[0] != sys.executable else argv[2] if argv[1] == "-m" else argv[1])
    assert {"vcm", "pip", "pytest"} <= set(ran)
    assert (work / "out" / "pavilions.glb").read_bytes()[:4] == b"glTF"
    from vcm_core.testing.gltf import assert_valid_gltf

    assert_valid_gltf(work / "out" / "pavilions.glb")
