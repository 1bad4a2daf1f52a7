"""Line rendering as geometry: a node's feature edges (creases above a dihedral
threshold, which are the ridges, hips, valleys and eaves of roofs and the corners of
walls, and open boundaries), and its silhouette seen from a camera, as glTF line
primitives."""

from __future__ import annotations

import numpy as np

from vcm_city_shader.faces import Welded, dihedral_deg, edge_faces
from vcm_core.scene import Lines

#: Two edges run straight on when the cosine of their angle is within this of -1.
STRAIGHT = 1e-9


def feature_edges(mesh: Welded, crease_deg: float) -> np.ndarray:
    """Each feature edge once, (e, 2) indices into ``mesh.vertices``: boundaries (one
    face) and creases (two faces or more, some pair more than ``crease_deg`` apart)."""
    if not len(mesh.faces):
        return np.zeros((0, 2), np.int64)
    edges, edge_of, face_of = edge_faces(mesh.faces)
    order = np.argsort(edge_of, kind="stable")
    edge_sorted, face_sorted = edge_of[order], face_of[order]
    starts = np.flatnonzero(np.r_[True, edge_sorted[1:] != edge_sorted[:-1]])
    counts = np.diff(np.r_[starts, len(edge_sorted)])
    keep = counts == 1
    # Two faces or more: the sharpest angle between the first face and each other.
    first = mesh.normals[face_sorted[starts]]
    sharpest = np.zeros(len(edges))
    for k in range(1, int(counts.max()) if len(counts) else 1):
        has = counts > k
        other = mesh.normals[face_sorted[starts[has] + k]]
        sharpest[has] = np.maximum(sharpest[has], dihedral_deg(first[has], other))
    keep |= sharpest > crease_deg
    return join_collinear(mesh.vertices, edges[keep])


def silhouette_edges(mesh: Welded, eyes: np.ndarray) -> np.ndarray:
    """The edges between a face turned towards the eye and one turned away (the
    contour), once each. ``eyes`` is the eye in each face's node frame, (3,) or (m, 3)."""
    if not len(mesh.faces):
        return np.zeros((0, 2), np.int64)
    centres = mesh.vertices[mesh.faces].mean(axis=1)
    facing = ((eyes - centres) * mesh.normals).sum(axis=1) > 0
    edges, edge_of, face_of = edge_faces(mesh.faces)
    towards = np.zeros(len(edges), bool)
    away = np.zeros(len(edges), bool)
    np.logical_or.at(towards, edge_of, facing[face_of])
    np.logical_or.at(away, edge_of, ~facing[face_of])
    return edges[towards & away]


def join_collinear(vertices: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """The edges with runs of collinear ones joined end to end: a wall's corner split at
    every storey is one line, as it is one edge of the building. A corner joins its two
    edges when no other feature edge meets there and they run straight on."""
    if len(edges) < 2:
        return edges
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    degree = np.bincount(edges.ravel(), minlength=len(vertices))
    ends = np.concatenate([edges[:, 0], edges[:, 1]])
    others = np.concatenate([edges[:, 1], edges[:, 0]])
    ids = np.tile(np.arange(len(edges)), 2)
    order = np.argsort(ends, kind="stable")
    ends, others, ids = ends[order], others[order], ids[order]
    # Corners with exactly two edges, each pair of rows in a row.
    two = degree[ends] == 2
    ends, others, ids = ends[two], others[two], ids[two]
    first, second = slice(0, None, 2), slice(1, None, 2)
    d1 = vertices[others[first]] - vertices[ends[first]]
    d2 = vertices[others[second]] - vertices[ends[second]]
    cos = (d1 * d2).sum(axis=1) / np.maximum(np.linalg.norm(d1, axis=1) * np.linalg.norm(d2, axis=1), 1e-12)
    straight = cos < -1.0 + STRAIGHT
    a, b = ids[first][straight], ids[second][straight]
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(len(edges), len(edges)))
    count, chain = connected_components(graph, directed=False)
    # A chain's ends are the corners met once among its edges.
    keys = chain[np.tile(np.arange(len(edges)), 2)] * len(vertices) + np.concatenate([edges[:, 0], edges[:, 1]])
    unique, seen = np.unique(keys, return_counts=True)
    tips = unique[seen == 1]
    tip_chain, tip_vertex = tips // len(vertices), tips % len(vertices)
    order = np.argsort(tip_chain, kind="stable")
    tip_vertex = tip_vertex[order].reshape(-1, 2)
    return np.sort(tip_vertex, axis=1)


def node_lines(mesh: Welded, edges: np.ndarray, material: int, width_px: float) -> list[tuple[int, Lines]]:
    """The edges (indices into the batch) as one :class:`Lines` per node that has any:
    (node, lines), each with its node's corners."""
    if not len(edges):
        return []
    owner = np.searchsorted(mesh.vertex_starts, edges[:, 0], side="right") - 1
    order = np.argsort(owner, kind="stable")
    owner, edges = owner[order], edges[order]
    cuts = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1], True])
    out = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        k = int(owner[a])
        v0, v1 = mesh.vertex_starts[k], mesh.vertex_starts[k + 1]
        out.append((k, Lines(mesh.vertices[v0:v1], edges[a:b] - v0, material, width_px)))
    return out
