"""Tile content: the GLB of a tile, its bounding region, and the buildings it passes up.

A leaf's content is its scene as the core writes it in the merged layout (one
primitive per material, a feature ID per vertex, the buildings' attributes in an
``EXT_structural_metadata`` property table), in the tile's own east-north-up frame.
A parent's content is a coarser view of its children: the most prominent of their
buildings (by the diagonal of their boxes), each at the Polygon Reductor's coarsest
level; its geometric error is the larger of the reductor's measured error for those
and the size of the largest building it leaves out. Buildings travel up the tree in
ECEF, so that each parent lays them out exactly in its own frame; a leaf offers its
full meshes, and a building is coarsened once, by the first parent that keeps it.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vcm_core.atomic import atomic_write, write_bytes_atomic
from vcm_core.export.gltf_scene import build
from vcm_core.scene import SKY_KIND, Material, Node, Primitive, Scene
from vcm_polygon_reductor import kernel as reductor_kernel
from vcm_polygon_reductor.reduce import KindOptions, reduce_node
from vcm_tiles import kernel
from vcm_tiles.ecef import enu_rotation_at, enu_to_ecef, to_ecef

#: A box bigger than any region: the merged layout then makes one tile of the content.
ONE_TILE_M = 1e9
_COARSEST = KindOptions(solid=True, building=True)

#: One building's mesh: vertices, faces (from 0), material per face.
Mesh = tuple[np.ndarray, np.ndarray, np.ndarray]


@dataclass
class Candidates:
    """Buildings a tile passes to its parent: coarse meshes in ECEF, with what ranks them."""

    names: np.ndarray  # (b,) str
    heights: np.ndarray  # (b,) m
    prominence: np.ndarray  # (b,) m: the diagonal of each building's box
    error_m: np.ndarray  # (b,) m: the reductor's measured deviation of the coarse mesh; NaN: not coarsened yet
    vertex_ends: np.ndarray  # (b,) cumulative vertex counts
    face_ends: np.ndarray  # (b,) cumulative face counts
    positions: np.ndarray  # (v, 3) ECEF float64
    faces: np.ndarray  # (f, 3) int64, per building from 0
    materials: np.ndarray  # (f,) material id per face
    #: The largest prominence among the buildings below the tile that it does not pass up.
    left_out_m: float = 0.0

    @classmethod
    def empty(cls) -> Candidates:
        z = np.zeros(0)
        return cls(z.astype(str), z, z, z, z.astype(np.int64), z.astype(np.int64), np.zeros((0, 3)),
                   np.zeros((0, 3), np.int64), z.astype(np.int64))

    def save(self, path: Path) -> None:
        with atomic_write(path) as tmp, open(tmp, "wb") as f:
            np.savez(f, names=self.names, heights=self.heights, prominence=self.prominence, error_m=self.error_m,
                     vertex_ends=self.vertex_ends, face_ends=self.face_ends, positions=self.positions,
                     faces=self.faces, materials=self.materials, left_out_m=np.array(self.left_out_m))

    @classmethod
    def of_meshes(cls, names: np.ndarray, heights: np.ndarray, prominence: np.ndarray, error_m: np.ndarray,
                  meshes: list[Mesh], left_out_m: float) -> Candidates:
        """Candidates from one mesh per building (ECEF vertices)."""
        if not meshes:
            return dataclasses.replace(cls.empty(), left_out_m=left_out_m)
        return cls(names, heights, prominence, error_m,
                   np.cumsum([len(m[0]) for m in meshes]).astype(np.int64),
                   np.cumsum([len(m[1]) for m in meshes]).astype(np.int64),
                   np.concatenate([m[0] for m in meshes]), np.concatenate([m[1] for m in meshes]),
                   np.concatenate([m[2] for m in meshes]), left_out_m)

    @classmethod
    def load(cls, path: Path) -> Candidates:
        with np.load(path) as d:
            return cls(d["names"], d["heights"], d["prominence"], d["error_m"], d["vertex_ends"], d["face_ends"],
                       d["positions"], d["faces"], d["materials"], float(d["left_out_m"]))

    def __len__(self) -> int:
        return len(self.names)

    def building(self, i: int) -> Mesh:
        v0 = int(self.vertex_ends[i - 1]) if i else 0
        f0 = int(self.face_ends[i - 1]) if i else 0
        return (self.positions[v0:int(self.vertex_ends[i])], self.faces[f0:int(self.face_ends[i])],
                self.materials[f0:int(self.face_ends[i])])

    def best(self, budget: int) -> Candidates:
        """The ``budget`` most prominent (ties by name), the rest counted in ``left_out_m``."""
        keep, left_out = most_prominent(self.names, self.prominence, budget)
        return Candidates.of_meshes(self.names[keep], self.heights[keep], self.prominence[keep], self.error_m[keep],
                                    [self.building(int(i)) for i in keep], max(self.left_out_m, left_out))


def most_prominent(names: np.ndarray, prominence: np.ndarray, budget: int) -> tuple[np.ndarray, float]:
    """The indices (in order) of the ``budget`` most prominent buildings, ties broken by
    name, and the largest prominence of those left out (0 if none)."""
    order = np.lexsort((names, -prominence))
    left_out = float(prominence[order[budget:]].max()) if len(order) > budget else 0.0
    return np.sort(order[:budget]), left_out


def merge(parts: list[Candidates]) -> Candidates:
    """The children's candidates as one set."""
    parts = [p for p in parts if len(p)] or [Candidates.empty()]
    out = Candidates.empty()
    fields = ("names", "heights", "prominence", "error_m", "positions", "faces", "materials")
    for name in fields:
        setattr(out, name, np.concatenate([getattr(p, name) for p in parts]))
    vshift = np.cumsum([0] + [int(p.vertex_ends[-1]) if len(p) else 0 for p in parts])[:-1]
    fshift = np.cumsum([0] + [int(p.face_ends[-1]) if len(p) else 0 for p in parts])[:-1]
    out.vertex_ends = np.concatenate([p.vertex_ends + s for p, s in zip(parts, vshift)]).astype(np.int64)
    out.face_ends = np.concatenate([p.face_ends + s for p, s in zip(parts, fshift)]).astype(np.int64)
    out.left_out_m = max(p.left_out_m for p in parts)
    return out


