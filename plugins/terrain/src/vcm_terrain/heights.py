"""Height grids in the scene's frame: read from a DEM in any CRS, or made from hills.

A :class:`HeightGrid` is a regular grid of heights (metres) in the scene's local
east-north frame: row 0 is its northern edge, column 0 its western one, and sample
``(row, col)`` stands at ``(west + col * cell, north - row * cell)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vcm_core.errors import InputError
from vcm_core.geo import GeoFrame


@dataclass
class HeightGrid:
    heights: np.ndarray  # (rows, cols) float64
    west: float
    north: float
    cell: float

    @property
    def east(self) -> float:
        return self.west + (self.heights.shape[1] - 1) * self.cell

    @property
    def south(self) -> float:
        return self.north - (self.heights.shape[0] - 1) * self.cell

    def at(self, east: np.ndarray, north: np.ndarray) -> np.ndarray:
        """Bilinear heights at ENU points (clamped to the grid)."""
        rows, cols = self.heights.shape
        c = np.clip((np.asarray(east, float) - self.west) / self.cell, 0, cols - 1)
        r = np.clip((self.north - np.asarray(north, float)) / self.cell, 0, rows - 1)
        c0, r0 = np.minimum(c.astype(int), cols - 2), np.minimum(r.astype(int), rows - 2)
        fc, fr = c - c0, r - r0
        h = self.heights
        top = h[r0, c0] * (1 - fc) + h[r0, c0 + 1] * fc
        bottom = h[r0 + 1, c0] * (1 - fc) + h[r0 + 1, c0 + 1] * fc
        return top * (1 - fr) + bottom * fr


def _raster_crs(frame: GeoFrame):
    from rasterio.crs import CRS

    return CRS.from_wkt(frame.crs.to_wkt())


def open_raster(path: Path):
    """A rasterio dataset, or an :class:`InputError` naming the file and what is wrong."""
    import rasterio
    from rasterio.errors import RasterioIOError

    try:
        return rasterio.open(path)
    except RasterioIOError as exc:
        raise InputError(f"{path}: not a raster GDAL can read ({str(exc).splitlines()[0]})") from None


def centre_lonlat(path: Path) -> tuple[float, float]:
    """The (lon, lat) of a raster's centre, for a scene without a location."""
    from rasterio.warp import transform

    with open_raster(path) as src:
        if src.crs is None:
            raise InputError(f"{path}: the raster has no coordinate reference system")
        b = src.bounds
        lon, lat = transform(src.crs, "EPSG:4326", [(b.left + b.right) / 2], [(b.bottom + b.top) / 2])
    return float(lon[0]), float(lat[0])


def extent_in_frame(path: Path, frame: GeoFrame) -> tuple[float, float, float, float, float]:
    """The raster's (west, south, east, north) in the frame, and its pixel size there (m)."""
    from rasterio.warp import transform_bounds

    with open_raster(path) as src:
        if src.crs is None:
            raise InputError(f"{path}: the raster has no coordinate reference system")
        west, south, east, north = transform_bounds(src.crs, _raster_crs(frame), *src.bounds, densify_pts=21)
        pixel = math.sqrt((east - west) * (north - south) / (src.width * src.height))
    return west, south, east, north, pixel


def read_dem(path: Path, frame: GeoFrame, box: tuple[float, float, float, float], cell: float,
             band: int = 1) -> HeightGrid:
    """The DEM's heights, reprojected (bilinear) onto a grid of ``cell`` metres covering
    ``box`` (west, south, east, north) in the frame. Samples outside the DEM or on its
    no-data value take the nearest valid height."""
    from rasterio.transform import from_origin
    from rasterio.warp import Resampling, reproject

    west, south, east, north = box
    cols = max(2, int(math.floor((east - west) / cell)) + 1)
    rows = max(2, int(math.floor((north - south) / cell)) + 1)
    out = np.full((rows, cols), np.nan, dtype=np.float64)
    with open_raster(path) as src:
        if src.crs is None:
            raise InputError(f"{path}: the raster has no coordinate reference system")
        nodata = src.nodatavals[band - 1]
        # Pixel-is-point: sample (r, c) stands at the pixel's centre.
        transform = from_origin(west - cell / 2, north + cell / 2, cell, cell)
        reproject(source=src.read(band).astype(np.float64), destination=out, src_transform=src.transform,
                  src_crs=src.crs, src_nodata=nodata, dst_transform=transform, dst_crs=_raster_crs(frame),
                  dst_nodata=np.nan, resampling=Resampling.bilinear)
    missing = ~np.isfinite(out)
    if missing.all():
        raise InputError(f"{path}: the DEM has no valid height inside the scene's area")
    if missing.any():
        from scipy.ndimage import distance_transform_edt

        _, (r, c) = distance_transform_edt(missing, return_indices=True)
        out = out[r, c]
    return HeightGrid(out, west, north, cell)


def read_image(path: Path, frame: GeoFrame, grid: HeightGrid, max_px: int = 2048) -> np.ndarray:
    """An image (RGB, or one band as grey) reprojected onto the grid's extent, at most
    ``max_px`` on its longer side: (rows, cols, 3) uint8, row 0 at the north edge."""
    from rasterio.transform import from_bounds
    from rasterio.warp import Resampling, reproject

    with open_raster(path) as src:
        if src.crs is None:
            raise InputError(f"{path}: the image has no coordinate reference system")
        width_m, height_m = grid.east - grid.west, grid.north - grid.south
        native = extent_in_frame(path, frame)[4]
        scale = max(width_m, height_m) / max_px
        px = max(native, scale)
        cols, rows = max(2, int(width_m / px)), max(2, int(height_m / px))
        bands = [1, 2, 3] if src.count >= 3 else [1, 1, 1]
        out = np.zeros((3, rows, cols), dtype=np.uint8)
        for i, band in enumerate(bands):
            reproject(source=src.read(band), destination=out[i], src_transform=src.transform, src_crs=src.crs,
                      dst_transform=from_bounds(grid.west, grid.south, grid.east, grid.north, cols, rows),
                      dst_crs=_raster_crs(frame), resampling=Resampling.bilinear)
    return np.moveaxis(out, 0, 2)


def hills_grid(box: tuple[float, float, float, float], cell: float, hills: list[dict], seed: int) -> HeightGrid:
    """Flat ground with hills: each a raised-cosine dome of ``radius_m`` and ``height_m``
    at ``position``, roughened by OpenSimplex noise (``noise``: its share of the height)."""
    from opensimplex import OpenSimplex

    west, south, east, north = box
    cols = max(2, int(math.floor((east - west) / cell)) + 1)
    rows = max(2, int(math.floor((north - south) / cell)) + 1)
    e = west + np.arange(cols) * cell
    n = north - np.arange(rows) * cell
    ee, nn = np.meshgrid(e, n)
    heights = np.zeros((rows, cols))
    for k, hill in enumerate(hills):
        cx, cy = (float(v) for v in hill["position"][:2])
        radius, height = float(hill["radius_m"]), float(hill["height_m"])
        d = np.hypot(ee - cx, nn - cy) / radius
        dome = np.where(d < 1, 0.5 * (1 + np.cos(np.pi * np.minimum(d, 1))), 0.0)
        if hill["noise"]:
            noise = OpenSimplex(seed + k)
            scale = radius / 3
            field = np.array(noise.noise2array(e / scale, n / scale))  # (rows, cols)
            dome = dome * (1 + hill["noise"] * field)
        heights += height * dome
    return HeightGrid(heights, west, north, cell)
