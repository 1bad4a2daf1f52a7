"""Straight skeleton and hipped roofs: partitions, planes, heights, closed volumes."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
import trimesh

from vcm_building_creator.skeleton import SkeletonError, edges_of, hipped_faces
from vcm_building_creator.solid import ROOF, build
from vcm_core.testing.meshes import is_closed

SHAPES = {
    "rectangle": [[0, 0], [10, 0], [10, 6], [0, 6]],
    "square": [[0, 0], [8, 0], [8, 8], [0, 8]],
    "L": [[0, 0], [20, 0], [20, 6], [6, 6], [6, 16], [0, 16]],
    "T": [[0, 0], [24, 0], [24, 6], [15, 6], [15, 18], [9, 18], [9, 6], [0, 6]],
    "U": [[0, 0], [20, 0], [20, 16], [14, 16], [14, 6], [6, 6], [6, 16], [0, 16]],
    "E": [[0, 0], [12, 0], [12, 3], [4, 3], [4, 5], [12, 5], [12, 8], [4, 8], [4, 10], [12, 10], [12, 13], [0, 13]],
    "H": [[0, 0], [4, 0], [4, 5], [8, 5], [8, 0], [12, 0], [12, 14], [8, 14], [8, 9], [4, 9], [4, 14], [0, 14]],
    "cross": [[4, 0], [8, 0], [8, 4], [12, 4], [12, 8], [8, 8], [8, 12], [4, 12], [4, 8], [0, 8], [0, 4], [4, 4]],
    "stairs": [[0, 0], [10, 0], [10, 2], [8, 2], [8, 4], [6, 4], [6, 6], [4, 6], [4, 8], [2, 8], [2, 10], [0, 10]],
}


def random_star(rng, k):
    angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    radii = rng.uniform(4, 15, k)
    return np.column_stack([np.cos(angles) * radii, np.sin(angles) * radii])


def check_partition(points, rings, faces, samples=4000, seed=0, holes=()):
    """Every point of the footprint lies in exactly one face; each face's times are its plane."""
    poly = shapely.Polygon(points, holes)
    cells = [shapely.Polygon([q for q, _ in f]) for f in faces]
    assert all(c.is_valid for c in cells)
    assert sum(c.area for c in cells) == pytest.approx(poly.area, rel=1e-9)
    rng = np.random.default_rng(seed)
    lo, hi = np.array(poly.bounds[:2]), np.array(poly.bounds[2:])
    p = rng.uniform(lo, hi, (samples, 2))
    inside = shapely.contains_xy(poly, p[:, 0], p[:, 1])
    count = sum(shapely.contains_xy(c, p[:, 0], p[:, 1]).astype(int) for c in cells)
    assert (count[inside] == 1).all() and (count[~inside] == 0).all()
    for ring, (a, b) in zip(faces, edges_of(rings)):
        d = (b - a) / np.linalg.norm(b - a)
        normal = np.array([-d[1], d[0]])
        for q, t in ring:
            assert float(np.dot(np.array(q) - a, normal)) == pytest.approx(t, abs=1e-9)


@pytest.mark.parametrize("name", list(SHAPES))
def test_skeleton_partitions_named_footprints(name):
    rings, faces = hipped_faces(np.array(SHAPES[name], float))
    assert len(faces) == len(rings[0])
    check_partition(SHAPES[name], rings, faces)


def test_skeleton_partitions_random_star_polygons():
    rng = np.random.default_rng(42)
    done = 0
    while done < 150:
        p = random_star(rng, int(rng.integers(3, 16)))
        if not shapely.Polygon(p).is_valid:
            continue
        rings, faces = hipped_faces(p)
        check_partition(p, rings, faces, samples=800, seed=done)
        done += 1


def closed_volume(points, eave, height):
    """The hipped roof of ``height`` on walls ``eave`` high, as the solid builder closes it."""
    built = build(np.array(points, float), 0.0, eave, "hipped", height)
    assert built.shape == "hipped", built.reason
    verts = np.concatenate([p.vertices for p in built.primitives])
    faces = np.concatenate([p.faces + off for p, off in zip(
        built.primitives, np.cumsum([0] + [len(p.vertices) for p in built.primitives[:-1]]))])
    mesh = trimesh.Trimesh(verts, faces, process=False)
    mesh.merge_vertices()
    return mesh, verts, built


