"""The ground things stand on: a terrain step gives the scene one, and steps that place
things (buildings, trees, rooms) set them on it.

Without a terrain the ground is the plane at height 0 and nothing moves. A terrain
generator sets ``scene.ground`` to a :class:`Ground`; each building is then raised or
lowered, whole, so that its base meets the lowest ground under its footprint (as the
Simple 3D Buildings convention measures a building's height from there): nothing
floats, and its heights keep their meaning, above the ground.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np

if TYPE_CHECKING:
    from vcm_core.scene import Node


class Ground(Protocol):
    """The ground's height at places of the scene's frame (metres, ENU)."""

    def heights(self, east: np.ndarray, north: np.ndarray) -> np.ndarray:
        """The ground's height at each point (the nearest edge's beyond its extent)."""
        ...

    def lowest_under(self, polygons: list[list[np.ndarray]]) -> float:
        """The lowest ground anywhere under the polygons (exterior ring first, holes after)."""
        ...


class FlatGround:
    """The plane at height 0, as a ground a step draws itself (an aerial image laid on it):
    the picture then shows that step's ground instead of drawing its own plane."""

    def heights(self, east: np.ndarray, north: np.ndarray) -> np.ndarray:
        return np.zeros(np.broadcast(np.asarray(east), np.asarray(north)).shape)

    def lowest_under(self, polygons: list[list[np.ndarray]]) -> float:
        return 0.0


def settle(ground: Ground, nodes: list[Node]) -> int:
    """Stand each node with a footprint on the ground: its translation's height becomes the
    lowest ground under the footprint (its own geometry starts at height 0). Returns how
    many were moved. Calling it again gives the same places."""
    moved = 0
    for node in nodes:
        if not node.footprint:
            continue
        base = float(ground.lowest_under(node.footprint))
        east, north, _ = node.translation
        node.translation = (east, north, base)
        node.metadata["ground_m"] = base
        moved += 1
    return moved
