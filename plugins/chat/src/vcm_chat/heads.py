"""Each member's head as a GLB: the face plugin's rigged head in that member's look,
built once per look and kept on disk for the clients to load."""

from __future__ import annotations

import hashlib
import json
import threading
from pathlib import Path
from typing import Any

from vcm_core.scene import Scene


def look_key(look: dict[str, Any]) -> str:
    """A short name for a look (the same look, the same file)."""
    return hashlib.sha256(json.dumps(look, sort_keys=True).encode()).hexdigest()[:16]


class HeadShop:
    """Heads by look, as GLB files in ``folder``, with each head's eye height above its origin."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.folder.mkdir(parents=True, exist_ok=True)
        self._base = None
        self._eyes: dict[str, float] = {}
        self._lock = threading.Lock()

    def head(self, look: dict[str, Any]) -> tuple[str, float]:
        """(the GLB's file name, the eyes' height above the head's origin in metres)."""
        key = look_key(look)
        with self._lock:
            if key not in self._eyes:
                self._eyes[key] = self._build(key, look)
        return f"{key}.glb", self._eyes[key]

    def path(self, name: str) -> Path | None:
        """The file of a head built here, by its file name (None for anything else)."""
        key = name.removesuffix(".glb")
        return self.folder / name if key in self._eyes else None

    def _build(self, key: str, look: dict[str, Any]) -> float:
        from vcm_face.head import default_head
        from vcm_face.scene_parts import add_materials, head_node
        from vcm_face.variation import look_for, vary

        if self._base is None:
            self._base = default_head()
        chosen = look_for(**look)
        head = self._base if chosen is None else vary(self._base, chosen)
        scene = Scene(name=f"head {key}")
        scene.add(head_node(head, "face", add_materials(scene, head)))
        write_glb(scene, self.folder / f"{key}.glb")
        return float(head.landmarks["eye_l"][2])


def write_glb(scene: Scene, path: Path) -> None:
    """``scene`` as a GLB at ``path``, whole or not at all (a node per scene node)."""
    from vcm_core.atomic import atomic_write
    from vcm_core.export import gltf_scene

    with atomic_write(path) as tmp, tmp.open("wb") as out:
        gltf_scene.build(scene).write_glb(out)
