"""The recipe step ``city_shader.style``: a scene restyled as cel, line, hatching or
watercolour artwork in its geometry and materials, so that any glTF viewer shows it."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from vcm_city_shader import cel, hatching, lines, rigged, watercolour
from vcm_city_shader.faces import facet_uvs, flat, light_direction, part, welded
from vcm_city_shader.kernel import (
    HATCH_BASE,
    HATCH_STRIDE,
    LINE_MATERIAL,
    OUTLINE_MATERIAL,
    PAPER_MATERIAL,
    WATERCOLOUR_BASE,
)
from vcm_core.colour import hex_to_linear, is_hex
from vcm_core.components import Shader
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import Material, Node, Primitive, Scene

STYLES = ("cel", "line", "hatching", "watercolour", "photoreal")
#: Kinds whose closed solids get the inverted-hull outline.
OUTLINED_KINDS = ("building", "head")
#: The kinds of node restyled unless the recipe names others.
DEFAULT_KINDS = ("building", "terrain", "landcover", "head", "chat_room")


class Style(Shader):
    """Restyles nodes as cel shading (2-4 flat tones from the sun, unlit vertex colours),
    line drawings (feature edges and silhouettes as glTF lines, an inverted-hull outline),
    hatching (tonal art maps in metre UVs) or watercolour (washes of a limited palette
    with pooled, wobbly edges), or leaves them photoreal."""

    name = "city_shader.style"
    params: ClassVar[Schema] = Schema(
        style=Param("choice", "cel", "cel, line, hatching, watercolour, or photoreal (the scene as it is)",
                    choices=STYLES),
        kinds=Param("list", list(DEFAULT_KINDS),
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
            if not is_hex(options[key]):
                issues.append(Issue((key,), f"{options[key]!r} is not a #rrggbb colour"))
        for i, colour in enumerate(options["palette"]):
            if not is_hex(colour):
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
        by_kind: dict[str, list[Node]] = {}
        for node in scene.nodes:
            if node.kind in o["kinds"] and node.primitives:
                by_kind.setdefault(node.kind, []).append(node)
        present = sorted({node.kind for node in scene.nodes if node.primitives})
        for kind in o["kinds"]:
            if kind not in present and kind not in DEFAULT_KINDS:  # a kind named by hand: a typo?
                ctx.warn(f"{self.name}: no node of kind {kind!r} to restyle; the scene's kinds are "
                         f"{', '.join(present) or 'none'}")
        progress = ctx.progress(sum(len(nodes) for nodes in by_kind.values()))
        for kind, nodes in by_kind.items():  # a batch per kind: each kind may have options of its own
            opt = self.options_for(kind)
            self._style_nodes(scene, nodes, opt, towards, eye, ctx)
            ctx.count(f"styled.{kind}", len(nodes))
            progress.advance(len(nodes))
        progress.close()

    def _style_nodes(self, scene: Scene, nodes: list[Node], opt: dict[str, Any], towards: np.ndarray,
                     eye: np.ndarray | None, ctx: StepContext) -> None:
        """Restyle ``nodes`` (and their coarser levels) in one batch."""
        # Every primitive with faces, and where it goes back: (node, level; -1 the finest).
        slots: list[tuple[int, int]] = []
        prims: list[Primitive] = []
        for n, node in enumerate(nodes):
            for level, group in [(-1, node.primitives)] + [(i, p) for i, (_, p) in enumerate(node.lods)]:
                for prim in group:
                    if prim.triangle_count:
                        slots.append((n, level))
                        prims.append(prim)
        parts = self._restyle(scene, prims, opt, towards)
        finest: list[list[Primitive]] = [[] for _ in nodes]
        levels: list[list[list[Primitive]]] = [[[] for _ in node.lods] for node in nodes]
        for index, styled in parts:
            n, level = slots[index]
            (finest[n] if level < 0 else levels[n][level]).append(styled)
        for n, node in enumerate(nodes):
            node.primitives = finest[n]
            node.lods = [(coverage, levels[n][i]) for i, (coverage, _) in enumerate(node.lods)]
        style = opt["style"]
        outlined = opt["outline"] and style in ("cel", "line", "hatching") and nodes[0].kind in OUTLINED_KINDS
        if style != "line" and not outlined:
            return
        mesh = welded(nodes)
        if style == "line":
            self._lines(scene, nodes, mesh, opt, eye, ctx)
        if outlined:
            self._line_material(scene, opt)
            pushed = cel.hull_vertices(mesh, opt["outline_width_m"])
            for n, node in enumerate(nodes):
                if node.skeleton is not None or any(p.morph_targets for p in node.primitives):
                    continue  # a still hull would not follow the face as it moves
                hull = cel.outline_hull(mesh, pushed, n, OUTLINE_MATERIAL)
                if hull is not None:
                    node.primitives.append(hull)

    def _restyle(self, scene: Scene, prims: list[Primitive], opt: dict[str, Any],
                 towards: np.ndarray) -> list[tuple[int, Primitive]]:
        """The styled parts of ``prims``: (index into prims, part) pairs. Rigged ones
        (heads) are styled per vertex, the rest in one batch."""
        plain = [i for i, p in enumerate(prims) if not rigged.is_rigged(p)]
        out = [(plain[i], styled) for i, styled in self._restyle_batch(scene, [prims[i] for i in plain], opt, towards)]
        for i, prim in enumerate(prims):
            if rigged.is_rigged(prim):
                out += [(i, styled) for styled in rigged.restyle(prim, opt["style"], opt, towards,
                                                                   self._materials_for(scene, prim, opt))]
        return out

    def _materials_for(self, scene: Scene, prim: Primitive, opt: dict[str, Any]) -> dict[str, int]:
        """The styled materials of ``prim``'s material, made if new (for rigged primitives)."""
        style = opt["style"]
        if style == "cel":
            return {"cel": cel.cel_material(scene, prim.material)}
        if style == "line":
            self._paper(scene, opt)
            return {"paper": PAPER_MATERIAL}
        if style == "hatching":
            images, _ = hatching.tonal_art_map(opt["hatching_tones"], opt["seed"])
            hatching.hatch_materials(scene, prim.material, images, hex_to_linear(opt["paper"]), opt["tint"])
            return {"hatching": HATCH_BASE + prim.material * HATCH_STRIDE}
        palette = watercolour.palette_colours(opt["palette"])
        base = scene.materials.get(prim.material)
        pigment = watercolour.pigment_for(base.color if base else (0.8, 0.8, 0.8), palette)
        watercolour.wash_material(scene, pigment, palette[pigment], np.array(hex_to_linear(opt["paper"])), opt["seed"])
        return {"watercolour": WATERCOLOUR_BASE + pigment}

    @staticmethod
    def _paper(scene: Scene, opt: dict[str, Any]) -> None:
        scene.materials.setdefault(PAPER_MATERIAL, Material(PAPER_MATERIAL, "paper", color=(
            *hex_to_linear(opt["paper"]), 1.0), unlit=True))

    def _restyle_batch(self, scene: Scene, prims: list[Primitive], opt: dict[str, Any],
                       towards: np.ndarray) -> list[tuple[int, Primitive]]:
        """``prims`` restyled in one batch of flat faces."""
        if not prims:
            return []
        style = opt["style"]
        if style == "line":  # plain paper under the lines
            self._paper(scene, opt)
            return [(i, Primitive.of_arrays(p.vertices, p.faces, PAPER_MATERIAL)) for i, p in enumerate(prims)]
        faces = flat(prims)
        starts = faces.starts.tolist()
        if style == "cel":
            thresholds = cel.thresholds_for(opt["tones"], opt["thresholds"])
            colours, _ = cel.cel_colours(faces, towards, opt["tones"], thresholds, opt["shade_floor"])
            return [(i, part(faces, starts[i], starts[i + 1], cel.cel_material(scene, p.material),
                             uvs=faces.uvs, colors=colours)) for i, p in enumerate(prims)]
        if style == "hatching":
            images, _ = hatching.tonal_art_map(opt["hatching_tones"], opt["seed"])
            for material in {p.material for p in prims}:
                hatching.hatch_materials(scene, material, images, hex_to_linear(opt["paper"]), opt["tint"])
            return hatching.hatch_parts(faces, towards, opt["hatching_tones"], opt["tile_m"],
                                        [p.material for p in prims])
        palette = watercolour.palette_colours(opt["palette"])
        paper = np.array(hex_to_linear(opt["paper"]))
        pigments: dict[int, int] = {}
        for material in {p.material for p in prims}:
            base = scene.materials.get(material)
            pigments[material] = watercolour.pigment_for(base.color if base else (0.8, 0.8, 0.8), palette)
            watercolour.wash_material(scene, pigments[material], palette[pigments[material]], paper, opt["seed"])
        colours, uvs = watercolour.wash_colours(faces, towards), facet_uvs(faces).astype(np.float32)
        return [(i, part(faces, starts[i], starts[i + 1], WATERCOLOUR_BASE + pigments[p.material],
                         uvs=uvs, colors=colours)) for i, p in enumerate(prims)]

    def _lines(self, scene: Scene, nodes: list[Node], mesh, opt: dict[str, Any], eye: np.ndarray | None,
               ctx: StepContext) -> None:
        self._line_material(scene, opt)
        edges = lines.feature_edges(mesh, opt["crease_deg"])
        if eye is not None:
            translations = np.array([n.translation for n in nodes], dtype=np.float64)
            owner = np.searchsorted(mesh.face_starts, np.arange(len(mesh.faces)), side="right") - 1
            contour = lines.silhouette_edges(mesh, eye - translations[owner])
            edges = np.unique(np.sort(np.concatenate([edges, contour]), axis=1), axis=0)
            ctx.count("lines.silhouette", len(contour))
        for n, drawn in lines.node_lines(mesh, edges, LINE_MATERIAL, opt["line_width_px"]):
            # Lines would not follow a rig (and glTF wants every primitive of a morphing
            # mesh to have its targets): a head is drawn in tones instead.
            if not any(rigged.is_rigged(p) for p in nodes[n].primitives):
                nodes[n].lines.append(drawn)
        ctx.count("lines.edges", len(edges))

    @staticmethod
    def _line_material(scene: Scene, opt: dict[str, Any]) -> None:
        colour = (*hex_to_linear(opt["line_color"]), 1.0)
        scene.materials.setdefault(LINE_MATERIAL, Material(LINE_MATERIAL, "line", color=colour, unlit=True))  # type: ignore[arg-type]
        scene.materials.setdefault(OUTLINE_MATERIAL, Material(OUTLINE_MATERIAL, "outline", color=colour,  # type: ignore[arg-type]
                                                              unlit=True))
