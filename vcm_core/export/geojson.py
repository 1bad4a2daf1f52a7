"""Footprints to GeoJSON (RFC 7946): exteriors counter-clockwise, holes clockwise, WGS 84."""

from __future__ import annotations

from typing import Any

import numpy as np

from vcm_core.geometry.extrude import wound
from vcm_core.scene import Scene

#: Node attributes too bulky or nested for a GeoJSON property table.
LEFT_OUT = frozenset({"attributes"})


def _ring(lon: np.ndarray, lat: np.ndarray, exterior: bool, digits: int) -> list[list[float]]:
    ring = wound(np.column_stack([lon, lat]), exterior=exterior)
    points = [[round(float(x), digits), round(float(y), digits)] for x, y in ring]
    return points + [points[0]]


def _properties(node) -> dict[str, Any]:
    props: dict[str, Any] = {"name": node.name, "kind": node.kind}
    for key, value in node.metadata.items():
        if key in LEFT_OUT:
            continue
        if isinstance(value, (np.floating, np.integer)):
            value = value.item()
        props[key] = value
    base = float(node.translation[2])
    if base:
        props["base_m"] = round(base, 3)
    return props


def feature_collection(scene: Scene, kinds: set[str], digits: int) -> dict[str, Any]:
    """One Feature per node of ``kinds`` with a footprint (ENU rings, as nodes keep them)."""
    assert scene.frame is not None
    features = []
    for node in scene.nodes:
        if node.kind not in kinds or not node.footprint:
            continue
        polygons = []
        for polygon in node.footprint:
            rings = []
            for k, ring in enumerate(polygon):
                xy = np.asarray(ring, dtype=np.float64)
                lon, lat = scene.frame.local_to_lonlat(xy[:, 0], xy[:, 1])
                rings.append(_ring(np.asarray(lon), np.asarray(lat), k == 0, digits))
            polygons.append(rings)
        geometry = ({"type": "Polygon", "coordinates": polygons[0]} if len(polygons) == 1
                    else {"type": "MultiPolygon", "coordinates": polygons})
        features.append({"type": "Feature", "id": node.name, "geometry": geometry,
                         "properties": _properties(node)})
    return {"type": "FeatureCollection", "features": features}
