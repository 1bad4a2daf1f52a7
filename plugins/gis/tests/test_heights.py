"""Height rules: explicit height, else levels, else a type default; each says which."""

from __future__ import annotations

import collections

import pytest

from vcm_gis.heights import HeightRules, parse_length, resolve


@pytest.mark.parametrize("raw,metres", [("12", 12.0), ("12.5 m", 12.5), ("12,5", 12.5), ("40 ft", 12.192),
                                        ("40'", 12.192), ("12'6\"", 3.81), (7, 7.0), ("tall", None), ("", None)])
def test_parse_length(raw, metres):
    assert parse_length(raw) == (pytest.approx(metres) if metres is not None else None)


def resolved(attrs, **rules):
    counts = collections.Counter()
    return resolve(attrs, HeightRules(**rules), counts), counts


def test_explicit_height_wins():
    h, _ = resolved({"height": "21", "building:levels": "3"})
    assert (h.height_m, h.height_source) == (21.0, "field:height")


@pytest.mark.parametrize("field", ["HEIGHT", "height_ag", "RELH2"])
def test_height_fields_are_detected(field):
    h, _ = resolved({field: 9.5})
    assert h.height_source == f"field:{field}" and h.height_m == 9.5


def test_levels_times_storey_height_plus_roof_levels():
    h, _ = resolved({"building:levels": "4", "roof:levels": "1"}, storey_height_m=3.5)
    assert h.height_m == 17.5 and h.height_source == "levels:building:levels"


def test_type_default_then_plain_default():
    h, _ = resolved({"building": "garage"})
    assert (h.height_m, h.height_source) == (3.0, "type_default:garage")
    h, _ = resolved({"building": "yes"}, default_height_m=11.0)
    assert (h.height_m, h.height_source) == (11.0, "default")


def test_min_height_and_min_level():
    h, _ = resolved({"height": "30", "min_height": "12"})
    assert (h.min_height_m, h.min_height_source) == (12.0, "field:min_height")
    h, _ = resolved({"building:levels": "8", "building:min_level": "2"})
    assert (h.min_height_m, h.height_m) == (6.0, 24.0)


def test_named_fields_override_detection():
    h, _ = resolved({"h_total": 33.0, "height": 3.0}, height_field="h_total")
    assert h.height_m == 33.0


def test_zero_height_falls_back():
    h, counts = resolved({"height": 0, "building": "house"})
    assert h.height_source == "type_default:house" and counts["height_rejected.zero"] == 1
