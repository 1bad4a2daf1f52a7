"""Aerial images of a known city, rendered by the project: answers to test against.

Flat-roofed buildings stand on flat ground under a known sun and are seen by a
sensor tilted ``off_nadir_deg`` (orthorectified onto the ground, as a map-grid
GeoTIFF is). Everything is horizontal or vertical, so the picture is exact geometry:

- ground and roofs are lit as ``albedo * (ambient + direct * sin(elevation))`` and, in
  shadow, ``albedo * ambient``;
- a building's shadow on the ground is its footprint swept ``h / tan(elevation)``
  away from the sun; on a lower roof, the sweep of the height above that roof;
- its roof is drawn shifted ``h * tan(off_nadir)`` away from the sensor, and the walls
  between footprint and roof are drawn lit or shaded by the side they face.

Taller buildings are drawn after lower ones. Noise and a slight blur make it an image.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np
import shapely
import shapely.affinity

from vcm_aerial.viewing import Geometry

AMBIENT = 0.25
DIRECT = 0.75


@dataclass
class Building:
    """A footprint (rectangles joined: one for a box, two for an L), in metres, and a height."""

    parts: list[tuple[float, float, float, float]]  # (west, south, east, north) each
    height_m: float
    albedo: float = 0.7

    def footprint(self) -> shapely.Polygon:
        return shapely.union_all([shapely.box(*p) for p in self.parts])


@dataclass
class City:
    buildings: list[Building]
    size_m: float  # the square image covers (0, 0) to (size_m, size_m)
    ground_albedo: float = 0.45
    extras: dict = field(default_factory=dict)


def random_city(size_m: float, count: int, seed: int, *, l_share: float = 0.25,
                heights: tuple[float, float] = (4.0, 25.0), spacing_m: float = 14.0) -> City:
    """``count`` buildings at random, apart from each other by at least ``spacing_m``."""
    rng = np.random.default_rng(seed)
    placed: list[shapely.Polygon] = []
    buildings: list[Building] = []
    tries = 0
    while len(buildings) < count and tries < count * 200:
        tries += 1
        w, d = rng.uniform(8, 30), rng.uniform(8, 20)
        x, y = rng.uniform(10, size_m - 10 - w), rng.uniform(10, size_m - 10 - d)
        parts = [(x, y, x + w, y + d)]
        if rng.random() < l_share and w >= 12:  # a wing on one end: an L
            ww, wd = rng.uniform(6, max(0.6 * w, 7.0)), rng.uniform(8, 16)
            parts.append((x, y + d, x + ww, min(y + d + wd, size_m - 10)))
        shape = shapely.union_all([shapely.box(*p) for p in parts])
        if any(shape.distance(p) < spacing_m for p in placed):
            continue
        placed.append(shape)
        buildings.append(Building(parts, float(rng.uniform(*heights)), float(rng.uniform(0.6, 0.9))))
    return City(buildings, size_m)


def render(city: City, geometry: Geometry, gsd: float, seed: int = 0, noise: float = 0.02) -> np.ndarray:
    """The city as a grey image (rows, cols) in [0, 1], row 0 at the north edge."""
    assert geometry.sun_elevation_deg is not None
    size = int(round(city.size_m / gsd))
    rng = np.random.default_rng(seed)
    elevation = math.radians(geometry.sun_elevation_deg)
    lit = AMBIENT + DIRECT * math.sin(elevation)
    shadow_dir, sun_dir = geometry.shadow_direction(), -geometry.shadow_direction()
    cot = 1.0 / math.tan(elevation)

    # Ground with gentle variation in albedo, lit, then the shadows on it.
    variation = cv2.GaussianBlur(rng.normal(0, 1, (size, size)).astype(np.float32), (0, 0), 20)
    variation = 0.05 * variation / max(float(np.abs(variation).max()), 1e-6)
    albedo = np.clip(city.ground_albedo + variation, 0, 1)
    image = albedo * lit
    in_shadow = np.zeros((size, size), dtype=np.uint8)
    for b in city.buildings:
        _fill(in_shadow, _sweep(b.footprint(), shadow_dir * b.height_m * cot), size, gsd)
    image = np.where(in_shadow > 0, albedo * AMBIENT, image)

    for b in sorted(city.buildings, key=lambda b: b.height_m):
        shift = geometry.roof_shift_m(b.height_m)
        fp = b.footprint()
        roof = shapely.affinity.translate(fp, *shift)
        # Walls: each footprint side swept along the lean, shaded by where it faces.
        for a, c in zip(fp.exterior.coords[:-1], fp.exterior.coords[1:]):
            side = np.subtract(c, a)
            outward = np.array([side[1], -side[0]]) / max(float(np.hypot(*side)), 1e-9)
            if not fp.exterior.is_ccw:
                outward = -outward
            wall = shapely.Polygon([a, c, tuple(np.add(c, shift)), tuple(np.add(a, shift))])
            if wall.area < 1e-6:
                continue
            facing_sun = max(float(np.dot(outward, sun_dir)), 0.0) * math.cos(elevation)
            _paint(image, wall, b.albedo * 0.8 * (AMBIENT + DIRECT * facing_sun), size, gsd)
        _paint(image, roof, b.albedo * lit, size, gsd)
        # Taller buildings' shadows on this roof.
        for other in city.buildings:
            rise = other.height_m - b.height_m
            if rise <= 0 or other is b:
                continue
            on_roof = _sweep(other.footprint(), shadow_dir * rise * cot)
            on_roof = shapely.affinity.translate(on_roof, *shift).intersection(roof)
            if not on_roof.is_empty:
                _paint(image, on_roof, b.albedo * AMBIENT, size, gsd)
    image = cv2.GaussianBlur(image.astype(np.float32), (0, 0), 0.7)
    image = image + rng.normal(0, noise, image.shape).astype(np.float32)
    return np.clip(image, 0, 1).astype(np.float32)


def _sweep(shape: shapely.Geometry, offset: np.ndarray) -> shapely.Geometry:
    """Where ``shape`` passes when moved by ``offset``: the union, over its convex pieces,
    of each piece's hull with its moved copy (exact for convex pieces)."""
    parts = list(shape.geoms) if hasattr(shape, "geoms") else [shape]
    pieces = [shapely.convex_hull(shapely.union(convex, shapely.affinity.translate(convex, *offset)))
              for part in parts for convex in _convex_pieces(part)]
    return shapely.union_all(pieces)


