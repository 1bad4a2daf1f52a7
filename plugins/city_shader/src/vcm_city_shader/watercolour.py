"""Watercolour baked into textures, in the manner of Curtis et al. 1997 and Bousseau
et al. 2006: each material's colour is taken to the nearest pigment of a limited
palette, and each flat facet (a wall, a roof plane) is one wash of it, an image
covering the facet once: pigment density varying at low frequency, the paper's grain,
and pigment pooled at the wash's edges, which wobble. A face's light sets how much
pigment it holds (vertex colours), in three steps.
"""

from __future__ import annotations

import io

import numpy as np

from vcm_city_shader.faces import Flat, lambert
from vcm_city_shader.kernel import WATERCOLOUR_BASE
from vcm_core.colour import hex_to_linear, srgb_bytes
from vcm_core.scene import Material, Scene

SIZE_PX = 256
#: A watercolourist's limited palette (sRGB).
PALETTE = ("#c9a66b", "#a0522d", "#7a8f4a", "#4f6d8f", "#5c5f66", "#b5706d", "#d9c27a", "#8d8a80")
#: How far a wash's edge darkens (share of the image) and how much, and how much it wobbles.
EDGE_WIDTH, EDGE_DARKENING, EDGE_WOBBLE = 0.06, 0.35, 0.05
#: Pigment held by faces in full light, half light and turned away.
DENSITY_STEPS = (0.72, 0.88, 1.0)


def _noise(rng: np.random.Generator, size: int, cells: int) -> np.ndarray:
    """Smooth noise in [0, 1]: a random ``cells`` grid, bicubically enlarged."""
    from PIL import Image

    grid = (rng.random((cells, cells)) * 255).astype(np.uint8)
    return np.asarray(Image.fromarray(grid).resize((size, size), Image.BICUBIC), dtype=np.float64) / 255.0


def wash_image(pigment: np.ndarray, paper: np.ndarray, seed: int) -> bytes:
    """One wash of ``pigment`` (linear RGB) on ``paper``, as PNG (sRGB)."""
    from PIL import Image

    rng = np.random.default_rng(seed)
    density = 0.65 + 0.35 * _noise(rng, SIZE_PX, 6)  # pigment settling unevenly
    grain = 0.92 + 0.08 * _noise(rng, SIZE_PX, 96)  # the paper's tooth
    v, u = np.mgrid[0:SIZE_PX, 0:SIZE_PX] / (SIZE_PX - 1)
    wobble = EDGE_WOBBLE * (_noise(rng, SIZE_PX, 10) - 0.5)
    border = np.minimum.reduce([u, 1 - u, v, 1 - v]) + wobble
    edge = 1.0 + EDGE_DARKENING * np.clip(1.0 - border / EDGE_WIDTH, 0.0, 1.0)
    amount = np.clip(density * edge, 0.0, 1.6)[..., None]
    # Subtractive mixing: the paper's light filtered by the pigment layer.
    linear = paper * np.power(pigment[None, None, :], amount) * grain[..., None]
    out = io.BytesIO()
    Image.fromarray(srgb_bytes(linear)).save(out, format="PNG", optimize=True)
    return out.getvalue()


def pigment_for(colour: tuple[float, ...], palette: list[np.ndarray]) -> int:
    """The palette's pigment nearest ``colour`` (linear RGB), by distance in sRGB-like values."""
    c = np.power(np.clip(np.asarray(colour[:3], dtype=np.float64), 0, 1), 1 / 2.2)
    return int(np.argmin([np.linalg.norm(c - np.power(p, 1 / 2.2)) for p in palette]))


def palette_colours(hexes: list[str] | tuple[str, ...]) -> list[np.ndarray]:
    return [np.array(hex_to_linear(h)) for h in hexes]


def wash_colours(faces: Flat, towards_light: np.ndarray) -> np.ndarray:
    """Per corner, the pigment its face holds for its light (RGBA)."""
    step = np.digitize(lambert(faces.normals, towards_light), (0.33, 0.66))  # 0 turned away .. 2 in full light
    density = np.array(DENSITY_STEPS[::-1], dtype=np.float32)[step]
    colours = np.ones((3 * faces.count, 4), dtype=np.float32)
    colours[:, :3] = np.repeat(density, 3)[:, None]
    return colours


def wash_material(scene: Scene, pigment: int, colour: np.ndarray, paper: np.ndarray, seed: int) -> None:
    mid = WATERCOLOUR_BASE + pigment
    if mid not in scene.materials:
        scene.materials[mid] = Material(mid, f"watercolour {pigment}", color=(1.0, 1.0, 1.0, 1.0),
                                        texture_png=wash_image(colour, paper, seed + pigment), unlit=True)
