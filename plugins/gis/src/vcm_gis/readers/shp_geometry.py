"""Polygon geometry of a whole .shp in a few numpy passes, located through its .shx.

pyshp reads records one Python object at a time (about 30 µs each); a city of
100,000 footprints is read here in well under a second. The file layout is the
ESRI Shapefile Technical Description (1998): big-endian file and record headers,
little-endian record contents.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

POLYGON_TYPES = (5, 15, 25)  # Polygon, PolygonZ, PolygonM


class ShpFormatError(ValueError):
    """The .shp or .shx is truncated or inconsistent."""


def _take(data: np.ndarray, offsets: np.ndarray, dtype: str) -> np.ndarray:
    """Read one value of ``dtype`` at each byte offset."""
    size = np.dtype(dtype).itemsize
    if len(offsets) and int(offsets.max()) + size > len(data):
        raise ShpFormatError("record runs past the end of the file")
    idx = offsets[:, None] + np.arange(size)
    return data[idx].copy().view(dtype).reshape(-1)


def _index(shp: Path) -> tuple[np.ndarray, np.ndarray]:
    """The .shp's bytes and its .shx's (offset, length) entries, both mapped rather than
    read: a reader of a few records touches only their pages."""
    shx = shp.with_suffix(".shx")
    if not shx.exists():
        shx = shp.with_suffix(".SHX")
    if shp.stat().st_size < 100 or shx.stat().st_size < 100:
        raise ShpFormatError("file shorter than its 100-byte header")
    data = np.memmap(shp, dtype=np.uint8, mode="r")
    declared = int(np.frombuffer(data[24:28].tobytes(), ">i4")[0]) * 2
    if declared > len(data):
        raise ShpFormatError(f"header declares {declared} bytes but the file has {len(data)}")
    n_entries = (shx.stat().st_size - 100) // 8
    if not n_entries:
        return data, np.zeros((0, 2), dtype=">i4")
    return data, np.memmap(shx, dtype=">i4", mode="r", offset=100, shape=(n_entries, 2))


def record_count(shp: Path) -> int:
    """How many records the .shx indexes."""
    return len(_index(shp)[1])


def record_boxes(shp: Path) -> np.ndarray:
    """Every record's bounding box from its header, (n, 4) as xmin, ymin, xmax, ymax in
    the file's CRS; NaN for a Null shape. The planner of a tiled run indexes with it."""
    data, entries = _index(shp)
    starts = entries[:, 0].astype(np.int64) * 2 + 8
    if len(starts) and int(starts.max()) + 36 > len(data):
        raise ShpFormatError("the .shx points past the end of the .shp")
    boxes = _take(data, np.repeat(starts + 4, 4) + np.tile(np.arange(4) * 8, len(starts)), "<f8").reshape(-1, 4)
    boxes[_take(data, starts, "<i4") == 0] = np.nan
    return boxes


def read_polygons(shp: Path, records: np.ndarray | None = None
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Return (coords, ring_offsets, record_ring_offsets, null) for every record, or for
    the record numbers ``records`` only (in their order).

    Record ``i`` (the ``i``-th returned) owns rings ``record_ring_offsets[i]:record_ring_offsets[i+1]``;
    ``null[i]`` marks a Null shape (no rings). Rings keep the file's closing point.
    """
    data, entries = _index(shp)
    if records is not None:
        if len(records) and (int(np.max(records)) >= len(entries) or int(np.min(records)) < 0):
            raise ShpFormatError(f"record {int(np.max(records))} asked for, but the .shx holds {len(entries)}")
        entries = entries[np.asarray(records, dtype=np.int64)]
    entries = np.asarray(entries)
    starts = entries[:, 0].astype(np.int64) * 2 + 8  # record contents, past the record header
    lengths = entries[:, 1].astype(np.int64) * 2
    if len(starts) and int((starts + lengths).max()) > len(data):
        raise ShpFormatError("the .shx points past the end of the .shp")
    shape_type = _take(data, starts, "<i4")
    null = shape_type == 0
    bad = ~null & ~np.isin(shape_type, POLYGON_TYPES)
    if bad.any():
        raise ShpFormatError(f"record {int(np.flatnonzero(bad)[0])} has shape type {int(shape_type[bad][0])}")
    live = starts[~null]
    n_parts = np.zeros(len(starts), dtype=np.int64)
    n_points = np.zeros(len(starts), dtype=np.int64)
    n_parts[~null] = _take(data, live + 36, "<i4")
    n_points[~null] = _take(data, live + 40, "<i4")
    if (n_parts < 0).any() or (n_points < 0).any():
        raise ShpFormatError("negative part or point count")
    need = 44 + 4 * n_parts + 16 * n_points
    if (need[~null] > lengths[~null]).any():
        raise ShpFormatError("a record is shorter than its part and point counts say")
    # Part starts (point indices within each record).
    rec_of_part = np.repeat(np.arange(len(starts)), n_parts)
    part_rank = np.arange(len(rec_of_part)) - np.repeat(np.cumsum(n_parts) - n_parts, n_parts)
    part_first = _take(data, starts[rec_of_part] + 44 + 4 * part_rank, "<i4").astype(np.int64)
    # Points: each record's block of (x, y) doubles, gathered at once.
    point_base = starts + 44 + 4 * n_parts
    rec_of_point = np.repeat(np.arange(len(starts)), n_points)
    point_rank = np.arange(len(rec_of_point)) - np.repeat(np.cumsum(n_points) - n_points, n_points)
    byte = point_base[rec_of_point] + 16 * point_rank
    idx = byte[:, None] + np.arange(16)
    coords = data[idx].copy().view("<f8").reshape(-1, 2) if len(idx) else np.zeros((0, 2))
    # Ring offsets into coords: record start + part first index, then each record's end.
    rec_point_start = np.cumsum(n_points) - n_points
    ring_starts = rec_point_start[rec_of_part] + part_first
    if len(part_first):
        ends_in_rec = np.append(part_first[1:], 0)
        last = np.append(rec_of_part[1:] != rec_of_part[:-1], True)
        ends_in_rec[last] = n_points[rec_of_part[last]]
        if (ends_in_rec <= part_first).any() or (part_first < 0).any():
            raise ShpFormatError("part indices out of order")
    ring_offsets = np.append(ring_starts, len(coords)).astype(np.int64)
    record_ring_offsets = np.concatenate([[0], np.cumsum(n_parts)]).astype(np.int64)
    return coords, ring_offsets, record_ring_offsets, null
