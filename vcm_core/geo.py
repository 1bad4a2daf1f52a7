"""Geo-reference: the scene's origin on Earth and its local metric frame.

The local frame is east-north-up (ENU) in metres around the origin. East and north
come from a transverse Mercator projection centred on the origin (scale 1 there),
so distances and angles are true to well under a millimetre per 100 m inside a
city; up is height above the ellipsoid minus the origin's height. Exporters map
ENU onto glTF's y-up axes as ``(x, y, z) = (east, up, -north)``, a proper rotation,
so glTF's +z points south and a viewer's default camera looks north.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from pyproj import CRS, Transformer

WGS84 = CRS.from_epsg(4326)


@dataclass(frozen=True)
class GeoPoint:
    """A point on Earth (WGS 84 degrees, metres above the ellipsoid)."""

    lat: float
    lon: float
    height: float = 0.0
    label: str = ""

    def __post_init__(self) -> None:
        if not (-90.0 <= self.lat <= 90.0) or not (-180.0 <= self.lon <= 180.0):
            raise ValueError(f"not a WGS 84 position: lat={self.lat}, lon={self.lon}")


@lru_cache(maxsize=64)
def _transformer(src_wkt: str, dst_wkt: str) -> Transformer:
    return Transformer.from_crs(CRS.from_wkt(src_wkt), CRS.from_wkt(dst_wkt), always_xy=True)


class GeoFrame:
    """The scene's local east-north-up frame around an origin."""

    def __init__(self, origin: GeoPoint) -> None:
        self.origin = origin
        self.crs = CRS.from_proj4(
            f"+proj=tmerc +lat_0={origin.lat!r} +lon_0={origin.lon!r} +k=1 +x_0=0 +y_0=0 "
            "+datum=WGS84 +units=m +no_defs +type=crs"
        )
        self._wkt = self.crs.to_wkt()
        self._proj4 = (f"+proj=tmerc +lat_0={origin.lat!r} +lon_0={origin.lon!r} +k=1 +x_0=0 +y_0=0 "
                       "+datum=WGS84 +units=m +no_defs")

    def __repr__(self) -> str:
        return f"GeoFrame(lat={self.origin.lat}, lon={self.origin.lon}, height={self.origin.height})"

    def to_local(self, crs: CRS, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Project coordinates given in ``crs`` (x=easting/longitude) to east, north metres."""
        t = _transformer(crs.to_wkt(), self._wkt)
        e, n = t.transform(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        return np.asarray(e), np.asarray(n)

    def from_local(self, crs: CRS, east: np.ndarray, north: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The inverse of :meth:`to_local`."""
        t = _transformer(self._wkt, crs.to_wkt())
        x, y = t.transform(np.asarray(east, dtype=np.float64), np.asarray(north, dtype=np.float64))
        return np.asarray(x), np.asarray(y)

    def lonlat_to_local(self, lon: np.ndarray, lat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.to_local(WGS84, lon, lat)

    def local_to_lonlat(self, east: np.ndarray, north: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.from_local(WGS84, east, north)

    def describe(self) -> dict[str, object]:
        """The JSON-ready description that exporters put into scene extras."""
        return {
            "origin": {"lat": self.origin.lat, "lon": self.origin.lon, "height_m": self.origin.height},
            "crs": self._proj4,
            "crs_wkt": self._wkt,
            "frame": "ENU metres; glTF (x, y, z) = (east, up, -north)",
        }


def lonlat_centre(crs: CRS, xmin: float, ymin: float, xmax: float, ymax: float) -> GeoPoint:
    """The WGS 84 point at the centre of a bounding box given in ``crs``."""
    t = _transformer(crs.to_wkt(), WGS84.to_wkt())
    lon, lat = t.transform((xmin + xmax) / 2.0, (ymin + ymax) / 2.0)
    return GeoPoint(lat=float(lat), lon=float(lon))
