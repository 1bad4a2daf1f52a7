"""A building as a closed solid: floor, walls split into storeys, and its roof."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vcm_building_creator.shapes import BUILDERS, FALLBACK, Roof, ShapeError, _earcut
from vcm_building_creator.texturing import metre_uvs
from vcm_core.scene import Primitive

#: Material IDs: the ground slab, the roof, and storey ``i`` (0 = ground floor) at FLOOR + i.
SLAB, ROOF, FLOOR = 3, 2, 10
MAX_FLOORS = 40
ROOF_TILE_M = 3.0  # a roof image covers this many metres of slope


@dataclass
class Built:
    primitives: list[Primitive]
    shape: str  # the shape built (may differ from the one asked, after a fallback)
    reason: str | None  # why the asked shape fell back
    ridge_z: float


def roof_for(shape: str, outline: np.ndarray, eave: float, height: float) -> tuple[Roof, str, str | None]:
    """Build ``shape``, falling back to simpler shapes when it cannot be built here."""
    reason = None
    current = shape
    while True:
        try:
            if height <= 1e-6 and current != "flat":
                raise ShapeError("no roof height")
            return BUILDERS[current](outline, eave, height), current, reason
        except ShapeError as exc:
            reason = reason or f"{current}: {exc}"
            current = FALLBACK.get(current, "flat")
            if current == "flat":
                return BUILDERS["flat"](outline, eave, 0.0), "flat", reason


def _flat_primitive(tris: list[np.ndarray], material: int) -> Primitive:
    arr = np.asarray(tris, dtype=np.float64).reshape(-1, 3, 3)
    normal = np.cross(arr[:, 1] - arr[:, 0], arr[:, 2] - arr[:, 0])
    length = np.linalg.norm(normal, axis=1)
    keep = length > 1e-12
    arr, normal = arr[keep], normal[keep] / length[keep][:, None]
    return Primitive(arr.reshape(-1, 3), np.arange(len(arr) * 3).reshape(-1, 3), material,
                     normals=np.repeat(normal, 3, axis=0).astype(np.float32))


def _wall(a: np.ndarray, b: np.ndarray, z0: float, z1: float) -> list[np.ndarray]:
    A0, B0, B1, A1 = (np.array([*a, z0]), np.array([*b, z0]), np.array([*b, z1]), np.array([*a, z1]))
    return [np.array([A0, B0, B1]), np.array([A0, B1, A1])]


def build(outline: np.ndarray, base: float, eave: float, shape: str, roof_height: float,
          floor_heights: list[float] | None = None) -> Built:
    """The solid for one outline (counter-clockwise, no holes).

    ``floor_heights`` are the heights above ``base`` where storeys end (the last
    one at the eaves); each storey's walls get their own material ID.
    """
    outline = np.asarray(outline, dtype=np.float64)
    roof, built_shape, reason = roof_for(shape, outline, eave, roof_height)
    levels = sorted({float(h) for h in (floor_heights or []) if 0 < h < eave - base - 1e-6})
    cuts = [base] + [base + h for h in levels][: MAX_FLOORS - 1] + [eave]
    walls: dict[int, list[np.ndarray]] = {}
    n = len(outline)
    for i in range(n):
        a, b = outline[i], outline[(i + 1) % n]
        for k, (z0, z1) in enumerate(zip(cuts[:-1], cuts[1:])):
            walls.setdefault(FLOOR + k, []).extend(_wall(a, b, z0, z1))
        top = roof.tops[i]
        if len(top) > 2 or abs(top[0][2] - eave) > 1e-9 or abs(top[-1][2] - eave) > 1e-9:
            # A gable or a sloped wall top above the eaves: a fan over the eave line.
            A, B = np.array([*a, eave]), np.array([*b, eave])
            # The wall above the eave line, as a fan: it is convex for gables and sheds.
            upper = [A, B, *reversed(top)]
            for j in range(1, len(upper) - 1):
                tri = np.array([upper[0], upper[j], upper[j + 1]])
                walls.setdefault(FLOOR + len(cuts) - 2, []).append(tri)
    floor_xy = outline
    slab = [np.column_stack([floor_xy[t[::-1]], np.full(3, base)]) for t in _earcut(floor_xy)]
    prims = [_flat_primitive(slab, SLAB)]
    for m, tris in sorted(walls.items()):
        prim = _flat_primitive(tris, m)
        k = m - FLOOR
        z0, z1 = cuts[k], cuts[k + 1]
        # A facade image tiles once per storey: v runs 0..1 up each storey (on into a
        # gable above the eaves), u the same metres along the wall.
        prim.uvs = metre_uvs(prim, z1 - z0, base_z=z0)
        prims.append(prim)
    roof_prim = _flat_primitive(roof.triangles, ROOF)
    roof_prim.uvs = metre_uvs(roof_prim, ROOF_TILE_M)
    prims.append(roof_prim)
    prims[0].uvs = metre_uvs(prims[0], ROOF_TILE_M)
    return Built([p for p in prims if p.triangle_count], built_shape, reason, roof.ridge_z)
