"""Messages to a talking head: analysis, keyframes, the GLB scene, the contact sheet and the GIF."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from vcm_core.scene import Camera, Scene
from vcm_face.controls import EMOTIONS, VISEMES, control_weights
from vcm_face.head import HeadModel
from vcm_face.keyframer import Performance, explicit_analysis, keyframe
from vcm_face.pose import pose
from vcm_face.sampling import Frames, sample, viseme_targets
from vcm_face.scene_parts import add_materials, clip, head_node

SHEET_LEVELS = (3, 6, 10)
EYE_HEIGHT_M = 1.6


def analyser(name: str | None = "emotion.rules"):
    """The text analyser component ``name`` from the installed plugins, or None if absent."""
    if not name:
        return None
    from vcm_core.registry import Registry

    info = Registry().components.get(name)
    if info is None:
        return None
    return info.cls()


@dataclass
class Message:
    text: str
    analysis: dict[str, Any]
    performance: Performance
    frames: Frames


def perform(head: HeadModel, texts: list[str], *, emotion: str | None = None, intensity: int = 2,
            analyser_name: str | None = "emotion.rules", speaker: str = "user", wpm: float = 165.0,
            fps: float = 30.0, seed: int = 0, phonemizer: str = "cmudict",
            analyses: list[dict[str, Any]] | None = None) -> list[Message]:
    """Keyframes for each message; the analyser's mood carries from one message to the next.

    ``analyses`` gives the Emotion Analyser's results for the texts (as ``vcm emotion
    analyse --json`` prints them); an explicit ``emotion`` (with ``intensity`` 0-3)
    replaces the analyser; otherwise it runs here.
    """
    if analyses is not None and len(analyses) != len(texts):
        raise ValueError(f"{len(analyses)} analyses for {len(texts)} messages")
    component = None if (emotion or analyses is not None) else analyser(analyser_name)
    if analyser_name and component is None and not emotion and analyses is None:
        raise LookupError(f"text analyser {analyser_name!r} is not installed (pip install vcm-emotion), "
                          "or give an explicit emotion")
    out = []
    for k, text in enumerate(texts):
        if analyses is not None:
            analysis = analyses[k]
        elif emotion:
            analysis = explicit_analysis(text, emotion, intensity)
        else:
            analysis = component.analyse(text, speaker)
        perf = keyframe(text, analysis, wpm=wpm, seed=seed, phonemizer=phonemizer)
        out.append(Message(text, analysis, perf, sample(perf, head, fps)))
    return out


def talking_scene(head: HeadModel, messages: list[Message], name: str = "talk") -> Scene:
    """A scene with the skinned head at eye height, one clip per message, and a camera on the face."""
    scene = Scene(name=name)
    materials = add_materials(scene, head)
    lift = EYE_HEIGHT_M - head.landmarks["eye_l"][2]
    scene.add(head_node(head, "head", materials, translation=(0.0, 0.0, lift), metadata={"messages": len(messages)}))
    for i, m in enumerate(messages, 1):
        anim = clip("head", m.frames, f"message_{i}")
        scene.animations.append(anim)
    eye = head.landmarks["eye_l"] * np.array([0, 1, 1]) + np.array([0.0, 0.0, lift])
    scene.cameras.append(Camera("face", position=(0.0, float(eye[1]) - 0.9, float(eye[2])),
                                target=(0.0, float(eye[1]), float(eye[2]) - 0.03), yfov_deg=22.0, aspect=1.0))
    scene.extras["messages"] = [{"text": m.text, "emotion": m.analysis.get("emotion"),
                                 "intensity": m.analysis.get("intensity"), "duration_s": m.performance.duration}
                                for m in messages]
    return scene


#: The contact sheet's tile width in pixels, by default, and the range it may take.
SHEET_TILE_PX = 320
SHEET_TILE_RANGE = (160, 1024)


def sheet_image(head: HeadModel, progress: Callable[[int], None] | None = None,
                tile_px: int = SHEET_TILE_PX) -> np.ndarray:
    """The contact sheet: a row per intensity (3, 6 and 10), each the neutral face and the
    six expressions, then the 16 visemes; expression tiles are ``tile_px`` wide."""
    from vcm_face.render import HeadRenderer, contact_sheet, label

    lo, hi = SHEET_TILE_RANGE
    if not lo <= tile_px <= hi:
        raise ValueError(f"the sheet's tile size is {lo} to {hi} pixels, not {tile_px}")
    tiles = []
    r = HeadRenderer(head, size=(tile_px, round(tile_px * 1.1875)))
    try:
        neutral = label(r.frame(pose(head, {})), "neutral")
        for level in SHEET_LEVELS:
            tiles.append(neutral)  # beside each row, the face each expression starts from
            for e in EMOTIONS:
                tiles.append(label(r.frame(pose(head, control_weights({e: level}))), f"{e} {level}"))
                if progress:
                    progress(len(tiles))
    finally:
        r.close()
    upper = contact_sheet(tiles, 1 + len(EMOTIONS))
    visemes = viseme_targets(head)
    mouth = round(tile_px * 0.75)
    r = HeadRenderer(head, size=(mouth, mouth), focus="mouth")
    tiles = []
    try:
        for v in VISEMES:
            tiles.append(label(r.frame(pose(head, {f"viseme_{v}": 1.0}, targets=visemes)), v))
            if progress:
                progress(len(EMOTIONS) * len(SHEET_LEVELS) + len(tiles))
    finally:
        r.close()
    lower = contact_sheet(tiles, 8)
    width = max(upper.shape[1], lower.shape[1])
    return np.concatenate([_padded(upper, width), _padded(lower, width)], axis=0)


def _padded(image: np.ndarray, width: int, background=(244, 241, 236)) -> np.ndarray:
    """``image`` widened to ``width`` with the sheet's background on the right."""
    if image.shape[1] == width:
        return image
    out = np.empty((image.shape[0], width, 3), dtype=np.uint8)
    out[:] = background
    out[:, :image.shape[1]] = image
    return out


def video_frames(head: HeadModel, messages: list[Message], fps: float = 15.0):
    """Rendered frames of the messages one after another, each with its text as a caption."""
    from vcm_face.render import HeadRenderer, caption

    visemes = viseme_targets(head)
    r = HeadRenderer(head, size=(400, 460))
    try:
        for m in messages:
            frames = sample(m.performance, head, fps)
            for i in range(len(frames.times)):
                t = frames.times[i]
                said = " ".join(w for w, start, _, _ in m.performance.words if start <= t)
                image = r.frame(pose(head, frames.weights_at(i), frames.rotations_at(i), targets=visemes))
                yield caption(image, said, m.analysis.get("emotion"))
    finally:
        r.close()
