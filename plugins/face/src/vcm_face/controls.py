"""The face's controls on a 0-10 scale: six expressions, sixteen visemes and extra movements.

Expressions are EMFACS prototypes (Friesen and Ekman's emotional FACS) built from
action units, so they blend: "happy 6 + surprise 4" is the sum of their units'
blendshapes, clipped. Visemes are the fifteen of Oculus/Meta's lip-sync set plus
``WW``, the rounded, protruded lips of /w/ ("way", "quick"): Oculus folds /w/ into
``U``, but English /w/ is one of its commonest consonants and is visibly tighter
and more forward than the vowel /u/, so it gets its own shape.
"""

from __future__ import annotations

import numpy as np

from vcm_core.components import EMOTIONS
from vcm_face.arkit import ACTION_UNITS, ARKIT_NAMES

#: expression -> {action unit: intensity at control 10}
EXPRESSION_UNITS: dict[str, dict[int, float]] = {
    # Each line starts with the expression's EMFACS units at full strength; the rest are
    # the companions that make it read at a glance (lips parting in a broad smile, the
    # chin raised in sorrow, a lowered brow in disgust), each measured on the landmarks.
    # The lips part only a little: a wide-open mouth under a half-formed smile reads as surprise.
    "happy": {6: 1.0, 12: 1.0, 25: 0.4, 26: 0.1},
    # AU4 only light, so the inner brows rise and draw together while the tails fall:
    # the oblique brow of grief, over heavy lids, a lowered gaze and a pushed-up chin.
    "sad": {1: 1.0, 4: 0.4, 15: 1.0, 17: 1.0, 43: 0.35, 64: 0.6},
    "surprise": {1: 1.0, 2: 1.0, 5: 1.0, 26: 1.0, 27: 0.35, 25: 0.5},
    # Fear against surprise: brows drawn together as they rise (AU4), lips stretched wide
    # (AU20) over a lowered lower lip (AU16), the jaw only a little open.
    "fear": {1: 1.0, 2: 0.7, 4: 0.8, 5: 1.0, 20: 1.0, 25: 0.6, 26: 0.3, 15: 0.6, 16: 0.5},
    # EMFACS's open-mouthed anger (4+5+7+10+25+26): a glare over bared teeth, the variant
    # that reads at a glance. No ARKit shape lowers the brows' inner ends alone: the tails
    # are lifted a little against AU4 (AU2 at 0.3), so the lowered brows make a V.
    "anger": {4: 1.0, 5: 1.0, 7: 0.3, 10: 1.0, 25: 1.0, 26: 0.5, 2: 0.3, 9: 0.5, 20: 0.5, 16: 0.5},
    # Disgust wrinkles the nose and raises the upper lip over a pushed-up chin, with
    # narrowed, lowered eyes; AU1 keeps AU9's pull on the brows from reading as anger.
    "disgust": {9: 1.0, 10: 1.0, 15: 1.0, 17: 1.0, 7: 0.6, 64: 0.3, 43: 0.2, 1: 0.7},
}

#: Expression levels map to action-unit intensity as (level / 10) ** EXPRESSION_GAMMA.
#: The exponent is measured (``benchmarks/face_expressions.py --curve``): a photo-trained
#: classifier's confidence in these prototypes reaches two thirds of its full-intensity
#: value, on average over the six, at about 0.8 of their intensity (surprise far sooner,
#: happiness and disgust later). Level 6 is put there (0.6 ** 0.43 = 0.80; 0.4 kept), and
#: level 3 at about 0.6, where the landmarks move clearly less than at 10.
EXPRESSION_GAMMA = 0.4

VISEMES = ("sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR", "aa", "E", "I", "O", "U", "WW")


def _lr(stem: str, w: float) -> dict[str, float]:
    return {f"{stem}Left": w, f"{stem}Right": w}


