"""The roof pipeline's geometric kernel: named tolerances, and the predicates built on them.

The geometry modules (``skeleton``, ``shapes``, ``solid``) decide "the same point" here,
so the tolerance has one name and one meaning. Compiled by mypyc with them (see
``COMPILED``), so the predicates cost a C call on unboxed floats.
"""

from __future__ import annotations

from typing import Final

#: Two points closer than this in every coordinate are one place, in metres: a
#: nanometre, so that float rounding makes no second point, and no real corner is
#: ever that close to another.
SAME_PLACE_M: Final = 1e-9


def same_place_xy(ax: float, ay: float, bx: float, by: float) -> bool:
    """Whether (ax, ay) and (bx, by) are one place (:data:`SAME_PLACE_M`)."""
    return abs(ax - bx) < SAME_PLACE_M and abs(ay - by) < SAME_PLACE_M


def same_place(ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> bool:
    """Whether (ax, ay, az) and (bx, by, bz) are one place (:data:`SAME_PLACE_M`)."""
    return abs(ax - bx) < SAME_PLACE_M and abs(ay - by) < SAME_PLACE_M and abs(az - bz) < SAME_PLACE_M
