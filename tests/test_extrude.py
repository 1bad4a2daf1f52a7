"""Batched extrusion: closed, outward-facing, right volume, holes respected."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from vcm_core.geometry.extrude import Footprints, extrude

SQUARE = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
HOLE = np.array([[3, 3], [3, 6], [6, 6], [6, 3]], float)  # clockwise
L_SHAPE = np.array([[0, 0], [20, 0], [20, 5], [5, 5], [5, 15], [0, 15]], float)


def mesh_of(ex, p):
    walls, roof = ex.primitives(p, 1, 2)
    v = np.concatenate([walls.vertices, roof.vertices]).astype(np.float64)
    f = np.concatenate([walls.faces, roof.faces + len(walls.vertices)])
    m = trimesh.Trimesh(v, f, process=False)
    m.merge_vertices()
    return m, walls, roof


@pytest.mark.parametrize("rings,area", [([SQUARE], 100.0), ([SQUARE, HOLE], 91.0), ([L_SHAPE], 150.0)])
def test_closed_and_right_volume(rings, area):
    ex = extrude(Footprints.from_rings([rings]), np.array([2.0]), np.array([14.0]))
    m, walls, roof = mesh_of(ex, 0)
    assert m.is_watertight and m.is_winding_consistent
    assert m.volume == pytest.approx(area * 12.0)
    assert roof.vertices[:, 2].max() == pytest.approx(14.0) and walls.vertices[:, 2].min() == pytest.approx(2.0)


def test_normals_point_outward():
    ex = extrude(Footprints.from_rings([[SQUARE]]), np.array([0.0]), np.array([5.0]))
    walls, roof = ex.primitives(0, 1, 2)
    centre = np.array([5.0, 5.0])
    tri = walls.vertices[walls.faces]
    face_normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    outward = tri.mean(axis=1)[:, :2] - centre
    assert (np.einsum("ij,ij->i", face_normals[:, :2], outward) > 0).all()
    assert (walls.normals[walls.faces[:, 0]][:, :2] * outward).sum(axis=1).min() > 0
    k = len(SQUARE)
    assert (roof.normals[:k, 2] == 1).all() and (roof.normals[k:, 2] == -1).all()


def test_many_footprints_slice_independently():
    polys = [[SQUARE + i * 30] for i in range(50)] + [[L_SHAPE + 2000]]
    ex = extrude(Footprints.from_rings(polys), np.zeros(51), np.arange(1, 52, dtype=float))
    for p in (0, 17, 50):
        m, _, roof = mesh_of(ex, p)
        assert m.is_watertight
        assert roof.vertices[:, 2].max() == pytest.approx(p + 1)


def test_roofs_face_up_whatever_earcut_returns(monkeypatch):
    """Roofs come out counter-clockwise (normal up) even if earcut's winding changes."""
    import mapbox_earcut

    from vcm_core.geometry import extrude as mod

    real = mapbox_earcut.triangulate_float64

    def clockwise(v, ends):
        return real(v, ends).reshape(-1, 3)[:, ::-1].ravel()

    monkeypatch.setattr(mod.mapbox_earcut, "triangulate_float64", clockwise)
    ex = extrude(Footprints.from_rings([[SQUARE], [L_SHAPE + 50]]), np.zeros(2), np.full(2, 3.0))
    for p in range(2):
        m, _, roof = mesh_of(ex, p)
        assert m.is_watertight and m.volume > 0
        k = len(roof.vertices) // 2
        top = roof.faces[: len(roof.faces) // 2]
        v = roof.vertices[top]
        cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])[:, 2]
        assert (cross > 0).all() and top.max() < k


def test_scene_bounds_over_views_match_a_plain_reduction():
    from vcm_core.scene import Node, Primitive, Scene

    polys = [[SQUARE + i * 30] for i in range(20)]
    ex = extrude(Footprints.from_rings(polys), np.zeros(20), np.arange(1, 21, dtype=float))
    scene = Scene()
    for p in range(0, 20, 3):  # only some footprints: the views leave gaps in the base arrays
        scene.add(Node(f"n{p}", ex.primitives(p, 1, 2)))
    scene.add(Node("moved", [Primitive([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])], translation=(-5, -6, 0)))
    every = np.concatenate([pr.vertices + n.translation for n in scene.nodes for pr in n.primitives])
    assert np.allclose(scene.bounds(), [every.min(axis=0), every.max(axis=0)])
