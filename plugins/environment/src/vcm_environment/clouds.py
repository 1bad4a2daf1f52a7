"""A sky dome: the sky's gradient and seeded clouds painted inside a hemisphere.

The dome is one unlit, single-sided mesh whose faces look inwards, so any glTF
viewer shows it from a street-level camera inside and culls its near half from an
overview camera outside (the far half stays as the backdrop). Its texture is a
fisheye picture of the sky seen from below: the zenith at the centre, the horizon
on the rim. Clouds lie on a layer :data:`CLOUD_ALTITUDE_M` up, as fractal value
noise of the layer's metres, so that they shrink towards the horizon as real ones do.
"""

from __future__ import annotations

import io
import math

import numpy as np

from vcm_core.colour import srgb_bytes
from vcm_core.scene import SKY_KIND, Material, Node, Primitive, Scene

CLOUD_ALTITUDE_M = 2000.0
#: Below this elevation (degrees) the cloud layer is sampled as at this elevation:
#: nearer the horizon its points run off to infinity.
LOWEST_CLOUD_ELEVATION_DEG = 1.5
#: The dome's rings and sectors.
DOME_RINGS, DOME_SECTORS = 24, 64
#: How soft a cloud's edge is, in noise units above the cover threshold.
CLOUD_EDGE = 0.12
_LATTICE = 256  # noise lattice cells per side (the pattern repeats after this many)


def _smooth(t: np.ndarray) -> np.ndarray:
    return t * t * (3.0 - 2.0 * t)


def value_noise(x: np.ndarray, y: np.ndarray, octaves: int, seed: int) -> np.ndarray:
    """Fractal value noise in [0, 1) at the points (x, y), ``octaves`` octaves, each
    twice as fine and half as strong as the one before."""
    rng = np.random.default_rng(seed)
    total = np.zeros(np.shape(x))
    weight_sum = 0.0
    for octave in range(octaves):
        lattice = rng.random((_LATTICE, _LATTICE))
        scale, weight = 2.0 ** octave, 0.5 ** octave
        fx, fy = x * scale, y * scale
        ix, iy = np.floor(fx).astype(np.int64), np.floor(fy).astype(np.int64)
        tx, ty = _smooth(fx - ix), _smooth(fy - iy)
        x0, y0, x1, y1 = ix % _LATTICE, iy % _LATTICE, (ix + 1) % _LATTICE, (iy + 1) % _LATTICE
        top = lattice[y0, x0] * (1 - tx) + lattice[y0, x1] * tx
        bottom = lattice[y1, x0] * (1 - tx) + lattice[y1, x1] * tx
        total += weight * (top * (1 - ty) + bottom * ty)
        weight_sum += weight
    return total / weight_sum


def sky_texture(zenith: tuple[float, float, float], horizon: tuple[float, float, float],
                cloud_color: tuple[float, float, float], *, cover: float, size_m: float, octaves: int,
                seed: int, pixels: int) -> tuple[bytes, float]:
    """The dome's fisheye picture as PNG bytes (sRGB), and the share of sky clouded."""
    from PIL import Image

    centre = (pixels - 1) / 2.0
    rows, cols = np.mgrid[0:pixels, 0:pixels]
    dx, dy = (cols - centre) / centre, (centre - rows) / centre  # east, north on the unit disc
    radius = np.minimum(np.hypot(dx, dy), 1.0)
    elevation = np.radians(90.0 * (1.0 - radius))
    azimuth = np.arctan2(dx, dy)
    reach = CLOUD_ALTITUDE_M / np.tan(np.maximum(elevation, math.radians(LOWEST_CLOUD_ELEVATION_DEG)))
    noise = value_noise(reach * np.sin(azimuth) / size_m, reach * np.cos(azimuth) / size_m, octaves, seed)
    # Half a soft edge below the quantile: the sky is then ``cover`` clouded at the edges' middle.
    threshold = float(np.quantile(noise, 1.0 - cover)) - CLOUD_EDGE / 2 if cover > 0 else 2.0
    cloud = np.clip((noise - threshold) / CLOUD_EDGE, 0.0, 1.0) if cover > 0 else np.zeros_like(noise)
    cloud *= np.clip(np.degrees(elevation) / 3.0, 0.0, 1.0)  # fade into the horizon's haze
    height = np.sqrt(np.degrees(elevation) / 90.0)[..., None]
    sky = np.asarray(horizon) * (1 - height) + np.asarray(zenith) * height
    linear = sky * (1 - cloud[..., None]) + np.asarray(cloud_color) * cloud[..., None]
    out = io.BytesIO()
    Image.fromarray(srgb_bytes(linear)).save(out, format="PNG", optimize=True)
    return out.getvalue(), float((cloud > 0.5).mean())


def dome(radius_m: float, centre: tuple[float, float, float], material: int) -> Primitive:
    """A hemisphere of ``radius_m`` on the ground at ``centre``, faces looking inwards,
    with the fisheye UVs :func:`sky_texture` paints."""
    vertices, uvs = [], []
    for ring in range(DOME_RINGS + 1):
        elevation = math.pi / 2 * ring / DOME_RINGS  # 0 at the horizon
        for sector in range(DOME_SECTORS + 1):
            azimuth = 2 * math.pi * sector / DOME_SECTORS
            c = math.cos(elevation)
            vertices.append((centre[0] + radius_m * c * math.sin(azimuth), centre[1] + radius_m * c * math.cos(azimuth),
                             centre[2] + radius_m * math.sin(elevation)))
            r = 1.0 - ring / DOME_RINGS
            uvs.append((0.5 + 0.5 * r * math.sin(azimuth), 0.5 - 0.5 * r * math.cos(azimuth)))
    faces = []
    width = DOME_SECTORS + 1
    for ring in range(DOME_RINGS):
        for sector in range(DOME_SECTORS):
            a, b = ring * width + sector, ring * width + sector + 1
            c, d = a + width, b + width
            # Counter-clockwise seen from the centre (azimuth runs clockwise seen from above).
            faces += [(a, b, d), (a, d, c)] if ring < DOME_RINGS - 1 else [(a, b, d)]
    v = np.array(vertices, dtype=np.float64)
    normals = (np.asarray(centre) - v)
    normals /= np.maximum(np.linalg.norm(normals, axis=1), 1e-9)[:, None]
    return Primitive(v, np.array(faces, dtype=np.uint32), material, normals=normals.astype(np.float32),
                     uvs=np.array(uvs, dtype=np.float32))


def add_sky_dome(scene: Scene, material_id: int, radius_m: float, centre: tuple[float, float, float],
                 texture_png: bytes, clouded: float) -> Node:
    scene.materials[material_id] = Material(material_id, "sky", color=(1.0, 1.0, 1.0, 1.0), roughness=1.0,
                                            texture_png=texture_png, unlit=True)
    return scene.add(Node("sky", [dome(radius_m, centre, material_id)], kind=SKY_KIND,
                          metadata={"radius_m": round(radius_m, 1), "cloud_cover": round(clouded, 3)}))
