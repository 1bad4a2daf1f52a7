"""Roof hypotheses: parallelograms grown from line segments and their parallels.

Each segment seeds hypotheses on both of its sides. In a frame aligned with the
segment and with the direction formula 1 gives for a ground right angle, the
gradient across the segment's direction, averaged over its length, has a peak of
the opposite sign where a parallel edge closes the roof; across the band between
them, the gradient along the segment has peaks where the ends close it. The
strongest few of each (closing sides, then ends) give the hypotheses. Parallels
need not have been found as segments themselves: their edge evidence is measured
directly, which keeps roofs whose far side is weak (a dark roof next to its shadow).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from vcm_aerial.image import AerialImage, pixel_direction
from vcm_aerial.kernel import MAX_ROOF_SIDE_M, MIN_ROOF_SIDE_M
from vcm_aerial.lines import Segments
from vcm_aerial.raster import sample
from vcm_aerial.viewing import Geometry, perpendicular_image_angle

#: Closing sides and ends tried per seed and side.
CLOSING_SIDES = 2
ENDS = 1
#: A closing side's edge must be at least this share of its seed's edge strength.
CLOSING_STRENGTH = 0.3
#: Samples along a seed (for its closing sides' profile) and across a band (for its ends).
SAMPLES_ALONG = 6
SAMPLES_ACROSS = 4


@dataclass
class Gradients:
    """The smoothed image's gradient (per pixel, on the 0-1 scale)."""

    gx: np.ndarray
    gy: np.ndarray

    @classmethod
    def of(cls, grey: np.ndarray) -> Gradients:
        smooth = cv2.GaussianBlur(grey, (0, 0), 1.0)
        return cls(cv2.Sobel(smooth, cv2.CV_32F, 1, 0, ksize=3) / 8.0,
                   cv2.Sobel(smooth, cv2.CV_32F, 0, 1, ksize=3) / 8.0)

    def across(self, normal: np.ndarray, box: tuple[slice, slice]) -> np.ndarray:
        """The gradient's component along ``normal`` (col, row) in a crop."""
        return self.gx[box] * float(normal[0]) + self.gy[box] * float(normal[1])


def normal_of(direction: np.ndarray) -> np.ndarray:
    return np.array([-direction[1], direction[0]])


@dataclass
class Hypotheses:
    """Parallelograms in pixel coordinates, corners (n, 4, 2) in order round the outline."""

    corners: np.ndarray

    def __len__(self) -> int:
        return len(self.corners)

    def subset(self, keep: np.ndarray) -> Hypotheses:
        return Hypotheses(self.corners[keep])


def grow(image: AerialImage, segments: Segments, geometry: Geometry, gradients: Gradients,
         batch: int = 512) -> Hypotheses:
    """Hypotheses on both sides of every segment (see the module's docstring), for
    ``batch`` seeds at a time."""
    min_side, max_side = image.px(MIN_ROOF_SIDE_M), image.px(MAX_ROOF_SIDE_M)
    angles = segments.angle_deg()
    directions = segments.direction
    closing = np.array([_closing_direction(float(a), d, geometry) for a, d in zip(angles, directions)]
                       ).reshape(-1, 2)
    corners = []
    for first in range(0, len(segments), batch):
        k = slice(first, first + batch)
        corners.append(_from_seeds(segments.start[k], directions[k], closing[k], segments.length[k],
                                   min_side, max_side, gradients))
    if not corners:
        return Hypotheses(np.zeros((0, 4, 2)))
    all_corners = np.concatenate(corners)
    # The same parallelogram grown from two segments of its outline counts once.
    _, first_of = np.unique(np.round(all_corners.reshape(len(all_corners), -1)), axis=0, return_index=True)
    return Hypotheses(all_corners[np.sort(first_of)])


def _closing_direction(angle_deg: float, direction: np.ndarray, geometry: Geometry) -> np.ndarray:
    """Formula 1's image direction for the roof's other sides, on the segment's left."""
    v = pixel_direction(perpendicular_image_angle(angle_deg, geometry.foreshortening_deg(),
                                               geometry.view_azimuth_deg))
    return -v if float(np.dot(v, normal_of(direction))) < 0 else v


