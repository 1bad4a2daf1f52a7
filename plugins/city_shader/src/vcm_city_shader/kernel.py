"""The City Shader's named tolerances, light and material-ID ranges, in one place."""

from __future__ import annotations

#: Corners closer than 10^-WELD_DIGITS metres are one corner when edges are found.
WELD_DIGITS = 4
#: Faces whose normals' upward part is above this are roofs or ground (for stroke
#: directions and facets); below, walls.
LEVEL_SLOPE = 0.98
#: Two faces are in one flat facet when their normals agree to this (rounded
#: components) and their planes lie within this distance.
FACET_NORMAL_DIGITS = 3
FACET_PLANE_M = 0.01
#: The light styles are shaded by when the scene's sun is below the horizon.
KEY_LIGHT_AZIMUTH_DEG, KEY_LIGHT_ELEVATION_DEG = 210.0, 40.0

#: Material IDs the styles add. A styled copy of material m is ``BASE + m`` (cel), or
#: ``HATCH_BASE + m * HATCH_STRIDE + tone``; watercolour has one per pigment.
OUTLINE_MATERIAL = 9_990
LINE_MATERIAL = 9_991
PAPER_MATERIAL = 9_992
CEL_BASE = 10_000
HATCH_BASE = 20_000
HATCH_STRIDE = 16
WATERCOLOUR_BASE = 30_000
