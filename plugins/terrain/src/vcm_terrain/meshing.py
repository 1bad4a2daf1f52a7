"""Height grids to triangle meshes: error-bounded (greedy insertion, in tiles) or the paper's regular grid,
with UVs over the grid and skirts hanging from its edges."""

from __future__ import annotations

import os

import numpy as np

from vcm_terrain.heights import HeightGrid

# A tile's side, in sample intervals: small enough that a tile's heights stay in a core's
# cache while it is meshed, large enough that the lines between tiles add few vertices.
TILE_SAMPLES = 256


def error_bounded(grid: HeightGrid, max_error_m: float, workers: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A mesh of the grid whose heights differ from every grid sample by at most
    ``max_error_m``: greedy insertion of the worst sample into a Delaunay triangulation
    (Garland and Heckbert 1995; :mod:`vcm_terrain.delatin`), tile by tile on ``workers``
    threads (default: one per core). Returns (row, col) float vertices and
    counter-clockwise (seen from above) faces; the same for any number of workers.

    Tiles meet vertex for vertex: the samples along the lines between them are first
    simplified to the bound on their own, and each tile keeps those points as vertices."""
    from concurrent.futures import ThreadPoolExecutor

    from vcm_terrain import delatin

    heights = np.ascontiguousarray(grid.heights, dtype=np.float64)
    rows, cols = heights.shape
    if rows < 2 or cols < 2:
        raise ValueError(f"a height grid to mesh needs at least 2 x 2 samples, not {rows} x {cols}")
    row_cuts, col_cuts = _cuts(rows - 1), _cuts(cols - 1)
    shared = _shared_line_points(heights, row_cuts, col_cuts, max_error_m - delatin.LINE_SLACK)
    tiles = [(r0, c0, r1, c1) for r0, r1 in zip(row_cuts, row_cuts[1:]) for c0, c1 in zip(col_cuts, col_cuts[1:])]

    def mesh(tile: tuple[int, int, int, int]) -> tuple[np.ndarray, np.ndarray]:
        return delatin.greedy_mesh(heights, *tile, _on_outline(shared, *tile), max_error_m)

    with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        parts = list(pool.map(mesh, tiles))
    points = np.concatenate([p for p, _ in parts])
    offsets = np.cumsum([0] + [len(p) for p, _ in parts[:-1]])
    faces = np.concatenate([f + o for (_, f), o in zip(parts, offsets)])
    keys, index = np.unique(points[:, 0] * cols + points[:, 1], return_inverse=True)
    row, col = (keys // cols).astype(np.float64), (keys % cols).astype(np.float64)
    return np.column_stack([row, col]), _upward(index.reshape(-1)[faces], col, -row)


def _cuts(last: int) -> list[int]:
    """Where tiles of about TILE_SAMPLES intervals split 0..last."""
    count = max(1, round(last / TILE_SAMPLES))
    return [round(i * last / count) for i in range(count + 1)]


def _shared_line_points(heights: np.ndarray, row_cuts: list[int], col_cuts: list[int],
                        tolerance: float) -> np.ndarray:
    """The (row, col) vertices of the lines between tiles: each piece of a line from one
    tile corner to the next, simplified to ``tolerance`` on its own."""
    from vcm_terrain.delatin import simplified_profile

    found = []
    for r in row_cuts[1:-1]:
        for c0, c1 in zip(col_cuts, col_cuts[1:]):
            cols = c0 + simplified_profile(heights[r, c0:c1 + 1], tolerance)
            found.append(np.column_stack([np.full(len(cols), r), cols]))
    for c in col_cuts[1:-1]:
        for r0, r1 in zip(row_cuts, row_cuts[1:]):
            rows = r0 + simplified_profile(np.ascontiguousarray(heights[r0:r1 + 1, c]), tolerance)
            found.append(np.column_stack([rows, np.full(len(rows), c)]))
    if not found:
        return np.zeros((0, 2), np.int64)
    return np.unique(np.concatenate(found).astype(np.int64), axis=0)


def _on_outline(points: np.ndarray, r0: int, c0: int, r1: int, c1: int) -> np.ndarray:
    """The points on a tile's outline, less its corners (which every tile starts with)."""
    r, c = points[:, 0], points[:, 1]
    inside = (r >= r0) & (r <= r1) & (c >= c0) & (c <= c1)
    outline = inside & ((r == r0) | (r == r1) | (c == c0) | (c == c1))
    corner = ((r == r0) | (r == r1)) & ((c == c0) | (c == c1))
    return np.ascontiguousarray(points[outline & ~corner])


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
