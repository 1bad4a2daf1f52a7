"""Shadows: where they are, which way they fall, and how wide they are beside a roof."""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np
from skimage.filters import threshold_multiotsu
from skimage.morphology import disk, opening

from vcm_aerial.image import AerialImage
from vcm_aerial.kernel import MAX_SHADOW_M, SHADOW_FOUND_SHARE, SHADOW_SPREAD, SHADOW_START_M
from vcm_aerial.raster import fill_polygon, sample


def shadow_mask(image: AerialImage) -> np.ndarray:
    """Dark pixels: the darkest of three classes by Otsu's method (shadow, the mid tones of
    ground and vegetation, bright roofs and paving) of the smoothed image, opened by a
    1-pixel disk. Two classes would put dark vegetation with the shadows."""
    smooth = cv2.GaussianBlur(image.grey, (0, 0), 1.0)
    level = float(threshold_multiotsu(smooth[image.valid], classes=3)[0])
    dark = (smooth < level) & image.valid
    return opening(dark, disk(1)).astype(bool)


def direction_beside(roofs_px: list[np.ndarray], weights: np.ndarray, mask: np.ndarray,
                     reach_px: float) -> float | None:
    """The image azimuth shadows fall towards, from where the dark lies around roofs: for
    each roof, the direction from its centre to the centre of the dark pixels within
    ``reach_px`` outside it; their circular mean, weighted by ``weights`` and the dark
    found. None where no roof has dark around it."""
    rows, cols = mask.shape
    total = np.zeros(2)
    for ring, weight in zip(roofs_px, weights):
        ring = np.asarray(ring, dtype=np.float64)
        lo = np.maximum(np.floor(ring.min(axis=0) - reach_px).astype(int), 0)
        hi = np.minimum(np.ceil(ring.max(axis=0) + reach_px).astype(int) + 1, (cols, rows))
        if (hi - lo).min() < 2:
            continue
        roof = np.zeros((hi[1] - lo[1], hi[0] - lo[0]), dtype=np.uint8)
        fill_polygon(roof, ring - lo, 1)
        size = int(2 * np.ceil(reach_px) + 1)
        near = cv2.dilate(roof, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size))) > 0
        dark = near & (roof == 0) & mask[lo[1]:hi[1], lo[0]:hi[0]]
        r, c = np.nonzero(dark)
        if len(r) == 0:
            continue
        offset = np.array([c.mean() + lo[0], r.mean() + lo[1]]) - ring.mean(axis=0)
        length = float(np.hypot(*offset))
        if length > 0:
            total += weight * len(r) * offset / length
    if not total.any():
        return None
    return float(np.degrees(np.arctan2(total[0], -total[1])) % 360.0)


@dataclass
class ShadowWidth:
    """A roof's shadow measured along the shadow's direction, ray by ray."""

    width_m: float | None  # the median ray; None: no usable shadow
    reliable: bool
    why: str  # what made it unreliable, or "flat ground"
    rays_m: np.ndarray = field(default_factory=lambda: np.zeros(0))  # each good ray's length
    normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # its edge's normal (east, north)
    across_m: np.ndarray = field(default_factory=lambda: np.zeros(0))  # where it starts, across the shadow
    roof_across_m: tuple[float, float] = (0.0, 0.0)  # the roof's extent across the shadow


