"""Formulas 1 and 2, case by case, against values computed by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vcm_aerial.viewing import (
    Geometry,
    height_from_shadow,
    lean_ratio,
    perpendicular_image_angle,
    shadow_case,
    shadow_width,
    unit,
)


class TestFormula1:
    def test_nadir_keeps_right_angles(self):
        for line in (0.0, 17.0, 45.0, 90.0, 133.0):
            assert perpendicular_image_angle(line, 0.0, 70.0) == pytest.approx((line + 90.0) % 180.0)

    def test_foreshortened_by_hand(self):
        # off nadir 60 deg: cos^2 = 1/4. A line at 45 deg to the view's azimuth:
        # tan(phi_perp) = -1 / (1/4 * tan 45) = -4, phi_perp = 180 - atan(4) = 104.036 deg.
        assert perpendicular_image_angle(45.0, 60.0, 0.0) == pytest.approx(180.0 - math.degrees(math.atan(4.0)))
        # The same relative to a view azimuth of 30 deg.
        assert perpendicular_image_angle(75.0, 60.0, 30.0) == pytest.approx(30.0 + 104.0362, abs=1e-3)
        # off nadir 30 deg (cos^2 = 3/4), a line at 60 deg: tan = -1 / (0.75 * sqrt 3) = -0.7698.
        expected = 180.0 - math.degrees(math.atan(1.0 / (0.75 * math.sqrt(3.0))))
        assert perpendicular_image_angle(60.0, 30.0, 0.0) == pytest.approx(expected)

    def test_lines_along_and_across_the_view_stay_perpendicular(self):
        # Foreshortening along the view azimuth keeps those two directions apart by 90.
        assert perpendicular_image_angle(20.0, 50.0, 20.0) == pytest.approx(110.0)
        assert perpendicular_image_angle(110.0, 50.0, 20.0) == pytest.approx(20.0)

    def test_perpendicular_of_perpendicular_is_the_line(self):
        for line in (5.0, 44.0, 71.0, 160.0):
            back = perpendicular_image_angle(perpendicular_image_angle(line, 40.0, 15.0), 40.0, 15.0)
            assert back == pytest.approx(line % 180.0)

    def test_orthorectified_images_see_no_foreshortening(self):
        assert Geometry(150.0, 40.0, 25.0, 80.0, orthorectified=True).foreshortening_deg() == 0.0
        assert Geometry(150.0, 40.0, 25.0, 80.0, orthorectified=False).foreshortening_deg() == 25.0


TAN30 = math.tan(math.radians(30.0))


class TestFormula2:
    # The sun at 45 deg (cot = 1) in the south: the shadow falls north (azimuth 0).

    def test_nadir(self):
        g = Geometry(180.0, 45.0)
        assert shadow_case(g) == "nadir"
        assert height_from_shadow(10.0, g) == pytest.approx(10.0)
        # Sun at 30 deg: a 10 m building casts 10 * cot 30 = 17.32 m.
        assert height_from_shadow(17.3205, Geometry(180.0, 30.0)) == pytest.approx(10.0, abs=1e-3)

    def test_lean_across(self):
        g = Geometry(180.0, 45.0, off_nadir_deg=30.0, view_azimuth_deg=270.0)  # leans east
        assert shadow_case(g) == "lean_across"
        assert lean_ratio(g) == pytest.approx(0.0, abs=1e-12)
        assert height_from_shadow(10.0, g) == pytest.approx(10.0)

    def test_lean_away(self):
        # The sensor in the north: the roof leans south, away from its shadow, and the
        # dark north wall shows: W = h (1 + tan 30) = 15.774 for 10 m.
        g = Geometry(180.0, 45.0, off_nadir_deg=30.0, view_azimuth_deg=0.0)
        assert shadow_case(g) == "lean_away"
        assert height_from_shadow(10.0 * (1.0 + TAN30), g) == pytest.approx(10.0)

    def test_lean_toward(self):
        # The sensor in the south: the roof leans north over its shadow: W = h (1 - tan 30).
        g = Geometry(180.0, 45.0, off_nadir_deg=30.0, view_azimuth_deg=180.0)
        assert shadow_case(g) == "lean_toward"
        assert height_from_shadow(10.0 * (1.0 - TAN30), g) == pytest.approx(10.0)

    def test_hidden(self):
        # Sun at 60 deg (cot = 0.577) and a lean of tan 40 = 0.839 over the shadow: hidden.
        g = Geometry(180.0, 60.0, off_nadir_deg=40.0, view_azimuth_deg=180.0)
        assert shadow_case(g) == "hidden"
        assert height_from_shadow(3.0, g) is None
        assert shadow_width(10.0, g) == 0.0

    def test_an_edge_at_an_angle(self):
        # Leaning east, measured along north from an edge facing north-east:
        # (v . n) / (s . n) = 0.7071 / 0.7071 = 1, so W = h (1 - tan 30).
        g = Geometry(180.0, 45.0, off_nadir_deg=30.0, view_azimuth_deg=270.0)
        normal = unit(45.0)
        assert lean_ratio(g, normal) == pytest.approx(1.0)
        assert shadow_case(g, normal) == "lean_toward"
        assert height_from_shadow(10.0 * (1.0 - TAN30), g, normal) == pytest.approx(10.0)
        # ... and from one facing north-west the lean uncovers: W = h (1 + tan 30).
        assert height_from_shadow(10.0 * (1.0 + TAN30), g, unit(315.0)) == pytest.approx(10.0)

    def test_no_elevation_no_height(self):
        assert height_from_shadow(10.0, Geometry(180.0, None)) is None

    def test_forwards_and_back(self):
        for g in (Geometry(150.0, 35.0, 12.0, 100.0), Geometry(210.0, 55.0, 25.0, 300.0)):
            assert height_from_shadow(shadow_width(17.0, g), g) == pytest.approx(17.0)

    def test_roof_shift(self):
        g = Geometry(180.0, 45.0, off_nadir_deg=30.0, view_azimuth_deg=90.0)  # sensor east, roof leans west
        np.testing.assert_allclose(g.roof_shift_m(10.0), [-10.0 * TAN30, 0.0], atol=1e-12)
