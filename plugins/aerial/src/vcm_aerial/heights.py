"""Each roof's height: from its shadow (formula 2), else a GIS footprint's, else a default."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from vcm_aerial.image import AerialImage, pixel_direction
from vcm_aerial.kernel import UNEVEN_SLOPE
from vcm_aerial.raster import fill_polygon
from vcm_aerial.shadows import ShadowWidth, measure_width, robust_height
from vcm_aerial.viewing import Geometry, shadow_case, visible_shadow_per_metre


@dataclass
class Height:
    height_m: float
    source: str  # "shadow", "gis:<id>" or "default"
    shadow: ShadowWidth
    case: str  # formula 2's case
    note: str  # why the shadow was not used, where it was not
    gis_id: str | None = None  # the GIS footprint the roof overlaps most, if any


@dataclass
class GisFootprint:
    """A building an earlier GIS step put in the scene, in local metres."""

    id: str
    shape: shapely.Geometry
    height_m: float


def building_labels(outlines_px: list[np.ndarray], shape: tuple[int, int]) -> np.ndarray:
    """An image holding, for each pixel, 1 + the index of the outline covering it (0: none)."""
    labels = np.zeros(shape, dtype=np.int32)
    for i, ring in enumerate(outlines_px):
        fill_polygon(labels, ring, i + 1)
    return labels


def heights_for(outlines_px: list[np.ndarray], image: AerialImage, mask: np.ndarray, geometry: Geometry,
                gis: list[GisFootprint], default_m: float, ground=None) -> list[Height]:
    """Heights for every roof (pixel outlines), with where each came from."""
    # The other buildings a shadow may end on: the roofs found, and GIS footprints.
    gis_px = [_to_pixels(g.shape, image) for g in gis]
    labels = building_labels(outlines_px + gis_px, image.shape).astype(np.float32)
    dark = mask.astype(np.float32)
    direction = pixel_direction(geometry.shadow_azimuth_deg)
    case = shadow_case(geometry) if geometry.sun_elevation_deg is not None else "no sun elevation"
    tree = shapely.STRtree([g.shape for g in gis]) if gis else None
    out = []
    for i, ring in enumerate(outlines_px):
        match = _gis_match(ring, image, gis, tree)
        own = (i + 1,) if match is None else (i + 1, len(outlines_px) + 1 + gis.index(match))
        width = measure_width(ring, image, dark, direction, labels, own)
        note = width.why
        height = None
        if width.reliable and width.width_m is not None:
            if ground is not None and _uneven(ring, image, width.width_m, geometry, ground):
                note = "the shadow falls on uneven ground"
            elif geometry.sun_elevation_deg is None:
                note = "the sun's elevation is unknown"
            else:
                height, note = _from_rays(width, geometry)
        gis_id = None if match is None else match.id
        if height is not None:
            out.append(Height(height, "shadow", width, case, "", gis_id))
        elif match is not None:
            out.append(Height(match.height_m, f"gis:{match.id}", width, case, note, gis_id))
        else:
            out.append(Height(default_m, "default", width, case, note))
    return out


def _to_pixels(shape: shapely.Geometry, image: AerialImage) -> np.ndarray:
    """A footprint's exterior (its largest part's) in pixel coordinates."""
    polygon = max(shape.geoms, key=lambda g: g.area) if hasattr(shape, "geoms") else shape
    xy = np.asarray(polygon.exterior.coords)
    cols, rows = image.to_pixels(xy[:, 0], xy[:, 1])
    return np.column_stack([cols, rows])


def _from_rays(width: ShadowWidth, geometry: Geometry) -> tuple[float | None, str]:
    """Formula 2 ray by ray (each with its edge's normal), then one robust height."""
    per_metre = np.array([visible_shadow_per_metre(geometry, n) for n in width.normals])
    usable = per_metre > 0
    if not usable.any():
        return None, "the roof hides its shadow (formula 2's hidden case)"
    lean, shadow = geometry.lean_direction(), geometry.shadow_direction()
    sideways = math.tan(math.radians(geometry.off_nadir_deg)) * abs(float(lean[0] * shadow[1] - lean[1] * shadow[0]))
    height, agree = robust_height(width.rays_m[usable] / per_metre[usable], width.across_m[usable],
                                  width.roof_across_m, sideways)
    if not agree:
        return None, "the shadow's width varies (uneven ground or clutter)"
    return height, ""


def _gis_match(ring: np.ndarray, image: AerialImage, gis: list[GisFootprint], tree) -> GisFootprint | None:
    """The GIS footprint overlapping the roof most (at least a quarter of the roof)."""
    if tree is None:
        return None
    east, north = image.to_local(ring[:, 0], ring[:, 1])
    roof = shapely.Polygon(np.column_stack([east, north]))
    best, best_share = None, 0.25
    for k in tree.query(roof, predicate="intersects"):
        share = roof.intersection(gis[k].shape).area / max(roof.area, 1e-9)
        if share > best_share:
            best, best_share = gis[k], share
    return best


def _uneven(ring: np.ndarray, image: AerialImage, width_m: float, geometry: Geometry, ground) -> bool:
    """Whether the ground under the shadow slopes by more than UNEVEN_SLOPE."""
    east, north = image.to_local(ring[:, 0], ring[:, 1])
    base = np.column_stack([east, north]).mean(axis=0)
    tip = base + geometry.shadow_direction() * max(width_m, 1.0) * 1.5
    points = np.linspace(base, tip, 8)
    z = ground.heights(points[:, 0], points[:, 1])
    run = float(np.hypot(*(tip - base)))
    return bool(np.nanmax(z) - np.nanmin(z) > UNEVEN_SLOPE * run)