def buildings_of(scene: Scene) -> list[Node]:
    return [n for n in scene.nodes if n.kind == "building" and n.primitives]


def leaf_candidates(scene: Scene, offer: int) -> Candidates:
    """The ``offer`` most prominent buildings of a leaf's scene, in ECEF, as they are."""
    nodes = buildings_of(scene)
    if not nodes or scene.frame is None:
        return Candidates.empty()
    prominence = np.array([_diagonal(n) for n in nodes])
    names = np.array([n.name for n in nodes], dtype=str)
    keep, left_out = most_prominent(names, prominence, offer)
    meshes = [_mesh(nodes[int(i)]) for i in keep]
    heights = np.array([float(nodes[int(i)].metadata.get("height_m", np.ptp(m[0][:, 2])))
                        for i, m in zip(keep, meshes)])
    placed = []
    for verts, faces, materials in meshes:
        lon, lat = scene.frame.local_to_lonlat(verts[:, 0], verts[:, 1])
        placed.append((to_ecef(lon, lat, verts[:, 2] + scene.frame.origin.height), faces, materials))
    return Candidates.of_meshes(names[keep], heights, prominence[keep], np.full(len(keep), np.nan), placed, left_out)


def _mesh(node: Node) -> Mesh:
    """A node's triangles as one mesh: vertices (scene frame), faces, material per face."""
    verts = np.concatenate([p.vertices for p in node.primitives]) + np.asarray(node.translation)
    base = np.cumsum([0] + [len(p.vertices) for p in node.primitives])[:-1]
    faces = np.concatenate([p.faces.astype(np.int64) + b for p, b in zip(node.primitives, base)])
    materials = np.concatenate([np.full(len(p.faces), p.material, dtype=np.int64) for p in node.primitives])
    return verts, faces, materials


def coarsened(c: Candidates) -> Candidates:
    """Every building at the Polygon Reductor's coarsest level, reduced in its own
    east-north-up frame (the reductor's building rules read z as up); those coarsened
    already are kept as they are."""
    pieces, errors = [], c.error_m.copy()
    for i in range(len(c)):
        positions, faces, materials = c.building(i)
        if not np.isnan(errors[i]):
            pieces.append((positions, faces, materials))
            continue
        if already_coarsest(positions):
            errors[i] = 0.0
            pieces.append((positions, faces, materials))
            continue
        centre = positions.mean(axis=0)
        frame = enu_rotation_at(centre)
        local = (positions - centre) @ frame
        prims = [Primitive(local, faces[materials == m].astype(np.uint32), int(m)) for m in np.unique(materials)]
        reduced = reduce_node(Node(str(c.names[i]), prims, kind="building"), _COARSEST)
        verts, new_faces, new_materials = _mesh(Node("", reduced.primitives(0)))
        errors[i] = float(reduced.record.error_m[0])
        pieces.append((verts @ frame.T + centre, new_faces, new_materials))
    return Candidates.of_meshes(c.names, c.heights, c.prominence, errors, pieces, c.left_out_m)


