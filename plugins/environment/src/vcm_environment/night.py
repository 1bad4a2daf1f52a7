"""Self-illumination at night: lit windows on facades, and OSM's street lamps.

**Windows.** Every facade material (a material whose faces on buildings are
vertical) gets an emissive image of :data:`WINDOW_CELLS` x :data:`WINDOW_CELLS`
window bays, a seeded share of them lit in warm whites. Facades read it through
texture coordinates that count storeys up and storey-heights along the wall, as
vcm-building-creator's facade textures do; each building's coordinates move by a
seeded whole number of bays, so neighbours light different windows and a
facade image tiled once per storey looks the same as before.

**Street lamps.** OpenStreetMap's ``highway=street_lamp`` nodes become a post with an
emissive lamp and a pool of light on the ground, one instanced node.
"""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np

from vcm_core.colour import srgb_bytes
from vcm_core.context import StepContext
from vcm_core.geometry.normals import face_normals
from vcm_core.scene import Instances, Material, Node, Primitive, Scene

WINDOW_CELLS = 32
CELL_PX = 16
#: A window's share of its bay, across and up.
WINDOW_WIDTH, WINDOW_HEIGHT = 0.5, 0.55
#: Warm whites of lit rooms (linear RGB).
ROOM_LIGHTS = ((1.0, 0.78, 0.45), (1.0, 0.86, 0.62), (0.95, 0.92, 0.80), (1.0, 0.70, 0.38))
#: A face is a wall where its normal's upward share is below this.
WALL_SLOPE = 0.2
LAMP_HEIGHT_M = 6.0
LAMP_POOL_RADIUS_M = 5.0
LAMP_COLOUR = (1.0, 0.72, 0.38)
#: The pool of light on the pavement: this share of the lamp's own glow.
LAMP_POOL_GLOW = 0.1


def window_image(share: float, seed: int) -> bytes:
    """The emissive image: lit and dark window bays (PNG, sRGB)."""
    from PIL import Image

    rng = np.random.default_rng(seed)
    size = WINDOW_CELLS * CELL_PX
    image = np.zeros((size, size, 3), dtype=np.float64)
    lit = rng.random((WINDOW_CELLS, WINDOW_CELLS)) < share
    tone = rng.integers(0, len(ROOM_LIGHTS), (WINDOW_CELLS, WINDOW_CELLS))
    brightness = rng.uniform(0.55, 1.0, (WINDOW_CELLS, WINDOW_CELLS))
    x0 = int(round(CELL_PX * (1 - WINDOW_WIDTH) / 2))
    x1 = CELL_PX - x0
    y0 = int(round(CELL_PX * (1 - WINDOW_HEIGHT) / 2))
    y1 = y0 + int(round(CELL_PX * WINDOW_HEIGHT))
    for row, col in zip(*np.nonzero(lit)):
        top = size - (row + 1) * CELL_PX  # image rows run down, storeys up
        colour = np.array(ROOM_LIGHTS[tone[row, col]]) * brightness[row, col]
        image[top + (CELL_PX - y1):top + (CELL_PX - y0), col * CELL_PX + x0:col * CELL_PX + x1] = colour
    out = io.BytesIO()
    Image.fromarray(srgb_bytes(image)).save(out, format="PNG", optimize=True)
    return out.getvalue()


def facade_materials(scene: Scene) -> set[int]:
    """Materials whose faces on buildings are (nearly all) vertical walls."""
    walls: dict[int, int] = {}
    total: dict[int, int] = {}
    for node in scene.nodes:
        if node.kind != "building":
            continue
        for prim in node.primitives:
            if not prim.triangle_count:
                continue
            upright = np.abs(face_normals(prim.vertices, prim.faces)[:, 2]) < WALL_SLOPE
            walls[prim.material] = walls.get(prim.material, 0) + int(upright.sum())
            total[prim.material] = total.get(prim.material, 0) + prim.triangle_count
    return {m for m in total if walls[m] >= 0.9 * total[m]}


def storey_uvs(prim: Primitive, storey_m: float, base_z: float) -> np.ndarray:
    """Texture coordinates of a flat-shaded wall primitive: u in storey-heights along
    the wall, v in storeys above ``base_z``."""
    v = prim.vertices.astype(np.float64)
    normal_of_vertex = np.zeros_like(v)
    per_face = face_normals(prim.vertices, prim.faces)
    normal_of_vertex[prim.faces.astype(np.int64).ravel()] = np.repeat(per_face, 3, axis=0)
    along = np.column_stack([-normal_of_vertex[:, 1], normal_of_vertex[:, 0]])
    along /= np.maximum(np.linalg.norm(along, axis=1), 1e-12)[:, None]
    u = (v[:, 0] * along[:, 0] + v[:, 1] * along[:, 1]) / storey_m
    return np.column_stack([u, (v[:, 2] - base_z) / storey_m]).astype(np.float32)


