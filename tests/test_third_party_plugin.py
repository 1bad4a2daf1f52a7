"""The plugin guide's example, installed with pip from a temporary folder, listed and used."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def guide_files() -> dict[str, str]:
    text = (ROOT / "docs" / "plugins.md").read_text()
    return dict(re.findall(r"<!-- file: (\S+) -->\n```\w*\n(.*?)```", text, re.DOTALL))


def test_guide_plugin_installs_lists_and_runs(tmp_path):
    files = guide_files()
    assert set(files) == {"pyproject.toml", "vcm_pavilion.py", "pavilions.yaml"}
    project = tmp_path / "vcm-pavilion"
    project.mkdir()
    for name in ("pyproject.toml", "vcm_pavilion.py"):
        (project / name).write_text(files[name])
    site = tmp_path / "site"
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                           "--no-build-isolation", "--target", str(site), str(project)],
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    env = dict(os.environ, PYTHONPATH=str(site))
    vcm = [sys.executable, "-m", "vcm_core.cli"]
    listing = subprocess.run([*vcm, "plugins", "--json"], capture_output=True, text=True, env=env,
                             timeout=120, check=True)
    plugin = next(p for p in json.loads(listing.stdout) if p["name"] == "pavilion")
    assert plugin["distribution"] == "vcm-pavilion" and plugin["version"] == "1.2.0"
    assert plugin["components"][0]["name"] == "pavilion.grid"
    assert plugin["components"][0]["kind"] == "generator"
    text = subprocess.run([*vcm, "plugins"], capture_output=True, text=True, env=env, timeout=120,
                          check=True).stdout
    assert "pavilion  vcm-pavilion 1.2.0" in text

    recipe = tmp_path / "pavilions.yaml"
    recipe.write_text(files["pavilions.yaml"])
    run = subprocess.run([*vcm, "run", str(recipe)], capture_output=True, text=True, env=env,
                         timeout=300, check=False)
    assert run.returncode == 0, run.stderr
    assert "pavilions" in run.stdout and "16" in run.stdout
    glb = tmp_path / "out" / "pavilions.glb"
    assert glb.read_bytes()[:4] == b"glTF"
    from vcm_core.testing.gltf import assert_valid_gltf

    assert_valid_gltf(glb)
