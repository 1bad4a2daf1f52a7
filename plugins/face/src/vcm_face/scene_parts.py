"""A head as a scene node (skinned primitives with every morph target) and a performance as a clip."""

from __future__ import annotations

import numpy as np

from vcm_core.colour import to_linear
from vcm_core.geometry.normals import vertex_normals
from vcm_core.scene import Animation, Material, Node, Primitive, Scene, Skeleton
from vcm_face.controls import TARGET_NAMES
from vcm_face.head import PARTS, HeadModel
from vcm_face.sampling import ROTATED_JOINTS, Frames, viseme_targets

MATERIAL_BASE = 1000  # face materials: 1000 + 10 * head variant + part
ROUGHNESS = {"skin": 0.6, "hair": 0.8, "brow": 0.9, "lid": 0.7, "mouth": 0.5, "teeth": 0.3, "tongue": 0.45}


def _linear(rgb) -> tuple[float, float, float, float]:
    lin = to_linear(rgb)
    return (float(lin[0]), float(lin[1]), float(lin[2]), 1.0)


def add_materials(scene: Scene, head: HeadModel, variant: int = 0) -> dict[str, int]:
    """Register the head's materials (skin, hair and iris colours are per head); part -> material ID."""
    ids = {}
    for k, part in enumerate(PARTS):
        mid = MATERIAL_BASE + 10 * variant + k
        rough = ROUGHNESS.get(part, 0.15)
        scene.materials.setdefault(mid, Material(mid, f"face{variant}_{part}", _linear(head.part_rgb(part)),
                                                 roughness=rough))
        ids[part] = mid
    return ids


def head_node(head: HeadModel, name: str, materials: dict[str, int],
              translation: tuple[float, float, float] = (0.0, 0.0, 0.0), metadata: dict | None = None) -> Node:
    """A node with one skinned primitive per part, each carrying all :data:`TARGET_NAMES` targets."""
    all_targets = {**head.targets, **viseme_targets(head)}
    prims = []
    for part in PARTS:
        faces = head.parts.get(part)
        if faces is None or not len(faces):
            continue
        used = np.unique(faces)
        local = np.searchsorted(used, faces).astype(np.uint32)
        v = head.vertices[used]
        normals = vertex_normals(v, local.astype(np.int64))
        offsets = {t: all_targets[t][used] for t in TARGET_NAMES}
        prims.append(Primitive(v, local, materials[part], normals=normals.astype(np.float32),
                               morph_targets=offsets, morph_normals=normal_offsets(v, local, normals, offsets),
                               joints=head.skin_joints[used], weights=head.skin_weights[used]))
    skeleton = Skeleton(list(head.rig.names), list(head.rig.parents), head.rig.rest.copy())
    meta = {"kind": "head", "targets": len(TARGET_NAMES), "joints": len(head.rig.names), **(metadata or {})}
    return Node(name, prims, metadata=meta, kind="head", translation=translation, skeleton=skeleton)


#: normal offsets smaller than this are written as none (they would not show, and zeros
#: keep the targets' accessors sparse)
NORMAL_OFFSET_MIN = 1e-3


def normal_offsets(vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray,
                   offsets: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """How each morph target turns the normals: the normals of the fully formed shape less
    the rest normals, so that a brow's furrows and a smile's folds shade as they form."""
    out = {}
    f = faces.astype(np.int64)
    for name, delta in offsets.items():
        change = np.zeros_like(normals, dtype=np.float32)
        if np.any(delta):
            turned = vertex_normals(vertices + delta, f) - normals
            live = np.linalg.norm(turned, axis=1) >= NORMAL_OFFSET_MIN
            change[live] = turned[live]
        out[name] = change
    return out


def clip(node_name: str, frames: Frames, name: str) -> Animation:
    """An animation clip driving ``node_name``'s morph weights and face joints with ``frames``."""
    times = frames.times.astype(np.float32)
    channels = [(node_name, "weights", times, frames.weights)]
    for joint in ROTATED_JOINTS:
        channels.append((f"{node_name}:{joint}", "rotation", times, frames.rotations[joint].astype(np.float32)))
    return Animation(name, channels)
