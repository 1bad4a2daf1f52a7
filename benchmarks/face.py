"""Speed of the face plugin: head build, keyframes, frames, GLB size and write time.

    .venv/bin/python benchmarks/face.py

The peer for the GLB write is trimesh's own GLB exporter, timed on the same head's
static mesh in the same run (it writes no skin, morph targets or clip, so the ratio
says what the rigged, animated file costs over the bare mesh). The keyframer goal is
under 10 ms for a 20-word message after warm-up.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def timed(fn, repeat: int) -> list[float]:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def main() -> None:
    import trimesh

    from vcm_core.export.gltf_scene import build
    from vcm_face.assets import ensure_assets
    from vcm_face.head import build_head
    from vcm_face.keyframer import keyframe
    from vcm_face.phonemes import dictionary
    from vcm_face.sampling import sample
    from vcm_face.talk import analyser, perform, talking_scene

    root = ensure_assets() / "head"
    builds = timed(lambda: build_head(root), 3)
    head = build_head(root)
    t0 = time.perf_counter()
    dictionary()
    dict_s = time.perf_counter() - t0
    text = ("I am so happy to see you again after all this time, and I cannot wait to hear everything "
            "about your trip!")
    words = len(text.split())
    component = analyser()
    analysis = component.analyse(text, "bench") if component else None
    for _ in range(50):
        keyframe(text, analysis)
    keys = np.array(timed(lambda: keyframe(text, analysis), 500)) * 1000
    perf = keyframe(text, analysis)
    frames_s = statistics.median(timed(lambda: sample(perf, head), 20))
    messages = perform(head, [text])
    scene = talking_scene(head, messages)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "talk.glb"
        write = statistics.median(timed(lambda: path.write_bytes(build(scene).glb()), 5))
        size = path.stat().st_size
        mesh = trimesh.Trimesh(head.vertices, np.concatenate(list(head.parts.values())), process=False)
        peer_path = Path(tmp) / "peer.glb"
        peer = statistics.median(timed(lambda: mesh.export(peer_path), 5))
        peer_size = peer_path.stat().st_size
    print(f"head build (OBJ, 52 targets, rig, weights): median {statistics.median(builds) * 1000:7.1f} ms "
          f"({len(head.vertices)} vertices, {sum(len(f) for f in head.parts.values())} triangles, "
          f"{len(head.rig.names)} joints)")
    print(f"CMU dictionary load (once per process):     {dict_s * 1000:7.1f} ms")
    p99 = np.percentile(keys, 99)
    print(f"keyframes, {words}-word message (warm):      median {np.median(keys):6.2f} ms, "
          f"p99 {p99:6.2f} ms  (goal < 10 ms: {'met' if p99 < 10 else 'NOT met'})")
    print(f"frames at 30 fps ({perf.duration:.1f} s clip):        median {frames_s * 1000:7.1f} ms")
    print(f"GLB (skinned, 68 targets, 1 clip):          {size / 1e6:6.2f} MB, write {write * 1000:6.1f} ms")
    print(f"peer trimesh GLB (static mesh only):        {peer_size / 1e6:6.2f} MB, write {peer * 1000:6.1f} ms")
    print(f"ratio vcm / trimesh:                        size {size / peer_size:5.2f}x, time {write / peer:5.2f}x")


if __name__ == "__main__":
    sys.exit(main())
