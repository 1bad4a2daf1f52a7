"""The ``building_creator.roofs`` step: roofs and storeys for buildings, from tags or a recipe."""

from __future__ import annotations

import collections
import math
from typing import ClassVar

import numpy as np

from vcm_building_creator import roofs
from vcm_building_creator.solid import FLOOR, INSET, ROOF, SLAB, Insets, Orientation, build
from vcm_building_creator.tags import roof_across, roof_direction, roof_from_attributes, roof_height
from vcm_building_creator.texturing import apply_textures
from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import Node, Scene, merge_by_material

PLAN = Schema(
    path=Param("path", help="a DXF ground plan; closed polylines are footprints", must_exist=True),
    layer=Param("str", None, "the layer holding the footprints (default: every layer)"),
    height_m=Param("float", 9.0, "height of the roof's top", unit="m", min=1, max=1000),
    roof_shape=Param("str", None, "a registered roof shape (default: the step's)", nullable=True),
    levels=Param("int", None, "storeys below the roof", min=1, max=200),
    offset=Param("list", [0.0, 0.0], "[east, north] metres added to the plan's coordinates",
                 item=Param("float"), length=2),
)

FOOTPRINT = Schema(
    name=Param("str", help="the building's node name"),
    points=Param("list", help="outline [[east, north], ...] in metres around the scene origin",
                 item=Param("list", help="a corner: [east, north]", item=Param("float"), length=2)),
    height_m=Param("float", help="height of the roof's top above the ground", unit="m", min=1, max=1000),
    min_height_m=Param("float", 0.0, "height of the building's base", unit="m", min=0, max=999),
    roof_shape=Param("str", None, "a registered roof shape (default: the step's default_shape)", nullable=True),
    roof_height_m=Param("float", None, "roof height (default: the step's)", unit="m", min=0, max=300),
    levels=Param("int", None, "storeys below the roof", min=1, max=200),
    roof_direction_deg=Param("float", None, "the way a shed roof faces, clockwise from north (OSM roof:direction)",
                             unit="deg", min=0, max=360),
    roof_orientation=Param("choice", None, "across turns a rectangle's ridge to its short side "
                           "(OSM roof:orientation)", choices=("along", "across"), nullable=True),
)


