"""Heads that vary per user: proportions and colours from a seed, or given explicitly.

Proportions are a warp of the default head through its landmarks (the same warp the
rig transfer uses), so every variant keeps its rig, weights and blendshapes: the
head's width, height and depth, the jaw's width, the nose's length, the spacing of
the eyes and the height of the brows. A seed draws them within the spread of adult
faces (anthropometric tables give about ±7% for the widths, ±6% for eye spacing,
about ±3 mm for the brows over the eyes). Skin tones span light to deep along a
Fitzpatrick-like scale of sRGB colours.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

import numpy as np

from vcm_face.head import HeadModel
from vcm_face.landmarks import find_landmarks, outer_indices
from vcm_face.transfer import fit_warp, warp_head

SKIN_TONES = ((0.96, 0.80, 0.69), (0.91, 0.72, 0.60), (0.82, 0.61, 0.48), (0.68, 0.48, 0.35),
              (0.50, 0.34, 0.24), (0.34, 0.23, 0.16))
HAIR_COLOURS = ((0.08, 0.06, 0.05), (0.22, 0.14, 0.08), (0.45, 0.30, 0.16), (0.70, 0.55, 0.32),
                (0.55, 0.22, 0.10), (0.62, 0.60, 0.58))
BROW_RAISE_M = 0.02  # how far brow_height 2.0 would move the brows up (1.15: 3 mm)
IRIS_COLOURS = ((0.30, 0.18, 0.09), (0.18, 0.11, 0.06), (0.32, 0.45, 0.62), (0.35, 0.45, 0.28),
                (0.45, 0.38, 0.22))


@dataclass(frozen=True)
class Look:
    """Relative proportions (1 = the default head) and colours (sRGB 0-1) of a head."""

    width: float = 1.0
    height: float = 1.0
    depth: float = 1.0
    jaw_width: float = 1.0
    nose: float = 1.0
    eye_spacing: float = 1.0
    brow_height: float = 1.0  # 1.2 raises the brows 4 mm (BROW_RAISE_M per unit)
    skin_rgb: tuple[float, float, float] = (0.82, 0.61, 0.48)
    hair_rgb: tuple[float, float, float] = (0.22, 0.14, 0.08)
    iris_rgb: tuple[float, float, float] = (0.30, 0.18, 0.09)

    @classmethod
    def from_seed(cls, seed: int) -> Look:
        rng = random.Random(f"vcm-face-look:{seed}")

        def jitter(rgb, amount=0.04):
            return tuple(float(np.clip(c + rng.uniform(-amount, amount), 0, 1)) for c in rgb)

        return cls(width=rng.uniform(0.92, 1.08), height=rng.uniform(0.94, 1.06), depth=rng.uniform(0.94, 1.06),
                   jaw_width=rng.uniform(0.9, 1.12), nose=rng.uniform(0.85, 1.2),
                   eye_spacing=rng.uniform(0.94, 1.06), brow_height=rng.uniform(0.85, 1.15),
                   skin_rgb=jitter(rng.choice(SKIN_TONES)), hair_rgb=jitter(rng.choice(HAIR_COLOURS)),
                   iris_rgb=jitter(rng.choice(IRIS_COLOURS), 0.03))


def look_for(seed: int | None = None, skin_tone: int | None = None, **proportions: float | None) -> Look | None:
    """The look a user's options ask for: the seed's (or the default's), with the skin tone
    (0 light to 5 deep) and the proportions given (``width``, ``height``, ``jaw_width``,
    ``eye_spacing``, ``brow_height``, ...) over it; None when nothing is asked (the default head as it is)."""
    from dataclasses import replace

    given = {k: v for k, v in proportions.items() if v is not None}
    if seed is None and skin_tone is None and not given:
        return None
    look = replace(Look.from_seed(seed) if seed is not None else Look(), **given)
    return look if skin_tone is None else replace(look, skin_rgb=SKIN_TONES[int(skin_tone)])


def vary(head: HeadModel, look: Look, name: str | None = None) -> HeadModel:
    """``head`` with ``look``'s proportions and colours; the rig and blendshapes follow."""
    proportions = (look.width, look.height, look.depth, look.jaw_width, look.nose, look.eye_spacing,
                   look.brow_height)
    for value in proportions:
        if not 0.5 <= value <= 2.0:
            raise ValueError(f"proportions must lie in 0.5-2.0, got {value}")
    out = head
    if any(x != 1.0 for x in proportions):
        skin = head.vertices[outer_indices(head)]
        src = find_landmarks(skin)
        centre = (skin.min(axis=0) + skin.max(axis=0)) / 2.0
        centre[2] = skin.min(axis=0)[2]
        scale = np.array([look.width, look.depth, look.height])
        dst = {k: centre + (p - centre) * scale for k, p in src.items()}
        nose, chin = dst["nose_tip"], dst["chin"]
        dst["nose_tip"] = nose + np.array([0.0, -(look.nose - 1.0) * 0.02, 0.0])
        # The jaw's width: the chin stays, points at jaw level on both sides move out.
        keys = list(src)
        pts_src = [src[k] for k in keys]
        pts_dst = [dst[k] for k in keys]
        for side in (1.0, -1.0):
            corner = skin[np.argmax(side * skin[:, 0] - 3.0 * np.abs(skin[:, 2] - (chin[2] + 0.35 * (
                src["nose_tip"][2] - src["chin"][2]))))]
            pts_src.append(corner)
            moved = centre + (corner - centre) * scale
            pts_dst.append(moved + np.array([(look.jaw_width - 1.0) * 0.05 * side, 0.0, 0.0]))
        # The eyes move apart about their midpoint, and the brows (with the skin under
        # them) up or down, inside the head's scaling.
        for joint, side in (("eye.L", 1.0), ("eye.R", -1.0)):
            eye = head.rig.rest[head.rig.index(joint)]
            pts_src.append(eye)
            pts_dst.append(centre + (eye - centre) * scale + np.array([(look.eye_spacing - 1.0) * abs(eye[0]) * side,
                                                                       0.0, 0.0]))
            brow = _brow_centre(head, side)
            if brow is not None:
                pts_src.append(brow)
                pts_dst.append(centre + (brow - centre) * scale + np.array([0.0, 0.0, (look.brow_height - 1.0)
                                                                            * BROW_RAISE_M]))
        out = warp_head(head, fit_warp(np.array(pts_src), np.array(pts_dst)), name)
    return out.copy(skin_rgb=look.skin_rgb, hair_rgb=look.hair_rgb, iris_rgb=look.iris_rgb, name=name or head.name)


def _brow_centre(head: HeadModel, side: float) -> np.ndarray | None:
    """The middle of one brow (``side`` +1 left, -1 right), or None for a head without brows."""
    faces = head.parts.get("brow")
    if faces is None or not len(faces):
        return None
    v = head.vertices[np.unique(faces)]
    mine = v[np.sign(v[:, 0]) == side]
    return mine.mean(axis=0) if len(mine) else None
