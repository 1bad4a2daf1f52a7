"""The recipe step ``tree_maker.trees``: billboard trees in rows and columns or from OSM.

A tree is 2, 4, 6 or 8 vertical planes crossed at its trunk, textured with its species'
crown (alpha-masked, double-sided). Every tree of one species is one copy of one mesh,
placed, turned and scaled by ``EXT_mesh_gpu_instancing``: a tree costs its place, turn
and size in the GLB, not its geometry.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import Instances, Node, Primitive, Scene
from vcm_tree_maker.species import SPECIES, for_genus, texture_png

#: The first species' material ID; the others follow in library order.
FIRST_MATERIAL = 70
PLANES = (2, 4, 6, 8)

JITTER = Schema(
    size=Param("float", 0.2, "each tree's size varies by up to this share, up or down", min=0, max=0.9),
    turn=Param("bool", True, "turn each tree about its trunk at random"),
    position_m=Param("float", 0.0, "move each tree of the rows and columns by up to this", unit="m",
                     min=0, max=1000),
)


def billboard(planes: int, material: int) -> Primitive:
    """``planes`` vertical unit quads (1 wide, 1 high, base at 0) crossed at the axis."""
    vertices, uvs, normals, faces = [], [], [], []
    for k in range(planes):
        a = math.pi * k / planes
        c, s = math.cos(a) / 2, math.sin(a) / 2
        base = len(vertices)
        vertices += [(-c, -s, 0.0), (c, s, 0.0), (c, s, 1.0), (-c, -s, 1.0)]
        uvs += [(0.0, 1.0), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)]
        normal = (-math.sin(a), math.cos(a), 0.0)
        normals += [normal] * 4
        faces += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return Primitive(np.array(vertices, np.float32), np.array(faces, np.uint32), material,
                     normals=np.array(normals, np.float32), uvs=np.array(uvs, np.float32))


class Trees(SceneGenerator):
    """Billboard trees (2, 4, 6 or 8 crossed planes, alpha-masked crowns of 8 species) in
    rows and columns and from OpenStreetMap, on the scene's ground, kept out of buildings
    and off the roads and water of an earlier land-cover step, and instanced
    (EXT_mesh_gpu_instancing)."""

    name = "tree_maker.trees"
    params: ClassVar[Schema] = Schema(
        rows=Param("int", 0, "rows of trees (along north)", min=0, max=100_000),
        columns=Param("int", 0, "columns of trees (along east)", min=0, max=100_000),
        spacing_m=Param("float", 8.0, "distance between neighbouring trees of a row (east)", unit="m",
                        min=0.1, max=10_000),
        row_spacing_m=Param("float", None, "distance between rows (north; default: spacing_m)", unit="m",
                            min=0.1, max=10_000),
        origin=Param("list", [0.0, 0.0], "[east, north] of the first tree, metres from the scene origin",
                     item=Param("float"), length=2),
        source=Param("path", None, "an OpenStreetMap file (.osm.pbf or .osm): its natural=tree nodes, and "
                     "natural=tree_row ways planted every spacing_m", must_exist=True),
        planes=Param("int", 4, "crossed planes per tree: 2, 4, 6 or 8", min=2, max=8),
        height_m=Param("float", 10.0, "tree height (OSM trees keep their height tag)", unit="m", min=0.5, max=150),
        width_m=Param("float", None, "billboard width (default: half the height, as the textures)", unit="m",
                      min=0.1, max=100),
        species=Param("list", None, "species for the rows and columns, used in turn (default: all of "
                      f"{', '.join(SPECIES)})", item=Param("choice", choices=tuple(SPECIES))),
        jitter=Param("mapping", {}, "random variation", fields=JITTER),
        seed=Param("int", 0, "seed of the variation", min=0),
        avoid_buildings=Param("bool", True, "leave out trees standing inside a building's footprint"),
        fill_per_ha=Param("mapping", {}, "fill an earlier terrain.landcover step's areas with trees, per "
                          "hectare by class, e.g. {wood: 250, park: 40}", item=Param("float", min=0, max=2500)),
        on=Param("str", "", "stand the trees on this node (by name), dropped from above onto its top "
                 "surface; empty: the scene's ground (a terrain step's, or the plane at 0)"),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list[Issue]:
        issues = []
        if options.get("planes") not in PLANES:
            issues.append(Issue(("planes",), f"planes must be one of {', '.join(map(str, PLANES))}, not "
                                f"{options.get('planes')}"))
        for name in options.get("fill_per_ha") or {}:
            if name not in FILL_SPECIES:
                issues.append(Issue(("fill_per_ha", name), f"{name!r} is not a land-cover class trees fill; "
                                    f"the classes are {', '.join(FILL_SPECIES)}", at_key=True))
        return issues

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        o = self.options
        rng = np.random.default_rng(o["seed"])
        east, north, species, heights = self._grid(rng)
        if o["fill_per_ha"]:
            more = fill_areas(scene, o["fill_per_ha"], rng)
            ctx.count("trees.fill", len(more[0]))
            east, north = np.concatenate([east, more[0]]), np.concatenate([north, more[1]])
            species, heights = species + more[2], np.concatenate([heights, more[3]])
        if o["source"] is not None:
            if scene.frame is None:
                raise InputError(f"{self.name}: OSM trees need scene.location (or an earlier step's place)")
            more = osm_trees(o["source"], scene, ctx, o["spacing_m"])
            ctx.count("trees.osm", len(more[0]))
            east, north = np.concatenate([east, more[0]]), np.concatenate([north, more[1]])
            species = species + more[2]
            heights = np.concatenate([heights, np.where(np.isnan(more[3]), o["height_m"], more[3])])
        if o["avoid_buildings"] and len(east):
            keep = ~in_footprints(scene, east, north, lambda n: n.kind == "building")
            ctx.count("trees.skipped.in_building", int((~keep).sum()))
            east, north, heights = east[keep], north[keep], heights[keep]
            species = [s for s, k in zip(species, keep) if k]
        if len(east):  # never on a road or in water (a land-cover step's)
            keep = ~in_footprints(scene, east, north,
                                  lambda n: n.kind == "landcover" and n.metadata.get("class") in ("road", "water"))
            ctx.count("trees.skipped.on_road_or_water", int((~keep).sum()))
            east, north, heights = east[keep], north[keep], heights[keep]
            species = [s for s, k in zip(species, keep) if k]
        if not len(east):
            ctx.warn(f"{self.name}: no tree to place")
            return
        if o["on"]:
            ground, found = heights_on(self._node(scene, o["on"]), east, north)
            ctx.count("trees.skipped.off_the_node", int((~found).sum()))
            east, north, heights, ground = east[found], north[found], heights[found], ground[found]
            species = [s for s, k in zip(species, found) if k]
            if not len(east):
                ctx.warn(f"{self.name}: no tree stands on {o['on']!r}")
                return
        else:
            ground = scene.ground.heights(east, north) if scene.ground is not None else np.zeros(len(east))
        jitter = o["jitter"]
        size = 1 + rng.uniform(-jitter["size"], jitter["size"], len(east))
        turn = rng.uniform(0, 2 * math.pi, len(east)) if jitter["turn"] else np.zeros(len(east))
        width = o["width_m"] or None
        names = sorted(set(species), key=list(SPECIES).index)
        for name in names:
            pick = np.array([s == name for s in species])
            material = FIRST_MATERIAL + list(SPECIES).index(name)
            scene.material(material, f"tree_{name}", double_sided=True, roughness=1.0, alpha_cutoff=0.5,
                           color=(1.0, 1.0, 1.0, 1.0), texture_png=texture_png(name))
            h = heights[pick] * size[pick]
            w = (np.full(len(h), width) * size[pick]) if width else h / 2
            instances = Instances(np.column_stack([east[pick], north[pick], ground[pick]]), turn[pick],
                                  np.column_stack([w, w, h]))
            scene.add(Node(f"trees_{name}_{o['planes']}", [billboard(o["planes"], material)], kind="trees",
                           metadata={"species": name, "trees": int(pick.sum()), "planes": o["planes"]},
                           instances=instances))
            ctx.count(f"trees.{name}", int(pick.sum()))
        ctx.count("trees", len(east))

    def _node(self, scene: Scene, name: str) -> Node:
        for node in scene.nodes:
            if node.name == name:
                return node
        import difflib

        close = difflib.get_close_matches(name, [n.name for n in scene.nodes], n=3)
        hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
        raise InputError(f"{self.name}: on: no node named {name!r} in the scene{hint}")

    def _grid(self, rng) -> tuple[np.ndarray, np.ndarray, list[str], np.ndarray]:
        o = self.options
        rows, cols = o["rows"], o["columns"]
        if not rows or not cols:
            return np.zeros(0), np.zeros(0), [], np.zeros(0)
        dy = o["row_spacing_m"] or o["spacing_m"]
        e0, n0 = (float(v) for v in o["origin"][:2])
        ee, nn = np.meshgrid(e0 + np.arange(cols) * o["spacing_m"], n0 + np.arange(rows) * dy)
        east, north = ee.ravel(), nn.ravel()
        spread = o["jitter"]["position_m"]
        if spread:
            east = east + rng.uniform(-spread, spread, len(east))
            north = north + rng.uniform(-spread, spread, len(north))
        pool = o["species"] or list(SPECIES)
        species = [pool[i % len(pool)] for i in range(len(east))]
        return east, north, species, np.full(len(east), o["height_m"])


#: What fills a land-cover class, and how tall it grows (metres).
FILL_SPECIES: dict[str, tuple[tuple[str, ...], float]] = {
    "wood": (("pine", "spruce", "birch"), 18.0),
    "park": (("linden", "maple", "oak", "birch"), 13.0),
    "grass": (("birch", "maple"), 10.0),
}


def fill_areas(scene: Scene, per_ha: dict[str, float],
               rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, list[str], np.ndarray]:
    """Trees filling the land-cover areas of the classes in ``per_ha`` at that many per
    hectare: a jittered grid (a tree per cell of 10,000 / density m², moved up to 40% of a
    cell at random), kept inside each area's polygons."""
    import shapely

    east, north, species, heights = [], [], [], []
    for node in scene.nodes:
        name = node.metadata.get("class")
        if node.kind != "landcover" or name not in per_ha or not per_ha[name] or not node.footprint:
            continue
        cell = 100.0 / math.sqrt(per_ha[name])
        pool, height = FILL_SPECIES[name]
        e0, n0, _ = node.translation
        for rings in node.footprint:
            shape = shapely.Polygon(rings[0] + (e0, n0), [r + (e0, n0) for r in rings[1:]])
            x0, y0, x1, y1 = shape.bounds
            xs, ys = np.meshgrid(np.arange(x0 + cell / 2, x1, cell), np.arange(y0 + cell / 2, y1, cell))
            x = xs.ravel() + rng.uniform(-0.4, 0.4, xs.size) * cell
            y = ys.ravel() + rng.uniform(-0.4, 0.4, ys.size) * cell
            inside = shapely.contains_xy(shape, x, y)
            east.append(x[inside])
            north.append(y[inside])
            species += [pool[k] for k in rng.integers(0, len(pool), int(inside.sum()))]
            heights.append(np.full(int(inside.sum()), height))
    if not east:
        return np.zeros(0), np.zeros(0), [], np.zeros(0)
    return np.concatenate(east), np.concatenate(north), species, np.concatenate(heights)


