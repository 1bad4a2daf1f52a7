"""The debug picture: the image with its lines, hypotheses, shadows and final roofs.

The step leaves what it found in ``scene.products``; the ``aerial_debug`` output draws it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import cv2
import numpy as np

from vcm_aerial.detect import Detection
from vcm_aerial.image import AerialImage
from vcm_aerial.lines import as_bytes
from vcm_core.components import Exporter
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.params import Param, Schema
from vcm_core.scene import Scene

#: Colours (B, G, R) of the picture's layers.
SHADOW_TINT = (180, 90, 0)
LINE_COLOUR = (0, 200, 255)
HYPOTHESIS_COLOUR = (0, 120, 255)
ROOF_COLOUR = (60, 230, 60)
#: The best this many hypotheses are drawn, so the picture stays readable.
HYPOTHESES_DRAWN = 400


@dataclass
class DebugData:
    """What the picture shows, as the step found it."""

    image: AerialImage
    detection: Detection
    mask: np.ndarray
    labels: list[str]  # per roof: its height and where that came from
    min_score: float


class DebugExporter(Exporter):
    """The aerial step's debug picture (PNG): the image, its shadows tinted, its line
    segments, the best roof hypotheses, and the roofs found with their heights."""

    name = "aerial.debug"
    format = "aerial_debug"
    suffixes = (".png",)
    params: ClassVar[Schema] = Schema(
        scale=Param("int", 2, "picture pixels per image pixel", min=1, max=4),
    )

    def write(self, scene: Scene, path: Path, ctx: StepContext) -> None:
        data: Any = scene.products.get("aerial.rooftops")
        if data is None:
            raise InputError("outputs: aerial_debug draws what an aerial.rooftops step found; the recipe has none")
        path.write_bytes(picture(data, self.options["scale"]))


def picture(data: DebugData, scale: int = 2) -> bytes:
    """The picture as PNG bytes."""
    return draw(data.image, data.detection, data.mask, data.labels, data.detection.geometry.shadow_azimuth_deg,
                scale, data.min_score)


def draw(image: AerialImage, detection: Detection, mask: np.ndarray, labels: list[str],
         shadow_azimuth_deg: float, scale: int = 2, min_score: float = 0.0) -> bytes:
    """The picture (PNG bytes), ``scale`` times the image's pixels. The hypotheses drawn
    are the best HYPOTHESES_DRAWN of those scoring ``min_score``."""
    grey = as_bytes(image.grey)
    picture = cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR).astype(np.float32)
    tint = np.array(SHADOW_TINT, dtype=np.float32)
    picture[mask] = 0.55 * picture[mask] + 0.45 * tint
    picture = cv2.resize(np.clip(picture, 0, 255).astype(np.uint8), None, fx=scale, fy=scale,
                         interpolation=cv2.INTER_NEAREST)

    def pts(xy: np.ndarray) -> np.ndarray:
        return np.round(np.asarray(xy) * scale * 16).astype(np.int32)

    for a, b in zip(detection.segments.start, detection.segments.end):
        cv2.line(picture, tuple(pts(a)), tuple(pts(b)), LINE_COLOUR, 1, cv2.LINE_AA, shift=4)
    order = np.argsort(-detection.scores, kind="stable")[:HYPOTHESES_DRAWN]
    for k in order[detection.scores[order] >= max(min_score, 1e-9)]:
        cv2.polylines(picture, [pts(detection.hypotheses.corners[k])], True, HYPOTHESIS_COLOUR, 1,
                      cv2.LINE_AA, shift=4)
    for roof, label in zip(detection.roofs, labels):
        ring = np.asarray(roof.outline.exterior.coords)
        cv2.polylines(picture, [pts(ring)], True, ROOF_COLOUR, 2, cv2.LINE_AA, shift=4)
        x, y = (ring.min(axis=0) * scale).astype(int)
        at = (int(x), max(int(y) - 4, 10))
        cv2.putText(picture, label, at, cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(picture, label, at, cv2.FONT_HERSHEY_SIMPLEX, 0.4, ROOF_COLOUR, 1, cv2.LINE_AA)
    _legend(picture, shadow_azimuth_deg)
    ok, data = cv2.imencode(".png", picture)
    assert ok
    return data.tobytes()


def _legend(picture: np.ndarray, shadow_azimuth_deg: float) -> None:
    items = [("line segments", LINE_COLOUR), ("hypotheses (best)", HYPOTHESIS_COLOUR),
             ("shadow", SHADOW_TINT), ("roofs: height m, source", ROOF_COLOUR)]
    cv2.rectangle(picture, (4, 4), (250, 22 + 16 * len(items)), (30, 30, 30), -1)
    for i, (text, colour) in enumerate(items):
        y = 18 + 16 * i
        cv2.rectangle(picture, (10, y - 9), (22, y + 1), colour, -1)
        cv2.putText(picture, text, (30, y), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (240, 240, 240), 1, cv2.LINE_AA)
    # The shadow's direction as an arrow.
    y = 18 + 16 * len(items)
    a = np.radians(shadow_azimuth_deg)
    start = np.array([220.0, y - 4.0])
    end = start + 12 * np.array([np.sin(a), -np.cos(a)])
    cv2.putText(picture, "shadow falls", (30, y), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (240, 240, 240), 1, cv2.LINE_AA)
    cv2.arrowedLine(picture, tuple(np.round(start).astype(int)), tuple(np.round(end).astype(int)),
                    (240, 240, 240), 1, cv2.LINE_AA, tipLength=0.4)
