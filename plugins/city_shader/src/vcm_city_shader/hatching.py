"""Hatching with tonal art maps (Praun et al. 2001): a set of stroke images, lightest
to darkest, each holding every stroke of the lighter ones and more (so tones blend
without strokes popping), drawn once per run from a seed. Each face takes the image of
its light and texture coordinates in metres along its plane, so strokes run along
walls and up roofs at the same density across the whole city.

glTF stores one image per texture, so the mip levels are the viewer's; strokes are
drawn at least two pixels wide so that they survive the first levels.
"""

from __future__ import annotations

import io

import numpy as np

from vcm_city_shader.faces import Flat, lambert, metre_uvs, part
from vcm_city_shader.kernel import HATCH_BASE, HATCH_STRIDE
from vcm_core.scene import Material, Primitive, Scene

SIZE_PX = 256
STROKE_PX = 2
#: Strokes added per tone, and the tone from which a second, crossing direction starts.
STROKES_PER_TONE = 14
CROSSING_FROM = 3


def tonal_art_map(tones: int, seed: int) -> tuple[list[bytes], list[float]]:
    """The stroke images (PNG), lightest first, and each one's share of inked pixels."""
    from PIL import Image, ImageDraw

    rng = np.random.default_rng(seed)
    ink = Image.new("L", (SIZE_PX, SIZE_PX), 255)
    draw = ImageDraw.Draw(ink)
    images, cover = [], []
    for tone in range(tones):
        if tone:  # tone 0 is bare paper
            for _ in range(STROKES_PER_TONE * tone):
                crossing = tone >= CROSSING_FROM and rng.random() < 0.5
                start = rng.uniform(0, SIZE_PX, 2)
                length = rng.uniform(0.3, 0.9) * SIZE_PX
                slant = rng.normal(0.0, 0.03)
                if crossing:  # up the surface
                    end = start + np.array([slant * length, length])
                else:  # along it
                    end = start + np.array([length, slant * length])
                for dx in (-SIZE_PX, 0, SIZE_PX):  # wrapped, so the image tiles seamlessly
                    for dy in (-SIZE_PX, 0, SIZE_PX):
                        draw.line([(start[0] + dx, start[1] + dy), (end[0] + dx, end[1] + dy)], fill=40,
                                  width=STROKE_PX)
        pixels = np.asarray(ink)
        cover.append(float((pixels < 128).mean()))
        out = io.BytesIO()
        ink.convert("RGB").save(out, format="PNG", optimize=True)
        images.append(out.getvalue())
    return images, cover


def tone_of(light: np.ndarray, tones: int) -> np.ndarray:
    """Per face, its stroke image: 0 (paper) in full light to ``tones - 1`` facing away."""
    return np.minimum(((1.0 - light) * tones).astype(np.int64), tones - 1)


def hatch_parts(faces: Flat, towards_light: np.ndarray, tones: int, tile_m: float,
                materials: list[int]) -> list[tuple[int, Primitive]]:
    """The batch's faces split by primitive and tone, each part with metre UVs and the
    hatched copy of its primitive's material (``materials``, one per primitive):
    (primitive, part) pairs."""
    tone = tone_of(lambert(faces.normals, towards_light), tones)
    owner = faces.primitive_of_face
    order = np.lexsort((tone, owner))
    corners = (order[:, None] * 3 + np.arange(3)).ravel()
    ordered = Flat(faces.corners[corners], faces.normals[order], None, faces.starts)
    uvs = metre_uvs(ordered, tile_m).astype(np.float32)
    owner, tone = owner[order], tone[order]
    cuts = np.flatnonzero(np.r_[True, (owner[1:] != owner[:-1]) | (tone[1:] != tone[:-1]), True]).tolist()
    owners, tones = owner.tolist(), tone.tolist()
    return [(owners[a], part(ordered, a, b, HATCH_BASE + materials[owners[a]] * HATCH_STRIDE + tones[a],
                             uvs=uvs)) for a, b in zip(cuts[:-1], cuts[1:])]


def hatch_materials(scene: Scene, material: int, images: list[bytes], paper: tuple[float, float, float],
                    tint: float) -> None:
    """The unlit hatched copies of ``material``, one per tone: the stroke image over
    paper, tinted ``tint`` of the way towards the material's own colour."""
    base = scene.materials.get(material) or Material(material, f"material {material}")
    colour = tuple(p * (1 - tint) + c * tint for p, c in zip(paper, base.color[:3]))
    for k, image in enumerate(images):
        mid = HATCH_BASE + material * HATCH_STRIDE + k
        if mid not in scene.materials:
            scene.materials[mid] = Material(mid, f"{base.name} (hatching {k})", color=(*colour, 1.0),  # type: ignore[arg-type]
                                            texture_png=image, unlit=True, double_sided=base.double_sided)
