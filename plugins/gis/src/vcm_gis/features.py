"""What every reader returns: features with polygon rings in their source CRS."""

from __future__ import annotations

import collections
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pyproj import CRS


@dataclass
class Feature:
    """One building (or building part) as read from a source.

    ``polygons`` is a list of polygons, each a list of rings, exterior first; every
    ring is an (k, 2) array of x, y (easting, northing or lon, lat) without the closing
    repeat. ``role`` is ``"building"`` for an outline, ``"part"`` for a
    ``building:part``. ``record`` numbers it in its source: a shapefile's record
    number, a GeoPackage row's primary key, an OSM way's id times two (a relation's
    plus one), a GeoJSON feature's place in the file (a tiled run's plan names the
    features of each tile by it).
    """

    id: str
    polygons: list[list[np.ndarray]]
    attributes: dict[str, Any]
    role: str = "building"
    record: int = -1


@dataclass
class Layer:
    """A source's features, their CRS and what the reader had to fix or drop."""

    path: Path
    kind: str  # shapefile, geopackage, geojson, osm
    crs: CRS
    features: list[Feature]
    counts: collections.Counter = field(default_factory=collections.Counter)
    attribution: str | None = None
