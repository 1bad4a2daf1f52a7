"""Line segments of an aerial image (OpenCV-contrib's FastLineDetector, or LSD)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from vcm_aerial.image import AerialImage
from vcm_aerial.kernel import MIN_SEGMENT_M

#: Canny thresholds of the FastLineDetector, on the 0-255 image.
CANNY_LOW, CANNY_HIGH = 30, 60
#: Points further than this (pixels) from a fitted line end the segment.
LINE_DISTANCE_PX = 1.41


@dataclass
class Segments:
    """Line segments in pixel coordinates: ``start`` and ``end`` are (n, 2) (col, row)."""

    start: np.ndarray
    end: np.ndarray

    def __len__(self) -> int:
        return len(self.start)

    @property
    def length(self) -> np.ndarray:
        return np.hypot(*(self.end - self.start).T)

    @property
    def direction(self) -> np.ndarray:
        """(n, 2) unit vectors from start to end."""
        d = self.end - self.start
        return d / np.maximum(np.hypot(*d.T), 1e-9)[:, None]

    def angle_deg(self) -> np.ndarray:
        """Image azimuths modulo 180: clockwise from the image's up (north)."""
        d = self.direction
        return np.degrees(np.arctan2(d[:, 0], -d[:, 1])) % 180.0


def as_bytes(grey: np.ndarray) -> np.ndarray:
    return np.clip(grey * 255.0 + 0.5, 0, 255).astype(np.uint8)


def detect_segments(image: AerialImage, detector: str = "fld") -> Segments:
    """The image's straight edges at least :data:`MIN_SEGMENT_M` long."""
    smooth = cv2.GaussianBlur(as_bytes(image.grey), (3, 3), 0)
    min_px = max(image.px(MIN_SEGMENT_M), 4.0)
    if detector == "fld":
        fld = cv2.ximgproc.createFastLineDetector(int(min_px), LINE_DISTANCE_PX, CANNY_LOW, CANNY_HIGH, 3, False)
        found = fld.detect(smooth)
    else:
        found = cv2.createLineSegmentDetector(cv2.LSD_REFINE_STD).detect(smooth)[0]
    lines = np.zeros((0, 4)) if found is None else found.reshape(-1, 4).astype(np.float64)
    segments = Segments(lines[:, :2], lines[:, 2:])
    keep = segments.length >= min_px
    # Edges along the image's border or its no-data are not roofs.
    inside = _inside(image.valid, segments.start) & _inside(image.valid, segments.end)
    keep &= inside
    return Segments(segments.start[keep], segments.end[keep])


def _inside(valid: np.ndarray, points: np.ndarray, margin: int = 2) -> np.ndarray:
    rows, cols = valid.shape
    c, r = np.round(points[:, 0]).astype(int), np.round(points[:, 1]).astype(int)
    ok = (c >= margin) & (r >= margin) & (c < cols - margin) & (r < rows - margin)
    ok[ok] = valid[r[ok], c[ok]]
    return ok
