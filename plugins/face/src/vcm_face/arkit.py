"""The 52 ARKit blendshapes and the FACS action units they realise.

The blendshape names are Apple ARKit's, which the Face Units pack follows and which
three.js players (TalkingHead, Ready Player Me avatars) animate by name.
"""

from __future__ import annotations

ARKIT_NAMES: tuple[str, ...] = (
    "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight",
    "eyeBlinkLeft", "eyeBlinkRight", "eyeLookDownLeft", "eyeLookDownRight", "eyeLookInLeft", "eyeLookInRight",
    "eyeLookOutLeft", "eyeLookOutRight", "eyeLookUpLeft", "eyeLookUpRight", "eyeSquintLeft", "eyeSquintRight",
    "eyeWideLeft", "eyeWideRight",
    "jawForward", "jawLeft", "jawOpen", "jawRight",
    "mouthClose", "mouthDimpleLeft", "mouthDimpleRight", "mouthFrownLeft", "mouthFrownRight", "mouthFunnel",
    "mouthLeft", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthPressLeft", "mouthPressRight",
    "mouthPucker", "mouthRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthSmileLeft", "mouthSmileRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthUpperUpLeft", "mouthUpperUpRight", "noseSneerLeft", "noseSneerRight", "tongueOut",
)


def _both(stem: str, w: float = 1.0) -> dict[str, float]:
    return {f"{stem}Left": w, f"{stem}Right": w}


#: FACS action unit -> ARKit blendshape weights at the unit's full intensity (FACS "E")
ACTION_UNITS: dict[int, dict[str, float]] = {
    1: {"browInnerUp": 1.0},                                   # inner brow raiser
    2: _both("browOuterUp"),                                   # outer brow raiser
    4: {**_both("browDown"), "browInnerUp": -0.25},            # brow lowerer (draws the brows together)
    5: _both("eyeWide"),                                       # upper lid raiser
    6: {**_both("cheekSquint"), **_both("eyeSquint", 0.35)},   # cheek raiser
    7: _both("eyeSquint"),                                     # lid tightener
    9: {**_both("noseSneer"), **_both("mouthUpperUp", 0.25)},  # nose wrinkler
    10: _both("mouthUpperUp"),                                 # upper lip raiser
    12: _both("mouthSmile"),                                   # lip corner puller
    14: _both("mouthDimple"),                                  # dimpler
    15: _both("mouthFrown"),                                   # lip corner depressor
    16: {**_both("mouthLowerDown"), "jawOpen": 0.1},           # lower lip depressor
    17: {"mouthShrugLower": 1.0, "mouthShrugUpper": 0.4},      # chin raiser
    18: {"mouthPucker": 1.0},                                  # lip pucker
    20: _both("mouthStretch"),                                 # lip stretcher
    22: {"mouthFunnel": 1.0},                                  # lip funneler
    23: {**_both("mouthPress", 0.8), "mouthRollLower": 0.2},   # lip tightener
    24: _both("mouthPress"),                                   # lip pressor
    25: {**_both("mouthLowerDown", 0.3), "jawOpen": 0.08},     # lips part
    26: {"jawOpen": 0.55},                                     # jaw drop
    27: {"jawOpen": 1.0, **_both("mouthStretch", 0.3)},        # mouth stretch
    28: {"mouthRollLower": 1.0, "mouthRollUpper": 1.0},        # lip suck
    43: _both("eyeBlink"),                                     # eyes closed
    45: _both("eyeBlink"),                                     # blink
    64: _both("eyeLookDown"),                                  # eyes turn down
}

