"""Run the Khronos glTF validator (npm ``gltf-validator``) on files, from tests."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest


def _repo_root() -> Path | None:
    for parent in (Path.cwd(), *Path.cwd().parents, *Path(__file__).resolve().parents):
        if (parent / "tools" / "validate_gltf.mjs").exists():
            return parent
    return None


def validate_gltf(*paths: Path) -> list[dict]:
    """One report per file: ``{"errors": n, "warnings": n, "messages": [...]}``.

    Skips the test when node or the validator is not installed, except under CI
    (``CI=true``), where a missing validator is a failure.
    """
    root = _repo_root()
    node = shutil.which("node")
    missing = None
    if root is None:
        missing = "tools/validate_gltf.mjs not found"
    elif node is None:
        missing = "node is not installed"
    elif not (root / "node_modules" / "gltf-validator").exists():
        missing = "npm package gltf-validator is not installed (run: npm ci)"
    if missing:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"glTF validator unavailable under CI: {missing}")
        pytest.skip(missing)
    done = subprocess.run([node, str(root / "tools" / "validate_gltf.mjs"), *map(str, paths)],
                          capture_output=True, text=True, cwd=root, timeout=600, check=False)
    reports = [json.loads(line) for line in done.stdout.splitlines() if line.startswith("{")]
    if len(reports) != len(paths):
        pytest.fail(f"validator gave {len(reports)} reports for {len(paths)} files: {done.stderr}")
    return reports


def assert_valid_gltf(*paths: Path) -> list[dict]:
    """Validate and fail with the validator's messages on any error."""
    reports = validate_gltf(*paths)
    for report in reports:
        errors = [m for m in report["messages"] if m["severity"] == 0]
        assert report["errors"] == 0, f"{report['file']}: {json.dumps(errors[:10], indent=1)}"
    return reports
