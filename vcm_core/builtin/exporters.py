"""The core exporters: GLB, glTF (JSON, embedded buffer) and a PNG preview."""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

from vcm_core.colour import is_hex
from vcm_core.components import Exporter
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.export import gltf_scene
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import Scene

_LAYOUT = dict(
    layout=Param("choice", "nodes", "nodes: one glTF node per scene node with its attributes in "
                 "extras; merged: one mesh per tile and material with per-vertex feature IDs and "
                 "a property table (EXT_mesh_features, EXT_structural_metadata)",
                 choices=("nodes", "merged")),
    tile_size_m=Param("float", 250.0, "tile edge for the merged layout", unit="m", min=10, max=100_000),
)


class GlbExporter(Exporter):
    """Binary glTF 2.0 (.glb) with geo-reference and provenance in the scene extras."""

    name = "core.glb"
    format = "glb"
    suffixes = (".glb",)
    params: ClassVar[Schema] = Schema(**_LAYOUT)

    def write(self, scene: Scene, path: Path, ctx: StepContext) -> None:
        builder = gltf_scene.build(scene, self.options["layout"], self.options["tile_size_m"])
        with path.open("wb") as out:
            builder.write_glb(out)


class GltfExporter(Exporter):
    """glTF 2.0 JSON (.gltf) with its buffer embedded as a data URI."""

    name = "core.gltf"
    format = "gltf"
    suffixes = (".gltf",)
    params: ClassVar[Schema] = Schema(**_LAYOUT)

    def write(self, scene: Scene, path: Path, ctx: StepContext) -> None:
        builder = gltf_scene.build(scene, self.options["layout"], self.options["tile_size_m"])
        path.write_bytes(builder.gltf())


class PngExporter(Exporter):
    """A PNG picture of the scene, rendered offscreen, framed on it and lit by its sun."""

    name = "core.png"
    format = "png"
    suffixes = (".png",)
    params: ClassVar[Schema] = Schema(
        width=Param("int", 1600, "image width", unit="px", min=64, max=8192),
        height=Param("int", 1000, "image height", unit="px", min=64, max=8192),
        azimuth_deg=Param("float", 150.0, "where the camera stands, clockwise from north",
                          unit="deg", min=0, max=360),
        elevation_deg=Param("float", 40.0, "camera elevation above the horizon", unit="deg",
                            min=5, max=90),
        fov_deg=Param("float", 30.0, "vertical field of view (smaller looks flatter, from further away)",
                      unit="deg", min=5, max=90),
        shadows=Param("bool", True, "cast the sun's shadows"),
        background=Param("str", "", "background colour (#rrggbb); empty: the sky of the scene's "
                         "atmosphere (a gradient an environment step sets; light grey-blue without one)"),
        camera=Param("str", "", "the scene camera to render, by name (an environment step's views); "
                     "empty: a view framed on the buildings from azimuth_deg and elevation_deg"),
        frame_s=Param("float", -1.0, "pose the scene as its animation stands this many seconds in (morph "
                      "weights and joints, as a viewer plays it: a talking head mid-word); negative: "
                      "the rest pose", unit="s", min=-1.0),
        animation=Param("str", "", "the clip frame_s reads, by name; empty: the scene's first"),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list[Issue]:
        background = options.get("background") or ""
        if background and not is_hex(background):
            return [Issue(("background",), f"{background!r} is not a #rrggbb colour")]
        return []

    def write(self, scene: Scene, path: Path, ctx: StepContext) -> None:
        from vcm_core.export.png import render_png

        o = self.options
        if o["camera"] and o["camera"] not in {c.name for c in scene.cameras}:
            raise InputError(f"outputs: png camera {o['camera']!r} is not a camera of the scene; it has "
                             f"{', '.join(sorted(c.name for c in scene.cameras)) or 'none'}")
        if o["frame_s"] >= 0.0:
            from vcm_core.posing import posed_scene

            try:
                scene = posed_scene(scene, o["frame_s"], o["animation"] or None)
            except KeyError as exc:
                raise InputError(f"outputs: png frame_s: {exc.args[0]}") from None
        render_png(scene, path, width=o["width"], height=o["height"], azimuth_deg=o["azimuth_deg"],
                   elevation_deg=o["elevation_deg"], shadows=o["shadows"], background=o["background"] or None,
                   fov_deg=o["fov_deg"], camera=o["camera"] or None)


class GeoJsonExporter(Exporter):
    """The scene's footprints as GeoJSON (RFC 7946): WGS 84 longitude and latitude, one
    Feature per node with a footprint, its attributes (height, height_source, ...) as
    properties."""

    name = "core.geojson"
    format = "geojson"
    suffixes = (".geojson", ".json")
    params: ClassVar[Schema] = Schema(
        kinds=Param("list", ["building"], "the node kinds written", item=Param("str")),
        precision=Param("int", 8, "decimal places of the degrees (8: about a millimetre)", min=4, max=12),
    )

    def write(self, scene: Scene, path: Path, ctx: StepContext) -> None:
        import json

        from vcm_core.export.geojson import feature_collection

        if scene.frame is None:
            raise InputError("outputs: geojson needs a geo-referenced scene (scene.location, or a step "
                             "that reads geo-referenced data)")
        collection = feature_collection(scene, set(self.options["kinds"]), self.options["precision"])
        path.write_text(json.dumps(collection, ensure_ascii=False, separators=(",", ":")) + "\n",
                        encoding="utf-8")
