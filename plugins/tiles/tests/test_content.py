"""Parents' buildings: coarsened by the Polygon Reductor in their own frame, once."""

from __future__ import annotations

import numpy as np
from pyproj import Transformer

from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.geometry.extrude import Footprints, extrude
from vcm_core.scene import Node, Scene
from vcm_tiles import content


def _scene(rings: list[np.ndarray], height: float = 12.0) -> Scene:
    scene = Scene(frame=GeoFrame(GeoPoint(lat=47.2, lon=8.5)))
    ex = extrude(Footprints.from_rings([[r] for r in rings]), np.zeros(len(rings)), np.full(len(rings), height))
    for i in range(len(rings)):
        scene.add(Node(f"b{i}", ex.primitives(i, 0, 1), kind="building", metadata={"height_m": height}))
    return scene


def _geodetic(ecef: np.ndarray) -> np.ndarray:
    t = Transformer.from_crs("EPSG:4978", "EPSG:4979", always_xy=True)
    return np.column_stack(t.transform(ecef[:, 0], ecef[:, 1], ecef[:, 2]))


def test_a_round_building_is_coarsened_on_its_footprint_and_a_box_is_kept():
    angles = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    tower = np.column_stack([np.cos(angles), np.sin(angles)]) * 15.0 + [300.0, -200.0]
    box = np.array([[0, 0], [10, 0], [10, 8], [0, 8]], float) - 400.0
    offered = content.leaf_candidates(_scene([tower, box]), 10)
    assert np.isnan(offered.error_m).all()  # offered as they are
    coarse = content.coarsened(offered)
    (tower_i,) = np.flatnonzero(offered.names == "b0")
    (box_i,) = np.flatnonzero(offered.names == "b1")
    assert len(coarse.building(tower_i)[1]) < len(offered.building(tower_i)[1]) / 2
    assert 0.0 < coarse.error_m[tower_i] < 15.0
    assert coarse.error_m[box_i] == 0.0
    assert np.array_equal(coarse.building(box_i)[0], offered.building(box_i)[0])
    before, after = _geodetic(offered.building(tower_i)[0]), _geodetic(coarse.building(tower_i)[0])
    assert abs(after[:, 2].min()) < 1e-3  # the base stays on the ground
    assert abs(after[:, 2].max() - 12.0) < 1e-3  # the height is kept first
    for k in (0, 1):  # within the building's own extent
        assert before[:, k].min() - 1e-6 <= after[:, k].min() and after[:, k].max() <= before[:, k].max() + 1e-6
    again = content.coarsened(coarse)  # coarsened once: a second pass changes nothing
    assert np.array_equal(again.positions, coarse.positions)


def test_the_best_are_the_most_prominent_and_the_rest_set_the_error():
    rings = [np.array([[0, 0], [s, 0], [s, s], [0, s]], float) + 50.0 * i for i, s in enumerate([5, 30, 10, 20])]
    offered = content.leaf_candidates(_scene(rings), 10)
    best = offered.best(2)
    assert sorted(best.names.tolist()) == ["b1", "b3"]
    assert best.left_out_m == offered.prominence[offered.names == "b2"][0]
