"""GeoPackage feature tables, read with sqlite3 and shapely's WKB parser."""

from __future__ import annotations

import collections
import sqlite3
import struct
from pathlib import Path

import shapely
from pyproj import CRS
from pyproj.exceptions import CRSError

from vcm_core.errors import InputError
from vcm_gis.features import Feature, Layer
from vcm_gis.readers.shapes import polygons_of

_ENVELOPE_BYTES = {0: 0, 1: 32, 2: 48, 3: 48, 4: 64}


def gpkg_geometry(blob: bytes):
    """A shapely geometry from a GeoPackage binary geometry (header + WKB)."""
    if blob is None:
        return None
    if blob[:2] != b"GP":
        raise ValueError("not a GeoPackage geometry blob")
    flags = blob[3]
    if flags & 0b10000:
        return None  # empty geometry
    envelope = _ENVELOPE_BYTES.get((flags >> 1) & 0b111)
    if envelope is None:
        raise ValueError("bad envelope code")
    return shapely.from_wkb(bytes(blob[8 + envelope:]))


def _srs(con: sqlite3.Connection, srs_id: int, path: Path) -> CRS:
    row = con.execute("SELECT organization, organization_coordsys_id, definition FROM gpkg_spatial_ref_sys "
                      "WHERE srs_id = ?", (srs_id,)).fetchone()
    if row is None:
        raise InputError(f"{path}: srs_id {srs_id} is not in gpkg_spatial_ref_sys")
    org, code, definition = row
    try:
        if org and org.upper() == "EPSG":
            return CRS.from_epsg(int(code))
        return CRS.from_wkt(definition)
    except CRSError as exc:
        raise InputError(f"{path}: cannot read srs_id {srs_id}: {exc}") from None


def read_geopackage(path: Path, *, layer: str | None = None, id_field: str | None = None) -> Layer:
    counts: collections.Counter = collections.Counter()
    try:
        con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        tables = con.execute("SELECT c.table_name, g.column_name, g.srs_id, g.geometry_type_name "
                             "FROM gpkg_contents c JOIN gpkg_geometry_columns g ON g.table_name = c.table_name "
                             "WHERE c.data_type = 'features' ORDER BY c.table_name").fetchall()
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{path}: not a readable GeoPackage: {exc}") from None
    try:
        polygonal = [t for t in tables if t[3].upper() in ("POLYGON", "MULTIPOLYGON", "GEOMETRY", "MULTISURFACE")]
        if layer is None:
            preferred = [t for t in polygonal if "build" in t[0].lower()]
            if not (preferred or polygonal):
                raise InputError(f"{path}: no polygon feature table")
            chosen = (preferred or polygonal)[0]
        else:
            chosen = next((t for t in tables if t[0] == layer), None)
            if chosen is None:
                raise InputError(f"{path}: no feature table {layer!r}; tables: {', '.join(t[0] for t in tables)}")
        table, column, srs_id, _ = chosen
        crs = _srs(con, srs_id, path)
        columns = [r[1] for r in con.execute(f'PRAGMA table_info("{table}")')]
        others = [c for c in columns if c != column]
        if id_field is not None and id_field not in columns:
            raise InputError(f"{path}: table {table!r} has no column {id_field!r}")
        select = ", ".join(f'"{c}"' for c in [column, *others])
        features = []
        for i, row in enumerate(con.execute(f'SELECT {select} FROM "{table}"')):  # noqa: S608 - names from the file's own schema
            try:
                geom = gpkg_geometry(row[0])
            except (ValueError, struct.error, shapely.errors.GEOSException) as exc:
                raise InputError(f"{path}: table {table!r} row {i + 1}: bad geometry: {exc}") from None
            attrs = dict(zip(others, row[1:]))
            polygons = polygons_of(geom, counts, winding_rule=False)
            if polygons:
                fid = str(attrs[id_field]) if id_field else str(attrs.get("fid", i + 1))
                features.append(Feature(fid, polygons, attrs))
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{path}: corrupt GeoPackage: {exc}") from None
    finally:
        con.close()
    return Layer(path, "geopackage", crs, features, counts)
