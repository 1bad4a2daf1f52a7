"""The ``gif`` exporter: a day's time-lapse, one render per frame of an
``environment.sky`` step's ``frames``, each lit by that moment's sun and sky."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import ClassVar

from vcm_core.components import Exporter
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.params import Param, Schema
from vcm_core.scene import Atmosphere, Scene, Sun
from vcm_environment.sky import FRAMES_KEY


def frame_light(scene: Scene, frame: dict) -> tuple[Sun, Atmosphere]:
    """The sun and atmosphere of one time-lapse frame (the scene's fog kept)."""
    return Sun(**frame["sun"]), dataclasses.replace(scene.atmosphere, **frame["sky"])


class GifExporter(Exporter):
    """An animated GIF of the day's frames (environment.sky's frames), with shadows, each
    stamped with its local time."""

    name = "environment.gif"
    format = "gif"
    suffixes = (".gif",)
    params: ClassVar[Schema] = Schema(
        width=Param("int", 960, "frame width", unit="px", min=64, max=4096),
        height=Param("int", 600, "frame height", unit="px", min=64, max=4096),
        frame_ms=Param("int", 250, "how long each frame shows", unit="ms", min=10, max=10_000),
        azimuth_deg=Param("float", 150.0, "where the camera stands, clockwise from north", unit="deg",
                          min=0, max=360),
        elevation_deg=Param("float", 45.0, "camera elevation above the horizon", unit="deg", min=5, max=90),
        camera=Param("str", "", "a scene camera to render by name; empty: framed on the buildings"),
    )

    def write(self, scene: Scene, path: Path, ctx: StepContext) -> None:
        from PIL import Image, ImageDraw

        from vcm_core.export.png import Renderer, RenderOptions

        frames = scene.extras.get(FRAMES_KEY)
        if not frames:
            raise InputError(f"{self.name}: a gif output needs an environment.sky step with frames "
                             "(e.g. frames: {start: \"05:00\", end: \"22:00\", every_min: 30})")
        o = self.options
        renderer = Renderer(scene, RenderOptions(width=o["width"], height=o["height"], azimuth_deg=o["azimuth_deg"],
                                                 elevation_deg=o["elevation_deg"], camera=o["camera"] or None))
        kept = scene.sun, scene.atmosphere
        pictures = []
        progress = ctx.progress(len(frames), f"{ctx.label}: frames")
        try:
            for frame in frames:
                scene.sun, scene.atmosphere = frame_light(scene, frame)
                picture = Image.fromarray(renderer.render())
                stamp = f"{frame['time'][11:16]}  sun {scene.sun.azimuth_deg:.0f}° / {scene.sun.elevation_deg:.1f}°"
                draw = ImageDraw.Draw(picture)
                draw.rectangle((8, 8, 16 + 7 * len(stamp), 28), fill=(255, 255, 255))
                draw.text((12, 12), stamp, fill=(20, 20, 20))
                pictures.append(picture.convert("P", palette=Image.Palette.ADAPTIVE, colors=255))
                progress.advance()
        finally:
            scene.sun, scene.atmosphere = kept
            progress.close()
        pictures[0].save(path, format="GIF", save_all=True, append_images=pictures[1:], duration=o["frame_ms"],
                         loop=0, optimize=False)
        ctx.count("frames", len(pictures))