class Roofs(SceneGenerator):
    """Roofs, storeys and per-storey materials for the scene's buildings and for drawn footprints.

    Existing buildings (from ``gis.buildings``) get the roof their ``roof:shape``,
    ``roof:height`` and ``roof:levels`` attributes ask for, or the recipe's
    defaults; where a shape cannot be built on a footprint, the next simpler one is,
    and the run report counts why.
    """

    name = "building_creator.roofs"
    # Every building with a footprint is built anew, so gis.buildings need not extrude them.
    rebuilds: ClassVar[frozenset[str]] = frozenset({"building"})
    params: ClassVar[Schema] = Schema(
        default_shape=Param("str", "flat", "shape for buildings without roof:shape: a registered roof "
                            f"shape (vcm_building_creator.roofs; the built-in ones are {', '.join(roofs.SHAPES)})"),
        roof_height_m=Param("float", 3.0, "roof height without roof:height or roof:levels", unit="m",
                            min=0, max=100),
        max_roof_share=Param("float", 0.5, "the roof takes at most this share of a building's height",
                             min=0.05, max=0.95),
        storey_height_m=Param("float", 3.0, "storey height, for roof:levels and storeys", unit="m",
                              min=1.5, max=10),
        footprints=Param("list", [], "buildings drawn in the recipe", item=Param("mapping", fields=FOOTPRINT)),
        origin=Param("list", None, "[lat, lon] for drawn footprints when the scene has no location",
                     item=Param("float"), length=2),
        plans=Param("list", [], "DXF ground plans whose closed polylines become buildings",
                    item=Param("mapping", fields=PLAN)),
        cornice_m=Param("float", 0.0, "a band standing out this far at each storey line and at the eaves",
                        unit="m", min=0, max=2),
        plinth_m=Param("float", 0.0, "a ground ring standing out this far at the foot of the walls",
                       unit="m", min=0, max=2),
        terrace_m=Param("float", 0.0, "set the top storey (with the roof) back this far", unit="m",
                        min=0, max=20),
        textures=Param("mapping", {}, "images by material ID, e.g. {2: roof.png, 10: facade.png} "
                       "(paths relative to the recipe); without them each ID has a plain colour",
                       item=Param("path", must_exist=True)),
    )

    @classmethod
    def check(cls, options: dict) -> list[Issue]:
        """Every roof shape named is registered (shapes can come from other plugins, so the
        schema cannot list them)."""
        named: list[tuple[tuple[str | int, ...], str | None]] = [(("default_shape",), options["default_shape"])]
        named += [(("footprints", i, "roof_shape"), f["roof_shape"]) for i, f in enumerate(options["footprints"])]
        named += [(("plans", i, "roof_shape"), p["roof_shape"]) for i, p in enumerate(options["plans"])]
        return [Issue(path, roofs.unknown(name)) for path, name in named
                if name is not None and name not in roofs.SHAPES]

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        opt = self.options
        counts: collections.Counter = ctx.counts
        if scene.frame is None:
            if opt["origin"] is None:
                if not any(n.footprint for n in scene.nodes) and (opt["footprints"] or opt["plans"]):
                    raise InputError(f"{self.name}: drawn footprints need scene.location or the origin option")
            else:
                scene.frame = GeoFrame(GeoPoint(lat=opt["origin"][0], lon=opt["origin"][1]))
        # the same for every building of the step
        self._insets = Insets(cornice_m=opt["cornice_m"], plinth_m=opt["plinth_m"], terrace_m=opt["terrace_m"])
        existing = [n for n in scene.nodes if n.kind == "building" and n.footprint]
        drawn = list(opt["footprints"])
        for plan in opt["plans"]:
            from vcm_building_creator.plans import read_dxf_footprints

            outlines, scale = read_dxf_footprints(plan["path"], plan["layer"])
            counts["plans.footprints"] += len(outlines)
            for k, ring in enumerate(outlines):
                drawn.append({"name": f"{plan['path'].stem}:{k}", "points": (ring + plan["offset"]).tolist(),
                              "height_m": plan["height_m"], "min_height_m": 0.0, "roof_shape": plan["roof_shape"],
                              "roof_height_m": None, "levels": plan["levels"]})
        with ctx.progress(len(existing) + len(drawn)) as progress:
            for node in existing:
                self._rebuild(node, counts)
                progress.advance()
            for spec in drawn:
                node = Node(spec["name"], kind="building", footprint=[[np.asarray(spec["points"], float)]],
                            metadata={"id": spec["name"], "source": "recipe", "height_m": spec["height_m"],
                                      "min_height_m": spec["min_height_m"],
                                      "attributes": _drawn_attributes(spec)})
                if spec["levels"]:
                    node.metadata["levels"] = spec["levels"]
                self._rebuild(node, counts, spec["roof_shape"], spec["roof_height_m"])
                if scene.ground is not None:  # a terrain step came first: stand it on the ground
                    from vcm_core.ground import settle

                    counts["buildings.set_on_the_ground"] += settle(scene.ground, [node])
                scene.add(node)
                progress.advance()
        used = {p.material for n in scene.nodes for p in n.primitives}
        _materials(scene, used)
        if opt["textures"]:
            counts["textures.materials"] += apply_textures(scene, opt["textures"], opt["storey_height_m"])

    def _rebuild(self, node: Node, counts: collections.Counter, shape: str | None = None,
                 height: float | None = None) -> None:
        opt, meta = self.options, node.metadata
        attrs = meta.get("attributes") or {}
        asked, note = (shape, None) if shape else roof_from_attributes(attrs, opt["default_shape"])
        if note:
            counts[note] += 1
        top = float(meta.get("height_m", 10.0))
        base = float(meta.get("min_height_m", 0.0))
        rh = height if height is not None else roof_height(attrs, opt["storey_height_m"], opt["roof_height_m"])
        if asked == "flat":
            rh = 0.0
        rh = min(rh, opt["max_roof_share"] * (top - base))
        eave = top - rh
        levels = meta.get("levels")
        if levels:
            n = max(1, int(round(float(levels))))
            storeys = [(eave - base) * (i + 1) / n for i in range(n - 1)]
        else:
            storeys = _arange(opt["storey_height_m"], eave - base, opt["storey_height_m"])
        direction, across = roof_direction(attrs), roof_across(attrs)
        orientation = _ALONG if direction is None and not across else Orientation(direction, across)
        if direction is not None:
            counts["roof.direction"] += 1
        if across:
            counts["roof.orientation_across"] += 1
        parts, shapes, reasons = [], [], []
        for polygon in node.footprint or []:
            if len(polygon) > 1:
                counts["roof.courtyards"] += 1
            built = build(polygon[0], base, eave, asked, rh, storeys, self._insets,
                          holes=polygon[1:], orientation=orientation,
                          # UVs only for a textured run: the glTF writer leaves them out
                          # for plain colours, and a city's would cost ~250 MB and 8% of the time.
                          uvs=bool(opt["textures"]),
                          # Built in float64 for exact joins; kept in float32 as the GIS step
                          # keeps a city (half the memory, and glTF stores float32 anyway:
                          # 0.5 mm 5 km from the origin).
                          float32=True)
            parts.append(built)
            shapes.append(built.shape)
            if built.reason:
                reasons.append(built.reason)
                counts[f"roof.fallback.{asked}->{built.shape}"] += 1
        if not parts:
            return
        counts[f"roof.{shapes[0]}"] += 1
        # (a material with one primitive keeps it: a plain solid's are only sorted)
        node.primitives = merge_by_material([p for b in parts for p in b.primitives])
        meta.update(roof_shape=shapes[0], roof_shape_asked=asked, roof_height_m=round(rh, 4),
                    eave_height_m=round(eave, 4))
        if reasons:
            meta["roof_fallback"] = "; ".join(sorted(set(reasons)))


