"""The error-bounded mesher: its bound (on synthetic ground and on the real DEM), tiles
that meet vertex for vertex, the same mesh on any number of threads, and compiled code
that behaves as its Python source."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.testing.data import shared_file
from vcm_terrain import delatin, meshing
from vcm_terrain import heights as H
from vcm_terrain.heights import HeightGrid


def hills(rows: int, cols: int, seed: int = 0) -> np.ndarray:
    """Rough ground: a few bumps, a cliff and noise, so that tiles need many vertices."""
    rng = np.random.default_rng(seed)
    r, c = np.mgrid[0:rows, 0:cols].astype(np.float64)
    z = np.zeros((rows, cols))
    for _ in range(6):
        r0, c0, w, h = rng.uniform(0, rows), rng.uniform(0, cols), rng.uniform(10, 80), rng.uniform(-30, 60)
        z += h * np.exp(-((r - r0) ** 2 + (c - c0) ** 2) / (2 * w * w))
    z += np.where(c > 0.6 * cols, 12.0, 0.0)  # a cliff across the tiles' lines
    return z + rng.normal(0, 0.4, (rows, cols))


def mesh_error(heights: np.ndarray, rc: np.ndarray, faces: np.ndarray) -> float:
    """The largest difference between the mesh and any sample."""
    from matplotlib.tri import LinearTriInterpolator, Triangulation

    z = heights[rc[:, 0].astype(int), rc[:, 1].astype(int)]
    rr, cc = np.mgrid[0:heights.shape[0], 0:heights.shape[1]].astype(np.float64)
    at = np.asarray(LinearTriInterpolator(Triangulation(rc[:, 1], rc[:, 0], faces), z)(cc, rr))
    assert np.isfinite(at).all(), "a sample outside the mesh"
    return float(np.abs(at - heights).max())


def grid(heights: np.ndarray) -> HeightGrid:
    return HeightGrid(heights, 0.0, 0.0, 1.0)


@pytest.mark.parametrize("shape,error", [((300, 700), 0.5), ((513, 257), 2.0), ((40, 33), 0.3)])
def test_every_sample_is_within_the_bound_across_tiles(shape, error):
    heights = hills(*shape)
    rc, faces = meshing.error_bounded(grid(heights), error)
    assert mesh_error(heights, rc, faces) <= error + 1e-9
    assert np.array_equal(rc, np.round(rc))  # vertices are samples


@pytest.mark.shared
@pytest.mark.parametrize("error", [2.0, 10.0, 50.0])
def test_the_mesh_of_a_real_dem_keeps_within_its_error_bound_of_every_sample(error):
    rmnp = shared_file("dem/rmnp-dem.tif")
    frame = GeoFrame(GeoPoint(40.35, -105.7))
    box = H.extent_in_frame(rmnp, frame)
    grid = H.read_dem(rmnp, frame, box[:4], box[4])
    rc, faces = meshing.error_bounded(grid, error)
    assert mesh_error(grid.heights, rc, faces) <= error + 1e-3
    assert len(faces) < 2 * grid.heights.size  # fewer than the full grid's triangles


def test_tiles_meet_vertex_for_vertex():
    """No crack and no T-junction: every edge inside the grid is shared by exactly two
    triangles, and the open edges are the grid's outline, whose length they sum to."""
    heights = hills(600, 530, seed=2)
    rc, faces = meshing.error_bounded(grid(heights), 0.5)
    assert len(meshing._cuts(599)) > 2 and len(meshing._cuts(529)) > 2  # several tiles each way
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    assert counts.max() == 2
    open_edges = unique[counts == 1]
    a, b = rc[open_edges[:, 0]], rc[open_edges[:, 1]]
    along_rows = (a[:, 0] == b[:, 0]) & np.isin(a[:, 0], [0, 599])
    along_cols = (a[:, 1] == b[:, 1]) & np.isin(a[:, 1], [0, 529])
    on_outline = along_rows | along_cols
    assert on_outline.all()
    assert np.abs(a - b).sum() == 2 * (599 + 529)


def test_the_mesh_is_the_same_on_any_number_of_threads():
    heights = hills(700, 600, seed=3)
    one = meshing.error_bounded(grid(heights), 0.4, workers=1)
    for workers in (2, 5):
        other = meshing.error_bounded(grid(heights), 0.4, workers=workers)
        assert np.array_equal(one[0], other[0]) and np.array_equal(one[1], other[1])


def test_faces_are_counter_clockwise_from_above_and_none_is_flat():
    rc, faces = meshing.error_bounded(grid(hills(300, 300, seed=4)), 0.5)
    east, north = rc[:, 1], -rc[:, 0]
    p = np.column_stack([east, north])[faces]
    u, v = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    assert (cross > 0).all()


def test_flat_ground_needs_only_each_tiles_corners():
    rows, cols = 2 * meshing.TILE_SAMPLES + 1, meshing.TILE_SAMPLES + 1
    rc, faces = meshing.error_bounded(grid(np.full((rows, cols), 7.0)), 0.1)
    assert len(faces) == 2 * 2 and len(rc) == 6


def test_lines_between_tiles_are_simplified_within_the_tolerance():
    z = np.cumsum(np.random.default_rng(5).normal(0, 1, 400))
    keep = delatin.simplified_profile(z, 1.5)
    assert keep[0] == 0 and keep[-1] == len(z) - 1
    assert np.abs(np.interp(np.arange(len(z)), keep, z[keep]) - z).max() <= 1.5
    assert len(keep) < len(z) / 2


def test_a_grid_of_one_row_is_refused():
    with pytest.raises(ValueError, match="at least 2 x 2"):
        meshing.error_bounded(grid(np.zeros((1, 50))), 1.0)


PROBE = """
import json, sys
import numpy as np
sys.path.insert(0, {tests!r})
from test_delatin import grid, hills
from vcm_terrain import meshing
rc, faces = meshing.error_bounded(grid(hills(90, 70, seed=6)), 0.3)
print(json.dumps([rc.tolist(), faces.tolist()]))
"""


def test_compiled_code_meshes_as_its_python_source():
    """numba compiles vcm_terrain.delatin; with NUMBA_DISABLE_JIT the same functions run
    as plain Python. Both give the same mesh, vertex for vertex and face for face."""
    source = PROBE.format(tests=os.path.dirname(__file__))
    outputs = []
    for disable in ("0", "1"):
        env = dict(os.environ, NUMBA_DISABLE_JIT=disable)
        run = subprocess.run([sys.executable, "-c", source], env=env, capture_output=True, text=True, timeout=600)
        assert run.returncode == 0, run.stderr[-2000:]
        outputs.append(json.loads(run.stdout))
    assert outputs[0] == outputs[1]
    assert len(outputs[0][1]) > 100
