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


def ring_areas(coords: np.ndarray, ring_offsets: np.ndarray) -> np.ndarray:
    """Signed shoelace area of every ring in a flat array (rings without closing repeat)."""
    n = len(coords)
    if not n:
        return np.zeros(len(ring_offsets) - 1)
    nxt = np.arange(1, n + 1)
    nxt[ring_offsets[1:] - 1] = ring_offsets[:-1]
    cross = coords[:, 0] * coords[nxt, 1] - coords[nxt, 0] * coords[:, 1]
    sizes = np.diff(ring_offsets)
    out = np.zeros(len(sizes))
    nonempty = sizes > 0
    out[nonempty] = np.add.reduceat(cross, ring_offsets[:-1][nonempty])
    return 0.5 * out


def clean_rings(coords: np.ndarray, ring_offsets: np.ndarray, counts: collections.Counter,
                closed_expected: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`clean_ring` for many rings at once.

    Returns (coords, ring_offsets, kept) where ``kept`` marks which input rings
    survive; the output holds only those, without closing repeats or duplicates.
    """
    sizes = np.diff(ring_offsets)
    ring_of = np.repeat(np.arange(len(sizes)), sizes)
    finite = np.isfinite(coords).all(axis=1)
    bad_ring = np.zeros(len(sizes), dtype=bool)
    np.logical_or.at(bad_ring, ring_of[~finite], True)
    counts["skipped.non_finite_coordinates"] += int(bad_ring.sum())
    first = ring_offsets[:-1]
    last = ring_offsets[1:] - 1
    has = sizes >= 2
    closed = np.zeros(len(sizes), dtype=bool)
    closed[has] = (coords[first[has]] == coords[last[has]]).all(axis=1)
    if closed_expected:
        counts["repaired.unclosed_ring"] += int((~closed & (sizes >= 3) & ~bad_ring).sum())
    keep = ~bad_ring[ring_of]
    keep[last[closed]] = False
    # Consecutive duplicates, cyclic within each ring, among the points still kept.
    idx = np.flatnonzero(keep)
    ring_k = ring_of[idx]
    prev = np.roll(idx, 1)
    starts_k = np.flatnonzero(np.r_[True, ring_k[1:] != ring_k[:-1]])
    ends_k = np.r_[starts_k[1:], len(idx)] - 1
    prev[starts_k] = idx[ends_k]
    dup = (coords[idx] == coords[prev]).all(axis=1)
    single = np.zeros(len(idx), dtype=bool)
    single[starts_k[starts_k == ends_k]] = True  # a one-point ring is its own predecessor
    dup &= ~single
    dup_rings = np.unique(ring_k[dup])
    counts["repaired.duplicate_points"] += len(dup_rings)
    keep[idx[dup]] = False
    new_sizes = np.bincount(ring_of[keep], minlength=len(sizes))
    kept = (new_sizes >= 3) & ~bad_ring
    counts["skipped.too_few_points"] += int(((new_sizes < 3) & ~bad_ring).sum())
    keep &= kept[ring_of]
    out_sizes = new_sizes[kept]
    for key in ("skipped.non_finite_coordinates", "repaired.unclosed_ring", "repaired.duplicate_points",
                "skipped.too_few_points"):
        if not counts[key]:
            del counts[key]
    return coords[keep], np.concatenate([[0], np.cumsum(out_sizes)]).astype(np.int64), kept
