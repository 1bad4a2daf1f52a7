"""``--set steps[0].with.key=value``: edit a loaded recipe tree before validation."""

from __future__ import annotations

import re
from typing import Any

import yaml

from vcm_core.recipe.errors import Mark, Problem, RecipeError
from vcm_core.recipe.yamlpos import LocDict, LocList

_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_:\-]*)|\[(\d+)\]")


def parse_path(text: str) -> tuple[str | int, ...]:
    """``steps[0].with.source`` -> ``("steps", 0, "with", "source")``."""
    parts: list[str | int] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or (pos == 0 and text.startswith(".")):
            raise ValueError(f"cannot read key path {text!r} at character {pos + 1}")
        parts.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
        pos = m.end()
    if not parts:
        raise ValueError("empty key path")
    return tuple(parts)


def _located(value: Any, mark: Mark) -> Any:
    if isinstance(value, dict):
        out = LocDict({k: _located(v, mark) for k, v in value.items()})
        out.mark, out.key_marks, out.value_marks = mark, dict.fromkeys(value, mark), dict.fromkeys(value, mark)
        return out
    if isinstance(value, list):
        out = LocList(_located(v, mark) for v in value)
        out.mark, out.item_marks = mark, [mark] * len(value)
        return out
    return value


def apply_overrides(root: Any, overrides: list[str]) -> None:
    """Apply each ``PATH=VALUE`` (VALUE read as YAML) to ``root`` in place."""
    problems = []
    for number, text in enumerate(overrides, start=1):
        mark = Mark("--set", number, 1)
        key, sep, raw = text.partition("=")
        if not sep:
            problems.append(Problem(mark, (), f"--set {text!r} needs the form PATH=VALUE"))
            continue
        try:
            path = parse_path(key.strip())
            value = _located(yaml.safe_load(raw) if raw.strip() else "", mark)
        except (ValueError, yaml.YAMLError) as exc:
            problems.append(Problem(mark, (), f"--set {text!r}: {exc}"))
            continue
        node = root
        for i, part in enumerate(path[:-1]):
            nxt = path[i + 1]
            if isinstance(part, int):
                if not isinstance(node, LocList) or part >= len(node):
                    problems.append(Problem(mark, path[: i + 1], f"--set {text!r}: no such list item"))
                    break
                node = node[part]
            else:
                if not isinstance(node, LocDict):
                    problems.append(Problem(mark, path[: i + 1], f"--set {text!r}: not a mapping"))
                    break
                if part not in node:
                    node[part] = _located([] if isinstance(nxt, int) else {}, mark)
                    node.key_marks[part] = node.value_marks[part] = mark
                node = node[part]
        else:
            last = path[-1]
            if isinstance(last, int):
                if isinstance(node, LocList) and last < len(node):
                    node[last] = value
                    node.item_marks[last] = mark
                else:
                    problems.append(Problem(mark, path, f"--set {text!r}: no such list item"))
            elif isinstance(node, LocDict):
                node[last] = value
                node.key_marks[last] = node.value_marks[last] = mark
            else:
                problems.append(Problem(mark, path, f"--set {text!r}: not a mapping"))
    if problems:
        raise RecipeError(problems)