def already_coarsest(positions: np.ndarray) -> bool:
    """A speed helper: a building of no more distinct corners than the reductor's floor
    (a quadrilateral prism, ``MIN_CORNERS`` at its base and as many above) has nothing
    the reductor may collapse, and is its own coarsest level (error 0)."""
    return len(np.unique(np.round(positions, 4), axis=0)) <= 2 * reductor_kernel.MIN_CORNERS


def _diagonal(node: Node) -> float:
    verts = np.concatenate([p.vertices for p in node.primitives])
    return float(np.linalg.norm(verts.max(axis=0) - verts.min(axis=0)))


def leaf_glb(scene: Scene) -> bytes | None:
    """The leaf's content: its scene in the merged layout, without sky or cameras."""
    content = Scene(name=scene.name, frame=scene.frame, materials=scene.materials, sun=scene.sun,
                    extras=dict(scene.extras))
    content.nodes = [n for n in scene.nodes if n.kind != SKY_KIND and n.triangle_count]
    if not content.nodes:
        return None
    return build(content, layout="merged", tile_size_m=ONE_TILE_M).glb()


def leaf_region(scene: Scene) -> list[float] | None:
    """The 3D Tiles ``region`` (radians, metres) holding the leaf's content as placed by
    its ENU transform (a straight frame, whose far corners stand above the ellipsoid)."""
    bounds = scene.bounds()
    if bounds is None or scene.frame is None:
        return None
    (e0, n0, u0), (e1, n1, u1) = bounds
    es = np.array([e0, e1, e1, e0, (e0 + e1) / 2, e1, (e0 + e1) / 2, e0])
    ns = np.array([n0, n0, n1, n1, n0, (n0 + n1) / 2, n1, (n0 + n1) / 2])
    lon, lat = scene.frame.local_to_lonlat(es, ns)
    reach = float(np.max(np.hypot(es, ns)))
    rise = reach * reach / (2.0 * kernel.WGS84_A)
    h0 = scene.frame.origin.height
    return _region(lon.min(), lat.min(), lon.max(), lat.max(), u0 + h0, u1 + h0 + rise)


def _region(west, south, east, north, low, high) -> list[float]:
    pad = kernel.REGION_PAD_DEG
    return [float(np.radians(west - pad)), float(np.radians(south - pad)), float(np.radians(east + pad)),
            float(np.radians(north + pad)), float(low - kernel.REGION_PAD_M), float(high + kernel.REGION_PAD_M)]


def union(regions: list[list[float]]) -> list[float]:
    r = np.array(regions)
    return [float(r[:, 0].min()), float(r[:, 1].min()), float(r[:, 2].max()), float(r[:, 3].max()),
            float(r[:, 4].min()), float(r[:, 5].max())]


def parent_glb(chosen: Candidates, centre: tuple[float, float], materials: list[dict], name: str) -> bytes | None:
    """A parent's content: the chosen buildings in the parent's east-north-up frame."""
    if not len(chosen):
        return None
    m = enu_to_ecef(centre[0], centre[1])
    rotation, origin = m[:3, :3], m[:3, 3]
    scene = Scene(name=name)
    for mat in materials:
        scene.materials[mat["id"]] = Material(id=mat["id"], name=mat["name"], color=tuple(mat["color"]))
    scene.building_materials()
    for i in range(len(chosen)):
        positions, faces, face_materials = chosen.building(i)
        local = (positions - origin) @ rotation
        prims = []
        for material in np.unique(face_materials):
            sub = faces[face_materials == material]
            used, remapped = np.unique(sub, return_inverse=True)
            prims.append(Primitive(local[used], remapped.reshape(-1, 3).astype(np.uint32), int(material)))
        scene.add(Node(str(chosen.names[i]), prims, kind="building",
                       metadata={"id": str(chosen.names[i]), "height_m": round(float(chosen.heights[i]), 4)}))
    scene.extras["frame"] = "ENU metres at the tile's centre, placed on the globe by the tileset's transform"
    return build(scene, layout="merged", tile_size_m=ONE_TILE_M).glb()


def materials_of(scene: Scene) -> list[dict]:
    return [{"id": m.id, "name": m.name, "color": list(m.color)} for m in sorted(scene.materials.values(),
                                                                                key=lambda m: m.id)]


def write_json_atomic(path: Path, doc: dict) -> None:
    write_bytes_atomic(path, json.dumps(doc, indent=1, sort_keys=True).encode())
