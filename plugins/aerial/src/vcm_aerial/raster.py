"""Sampling images at many points at once (the detector's speed helper)."""

from __future__ import annotations

import cv2
import numpy as np


def fill_polygon(grid: np.ndarray, ring: np.ndarray, value: float) -> None:
    """Set the pixels of ``grid`` inside ``ring`` ((k, 2) col, row, centres at the
    integers) to ``value``, the ring placed to a sixteenth of a pixel."""
    cv2.fillPoly(grid, [np.round(np.asarray(ring) * 16).astype(np.int32)], value, shift=4)


def sample(grid: np.ndarray, points: np.ndarray, outside: float | None = None, *, nearest: bool = False) -> np.ndarray:
    """Bilinear (or ``nearest``: labels) samples of ``grid`` at (..., 2) (col, row) points,
    pixel centres at the integers. Outside the grid: the nearest edge value, or
    ``outside`` where given.

    One ``cv2.remap`` call takes every point: they are laid out as a square map.
    """
    flat = points.reshape(-1, 2).astype(np.float32)
    side = int(np.ceil(np.sqrt(len(flat)))) or 1
    padded = np.zeros((side * side, 2), dtype=np.float32)
    padded[:len(flat)] = flat
    maps = padded.reshape(side, side, 2)
    border = cv2.BORDER_REPLICATE if outside is None else cv2.BORDER_CONSTANT
    interpolation = cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR
    out = cv2.remap(np.ascontiguousarray(grid, dtype=np.float32), maps[..., 0], maps[..., 1], interpolation,
                    borderMode=border, borderValue=0.0 if outside is None else float(outside))
    return out.reshape(-1)[:len(flat)].reshape(points.shape[:-1])
