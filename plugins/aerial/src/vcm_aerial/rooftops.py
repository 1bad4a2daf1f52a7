"""The ``aerial.rooftops`` generator: buildings found in an aerial image, with heights."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import shapely

from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.geo import GeoFrame
from vcm_core.geometry.extrude import Footprints, extrude
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import ROOF_MATERIAL, WALL_MATERIAL, Node, Primitive, Scene

SUN = Schema(
    azimuth_deg=Param("float", help="the sun's azimuth, clockwise from north", unit="deg", min=0, max=360),
    elevation_deg=Param("float", None, "the sun's elevation; without it heights cannot come from shadows",
                        unit="deg", min=0.5, max=90),
)
VIEW = Schema(
    off_nadir_deg=Param("float", help="the sensor's angle from straight down", unit="deg", min=0, max=60),
    azimuth_deg=Param("float", help="the direction from the scene towards the sensor, clockwise from "
                      "north (MEANSATAZ)", unit="deg", min=0, max=360),
)
#: The material the image is drawn with when it is laid on the ground.
IMAGE_MATERIAL = 40


class Rooftops(SceneGenerator):
    """Rooftops detected in an aerial GeoTIFF, with heights measured from their shadows.

    After Lin and Nevatia: line segments seed parallelogram hypotheses constrained by
    the viewing geometry (formula 1), the image's evidence (edges, a smooth inside,
    and above all the shadow beside the roof on the side away from the sun) keeps or
    drops them, a global selection resolves overlaps and joins L-shaped and composite
    roofs, and each roof's height follows from its shadow's width (formula 2). Where
    the shadow is unreliable a GIS footprint the roof overlaps (an earlier
    ``gis.buildings`` step, which this step's buildings replace) or ``default_height_m``
    gives the height, and ``height_source`` says which.
    """

    name = "aerial.rooftops"
    params: ClassVar[Schema] = Schema(
        image=Param("path", help="the aerial image: a GeoTIFF (any CRS; pan or RGB)", must_exist=True),
        band=Param("int", None, "the band to use (default: the one band, or luminance of RGB)", min=1, max=64),
        sun=Param("mapping", None, "the sun at acquisition; default: from acquired, else the image's "
                  "metadata, else the shadows' direction estimated from the image", fields=SUN),
        acquired=Param("str", None, "acquisition time, ISO 8601 with UTC offset, for the sun's position"),
        view=Param("mapping", None, "the sensor's angles; default: the image's metadata, else nadir",
                   fields=VIEW),
        image_geometry=Param("choice", "orthorectified", "orthorectified: the ground is drawn to scale "
                             "(a map-grid GeoTIFF); raw: foreshortened by the view (formula 1 applies)",
                             choices=("orthorectified", "raw")),
        detector=Param("choice", "fld", "line segments by OpenCV's FastLineDetector or LSD",
                       choices=("fld", "lsd")),
        min_score=Param("float", 0.2, "hypotheses scoring below this (0-1) are dropped", min=0.0, max=1.0),
        min_area_m2=Param("float", 20.0, "roofs smaller than this are dropped", unit="m2", min=1.0),
        default_height_m=Param("float", 6.0, "height where neither the shadow nor GIS gives one",
                               unit="m", min=1.0, max=500.0),
        drape=Param("bool", True, "lay the image on the ground under the buildings (flat ground only: "
                    "over a terrain, give terrain.ground the image as its texture)"),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list[Issue]:
        """The image is a georeferenced raster, and ``acquired`` a time with its offset."""
        from vcm_aerial.geometry_setup import parse_time
        from vcm_aerial.image import check_image

        try:
            check_image(options["image"], options.get("band"))
        except InputError as exc:
            return [Issue(("image",), str(exc))]
        if options.get("acquired"):
            try:
                parse_time(options["acquired"], "acquired")
            except InputError as exc:
                return [Issue(("acquired",), str(exc).removeprefix("acquired: "))]
        return []

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        from vcm_aerial import debug, geometry_setup
        from vcm_aerial.find import find_buildings
        from vcm_aerial.image import image_centre, read_aerial
        from vcm_aerial.shadows import shadow_mask

        o = self.options
        path: Path = o["image"]
        progress = ctx.progress(7, f"{ctx.label} ({path.name})")
        if scene.frame is None:
            scene.frame = GeoFrame(image_centre(path))
        image = read_aerial(path, scene.frame, o["band"])
        mask = shadow_mask(image)
        progress.advance(1)
        resolved = geometry_setup.resolve(image, scene.frame, o["sun"], o["acquired"], o["view"],
                                          o["image_geometry"] == "orthorectified")
        progress.advance(1)
        terrain = scene.ground  # an earlier terrain step's, or None
        result = find_buildings(image, resolved.geometry, mask, gis=_gis_footprints(scene),
                                default_height_m=o["default_height_m"], terrain=terrain, detector=o["detector"],
                                min_score=o["min_score"], min_area_m2=o["min_area_m2"], progress=progress)
        found, measured = result.detection, result.heights
        progress.advance(1)

        replaced = {h.gis_id for h in measured if h.gis_id is not None}
        if replaced:
            scene.nodes = [n for n in scene.nodes if not (n.kind == "building" and n.name in replaced)]
        nodes = _buildings(scene, image, result, ctx)
        if o["drape"] and terrain is None:
            _drape(scene, image)
        elif o["drape"]:  # a flat picture would cut through the terrain
            ctx.warn(f"{path.name}: not laid on the ground, which an earlier terrain step made; give "
                     "terrain.ground the image as its texture instead")
        labels = [f"{h.height_m:.1f} {h.source.split(':')[0]}" for h in measured]
        scene.products[self.name] = debug.DebugData(image, found, mask, labels, o["min_score"])
        progress.close()
        if terrain is not None:
            from vcm_core.ground import settle

            settle(terrain, nodes)

        _report(ctx, scene, image, found, resolved, measured, len(nodes), len(replaced))


def _report(ctx: StepContext, scene: Scene, image, found, resolved, measured: list, buildings: int,
            replaced: int) -> None:
    """The run report's counts, warnings and facts; the sun and view in the scene extras."""
    from vcm_aerial.geometry_setup import ESTIMATED

    geometry = found.geometry
    for h in measured:
        ctx.count("height_source." + h.source.split(":")[0])
    ctx.count("aerial.segments", len(found.segments))
    ctx.count("aerial.hypotheses", len(found.hypotheses))
    ctx.count("buildings", buildings)
    ctx.count("aerial.gis_buildings_replaced", replaced)
    name = image.path.name
    if resolved.sun_from == ESTIMATED:
        ctx.warn(f"{name}: the sun's direction was estimated from the image (shadows fall towards "
                 f"{geometry.shadow_azimuth_deg:.0f} deg); without its elevation no height comes from a "
                 "shadow: give sun or acquired")
    elif geometry.sun_elevation_deg is None:
        ctx.warn(f"{name}: the sun's elevation is unknown, so no height comes from a shadow: give "
                 "sun.elevation_deg or acquired")
    sun = {"azimuth_deg": round(geometry.sun_azimuth_deg, 2), "from": resolved.sun_from,
           "elevation_deg": None if geometry.sun_elevation_deg is None else round(geometry.sun_elevation_deg, 2)}
    view = {"off_nadir_deg": geometry.off_nadir_deg, "azimuth_deg": geometry.view_azimuth_deg,
            "from": resolved.view_from}
    facts = {"image": name, "gsd_m": round(image.gsd, 4), "pixels": list(image.shape), "sun": sun, "view": view}
    scene.extras["aerial"] = facts
    ctx.facts["aerial"] = {**facts, "stage_ms": found.stage_ms}


def _gis_footprints(scene: Scene) -> list:
    from vcm_aerial.heights import GisFootprint

    out = []
    for node in scene.nodes:
        if node.kind != "building" or not node.footprint or node.metadata.get("source") == "aerial":
            continue
        height = node.metadata.get("height_m")
        if height is None:
            continue
        polygons = [shapely.Polygon(p[0], p[1:]) for p in node.footprint]
        out.append(GisFootprint(node.name, shapely.union_all(polygons), float(height)))
    return out


def _buildings(scene: Scene, image, result, ctx: StepContext) -> list[Node]:
    """One node per roof: its footprint (the roof moved back by its lean), extruded."""
    if not result.footprints:
        ctx.warn(f"{image.path.name}: no rooftops were found")
        return []
    footprints = Footprints.from_rings([[r] for r in result.footprints])
    solids = extrude(footprints, np.zeros(len(result.footprints)), np.array([h.height_m for h in result.heights]))
    scene.building_materials()
    nodes = []
    for k, (roof, h) in enumerate(zip(result.detection.roofs, result.heights)):
        ring = footprints.coords[footprints.ring_offsets[k]:footprints.ring_offsets[k + 1]]
        meta = {"id": f"aerial-{k + 1}", "source": "aerial", "height_m": round(h.height_m, 3),
                "height_source": h.source, "confidence": round(roof.score, 3),
                "min_height_m": 0.0, "area_m2": round(float(shapely.Polygon(ring).area), 2),
                "parts": len(roof.parts), "shadow_case": h.case}
        if h.shadow.width_m is not None:
            meta["shadow_width_m"] = round(h.shadow.width_m, 3)
        if h.note and h.source != "shadow":
            meta["shadow_note"] = h.note
        if h.gis_id is not None:
            meta["gis_id"] = h.gis_id
        node = Node(name=meta["id"], primitives=solids.primitives(k, WALL_MATERIAL, ROOF_MATERIAL),
                    kind="building", metadata=meta, footprint=[[ring]])
        nodes.append(scene.add(node))
    return nodes


def _drape(scene: Scene, image) -> None:
    """The image as a textured quad on the ground (height 0), under the buildings."""
    from PIL import Image

    from vcm_aerial.lines import as_bytes

    grey = as_bytes(image.grey)
    rows, cols = grey.shape
    step = max(1, int(np.ceil(max(rows, cols) / 2048)))
    alpha = np.where(image.valid, 255, 0).astype(np.uint8)  # no-data and the corners reprojection adds
    rgba = np.dstack([grey, grey, grey, alpha])[::step, ::step]
    out = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba), "RGBA").save(out, format="PNG", optimize=False)
    scene.material(IMAGE_MATERIAL, "aerial image", texture_png=out.getvalue(), roughness=1.0, alpha_cutoff=0.5)
    east, north = image.to_local(np.array([0.0, cols, cols, 0.0]) - 0.5, np.array([rows, rows, 0.0, 0.0]) - 0.5)
    vertices = np.column_stack([east, north, np.zeros(4)])
    faces = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)
    uvs = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
    quad = Primitive.of_arrays(vertices, faces, IMAGE_MATERIAL, normals=np.tile([0.0, 0.0, 1.0], (4, 1)), uvs=uvs)
    scene.add(Node(name="aerial-image", primitives=[quad], kind="ground", metadata={"image": image.path.name}))
    if scene.ground is None:  # the image is the ground: pictures draw it instead of their plane
        from vcm_core.ground import FlatGround

        scene.ground = FlatGround()
