"""Which height each building gets, and which rule gave it.

In order: an explicit height (an OSM ``height`` tag or a height field), else levels
times the storey height, else a default for the building's type. Each rule's value
is checked (finite, not negative, not absurd); a bad value is counted and the next
rule is tried.
"""

from __future__ import annotations

import collections
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

#: Field names taken as a height in metres, compared case-insensitively.
HEIGHT_FIELDS = ("height", "height_ag", "relh2", "hgt", "bldg_hgt", "bldgheight", "bld_height",
                 "building_height", "measuredheight", "hoehe", "hauteur")
#: Field names taken as a count of storeys above ground.
LEVEL_FIELDS = ("building:levels", "building_levels", "levels", "floors_ag", "floors", "num_floors",
                "storeys", "stories", "nlevels")
MIN_HEIGHT_FIELDS = ("min_height",)
MIN_LEVEL_FIELDS = ("building:min_level", "min_level")
ROOF_LEVEL_FIELDS = ("roof:levels",)
TYPE_FIELDS = ("building", "building:part", "type", "bldg_type", "category", "1st_use", "use")

#: Tallest plausible building; taller values are data errors (the tallest is 828 m).
MAX_HEIGHT_M = 1000.0

#: Typical heights by OSM building value, for buildings with neither height nor levels.
TYPE_DEFAULTS_M = {
    "house": 7.0, "detached": 7.0, "semidetached_house": 7.0, "terrace": 8.0, "bungalow": 4.0,
    "residential": 12.0, "apartments": 15.0, "dormitory": 15.0, "hotel": 18.0,
    "commercial": 12.0, "office": 15.0, "retail": 6.0, "supermarket": 7.0, "kiosk": 3.0,
    "industrial": 9.0, "warehouse": 9.0, "factory": 10.0, "garage": 3.0, "garages": 3.0,
    "carport": 2.5, "shed": 2.5, "hut": 3.0, "cabin": 3.5, "roof": 4.0, "greenhouse": 3.5,
    "barn": 7.0, "farm_auxiliary": 5.0, "church": 18.0, "cathedral": 30.0, "chapel": 8.0,
    "mosque": 15.0, "temple": 12.0, "school": 10.0, "university": 15.0, "college": 12.0,
    "kindergarten": 5.0, "hospital": 20.0, "public": 12.0, "civic": 12.0, "government": 15.0,
    "train_station": 10.0, "transportation": 8.0, "parking": 10.0, "service": 3.5,
    "transformer_tower": 6.0, "stadium": 20.0, "sports_hall": 10.0,
}

_NUMBER = re.compile(r"^\s*([-+]?\d+(?:[.,]\d+)?)\s*(m|meters?|metres?|ft|feet|')?\s*$", re.IGNORECASE)
_FEET_INCHES = re.compile(r"^\s*(\d+)\s*'\s*(\d+(?:\.\d+)?)\s*\"\s*$")


def parse_length(value: Any) -> float | None:
    """Metres from ``12``, ``"12.5"``, ``"12 m"``, ``"40 ft"``, ``"40'"``, ``"12'6\\""``; else None."""
    if value is None or isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    text = str(value).strip()
    if not text:
        return None
    m = _FEET_INCHES.match(text)
    if m:
        return (int(m.group(1)) * 12 + float(m.group(2))) * 0.0254
    m = _NUMBER.match(text)
    if not m:
        return None
    number = float(m.group(1).replace(",", "."))
    unit = (m.group(2) or "m").lower()
    return number * 0.3048 if unit in ("ft", "feet", "'") else number


def find_field(attrs: Mapping[str, Any], candidates: tuple[str, ...]) -> str | None:
    """The first of ``candidates`` among ``attrs``' keys, compared case-insensitively."""
    return _find(tuple(attrs), candidates)


@lru_cache(maxsize=4096)
def _find(keys: tuple[str, ...], candidates: tuple[str, ...]) -> str | None:
    # Features of one source share their keys, so this runs once per source and rule.
    lower = {str(k).lower(): k for k in keys}
    for name in candidates:
        if name in lower:
            return lower[name]
    return None


def _problem(value: float | None) -> str | None:
    if value is None:
        return "unreadable"
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "infinite"
    if value < 0:
        return "negative"
    if value > MAX_HEIGHT_M:
        return "absurd"
    return None


@dataclass(frozen=True)
class HeightRules:
    """The recipe's height options."""

    storey_height_m: float = 3.0
    default_height_m: float = 9.0
    height_field: str | None = None
    levels_field: str | None = None
    min_height_field: str | None = None


@dataclass
class Heights:
    height_m: float
    height_source: str
    min_height_m: float
    min_height_source: str
    levels: float | None = None
    building_type: str | None = None


def resolve(attrs: Mapping[str, Any], rules: HeightRules, counts: collections.Counter) -> Heights | None:
    """Heights for one building; None when its base is not below its top (counted)."""
    storey = rules.storey_height_m
    height = source = None
    field = rules.height_field or find_field(attrs, HEIGHT_FIELDS)
    if field is not None and attrs.get(field) not in (None, ""):
        value = parse_length(attrs[field])
        problem = _problem(value)
        if problem is None and value == 0:
            problem = "zero"
        if problem:
            counts[f"height_rejected.{problem}"] += 1
        else:
            height, source = value, f"field:{field}"
    levels = None
    lfield = rules.levels_field or find_field(attrs, LEVEL_FIELDS)
    if lfield is not None and attrs.get(lfield) not in (None, ""):
        levels = parse_length(attrs[lfield])
        if _problem(levels) or levels == 0 or (levels is not None and levels > 300):
            counts["levels_rejected"] += 1
            levels = None
    if height is None and levels is not None:
        roof_field = find_field(attrs, ROOF_LEVEL_FIELDS)
        roof_levels = parse_length(attrs.get(roof_field)) if roof_field else None
        roof_levels = roof_levels if roof_levels is not None and _problem(roof_levels) is None else 0.0
        height, source = (levels + roof_levels) * storey, f"levels:{lfield}"
    tfield = find_field(attrs, TYPE_FIELDS)
    btype = str(attrs[tfield]).strip().lower() if tfield and attrs.get(tfield) not in (None, "") else None
    if height is None:
        if btype in TYPE_DEFAULTS_M:
            height, source = TYPE_DEFAULTS_M[btype], f"type_default:{btype}"
        else:
            height, source = rules.default_height_m, "default"

    min_height, min_source = 0.0, "ground"
    mfield = rules.min_height_field or find_field(attrs, MIN_HEIGHT_FIELDS)
    if mfield is not None and attrs.get(mfield) not in (None, ""):
        value = parse_length(attrs[mfield])
        problem = _problem(value)
        if problem:
            counts[f"min_height_rejected.{problem}"] += 1
        else:
            min_height, min_source = value, f"field:{mfield}"
    if min_source == "ground":
        mlfield = find_field(attrs, MIN_LEVEL_FIELDS)
        if mlfield is not None and attrs.get(mlfield) not in (None, ""):
            value = parse_length(attrs[mlfield])
            if _problem(value) is None:
                min_height, min_source = value * storey, f"levels:{mlfield}"
            else:
                counts["min_height_rejected.levels"] += 1
    if min_height >= height:
        counts["skipped.min_height_not_below_height"] += 1
        return None
    return Heights(float(height), source, float(min_height), min_source, levels, btype)
