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


def _repo_root() -> Path | None:
    for parent in (Path.cwd(), *Path.cwd().parents, *Path(__file__).resolve().parents):
        if (parent / "tools" / "validate_gltf.mjs").exists():
            return parent
    return None


def _node_tool(script: str, package: str, what: str, paths: tuple[Path, ...]) -> list[dict]:
    """Run ``tools/<script>`` under node on ``paths``; one JSON report per file.

    Skips the test when node or the npm package is not installed, except under CI
    (``CI=true``), where a missing tool is a failure.
    """
    root = _repo_root()
    node = shutil.which("node")
    missing = None
    if root is None or not (root / "tools" / script).exists():
        missing = f"tools/{script} not found"
    elif node is None:
        missing = "node is not installed"
    elif not (root / "node_modules" / package).exists():
        missing = f"npm package {package} is not installed (run: npm install)"
    if missing:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"{what} unavailable under CI: {missing}")
        pytest.skip(missing)
    done = subprocess.run([node, str(root / "tools" / script), *map(str, paths)],
                          capture_output=True, text=True, cwd=root, timeout=600, check=False)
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
    """What three.js's GLTFLoader builds from each file, run under node (``tools/load_three.mjs``).

    One dict per file: ``ok``, ``meshes`` (name, skinned, bones, morphTargets) and
    ``clips`` (name, duration, tracks, bound).
    """
    return _node_tool("load_three.mjs", "three", "three.js loader", paths)
