"""The image's evidence for and against each roof hypothesis, measured in batches.

For every parallelogram: how much of its outline lies on edges, how smooth its
inside is (roofs are, tree crowns are not), and whether a shadow lies beside it on
the side away from the sun and not on the side towards it.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from vcm_aerial.image import AerialImage, pixel_direction
from vcm_aerial.kernel import PARALLEL_DEG, SHADOW_BAND_M
from vcm_aerial.raster import sample

#: Samples per side of an outline, and per axis of a hypothesis's inside.
SIDE_SAMPLES = 12
INSIDE_SAMPLES = 6
#: An outline sample lies on an edge where the gradient across the side is above this
#: percentile of the image's gradient magnitudes.
EDGE_PERCENTILE = 80.0
#: A roof's inside is smooth next to its outline's contrast: where the inside's texture
#: (local standard deviation, or the spread of its grey as a whole) reaches this share of
#: the contrast across its sides, as in a tree crown or a roof taken with its shadow,
#: smoothness scores 0.
ROUGH_SHARE = 0.5
#: The grey's spread counts at this weight (and a gable's halves each on their own).
COARSE_WEIGHT = 0.5
#: A side whose inside and outside differ by this much grey (0-1 scale) counts as fully
#: contrasted; less scales the contrast score down.
FULL_CONTRAST = 0.15
#: A shadow this many times darker than the roof beside it counts fully; less, in part.
SHADOW_RATIO = 1.5
#: Shadow evidence without a line along the sun's projection at a corner counts this much.
SHADOW_LINE_ABSENT = 0.75
#: A side faces the shadow (or the sun) when its outward normal is within this cosine.
FACING_COS = 0.3


@dataclass
class Maps:
    """Per-pixel maps the evidence samples."""

    grey: np.ndarray
    gx: np.ndarray
    gy: np.ndarray
    texture: np.ndarray  # local standard deviation
    shadow: np.ndarray  # float 0/1
    edge_level: float


def texture_map(grey: np.ndarray, window: int = 5) -> np.ndarray:
    mean = cv2.boxFilter(grey, cv2.CV_32F, (window, window))
    mean_sq = cv2.boxFilter(grey * grey, cv2.CV_32F, (window, window))
    return np.sqrt(np.maximum(mean_sq - mean * mean, 0.0))


def make_maps(image: AerialImage, gx: np.ndarray, gy: np.ndarray, shadow: np.ndarray) -> Maps:
    texture = texture_map(image.grey)
    valid = image.valid
    magnitude = np.hypot(gx, gy)[valid]
    return Maps(image.grey, gx, gy, texture, shadow.astype(np.float32),
                float(np.percentile(magnitude, EDGE_PERCENTILE)))


@dataclass
class Evidence:
    """Per hypothesis: edge support, smoothness and contrast (0-1), and per side the
    darkness beside it that can be its shadow, from which :meth:`shadow` gives the
    shadow evidence (-1..1) for a direction the shadows fall."""

    edges: np.ndarray
    smooth: np.ndarray
    contrast: np.ndarray
    brightness: np.ndarray  # mean grey inside
    normals: np.ndarray  # (n, 4, 2) outward normals of the sides, pixels
    dark_beside: np.ndarray  # (n, 4): shadow beside each side, darker than the roof

    def __len__(self) -> int:
        return len(self.edges)

    def subset(self, keep: np.ndarray) -> Evidence:
        return Evidence(self.edges[keep], self.smooth[keep], self.contrast[keep], self.brightness[keep],
                        self.normals[keep], self.dark_beside[keep])

    def shadow(self, shadow_dir_px: np.ndarray) -> np.ndarray:
        """Shadow beside the sides that face away from the sun, less that beside the sides
        facing it."""
        facing = self.normals @ np.asarray(shadow_dir_px, dtype=np.float64)  # (n, 4)
        return _weighted(self.dark_beside, facing > FACING_COS) - _weighted(self.dark_beside, facing < -FACING_COS)

    def without_shadow(self) -> np.ndarray:
        return self.edges * self.smooth * self.contrast

    def score(self, shadow_dir_px: np.ndarray, lines: np.ndarray | None = None) -> np.ndarray:
        """Edges, smoothness and contrast, times the shadow evidence: 0-1.

        As in Lin and Nevatia, a hypothesis with no shadow beside it is no building.
        ``lines`` (:func:`shadow_lines`, 0 or 1 each) raises those whose shadow's sides
        were seen: without one, the shadow counts SHADOW_LINE_ABSENT of itself.
        """
        shadow = np.clip(self.shadow(shadow_dir_px), 0.0, 1.0)
        if lines is not None:
            shadow = shadow * (SHADOW_LINE_ABSENT + (1.0 - SHADOW_LINE_ABSENT) * lines)
        return self.without_shadow() * shadow


def shadow_lines(corners: np.ndarray, starts: np.ndarray, ends: np.ndarray, shadow_dir_px: np.ndarray,
                 near_px: float) -> np.ndarray:
    """Per hypothesis, 1 where a line segment parallel to the shadow's direction (within
    PARALLEL_DEG) leaves one of its corners (within ``near_px``) towards the shadow: the
    side of a cast shadow, which runs along the sun's projection. 0 elsewhere."""
    from scipy.spatial import cKDTree

    out = np.zeros(len(corners))
    if len(corners) == 0 or len(starts) == 0:
        return out
    d = ends - starts
    length = np.maximum(np.hypot(*d.T), 1e-9)
    along = (d @ shadow_dir_px) / length
    parallel = np.abs(along) >= np.cos(np.radians(PARALLEL_DEG))
    if not parallel.any():
        return out
    # The end of each parallel segment nearer the sun, where a shadow's side begins.
    near_end = np.where((along[parallel] > 0)[:, None], starts[parallel], ends[parallel])
    tree = cKDTree(near_end)
    hits = tree.query_ball_point(corners.reshape(-1, 2), r=near_px, return_length=True).reshape(-1, 4)
    return (hits.sum(axis=1) > 0).astype(np.float64)


