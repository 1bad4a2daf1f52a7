"""The recipe step ``terrain.ground``: the ground under the city, from a DEM or from hills."""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.geometry.normals import vertex_normals
from vcm_core.ground import settle
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import Node, Primitive, Scene
from vcm_terrain import heights as H
from vcm_terrain import meshing
from vcm_terrain.tin import TinGround

#: The terrain's material ID.
GROUND_MATERIAL = 60

HILL = Schema(
    position=Param("list", [0.0, 0.0], "[east, north] of the hill's top, metres from the scene origin",
                   item=Param("float"), length=2),
    radius_m=Param("float", 200.0, "how far the hill reaches", unit="m", min=1, max=100_000),
    height_m=Param("float", 50.0, "its height (negative: a hollow)", unit="m", min=-10_000, max=10_000),
    noise=Param("float", 0.2, "OpenSimplex roughness, as a share of the height", min=0, max=2),
)


class Ground(SceneGenerator):
    """Terrain from a DEM GeoTIFF in any CRS (reprojected into the scene's frame) or from
    procedural hills, meshed to an error bound or as a regular grid, with skirts, UVs and
    an orthophoto or a generated texture; coarser meshes become MSFT_lod levels. It becomes
    the scene's ground: buildings, before or after this step, stand on it, each at the
    lowest ground under its footprint."""

    name = "terrain.ground"
    params: ClassVar[Schema] = Schema(
        source=Param("path", None, "a DEM raster (GeoTIFF or any GDAL format) with its CRS; null: flat "
                     "ground with the hills given", must_exist=True),
        max_error_m=Param("float", 1.0, "the most any point of the mesh may differ from the height grid",
                          unit="m", min=0.001, max=1000),
        segments=Param("int", None, "a regular grid of this many segments a side instead of an "
                       "error-bounded mesh (the paper's terrain)", min=1, max=4096),
        levels_error_m=Param("list", [], "errors of coarser meshes, written as MSFT_lod levels",
                             item=Param("float", unit="m", min=0.001, max=10_000)),
        cell_m=Param("float", None, "the height grid's spacing (default: the DEM's pixel size, or 5 m "
                     "for hills)", unit="m", min=0.1, max=10_000),
        size_m=Param("float", None, "the side of the square of ground around the origin when the recipe's "
                     "location gives no radius (default: the DEM's extent, or 1,000 m)", unit="m",
                     min=1, max=1_000_000),
        texture=Param("path", None, "an image in a CRS (an orthophoto GeoTIFF) draped over the ground; "
                      "null: a texture shaded from the heights", must_exist=True),
        hills=Param("list", [], "hills and hollows on the ground, or on the DEM",
                    item=Param("mapping", fields=HILL)),
        seed=Param("int", 0, "seed of the hills' noise", min=0),
        skirt_m=Param("float", None, "how far the skirts hang below the edges (default: a tenth of the "
                      "relief, at least 5 m)", unit="m", min=0, max=10_000),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list[Issue]:
        issues = []
        for key in ("source", "texture"):
            path = options.get(key)
            if path is not None:
                import rasterio
                from rasterio.errors import RasterioIOError

                try:
                    with rasterio.open(path) as src:
                        if src.crs is None:
                            issues.append(Issue((key,), f"{path.name} has no coordinate reference system"))
                except RasterioIOError:
                    issues.append(Issue((key,), f"{path.name} is not a raster GDAL can read"))
        return issues

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        o = self.options
        source: Path | None = o["source"]
        if scene.frame is None:
            if source is None:
                raise InputError(f"{self.name}: give scene.location, or a DEM whose centre becomes the origin")
            lon, lat = H.centre_lonlat(source)
            scene.frame = GeoFrame(GeoPoint(lat, lon))
        frame = scene.frame
        grid = self._grid(frame, ctx)
        # A DEM's heights are above its vertical datum: the scene's origin is put at height 0.
        # Procedural ground is already there (hills rise from 0).
        datum = float(grid.at(np.array([0.0]), np.array([0.0]))[0]) if source is not None else 0.0
        ctx.facts["terrain"] = {"datum_m": datum}
        scene.extras.setdefault("terrain", {})["datum_m"] = datum
        image = H.read_image(o["texture"], frame, grid) if o["texture"] is not None else shaded(grid)
        scene.material(GROUND_MATERIAL, "ground", texture_png=_png(image))
        relief = float(grid.heights.max() - grid.heights.min())
        depth = o["skirt_m"] if o["skirt_m"] is not None else max(5.0, relief / 10)
        prims, surface = self._mesh(grid, o["max_error_m"], datum, depth, ctx)
        node = Node("terrain", prims, kind="terrain",
                    metadata={"datum_m": datum, "cell_m": grid.cell, "max_error_m": o["max_error_m"],
                              "source": source.name if source else "hills"})
        size = math.hypot(grid.east - grid.west, grid.north - grid.south)
        for error in sorted(o["levels_error_m"]):
            coverage = min(1.0, size / (error * 1080.0))
            node.lods.append((coverage, self._mesh(grid, error, datum, depth, ctx, level=True)[0]))
        scene.add(node)
        ctx.count("terrain.samples", grid.heights.size)
        scene.ground = TinGround(*surface)
        moved = settle(scene.ground, [n for n in scene.nodes if n.kind == "building"])
        ctx.count("terrain.buildings_set_on_the_ground", moved)

    def _grid(self, frame: GeoFrame, ctx: StepContext) -> H.HeightGrid:
        o = self.options
        source: Path | None = o["source"]
        box = self._box(ctx, source, frame)
        if source is not None:
            cell = o["cell_m"] or H.extent_in_frame(source, frame)[4]
            grid = H.read_dem(source, frame, box, cell)
        else:
            grid = H.hills_grid(box, o["cell_m"] or 5.0, [], o["seed"])
        if o["hills"]:
            extra = H.hills_grid((grid.west, grid.south, grid.east, grid.north), grid.cell, o["hills"], o["seed"])
            grid.heights = grid.heights + extra.heights[:grid.heights.shape[0], :grid.heights.shape[1]]
        return grid

    def _box(self, ctx: StepContext, source: Path | None, frame: GeoFrame) -> tuple[float, float, float, float]:
        """The ground's extent: the recipe's radius or box, else ``size_m``, else the DEM's."""
        loc = ctx.location
        radius = getattr(loc, "radius_m", None) if loc is not None else None
        if radius:
            return (-radius, -radius, radius, radius)
        if self.options["size_m"]:
            half = self.options["size_m"] / 2
            return (-half, -half, half, half)
        if source is not None:
            west, south, east, north, _ = H.extent_in_frame(source, frame)
            return (west, south, east, north)
        return (-500.0, -500.0, 500.0, 500.0)

    def _mesh(self, grid: H.HeightGrid, error: float, datum: float, depth: float, ctx: StepContext,
              level: bool = False) -> tuple[list[Primitive], tuple[np.ndarray, np.ndarray]]:
        """The ground's primitive (the surface and its skirts), and the surface alone as
        drawn (vertices as stored, in float32, and faces): what things stand on."""
        segments = self.options["segments"]
        if segments and not level:
            rc, faces = meshing.regular(grid, segments)
        else:
            rc, faces = meshing.error_bounded(grid, error)
        enu = meshing.to_enu(grid, rc, datum)
        if not level:
            ctx.count("terrain.triangles", len(faces))
        lowered, walls = meshing.skirt(enu, faces, depth)
        vertices = np.concatenate([enu, lowered])
        all_faces = np.concatenate([faces, walls])
        normals = vertex_normals(vertices, all_faces).astype(np.float32)
        prim = Primitive(vertices.astype(np.float32), all_faces.astype(np.uint32), GROUND_MATERIAL,
                         normals=normals, uvs=meshing.uvs(grid, vertices))
        return [prim], (prim.vertices[:len(enu)].astype(np.float64), faces)


def shaded(grid: H.HeightGrid, max_px: int = 1024) -> np.ndarray:
    """A ground texture from the heights: green lowlands to brown and grey heights,
    hillshaded from the northwest, (rows, cols, 3) uint8."""
    h = grid.heights
    step = max(1, int(math.ceil(max(h.shape) / max_px)))
    h = h[::step, ::step]
    gy, gx = np.gradient(h, grid.cell * step)
    slope = np.arctan(np.hypot(gx, gy))
    aspect = np.arctan2(-gx, gy)
    sun_az, sun_el = np.radians(315.0), np.radians(45.0)
    shade = np.clip(np.sin(sun_el) * np.cos(slope) + np.cos(sun_el) * np.sin(slope) * np.cos(sun_az - aspect), 0, 1)
    t = (h - h.min()) / max(float(h.max() - h.min()), 1e-9)
    low, mid, high = np.array([96, 128, 72]), np.array([140, 120, 84]), np.array([190, 188, 184])
    t = t[..., None]
    colour = np.where(t < 0.5, low + (mid - low) * (2 * t), mid + (high - mid) * (2 * t - 1))
    return np.clip(colour * (0.55 + 0.45 * shade[..., None]), 0, 255).astype(np.uint8)


def _png(image: np.ndarray) -> bytes:
    from PIL import Image

    out = io.BytesIO()
    Image.fromarray(image, "RGB").save(out, format="PNG", optimize=False)
    return out.getvalue()
