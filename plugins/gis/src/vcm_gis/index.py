"""Where each footprint of a source lies, without building anything: the index a tiled
run plans its tiles with (vcm-tiles).

Each feature is known by its :attr:`~vcm_gis.features.Feature.record` number and
placed by the centre of its bounding box in the source's own CRS, in WGS 84: the
point that decides which tile owns it. A shapefile's boxes come from its record
headers, located through the .shx, and a GeoPackage's from its R-tree, so a region of
a million footprints is indexed without reading one; the other formats are read once,
whole.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pyproj import CRS, Transformer

from vcm_core.errors import InputError
from vcm_core.geo import WGS84


@dataclass(frozen=True)
class SourceIndex:
    """One source's features: record numbers, WGS 84 boxes and owner points."""

    path: Path
    records: np.ndarray  # (n,) int64
    boxes: np.ndarray  # (n, 4) west, south, east, north in degrees
    points: np.ndarray  # (n, 2) lon, lat of each bounding box's centre in the source CRS


def index_source(path: Path, *, layer: str | None = None, id_field: str | None = None,
                 crs: str | None = None) -> SourceIndex:
    """The :class:`SourceIndex` of a building source, as ``gis.buildings`` reads it."""
    from vcm_gis.readers import read_source, source_kind
    from vcm_gis.readers.geopackage import rtree_boxes

    if source_kind(path) == "shapefile":
        from vcm_gis.readers.shapefile import check_parts, read_crs
        from vcm_gis.readers.shp_geometry import ShpFormatError, record_boxes

        check_parts(path)
        source_crs = read_crs(path, crs)
        try:
            boxes = record_boxes(path)
        except (ShpFormatError, OSError) as exc:
            raise InputError(f"{path}: corrupt or truncated shapefile ({exc})") from None
        records = np.flatnonzero(np.isfinite(boxes).all(axis=1))
        boxes = boxes[records]
    elif source_kind(path) == "geopackage" and (found := rtree_boxes(path, layer)) is not None:
        records, boxes, source_crs = found
    else:
        whole = read_source(path, layer=layer, id_field=id_field, crs=crs)
        source_crs = whole.crs
        records = np.array([f.record for f in whole.features], dtype=np.int64)
        boxes = np.array([_extent(f.polygons) for f in whole.features], dtype=np.float64).reshape(-1, 4)
    return SourceIndex(path, records, *_to_wgs84(source_crs, boxes))


def _extent(polygons: list[list[np.ndarray]]) -> tuple[float, float, float, float]:
    outer = np.concatenate([rings[0] for rings in polygons])
    lo, hi = outer.min(axis=0), outer.max(axis=0)
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


def _to_wgs84(crs: CRS, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Boxes in ``crs`` as WGS 84 boxes (over their four corners) and their centres."""
    t = Transformer.from_crs(crs, WGS84, always_xy=True)
    xs = boxes[:, [0, 2, 2, 0]]
    ys = boxes[:, [1, 1, 3, 3]]
    lon, lat = t.transform(xs.reshape(-1), ys.reshape(-1))
    lon, lat = np.asarray(lon).reshape(-1, 4), np.asarray(lat).reshape(-1, 4)
    cx, cy = t.transform((boxes[:, 0] + boxes[:, 2]) / 2.0, (boxes[:, 1] + boxes[:, 3]) / 2.0)
    out = np.column_stack([lon.min(axis=1), lat.min(axis=1), lon.max(axis=1), lat.max(axis=1)])
    points = np.column_stack([np.asarray(cx), np.asarray(cy)])
    if len(points) and not np.isfinite(points).all():
        raise InputError(f"some footprints cannot be placed on Earth from {crs.name}; is the CRS right?")
    return out, points
