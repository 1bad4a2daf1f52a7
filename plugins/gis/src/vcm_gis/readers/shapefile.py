"""ESRI shapefiles through pyshp: .prj read with pyproj, .cpg encoding honoured."""

from __future__ import annotations

import codecs
import collections
import contextlib
import struct
import warnings
from pathlib import Path

import numpy as np
import shapefile
from pyproj import CRS
from pyproj.exceptions import CRSError

from vcm_core.errors import InputError
from vcm_gis.features import Feature, Layer
from vcm_gis.readers.polygons import assemble
from vcm_gis.readers.shp_geometry import ShpFormatError, read_polygons
from vcm_gis.rings import clean_rings, ring_areas

_POLYGON_TYPES = {shapefile.POLYGON, shapefile.POLYGONZ, shapefile.POLYGONM}
_CPG_ALIASES = {"ansi 1252": "cp1252", "1252": "cp1252", "utf8": "utf-8", "88591": "latin-1",
                "8859_1": "latin-1", "iso 88591": "latin-1"}


def read_encoding(path: Path) -> str:
    """The .dbf text encoding named by the .cpg beside ``path`` (UTF-8 when absent)."""
    cpg = path.with_suffix(".cpg")
    if not cpg.exists():
        return "utf-8"
    name = cpg.read_text(encoding="ascii", errors="replace").strip()
    name = _CPG_ALIASES.get(name.lower(), name)
    try:
        return codecs.lookup(name).name
    except LookupError:
        raise InputError(f"{cpg}: unknown code page {name!r}") from None


def read_crs(path: Path, override: str | None) -> CRS:
    if override:
        try:
            return CRS.from_user_input(override)
        except CRSError as exc:
            raise InputError(f"{path}: bad crs option {override!r}: {exc}") from None
    prj = path.with_suffix(".prj")
    if not prj.exists():
        raise InputError(f"{path}: no .prj file beside it, so its coordinate system is unknown; "
                         "give the step's crs option (e.g. EPSG:27700)")
    try:
        return CRS.from_wkt(prj.read_text(encoding="utf-8", errors="replace"))
    except CRSError as exc:
        raise InputError(f"{prj}: cannot read the coordinate system: {exc}") from None


def _value(v):
    if isinstance(v, bytes):
        return v.decode("latin-1")
    if hasattr(v, "isoformat"):
        return v.isoformat()
    return v


def release_reader_caches() -> None:
    """Let closed pyshp readers go.

    pyshp 3 caches some of its readers' methods with ``functools.cache``, whose cache
    holds every reader it has seen, with its sub-readers and record caches, for the
    life of the process: a tiled run's worker, reading a shapefile for each of
    thousands of tiles, would grow without end. The caches are emptied once a read is
    done (they only save work within one reader's life).
    """
    for cls in vars(shapefile).values():
        if isinstance(cls, type) and cls.__module__ == shapefile.__name__:
            for attr in vars(cls).values():
                if callable(getattr(attr, "cache_clear", None)) and hasattr(attr, "__wrapped__"):
                    attr.cache_clear()


def read_dbf_table(path: Path) -> tuple[list[str], list[list]]:
    """Field names and rows of a stand-alone .dbf attribute table."""
    try:
        with shapefile.Reader(dbf=open(path, "rb"), encoding=read_encoding(path)) as r, \
                contextlib.ExitStack() as release:  # noqa: SIM115
            release.callback(release_reader_caches)
            names = [f[0] for f in r.fields[1:]]
            return names, [[_value(v) for v in rec] for rec in r.iterRecords()]
    except (shapefile.ShapefileException, struct.error, UnicodeDecodeError, ValueError) as exc:
        raise InputError(f"{path}: cannot read the attribute table: {exc}") from None


#: Bytes in a .shp file's header: a shorter file is empty or cut off.
SHP_HEADER_BYTES = 100


def sidecar(path: Path, suffix: str) -> Path | None:
    """The file beside ``path`` with ``suffix``, in either case (``.dbf`` or ``.DBF``)."""
    for candidate in (path.with_suffix(suffix), path.with_suffix(suffix.upper())):
        if candidate.exists():
            return candidate
    return None


def check_parts(path: Path) -> None:
    """A shapefile's own parts, before anything is read: a header, and the .dbf beside it."""
    size = path.stat().st_size
    if size < SHP_HEADER_BYTES:
        raise InputError(f"{path}: empty or cut off ({size} bytes; a shapefile's header alone is "
                         f"{SHP_HEADER_BYTES})")
    if sidecar(path, ".dbf") is None:
        raise InputError(f"{path}: no {path.with_suffix('.dbf').name} beside it; a shapefile is the "
                         ".shp with its .dbf (attributes) and .shx, and buildings need the attributes")


