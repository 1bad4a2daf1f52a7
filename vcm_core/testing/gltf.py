"""Check glTF files from tests: the Khronos validator (npm ``gltf-validator``) and three.js's GLTFLoader."""

from __future__ import annotations

import json
import os
import shutil
import struct
import subprocess
from pathlib import Path

import pytest


def read_glb(data: bytes) -> tuple[dict, bytes]:
    """A GLB's JSON document and binary chunk, checking its header."""
    magic, version, total = struct.unpack_from("<4sII", data, 0)
    assert (magic, version, total) == (b"glTF", 2, len(data))
    jlen, jtype = struct.unpack_from("<I4s", data, 12)
    assert jtype == b"JSON"
    doc = json.loads(data[20:20 + jlen])
    rest = data[20 + jlen:]
    binary = b""
    if rest:
        blen, btype = struct.unpack_from("<I4s", rest, 0)
        assert btype == b"BIN\0"
        binary = rest[8:8 + blen]
    return doc, binary


#: The npm packages the checks run, at the versions the project tests with (package.json).
NODE_PACKAGES = {"gltf-validator": "2.0.0-dev.3.10", "three": "0.187.0", "@vladmandic/face-api": "1.7.15",
                 "cesium": "1.148.0", "3d-tiles-tools": "0.5.4"}

#: Environment variable naming a ``node_modules`` folder to take the packages from.
NODE_MODULES_ENV = "VCM_NODE_MODULES"

_SCRIPTS = Path(__file__).resolve().parent / "node"


def node_modules_with(package: str) -> Path | None:
    """The ``node_modules`` folder holding ``package``: ``$VCM_NODE_MODULES``, else the
    nearest one at or above the working folder, else the vcm checkout's own."""
    named = os.environ.get(NODE_MODULES_ENV)
    candidates = [Path(named)] if named else []
    for parent in (Path.cwd(), *Path.cwd().parents, *Path(__file__).resolve().parents):
        candidates.append(parent / "node_modules")
    for folder in candidates:
        if (folder / package / "package.json").is_file():
            return folder
    return None


def node_tool_problem(package: str) -> str | None:
    """What is missing to run the checks that need ``package``, said as what to install."""
    install = f"npm install {package}@{NODE_PACKAGES[package]}"
    if shutil.which("node") is None:
        return (f"Node.js is not installed (Debian: apt-get install nodejs npm), and then run "
                f"`{install}` in your project folder")
    if node_modules_with(package) is None:
        return (f"the npm package {package} is not installed: run `{install}` in your project folder "
                f"(or any folder above the tests), or set {NODE_MODULES_ENV} to a node_modules folder "
                "that has it")
    return None


def require_node_package(package: str, what: str) -> Path:
    """The ``node_modules`` folder holding ``package``; the test is skipped where it is
    missing, except under CI (``CI=true``), where a missing tool is a failure."""
    missing = node_tool_problem(package)
    if missing:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"{what} unavailable under CI: {missing}")
        pytest.skip(missing)
    modules = node_modules_with(package)
    assert modules is not None
    return modules


def _node_tool(script: str, package: str, what: str, paths: tuple[Path, ...]) -> list[dict]:
    """Run the packaged ``node/<script>`` under node on ``paths``; one JSON report per file.

    The script is fed to node on standard input from the folder holding
    ``node_modules``, so its imports resolve there wherever vcm-core is installed.
    Skips the test when node or the npm package is missing (:func:`require_node_package`).
    """
    modules = require_node_package(package, what)
    files = [str(Path(p).resolve()) for p in paths]
    done = subprocess.run([shutil.which("node") or "node", "--input-type=module", "-", *files],
                          input=(_SCRIPTS / script).read_text(encoding="utf-8"), capture_output=True,
                          text=True, cwd=modules.parent, timeout=600, check=False)
    reports = [json.loads(line) for line in done.stdout.splitlines() if line.startswith("{")]
    if len(reports) != len(paths):
        pytest.fail(f"{what} gave {len(reports)} reports for {len(paths)} files: {done.stderr}")
    return reports


def validate_gltf(*paths: Path) -> list[dict]:
    """One report per file from the Khronos validator: ``{"errors": n, "warnings": n, "messages": [...]}``."""
    return _node_tool("validate_gltf.mjs", "gltf-validator", "glTF validator", paths)


def assert_valid_gltf(*paths: Path) -> list[dict]:
    """Validate and fail with the validator's messages on any error."""
    reports = validate_gltf(*paths)
    for report in reports:
        errors = [m for m in report["messages"] if m["severity"] == 0]
        assert report["errors"] == 0, f"{report['file']}: {json.dumps(errors[:10], indent=1)}"
    return reports


def load_in_three(*paths: Path) -> list[dict]:
    """What three.js's GLTFLoader builds from each file, run under node (``node/load_three.mjs``).

    One dict per file: ``ok``, ``meshes`` (name, skinned, bones, morphTargets) and
    ``clips`` (name, duration, tracks, bound).
    """
    return _node_tool("load_three.mjs", "three", "three.js loader", paths)