def _convex_pieces(polygon: shapely.Polygon) -> list[shapely.Geometry]:
    if polygon.convex_hull.area - polygon.area < 1e-6:
        return [polygon]
    triangles = shapely.delaunay_triangles(polygon)
    return [t for t in triangles.geoms if t.representative_point().within(polygon)]


def _to_px(shape: shapely.Geometry, size: int, gsd: float) -> list[np.ndarray]:
    polygons = list(shape.geoms) if hasattr(shape, "geoms") else [shape]
    out = []
    for p in polygons:
        if p.is_empty or p.geom_type != "Polygon":
            continue
        xy = np.asarray(p.exterior.coords)
        out.append(np.column_stack([xy[:, 0] / gsd - 0.5, size - xy[:, 1] / gsd - 0.5]))  # centres at integers
    return out


def _fill(mask: np.ndarray, shape: shapely.Geometry, size: int, gsd: float) -> None:
    for ring in _to_px(shape, size, gsd):
        cv2.fillPoly(mask, [np.round(ring * 16).astype(np.int32)], 1, lineType=cv2.LINE_8, shift=4)


def _paint(image: np.ndarray, shape: shapely.Geometry, value: float, size: int, gsd: float) -> None:
    mask = np.zeros(image.shape, dtype=np.uint8)
    _fill(mask, shape, size, gsd)
    image[mask > 0] = value


def write_geotiff(path, image: np.ndarray, gsd: float, crs: str = "EPSG:32633",
                  origin: tuple[float, float] = (500_000.0, 6_000_000.0), tags: dict | None = None) -> None:
    """The image as a 16-bit GeoTIFF whose south-west corner is ``origin`` in ``crs``."""
    import rasterio
    from rasterio.transform import from_origin

    rows, cols = image.shape
    west, south = origin
    with rasterio.open(path, "w", driver="GTiff", width=cols, height=rows, count=1, dtype="uint16",
                       crs=crs, transform=from_origin(west, south + rows * gsd, gsd, gsd)) as out:
        out.write(np.round(image * 4000).astype(np.uint16), 1)
        if tags:
            out.update_tags(**tags)