def best_shadow_direction(evidence: Evidence, min_score: float, step_deg: float = 5.0) -> tuple[float, float]:
    """The image azimuth the shadows fall towards, judged by the hypotheses themselves: the
    direction in which the most of them find their shadow (the summed score of those
    above ``min_score``). Returns it and how much better it does than the opposite
    direction (a ratio; 1: the image cannot tell)."""
    azimuths = np.arange(0.0, 360.0, step_deg)
    totals = np.zeros(len(azimuths))
    base = evidence.without_shadow()
    sub = evidence.subset(base >= min_score)  # only those that can pass at all
    for i, az in enumerate(azimuths):
        scores = sub.score(pixel_direction(float(az)))
        totals[i] = scores[scores >= min_score].sum()
    best = int(np.argmax(totals))
    opposite = totals[(best + len(azimuths) // 2) % len(azimuths)]
    if totals[best] <= 0:
        return float(azimuths[best]), 0.0
    return float(azimuths[best]), float(totals[best] / opposite) if opposite > 0 else float("inf")


def outward_normals(corners: np.ndarray) -> np.ndarray:
    """(n, 4, 2) outward unit normals of the sides corner j -> j + 1."""
    side = np.roll(corners, -1, axis=1) - corners
    normal = np.stack([side[..., 1], -side[..., 0]], axis=-1)
    normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-9)
    centre = corners.mean(axis=1, keepdims=True)
    mid = (corners + np.roll(corners, -1, axis=1)) / 2
    flip = np.sum((mid - centre) * normal, axis=-1, keepdims=True) < 0
    return np.where(flip, -normal, normal)


def _sides(corners: np.ndarray) -> np.ndarray:
    """(n, 4, S, 2) points along each side, corner j to j + 1."""
    t = (np.arange(SIDE_SAMPLES) + 0.5) / SIDE_SAMPLES
    a, b = corners[:, :, None, :], np.roll(corners, -1, axis=1)[:, :, None, :]
    return a + (b - a) * t[None, None, :, None]


def edge_support(corners: np.ndarray, maps: Maps) -> np.ndarray:
    """The share of each hypothesis's outline lying on edges (gradient across the side
    above the image's EDGE_PERCENTILE): 0-1. The score is never above it, so it also
    sifts out hypotheses before the rest is measured."""
    if len(corners) == 0:
        return np.zeros(0)
    normals = outward_normals(corners)
    on_side = _sides(corners)
    gx, gy = sample(maps.gx, on_side), sample(maps.gy, on_side)
    across = np.abs(gx * normals[:, :, None, 0] + gy * normals[:, :, None, 1])
    return (across > maps.edge_level).mean(axis=(1, 2))


def measure(corners: np.ndarray, maps: Maps, image: AerialImage, edges: np.ndarray | None = None) -> Evidence:
    """The evidence for every hypothesis (corners (n, 4, 2) in pixels); ``edges`` as
    :func:`edge_support` gives them, where already measured."""
    if len(corners) == 0:
        empty = np.zeros(0)
        return Evidence(empty, empty, empty, empty, np.zeros((0, 4, 2)), np.zeros((0, 4)))
    if edges is None:
        edges = edge_support(corners, maps)
    normals = outward_normals(corners)
    roughness, brightness = _inside(corners, maps)
    dark, contrast_grey = _beside(corners, normals, maps, image)
    contrast = np.clip(contrast_grey / FULL_CONTRAST, 0.0, 1.0)
    smooth = np.clip(1.0 - roughness / (ROUGH_SHARE * np.maximum(contrast_grey, 1e-3)), 0.0, 1.0)
    return Evidence(edges, smooth, contrast, brightness, normals, dark)


def _inside(corners: np.ndarray, maps: Maps) -> tuple[np.ndarray, np.ndarray]:
    """Each hypothesis's roughness and mean grey, on a grid away from its outline."""
    g = 0.15 + 0.7 * (np.arange(INSIDE_SAMPLES) + 0.5) / INSIDE_SAMPLES
    gu, gv = np.meshgrid(g, g)
    o, e1, e2 = corners[:, 0], corners[:, 1] - corners[:, 0], corners[:, 3] - corners[:, 0]
    inside = o[:, None, :] + gu.reshape(1, -1, 1) * e1[:, None, :] + gv.reshape(1, -1, 1) * e2[:, None, :]
    fine = np.median(sample(maps.texture, inside), axis=1)  # a crown's leaves
    grey_inside = sample(maps.grey, inside)
    coarse = COARSE_WEIGHT * _coarse_spread(grey_inside, e1, e2)  # a roof and its shadow taken together
    return np.maximum(fine, coarse), grey_inside.mean(axis=1)


def _beside(corners: np.ndarray, normals: np.ndarray, maps: Maps, image: AerialImage) -> tuple[np.ndarray, np.ndarray]:
    """Per side (n, 4): the shadow beside it, darker than the roof; and per hypothesis the
    grey contrast across its sides (the best three: one may be hidden)."""
    on_side = _sides(corners)
    band = np.linspace(0.5, image.px(SHADOW_BAND_M), 4)
    offsets = normals[:, :, None, None, :] * band[None, None, None, :, None]
    beside, within = on_side[:, :, :, None, :] + offsets, on_side[:, :, :, None, :] - offsets
    dark = sample(maps.shadow, beside).mean(axis=(2, 3))
    grey_within, grey_beside = sample(maps.grey, within).mean(axis=(2, 3)), sample(maps.grey, beside).mean(axis=(2, 3))
    # A shadow is darker than the roof that casts it, by a ratio: a dark roof's shadow is
    # darker still, if by little in grey.
    ratio = np.log(np.maximum(grey_within, 1e-3) / np.maximum(grey_beside, 1e-3))
    dark = dark * np.clip(ratio / np.log(SHADOW_RATIO), 0.0, 1.0)
    contrast_grey = np.sort(np.abs(grey_within - grey_beside), axis=1)[:, 1:].mean(axis=1)
    return dark, contrast_grey


def _coarse_spread(grey_inside: np.ndarray, e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
    """The inside's spread of grey, allowing a gable: a roof whose two halves either side of a
    ridge along its longer sides are each even is as smooth as the halves are."""
    k = INSIDE_SAMPLES
    grid = grey_inside.reshape(-1, k, k)  # [hypothesis, along e2, along e1]
    whole = grid.reshape(len(grid), -1).std(axis=1)
    across_e2 = (grid[:, :k // 2].reshape(len(grid), -1).std(axis=1)
                 + grid[:, k // 2:].reshape(len(grid), -1).std(axis=1)) / 2
    across_e1 = (grid[:, :, :k // 2].reshape(len(grid), -1).std(axis=1)
                 + grid[:, :, k // 2:].reshape(len(grid), -1).std(axis=1)) / 2
    ridge_along_e1 = np.linalg.norm(e1, axis=1) >= np.linalg.norm(e2, axis=1)
    return np.minimum(whole, np.where(ridge_along_e1, across_e2, across_e1))


def _weighted(values: np.ndarray, mask: np.ndarray) -> np.ndarray:
    count = mask.sum(axis=1)
    return np.where(count > 0, (values * mask).sum(axis=1) / np.maximum(count, 1), 0.0)
