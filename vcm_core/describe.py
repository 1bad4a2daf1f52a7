"""Components and their parameters as text: ``vcm describe`` and the generated reference."""

from __future__ import annotations

import inspect
from typing import TYPE_CHECKING, Any

from vcm_core.params import TYPES, Param, Schema

if TYPE_CHECKING:
    from vcm_core.registry import ComponentInfo, Registry

#: Where a component's parameters go in a recipe, by kind.
WHERE = {"generator": "a step's `with:`", "shader": "a step's `with:`", "reducer": "a step's `with:`",
         "exporter": "an output's `with:`", "text_analyser": "its constructor"}


def param_type(param: Param) -> str:
    """``float``, ``choice (a, b)``, ``list of float``, ``mapping of path``, ``mapping``."""
    if param.type == "choice":
        return f"choice ({', '.join(param.choices or ())})"
    if param.type in ("list", "mapping") and param.item is not None:
        return f"{param.type} of {param_type(param.item)}"
    return param.type


def param_facts(param: Param) -> str:
    """Required or the default, the range and unit, and whether a file must exist."""
    unit = f" {param.unit}" if param.unit else ""
    numeric = isinstance(param.default, (int, float)) and not isinstance(param.default, bool)
    if param.required:
        facts = ["required"]
    else:
        facts = [f"default {_value(param.default)}{unit if numeric else ''}"]
    if param.min is not None or param.max is not None:
        lo = f"{param.min:g}" if param.min is not None else ""
        hi = f"{param.max:g}" if param.max is not None else ""
        facts.append(f"{lo}..{hi}{unit}")
    elif param.unit and not numeric:
        facts.append(f"in{unit}")
    if param.length is not None:
        facts.append(f"{param.length} entries")
    if param.nullable:
        facts.append("may be null")
    if param.must_exist:
        facts.append("the file must exist")
    return ", ".join(facts)


def _value(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if value == {} or value == []:
        return "{}" if isinstance(value, dict) else "[]"
    return repr(value) if not isinstance(value, str) else value


def schema_rows(schema: Schema, parents: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], Param]]:
    """``(key path, param)`` for every parameter, a nested mapping's fields after its key
    (``("join",)``, then ``("join", "table")``, ...)."""
    rows = []
    for name, param in schema.params.items():
        path = (*parents, name)
        rows.append((path, param))
        fields = param.fields if param.fields is not None else (
            param.item.fields if param.item is not None and param.item.fields is not None else None)
        if fields is not None:
            rows.extend(schema_rows(fields, path))
    return rows


def describe_component(info: ComponentInfo, registry: Registry | None = None) -> str:
    """One component as ``vcm describe`` prints it."""
    origin = info.plugin
    if registry is not None:
        dist = registry.hooks.distributions().get(info.plugin)
        if dist:
            origin = f"{info.plugin}: {dist[0]} {dist[1]}"
    lines = [f"{info.name}  ({info.kind}, from plugin {origin})"]
    if info.kind == "exporter":
        lines[0] = f"{info.name}  (exporter of format {info.cls.format!r}, from plugin {origin})"
    doc = inspect.cleandoc(info.cls.__doc__ or "")
    lines += ["", *("  " + line if line else "" for line in doc.splitlines())]
    rows = schema_rows(info.cls.params)
    lines.append("")
    if not rows:
        lines.append("  no parameters")
        return "\n".join(lines)
    lines.append(f"  parameters, in {WHERE.get(info.kind, 'its options')}:")
    width = max(2 * (len(path) - 1) + len(path[-1]) for path, _ in rows) + 2
    for path, param in rows:
        label = "  " * (len(path) - 1) + path[-1]
        lines.append(f"    {label:<{width}}{param_type(param)}; {param_facts(param)}")
        if param.help:
            lines.append(f"    {'':<{width}}{param.help}")
    return "\n".join(lines)


def types_table() -> list[str]:
    """The parameter types as Markdown table rows."""
    rows = ["| type | a recipe writes |", "| --- | --- |"]
    rows += [f"| `{name}` | {what} |" for name, what in TYPES.items()]
    return rows
