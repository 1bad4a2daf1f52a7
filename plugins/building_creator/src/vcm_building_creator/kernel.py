"""The roof pipeline's geometric kernel: named tolerances, and the predicates built on them.

The geometry modules (``skeleton``, ``shapes``, ``solid``) take every tolerance from
here, so each has one name and one meaning; nothing else in them is a raw epsilon.
Lengths are in metres, and so are wavefront times (the skeleton's edges move at unit
speed). Compiled by mypyc with those modules (see ``COMPILED``): the ``Final``
constants are inlined and the predicates are C calls on unboxed floats.
"""

from __future__ import annotations

import math
from typing import Final

#: Two points closer than this in every coordinate are one place, and a length or a
#: wavefront time this small is none: a nanometre, so that float rounding makes no
#: second point, and no real corner is ever that close to another.
SAME_PLACE_M: Final = 1e-9

#: :data:`SAME_PLACE_M` as decimal places, for keying a coordinate by its rounded value.
SAME_PLACE_DIGITS: Final = 9

#: Skeleton events whose times differ by less than this are a tie (the first found
#: wins), and a direction shorter than this has none.
TIE_M: Final = 1e-12

#: A rate with no unit below which it is none: the sine of the angle at a corner (not a
#: turn), the speed at which a wavefront edge shrinks or a reflex corner nears an edge.
NEGLIGIBLE: Final = 1e-9

#: Unit edge normals whose cross product is below this are parallel: the edges run on
#: in one line. Also the relative size of the cross product of collinear sides (see
#: :func:`collinear`).
PARALLEL_SINE: Final = 1e-12

#: Edges this close to antiparallel (the sine of the angle between their normals) meet
#: at a ridge's end: a skeleton vertex between them stays put (``skeleton._Polygon.steer``).
#: A wedge this thin is 0.01 mm wide 100 m from its tip. (Not ``Final``: a test lowers it
#: to rounding level to show that the roof's closure check catches what then goes wrong.)
ANTIPARALLEL_SINE = 1e-7

#: A wavefront whose area (relative to its extent) or whose spread off its longest
#: line is below this has collapsed onto a ridge.
COLLAPSED_M: Final = 1e-7

#: Skeleton nodes closer than this are one node: near-simultaneous events may end arcs
#: up to about a millimetre apart where one node is meant.
SKELETON_SNAP_M: Final = 1e-3

#: Twice a triangle's area (m²) below which it is a sliver: a face normal this short has
#: no direction, and a face whose corners turn back by less is still convex.
SLIVER_M2: Final = 1e-12

#: Twice a triangle's area (m²) below which it has none at all and is left out.
NO_AREA_M2: Final = 1e-14

#: Twice a triangle's area (m²) below which a polygon's corner is flat: no ear to clip,
#: no apex a star-shaped footprint's edges can see.
FLAT_CORNER_M2: Final = 1e-9

#: Sides whose dot product is below this share of a side's squared length are square to
#: each other (a rectangle's corners).
RIGHT_ANGLE_COS: Final = 1e-6

#: A roof or a storey lower than this (metres) has no height.
NO_HEIGHT_M: Final = 1e-6

#: A ring whose last point is this close to its first (relative, and in metres) repeats
#: it, as closed GIS rings do.
RING_CLOSES_REL: Final = 1e-5
RING_CLOSES_M: Final = 1e-8

#: Squared lengths within this share of a limit's square are settled by ``math.hypot``;
#: outside the band the squares alone tell, rounding being far smaller (speed: the
#: hypot band, ``docs/speed.md``).
_HYPOT_BAND: Final = 1e-6


def same_place_xy(ax: float, ay: float, bx: float, by: float) -> bool:
    """Whether (ax, ay) and (bx, by) are one place (:data:`SAME_PLACE_M`)."""
    return abs(ax - bx) < SAME_PLACE_M and abs(ay - by) < SAME_PLACE_M


def same_place(ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> bool:
    """Whether (ax, ay, az) and (bx, by, bz) are one place (:data:`SAME_PLACE_M`)."""
    return abs(ax - bx) < SAME_PLACE_M and abs(ay - by) < SAME_PLACE_M and abs(az - bz) < SAME_PLACE_M


def repeats_first(first: tuple[float, float], last: tuple[float, float]) -> bool:
    """Whether a ring's ``last`` point repeats its ``first`` (:data:`RING_CLOSES_REL`)."""
    return math.isclose(first[0], last[0], rel_tol=RING_CLOSES_REL, abs_tol=RING_CLOSES_M) and \
        math.isclose(first[1], last[1], rel_tol=RING_CLOSES_REL, abs_tol=RING_CLOSES_M)


def shorter_than(dx: float, dy: float, limit: float) -> bool:
    """``math.hypot(dx, dy) < limit``, to the bit (speed: the hypot band)."""
    d2, l2 = dx * dx + dy * dy, limit * limit
    if d2 < l2 * (1.0 - _HYPOT_BAND):
        return True
    if d2 > l2 * (1.0 + _HYPOT_BAND):
        return False
    return math.hypot(dx, dy) < limit


def longer_than(dx: float, dy: float, limit: float) -> bool:
    """``math.hypot(dx, dy) > limit``, to the bit (speed: the hypot band)."""
    d2, l2 = dx * dx + dy * dy, limit * limit
    if d2 > l2 * (1.0 + _HYPOT_BAND):
        return True
    if d2 < l2 * (1.0 - _HYPOT_BAND):
        return False
    return math.hypot(dx, dy) > limit


def collinear(ux: float, uy: float, vx: float, vy: float) -> bool:
    """Whether sides u and v lie along one line (either way): their cross product is below
    :data:`PARALLEL_SINE` times the larger of 1 m² and the product of their lengths
    (speed: the hypot band)."""
    cross = abs(ux * vy - uy * vx)
    rough = PARALLEL_SINE * max(1.0, math.sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy)))
    if cross > rough * (1.0 + _HYPOT_BAND):
        return False
    if cross < rough * (1.0 - _HYPOT_BAND):
        return True
    return cross < PARALLEL_SINE * max(1.0, math.hypot(ux, uy) * math.hypot(vx, vy))


def cross3(ux: float, uy: float, uz: float, vx: float, vy: float, vz: float) -> tuple[float, float, float]:
    """The cross product u × v."""
    return uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx


def twice_area(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    """Twice the signed area of triangle abc: positive where it turns left (counter-clockwise)."""
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
