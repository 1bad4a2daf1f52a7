"""The City Shader on a city of box buildings: the time to style it, the styled GLB's
size against the plain one, and a frame of each style against a render-only peer.

    .venv/bin/python benchmarks/styles.py [--city 100000] [--repeat 2]

vcm bakes each style into the scene (vertex colours, lines, textures, outlines), once;
any viewer then draws it with no shader of its own. The render-only peer is what pyvista
offers without geometry: its silhouette filter for lines, and a three-colour lookup
table over Lambert shading for cel (toon-like), which must run again in every frame.
The frame times compare one 1600 x 1000 render of vcm's styled scene (unlit, no shadows)
with the peer's of the plain scene. Medians of ``--repeat`` runs, styles taken in turn.
"""

from __future__ import annotations

import argparse
import copy
import io
import os
import statistics
import time
from pathlib import Path

import numpy as np
from cities import box_city

from vcm_city_shader.style import Style
from vcm_core.components import run_step
from vcm_core.context import StepContext
from vcm_core.export.gltf_scene import build
from vcm_core.export.png import Renderer, RenderOptions, view_for
from vcm_core.scene import Scene

STYLES = ("cel", "line", "hatching", "watercolour")


def styled(city: Scene, style: str) -> tuple[Scene, float]:
    scene = copy.deepcopy(city)
    checked, issues = Style.params.validate({"style": style}, ())
    assert not issues
    t0 = time.perf_counter()
    run_step(Style.configured(checked), scene, StepContext(label=style, base_dir=Path("."), tty=False,
                                                           stream=io.StringIO()))
    return scene, time.perf_counter() - t0


def glb_size(scene: Scene) -> int:
    out = io.BytesIO()
    build(scene).write_glb(out)
    return out.tell()


def peer_frame(city: Scene, style: str) -> float:
    """One pyvista frame of the plain city: silhouettes (line) or a 3-tone lookup table (cel)."""
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import pyvista as pv

    t0 = time.perf_counter()
    vertices = np.concatenate([p.vertices for n in city.nodes for p in n.primitives])
    starts = np.cumsum([0] + [len(p.vertices) for n in city.nodes for p in n.primitives][:-1])
    faces = np.concatenate([p.faces.astype(np.int64) + s for (n, p), s in
                            zip([(n, p) for n in city.nodes for p in n.primitives], starts)])
    mesh = pv.PolyData(vertices, np.hstack([np.full((len(faces), 1), 3), faces]).ravel())
    cam = view_for(city, RenderOptions())
    plotter = pv.Plotter(off_screen=True, window_size=(1600, 1000))
    if style == "line":
        plotter.add_mesh(mesh, color="white", silhouette=dict(color="black", line_width=1.5, feature_angle=30))
    else:
        normals = mesh.compute_normals(cell_normals=True, point_normals=False)["Normals"]
        light = city.sun.direction_to_sun()
        plotter.add_mesh(mesh, scalars=np.clip(normals @ light, 0, 1), n_colors=3, cmap="gray",
                         show_scalar_bar=False, lighting=False)
    plotter.camera.position, plotter.camera.focal_point, plotter.camera.up = cam.position, cam.target, (0, 0, 1)
    plotter.screenshot(return_img=True)
    plotter.close()
    return time.perf_counter() - t0


def our_frame(scene: Scene) -> float:
    t0 = time.perf_counter()
    Renderer(scene, RenderOptions(shadows=False)).render()
    return time.perf_counter() - t0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--city", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    city = box_city(args.city)
    plain = glb_size(city)
    print(f"{args.city:,} box buildings, {sum(n.triangle_count for n in city.nodes):,} triangles, "
          f"plain GLB {plain / 1e6:.1f} MB")
    times: dict[str, list[float]] = {s: [] for s in STYLES}
    scenes: dict[str, Scene] = {}
    for _ in range(args.repeat):
        for style in STYLES:
            scene, seconds = styled(city, style)
            times[style].append(seconds)
            scenes[style] = scene
    for style in STYLES:
        size = glb_size(scenes[style])
        print(f"{style:<12} styled in {statistics.median(times[style]):6.2f} s (goal 10 s), "
              f"GLB {size / 1e6:7.1f} MB = {size / plain:.2f}x the plain one")
        del scenes[style]
    if args.city <= 200_000:
        for style in ("cel", "line"):
            scene, _ = styled(city, style)
            ours = statistics.median(our_frame(scene) for _ in range(args.repeat))
            peer = statistics.median(peer_frame(city, style) for _ in range(args.repeat))
            print(f"frame, {style}: vcm's baked style {ours:.2f} s; pyvista's render-only "
                  f"{'silhouette' if style == 'line' else '3-tone lookup table'} {peer:.2f} s ({peer / ours:.2f}x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