def test_hipped_rectangle_volume_and_ridge_height():
    pitch = 30.0
    h = 3.0 * np.tan(np.radians(pitch))  # half the 6 m width, at the pitch
    mesh, verts, built = closed_volume(SHAPES["rectangle"], 3.0, h)
    assert is_closed(built.primitives) and mesh.is_winding_consistent
    assert verts[:, 2].max() == pytest.approx(3.0 + h, abs=0.01)
    roof_volume = h * 6.0 / 6.0 * (3 * 10.0 - 6.0)  # hip roof: h W (3L - W) / 6
    assert mesh.volume == pytest.approx(10 * 6 * 3.0 + roof_volume, rel=1e-9)


def test_pyramid_on_a_square_reaches_the_height_asked():
    mesh, verts, _ = closed_volume(SHAPES["square"], 3.0, 5.0)
    assert verts[:, 2].max() == pytest.approx(8.0, abs=1e-9)
    assert mesh.volume == pytest.approx(64 * 3.0 + 64 * 5.0 / 3.0, rel=1e-9)


@pytest.mark.parametrize("name", ["L", "T", "U", "E", "H", "cross"])
def test_hipped_roofs_on_complex_footprints_close_their_walls(name):
    mesh, _, built = closed_volume(SHAPES[name], 4.0, 2.0)
    assert is_closed(built.primitives) and mesh.volume > 0
    roof = next(p for p in built.primitives if p.material == ROOF)  # every roof triangle faces up
    tri = roof.vertices[roof.faces]
    assert (np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2] > 0).all()


def test_degenerate_input_is_refused():
    with pytest.raises(SkeletonError):
        hipped_faces(np.array([[0, 0], [1, 0], [2, 0]], float))


@pytest.mark.parametrize("outer,hole", [
    ([[0, 0], [20, 0], [20, 14], [0, 14]], [[6, 4], [14, 4], [14, 10], [6, 10]]),  # a courtyard block
    ([[0, 0], [30, 0], [30, 30], [0, 30]], [[5, 5], [12, 5], [12, 25], [5, 25]]),  # an off-centre yard
    ([[0, 0], [24, 0], [24, 6], [15, 6], [15, 18], [9, 18], [9, 6], [0, 6]], [[2, 2], [6, 2], [6, 4], [2, 4]]),
])
def test_skeleton_with_a_courtyard(outer, hole):
    rings, faces = hipped_faces(np.array(outer, float), [np.array(hole, float)])
    assert len(faces) == len(rings[0]) + len(rings[1])
    check_partition(outer, rings, faces, holes=[hole])


def test_skeleton_with_random_holes():
    rng = np.random.default_rng(5)
    done = 0
    while done < 40:
        outer = random_star(rng, int(rng.integers(5, 12))) * 2.0
        hole = random_star(rng, int(rng.integers(3, 7))) * 0.25 + rng.uniform(-3, 3, 2)
        poly = shapely.Polygon(outer, [hole])
        if not poly.is_valid or not shapely.Polygon(outer).contains(shapely.Polygon(hole).buffer(0.5)):
            continue
        rings, faces = hipped_faces(outer, [hole])
        check_partition(outer, rings, faces, samples=600, seed=done, holes=[hole])
        done += 1


@pytest.mark.parametrize("name", list(SHAPES))
def test_every_footprint_partitions_into_faces(name):
    rings, faces = hipped_faces(np.array(SHAPES[name], float))
    check_partition(SHAPES[name], rings, faces)


def test_random_polygons_and_courtyards_partition_into_faces():
    rng = np.random.default_rng(11)
    done = 0
    while done < 40:
        outer = random_star(rng, int(rng.integers(4, 16))) * 2.0
        hole = random_star(rng, int(rng.integers(3, 7))) * 0.25 + rng.uniform(-3, 3, 2)
        holes = [hole] if done % 2 else []
        poly = shapely.Polygon(outer, holes)
        if not poly.is_valid or (holes and not shapely.Polygon(outer).contains(shapely.Polygon(hole).buffer(0.5))):
            continue
        rings, faces = hipped_faces(outer, holes)
        check_partition(outer, rings, faces, samples=500, seed=done, holes=holes)
        done += 1
