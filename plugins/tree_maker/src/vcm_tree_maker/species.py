"""The library of species: each a crown drawn procedurally into an alpha-masked texture.

The textures are made by this code (no image files, no third-party art): a trunk, then
a crown of many small leaf clusters scattered inside the species' outline, shaded from
the upper left, with colours of its own. The same species always gives the same bytes.
One species is one entry of :data:`SPECIES`.
"""

from __future__ import annotations

import hashlib
import io
from dataclasses import dataclass
from functools import cache

import numpy as np

#: Texture size: width, height (pixels).
TEXTURE_PX = (256, 512)


@dataclass(frozen=True)
class Species:
    """A tree's look: its crown's outline, proportions and colours."""

    name: str
    crown: str  # round, oval, cone, column, weeping
    aspect: float  # crown width over tree height
    crown_base: float  # where the crown starts, as a share of the height
    leaf: tuple[int, int, int]  # mean leaf colour (sRGB)
    trunk: tuple[int, int, int]
    genera: tuple[str, ...]  # OSM genus values (capitalised Latin) it stands for
    needles: bool = False


SPECIES: dict[str, Species] = {s.name: s for s in (
    Species("birch", "oval", 0.45, 0.30, (112, 150, 62), (225, 222, 212), ("Betula",)),
    Species("oak", "round", 0.80, 0.28, (70, 105, 45), (92, 72, 55), ("Quercus",)),
    Species("linden", "oval", 0.60, 0.25, (88, 132, 52), (95, 80, 64), ("Tilia",)),
    Species("maple", "round", 0.70, 0.25, (96, 140, 50), (100, 84, 66), ("Acer",)),
    Species("pine", "round", 0.45, 0.55, (52, 86, 52), (120, 78, 52), ("Pinus",), True),
    Species("spruce", "cone", 0.40, 0.08, (38, 72, 48), (86, 64, 48), ("Picea", "Abies"), True),
    Species("poplar", "column", 0.25, 0.12, (98, 138, 58), (110, 100, 84), ("Populus",)),
    Species("willow", "weeping", 0.75, 0.25, (128, 160, 70), (105, 92, 70), ("Salix",)),
)}


def inside_crown(species: Species, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Whether points of the texture (x in -1..1 across, y in 0..1 up) lie in the crown."""
    base = species.crown_base
    t = (y - base) / (1 - base)  # 0 at the crown's foot, 1 at its top
    half = species.aspect  # half-width of the crown, in texture units (the texture is 1:2)
    if species.crown == "cone":
        width = half * (1 - t)
    elif species.crown == "column":
        width = half * np.sqrt(np.clip(np.sin(np.pi * t), 0, 1)) * 0.9
    elif species.crown == "weeping":
        width = half * np.sqrt(np.clip(1 - (2 * t - 1.2) ** 2, 0, 1))
    elif species.crown == "oval":
        width = half * np.sqrt(np.clip(1 - (2 * t - 1) ** 2, 0, 1))
    else:  # round
        width = half * np.sqrt(np.clip(1 - (2 * t - 1) ** 2, 0, 1)) * 1.05
    return (t >= 0) & (t <= 1) & (np.abs(x) <= width)


def render(species: Species) -> np.ndarray:
    """The species' billboard texture: (height, width, 4) uint8, alpha 0 or 255."""
    w, h = TEXTURE_PX
    seed = int.from_bytes(hashlib.sha256(species.name.encode()).digest()[:8], "little")
    rng = np.random.default_rng(seed)
    ys, xs = np.mgrid[0:h, 0:w]
    x = (xs + 0.5) / w * 2 - 1
    y = 1 - (ys + 0.5) / h
    image = np.zeros((h, w, 4), dtype=np.float64)
    trunk_half = 0.05 if not species.needles else 0.04
    trunk = (np.abs(x) <= trunk_half * (1.2 - 0.5 * y)) & (y <= species.crown_base + 0.25)
    image[trunk, :3] = species.trunk
    image[trunk, 3] = 255
    # The crown: leaf clusters scattered inside the outline, darker below and to the right.
    count = 900 if species.needles else 700
    cx = rng.uniform(-1, 1, count * 4)
    cy = rng.uniform(species.crown_base, 1, count * 4)
    keep = inside_crown(species, cx, cy)
    cx, cy = cx[keep][:count], cy[keep][:count]
    radius = (0.035 if species.needles else 0.055) * rng.uniform(0.6, 1.3, len(cx))
    leaf = np.asarray(species.leaf, dtype=np.float64)
    order = np.argsort(cy + 0.3 * cx)  # lit clusters (upper left) drawn last, on top
    for i in order:
        r = radius[i]
        x0, x1 = int(max(0, (cx[i] - r + 1) / 2 * w)), int(min(w, (cx[i] + r + 1) / 2 * w + 1))
        y0, y1 = int(max(0, (1 - cy[i] - r / 2) * h)), int(min(h, (1 - cy[i] + r / 2) * h + 1))
        if x0 >= x1 or y0 >= y1:
            continue
        dx, dy = x[y0:y1, x0:x1] - cx[i], (y[y0:y1, x0:x1] - cy[i]) * 2
        disc = dx * dx + dy * dy <= r * r
        light = 0.65 + 0.45 * np.clip((cy[i] - species.crown_base) / (1 - species.crown_base) - 0.3 * cx[i], 0, 1)
        shade = light * (1 + 0.25 * (-dx - dy) / r)
        colour = leaf * shade[..., None] * rng.uniform(0.9, 1.1, 3)
        patch = image[y0:y1, x0:x1]
        patch[disc, :3] = colour[disc]
        patch[disc, 3] = 255
    return np.clip(image, 0, 255).astype(np.uint8)


@cache
def texture_png(name: str) -> bytes:
    """The species' texture as PNG bytes (the same bytes every time)."""
    from PIL import Image

    out = io.BytesIO()
    Image.fromarray(render(SPECIES[name]), "RGBA").save(out, format="PNG", optimize=False)
    return out.getvalue()


def for_genus(genus: str | None, leaf_type: str | None, key: int) -> str:
    """The library's species for an OSM tree's ``genus``/``leaf_type`` tags; others take
    a broadleaved (or needleleaved) species chosen by ``key`` (their id), so a city's
    unnamed trees are mixed and stay the same from run to run."""
    if genus:
        first = genus.strip().split()[0].capitalize()
        for species in SPECIES.values():
            if first in species.genera:
                return species.name
    needles = [s.name for s in SPECIES.values() if s.needles]
    broad = [s.name for s in SPECIES.values() if not s.needles]
    pool = needles if leaf_type == "needleleaved" else broad
    return pool[key % len(pool)]
