"""The terrain's mesh as the scene's ground (:class:`vcm_core.ground.Ground`).

Heights are read off the mesh itself, not the grid it was made from, so that what
stands on the ground meets the surface a viewer draws. The lowest ground under a
footprint is exact: the mesh is linear on each triangle, so its minimum over a polygon
lies at a corner of some triangle clipped to the polygon (shapely clips them).
"""

from __future__ import annotations

import numpy as np
import shapely


class TinGround:
    """A triangulated ground: ``vertices`` (n, 3) ENU metres, ``faces`` (m, 3)."""

    def __init__(self, vertices: np.ndarray, faces: np.ndarray) -> None:
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.faces = np.asarray(faces, dtype=np.int64)
        corners = self.vertices[self.faces][:, :, :2]
        self.triangles = shapely.polygons(corners)
        self.tree = shapely.STRtree(self.triangles)
        lo, hi = self.vertices[:, :2].min(axis=0), self.vertices[:, :2].max(axis=0)
        self.lo, self.hi = lo, hi

    def _at(self, points: np.ndarray) -> np.ndarray:
        """Heights at points inside the mesh's extent (barycentric in the triangle holding each)."""
        out = np.full(len(points), np.nan)
        which, tri = self.tree.query(shapely.points(points), predicate="intersects")
        if not len(which):
            return out
        a, b, c = (self.vertices[self.faces[tri, k]] for k in range(3))
        p = points[which]
        v0, v1, v2 = b[:, :2] - a[:, :2], c[:, :2] - a[:, :2], p - a[:, :2]
        den = v0[:, 0] * v1[:, 1] - v1[:, 0] * v0[:, 1]
        s = (v2[:, 0] * v1[:, 1] - v1[:, 0] * v2[:, 1]) / den
        t = (v0[:, 0] * v2[:, 1] - v2[:, 0] * v0[:, 1]) / den
        z = a[:, 2] + s * (b[:, 2] - a[:, 2]) + t * (c[:, 2] - a[:, 2])
        out[which] = z  # a point on a shared edge gets the same height from either triangle
        return out

    def heights(self, east: np.ndarray, north: np.ndarray) -> np.ndarray:
        points = np.column_stack([np.clip(np.ravel(east), self.lo[0], self.hi[0]),
                                  np.clip(np.ravel(north), self.lo[1], self.hi[1])])
        return self._at(points).reshape(np.shape(east))

    def clip(self, shape) -> np.ndarray:
        """The shape cut along the mesh's triangles: the pieces of each triangle it covers
        (shapely geometries; the mesh is linear on each)."""
        return shapely.intersection(self.triangles[self.tree.query(shape, predicate="intersects")], shape)

    def lowest_under(self, polygons: list[list[np.ndarray]]) -> float:
        shape = shapely.union_all([shapely.Polygon(rings[0], rings[1:]) for rings in polygons])
        lo, hi = self.lo, self.hi
        shape = shape.intersection(shapely.box(lo[0], lo[1], hi[0], hi[1]))
        if shape.is_empty:  # beyond the terrain: the nearest edge's height
            point = np.asarray(polygons[0][0][0], dtype=np.float64)
            return float(self.heights(np.array([point[0]]), np.array([point[1]]))[0])
        corners = shapely.get_coordinates(self.clip(shape))
        inside = self._at(corners)
        return float(np.nanmin(inside))
