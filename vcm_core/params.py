"""Typed parameter schemas: what each component accepts, with units, ranges and help.

A component declares ``params = Schema(name=Param(...), ...)``. The recipe validator
checks a step's ``with:`` mapping against it, so every component gets the same
errors (unknown key with close matches, wrong type, out of range) for free.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from vcm_core.filenames import name_problem, special_kind

_REQUIRED = object()

#: Parameter types a schema understands, and what a recipe writes for each.
TYPES = {
    "str": "a string",
    "int": "an integer",
    "float": "a number",
    "bool": "true or false",
    "path": "a file path (relative to the recipe)",
    "choice": "one of a fixed set of strings",
    "list": "a list",
    "mapping": "a mapping",
    "any": "any value",
}


@dataclass(frozen=True)
class Issue:
    """One problem found while validating values against a schema."""

    path: tuple[str | int, ...]
    message: str
    hints: tuple[str, ...] = ()
    at_key: bool = False  # point at the key itself rather than at its value


@dataclass(frozen=True)
class Param:
    """One parameter of a component: its type, default, unit, range and help text.

    Arguments, all but ``type`` optional:

    - ``type``: one of :data:`TYPES` (``str``, ``int``, ``float``, ``bool``, ``path``,
      ``choice``, ``list``, ``mapping``, ``any``).
    - ``default``: the value when a recipe leaves the key out; without one the key is
      required. A default of ``None`` also lets the recipe write ``null``.
    - ``help``: one line for ``vcm describe`` and the reference; the contract suite
      requires it.
    - ``unit``: the unit of a number (``"m"``, ``"deg"``), shown in errors and docs.
    - ``min``, ``max``: the inclusive range of an ``int`` or ``float``.
    - ``choices``: the strings a ``choice`` accepts.
    - ``item``: the :class:`Param` every entry of a ``list``, or every value of a
      ``mapping`` whose keys are free (``{2: roof.png}``), is checked against.
    - ``length``: the number of entries a ``list`` must have (a position's two).
    - ``fields``: the :class:`Schema` a ``mapping``'s named keys are checked against
      (with neither ``fields`` nor ``item``, any mapping is taken as it is).
    - ``nullable``: ``null`` is accepted even though the default is not ``None``.
    - ``must_exist``: for a ``path``, the file must exist when the recipe is
      validated (inputs such as a step's source), so ``vcm validate`` finds it missing.
    """

    type: str
    default: Any = _REQUIRED
    help: str = ""
    unit: str | None = None
    min: float | None = None
    max: float | None = None
    choices: tuple[str, ...] | None = None
    item: Param | None = None
    fields: Schema | None = None
    nullable: bool = False
    must_exist: bool = False
    length: int | None = None

    def __post_init__(self) -> None:
        if self.type not in TYPES:
            close = difflib.get_close_matches(str(self.type), list(TYPES), n=1, cutoff=0.5)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ValueError(f"unknown parameter type {self.type!r}{hint}; "
                             f"the types are: {', '.join(TYPES)}")
        if self.type == "choice" and not self.choices:
            raise ValueError("a choice parameter needs choices=(...)")
        if self.must_exist and self.type != "path":
            raise ValueError(f"must_exist is for path parameters, not {self.type}")
        if self.item is not None and self.type not in ("list", "mapping"):
            raise ValueError(f"item= is for list and mapping parameters, not {self.type}")
        if self.item is not None and self.fields is not None:
            raise ValueError("give a mapping either fields= (named keys) or item= (any keys), not both")
        if self.fields is not None and self.type != "mapping":
            raise ValueError(f"fields= is for mapping parameters, not {self.type}")
        if self.length is not None and self.type != "list":
            raise ValueError(f"length= is for list parameters, not {self.type}")

    @property
    def required(self) -> bool:
        return self.default is _REQUIRED

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description, as ``vcm plugins --json`` prints it."""
        out: dict[str, Any] = {"type": self.type, "help": self.help}
        if self.required:
            out["required"] = True
        else:
            out["default"] = self.default
        for key in ("unit", "min", "max"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        if self.choices:
            out["choices"] = list(self.choices)
        if self.item is not None:
            out["item"] = self.item.describe()
        if self.fields is not None:
            out["fields"] = self.fields.describe()
        if self.nullable:
            out["nullable"] = True
        if self.must_exist:
            out["must_exist"] = True
        if self.length is not None:
            out["length"] = self.length
        return out

    def check(self, value: Any, path: tuple[str | int, ...], base: Path | None) -> tuple[Any, list[Issue]]:
        """Return the value converted to its type, and the problems found."""
        if value is None:
            if self.nullable or self.default is None:
                return None, []
            return None, [Issue(path, f"must be {TYPES[self.type]}, got null")]
        kind = self.type
        if kind == "any":
            return value, []
        if kind == "bool":
            if isinstance(value, bool):
                return value, []
            return None, [Issue(path, f"must be true or false, got {_show(value)}")]
        if kind in ("int", "float"):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                return None, [Issue(path, f"must be {TYPES[kind]}, got {_show(value)}", _number_hint(value))]
            if kind == "int" and not float(value).is_integer():
                return None, [Issue(path, f"must be an integer, got {value!r}")]
            if not math.isfinite(value):
                return None, [Issue(path, f"must be a finite number, got {value!r}")]
            value = int(value) if kind == "int" else float(value)
            unit = f" {self.unit}" if self.unit else ""
            if self.min is not None and value < self.min:
                return None, [Issue(path, f"must be at least {self.min:g}{unit}, got {value:g}")]
            if self.max is not None and value > self.max:
                return None, [Issue(path, f"must be at most {self.max:g}{unit}, got {value:g}")]
            return value, []
        if kind == "path" and isinstance(value, Path):
            return value, self._existence(value, path)
        if kind in ("str", "path", "choice"):
            if not isinstance(value, str):
                return None, [Issue(path, f"must be {TYPES[kind]}, got {_show(value)}",
                                    _text_hint(value, clock="HH:MM" in self.help))]
            if kind == "path":
                resolved = base / value if base is not None else Path(value)
                return resolved, self._existence(resolved, path)
            if kind == "choice" and value not in (self.choices or ()):
                close = difflib.get_close_matches(value, self.choices or (), n=3, cutoff=0.5)
                hints = (f"did you mean: {', '.join(close)}?",) if close else ()
                allowed = ", ".join(self.choices or ())
                return None, [Issue(path, f"must be one of {allowed}; got {value!r}", hints)]
            return value, []
        if kind == "list":
            if not isinstance(value, list):
                return None, [Issue(path, f"must be a list, got {_show(value)}")]
            if self.length is not None and len(value) != self.length:
                return None, [Issue(path, f"must have {self.length} entries, got {len(value)}",
                                    (self.help,) if self.help else ())]
            if self.item is None:
                return list(value), []
            out, issues = [], []
            for i, entry in enumerate(value):
                converted, found = self.item.check(entry, (*path, i), base)
                out.append(converted)
                issues.extend(found)
            return out, issues
        # mapping
        if not isinstance(value, Mapping):
            return None, [Issue(path, f"must be a mapping, got {_show(value)}")]
        if self.fields is not None:
            return self.fields.validate(value, path, base)
        if self.item is None:
            return dict(value), []
        out_map, issues = {}, []
        for key, entry in value.items():
            converted, found = self.item.check(entry, (*path, key), base)
            out_map[key] = converted
            issues.extend(found)
        return out_map, issues

    def _existence(self, file: Path, path: tuple[str | int, ...]) -> list[Issue]:
        """A missing input file, with the nearest names in its folder."""
        if not self.must_exist:
            return []
        unnamable = name_problem(file)
        if unnamable:
            return [Issue(path, unnamable)]
        if file.is_file():
            return []
        if file.is_dir():
            return [Issue(path, f"{file} is a folder, not a file")]
        kind = special_kind(file)
        if kind is not None:  # /dev/zero, a pipe: a reader would wait on it or never finish
            return [Issue(path, f"{file} is a {kind}, not a file")]
        folder = file.parent
        if not folder.is_dir():
            return [Issue(path, f"file not found: {file} (no folder {folder})")]
        names = sorted(p.name for p in folder.iterdir() if p.is_file())
        close = difflib.get_close_matches(file.name, names, n=3, cutoff=0.5)
        hints = (f"did you mean: {', '.join(close)}?",) if close else ()
        return [Issue(path, f"file not found: {file}", hints)]


def repeated_names(entries: list[dict[str, Any]], key: str, noun: str) -> list[Issue]:
    """An :class:`Issue` at each of ``entries`` (the mappings of the list parameter ``key``)
    whose ``name`` an earlier one has: "room 'lobby' is named twice (rooms[0])"."""
    first: dict[Any, int] = {}
    issues = []
    for k, entry in enumerate(entries):
        name = entry.get("name")
        if name in first:
            issues.append(Issue((key, k, "name"), f"{noun} {name!r} is named twice ({key}[{first[name]}])"))
        first.setdefault(name, k)
    return issues


def _number_hint(value: Any) -> tuple[str, ...]:
    """A hint for a number YAML read as text: YAML 1.1 (PyYAML's) wants a dot in an
    exponent's mantissa, so ``1e6`` is the string "1e6" and ``1.0e+6`` the number."""
    if not isinstance(value, str):
        return ()
    try:
        number = float(value)
    except ValueError:
        return ()
    if not math.isfinite(number):
        return ()
    mantissa, e, exponent = value.strip().lower().partition("e")
    if not e:
        return (f"write it without quotes: {value.strip()}",)
    mantissa = mantissa if "." in mantissa else mantissa + ".0"
    exponent = exponent if exponent[:1] in "+-" else "+" + exponent
    return (f"YAML reads {value} as text; write it as {mantissa}e{exponent}",)


def _text_hint(value: Any, clock: bool) -> tuple[str, ...]:
    """A hint for text YAML 1.1 read as something else: a date (2026-06-21), or, for a
    parameter that takes a time of day (``clock``), a time read as a base-60 number
    (10:00 is 600)."""
    import datetime

    if isinstance(value, (datetime.date, datetime.datetime)):
        return (f"YAML reads {value.isoformat()} as a date; quote it: '{value.isoformat()}'",)
    if clock and isinstance(value, int) and not isinstance(value, bool) and 60 <= value < 24 * 3600:
        hours, rest = divmod(value, 3600)
        minutes, seconds = divmod(rest, 60)
        written = f"{hours}:{minutes:02d}:{seconds:02d}" if hours else f"{minutes}:{seconds:02d}"
        return (f"if you wrote a time such as {written}, quote it: YAML 1.1 reads it as the base-60 number "
                f"{value}",)
    return ()


def _show(value: Any) -> str:
    kind = {bool: "a boolean", int: "an integer", float: "a number", str: "a string",
            list: "a list", dict: "a mapping"}
    for base, name in kind.items():
        if isinstance(value, base):
            return f"{name} ({value!r})" if base in (bool, int, float, str) else name
    return type(value).__name__


class Schema:
    """An ordered set of named parameters."""

    def __init__(self, **params: Param) -> None:
        self.params: dict[str, Param] = dict(params)

    def __repr__(self) -> str:
        return f"Schema({', '.join(self.params)})"

    def __iter__(self) -> Iterator[str]:
        return iter(self.params)

    def __getitem__(self, name: str) -> Param:
        return self.params[name]

    def defaults(self) -> dict[str, Any]:
        return {k: p.default for k, p in self.params.items() if not p.required}

    def describe(self) -> dict[str, Any]:
        return {name: p.describe() for name, p in self.params.items()}

    def validate(
        self, values: Mapping[str, Any], path: tuple[str | int, ...] = (), base: Path | None = None
    ) -> tuple[dict[str, Any], list[Issue]]:
        """Check ``values``; return them converted, with defaults filled, and the problems."""
        out: dict[str, Any] = {}
        issues: list[Issue] = []
        for key in values:
            if key not in self.params:
                close = difflib.get_close_matches(str(key), list(self.params), n=3, cutoff=0.5)
                hint = f"did you mean: {', '.join(close)}?" if close else (
                    f"known keys: {', '.join(self.params) or '(none)'}")
                if isinstance(key, bool):
                    hint = ("YAML reads an unquoted yes/no/on/off/true/false as a boolean; "
                            "quote the key if you meant a name. " + hint)
                issues.append(Issue((*path, key), f"unknown key {key!r}", (hint,), at_key=True))
        for name, param in self.params.items():
            if name in values:
                converted, found = param.check(values[name], (*path, name), base)
                issues.extend(found)
                out[name] = converted
            elif param.required:
                issues.append(Issue(path, f"missing required key {name!r}", (param.help,) if param.help else ()))
            elif param.fields is not None and isinstance(param.default, dict):
                # A mapping left out gets its fields' defaults too, as one written empty does.
                out[name], _ = param.fields.validate(param.default, (*path, name), base)
            else:
                out[name] = param.default
        return out, issues
