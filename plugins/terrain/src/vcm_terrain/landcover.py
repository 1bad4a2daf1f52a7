"""The recipe step ``terrain.landcover``: OSM's water, woods, parks, grass and roads as flat
polygons draped on the ground.

Each land-cover class is one entry of :data:`CLASSES`: the OSM tags that make it, its
colour, and how far above the ground it lies (roads over water over parks over grass
over woods, so that overlaps never flicker). On a terrain, each polygon is cut along the
terrain's triangles (shapely), so that it lies on the drawn surface exactly; on flat
ground it lies on the plane. Roads are their ways widened by their class's width.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.params import Param, Schema
from vcm_core.scene import Node, Primitive, Scene


@dataclass(frozen=True)
class Cover:
    """A land-cover class: the tags that make it, its colour and its height above the ground."""

    name: str
    material: int
    color: tuple[float, float, float, float]  # linear RGBA
    lift_m: float
    tags: tuple[tuple[str, str], ...]


CLASSES: dict[str, Cover] = {c.name: c for c in (
    Cover("wood", 61, (0.08, 0.20, 0.06, 1.0), 0.02, (("landuse", "forest"), ("natural", "wood"))),
    Cover("grass", 62, (0.22, 0.42, 0.12, 1.0), 0.03, (("landuse", "grass"), ("landuse", "meadow"),
                                                       ("natural", "grassland"), ("leisure", "pitch"))),
    Cover("park", 63, (0.16, 0.36, 0.10, 1.0), 0.04, (("leisure", "park"), ("leisure", "garden"))),
    Cover("water", 64, (0.05, 0.16, 0.32, 1.0), 0.05, (("natural", "water"), ("waterway", "riverbank"),
                                                       ("landuse", "reservoir"))),
    Cover("road", 65, (0.30, 0.30, 0.31, 1.0), 0.06, ()),
)}

#: Carriageway widths (metres) by ``highway`` value; other values are not drawn.
ROAD_WIDTH_M = {"motorway": 14.0, "trunk": 12.0, "primary": 10.0, "secondary": 8.0, "tertiary": 7.0,
                "residential": 6.0, "unclassified": 5.0, "living_street": 5.0, "service": 4.0,
                "pedestrian": 5.0, "footway": 2.5, "cycleway": 2.5, "path": 2.0}


def cover_of(tags) -> str | None:
    for cover in CLASSES.values():
        if any(tags.get(k) == v for k, v in cover.tags):
            return cover.name
    return None


def read_osm(path: Path, scene: Scene, wanted: set[str]) -> dict[str, list]:
    """Shapely (multi)polygons per class, in the scene's frame."""
    import osmium
    import shapely

    frame = scene.frame
    assert frame is not None
    found: dict[str, list] = {name: [] for name in wanted}

    def local(coords: list[tuple[float, float]]) -> np.ndarray:
        lon, lat = np.array(coords).T
        east, north = frame.lonlat_to_local(lon, lat)
        return np.column_stack([east, north])

    class Handler(osmium.SimpleHandler):
        def area(self, a) -> None:
            name = cover_of(a.tags)
            if name not in wanted:
                return
            for outer in a.outer_rings():
                try:
                    shell = local([(n.lon, n.lat) for n in outer])
                    holes = [local([(n.lon, n.lat) for n in inner]) for inner in a.inner_rings(outer)]
                except osmium.InvalidLocationError:
                    continue
                poly = shapely.make_valid(shapely.Polygon(shell, holes))
                if not poly.is_empty:
                    found[name].append(poly)

        def way(self, w) -> None:
            width = ROAD_WIDTH_M.get(w.tags.get("highway", ""))
            if width is None or "road" not in wanted or w.tags.get("area") == "yes":
                return
            try:
                line = local([(n.lon, n.lat) for n in w.nodes])
            except osmium.InvalidLocationError:
                return
            if len(line) >= 2:
                found["road"].append(shapely.LineString(line).buffer(width / 2, cap_style="flat"))

    try:
        Handler().apply_file(str(path), locations=True)
    except RuntimeError as exc:
        raise InputError(f"{path}: not an OpenStreetMap file osmium can read ({exc})") from None
    return found


