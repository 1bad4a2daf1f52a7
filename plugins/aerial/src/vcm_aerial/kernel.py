"""Named tolerances and sizes of the rooftop detector, in one place.

Lengths are in metres on the ground and turned into pixels by the image's ground
sampling distance, so one setting serves a 0.3 m and a 1 m image alike.
"""

from __future__ import annotations

#: Two segments are parallel within this angle (degrees).
PARALLEL_DEG = 8.0
#: Below this off-nadir angle (degrees) an image counts as nadir (formula 2's first case).
NADIR_DEG = 1.0
#: The roof's lean counts as across the shadow when |cos| of their angle is below this.
ACROSS_COS = 0.1

#: Shortest line segment kept, in metres.
MIN_SEGMENT_M = 5.0
#: A roof hypothesis's sides, in metres: narrowest and widest.
MIN_ROOF_SIDE_M = 4.0
MAX_ROOF_SIDE_M = 45.0

#: The band beside a roof where its shadow is looked for, in metres.
SHADOW_BAND_M = 2.0
#: Shadows are at most this long (metres): a 60 m building under a 20 degree sun.
MAX_SHADOW_M = 160.0
#: A shadow run must start within this distance of the roof's edge, in metres.
SHADOW_START_M = 1.5
#: A shadow width is unreliable when its samples spread (interquartile range over
#: median) more than this, or when fewer than this share of them found a shadow.
SHADOW_SPREAD = 0.175
SHADOW_FOUND_SHARE = 0.5
#: Ground under a shadow counts as uneven above this slope (rise over run).
UNEVEN_SLOPE = 0.05

#: The tallest building looked for (metres): it bounds the walls an off-nadir view shows.
MAX_BUILDING_M = 60.0

#: Hypotheses overlapping an accepted one by more than this IoU are dropped.
SELECTION_IOU = 0.25
#: A hypothesis mostly inside an accepted one (this share of its area) is dropped,
#: unless it joins it into an L or composite roof.
SELECTION_INSIDE = 0.6
#: ... or this share, where it lies at another orientation (a rival reading of the same edges).
SELECTION_INSIDE_ACROSS = 0.2
#: Accepted roofs join into one composite where they overlap or touch within this
#: distance (metres) and their orientations agree within PARALLEL_DEG.
JOIN_GAP_M = 1.0