def light_windows(scene: Scene, materials: set[int], share: float, seed: int, storey_m: float) -> int:
    """Give ``materials`` lit windows; returns how many building facades got them."""
    image = window_image(share, seed)
    for mid in materials:
        mat = scene.materials.get(mid)
        if mat is None:
            mat = scene.material(mid, f"material {mid}")
        mat.emissive = (1.0, 1.0, 1.0)
        mat.emissive_png = image
        mat.emissive_uv_scale = 1.0 / WINDOW_CELLS
    rng = np.random.default_rng(seed + 1)
    lit = 0
    for node in scene.nodes:
        if node.kind != "building":
            continue
        walls = [p for p in node.primitives if p.material in materials and p.triangle_count]
        if not walls:
            continue
        base_z = float(min(p.vertices[:, 2].min() for p in node.primitives if len(p.vertices)))
        shift = rng.integers(0, WINDOW_CELLS, 2).astype(np.float32)
        for prim in walls:
            if prim.uvs is None:
                prim.uvs = storey_uvs(prim, storey_m, base_z)
            prim.uvs = prim.uvs + shift
        lit += 1
    return lit


def osm_lamps(path: Path, scene: Scene, ctx: StepContext) -> np.ndarray:
    """East, north of the street lamps (``highway=street_lamp``) in an OSM file, within
    the recipe's radius or box when it has one."""
    import osmium

    from vcm_core.errors import InputError

    assert scene.frame is not None
    lon, lat = [], []

    class Lamps(osmium.SimpleHandler):
        def node(self, n) -> None:
            if n.tags.get("highway") == "street_lamp" and n.location.valid():
                lon.append(n.location.lon)
                lat.append(n.location.lat)

    try:
        Lamps().apply_file(str(path))
    except RuntimeError as exc:
        raise InputError(f"{path}: not an OpenStreetMap file osmium can read ({exc})") from None
    if not lon:
        return np.zeros((0, 2))
    east, north = scene.frame.lonlat_to_local(np.array(lon), np.array(lat))
    points = np.column_stack([east, north])
    points = points[np.lexsort((points[:, 1], points[:, 0]))]
    return points[ctx.in_area(points[:, 0], points[:, 1], scene.frame)]


def _lamp_mesh(post_material: int, lamp_material: int, pool_material: int) -> list[Primitive]:
    """A post, its lamp and the pool of light under it, for one lamp at the origin."""
    import trimesh

    post = trimesh.creation.cylinder(radius=0.08, height=LAMP_HEIGHT_M, sections=8)
    post.apply_translation((0.0, 0.0, LAMP_HEIGHT_M / 2))
    lamp = trimesh.creation.icosphere(subdivisions=1, radius=0.35)
    lamp.apply_translation((0.0, 0.0, LAMP_HEIGHT_M))
    sides = 24
    angles = np.linspace(0, 2 * math.pi, sides, endpoint=False)
    ring = np.column_stack([np.cos(angles) * LAMP_POOL_RADIUS_M, np.sin(angles) * LAMP_POOL_RADIUS_M,
                            np.full(sides, 0.06)])
    pool_v = np.vstack([[0.0, 0.0, 0.06], ring])
    pool_f = np.array([(0, 1 + k, 1 + (k + 1) % sides) for k in range(sides)])
    return [Primitive(post.vertices, post.faces, post_material), Primitive(lamp.vertices, lamp.faces, lamp_material),
            Primitive(pool_v, pool_f, pool_material)]


def add_lamps(scene: Scene, points: np.ndarray, first_material: int) -> Node | None:
    """One instanced node of street lamps at ``points`` (east, north), on the ground."""
    if not len(points):
        return None
    post, lamp, pool = first_material, first_material + 1, first_material + 2
    scene.materials[post] = Material(post, "lamp post", color=(0.12, 0.12, 0.13, 1.0), roughness=0.6, metallic=0.5)
    scene.materials[lamp] = Material(lamp, "lamp", color=(1.0, 0.9, 0.7, 1.0), emissive=LAMP_COLOUR)
    # The pool: light on the pavement, drawn as a faint emissive disc.
    scene.materials[pool] = Material(pool, "lamp light", color=(0.1, 0.08, 0.05, 1.0),
                                     emissive=tuple(c * LAMP_POOL_GLOW for c in LAMP_COLOUR))  # type: ignore[arg-type]
    ground = scene.ground.heights(points[:, 0], points[:, 1]) if scene.ground is not None else np.zeros(len(points))
    instances = Instances(translations=np.column_stack([points, ground]), yaw_rad=np.zeros(len(points)),
                          scales=np.ones((len(points), 3)))
    return scene.add(Node("street_lamps", _lamp_mesh(post, lamp, pool), kind="street_lamps",
                          metadata={"count": int(len(points)), "source": "OpenStreetMap highway=street_lamp"},
                          instances=instances))
