"""Every hook spec has a test and a documented section, and says what it returns."""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import pytest

from vcm_core.plugin import spec
from vcm_core.plugin.manager import hook_spec_names

ROOT = Path(__file__).resolve().parent.parent
HOOKS = hook_spec_names()


def test_there_are_hooks():
    assert {"vcm_scene_generators", "vcm_shaders", "vcm_reducers", "vcm_text_analysers",
            "vcm_exporters", "vcm_geocode", "vcm_cli_commands"} <= set(HOOKS)


@pytest.mark.parametrize("hook", HOOKS)
def test_every_hook_has_a_test(hook):
    text = "\n".join(p.read_text() for p in (ROOT / "tests").glob("test_*.py"))
    assert re.search(rf"def test_hook_{hook}\b", text), f"add a test named test_hook_{hook}"


@pytest.mark.parametrize("hook", HOOKS)
def test_every_hook_is_documented(hook):
    headings = re.findall(r"^## (\w+)", (ROOT / "docs" / "hooks.md").read_text(), re.MULTILINE)
    assert hook in headings, f"docs/hooks.md needs a '## {hook}' section"


@pytest.mark.parametrize("hook", HOOKS)
def test_every_hook_spec_is_typed_and_says_what_it_returns(hook):
    fn = getattr(spec, hook)
    doc = inspect.getdoc(fn) or ""
    returns = inspect.signature(fn).return_annotation
    if returns != "None":
        assert doc.startswith(("Return", "Resolve")), f"{hook}: the docstring should say what it returns"
    assert "firstresult" in doc, f"{hook}: say whether the first result wins"
    assert ".. versionadded::" in doc
    assert inspect.signature(fn).return_annotation is not inspect.Signature.empty


def test_documented_hooks_all_exist():
    headings = re.findall(r"^## (\w+)", (ROOT / "docs" / "hooks.md").read_text(), re.MULTILINE)
    assert sorted(h for h in headings if h.startswith("vcm_")) == HOOKS
