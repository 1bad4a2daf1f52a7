"""PNG preview: the scene rendered offscreen with pyvista, lit by the scene's sun."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from vcm_core.framing import frame_camera
from vcm_core.scene import Scene


def _srgb(linear: tuple[float, ...]) -> tuple[float, float, float]:
    c = np.clip(np.asarray(linear[:3], dtype=np.float64), 0.0, 1.0)
    out = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return tuple(float(x) for x in out)


def _placed(node, prim) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """A primitive's vertices (float64), faces and UVs in the scene's frame, every copy of
    it where the node is instanced."""
    offset = np.asarray(node.translation, dtype=np.float64)
    if node.instances is None:
        return prim.vertices.astype(np.float64) + offset, prim.faces.astype(np.int64), prim.uvs
    k, n = len(node.instances), len(prim.vertices)
    faces = (prim.faces.astype(np.int64)[None] + (np.arange(k) * n)[:, None, None]).reshape(-1, 3)
    uvs = None if prim.uvs is None else np.tile(prim.uvs, (k, 1))
    return node.instances.placed(prim.vertices) + offset, faces, uvs


def _material_meshes(scene: Scene):
    import pyvista as pv

    grouped: dict[int, list] = {}
    for node in scene.nodes:
        for prim in node.primitives:
            if prim.triangle_count:
                grouped.setdefault(prim.material, []).append(_placed(node, prim))
    for material in sorted(grouped):
        parts = grouped[material]
        sizes = np.array([len(v) for v, _, _ in parts])
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        verts = np.concatenate([v for v, _, _ in parts])
        faces = np.concatenate([f.astype(np.int64) + s for (_, f, _), s in zip(parts, starts)])
        cells = np.hstack([np.full((len(faces), 1), 3, dtype=np.int64), faces]).ravel()
        mesh = pv.PolyData(verts, cells)
        if all(uv is not None for _, _, uv in parts):
            uv = np.concatenate([u for _, _, u in parts]).astype(np.float64)
            mesh.active_texture_coordinates = np.column_stack([uv[:, 0], 1.0 - uv[:, 1]])  # VTK's v points up
        yield material, mesh


def _shadow_mesh(scene: Scene, ground_z: float):
    """Every triangle projected along the sun's rays onto the ground plane.

    Planar projected shadows are exact on flat ground, deterministic, and free of
    the shadow-map acne and frustum edges that offscreen VTK shadow maps show.
    """
    import pyvista as pv

    sun = scene.sun.direction_to_sun()
    verts, faces, base = [], [], 0
    for node in scene.nodes:
        for prim in node.primitives:
            if not prim.triangle_count:
                continue
            v, f, _ = _placed(node, prim)
            t = (v[:, 2] - ground_z) / sun[2]
            flat = v - t[:, None] * sun[None, :]
            flat[:, 2] = ground_z
            verts.append(flat)
            faces.append(f + base)
            base += len(v)
    if not verts:
        return None
    f = np.concatenate(faces)
    cells = np.hstack([np.full((len(f), 1), 3, dtype=np.int64), f]).ravel()
    return pv.PolyData(np.concatenate(verts), cells)


def render_png(scene: Scene, path: Path, *, width: int = 1600, height: int = 1000,
               azimuth_deg: float = 150.0, elevation_deg: float = 40.0,
               background: str = "#dfe9f3", ground: bool = True, shadows: bool = True,
               fov_deg: float = 30.0) -> None:
    """Render ``scene`` to ``path`` as a PNG."""
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import pyvista as pv
    from PIL import Image

    plotter = pv.Plotter(off_screen=True, window_size=(width, height), lighting="none")
    plotter.set_background(background)
    bounds = scene.bounds()
    for material, mesh in _material_meshes(scene):
        mat = scene.materials.get(material)
        color = _srgb(mat.color) if mat else (0.8, 0.8, 0.8)
        if mat is not None and mat.texture_png and mesh.active_texture_coordinates is not None:
            import io

            picture = Image.open(io.BytesIO(mat.texture_png))
            if mat.alpha_cutoff is not None:  # cut, not blended, as glTF's MASK
                rgba = np.array(picture.convert("RGBA"))
                rgba[..., 3] = np.where(rgba[..., 3] >= 255 * mat.alpha_cutoff, 255, 0)
                texture = pv.Texture(rgba)
            else:
                texture = pv.Texture(np.asarray(picture.convert("RGB")))
            plotter.add_mesh(mesh, texture=texture, smooth_shading=False, ambient=0.4, diffuse=0.7,
                             specular=0.0)
        else:
            plotter.add_mesh(mesh, color=color, smooth_shading=False, ambient=0.4, diffuse=0.7,
                             specular=0.05)
    # A scene with a ground of its own (a terrain) stands on it: no flat plane, and no
    # shadows projected onto one.
    ground = ground and scene.ground is None
    if ground and bounds is not None:
        centre = bounds.mean(axis=0)
        size = float(max(bounds[1][0] - bounds[0][0], bounds[1][1] - bounds[0][1])) * 1.15 + 20.0
        plane = pv.Plane(center=(centre[0], centre[1], bounds[0][2] - 0.05), direction=(0, 0, 1),
                         i_size=size, j_size=size)
        plotter.add_mesh(plane, color=(0.86, 0.87, 0.84), ambient=0.45, diffuse=0.6, specular=0.0)
        shadow = _shadow_mesh(scene, bounds[0][2] + 0.02) if shadows else None
        if shadow is not None:
            plotter.add_mesh(shadow, color=(0.55, 0.57, 0.60), ambient=1.0, diffuse=0.0, specular=0.0,
                             lighting=False)
    cam = frame_camera(scene, azimuth_deg=azimuth_deg, elevation_deg=elevation_deg,
                       aspect=width / height, yfov_deg=fov_deg)
    plotter.camera.position = cam.position
    plotter.camera.focal_point = cam.target
    plotter.camera.up = (0.0, 0.0, 1.0)
    plotter.camera.view_angle = cam.yfov_deg
    target = np.asarray(cam.target)
    reach = float(np.linalg.norm(np.asarray(cam.position) - target))
    sun = pv.Light(position=tuple(target + scene.sun.direction_to_sun() * reach), focal_point=tuple(target),
                   color=scene.sun.color, intensity=1.0, light_type="scene light")
    sun.positional = False
    sky = pv.Light(position=tuple(target + np.array([0.0, 0.0, reach])), focal_point=tuple(target),
                   color=(0.85, 0.9, 1.0), intensity=0.25, light_type="scene light")
    sky.positional = False
    plotter.add_light(sun)
    plotter.add_light(sky)
    plotter.camera.clipping_range = (max(reach * 0.01, 0.1), reach * 4.0)
    image = plotter.screenshot(return_img=True)
    plotter.close()
    Image.fromarray(np.asarray(image)).save(path, format="PNG")