#: viseme -> ARKit weights (lip, jaw and tongue shape at full articulation)
VISEME_SHAPES: dict[str, dict[str, float]] = {
    "sil": {},
    "PP": {"mouthClose": 0.3, **_lr("mouthPress", 0.5), "mouthRollLower": 0.15, "jawOpen": 0.06},
    "FF": {"mouthRollLower": 0.6, **_lr("mouthUpperUp", 0.25), "jawOpen": 0.1},
    "TH": {"jawOpen": 0.18, "tongueOut": 0.45, **_lr("mouthLowerDown", 0.2)},
    "DD": {"jawOpen": 0.2, **_lr("mouthLowerDown", 0.2), **_lr("mouthStretch", 0.1)},
    "kk": {"jawOpen": 0.28, **_lr("mouthStretch", 0.15)},
    "CH": {"mouthFunnel": 0.5, "mouthPucker": 0.25, "jawOpen": 0.15, **_lr("mouthUpperUp", 0.2)},
    "SS": {"jawOpen": 0.07, **_lr("mouthStretch", 0.4), **_lr("mouthSmile", 0.2)},
    "nn": {"jawOpen": 0.16, **_lr("mouthLowerDown", 0.1), **_lr("mouthStretch", 0.1)},
    "RR": {"mouthFunnel": 0.35, "mouthPucker": 0.3, "jawOpen": 0.15},
    "aa": {"jawOpen": 0.65, **_lr("mouthLowerDown", 0.25), **_lr("mouthStretch", 0.1)},
    "E": {"jawOpen": 0.38, **_lr("mouthStretch", 0.35), **_lr("mouthSmile", 0.15), **_lr("mouthUpperUp", 0.1)},
    "I": {"jawOpen": 0.2, **_lr("mouthSmile", 0.4), **_lr("mouthStretch", 0.3)},
    "O": {"jawOpen": 0.42, "mouthFunnel": 0.65, "mouthPucker": 0.2},
    "U": {"jawOpen": 0.15, "mouthPucker": 0.75, "mouthFunnel": 0.35},
    "WW": {"jawOpen": 0.04, "mouthPucker": 1.0, "mouthFunnel": 0.15, "mouthRollUpper": 0.1},
}

VISEME_TARGETS = tuple(f"viseme_{v}" for v in VISEMES)
#: every morph target a head carries, in file order
TARGET_NAMES = ARKIT_NAMES + VISEME_TARGETS

#: extra movements that are blendshapes (head motion, breathing and gaze are joints)
EXTRA_SHAPES: dict[str, dict[str, float]] = {
    "blink": {"eyeBlinkLeft": 1.0, "eyeBlinkRight": 1.0},
    "brow_raise": {"browInnerUp": 0.8, "browOuterUpLeft": 1.0, "browOuterUpRight": 1.0},
}


def _expression_matrix() -> np.ndarray:
    """(6 expressions, 52 ARKit) weights of each expression at level 10, before clipping."""
    m = np.zeros((len(EMOTIONS), len(ARKIT_NAMES)))
    column = {n: i for i, n in enumerate(ARKIT_NAMES)}
    for e, units in EXPRESSION_UNITS.items():
        for au, level in units.items():
            for shape, w in ACTION_UNITS[au].items():
                m[EMOTIONS.index(e), column[shape]] += w * level
    return m


EXPRESSION_MATRIX = _expression_matrix()


def expression_arkit(levels: np.ndarray) -> np.ndarray:
    """ARKit weights, not yet clipped to 0-1, for expression levels (0-10, in :data:`EMOTIONS`
    order along the last axis): the action units of every expression, summed."""
    return (np.clip(levels, 0.0, 10.0) / 10.0) ** EXPRESSION_GAMMA @ EXPRESSION_MATRIX


def expression_weights(levels: dict[str, float]) -> dict[str, float]:
    """ARKit weights (0-1) for expression controls on the 0-10 scale."""
    for emotion in levels:
        if emotion not in EXPRESSION_UNITS:
            raise KeyError(f"unknown expression {emotion!r}; known: {', '.join(EMOTIONS)}")
    w = np.clip(expression_arkit(np.array([float(levels.get(e, 0.0)) for e in EMOTIONS])), 0.0, 1.0)
    return {ARKIT_NAMES[i]: float(w[i]) for i in np.flatnonzero(w > 0)}


def control_weights(controls: dict[str, float]) -> dict[str, float]:
    """Morph-target weights (0-1, ARKit and ``viseme_*`` names) for any controls (0-10).

    Controls are the expressions, ``viseme_<name>`` (or the bare viseme name), the
    :data:`EXTRA_SHAPES` and, for fine work, any ARKit blendshape name directly.
    """
    levels = {k: v for k, v in controls.items() if k in EXPRESSION_UNITS}
    out = expression_weights(levels)
    for name, value in controls.items():
        if name in EXPRESSION_UNITS:
            continue
        w = min(10.0, max(0.0, float(value))) / 10.0
        if name in EXTRA_SHAPES:
            for shape, s in EXTRA_SHAPES[name].items():
                out[shape] = min(1.0, out.get(shape, 0.0) + w * s)
        elif name in VISEMES or name in VISEME_TARGETS:
            key = name if name.startswith("viseme_") else f"viseme_{name}"
            out[key] = min(1.0, out.get(key, 0.0) + w)
        elif name in ARKIT_NAMES:
            out[name] = min(1.0, out.get(name, 0.0) + w)
        else:
            raise KeyError(f"unknown control {name!r}")
    return out

