"""Source readers, picked by file name."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vcm_core.errors import InputError
from vcm_gis.features import Layer


def source_kind(path: Path) -> str:
    name = path.name.lower()
    if name.endswith((".osm.pbf", ".pbf", ".osm", ".osm.bz2", ".osm.gz")):
        return "osm"
    if name.endswith(".shp"):
        return "shapefile"
    if name.endswith(".gpkg"):
        return "geopackage"
    if name.endswith((".geojson", ".json")):
        return "geojson"
    raise InputError(f"{path}: unknown source format; expected .shp, .gpkg, .geojson, .osm or .osm.pbf")


def read_source(path: Path, *, layer: str | None = None, id_field: str | None = None,
                crs: str | None = None, records: np.ndarray | None = None) -> Layer:
    """Read building footprints from ``path``; with ``records`` (their
    :attr:`Feature.record` numbers), only those.

    A shapefile reads those records alone (through its .shx), a GeoPackage those rows
    (by primary key); GeoJSON and OSM files are read whole and the rest dropped (a tiled
    run gives each tile an extract of the OSM file cut to it).
    """
    if not path.exists():
        raise InputError(f"{path}: file not found")
    kind = source_kind(path)
    if kind == "shapefile":
        from vcm_gis.readers.shapefile import read_shapefile

        return read_shapefile(path, id_field=id_field, crs=crs, records=records)
    if kind == "geopackage":
        from vcm_gis.readers.geopackage import read_geopackage

        return read_geopackage(path, layer=layer, id_field=id_field, records=records)
    if kind == "osm":
        from vcm_gis.readers.osm import read_osm

        whole = read_osm(path)
    else:
        from vcm_gis.readers.geojson import read_geojson

        whole = read_geojson(path, id_field=id_field)
        for number, feature in enumerate(whole.features):
            feature.record = number
    if records is not None:
        wanted = set(np.asarray(records).tolist())
        whole.features = [f for f in whole.features if f.record in wanted]
    return whole
