"""ESRI shapefiles through pyshp: .prj read with pyproj, .cpg encoding honoured."""

from __future__ import annotations

import codecs
import collections
import struct
from pathlib import Path

import shapefile
from pyproj import CRS
from pyproj.exceptions import CRSError
from vcm_core.errors import InputError

from vcm_gis.features import Feature, Layer
from vcm_gis.readers.polygons import assemble
from vcm_gis.rings import clean_ring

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


def read_dbf_table(path: Path) -> tuple[list[str], list[list]]:
    """Field names and rows of a stand-alone .dbf attribute table."""
    try:
        with shapefile.Reader(dbf=open(path, "rb"), encoding=read_encoding(path)) as r:  # noqa: SIM115
            names = [f[0] for f in r.fields[1:]]
            return names, [[_value(v) for v in rec] for rec in r.iterRecords()]
    except (shapefile.ShapefileException, struct.error, UnicodeDecodeError, ValueError) as exc:
        raise InputError(f"{path}: cannot read the attribute table: {exc}") from None


def read_shapefile(path: Path, *, id_field: str | None = None, crs: str | None = None) -> Layer:
    counts: collections.Counter = collections.Counter()
    layer_crs = read_crs(path, crs)
    encoding = read_encoding(path)
    features: list[Feature] = []
    try:
        reader = shapefile.Reader(str(path), encoding=encoding)
    except (shapefile.ShapefileException, struct.error, OSError, ValueError) as exc:
        raise InputError(f"{path}: corrupt or truncated shapefile (cannot open it: {exc})") from None
    with reader:
        if reader.shapeType not in _POLYGON_TYPES:
            raise InputError(f"{path}: holds {reader.shapeTypeName} shapes; building footprints "
                             "need a polygon shapefile")
        names = [f[0] for f in reader.fields[1:]]
        if id_field is not None and id_field not in names:
            raise InputError(f"{path}: no field {id_field!r} for id_field; fields: {', '.join(names)}")
        try:
            n_records = len(reader)
            n_shapes = reader.numShapes if reader.numShapes is not None else n_records
            if n_shapes != n_records:
                raise InputError(f"{path}: {n_shapes} shapes but {n_records} attribute records; "
                                 "the .shp, .shx and .dbf do not belong together")
            for i, rec in enumerate(reader.iterShapeRecords()):
                shape = rec.shape
                if shape.shapeType == shapefile.NULL:
                    counts["skipped.null_shape"] += 1
                    continue
                pts = shape.points
                parts = list(shape.parts) + [len(pts)]
                rings = []
                for a, b in zip(parts[:-1], parts[1:]):
                    ring = clean_ring(pts[a:b], counts)
                    if ring is not None:
                        rings.append(ring)
                if not rings:
                    continue
                attrs = {k: _value(v) for k, v in zip(names, rec.record)}
                fid = str(attrs[id_field]) if id_field else str(i)
                features.append(Feature(fid, assemble(rings, counts, exterior_ccw=False), attrs))
        except InputError:
            raise
        except (shapefile.ShapefileException, struct.error, IndexError, ValueError, UnicodeDecodeError) as exc:
            raise InputError(f"{path}: corrupt or truncated shapefile ({type(exc).__name__}: {exc})") from None
    return Layer(path, "shapefile", layer_crs, features, counts)
