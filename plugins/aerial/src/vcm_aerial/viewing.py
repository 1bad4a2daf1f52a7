"""The viewing and illumination geometry of an aerial image: the paper's formulas 1 and 2.

Directions on the ground are azimuths, clockwise from north, and unit vectors
(east, north). ``view_azimuth_deg`` is the direction from the scene towards the
sensor, as image metadata give it (``MEANSATAZ``); tall things lean away from the
sensor. The shadow falls away from the sun.

Formula 1 says which image directions can be a roof's right angle. A horizontal
plane seen by a sensor tilted ``off_nadir_deg`` towards ``view_azimuth_deg``, in an
image that has not been orthorectified, is foreshortened by ``cos(off_nadir)`` along
the view's azimuth. A line at angle ``phi`` to that azimuth in the image then meets
its ground perpendicular at angle ``phi_perp`` with

    tan(phi_perp) = -1 / (cos^2(off_nadir) * tan(phi))

A GeoTIFF on a map grid has been orthorectified: the ground plane is drawn to scale,
so right angles stay right angles (off_nadir enters as 0) and only the roof's lean
(``roof_shift_m``) remains.

Formula 2 gives the height from the shadow's width ``W``, measured in the image from
a roof edge along the shadow's direction ``s``. On flat ground the shadow reaches
``h / tan(elevation)`` along ``s`` from the footprint; the roof is shifted from the
footprint by ``h * tan(off_nadir)`` along the lean ``v``, which covers or uncovers part
of the shadow. Measured from an edge whose outward normal is ``n``, along ``s``:

    W = h * (cot(elevation) - tan(off_nadir) * (v . n) / (s . n))

For an edge that faces the shadow squarely (``n = s``) the ratio is ``cos(delta)``,
the cosine of the angle between lean and shadow. The formula is one; its five cases
(:func:`shadow_case` names them) are:

- ``nadir``: no lean, ``h = W * tan(elevation)``;
- ``lean_across``: the lean has (almost) no part across the edge, the same;
- ``lean_away``: the dark wall between roof and shadow adds to the width;
- ``lean_toward``: the roof hides part of the shadow;
- ``hidden``: it hides all of it, and no height comes from the shadow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vcm_aerial.kernel import ACROSS_COS, NADIR_DEG


def unit(azimuth_deg: float) -> np.ndarray:
    """The (east, north) unit vector of an azimuth."""
    a = math.radians(azimuth_deg)
    return np.array([math.sin(a), math.cos(a)])


@dataclass(frozen=True)
class Geometry:
    """The sun and the sensor as the image saw them."""

    sun_azimuth_deg: float
    sun_elevation_deg: float | None  # None: direction known from the image only
    off_nadir_deg: float = 0.0
    view_azimuth_deg: float = 0.0
    orthorectified: bool = True

    @property
    def shadow_azimuth_deg(self) -> float:
        return (self.sun_azimuth_deg + 180.0) % 360.0

    @property
    def lean_azimuth_deg(self) -> float:
        return (self.view_azimuth_deg + 180.0) % 360.0

    def shadow_direction(self) -> np.ndarray:
        return unit(self.shadow_azimuth_deg)

    def lean_direction(self) -> np.ndarray:
        return unit(self.lean_azimuth_deg)

    def roof_shift_m(self, height_m: float) -> np.ndarray:
        """Where a roof at ``height_m`` lies in the image relative to its footprint."""
        return height_m * math.tan(math.radians(self.off_nadir_deg)) * self.lean_direction()

    def foreshortening_deg(self) -> float:
        """The off-nadir angle formula 1 sees: 0 in an orthorectified image."""
        return 0.0 if self.orthorectified else self.off_nadir_deg


def perpendicular_image_angle(line_deg: float, off_nadir_deg: float, view_azimuth_deg: float) -> float:
    """Formula 1: the image angle of the ground perpendicular to a line at ``line_deg``.

    Angles are azimuths in the image (clockwise from the image's north, its top),
    modulo 180 as a line has no sense; the result is in [0, 180).
    """
    cos2 = math.cos(math.radians(off_nadir_deg)) ** 2
    phi = math.radians(line_deg - view_azimuth_deg)  # the line's angle to the view's azimuth
    along, across = math.cos(phi), math.sin(phi)  # image components along and across it
    # The ground direction is (along / cos, across); its perpendicular (-across, along / cos)
    # projects back to (-across * cos, along / cos): scale both by cos to keep it finite.
    perp_along, perp_across = -across * cos2, along
    return (math.degrees(math.atan2(perp_across, perp_along)) + view_azimuth_deg) % 180.0


def lean_ratio(geometry: Geometry, normal: np.ndarray | None = None) -> float:
    """(v . n) / (s . n): the lean's share across the edge, per unit of shadow across it.

    ``normal`` is the edge's outward normal (east, north); None: an edge facing the
    shadow squarely, where the ratio is cos(delta).
    """
    s, v = geometry.shadow_direction(), geometry.lean_direction()
    n = s if normal is None else np.asarray(normal, dtype=np.float64)
    return float(np.dot(v, n) / np.dot(s, n))


def shadow_case(geometry: Geometry, normal: np.ndarray | None = None) -> str:
    """Which of formula 2's five cases the geometry is (see the module's docstring)."""
    if geometry.off_nadir_deg < NADIR_DEG:
        return "nadir"
    ratio = lean_ratio(geometry, normal)
    if abs(ratio) < ACROSS_COS:
        return "lean_across"
    if ratio < 0:
        return "lean_away"
    if visible_shadow_per_metre(geometry, normal) <= 0:
        return "hidden"
    return "lean_toward"


def visible_shadow_per_metre(geometry: Geometry, normal: np.ndarray | None = None) -> float:
    """The visible shadow width per metre of height: formula 2's bracket."""
    if geometry.sun_elevation_deg is None:
        raise ValueError("formula 2 needs the sun's elevation")
    cot_e = 1.0 / math.tan(math.radians(geometry.sun_elevation_deg))
    return cot_e - math.tan(math.radians(geometry.off_nadir_deg)) * lean_ratio(geometry, normal)


def height_from_shadow(width_m: float, geometry: Geometry, normal: np.ndarray | None = None) -> float | None:
    """Formula 2: a building's height from its shadow's visible width; None when hidden
    or when the sun's elevation is unknown."""
    if geometry.sun_elevation_deg is None:
        return None
    per_metre = visible_shadow_per_metre(geometry, normal)
    if per_metre <= 0:
        return None
    return width_m / per_metre


def shadow_width(height_m: float, geometry: Geometry, normal: np.ndarray | None = None) -> float:
    """Formula 2 forwards: the visible shadow width of a building of ``height_m``."""
    return max(height_m * visible_shadow_per_metre(geometry, normal), 0.0)
