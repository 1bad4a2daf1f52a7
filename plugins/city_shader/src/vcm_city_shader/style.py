"""The recipe step ``city_shader.style``: a scene restyled as cel, line, hatching or
watercolour artwork in its geometry and materials, so that any glTF viewer shows it."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from vcm_city_shader import cel, hatching, lines, watercolour
from vcm_city_shader.faces import light_direction, welded
from vcm_city_shader.kernel import LINE_MATERIAL, OUTLINE_MATERIAL, PAPER_MATERIAL
from vcm_core.components import Shader
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import Material, Node, Primitive, Scene, srgb_to_linear

STYLES = ("cel", "line", "hatching", "watercolour", "photoreal")
#: Kinds whose closed solids get the inverted-hull outline.
OUTLINED_KINDS = ("building", "head")
_HEX = "0123456789abcdefABCDEF"


def _is_hex(text: str) -> bool:
    return len(text) == 7 and text[0] == "#" and all(c in _HEX for c in text[1:])


class Style(Shader):
    """Restyles nodes as cel shading (2-4 flat tones from the sun, unlit vertex colours),
    line drawings (feature edges and silhouettes as glTF lines, an inverted-hull outline),
    hatching (tonal art maps in metre UVs) or watercolour (washes of a limited palette
    with pooled, wobbly edges), or leaves them photoreal."""

    name = "city_shader.style"
    params: ClassVar[Schema] = Schema(
        style=Param("choice", "cel", "cel, line, hatching, watercolour, or photoreal (the scene as it is)",
                    choices=STYLES),
        kinds=Param("list", ["building", "terrain", "landcover", "head", "chat_room"],
                    "the kinds of node to restyle (trees and the sky stay as they are unless named)",
                    item=Param("str")),
        per_kind=Param("mapping", {}, "options for one kind of node, e.g. {terrain: {tones: 2}}",
                       item=Param("mapping")),
        tones=Param("int", 3, "cel: tones per material", min=2, max=4),
        thresholds=Param("list", None, "cel: the Lambert cosines at which one tone gives way to the next "
                         "(tones - 1 of them; default: even steps)", item=Param("float", min=0, max=1)),
        shade_floor=Param("float", 0.45, "cel: the darkest tone's brightness, share of the material's colour",
                          min=0.05, max=0.95),
        outline=Param("bool", True, "cel, line and hatching: an inverted-hull outline around buildings and heads"),
        outline_width_m=Param("float", 0.3, "the outline's thickness", unit="m", min=0.01, max=10),
        line_color=Param("str", "#1c1c1c", "line and outline colour #rrggbb"),
        line_width_px=Param("float", 1.5, "line width in renders that can draw wide lines (WebGL draws 1 px)",
                            unit="px", min=0.5, max=20),
        crease_deg=Param("float", 30.0, "line: an edge between faces further apart than this is drawn",
                         unit="deg", min=1, max=179),
        silhouette_camera=Param("str", "", "line: also draw the silhouette seen from this scene camera"),
        paper=Param("str", "#f5f0e6", "the paper's colour #rrggbb (line, hatching, watercolour)"),
        hatching_tones=Param("int", 6, "hatching: stroke tones, paper to darkest", min=6, max=10),
        tile_m=Param("float", 3.0, "hatching: metres one stroke image covers", unit="m", min=0.1, max=100),
        tint=Param("float", 0.2, "hatching: how far the paper takes the material's colour", min=0, max=1),
        palette=Param("list", list(watercolour.PALETTE), "watercolour: the pigments #rrggbb",
                      item=Param("str")),
        seed=Param("int", 0, "seed of strokes and washes", min=0),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list[Issue]:
        issues = []
        for key in ("line_color", "paper"):
            if not _is_hex(options[key]):
                issues.append(Issue((key,), f"{options[key]!r} is not a #rrggbb colour"))
        for i, colour in enumerate(options["palette"]):
            if not _is_hex(colour):
                issues.append(Issue(("palette", i), f"{colour!r} is not a #rrggbb colour"))
        if not options["palette"]:
            issues.append(Issue(("palette",), "a palette needs at least one pigment"))
        thresholds = options["thresholds"]
        if thresholds is not None and len(thresholds) != options["tones"] - 1:
            issues.append(Issue(("thresholds",), f"{options['tones']} tones need {options['tones'] - 1} "
                                f"thresholds, not {len(thresholds)}"))
        for kind, overrides in options["per_kind"].items():
            _, found = cls.params.validate(overrides, ("per_kind", kind))
            issues.extend(found)
        return issues

    def options_for(self, kind: str) -> dict[str, Any]:
        overrides = self.options["per_kind"].get(kind)
        if not overrides:
            return self.options
        checked, _ = self.params.validate(overrides, ())
        return {**self.options, **{k: checked[k] for k in overrides}}

    def shade(self, scene: Scene, ctx: StepContext) -> None:
        o = self.options
        if o["style"] == "photoreal":
            return
        eye = None
        if o["style"] == "line" and o["silhouette_camera"]:
            cams = {c.name: c for c in scene.cameras}
            if o["silhouette_camera"] not in cams:
                raise InputError(f"{self.name}: silhouette_camera {o['silhouette_camera']!r} is not a camera of "
                                 f"the scene; it has {', '.join(sorted(cams)) or 'none'} (an environment.sky "
                                 "step's views come before this step)")
            eye = np.asarray(cams[o["silhouette_camera"]].position, dtype=np.float64)
        towards = light_direction(scene)
        art = hatching.tonal_art_map(o["hatching_tones"], o["seed"]) if o["style"] == "hatching" else None
        kinds = set(o["kinds"])
        progress = ctx.progress(len(scene.nodes))
        for node in scene.nodes:
            progress.advance()
            if node.kind not in kinds or not node.primitives:
                continue
            opt = self.options_for(node.kind)
            self._style_node(scene, node, opt, towards, art, eye, ctx)
            ctx.count(f"styled.{node.kind}")
        progress.close()

    def _style_node(self, scene: Scene, node: Node, opt: dict[str, Any], towards: np.ndarray,
                    art: tuple[list[bytes], list[float]] | None, eye: np.ndarray | None, ctx: StepContext) -> None:
        style = opt["style"]
        mesh = welded(node) if style == "line" or (opt["outline"] and node.kind in OUTLINED_KINDS) else None

        def restyle(prims: list[Primitive]) -> list[Primitive]:
            out: list[Primitive] = []
            for prim in prims:
                if not prim.triangle_count:
                    continue
                if style == "cel":
                    cel.cel_material(scene, prim.material)
                    thresholds = cel.thresholds_for(opt["tones"], opt["thresholds"])
                    out.append(cel.cel_primitive(prim, towards, opt["tones"], thresholds, opt["shade_floor"])[0])
                elif style == "line":
                    out.append(Primitive(prim.vertices, prim.faces, PAPER_MATERIAL, normals=prim.normals))
                elif style == "hatching":
                    assert art is not None
                    hatching.hatch_materials(scene, prim.material, art[0], srgb_to_linear(opt["paper"]), opt["tint"])
                    out.extend(hatching.hatch_primitives(prim, towards, opt["hatching_tones"], opt["tile_m"]))
                else:
                    palette = watercolour.palette_colours(opt["palette"])
                    base = scene.materials.get(prim.material)
                    pigment = watercolour.pigment_for(base.color if base else (0.8, 0.8, 0.8), palette)
                    watercolour.wash_material(scene, pigment, palette[pigment], np.array(srgb_to_linear(opt["paper"])),
                                              opt["seed"])
                    out.append(watercolour.wash_primitive(prim, towards, pigment))
            return out

        node.primitives = restyle(node.primitives)
        node.lods = [(coverage, restyle(prims)) for coverage, prims in node.lods]
        if style == "line":
            scene.materials.setdefault(PAPER_MATERIAL, Material(PAPER_MATERIAL, "paper", color=(
                *srgb_to_linear(opt["paper"]), 1.0), unlit=True))
            self._line_material(scene, opt)
            assert mesh is not None
            edges = lines.feature_edges(mesh, opt["crease_deg"])
            if eye is not None:
                contour = lines.silhouette_edges(mesh, eye - np.asarray(node.translation))
                edges = np.unique(np.sort(np.concatenate([edges, contour]), axis=1), axis=0)
                ctx.count("lines.silhouette", len(contour))
            if len(edges):
                node.lines.append(lines.as_lines(mesh, edges, LINE_MATERIAL, opt["line_width_px"]))
            ctx.count("lines.edges", len(edges))
        if opt["outline"] and node.kind in OUTLINED_KINDS and style in ("cel", "line", "hatching") and mesh is not None:
            self._line_material(scene, opt)
            hull = cel.outline_hull(mesh, opt["outline_width_m"], OUTLINE_MATERIAL)
            if hull is not None:
                node.primitives.append(hull)

    @staticmethod
    def _line_material(scene: Scene, opt: dict[str, Any]) -> None:
        colour = (*srgb_to_linear(opt["line_color"]), 1.0)
        scene.materials.setdefault(LINE_MATERIAL, Material(LINE_MATERIAL, "line", color=colour, unlit=True))  # type: ignore[arg-type]
        scene.materials.setdefault(OUTLINE_MATERIAL, Material(OUTLINE_MATERIAL, "outline", color=colour,  # type: ignore[arg-type]
                                                              unlit=True))