def triangulate(shape) -> tuple[np.ndarray, np.ndarray]:
    """A (multi)polygon's triangles (earcut): (n, 2) points and (m, 3) faces, wound
    counter-clockwise seen from above."""
    import mapbox_earcut
    import shapely
    from shapely.geometry.polygon import orient

    points, faces, base = [], [], 0
    for poly in getattr(shape, "geoms", [shape]):
        if poly.geom_type != "Polygon" or poly.area <= 0:
            continue
        poly = orient(shapely.Polygon(poly.exterior, poly.interiors), 1.0)
        rings = [np.asarray(poly.exterior.coords)[:-1]] + [np.asarray(r.coords)[:-1] for r in poly.interiors]
        verts = np.concatenate(rings)
        ends = np.cumsum([len(r) for r in rings]).astype(np.uint32)
        tri = mapbox_earcut.triangulate_float64(verts, ends).reshape(-1, 3)
        p = verts[tri]
        u, v = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
        cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
        tri[cross < 0] = tri[cross < 0][:, [0, 2, 1]]
        points.append(verts)
        faces.append(tri.astype(np.int64) + base)
        base += len(verts)
    if not points:
        return np.zeros((0, 2)), np.zeros((0, 3), np.int64)
    return np.concatenate(points), np.concatenate(faces)


def drape(shape, scene: Scene, lift_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The shape's triangles on the ground: cut along the terrain's triangles when there
    is one (so it lies on the drawn surface), else on the plane; ``lift_m`` above it."""
    import shapely

    from vcm_terrain.tin import TinGround

    ground = scene.ground
    if not isinstance(ground, TinGround):  # flat ground (or a ground that cannot be cut): on the plane
        xy, faces = triangulate(shape)
        heights = np.zeros(len(xy)) if ground is None else ground.heights(xy[:, 0], xy[:, 1])
        return np.column_stack([xy, heights + lift_m]), faces
    pieces = [g for p in ground.clip(shape) for g in getattr(p, "geoms", [p]) if g.geom_type == "Polygon"]
    xy, faces = triangulate(shapely.GeometryCollection(pieces))
    heights = ground.heights(xy[:, 0], xy[:, 1]) if len(xy) else np.zeros(0)
    return np.column_stack([xy, heights + lift_m]), faces


class LandCover(SceneGenerator):
    """OSM land cover (water, woods, parks, grass, roads) as flat polygons draped on the
    scene's ground: cut along the terrain's triangles when a terrain step came first."""

    name = "terrain.landcover"
    params: ClassVar[Schema] = Schema(
        source=Param("path", help="an OpenStreetMap file (.osm.pbf or .osm)", must_exist=True),
        classes=Param("list", list(CLASSES), "the classes to draw", item=Param("choice", choices=tuple(CLASSES))),
    )

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        import shapely

        if scene.frame is None:
            raise InputError(f"{self.name}: land cover needs scene.location (or an earlier step's place)")
        wanted = set(self.options["classes"])
        found = read_osm(self.options["source"], scene, wanted)
        area = _area(ctx)
        for name in [c for c in CLASSES if c in wanted]:
            cover = CLASSES[name]
            shape = shapely.union_all(found[name]) if found[name] else None
            if shape is None or shape.is_empty:
                continue
            if area is not None:
                shape = shape.intersection(area)
            vertices, faces = drape(shape, scene, cover.lift_m)
            if not len(faces):
                continue
            scene.material(cover.material, f"landcover_{name}", color=cover.color, roughness=1.0)
            normals = np.tile(np.array([0.0, 0.0, 1.0], np.float32), (len(vertices), 1))
            polys = [[np.asarray(p.exterior.coords)[:-1]] + [np.asarray(r.coords)[:-1] for r in p.interiors]
                     for p in getattr(shape, "geoms", [shape]) if p.geom_type == "Polygon"]
            scene.add(Node(f"landcover_{name}", [Primitive(vertices.astype(np.float32), faces.astype(np.uint32),
                                                          cover.material, normals=normals)],
                           kind="landcover", metadata={"class": name, "area_m2": round(float(shape.area), 1)},
                           footprint=polys))
            ctx.count(f"landcover.{name}.m2", int(shape.area))


def _area(ctx: StepContext):
    import shapely

    loc = ctx.location
    radius = getattr(loc, "radius_m", None) if loc is not None else None
    if radius:
        return shapely.Point(0, 0).buffer(radius, quad_segs=max(16, int(math.sqrt(radius))))
    return None
