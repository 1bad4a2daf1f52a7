"""Texture coordinates in metres, and images by material ID.

Walls tile a facade image once per storey (v counts storeys, u the same metres
along the wall); roofs tile along their slope (u across it, v up it).
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from vcm_building_creator.kernel import NEGLIGIBLE
from vcm_core.errors import InputError
from vcm_core.scene import Primitive, Scene


def metre_uvs(prim: Primitive, storey_m: float, base_z: float = 0.0) -> np.ndarray:
    """Per-vertex UVs for a flat-shaded primitive (vertices repeated per triangle)."""
    v = prim.vertices.astype(np.float64)
    n = prim.normals.astype(np.float64) if prim.normals is not None else np.tile([0.0, 0.0, 1.0], (len(v), 1))
    uv = np.empty((len(v), 2), dtype=np.float32)
    up = np.abs(n[:, 2]) > 0.2
    # Walls: u along the wall, v in storeys.
    across = np.column_stack([-n[:, 1], n[:, 0]])
    length = np.linalg.norm(across, axis=1)
    length[length == 0] = 1.0
    across /= length[:, None]
    wall_u = (v[:, 0] * across[:, 0] + v[:, 1] * across[:, 1]) / storey_m
    wall_v = (v[:, 2] - base_z) / storey_m
    # Roofs: u across the slope (horizontal in the plane), v up the slope, both in metres.
    horiz = np.column_stack([n[:, 1], -n[:, 0], np.zeros(len(n))])
    hl = np.linalg.norm(horiz, axis=1)
    flat = hl < NEGLIGIBLE  # a level face: no way up its slope
    horiz[flat] = (1.0, 0.0, 0.0)
    horiz /= np.linalg.norm(horiz, axis=1)[:, None]
    # upslope = n x horiz, written out (speed: loops and arithmetic over numpy calls)
    upslope = np.column_stack([n[:, 1] * horiz[:, 2] - n[:, 2] * horiz[:, 1],
                               n[:, 2] * horiz[:, 0] - n[:, 0] * horiz[:, 2],
                               n[:, 0] * horiz[:, 1] - n[:, 1] * horiz[:, 0]])
    roof_u = (v * horiz).sum(axis=1) / storey_m
    roof_v = (v * upslope).sum(axis=1) / storey_m
    uv[:, 0] = np.where(up, roof_u, wall_u)
    uv[:, 1] = np.where(up, roof_v, wall_v)
    return uv


def wall_uvs(prim: Primitive, storey_m: float, base_z: float = 0.0) -> np.ndarray:
    """:func:`metre_uvs` for a primitive of vertical walls only (the common case, in fewer steps)."""
    v = prim.vertices
    n = prim.normals
    if n is None or np.abs(n[:, 2]).max(initial=0.0) > 0.2:
        return metre_uvs(prim, storey_m, base_z)
    nx, ny = n[:, 0].astype(np.float64), n[:, 1].astype(np.float64)
    length = np.hypot(nx, ny)
    length[length == 0] = 1.0
    uv = np.empty((len(v), 2), dtype=np.float32)
    uv[:, 0] = (v[:, 1] * nx - v[:, 0] * ny) / (length * storey_m)
    uv[:, 1] = (v[:, 2] - base_z) / storey_m
    return uv


def load_png(path: Path) -> bytes:
    """The image at ``path`` as PNG bytes (converted when it is another format)."""
    from PIL import Image, UnidentifiedImageError

    if not path.exists():
        raise InputError(f"{path}: texture image not found")
    data = path.read_bytes()
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return data
    try:
        image = Image.open(io.BytesIO(data))
        out = io.BytesIO()
        image.convert("RGBA" if image.mode in ("RGBA", "LA", "P") else "RGB").save(out, format="PNG")
        return out.getvalue()
    except (UnidentifiedImageError, OSError) as exc:
        raise InputError(f"{path}: not an image: {exc}") from None


def apply_textures(scene: Scene, textures: dict, storey_m: float) -> int:
    """Give the materials their images and every primitive using them UVs; return how many got images."""
    wanted = {}
    for key, path in textures.items():
        try:
            mid = int(key)
        except (TypeError, ValueError):
            raise InputError(f"textures: {key!r} is not a material ID") from None
        wanted[mid] = path
    for mid, path in wanted.items():
        material = scene.materials.get(mid)
        if material is None:
            raise InputError(f"textures: no material {mid} in the scene (have {sorted(scene.materials)})")
        material.texture_png = load_png(Path(path))
        material.color = (1.0, 1.0, 1.0, material.color[3])  # the image carries the colour
    for node in scene.nodes:
        for prim in node.primitives:
            if prim.material in wanted and prim.uvs is None:
                prim.uvs = metre_uvs(prim, storey_m)
    return len(wanted)
