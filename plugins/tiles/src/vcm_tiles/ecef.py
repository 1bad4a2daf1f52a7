"""Earth-centred, Earth-fixed (ECEF) coordinates on WGS 84, where 3D Tiles places tiles."""

from __future__ import annotations

import numpy as np

from vcm_tiles import kernel

_E2 = kernel.WGS84_F * (2.0 - kernel.WGS84_F)


def to_ecef(lon_deg: np.ndarray, lat_deg: np.ndarray, height_m: np.ndarray) -> np.ndarray:
    """(n, 3) ECEF metres of geodetic positions."""
    lon, lat = np.radians(lon_deg), np.radians(lat_deg)
    h = np.asarray(height_m, dtype=np.float64)
    n = kernel.WGS84_A / np.sqrt(1.0 - _E2 * np.sin(lat) ** 2)
    return np.column_stack([(n + h) * np.cos(lat) * np.cos(lon), (n + h) * np.cos(lat) * np.sin(lon),
                            (n * (1.0 - _E2) + h) * np.sin(lat)])


def enu_to_ecef(lon_deg: float, lat_deg: float, height_m: float = 0.0) -> np.ndarray:
    """The 4x4 matrix taking east-north-up metres at a point to ECEF (columns: east,
    north, up, origin)."""
    lon, lat = np.radians(lon_deg), np.radians(lat_deg)
    east = [-np.sin(lon), np.cos(lon), 0.0]
    north = [-np.sin(lat) * np.cos(lon), -np.sin(lat) * np.sin(lon), np.cos(lat)]
    up = [np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)]
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = east, north, up
    m[:3, 3] = to_ecef(np.array([lon_deg]), np.array([lat_deg]), np.array([height_m]))[0]
    return m


def enu_rotation_at(point: np.ndarray) -> np.ndarray:
    """The rotation whose columns are east, north and up at an ECEF point near the
    surface (its latitude from the ellipsoid's normal there, to well under a
    milliradian for heights of a few kilometres)."""
    x, y, z = point
    lon = np.degrees(np.arctan2(y, x))
    lat = np.degrees(np.arctan2(z, np.hypot(x, y) * (1.0 - _E2)))
    return enu_to_ecef(float(lon), float(lat))[:3, :3]


def column_major(m: np.ndarray) -> list[float]:
    """A 4x4 matrix as the 16 numbers of a 3D Tiles ``transform``."""
    return [float(v) for v in np.asarray(m).T.reshape(-1)]