_ALONG = Orientation()


def _arange(start: float, stop: float, step: float) -> list[float]:
    """``np.arange(start, stop, step)`` as a list of floats, in its very arithmetic (a
    count from the span, then start + i * (the second value - start)), without numpy
    per building."""
    count = math.ceil((stop - start) / step)
    if count <= 1:
        return [start] if count == 1 else []
    second = start + step
    delta = second - start
    return [start, second] + [start + i * delta for i in range(2, count)]


def _drawn_attributes(spec: dict) -> dict:
    """A drawn footprint's options as the attributes a GIS source would give (OSM tag names)."""
    out = {k: v for k, v in spec.items() if k not in ("points", "roof_direction_deg", "roof_orientation")}
    if spec.get("roof_direction_deg") is not None:
        out["roof:direction"] = spec["roof_direction_deg"]
    if spec.get("roof_orientation"):
        out["roof:orientation"] = spec["roof_orientation"]
    return out


def _materials(scene: Scene, used: set[int]) -> None:
    """Distinct plain colours per material ID in use (textures come from recipes)."""
    # The roofs are this step's now: give them a tile colour even where an earlier step
    # (gis.buildings) defined the roof material for its flat tops.
    scene.material(ROOF, "roof").color = (0.42, 0.16, 0.10, 1.0)
    if SLAB in used:
        scene.material(SLAB, "slab", color=(0.5, 0.5, 0.5, 1.0))
    if INSET in used:
        scene.material(INSET, "cornice", color=(0.93, 0.91, 0.86, 1.0), roughness=0.7)
    for i in range(40):
        if FLOOR + i not in used:
            continue
        shade = 0.86 - 0.10 * (i % 2) - 0.02 * (i // 2 % 5)
        scene.material(FLOOR + i, f"storey {i}", color=(shade, shade * 0.92, shade * 0.80, 1.0), roughness=0.9)