def measure_width(outline_px: np.ndarray, image: AerialImage, mask: np.ndarray, shadow_dir_px: np.ndarray,
                  roofs: np.ndarray, own: tuple[int, ...], step_px: float = 0.5) -> ShadowWidth:
    """March from the roof's shadow-side edges along the shadow until the shadow ends.

    ``outline_px`` is the roof (k, 2) in pixels; ``mask`` the shadows (float32, 0/1);
    ``roofs`` labels every building's pixels (float32, 0 where none), this one's with
    the labels in ``own``. A march that ends on
    another building, or reaches the longest shadow there can be, says the shadow is
    not on open flat ground.
    """
    ring = np.asarray(outline_px, dtype=np.float64)
    centre = ring.mean(axis=0)
    starts, edge_normals = [], []
    for a, b in zip(ring, np.roll(ring, -1, axis=0)):
        side = b - a
        length = float(np.hypot(*side))
        if length < 1.0:
            continue
        normal = np.array([side[1], -side[0]]) / length
        if np.dot((a + b) / 2 - centre, normal) < 0:
            normal = -normal
        if np.dot(normal, shadow_dir_px) <= 0.3:
            continue
        t = (np.arange(max(int(length / 2), 1)) + 0.5) / max(int(length / 2), 1)
        starts.append(a + side * t[:, None] + normal * 0.75)
        edge_normals.append(np.tile([normal[0], -normal[1]], (len(t), 1)))  # rows grow south
    if not starts:
        return ShadowWidth(None, False, "no side faces the shadow")
    points, normals = np.concatenate(starts), np.concatenate(edge_normals)
    # Each ray marches in half-pixel steps, at most as far as the longest shadow there can be.
    limit = int(image.px(MAX_SHADOW_M) / step_px)
    steps = np.arange(limit + 1) * step_px
    rays = points[:, None, :] + steps[None, :, None] * shadow_dir_px[None, None, :]
    dark = sample(mask, rays) > 0.5
    start_within = int(np.ceil(image.px(SHADOW_START_M) / step_px))
    found = dark[:, :start_within + 1].any(axis=1)
    if found.mean() < SHADOW_FOUND_SHARE:
        return ShadowWidth(None, False, "no shadow beside the roof")
    index = np.arange(limit + 1)[None, :]
    first = np.argmax(dark, axis=1)
    lit_after = ~dark & (index >= first[:, None])
    unbounded = found & ~lit_after.any(axis=1)
    end = np.argmax(lit_after, axis=1)  # the first lit step after the shadow began
    lengths = steps[end] + 0.75
    window = np.minimum(end[:, None] + np.arange(start_within + 1)[None, :], limit)
    beyond = np.take_along_axis(sample(roofs, rays, 0.0, nearest=True), window, axis=1)
    ended_on_roof = ((beyond > 0) & ~np.isin(beyond, own)).any(axis=1)
    good = found & ~unbounded
    if good.sum() < 3:
        return ShadowWidth(None, False, "the shadow does not end (dark ground or a larger shadow)")
    rays = lengths[good] * image.gsd
    median = float(np.median(rays))
    # Where each good ray starts across the shadow's direction (metres, in the image's frame).
    across = np.array([-shadow_dir_px[1], shadow_dir_px[0]])
    measured = dict(rays_m=rays, normals=normals[good], across_m=(points[good] @ across) * image.gsd,
                    roof_across_m=(float((ring @ across).min() * image.gsd), float((ring @ across).max() * image.gsd)))
    if ended_on_roof[good].mean() > 0.3:
        return ShadowWidth(median, False, "the shadow falls on another building", **measured)
    if unbounded[found].mean() > 0.3:
        return ShadowWidth(median, False, "the shadow runs into a larger dark area", **measured)
    return ShadowWidth(median, True, "flat ground", **measured)


def robust_height(heights: np.ndarray, across_m: np.ndarray, roof_across_m: tuple[float, float],
                  sideways_per_metre: float) -> tuple[float, bool]:
    """One height from the rays' heights, and whether they agree.

    Off nadir the lean shifts the roof across its shadow by ``sideways_per_metre`` per
    metre of height, and rays starting that close to the roof's sides (across the
    shadow) leave it sideways and run short. A first height from the upper half of the
    rays (the full-length ones) says how far that is; the height is then the median of
    the rays clear of it. At nadir every ray is full length and all are used. They agree
    when their interquartile range is within SHADOW_SPREAD of their median.
    """
    ordered = np.sort(heights)
    first = float(np.median(ordered[len(ordered) // 2:]))
    margin = first * sideways_per_metre
    lo, hi = roof_across_m
    clear = (across_m >= lo + margin) & (across_m <= hi - margin)
    kept = heights[clear] if clear.sum() >= 3 else ordered[len(ordered) // 2:]
    median = float(np.median(kept))
    q1, q3 = np.percentile(kept, [25, 75])
    return median, bool(median > 0 and (q3 - q1) / median <= SHADOW_SPREAD)
