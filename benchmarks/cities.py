"""Synthetic cities the benchmarks share."""

from __future__ import annotations

import math

import numpy as np

from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.scene import Material, Node, Primitive, Scene

#: A box's corners (unit cube) and its 12 triangles, counter-clockwise from outside.
_CORNERS = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=np.float64)
_FACES = np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
                   [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]], dtype=np.uint32)


def box_city(count: int, seed: int = 7) -> Scene:
    """``count`` box buildings 14 m apart on a square grid, 6-11 m wide, 6-40 m tall."""
    rng = np.random.default_rng(seed)
    side = int(math.ceil(math.sqrt(count)))
    scene = Scene(name="boxes", frame=GeoFrame(GeoPoint(60.17, 24.94)))
    scene.materials[1] = Material(1, "wall", color=(0.7, 0.66, 0.6, 1.0))
    for i in range(count):
        size = np.array([rng.uniform(6, 11), rng.uniform(6, 11), rng.uniform(6, 40)])
        origin = np.array([(i % side) * 14.0, (i // side) * 14.0, 0.0]) - side * 7.0
        scene.add(Node(f"b{i}", [Primitive(_CORNERS * size + origin, _FACES, 1)], kind="building"))
    return scene
