"""100,000 billboard trees placed and written, against the same trees as plain geometry.

    .venv/bin/python benchmarks/trees.py [--trees 100000] [--repeat 3]

vcm places the trees (rows and columns, jitter, species), then writes them instanced
(``EXT_mesh_gpu_instancing``: one 4-plane mesh per species, 40 bytes of place, turn and
size per tree). The peer is the same trees written as one merged mesh per species,
each tree's planes baked in, as a viewer without instancing needs them. Times are
medians of ``--repeat`` runs; the GLB sizes give the bytes per tree.
"""

from __future__ import annotations

import argparse
import io
import math
import statistics
import time
from pathlib import Path

import numpy as np

from vcm_core.components import run_step
from vcm_core.context import StepContext
from vcm_core.export.gltf_scene import build
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.scene import Node, Primitive, Scene
from vcm_tree_maker.trees import Trees


def place(count: int) -> Scene:
    side = int(math.ceil(math.sqrt(count)))
    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    run_step(Trees(rows=side, columns=side, spacing_m=6.0, jitter={"position_m": 2.0}, avoid_buildings=False),
             scene, StepContext(label="trees", base_dir=Path("."), tty=False))
    return scene


def glb_bytes(scene: Scene) -> bytes:
    out = io.BytesIO()
    build(scene, "nodes", 250.0).write_glb(out)
    return out.getvalue()


def baked(scene: Scene) -> Scene:
    """The same trees with every copy's geometry written out."""
    out = Scene(frame=scene.frame, materials=scene.materials)
    for node in scene.nodes:
        prim = node.primitives[0]
        k, n = len(node.instances), len(prim.vertices)
        faces = (prim.faces.astype(np.int64)[None] + (np.arange(k) * n)[:, None, None]).reshape(-1, 3)
        out.add(Node(node.name, [Primitive(node.instances.placed(prim.vertices).astype(np.float32), faces,
                                           prim.material, normals=np.tile(prim.normals, (k, 1)),
                                           uvs=np.tile(prim.uvs, (k, 1)))]))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trees", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    times, peer_times = [], []
    for _ in range(args.repeat):
        t = time.perf_counter()
        scene = place(args.trees)
        data = glb_bytes(scene)
        times.append(time.perf_counter() - t)
        flat = baked(scene)
        t = time.perf_counter()
        peer = glb_bytes(flat)
        peer_times.append(time.perf_counter() - t)
    trees = sum(len(n.instances) for n in scene.nodes)
    base = len(glb_bytes(place(8)))  # one tree of each species: the textures
    print(f"| | vcm (instanced) | peer (baked geometry) |\n| --- | --- | --- |\n"
          f"| {trees:,} trees placed and written | {statistics.median(times):.2f} s | "
          f"{statistics.median(peer_times):.2f} s (writing only) |\n"
          f"| GLB | {len(data) / 1e6:.1f} MB, {(len(data) - base) / trees:.0f} bytes per tree beside the "
          f"{base / 1e3:.0f} kB of textures | {len(peer) / 1e6:.1f} MB, "
          f"{(len(peer) - base) / trees:.0f} bytes per tree |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
