"""GeoPackage feature tables, read with sqlite3 and shapely's WKB parser."""

from __future__ import annotations

import collections
import json
import sqlite3
import struct
from pathlib import Path

import numpy as np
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


def _open(path: Path) -> sqlite3.Connection:
    try:
        return sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{path}: not a readable GeoPackage: {exc}") from None


def _choose_table(con: sqlite3.Connection, path: Path, layer: str | None) -> tuple[str, str, CRS]:
    """The feature table to read (``layer``, else the first whose name says buildings,
    else the first polygon table), its geometry column and its CRS."""
    try:
        tables = con.execute("SELECT c.table_name, g.column_name, g.srs_id, g.geometry_type_name "
                             "FROM gpkg_contents c JOIN gpkg_geometry_columns g ON g.table_name = c.table_name "
                             "WHERE c.data_type = 'features' ORDER BY c.table_name").fetchall()
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{path}: not a readable GeoPackage: {exc}") from None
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
    return table, column, _srs(con, srs_id, path)


def _primary_key(con: sqlite3.Connection, table: str) -> str | None:
    keys = [r[1] for r in con.execute(f'PRAGMA table_info("{table}")') if r[5]]
    return keys[0] if len(keys) == 1 else None


def read_geopackage(path: Path, *, layer: str | None = None, id_field: str | None = None,
                    records: np.ndarray | None = None) -> Layer:
    """The footprints of a feature table, each numbered (:attr:`Feature.record`) by its
    primary key; with ``records``, only the rows of those keys are read."""
    counts: collections.Counter = collections.Counter()
    con = _open(path)
    try:
        table, column, crs = _choose_table(con, path, layer)
        columns = [r[1] for r in con.execute(f'PRAGMA table_info("{table}")')]
        key = _primary_key(con, table)
        others = [c for c in columns if c != column]
        if id_field is not None and id_field not in columns:
            raise InputError(f"{path}: table {table!r} has no column {id_field!r}")
        select = ", ".join(f'"{c}"' for c in [column, *others])
        key_expr = f'"{key}"' if key else "rowid"
        query = f'SELECT {key_expr}, {select} FROM "{table}"'  # noqa: S608 - names from the file's own schema
        arguments: tuple = ()
        if records is not None:
            query += f" WHERE {key_expr} IN (SELECT value FROM json_each(?))"  # noqa: S608 - as above
            arguments = (json.dumps([int(r) for r in records]),)
        features = []
        for i, (number, *row) in enumerate(con.execute(query, arguments)):
            try:
                geom = gpkg_geometry(row[0])
            except (ValueError, struct.error, shapely.errors.GEOSException) as exc:
                raise InputError(f"{path}: table {table!r} row {i + 1}: bad geometry: {exc}") from None
            attrs = dict(zip(others, row[1:]))
            polygons = polygons_of(geom, counts, winding_rule=False)
            if polygons:
                fid = str(attrs[id_field]) if id_field else str(attrs.get("fid", i + 1))
                features.append(Feature(fid, polygons, attrs, record=int(number)))
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{path}: corrupt GeoPackage: {exc}") from None
    finally:
        con.close()
    return Layer(path, "geopackage", crs, features, counts)


def rtree_boxes(path: Path, layer: str | None = None) -> tuple[np.ndarray, np.ndarray, CRS] | None:
    """Each feature's primary key and box from the table's R-tree (the GeoPackage
    ``gpkg_rtree_index`` extension), without reading a geometry; None without one."""
    con = _open(path)
    try:
        table, column, crs = _choose_table(con, path, layer)
        name = f"rtree_{table}_{column}"
        found = con.execute("SELECT 1 FROM sqlite_master WHERE name = ?", (name,)).fetchone()
        if found is None:
            return None
        query = f'SELECT id, minx, miny, maxx, maxy FROM "{name}" ORDER BY id'  # noqa: S608 - the file's own names
        rows = np.array(con.execute(query).fetchall(), dtype=np.float64).reshape(-1, 5)
    except sqlite3.DatabaseError:
        return None
    finally:
        con.close()
    return rows[:, 0].astype(np.int64), rows[:, 1:], crs
