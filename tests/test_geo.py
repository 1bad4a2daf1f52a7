"""The local ENU frame: metric, centred on the origin, on the WGS 84 datum, reversible."""

from __future__ import annotations

import numpy as np
import pytest
from pyproj import CRS

from vcm_core.geo import GeoFrame, GeoPoint


def test_origin_is_zero_and_axes_point_east_and_north():
    frame = GeoFrame(GeoPoint(60.1699, 24.9384))
    e, n = frame.lonlat_to_local(np.array([24.9384, 24.9384, 24.9484]), np.array([60.1699, 60.1799, 60.1699]))
    assert abs(e[0]) < 1e-9 and abs(n[0]) < 1e-9
    assert abs(e[1]) < 1e-6 and n[1] == pytest.approx(1113.5, abs=2)  # 0.01 deg of latitude
    assert n[2] == pytest.approx(0.3, abs=1) and e[2] == pytest.approx(555.7, abs=2)


@pytest.mark.parametrize("epsg,x,y", [(27700, 530000.0, 180000.0), (32632, 681000.0, 5224000.0),
                                      (3857, 2776000.0, 8438000.0)])
def test_round_trip_within_a_centimetre(epsg, x, y):
    crs = CRS.from_epsg(epsg)
    from vcm_core.geo import lonlat_centre

    frame = GeoFrame(lonlat_centre(crs, x, y, x, y))
    xs = x + np.linspace(-800, 800, 50)
    ys = y + np.linspace(-800, 800, 50)
    e, n = frame.to_local(crs, xs, ys)
    bx, by = frame.from_local(crs, e, n)
    # Datum shifts (OSGB36 -> WGS 84 by Helmert) are not exactly invertible: ~1 mm.
    assert np.max(np.hypot(bx - xs, by - ys)) < 0.01


def test_bad_position_is_refused():
    with pytest.raises(ValueError):
        GeoPoint(95.0, 0.0)


def test_datum_shift_is_applied():
    """The frame is on WGS 84, so OSGB36 grid coordinates move by the datum shift."""
    from pyproj import Transformer

    lon, lat = Transformer.from_crs(27700, 4326, always_xy=True).transform(530000.0, 180000.0)
    frame = GeoFrame(GeoPoint(lat, lon))
    e, n = frame.to_local(CRS.from_epsg(27700), np.array([530000.0]), np.array([180000.0]))
    assert abs(e[0]) < 0.01 and abs(n[0]) < 0.01
