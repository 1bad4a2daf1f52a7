"""From a building's attributes (OSM tags or fields of the same names) to a roof."""

from __future__ import annotations

import math
from typing import Any

from vcm_building_creator import roofs
from vcm_gis.heights import parse_length


def roof_from_attributes(attrs: dict[str, Any], default_shape: str) -> tuple[str, str | None]:
    """The shape to build and, when the tag's shape is not built exactly, a report key."""
    raw = attrs.get("roof:shape")
    if raw in (None, ""):
        return default_shape, None
    value = str(raw).strip().lower().replace(" ", "_")
    found = roofs.osm_shape(value)
    if found is None:
        return default_shape, "roof.unknown_shape"
    shape, exact = found
    return shape, None if exact else f"roof.approximated.{value}->{shape}"


_COMPASS = {name: i * 22.5 for i, name in enumerate(
    ("N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE", "S", "SSW", "SW", "WSW", "W", "WNW", "NW", "NNW"))}


def roof_direction(attrs: dict[str, Any]) -> float | None:
    """roof:direction in degrees clockwise from north (a number or a compass point), or None."""
    raw = attrs.get("roof:direction")
    if raw in (None, ""):
        return None
    text = str(raw).strip().upper()
    if text in _COMPASS:
        return _COMPASS[text]
    try:
        value = float(text)
    except ValueError:
        return None
    return value % 360.0 if math.isfinite(value) else None


def roof_across(attrs: dict[str, Any]) -> bool:
    """Whether roof:orientation turns the ridge across the building."""
    return str(attrs.get("roof:orientation") or "").strip().lower() == "across"


def roof_height(attrs: dict[str, Any], storey_m: float, default_m: float) -> float:
    """roof:height, else roof:levels x storey height, else the default."""
    h = parse_length(attrs.get("roof:height"))
    if h is not None and 0 <= h < 300:
        return h
    levels = parse_length(attrs.get("roof:levels"))
    if levels is not None and 0 <= levels < 50:
        return levels * storey_m
    return default_m