def heights_on(node: Node, east: np.ndarray, north: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where a vertical ray dropped at each point first meets ``node``'s triangles: the
    height of its top surface there, and whether the ray met it at all."""
    import shapely

    tris = np.concatenate([p.vertices[p.faces.astype(np.int64)] for p in node.primitives if p.triangle_count]) \
        + np.asarray(node.translation)
    d1, d2 = tris[:, 1, :2] - tris[:, 0, :2], tris[:, 2, :2] - tris[:, 0, :2]
    flat_area = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    tris = tris[np.abs(flat_area) > 1e-9]  # walls seen from above have no area
    tree = shapely.STRtree(shapely.polygons(tris[:, :, :2]))
    point, tri = tree.query(shapely.points(np.column_stack([east, north])), predicate="intersects")
    a, b, c = tris[tri, 0], tris[tri, 1], tris[tri, 2]
    p = np.column_stack([east[point], north[point]])
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    u = ((p[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (p[:, 1] - a[:, 1])) / det
    v = ((b[:, 0] - a[:, 0]) * (p[:, 1] - a[:, 1]) - (p[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])) / det
    z = a[:, 2] + u * (b[:, 2] - a[:, 2]) + v * (c[:, 2] - a[:, 2])
    top = np.full(len(east), -np.inf)
    np.maximum.at(top, point, z)
    found = np.isfinite(top)
    return np.where(found, top, 0.0), found


def in_footprints(scene: Scene, east: np.ndarray, north: np.ndarray, which) -> np.ndarray:
    """Which points stand inside the footprint (exterior rings less their holes) of a node
    that ``which(node)`` picks: buildings, roads."""
    import shapely

    shapes = []
    for node in scene.nodes:
        if which(node) and node.footprint:
            e, n, _ = node.translation
            for rings in node.footprint:
                shapes.append(shapely.Polygon(rings[0] + (e, n), [r + (e, n) for r in rings[1:]]))
    if not shapes:
        return np.zeros(len(east), bool)
    tree = shapely.STRtree(shapes)
    inside, _ = tree.query(shapely.points(np.column_stack([east, north])), predicate="within")
    hit = np.zeros(len(east), bool)
    hit[inside] = True
    return hit


def osm_trees(path: Path, scene: Scene, ctx: StepContext,
              spacing_m: float) -> tuple[np.ndarray, np.ndarray, list[str], np.ndarray]:
    """OSM's trees in the recipe's area: ``natural=tree`` nodes, and ``natural=tree_row``
    ways planted every ``spacing_m``; their species from ``genus``/``leaf_type``, their
    height from ``height`` where it is a number."""
    import osmium

    lon, lat, kinds, height, ids = [], [], [], [], []
    rows: list[tuple[np.ndarray, np.ndarray, str, float, int]] = []

    def tag_height(tags) -> float:
        try:
            return float(str(tags.get("height", "")).split()[0])
        except (ValueError, IndexError):
            return math.nan

    class Handler(osmium.SimpleHandler):
        def node(self, n) -> None:
            if n.tags.get("natural") == "tree" and n.location.valid():
                lon.append(n.location.lon)
                lat.append(n.location.lat)
                kinds.append(for_genus(n.tags.get("genus"), n.tags.get("leaf_type"), n.id))
                height.append(tag_height(n.tags))
                ids.append(n.id)

        def way(self, w) -> None:
            if w.tags.get("natural") == "tree_row":
                pts = [(nd.lon, nd.lat) for nd in w.nodes if nd.location.valid()]
                if len(pts) >= 2:
                    p = np.array(pts)
                    rows.append((p[:, 0], p[:, 1], for_genus(w.tags.get("genus"), w.tags.get("leaf_type"), w.id),
                                 tag_height(w.tags), w.id))

    try:
        Handler().apply_file(str(path), locations=True)
    except RuntimeError as exc:
        raise InputError(f"{path}: not an OpenStreetMap file osmium can read ({exc})") from None
    frame = scene.frame
    assert frame is not None
    east, north = frame.lonlat_to_local(np.array(lon, float), np.array(lat, float)) if lon \
        else (np.zeros(0), np.zeros(0))
    east, north = np.asarray(east, float), np.asarray(north, float)
    species, heights = list(kinds), list(height)
    for x, y, name, h, _ in rows:
        ex, ny = (np.asarray(v, float) for v in frame.lonlat_to_local(x, y))
        for k in range(len(ex) - 1):
            length = math.hypot(ex[k + 1] - ex[k], ny[k + 1] - ny[k])
            steps = max(1, int(length // spacing_m))
            t = np.arange(steps) / steps
            east = np.concatenate([east, ex[k] + t * (ex[k + 1] - ex[k])])
            north = np.concatenate([north, ny[k] + t * (ny[k + 1] - ny[k])])
            species += [name] * steps
            heights += [h] * steps
    ctx.count("trees.osm_rows", len(rows))
    keep = ctx.in_area(east, north, frame)
    return east[keep], north[keep], [s for s, k in zip(species, keep) if k], np.array(heights, float)[keep]
