"""The detector's stages, image to roofs, each timed for the report."""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from vcm_aerial import evidence, hypotheses, lines, select
from vcm_aerial.image import AerialImage, pixel_direction
from vcm_aerial.kernel import MAX_BUILDING_M, NADIR_DEG, SHADOW_START_M
from vcm_aerial.shadows import direction_beside
from vcm_aerial.viewing import Geometry
from vcm_core.errors import InputError

#: An estimated shadow direction must verify this many times the hypotheses' score the
#: opposite direction does.
DIRECTION_RATIO = 1.2
#: How far around a roof its shadow is looked for when refining the direction (metres).
DIRECTION_REACH_M = 8.0


@dataclass
class Detection:
    """Everything the stages found, kept for the debug picture and the report."""

    segments: lines.Segments
    hypotheses: hypotheses.Hypotheses
    scores: np.ndarray
    roofs: list[select.Roof]
    geometry: Geometry  # as given, with the sun's azimuth estimated where it was unknown
    stage_ms: dict[str, float] = field(default_factory=dict)


def detect(image: AerialImage, geometry: Geometry, mask: np.ndarray, *, detector: str = "fld",
           min_score: float = select.MIN_SCORE, min_area_m2: float = 20.0, progress=None) -> Detection:
    """Segments, hypotheses, their evidence, the selection and the composite roofs."""
    stage_ms: dict[str, float] = {}
    clock = time.perf_counter()

    def lap(name: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        stage_ms[name] = round((now - clock) * 1000.0, 1)
        clock = now
        if progress is not None:
            progress.advance(1)

    segments = lines.detect_segments(image, detector)
    lap("lines")
    gradients = hypotheses.Gradients.of(image.grey)
    found = hypotheses.grow(image, segments, geometry, gradients)
    lap("hypotheses")
    maps = evidence.make_maps(image, gradients.gx, gradients.gy, mask)
    edges = evidence.edge_support(found.corners, maps)
    found = found.subset(edges >= min_score)  # the score cannot exceed the edge support
    measured = evidence.measure(found.corners, maps, image, edges[edges >= min_score])
    if math.isnan(geometry.sun_azimuth_deg):
        geometry = _with_estimated_sun(geometry, measured, found.corners, min_score, image, mask)
    shadow_dir = pixel_direction(geometry.shadow_azimuth_deg)
    sides = evidence.shadow_lines(found.corners, segments.start, segments.end, shadow_dir,
                                  image.px(SHADOW_START_M))
    scores = measured.score(shadow_dir, sides)
    lap("evidence")
    chosen = select.select(found.corners, scores, min_score)
    lean = pixel_direction(geometry.lean_azimuth_deg)
    max_wall = image.px(MAX_BUILDING_M * math.tan(math.radians(geometry.off_nadir_deg)))
    chosen = select.drop_walls(found.corners, chosen, lean, max_wall if geometry.off_nadir_deg >= NADIR_DEG
                               else 0.0)
    roofs = select.join(found.corners, chosen, scores, measured.brightness, select.join_gap_px(image.gsd))
    min_area_px = min_area_m2 / image.gsd ** 2
    roofs = [r for r in roofs if r.outline.area >= min_area_px]
    lap("selection")
    return Detection(segments, found, scores, roofs, geometry, stage_ms)


def _with_estimated_sun(geometry: Geometry, measured: evidence.Evidence, corners: np.ndarray, min_score: float,
                        image: AerialImage, mask: np.ndarray) -> Geometry:
    """The geometry with the sun's azimuth the image's shadows give: the direction in which
    the most hypotheses find their shadow (:func:`vcm_aerial.evidence.best_shadow_direction`),
    refined by where the dark lies around the roofs that direction selects
    (:func:`vcm_aerial.shadows.direction_beside`)."""
    shadow_az, ratio = evidence.best_shadow_direction(measured, min_score)
    if ratio < DIRECTION_RATIO:
        raise InputError(f"{image.path}: the sun is unknown (no sun or acquired time in the recipe, none in the "
                         "image's metadata) and the image's shadows do not show which way they fall; "
                         "give sun: {azimuth_deg, elevation_deg} or acquired: <ISO time>")
    scores = measured.score(pixel_direction(shadow_az))
    chosen = select.select(corners, scores, min_score)
    refined = direction_beside([corners[k] for k in chosen], scores[chosen], mask, image.px(DIRECTION_REACH_M))
    if refined is not None and _turn(refined, shadow_az) <= 45.0:
        shadow_az = refined
    return dataclasses.replace(geometry, sun_azimuth_deg=(shadow_az + 180.0) % 360.0)


def _turn(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)
