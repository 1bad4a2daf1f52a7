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
from vcm_core.scene import SKY_KIND, Atmosphere, Primitive, Scene


def scene_extras(scene: Scene) -> dict[str, Any]:
    extras: dict[str, Any] = {"name": scene.name}
    if scene.frame is not None:
        extras.update(scene.frame.describe())
    extras.update(_clean(scene.extras))
    if scene.atmosphere != Atmosphere():  # set by an environment step
        extras["environment"] = scene.atmosphere.describe()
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
        node_index[cam.name] = b.camera(cam)
        if cam.orbit_period_s is not None:
            b.orbit(cam, node_index[cam.name])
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
        # Instanced nodes (trees), the sky's dome, which holds every tile, and nodes with
        # lines: a node of their own, as in the nodes layout.
        if node.instances is not None or node.kind == SKY_KIND or node.lines:
            b.scene_node(node)
            continue
        # One reduction per node, not two per primitive: a city has a million primitives.
        joined = np.concatenate([p.vertices for p in prims]) if len(prims) > 1 else prims[0].vertices
        lo = joined.min(axis=0) + node.translation
        hi = joined.max(axis=0) + node.translation
        centre = (lo + hi) / 2.0
        key = (math.floor(centre[0] / tile_size_m), math.floor(centre[1] / tile_size_m))
        for p in prims:
            tiles[key][p.material].append((fid, p))
    for key in sorted(tiles):
        built = []
        for material in sorted(tiles[key]):
            built.append(_tile_primitive(b, scene, tiles[key][material], material))
        name = f"tile_{key[0]}_{key[1]}"
        b.node({"name": name, "mesh": b.mesh(name, built),
                "extras": {"tile_size_m": tile_size_m, "tile": list(key)}})
    _property_table(b, scene)
    b.extensions_used.update({"EXT_mesh_features", "EXT_structural_metadata"})


def _tile_primitive(b: GltfBuilder, scene: Scene, parts: list[tuple[int, Primitive]], material: int) -> dict[str, Any]:
    """One tile's primitives of one material as one, each vertex with its node's feature ID."""
    prims = [p for _, p in parts]
    fid_list = [fid for fid, _ in parts]
    counts = np.array([len(p.vertices) for p in prims], dtype=np.int64)
    if any(any(scene.nodes[fid].translation) for fid in fid_list):
        verts = np.concatenate([p.vertices + np.asarray(scene.nodes[fid].translation) for fid, p in parts])
    else:
        # + 0.0 as the moved ones get it (it makes -0.0 one with 0.0), in one pass
        verts = np.concatenate([p.vertices for p in prims]) + 0.0
    bases = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.uint32)
    triangles = np.array([len(p.faces) for p in prims], dtype=np.int64)
    faces = np.concatenate([p.faces for p in prims]).astype(np.uint32) + np.repeat(bases, triangles)[:, None]
    # Without normals on every part, leave them out: viewers then shade flat.
    has_normals = all(p.normals is not None for p in prims)
    # Texture coordinates where any part has them (the exporter writes them only for a
    # material with an image); a part without them reads the image's corner.
    uvs = None
    if any(p.uvs is not None for p in prims):
        uvs = np.concatenate([p.uvs if p.uvs is not None else np.zeros((len(p.vertices), 2), np.float32)
                              for p in prims])
    colors = None
    if any(p.colors is not None for p in prims):  # baked tones; white (the material's own) elsewhere
        colors = np.concatenate([p.colors if p.colors is not None else np.ones((len(p.vertices), 4), np.float32)
                                 for p in prims])
    prim = Primitive(verts, faces, material,
                     normals=np.concatenate([p.normals for p in prims]) if has_normals else None, uvs=uvs,
                     colors=colors, check=False)
    fid_all = np.repeat(np.array(fid_list, dtype=np.float32), counts)
    feature = b.accessor("scalar", fid_all, "SCALAR")
    entry = b.primitive(prim, {"_FEATURE_ID_0": feature})
    entry["extensions"] = {"EXT_mesh_features": {"featureIds": [
        {"featureCount": len(set(fid_list)), "attribute": 0, "propertyTable": 0}]}}
    return entry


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


