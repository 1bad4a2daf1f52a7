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

A cluttered city (``random_city(clutter=...)``) adds what real suburbs have: roofs as
dark as shadows or darker than the ground, gabled roofs whose two halves the sun lights
differently, and trees (textured crowns lit on their sun side) with their shadows, drawn
last so that they overhang roofs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np
import shapely
import shapely.affinity

from vcm_aerial.raster import fill_polygon
from vcm_aerial.viewing import Geometry

AMBIENT = 0.15
DIRECT = 0.85


@dataclass
class Building:
    """A footprint (rectangles joined: one for a box, two for an L), in metres, and a height."""

    parts: list[tuple[float, float, float, float]]  # (west, south, east, north) each
    height_m: float
    albedo: float = 0.7
    gable: bool = False  # a ridge along the first part's longer side, pitched GABLE_PITCH_DEG

    def footprint(self) -> shapely.Polygon:
        return shapely.union_all([shapely.box(*p) for p in self.parts])


@dataclass
class Tree:
    east: float
    north: float
    radius_m: float
    height_m: float


@dataclass
class City:
    buildings: list[Building]
    size_m: float  # the square image covers (0, 0) to (size_m, size_m)
    ground_albedo: float = 0.45
    extras: dict = field(default_factory=dict)
    trees: list[Tree] = field(default_factory=list)


#: Where rendered cities stand unless told: the image's south-west corner, in central
#: Helsinki (UTM 35N).
CRS = "EPSG:32635"
ORIGIN = (385_000.0, 6_671_500.0)
#: A gabled roof's pitch, degrees.
GABLE_PITCH_DEG = 30.0
#: Trees per 1,000 m2 of a fully cluttered city, and their crowns' albedo.
TREES_PER_1000_M2 = 2.0
CROWN_ALBEDO = (0.3, 0.55)


def random_city(size_m: float, count: int, seed: int, *, l_share: float = 0.25,
                heights: tuple[float, float] = (4.0, 25.0), spacing_m: float = 14.0, clutter: float = 0.0) -> City:
    """``count`` buildings at random, apart from each other by at least ``spacing_m``.

    ``clutter`` (0-1) makes that share of roofs dark (albedo 0.12-0.3) and of box roofs
    gabled, and plants ``clutter * TREES_PER_1000_M2`` trees per 1,000 m2.
    """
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
        dark = rng.random() < clutter
        albedo = float(rng.uniform(0.12, 0.3) if dark else rng.uniform(0.6, 0.9))
        gable = len(parts) == 1 and rng.random() < clutter
        buildings.append(Building(parts, float(rng.uniform(*heights)), albedo, gable))
    trees = [Tree(float(rng.uniform(0, size_m)), float(rng.uniform(0, size_m)), float(rng.uniform(3.0, 7.0)),
                  float(rng.uniform(6.0, 20.0)))
             for _ in range(int(round(clutter * TREES_PER_1000_M2 * size_m * size_m / 1000.0)))]
    return City(buildings, size_m, trees=trees)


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
    for t in city.trees:
        _fill(in_shadow, _sweep(_crown(t), shadow_dir * t.height_m * cot), size, gsd)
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
        if b.gable:
            for half, normal in _gable_halves(roof, b):
                light = AMBIENT + DIRECT * max(float(np.dot(normal, [sun_dir[0] * math.cos(elevation),
                                                                     sun_dir[1] * math.cos(elevation),
                                                                     math.sin(elevation)])), 0.0)
                _paint(image, half, b.albedo * light, size, gsd)
        else:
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
    if city.trees:
        image = _paint_trees(image, city.trees, sun_dir, lit, size, gsd, rng)
    image = cv2.GaussianBlur(image.astype(np.float32), (0, 0), 0.7)
    image = image + rng.normal(0, noise, image.shape).astype(np.float32)
    return np.clip(image, 0, 1).astype(np.float32)


def _crown(tree: Tree) -> shapely.Geometry:
    return shapely.Point(tree.east, tree.north).buffer(tree.radius_m, quad_segs=8)


def _gable_halves(roof: shapely.Polygon, b: Building) -> list[tuple[shapely.Geometry, np.ndarray]]:
    """The two halves of a gabled roof either side of its ridge, with their normals (E, N, up)."""
    west, south, east, north = b.parts[0]
    along_x = (east - west) >= (north - south)
    minx, miny, maxx, maxy = roof.bounds
    pitch = math.radians(GABLE_PITCH_DEG)
    if along_x:  # the ridge runs east-west: halves face south and north
        mid = (miny + maxy) / 2
        halves = [(shapely.box(minx, miny, maxx, mid), (0.0, -1.0)), (shapely.box(minx, mid, maxx, maxy), (0.0, 1.0))]
    else:
        mid = (minx + maxx) / 2
        halves = [(shapely.box(minx, miny, mid, maxy), (-1.0, 0.0)), (shapely.box(mid, miny, maxx, maxy), (1.0, 0.0))]
    return [(half, np.array([d[0] * math.sin(pitch), d[1] * math.sin(pitch), math.cos(pitch)]))
            for half, d in halves]


def _paint_trees(image: np.ndarray, trees: list[Tree], sun_dir: np.ndarray, lit: float, size: int, gsd: float,
                 rng: np.random.Generator) -> np.ndarray:
    """Crowns: leafy texture, brighter on the side towards the sun."""
    leaves = cv2.GaussianBlur(rng.normal(0, 1, (size, size)).astype(np.float32), (0, 0), 1.2)
    leaves = 0.35 * leaves / max(float(np.abs(leaves).std()), 1e-6) / 3.0
    rows, cols = np.mgrid[0:size, 0:size]
    for t in trees:
        crown = np.zeros((size, size), dtype=np.uint8)
        _fill(crown, _crown(t), size, gsd)
        inside = crown > 0
        if not inside.any():
            continue
        east = (cols[inside] + 0.5) * gsd - t.east
        north = (size - rows[inside] - 0.5) * gsd - t.north
        towards = (east * sun_dir[0] + north * sun_dir[1]) / t.radius_m  # -1 (far side) .. 1 (sun side)
        albedo = float(rng.uniform(*CROWN_ALBEDO))
        image[inside] = albedo * lit * (0.55 + 0.45 * np.clip(towards, -1, 1)) + leaves[inside]
    return image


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
        fill_polygon(mask, ring, 1)


def _paint(image: np.ndarray, shape: shapely.Geometry, value: float, size: int, gsd: float) -> None:
    mask = np.zeros(image.shape, dtype=np.uint8)
    _fill(mask, shape, size, gsd)
    image[mask > 0] = value


def footprints_in(city: City, frame, crs: str = CRS, origin: tuple[float, float] = ORIGIN) -> list:
    """The city's footprints in a scene frame, with their heights: (polygon, height_m) each,
    for a city rendered with its south-west corner at ``origin`` in ``crs``."""
    from pyproj import CRS as ProjCRS

    source = ProjCRS.from_user_input(crs)
    out = []
    for b in city.buildings:
        xy = np.asarray(b.footprint().exterior.coords)
        east, north = frame.to_local(source, xy[:, 0] + origin[0], xy[:, 1] + origin[1])
        out.append((shapely.Polygon(np.column_stack([east, north])), b.height_m))
    return out


def write_geotiff(path, image: np.ndarray, gsd: float, crs: str = CRS, origin: tuple[float, float] = ORIGIN,
                  tags: dict | None = None) -> None:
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