def read_shapefile(path: Path, *, id_field: str | None = None, crs: str | None = None,
                   records: np.ndarray | None = None) -> Layer:
    """The footprints of ``path``, or of its record numbers ``records`` only (a tiled
    run's tile): those are located through the .shx and read alone, shapes and attributes."""
    counts: collections.Counter = collections.Counter()
    check_parts(path)
    layer_crs = read_crs(path, crs)
    encoding = read_encoding(path)
    try:
        with warnings.catch_warnings():
            # pyshp also reads the .cpg and warns when our (normalised) name is spelt
            # differently from the file's; both name the same codec.
            warnings.filterwarnings("ignore", message="Specified encoding", category=UserWarning)
            reader = shapefile.Reader(str(path), encoding=encoding)
    except (shapefile.ShapefileException, struct.error, OSError, ValueError) as exc:
        raise InputError(f"{path}: corrupt or truncated shapefile (cannot open it: {exc})") from None
    with reader, contextlib.ExitStack() as release:
        release.callback(release_reader_caches)
        if reader.shapeType not in _POLYGON_TYPES:
            raise InputError(f"{path}: holds {reader.shapeTypeName} shapes; building footprints "
                             "need a polygon shapefile")
        names = [f[0] for f in reader.fields[1:]]
        if id_field is not None and id_field not in names:
            raise InputError(f"{path}: no field {id_field!r} for id_field; fields: {', '.join(names)}")
        try:
            coords, ring_offsets, record_rings, null = read_polygons(path, records)
            if records is None:
                rows = [[_value(v) for v in rec] for rec in reader.iterRecords()]
                numbers = np.arange(len(rows))
            else:
                rows = [[_value(v) for v in reader.record(int(i))] for i in records]
                numbers = np.asarray(records, dtype=np.int64)
        except (ShpFormatError, shapefile.ShapefileException, struct.error, IndexError, ValueError,
                UnicodeDecodeError, OSError) as exc:
            raise InputError(f"{path}: corrupt or truncated shapefile ({type(exc).__name__}: {exc})") from None
    if records is None and len(rows) != len(null):
        raise InputError(f"{path}: {len(null)} shapes but {len(rows)} attribute records; "
                         "the .shp, .shx and .dbf do not belong together")
    counts["skipped.null_shape"] += int(null.sum())
    if not counts["skipped.null_shape"]:
        del counts["skipped.null_shape"]
    features = _features(path, coords, ring_offsets, record_rings, rows, numbers, names, id_field, counts)
    return Layer(path, "shapefile", layer_crs, features, counts)


def _features(path, coords, ring_offsets, record_rings, rows, numbers, names, id_field, counts) -> list[Feature]:
    n_records = len(rows)
    coords, ring_offsets, kept = clean_rings(coords, ring_offsets, counts)
    ring_record = np.repeat(np.arange(n_records), np.diff(record_rings))[kept]
    areas = ring_areas(coords, ring_offsets)
    per_record = np.bincount(ring_record, minlength=n_records)
    single = per_record[ring_record] == 1
    # Shapefile exteriors run clockwise: a lone counter-clockwise ring is wrongly wound.
    counts["repaired.winding"] += int((single & (areas > 0)).sum())
    if not counts["repaired.winding"]:
        del counts["repaired.winding"]
    # Lone rings become counter-clockwise, in one gather.
    sizes = np.diff(ring_offsets)
    ring_of_point = np.repeat(np.arange(len(sizes)), sizes)
    flip = (single & (areas < 0))[ring_of_point]
    p = np.arange(len(coords))
    first, last = ring_offsets[:-1][ring_of_point], ring_offsets[1:][ring_of_point] - 1
    coords = coords[np.where(flip, first + last - p, p)]

    id_col = names.index(id_field) if id_field else None
    ring_start = np.searchsorted(ring_record, np.arange(n_records))
    features: list[Feature] = []
    for i in np.flatnonzero(per_record):
        r0 = int(ring_start[i])
        k = int(per_record[i])
        rings = [coords[ring_offsets[r]:ring_offsets[r + 1]] for r in range(r0, r0 + k)]
        polygons = [rings] if k == 1 else assemble(rings, counts, exterior_ccw=False)
        rec = rows[i]
        attrs = dict(zip(names, rec))
        number = int(numbers[i])
        fid = str(rec[id_col]) if id_col is not None else str(number)
        features.append(Feature(fid, polygons, attrs, record=number))
    return features
