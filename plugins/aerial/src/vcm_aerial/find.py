"""Image to buildings: detection, heights, and dropping what is another roof's shadow.

One function the step, the benchmark and the tests share.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from vcm_aerial import detect, heights
from vcm_aerial.image import AerialImage, pixel_direction
from vcm_aerial.select import swept_hull
from vcm_aerial.viewing import Geometry

#: A found roof lying this share inside another's measured shadow, and darker, is that shadow.
IN_SHADOW_SHARE = 0.7


@dataclass
class Found:
    """The buildings found: per roof its outline (pixels), height and footprint (scene metres)."""

    detection: detect.Detection
    outlines_px: list[np.ndarray]
    heights: list[heights.Height]
    footprints: list[np.ndarray]  # (k, 2) east, north: the roof moved back by its lean

    @property
    def geometry(self) -> Geometry:
        return self.detection.geometry


def find_buildings(image: AerialImage, geometry: Geometry, mask: np.ndarray, *, gis: list | None = None,
                   default_height_m: float = 6.0, terrain=None, **detect_options) -> Found:
    """Detect roofs, measure their heights, and drop those that are another roof's shadow."""
    found = detect.detect(image, geometry, mask, **detect_options)
    outlines = [np.asarray(r.outline.exterior.coords)[:-1] for r in found.roofs]
    measured = heights.heights_for(outlines, image, mask, found.geometry, gis or [], default_height_m, terrain)
    keep = _not_shadows(outlines, measured, found, image)
    if not all(keep):
        found.roofs = [r for r, k in zip(found.roofs, keep) if k]
        outlines = [o for o, k in zip(outlines, keep) if k]
        # Heights again: a dropped shadow may have been what another roof's shadow ended on.
        measured = heights.heights_for(outlines, image, mask, found.geometry, gis or [], default_height_m, terrain)
    footprints = []
    for ring, h in zip(outlines, measured):
        east, north = image.to_local(ring[:, 0], ring[:, 1])
        shift = found.geometry.roof_shift_m(h.height_m)
        footprints.append(np.column_stack([east - shift[0], north - shift[1]]))
    return Found(found, outlines, measured, footprints)


def _not_shadows(outlines: list[np.ndarray], measured: list, found: detect.Detection,
                 image: AerialImage) -> list[bool]:
    """False for a roof that lies mostly in another roof's shadow as its measured height
    casts it on flat ground, and is darker than that roof: it is the shadow itself."""
    g = found.geometry
    keep = [True] * len(outlines)
    if g.sun_elevation_deg is None or len(outlines) < 2:
        return keep
    polygons = [shapely.Polygon(o) for o in outlines]
    tree = shapely.STRtree(polygons)
    direction = pixel_direction(g.shadow_azimuth_deg)
    cot = 1.0 / math.tan(math.radians(g.sun_elevation_deg))
    for i, (roof, h) in enumerate(zip(polygons, measured)):
        if h.source != "shadow":
            continue
        reach = direction * image.px(h.height_m * cot)
        cast = shapely.difference(swept_hull(roof, reach), roof)
        for j in tree.query(cast, predicate="intersects"):
            if j == i or not keep[j]:
                continue
            darker = found.roofs[j].brightness < found.roofs[i].brightness
            inside = polygons[j].intersection(cast).area >= IN_SHADOW_SHARE * polygons[j].area
            if darker and inside:
                keep[j] = False
    return keep
