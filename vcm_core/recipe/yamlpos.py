"""A YAML loader that remembers where each key and value stood in the file."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from vcm_core.filenames import TooLarge, read_text_at_most, special_kind
from vcm_core.recipe.errors import Mark, Problem, RecipeError


class LocDict(dict):
    """A mapping that knows the position of each of its keys and values."""

    mark: Mark
    key_marks: dict[Any, Mark]
    value_marks: dict[Any, Mark]


class LocList(list):
    """A sequence that knows the position of each item."""

    mark: Mark
    item_marks: list[Mark]


def _mark(file: str, node: yaml.Node) -> Mark:
    return Mark(file, node.start_mark.line + 1, node.start_mark.column + 1)


def _make_loader(file: str) -> type[yaml.SafeLoader]:
    class Loader(yaml.SafeLoader):
        pass

    def construct_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode) -> LocDict:
        loader.flatten_mapping(node)
        out = LocDict()
        out.mark, out.key_marks, out.value_marks = _mark(file, node), {}, {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            if not isinstance(key, (str, int, float, bool)) or key is None:
                raise RecipeError([Problem(_mark(file, key_node), (), "mapping keys must be plain scalars")])
            if key in out:
                raise RecipeError([Problem(_mark(file, key_node), (), f"duplicate key {key!r}",
                                           (f"first given at {out.key_marks[key]}",))])
            out[key] = loader.construct_object(value_node, deep=True)
            out.key_marks[key] = _mark(file, key_node)
            out.value_marks[key] = _mark(file, value_node)
        return out

    def construct_sequence(loader: yaml.SafeLoader, node: yaml.SequenceNode) -> LocList:
        out = LocList(loader.construct_object(child, deep=True) for child in node.value)
        out.mark = _mark(file, node)
        out.item_marks = [_mark(file, child) for child in node.value]
        return out

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, construct_mapping)
    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, construct_sequence)
    return Loader


def load_yaml(text: str, file: str) -> Any:
    """Parse ``text``; a syntax error becomes a :class:`RecipeError` at its position."""
    try:
        return yaml.load(text, Loader=_make_loader(file))  # noqa: S506 - a SafeLoader subclass
    except yaml.MarkedYAMLError as exc:
        raise RecipeError([_syntax_problem(exc, file)]) from None
    except yaml.YAMLError as exc:
        raise RecipeError([Problem(Mark(file, 1, 1), (), f"YAML error: {exc}")]) from None


def _syntax_problem(exc: yaml.MarkedYAMLError, file: str) -> Problem:
    """Where a YAML syntax error really is, in plain words.

    PyYAML notices an unclosed ``{`` or ``[`` only at the next token it cannot take,
    often on a later line; the real problem is the line that opened it, so that is
    the position given, with where the parser stopped as a hint.
    """
    problem, context = exc.problem_mark, exc.context_mark
    what = (exc.problem or "invalid YAML").strip()

    def at(mark: Any) -> Mark:
        return Mark(file, mark.line + 1, mark.column + 1)

    opened = (exc.context or "").removeprefix("while parsing ").strip()
    if context is not None and opened.startswith("a flow ") and (problem is None or context.line < problem.line):
        kind = "mapping" if "mapping" in opened else "list"
        closer = "}" if kind == "mapping" else "]"
        stopped = f" (the parser stopped at {at(problem)}: {what})" if problem is not None else ""
        return Problem(at(context), (), f"YAML syntax error: this {kind} is not closed; "
                       f"add the missing '{closer}'{stopped}")
    where = at(problem) if problem is not None else at(context) if context is not None else Mark(file, 1, 1)
    hints: tuple[str, ...] = ()
    if exc.context and context is not None:
        hints = (f"{exc.context} that starts at {at(context)}",)
    if "'\\t'" in what:  # PyYAML shows a tab as its escape
        hints += ("YAML indents with spaces, not tabs",)
    return Problem(where, (), f"YAML syntax error: {what}", hints)


def mark_at(root: Any, path: tuple[str | int, ...], at_key: bool, fallback: Mark) -> Mark:
    """The position of the value (or key) at ``path``; the nearest existing parent otherwise."""
    node, mark = root, getattr(root, "mark", fallback)
    for i, part in enumerate(path):
        last = i == len(path) - 1
        if isinstance(node, LocDict) and part in node:
            mark = node.key_marks[part] if (last and at_key) else node.value_marks[part]
            node = node[part]
        elif isinstance(node, LocList) and isinstance(part, int) and 0 <= part < len(node):
            mark = node.item_marks[part]
            node = node[part]
        else:
            break
    return mark


def plain(value: Any) -> Any:
    """Strip positions: the same tree as plain dicts and lists."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


#: The largest recipe read: more is not a recipe (a device such as /dev/zero never ends).
MAX_RECIPE_BYTES = 16 << 20


def read_text(path: Path) -> str:
    try:
        return read_text_at_most(path, MAX_RECIPE_BYTES)
    except TooLarge:
        kind = special_kind(path)
        raise RecipeError([Problem(Mark(str(path), 1, 1), (), f"not a recipe: over {MAX_RECIPE_BYTES >> 20} MiB"
                                   + (f" (it is a {kind})" if kind else ""))]) from None
    except FileNotFoundError:
        raise RecipeError([Problem(Mark(str(path), 1, 1), (), "recipe file not found")]) from None
    except UnicodeDecodeError as exc:
        raise RecipeError([Problem(Mark(str(path), 1, 1), (), f"recipe is not UTF-8 text ({exc.reason})")]) from None
    except OSError as exc:  # a folder, no permission
        raise RecipeError([Problem(Mark(str(path), 1, 1), (), f"cannot read the recipe: {exc.strerror}")]) from None
