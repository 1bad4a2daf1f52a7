"""Height grids to triangle meshes: error-bounded (Delatin) or the paper's regular grid,
with UVs over the grid and skirts hanging from its edges."""

from __future__ import annotations

import numpy as np

from vcm_terrain.heights import HeightGrid


def error_bounded(grid: HeightGrid, max_error_m: float) -> tuple[np.ndarray, np.ndarray]:
    """A mesh of the grid whose heights differ from every grid sample by at most
    ``max_error_m`` (pydelatin: greedy insertion of the worst sample into a Delaunay
    triangulation, Garland and Heckbert 1995). Returns (row, col) float vertices and
    counter-clockwise (seen from above) faces."""
    from pydelatin import Delatin

    rows, cols = grid.heights.shape
    tin = Delatin(grid.heights.astype(np.float32), width=cols, height=rows, max_error=max_error_m)
    xyz = np.asarray(tin.vertices, dtype=np.float64)  # x = col, y = rows - 1 - row (y up), z
    faces = np.asarray(tin.triangles, dtype=np.int64)
    row, col = (rows - 1) - xyz[:, 1], xyz[:, 0]
    return np.column_stack([row, col]), _upward(faces, col, -row)


def regular(grid: HeightGrid, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """The paper's terrain: ``segments`` by ``segments`` quads, two triangles each."""
    rows, cols = grid.heights.shape
    r = np.linspace(0, rows - 1, segments + 1)
    c = np.linspace(0, cols - 1, segments + 1)
    rr, cc = np.meshgrid(r, c, indexing="ij")
    index = np.arange((segments + 1) ** 2).reshape(segments + 1, segments + 1)
    a, b = index[:-1, :-1].ravel(), index[:-1, 1:].ravel()
    d, e = index[1:, :-1].ravel(), index[1:, 1:].ravel()
    faces = np.concatenate([np.column_stack([a, d, b]), np.column_stack([b, d, e])])
    return np.column_stack([rr.ravel(), cc.ravel()]), _upward(faces, cc.ravel(), -rr.ravel())


def _upward(faces: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The faces wound counter-clockwise seen from above (east-north axes)."""
    p = np.column_stack([x, y])[faces]
    u, v = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    out = faces.copy()
    flip = cross < 0
    out[flip] = out[flip][:, [0, 2, 1]]
    return out[cross != 0]


def to_enu(grid: HeightGrid, rc: np.ndarray, datum_m: float) -> np.ndarray:
    """(row, col) vertices to ENU metres, heights sampled from the grid less the datum."""
    east = grid.west + rc[:, 1] * grid.cell
    north = grid.north - rc[:, 0] * grid.cell
    return np.column_stack([east, north, grid.at(east, north) - datum_m])


def uvs(grid: HeightGrid, enu: np.ndarray) -> np.ndarray:
    """Texture coordinates over the grid's extent (u east, v south; glTF's origin is the
    image's top-left, its northwest corner)."""
    u = (enu[:, 0] - grid.west) / (grid.east - grid.west)
    v = (grid.north - enu[:, 1]) / (grid.north - grid.south)
    return np.column_stack([u, v]).astype(np.float32)


def skirt(enu: np.ndarray, faces: np.ndarray, depth_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Walls hanging ``depth_m`` below the mesh's open edges, facing out, so that no gap
    shows at the terrain's edges or between levels. Returns the new vertices (copies of
    the edge vertices, then the same lowered) and faces indexing the mesh's vertices
    followed by them."""
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    key = np.sort(edges, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    border = edges[counts[inverse.reshape(-1)] == 1]  # directed as their face winds: outside is to the right
    used, local = np.unique(border, return_inverse=True)
    # The skirt has vertices of its own along the edge, so that the ground's normals stay its own.
    top, lowered = enu[used].copy(), enu[used].copy()
    lowered[:, 2] -= depth_m
    above = local.reshape(-1, 2) + len(enu)
    below = above + len(used)
    a, b = above[:, 0], above[:, 1]
    walls = np.concatenate([np.column_stack([b, a, below[:, 0]]), np.column_stack([b, below[:, 0], below[:, 1]])])
    return np.concatenate([top, lowered]), walls
