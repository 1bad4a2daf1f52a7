"""The recipe step ``face.heads``: talking heads standing in the scene."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.params import Param, Schema
from vcm_core.scene import Scene
from vcm_face import DEFAULT_FPS, DEFAULT_WPM, FPS_RANGE, WPM_RANGE
from vcm_face.controls import EMOTIONS

HEAD = Schema(
    name=Param("str", help="the node's name (unique in the scene)"),
    position=Param("list", [0.0, 0.0], "[east, north] of the head in metres from the scene origin",
                   item=Param("float"), length=2),
    ground_m=Param("float", 0.0, "height of the ground under the speaker", unit="m", min=-500, max=9000),
    eye_height_m=Param("float", 1.6, "eye height above the ground", unit="m", min=0.3, max=3.0),
    facing_deg=Param("float", 180.0, "direction the face looks, clockwise from north", unit="deg", min=0, max=360),
    seed=Param("int", None, "a per-user head: proportions and colours from this seed (default head if null)",
               nullable=True),
    skin_tone=Param("int", None, "skin tone from 0 (light) to 5 (deep), over the seed's", min=0, max=5),
    width=Param("float", None, "head width relative to the default head, over the seed's", min=0.5, max=2.0),
    height=Param("float", None, "head height relative to the default head, over the seed's", min=0.5, max=2.0),
    jaw_width=Param("float", None, "jaw width relative to the default head, over the seed's", min=0.5, max=2.0),
    eye_spacing=Param("float", None, "distance between the eyes relative to the default head, over the seed's",
                      min=0.5, max=2.0),
    brow_height=Param("float", None, "brow height over the eyes: 1 the default head's, 1.15 3 mm higher, over "
                      "the seed's", min=0.5, max=2.0),
    text=Param("str", None, "a message the head says: one animation clip", nullable=True),
    emotion=Param("choice", None, "the message's emotion instead of the Emotion Analyser's",
                  choices=EMOTIONS, nullable=True),
    intensity=Param("int", 2, "with emotion: its intensity", min=0, max=3),
)


class Heads(SceneGenerator):
    """Talking heads: the rigged default head (or per-user variants) with their messages as clips."""

    name = "face.heads"
    params: ClassVar[Schema] = Schema(
        heads=Param("list", help="the heads to place", item=Param("mapping", fields=HEAD)),
        wpm=Param("float", DEFAULT_WPM, "speaking rate", unit="words/min", min=WPM_RANGE[0], max=WPM_RANGE[1]),
        fps=Param("float", DEFAULT_FPS, "animation sample rate", unit="Hz", min=FPS_RANGE[0], max=FPS_RANGE[1]),
        phonemes=Param("choice", "cmudict", "cmudict: the CMU dictionary and a duration model; espeak: "
                       "espeak-ng's phonemes and timings (needs espeak-ng)", choices=("cmudict", "espeak")),
        origin=Param("list", None, "[lat, lon] of the scene origin when the scene has no location",
                     item=Param("float"), length=2),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list:
        """Two heads of one name, found before any head is built (a name already taken by
        an earlier step's node can only be seen when the step runs)."""
        from vcm_core.params import repeated_names

        return repeated_names(options.get("heads") or [], "heads", "head")

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        from vcm_core.errors import InputError
        from vcm_face.head import default_head
        from vcm_face.scene_parts import add_materials, clip, head_node
        from vcm_face.talk import perform

        if scene.frame is None:
            if self.options["origin"] is None:
                raise InputError(f"{self.name}: heads need scene.location or the origin option")
            from vcm_core.geo import GeoFrame, GeoPoint

            lat, lon = self.options["origin"][:2]
            scene.frame = GeoFrame(GeoPoint(lat=lat, lon=lon))
        base = default_head()
        taken = {n.name for n in scene.nodes}
        with ctx.progress(len(self.options["heads"])) as progress:
            for k, spec in enumerate(self.options["heads"]):
                if spec["name"] in taken:
                    raise InputError(f"{self.name}: heads[{k}].name {spec['name']!r} is already in the scene")
                taken.add(spec["name"])
                head = _looked(base, spec)
                variant = 0 if head is base else 1 + k  # its own materials for its own colours
                head = _turned(head, spec["facing_deg"])
                materials = add_materials(scene, head, variant)
                e, n = spec["position"][:2]
                lift = spec["ground_m"] + spec["eye_height_m"] - float(head.landmarks["eye_l"][2])
                meta = {"seed": spec["seed"], "text": spec["text"]}
                scene.add(head_node(head, spec["name"], materials, (float(e), float(n), lift), meta))
                ctx.count("heads")
                if spec["text"]:
                    message = perform(head, [spec["text"]], emotion=spec["emotion"], intensity=spec["intensity"],
                                      wpm=self.options["wpm"], fps=self.options["fps"], seed=spec["seed"] or 0,
                                      phonemizer=self.options["phonemes"])[0]
                    scene.animations.append(clip(spec["name"], message.frames, f"{spec['name']}:message"))
                    ctx.count("clips")
                progress.advance()


def _looked(base, spec: dict):
    """The default head, or the variant the seed and the explicit look options ask for."""
    from vcm_face.variation import look_for, vary

    look = look_for(spec["seed"], spec.get("skin_tone"), width=spec.get("width"), height=spec.get("height"),
                    jaw_width=spec.get("jaw_width"), eye_spacing=spec.get("eye_spacing"),
                    brow_height=spec.get("brow_height"))
    return base if look is None else vary(base, look)


def _turned(head, facing_deg: float):
    """The head rotated about the vertical so that it looks toward ``facing_deg``."""
    if abs(facing_deg - 180.0) < 1e-9:
        return head
    from vcm_face.transfer import warp_head

    a = np.radians(180.0 - facing_deg)  # the default looks south (180 degrees)
    rot = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
    return warp_head(head, lambda p: np.asarray(p, dtype=np.float64) @ rot.T)