def _across(gradients: Gradients, points: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """The gradient's component along ``normal`` (broadcast to points' leading shape)."""
    return sample(gradients.gx, points, 0.0) * normal[..., 0] + sample(gradients.gy, points, 0.0) * normal[..., 1]


def _from_seeds(start: np.ndarray, u: np.ndarray, v: np.ndarray, length: np.ndarray, min_side: float,
                max_side: float, gradients: Gradients) -> np.ndarray:
    """Hypotheses grown from a batch of segments: corners (m, 4, 2)."""
    n = len(start)
    reach = int(np.ceil(max_side))
    nu = np.stack([-u[:, 1], u[:, 0]], axis=1)  # the segment's normal
    nv = np.stack([-v[:, 1], v[:, 0]], axis=1)  # the closing sides' normal
    sin_uv = np.abs(np.sum(nu * v, axis=1))  # the skew shrinks distances along v

    # Gradient across the segment, averaged along it, at offsets -reach..reach along v.
    offsets = np.arange(-reach, reach + 1, dtype=np.float64)
    along = (np.arange(SAMPLES_ALONG) + 0.5) / SAMPLES_ALONG
    points = (start[:, None, None, :] + u[:, None, None, :] * (length[:, None, None, None] * along[None, None, :, None])
              + v[:, None, None, :] * offsets[None, :, None, None])  # (n, offsets, along, 2)
    profile = _across(gradients, points, nu[:, None, None, :]).mean(axis=2)  # (n, offsets)
    seed_edge = profile[:, reach]

    # Closing sides: peaks of the opposite sign at least min_side away, on each side.
    strength = -np.sign(seed_edge)[:, None] * profile
    peak = np.zeros_like(strength, dtype=bool)
    peak[:, 1:-1] = (strength[:, 1:-1] >= strength[:, :-2]) & (strength[:, 1:-1] > strength[:, 2:])
    far_enough = np.abs(offsets)[None, :] * sin_uv[:, None] >= min_side
    peak &= far_enough & (strength >= CLOSING_STRENGTH * np.abs(seed_edge)[:, None]) & (seed_edge != 0)[:, None]
    closings = []  # (seed, offset) pairs
    for side in (1, -1):
        ranked = np.where(peak & (np.sign(offsets)[None, :] == side), strength, -np.inf)
        best = np.argsort(-ranked, axis=1, kind="stable")[:, :CLOSING_SIDES]
        for j in range(CLOSING_SIDES):
            ok = np.isfinite(ranked[np.arange(n), best[:, j]])
            closings.append(np.stack([np.nonzero(ok)[0], best[ok, j]], axis=1))
    pairs = np.concatenate(closings) if closings else np.zeros((0, 2), dtype=np.int64)
    if len(pairs) == 0:
        return np.zeros((0, 4, 2))
    k, off = pairs[:, 0], offsets[pairs[:, 1]]

    # Ends: across the band between the two sides, the gradient along the segment peaks
    # before its first third and after its last third, up to the longest side away.
    extend = np.maximum(reach - length[k], 0.0) / 2.0 + 2.0
    ts = np.arange(-np.ceil(extend.max()), np.ceil(length[k].max() + extend.max()) + 1)
    band = (np.arange(SAMPLES_ACROSS) + 0.5) / SAMPLES_ACROSS
    points = (start[k, None, None, :] + u[k, None, None, :] * ts[None, :, None, None]
              + v[k, None, None, :] * (off[:, None, None, None] * band[None, None, :, None]))
    ends = np.abs(_across(gradients, points, nv[k, None, None, :]).mean(axis=2))  # (m, ts)
    inside = (ts[None, :] >= -extend[:, None]) & (ts[None, :] <= length[k, None] + extend[:, None])
    peak = np.zeros_like(ends, dtype=bool)
    peak[:, 1:-1] = (ends[:, 1:-1] >= ends[:, :-2]) & (ends[:, 1:-1] > ends[:, 2:])
    peak &= inside
    first_zone = ts[None, :] <= 0.3 * length[k, None]
    second_zone = ts[None, :] >= 0.7 * length[k, None]
    firsts = np.argsort(-np.where(peak & first_zone, ends, -np.inf), axis=1, kind="stable")[:, :ENDS]
    seconds = np.argsort(-np.where(peak & second_zone, ends, -np.inf), axis=1, kind="stable")[:, :ENDS]
    rows = np.arange(len(k))
    out = []
    for i in range(ENDS):
        for j in range(ENDS):
            t1, t2 = ts[firsts[:, i]], ts[seconds[:, j]]
            ok = (peak[rows, firsts[:, i]] & first_zone[rows, firsts[:, i]]
                  & peak[rows, seconds[:, j]] & second_zone[rows, seconds[:, j]])
            span = t2 - t1
            ok &= (span >= min_side) & (span <= max_side)
            a = start[k] + u[k] * t1[:, None]
            b = start[k] + u[k] * t2[:, None]
            w = v[k] * off[:, None]
            quad = np.stack([a, b, b + w, a + w], axis=1)
            out.append(quad[ok])
    return np.concatenate(out)
