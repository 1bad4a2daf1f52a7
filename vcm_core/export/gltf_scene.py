"""Lay a scene out as glTF: one node per scene node, or merged tiles for real-time use.

The merged layout puts all nodes of one tile and material into one primitive and
keeps each node identifiable through a per-vertex feature ID (``EXT_mesh_features``)
that indexes a property table of the nodes' attributes (``EXT_structural_metadata``),
as Cesium 3D Tiles 1.1 content does.
"""

from __future__ import annotations

import math
from collections import defaultdict
from typing import Any

import numpy as np

from vcm_core.export.gltf import GltfBuilder, _clean
from vcm_core.scene import Primitive, Scene


def scene_extras(scene: Scene) -> dict[str, Any]:
    extras: dict[str, Any] = {"name": scene.name}
    if scene.frame is not None:
        extras.update(scene.frame.describe())
    extras.update(_clean(scene.extras))
    extras["stats"] = scene.stats()
    return extras


def build(scene: Scene, layout: str = "nodes", tile_size_m: float = 250.0) -> GltfBuilder:
    """A builder holding the whole scene in the chosen layout."""
    b = GltfBuilder()
    attribution = scene.extras.get("attribution")
    if attribution:
        b.doc["asset"]["copyright"] = str(attribution)
    b.materials(scene)
    node_index: dict[str, int] = {}
    if layout == "merged":
        _merged(b, scene, tile_size_m)
    else:
        for node in scene.nodes:
            node_index[node.name] = b.scene_node(node)
    b.sun(scene)
    for cam in scene.cameras:
        b.camera(cam)
    node_index.update(b.joint_nodes)
    b.animations(scene, node_index)
    b.doc["scenes"][0]["name"] = scene.name
    b.doc["scenes"][0]["extras"] = scene_extras(scene)
    return b


def _merged(b: GltfBuilder, scene: Scene, tile_size_m: float) -> None:
    tiles: dict[tuple[int, int], dict[int, list[tuple[int, Primitive]]]] = defaultdict(lambda: defaultdict(list))
    for fid, node in enumerate(scene.nodes):
        prims = [p for p in node.primitives if p.triangle_count]
        if not prims:
            continue
        lo = np.min([p.vertices.min(axis=0) for p in prims], axis=0) + node.translation
        hi = np.max([p.vertices.max(axis=0) for p in prims], axis=0) + node.translation
        centre = (lo + hi) / 2.0
        key = (math.floor(centre[0] / tile_size_m), math.floor(centre[1] / tile_size_m))
        for p in prims:
            tiles[key][p.material].append((fid, p))
    for key in sorted(tiles):
        built = []
        for material in sorted(tiles[key]):
            parts = tiles[key][material]
            verts, faces, normals, fids = [], [], [], []
            base = 0
            for fid, p in parts:
                node = scene.nodes[fid]
                verts.append(p.vertices + np.asarray(node.translation))
                faces.append(p.faces.astype(np.int64) + base)
                normals.append(p.normals)
                fids.append(np.full(len(p.vertices), fid, dtype=np.float32))
                base += len(p.vertices)
            # Without normals on every part, leave them out: viewers then shade flat.
            has_normals = all(n is not None for n in normals)
            prim = Primitive(np.concatenate(verts), np.concatenate(faces), material,
                             normals=np.concatenate(normals) if has_normals else None)
            fid_all = np.concatenate(fids)
            feature = b.accessor("scalar", fid_all, "SCALAR")
            entry = b.primitive(prim, {"_FEATURE_ID_0": feature})
            entry["extensions"] = {"EXT_mesh_features": {"featureIds": [
                {"featureCount": int(len(np.unique(fid_all))), "attribute": 0, "propertyTable": 0}]}}
            built.append(entry)
        name = f"tile_{key[0]}_{key[1]}"
        b.node({"name": name, "mesh": b.mesh(name, built),
                "extras": {"tile_size_m": tile_size_m, "tile": list(key)}})
    _property_table(b, scene)
    b.extensions_used.update({"EXT_mesh_features", "EXT_structural_metadata"})


def _property_table(b: GltfBuilder, scene: Scene) -> None:
    rows = [{"name": n.name, **_clean(n.metadata)} for n in scene.nodes]
    keys: list[str] = []
    for row in rows:
        keys.extend(k for k in row if k not in keys)
    properties: dict[str, Any] = {}
    values: dict[str, Any] = {}
    for key in keys:
        column = [row.get(key) for row in rows]
        safe = "".join(c if c.isalnum() or c == "_" else "_" for c in key)
        if safe[:1].isdigit() or not safe:
            safe = "p_" + safe
        while safe in properties:
            safe += "_"
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in column)
        if numeric:
            properties[safe] = {"name": key, "type": "SCALAR", "componentType": "FLOAT64"}
            values[safe] = {"values": b.loose_view(np.asarray(column, dtype="<f8").tobytes())}
            continue
        strings = ["" if v is None else (v if isinstance(v, str) else str(v)) for v in column]
        encoded = [s.encode("utf-8") for s in strings]
        offsets = np.zeros(len(encoded) + 1, dtype="<u4")
        offsets[1:] = np.cumsum([len(e) for e in encoded])
        properties[safe] = {"name": key, "type": "STRING"}
        values[safe] = {"values": b.loose_view(b"".join(encoded) or b"\0"),
                        "stringOffsets": b.loose_view(offsets.tobytes())}
    ext = b.doc.setdefault("extensions", {})
    ext["EXT_structural_metadata"] = {
        "schema": {"id": "vcm_nodes", "classes": {"node": {"properties": properties}}},
        "propertyTables": [{"name": "nodes", "class": "node", "count": len(rows), "properties": values}],
    }


