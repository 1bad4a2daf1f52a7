"""Attribute handling: joining a separate table, and the age and use of a building."""

from __future__ import annotations

import csv
import re
from pathlib import Path
from typing import Any

from vcm_core.errors import InputError
from vcm_gis.features import Feature
from vcm_gis.heights import find_field

YEAR_FIELDS = ("year", "start_date", "construction_year", "year_built", "yearbuilt", "built", "baujahr")
USE_FIELDS = ("1st_use", "use", "building:use", "landuse", "land_use", "usage")
_YEAR = re.compile(r"(?<!\d)(1[0-9]{3}|20[0-9]{2})(?!\d)")


def year_built(attrs: dict[str, Any]) -> int | None:
    """A construction year from ``YEAR``, ``start_date`` (``1910``, ``1910-05``, ``~1900``)..."""
    name = find_field(attrs, YEAR_FIELDS)
    if name is None or attrs[name] in (None, ""):
        return None
    value = attrs[name]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return int(value) if 1000 <= value <= 2100 else None
    m = _YEAR.search(str(value))
    return int(m.group(1)) if m else None


def land_use(attrs: dict[str, Any]) -> str | None:
    name = find_field(attrs, USE_FIELDS)
    if name is None or attrs[name] in (None, ""):
        return None
    return str(attrs[name])


def read_table(path: Path) -> tuple[list[str], list[list[Any]]]:
    """Field names and rows from a .dbf or .csv attribute table."""
    if not path.exists():
        raise InputError(f"{path}: attribute table not found")
    if path.suffix.lower() == ".dbf":
        from vcm_gis.readers.shapefile import read_dbf_table

        return read_dbf_table(path)
    if path.suffix.lower() == ".csv":
        try:
            with path.open(newline="", encoding="utf-8-sig") as fh:
                rows = list(csv.reader(fh))
        except UnicodeDecodeError as exc:
            raise InputError(f"{path}: not UTF-8 text: {exc}") from None
        if not rows:
            raise InputError(f"{path}: empty table")
        return rows[0], rows[1:]
    raise InputError(f"{path}: attribute tables must be .dbf or .csv")


def join_table(features: list[Feature], path: Path, on: str, table_on: str | None) -> tuple[int, int]:
    """Add the table's fields to each feature whose ``on`` value matches; return (matched, rows).

    A table field whose name the feature already has is added as ``<name>_joined``.
    """
    names, rows = read_table(path)
    key = table_on or on
    if key not in names:
        raise InputError(f"{path}: no field {key!r} to join on; fields: {', '.join(names)}")
    k = names.index(key)
    index: dict[str, dict[str, Any]] = {}
    for row in rows:
        index[str(row[k]).strip()] = dict(zip(names, row))
    matched = 0
    for f in features:
        if on not in f.attributes:
            raise InputError(f"join on {on!r}: the source has no such field; "
                             f"fields: {', '.join(f.attributes)}")
        row = index.get(str(f.attributes[on]).strip())
        if row is None:
            continue
        matched += 1
        for name, value in row.items():
            if name == key:
                continue
            f.attributes[name if name not in f.attributes else f"{name}_joined"] = value
    return matched, len(rows)
