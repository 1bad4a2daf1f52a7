"""The generated reference in docs/ matches the code, and the test tools travel with vcm-core."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from vcm_core import reference
from vcm_core.testing import gltf

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("name", ["hooks.md", "reference.md"])
def test_generated_docs_are_current(name):
    path = ROOT / "docs" / name
    expected = reference.documents()[path]
    assert path.read_text(encoding="utf-8") == expected, (
        f"docs/{name} is stale: run `.venv/bin/python -m vcm_core.reference` and commit the result")


def test_the_check_fails_on_a_stale_file(tmp_path, monkeypatch, capsys):
    for path, text in reference.documents().items():
        (tmp_path / path.name).write_text(text)
    monkeypatch.setattr(reference, "DOCS", tmp_path)
    assert reference.main(["--check"]) == 0
    (tmp_path / "hooks.md").write_text("an edit by hand\n")
    assert reference.main(["--check"]) == 1
    assert "stale:" in capsys.readouterr().err
    assert reference.main([]) == 0
    assert reference.main(["--check"]) == 0


def test_the_reference_lists_every_first_party_component_and_type():
    text = reference.reference_markdown()
    for name in ("gis.buildings", "building_creator.roofs", "face.heads", "core.glb", "core.png", "emotion.rules"):
        assert f"### {name}" in text
    assert "| `join.table` | path | required, the file must exist |" in text
    for kind in ("str", "int", "float", "bool", "path", "choice", "list", "mapping", "any"):
        assert f"| `{kind}` |" in text
    assert "`must_exist`" in text and "`nullable`" in text and "`fields`" in text


def test_node_packages_match_the_projects_package_json():
    declared = json.loads((ROOT / "package.json").read_text())["devDependencies"]
    assert gltf.NODE_PACKAGES == declared


def test_node_modules_named_by_the_environment_are_used(tmp_path, monkeypatch):
    (tmp_path / "node_modules" / "gltf-validator").mkdir(parents=True)
    (tmp_path / "node_modules" / "gltf-validator" / "package.json").write_text("{}")
    monkeypatch.setenv(gltf.NODE_MODULES_ENV, str(tmp_path / "node_modules"))
    assert gltf.node_modules_with("gltf-validator") == tmp_path / "node_modules"


def test_a_missing_validator_says_exactly_what_to_install(monkeypatch):
    monkeypatch.setattr(gltf, "node_modules_with", lambda package: None)
    message = gltf.node_tool_problem("gltf-validator")
    assert "npm install gltf-validator@2.0.0-dev.3.10" in message and gltf.NODE_MODULES_ENV in message


@pytest.mark.slow
def test_a_built_vcm_core_carries_its_node_scripts(tmp_path):
    source = tmp_path / "src"  # a copy, so the build leaves no build/ folder in the checkout
    source.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(ROOT / name, source / name)
    shutil.copytree(ROOT / "vcm_core", source / "vcm_core", ignore=shutil.ignore_patterns("__pycache__"))
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
                           "-w", str(tmp_path), str(source)], capture_output=True, text=True, timeout=600,
                          check=False)
    assert done.returncode == 0, done.stderr
    wheel = next(tmp_path.glob("vcm_core-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    assert {"vcm_core/testing/node/validate_gltf.mjs", "vcm_core/testing/node/load_three.mjs"} <= set(names)
