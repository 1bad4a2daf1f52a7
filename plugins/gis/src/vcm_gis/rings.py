"""Ring clean-up that needs no topology: closing, duplicate points, orientation."""

from __future__ import annotations

import collections

import numpy as np


def signed_area(ring: np.ndarray) -> float:
    """Shoelace area; positive for counter-clockwise rings (x east, y north)."""
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def clean_ring(ring: np.ndarray, counts: collections.Counter, closed_expected: bool = True) -> np.ndarray | None:
    """Drop the closing repeat and consecutive duplicates; None if fewer than 3 points remain.

    ``closed_expected``: the format requires closed rings (shapefile, GeoJSON), so an
    open one is counted as repaired.
    """
    ring = np.asarray(ring, dtype=np.float64).reshape(-1, 2)
    if not np.isfinite(ring).all():
        counts["skipped.non_finite_coordinates"] += 1
        return None
    if len(ring) >= 2 and np.array_equal(ring[0], ring[-1]):
        ring = ring[:-1]
    elif closed_expected and len(ring) >= 3:
        counts["repaired.unclosed_ring"] += 1
    if len(ring) >= 2:
        keep = np.any(ring != np.roll(ring, 1, axis=0), axis=1)
        if not keep.all():
            counts["repaired.duplicate_points"] += 1
            ring = ring[keep]
    if len(ring) < 3:
        counts["skipped.too_few_points"] += 1
        return None
    return ring
