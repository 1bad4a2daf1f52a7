"""Turn loose rings into polygons: exteriors with the holes that lie inside them."""

from __future__ import annotations

import collections

import numpy as np
import shapely

from vcm_gis.rings import signed_area


def assemble(rings: list[np.ndarray], counts: collections.Counter, exterior_ccw: bool) -> list[list[np.ndarray]]:
    """Group rings into polygons by winding and containment.

    ``exterior_ccw`` is the format's convention (GeoJSON: True; ESRI shapefile:
    False). A hole-wound ring inside no exterior is taken as a wrongly wound
    exterior and counted as repaired. Every output ring is wound counter-clockwise
    for exteriors and clockwise for holes.
    """
    if len(rings) == 1:  # the common case: no containment tests needed
        ring = rings[0]
        if (signed_area(ring) > 0) != exterior_ccw:
            counts["repaired.winding"] += 1
        return [[ring if signed_area(ring) > 0 else ring[::-1]]]
    shells, holes = [], []
    for ring in rings:
        (shells if (signed_area(ring) > 0) == exterior_ccw else holes).append(ring)
    polygons: list[list[np.ndarray]] = [[s if signed_area(s) > 0 else s[::-1]] for s in shells]
    shapes = [shapely.Polygon(p[0]) for p in polygons]
    for hole in holes:
        probe = shapely.Point(hole.mean(axis=0)) if len(hole) else None
        owner = next((i for i, s in enumerate(shapes) if probe is not None and s.contains(probe)), None)
        if owner is None:
            counts["repaired.winding"] += 1
            polygons.append([hole if signed_area(hole) > 0 else hole[::-1]])
            shapes.append(shapely.Polygon(polygons[-1][0]))
        else:
            polygons[owner].append(hole if signed_area(hole) < 0 else hole[::-1])
    return polygons
