"""Selective refinement: how far to refine each node for a camera, by screen-space error.

A node's record knows the deviation (metres) of its mesh after every split count
(``ProgressiveMesh.error_m``). Seen from a camera, a deviation of ``e`` metres at
distance ``d`` covers ``e * f / d`` pixels, with ``f`` the focal length in pixels
(``view_px / (2 tan(fov / 2))``). Each node gets the fewest splits (or the coarsest of
its MSFT_lod levels) whose error stays within ``pixel_error`` pixels; nodes behind the
camera or off to the side are not culled here, since the viewer may turn.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from vcm_core.scene import Node
from vcm_polygon_reductor.lods import RECORD_KEY
from vcm_polygon_reductor.record import ProgressiveMesh


@dataclass(frozen=True)
class View:
    """A camera as refinement needs it: where it is (ENU metres), its vertical field of
    view and the view's height in pixels."""

    position: tuple[float, float, float]
    yfov_deg: float = 45.0
    view_px: float = 1080.0

    @property
    def focal_px(self) -> float:
        return self.view_px / (2.0 * math.tan(math.radians(self.yfov_deg) / 2.0))


def distance_to(view: View, lo: np.ndarray, hi: np.ndarray) -> float:
    """The distance from the camera to the nearest point of a box (0 inside it)."""
    p = np.asarray(view.position, dtype=np.float64)
    nearest = np.clip(p, lo, hi)
    return float(np.linalg.norm(p - nearest))


def allowed_error_m(view: View, distance_m: float, pixel_error: float) -> float:
    """The deviation, in metres, that shows as ``pixel_error`` pixels at ``distance_m``."""
    return pixel_error * max(distance_m, 1e-6) / view.focal_px


def splits_for(record: ProgressiveMesh, bounds: tuple[np.ndarray, np.ndarray], view: View,
               pixel_error: float = 1.0) -> int:
    """The fewest splits of ``record`` whose error shows as at most ``pixel_error`` pixels."""
    return record.splits_for(allowed_error_m(view, distance_to(view, *bounds), pixel_error))


def bounds_of(record: ProgressiveMesh) -> tuple[np.ndarray, np.ndarray]:
    return record.positions.min(axis=0), record.positions.max(axis=0)


def _recorded(nodes: Iterable[Node]) -> Iterator[tuple[Node, ProgressiveMesh]]:
    """The nodes with a record (from ``polygon_reductor.lods``), each with it read."""
    for node in nodes:
        data = node.attachments.get(RECORD_KEY)
        if data is not None:
            yield node, ProgressiveMesh.from_bytes(data)


def _splits(node: Node, record: ProgressiveMesh, view: View, pixel_error: float) -> int:
    lo, hi = bounds_of(record)
    t = np.asarray(node.translation, dtype=np.float64)
    return splits_for(record, (lo + t, hi + t), view, pixel_error)


def refine(nodes: Iterable[Node], view: View, pixel_error: float = 1.0) -> dict[str, int]:
    """Per node with a record (from ``polygon_reductor.lods``), its split count for ``view``."""
    return {node.name: _splits(node, record, view, pixel_error) for node, record in _recorded(nodes)}


def choose_levels(nodes: Iterable[Node], view: View, pixel_error: float = 1.0) -> dict[str, int]:
    """Per node with MSFT_lod levels, the coarsest level (0 = its own mesh) that is fine
    enough for ``view``: the level whose split count is the least at or above what
    :func:`refine` asks. Levels are told apart by their face counts."""
    out = {}
    for node, record in _recorded(nodes):
        need = int(record.face_ends[_splits(node, record, view, pixel_error)])
        level = 0
        for i, (_, prims) in enumerate(node.lods, start=1):
            if sum(p.triangle_count for p in prims) >= need:
                level = i
        out[node.name] = level
    return out
