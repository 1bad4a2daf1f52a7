"""Reading some records of a source (a tiled run's window): the same features as a
whole read, by their record numbers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from vcm_core.testing.data import shared_file
from vcm_gis.readers import read_source
from vcm_gis.readers.shp_geometry import record_boxes


def _same(a, b) -> None:
    assert a.id == b.id and a.record == b.record and a.attributes == b.attributes
    assert len(a.polygons) == len(b.polygons)
    for pa, pb in zip(a.polygons, b.polygons):
        for ra, rb in zip(pa, pb):
            assert np.array_equal(ra, rb)


@pytest.mark.shared
def test_a_shapefile_s_records_read_alone_are_those_of_a_whole_read():
    path = shared_file("shp/dcbuildings.shp")
    whole = read_source(path)
    by_record = {f.record: f for f in whole.features}
    pick = np.array(sorted(by_record)[::37][:50] + [sorted(by_record)[-1]])
    some = read_source(path, records=pick)
    assert [f.record for f in some.features] == pick.tolist()
    for f in some.features:
        _same(f, by_record[f.record])


@pytest.mark.shared
def test_record_boxes_hold_their_footprints():
    path = shared_file("shp/dcbuildings.shp")
    boxes = record_boxes(path)
    for f in read_source(path).features[:200]:
        ring = np.concatenate([r for p in f.polygons for r in p])
        x0, y0, x1, y1 = boxes[f.record]
        assert x0 <= ring[:, 0].min() and ring[:, 0].max() <= x1 and y0 <= ring[:, 1].min() and ring[:, 1].max() <= y1


def test_other_formats_number_their_features_in_reading_order(tmp_path):
    path = tmp_path / "b.geojson"
    features = []
    for i in range(5):
        x = 24 + i / 1000
        ring = [[x, 60.0], [x + 0.0001, 60.0], [x + 0.0001, 60.0001], [x, 60.0]]
        features.append({"type": "Feature", "id": f"b{i}", "properties": {},
                         "geometry": {"type": "Polygon", "coordinates": [ring]}})
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    whole = read_source(path)
    assert [f.record for f in whole.features] == [0, 1, 2, 3, 4]
    some = read_source(path, records=np.array([3, 1]))
    assert [f.id for f in some.features] == ["b1", "b3"]  # in the file's order


@pytest.mark.shared
def test_a_geopackage_s_rows_read_by_key_are_those_of_a_whole_read():
    from vcm_gis.readers.geopackage import rtree_boxes

    path = shared_file("shp/bubenec.gpkg")
    whole = read_source(path)
    by_record = {f.record: f for f in whole.features}
    pick = np.array(sorted(by_record)[::11][:40])
    some = read_source(path, records=pick)
    assert sorted(f.record for f in some.features) == pick.tolist()
    for f in some.features:
        _same(f, by_record[f.record])
    keys, boxes, _ = rtree_boxes(path)  # the R-tree names the same rows, and holds their footprints
    assert set(by_record) <= set(keys.tolist())
    box_of = dict(zip(keys.tolist(), boxes))
    for f in whole.features[:100]:
        ring = np.concatenate([r for p in f.polygons for r in p])
        x0, y0, x1, y1 = box_of[f.record]
        assert x0 - 1e-3 <= ring[:, 0].min() and ring[:, 0].max() <= x1 + 1e-3
        assert y0 - 1e-3 <= ring[:, 1].min() and ring[:, 1].max() <= y1 + 1e-3


def test_closed_shapefile_readers_are_let_go(tmp_path):
    """pyshp 3 caches reader methods in functools caches that keep every reader alive; a
    process reading many windows (a tiled run's worker) must not keep them all."""
    import gc

    import shapefile

    path = tmp_path / "b.shp"
    with shapefile.Writer(str(path), shapeType=shapefile.POLYGON) as w:
        w.field("h", "N", 8, 2)
        for i in range(20):
            w.poly([[[i, 0], [i, 1], [i + 1, 1], [i + 1, 0], [i, 0]]])
            w.record(3.0)
    path.with_suffix(".prj").write_text('GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563]],'
                                        'PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]]')
    for _ in range(5):
        read_source(path, records=np.array([1, 2, 3]))
    gc.collect()
    assert not [o for o in gc.get_objects() if isinstance(o, shapefile.Reader)]
