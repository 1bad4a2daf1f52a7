"""Reading an aerial GeoTIFF into the scene's frame.

The image is reprojected (bilinear) onto a north-up grid in the scene's east-north
frame at its own ground sampling distance, whatever its CRS: the detector then works
in square metric pixels whose up is true north, so sun and view azimuths apply as
given. Pixel coordinates are OpenCV's: pixel (col, row) has its centre at the integers,
at ``(west + (col + 0.5) * gsd, north - (row + 0.5) * gsd)`` in the frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vcm_core.errors import InputError
from vcm_core.geo import GeoFrame, GeoPoint, lonlat_centre

#: Pixel values are stretched to [0, 1] between these percentiles of the valid pixels.
STRETCH_PERCENTILES = (1.0, 99.0)
#: The smallest image side looked at, in pixels (a small house's roof at 0.5 m spans about 16).
MIN_SIDE_PX = 16


@dataclass
class AerialImage:
    """A grey image on a north-up metric grid in the scene frame."""

    path: Path
    grey: np.ndarray  # (rows, cols) float32 in [0, 1]
    valid: np.ndarray  # (rows, cols) bool: inside the source image, not its no-data
    west: float
    north: float
    gsd: float  # metres per pixel
    tags: dict[str, str] = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, int]:
        return self.grey.shape  # type: ignore[return-value]

    def to_local(self, cols: np.ndarray, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pixel coordinates (continuous; centres at the integers) to east, north metres."""
        return (self.west + (np.asarray(cols) + 0.5) * self.gsd,
                self.north - (np.asarray(rows) + 0.5) * self.gsd)

    def to_pixels(self, east: np.ndarray, north: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return ((np.asarray(east) - self.west) / self.gsd - 0.5,
                (self.north - np.asarray(north)) / self.gsd - 0.5)

    def px(self, metres: float) -> float:
        """A length on the ground in pixels."""
        return metres / self.gsd


def pixel_direction(azimuth_deg: float) -> np.ndarray:
    """The (col, row) unit vector of an azimuth in the image: up is north, rows grow south."""
    a = math.radians(azimuth_deg)
    return np.array([math.sin(a), -math.cos(a)])


def _open(path: Path):
    import rasterio
    from rasterio.errors import RasterioIOError

    try:
        return rasterio.open(path)
    except RasterioIOError as exc:
        raise InputError(f"{path}: not an image GDAL can read ({str(exc).splitlines()[0]})") from None


def _check_georeference(src, path: Path) -> None:
    if src.crs is None:
        raise InputError(f"{path}: the image has no coordinate reference system, so its rooftops cannot "
                         "be placed; give it a georeference (a GeoTIFF with a CRS, or a .tfw/.prj beside it)")
    t = src.transform
    if t.is_identity or (t.a == 1.0 and t.e == 1.0 and t.c == 0.0 and t.f == 0.0):
        raise InputError(f"{path}: the image has no geotransform (pixel size and position), so its "
                         "ground sampling distance is unknown")


def _check(src, path: Path, band: int | None) -> None:
    _check_georeference(src, path)
    if band is not None and not 1 <= band <= src.count:
        raise InputError(f"{path}: band {band} does not exist (the image has {src.count})")
    if min(src.width, src.height) < MIN_SIDE_PX:
        raise InputError(f"{path}: the image is {src.width} x {src.height} pixels; rooftops are looked for in "
                         f"images of at least {MIN_SIDE_PX} pixels a side")


def check_image(path: Path, band: int | None = None) -> None:
    """Raise :class:`InputError` unless ``path`` is a georeferenced raster with ``band``."""
    with _open(path) as src:
        _check(src, path, band)


def image_centre(path: Path) -> GeoPoint:
    """The WGS 84 point at the image's centre, for a scene without a location."""
    from pyproj import CRS

    with _open(path) as src:
        _check_georeference(src, path)
        return lonlat_centre(CRS.from_wkt(src.crs.to_wkt()), *src.bounds)


def _native_gsd(src, frame: GeoFrame) -> float:
    """The image's pixel size on the ground, in the frame's metres, at its centre (the
    mean of a pixel's two sides there, so a rotation or a scale factor is taken out)."""
    t = src.transform
    col, row = src.width / 2.0, src.height / 2.0
    points = [t @ (col, row), t @ (col + 1.0, row), t @ (col, row + 1.0)]
    east, north = frame.to_local(src.crs, np.array([p[0] for p in points]), np.array([p[1] for p in points]))
    across = math.hypot(east[1] - east[0], north[1] - north[0])
    down = math.hypot(east[2] - east[0], north[2] - north[0])
    return (across + down) / 2.0


def read_aerial(path: Path, frame: GeoFrame, band: int | None = None) -> AerialImage:
    """The image as grey on a north-up grid in ``frame`` at its native ground sampling distance.

    ``band`` picks one band; by default one band is used as it is and three or more
    are combined as luminance (Rec. 709 weights on the first three).
    """
    from rasterio.crs import CRS
    from rasterio.transform import from_origin
    from rasterio.warp import Resampling, reproject, transform_bounds

    with _open(path) as src:
        _check(src, path, band)
        dst_crs = CRS.from_wkt(frame.crs.to_wkt())
        west, south, east, north = transform_bounds(src.crs, dst_crs, *src.bounds, densify_pts=21)
        gsd = _native_gsd(src, frame)
        cols, rows = max(2, int(round((east - west) / gsd))), max(2, int(round((north - south) / gsd)))
        bands = [band] if band is not None else ([1] if src.count < 3 else [1, 2, 3])
        weights = [1.0] if len(bands) == 1 else [0.2126, 0.7152, 0.0722]
        nodata = src.nodata
        grey = np.zeros((rows, cols), dtype=np.float64)
        valid = np.ones((rows, cols), dtype=bool)
        dst_transform = from_origin(west, north, gsd, gsd)
        for b, w in zip(bands, weights):
            out = np.full((rows, cols), np.nan, dtype=np.float64)
            reproject(source=src.read(b).astype(np.float64), destination=out, src_transform=src.transform,
                      src_crs=src.crs, src_nodata=nodata, dst_transform=dst_transform, dst_crs=dst_crs,
                      dst_nodata=np.nan, resampling=Resampling.bilinear)
            valid &= np.isfinite(out)
            grey += w * np.nan_to_num(out)
        tags = {str(k): str(v) for k, v in src.tags().items()}
    if valid.sum() < 64:
        raise InputError(f"{path}: the image has no valid pixels (all no-data)")
    lo, hi = np.percentile(grey[valid], STRETCH_PERCENTILES)
    if hi <= lo:
        raise InputError(f"{path}: the image is one flat value; there is nothing to detect")
    stretched = np.clip((grey - lo) / (hi - lo), 0.0, 1.0)
    stretched[~valid] = 0.0
    return AerialImage(path, stretched.astype(np.float32), valid, west, north, gsd, tags)
