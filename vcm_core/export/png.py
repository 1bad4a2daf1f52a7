"""PNG preview: the scene rendered offscreen with pyvista (VTK), lit by the scene's sun.

A picture is composed from a few plain renders, so that it needs no custom shader:

1. the scene lit by the sun and the sky, and its depth buffer (every pixel's
   point in the scene);
2. the scene lit by the sky alone: what a pixel looks like in shadow;
3. a depth map seen from the sun (a shadow map): a pixel is in shadow where
   something stands nearer the sun than its point, on flat ground, terrain and
   roofs alike;
4. where materials give off light (windows at night), the scene with only
   that light.

Shadowed pixels take render 2, the rest render 1; render 4 is added, then the
atmosphere's fog blends each pixel towards the fog's colour by its distance.
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vcm_core.colour import srgb_bytes, to_srgb
from vcm_core.framing import frame_camera, framed_bounds
from vcm_core.scene import SKY_KIND, Camera, Material, Scene

#: The shadow map's texels: as fine as this (metres), within the size limits below.
SHADOW_TEXEL_M = 0.25
SHADOW_MAP_MIN_PX = 1024
SHADOW_MAP_MAX_PX = 4096
#: How far (in shadow-map texels) a point must lie behind the sun's nearest surface to
#: count as shadowed: the slack that keeps lit surfaces from shadowing themselves.
SHADOW_BIAS_TEXELS = 2.0
#: The most a grazing surface widens that slack, in multiples of it.
SHADOW_MAX_SLOPE = 12.0
#: The flat ground reaches this share of the framed content's longer side beyond it,
#: and no less than the minimum.
GROUND_MARGIN_SHARE = 0.08
GROUND_MARGIN_MIN_M = 20.0
#: Material lighting in renders: a share of flat light plus the lights' diffuse share.
AMBIENT = 0.4
DIFFUSE = 0.7
#: The sky light's strength beside a sun of strength 1.
SKY_LIGHT = 0.25


def _srgb(linear: tuple[float, ...]) -> tuple[float, float, float]:
    out = to_srgb(linear[:3])
    return (float(out[0]), float(out[1]), float(out[2]))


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


@dataclass
class _Part:
    """One material's triangles, as one VTK mesh."""

    material: int
    mesh: Any  # pyvista.PolyData (pyvista is imported only when rendering)
    casts_shadow: bool
    smooth: bool = False  # shaded with its point normals (skinned surfaces: heads)


def _parts(scene: Scene) -> Iterator[_Part]:
    """Each material's triangles (its shadow-casting and sky parts apart) as one mesh, with
    their texture coordinates, and their vertex colours times the material's as sRGB bytes."""
    import pyvista as pv

    grouped: dict[tuple[int, bool, bool], list] = {}
    normals: dict[tuple[int, bool, bool], list] = {}
    for node in scene.nodes:
        casts = node.kind != SKY_KIND
        for prim in node.primitives:
            if prim.triangle_count:
                # Skinned surfaces (heads) are drawn smooth with their normals, as viewers
                # draw them; everything else keeps its faces flat.
                smooth = node.skeleton is not None and prim.normals is not None and node.instances is None
                key = (prim.material, casts, smooth)
                grouped.setdefault(key, []).append((*_placed(node, prim), _colors(node, prim)))
                if smooth:
                    normals.setdefault(key, []).append(prim.normals)
    for material, casts, smooth in sorted(grouped):
        parts = grouped[(material, casts, smooth)]
        sizes = np.array([len(v) for v, _, _, _ in parts])
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        verts = np.concatenate([v for v, _, _, _ in parts])
        faces = np.concatenate([f.astype(np.int64) + s for (_, f, _, _), s in zip(parts, starts)])
        cells = np.hstack([np.full((len(faces), 1), 3, dtype=np.int64), faces]).ravel()
        mesh = pv.PolyData(verts, cells)
        if all(uv is not None for _, _, uv, _ in parts):
            uv = np.concatenate([u for _, _, u, _ in parts]).astype(np.float64)
            mesh.active_texture_coordinates = np.column_stack([uv[:, 0], 1.0 - uv[:, 1]])  # VTK's v points up
        if any(c is not None for _, _, _, c in parts):  # baked tones, times the material's colour
            colors = np.concatenate([c if c is not None else np.ones((len(v), 3)) for v, _, _, c in parts])
            mat = scene.materials.get(material)
            mesh.point_data["rgb"] = srgb_bytes(colors * np.asarray(mat.color[:3] if mat else (1.0, 1.0, 1.0)))
        if smooth:
            mesh.point_data["Normals"] = np.concatenate(normals[(material, casts, smooth)]).astype(np.float64)
            mesh.point_data.active_normals_name = "Normals"
        yield _Part(material, mesh, casts, smooth)


def _colors(node, prim) -> np.ndarray | None:
    """A primitive's vertex colours (linear RGB, float64), every copy's where instanced."""
    if prim.colors is None:
        return None
    rgb = np.asarray(prim.colors, dtype=np.float64)[:, :3]
    return np.tile(rgb, (len(node.instances), 1)) if node.instances is not None else rgb


def _line_meshes(scene: Scene) -> list[tuple[int, float, object]]:
    """Every node's lines as (material, width in pixels, VTK mesh), one per material and width."""
    import pyvista as pv

    grouped: dict[tuple[int, float], list] = {}
    for node in scene.nodes:
        for lines in node.lines:
            if len(lines.segments):
                grouped.setdefault((lines.material, lines.width_px), []).append(
                    (lines.vertices + np.asarray(node.translation, dtype=np.float64), lines.segments))
    out = []
    for material, width in sorted(grouped):
        parts = grouped[(material, width)]
        starts = np.concatenate([[0], np.cumsum([len(v) for v, _ in parts])[:-1]])
        verts = np.concatenate([v for v, _ in parts])
        segments = np.concatenate([seg.astype(np.int64) + s for (_, seg), s in zip(parts, starts)])
        cells = np.hstack([np.full((len(segments), 1), 2, dtype=np.int64), segments]).ravel()
        out.append((material, width, pv.PolyData(verts, lines=cells)))
    return out


def _texture(png: bytes, cutoff: float | None):
    """A VTK texture of the image, mipmapped and filtered as glTF viewers sample it."""
    import pyvista as pv
    from PIL import Image

    picture = Image.open(io.BytesIO(png))
    if cutoff is not None:  # cut, not blended, as glTF's MASK
        rgba = np.array(picture.convert("RGBA"))
        rgba[..., 3] = np.where(rgba[..., 3] >= 255 * cutoff, 255, 0)
        texture = pv.Texture(rgba)
    else:
        texture = pv.Texture(np.asarray(picture.convert("RGB")))
    texture.mipmap = True
    texture.interpolate = True
    return texture


def _scaled_uvs(mesh, scale: float):
    """A copy of ``mesh`` whose texture coordinates repeat ``1 / scale`` times as often."""
    copy = mesh.copy()
    uv = np.asarray(mesh.active_texture_coordinates, dtype=np.float64)
    copy.active_texture_coordinates = np.column_stack([uv[:, 0] * scale, 1.0 - (1.0 - uv[:, 1]) * scale])
    return copy


def _add_part(plotter, part: _Part, mat: Material | None, *, lit: bool = True) -> None:
    """``part`` as its material asks: coloured or textured, masked, unlit, culled when one-sided."""
    culling = None if mat is None or mat.double_sided else "back"
    unlit = mat is not None and mat.unlit
    shading = dict(ambient=1.0, diffuse=0.0, specular=0.0, lighting=False) if unlit or not lit else \
        dict(ambient=AMBIENT, diffuse=DIFFUSE, specular=0.0)
    if mat is not None and mat.texture_png and part.mesh.active_texture_coordinates is not None:
        plotter.add_mesh(part.mesh, texture=_texture(mat.texture_png, mat.alpha_cutoff), smooth_shading=False,
                         culling=culling, **shading)
    elif "rgb" in part.mesh.point_data:  # baked tones
        plotter.add_mesh(part.mesh, scalars="rgb", rgb=True, smooth_shading=part.smooth, culling=culling, **shading)
    else:
        color = _srgb(mat.color) if mat else (0.8, 0.8, 0.8)
        plotter.add_mesh(part.mesh, color=color, smooth_shading=part.smooth, culling=culling, **shading)


def _grab(plotter, buffer: str) -> np.ndarray:
    """Render, then read the window's ``"rgb"`` (uint8, (h, w, 3)) or ``"depth"`` buffer
    (float64, 0 near to 1 far), top row first."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

    plotter.render_window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(plotter.render_window)
    if buffer == "depth":
        grab.SetInputBufferTypeToZBuffer()
    else:
        grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    image = grab.GetOutput()
    width, height, _ = image.GetDimensions()
    values = vtk_to_numpy(image.GetPointData().GetScalars())
    if buffer == "depth":
        return values.reshape(height, width)[::-1].astype(np.float64)
    return values.reshape(height, width, -1)[::-1, :, :3].copy()


def _projection(plotter, aspect: float) -> np.ndarray:
    """The camera's world-to-clip matrix (clip coordinates in [-1, 1]^3)."""
    m = plotter.camera.GetCompositeProjectionTransformMatrix(aspect, -1, 1)
    return np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])


def _unproject(depth: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """Every pixel's point in the scene, (h, w, 3), from the depth buffer."""
    h, w = depth.shape
    x = (np.arange(w) + 0.5) / w * 2.0 - 1.0
    y = 1.0 - (np.arange(h) + 0.5) / h * 2.0
    clip = np.stack([np.broadcast_to(x[None, :], (h, w)), np.broadcast_to(y[:, None], (h, w)),
                     depth * 2.0 - 1.0, np.ones((h, w))], axis=-1)
    world = clip @ np.linalg.inv(matrix).T
    return world[..., :3] / world[..., 3:4]


def _place_camera(plotter, cam: Camera) -> float:
    """Point the plotter's camera as ``cam``; returns its distance to the target."""
    plotter.camera.position = cam.position
    plotter.camera.focal_point = cam.target
    plotter.camera.up = (0.0, 0.0, 1.0)
    plotter.camera.view_angle = cam.yfov_deg
    return float(np.linalg.norm(np.asarray(cam.position) - np.asarray(cam.target)))


def _sun_view(bounds: np.ndarray,
              towards_sun: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float, float]:
    """An orthographic view down the sun's rays that holds ``bounds``: its centre, its
    eye, its up direction, half its width, and its near and far planes (metres from the eye)."""
    centre = bounds.mean(axis=0)
    corners = np.array([[x, y, z] for x in bounds[:, 0] for y in bounds[:, 1] for z in bounds[:, 2]]) - centre
    reach = float(np.linalg.norm(bounds[1] - bounds[0])) + 10.0
    eye = centre + towards_sun * reach
    up = np.array([0.0, 0.0, 1.0]) if abs(towards_sun[2]) < 0.99 else np.array([0.0, 1.0, 0.0])
    right = np.cross(-towards_sun, up)
    right /= np.linalg.norm(right)
    up = np.cross(right, -towards_sun)
    half = float(max(np.abs(corners @ right).max(), np.abs(corners @ up).max())) * 1.01 + 0.5
    along = reach - corners @ towards_sun
    return centre, eye, up, half, max(float(along.min()) - 1.0, 0.1), float(along.max()) + 1.0


class _ShadowMap:
    """Depths of the scene seen from the sun, and the test of a point against them."""

    def __init__(self, scene: Scene, parts: list[_Part], bounds: np.ndarray, pixel_m: float) -> None:
        import pyvista as pv

        towards_sun = scene.sun.direction_to_sun()
        centre, eye, up, half, near, far = _sun_view(bounds, towards_sun)
        # Texels half a picture's pixel (where the camera looks) are as fine as it shows.
        texel = max(SHADOW_TEXEL_M, pixel_m / 2.0)
        self.size = int(min(max(math.ceil(2 * half / texel), SHADOW_MAP_MIN_PX), SHADOW_MAP_MAX_PX))
        self.texel_m = 2 * half / self.size
        plotter = pv.Plotter(off_screen=True, window_size=(self.size, self.size), lighting="none")
        for part in parts:
            if part.casts_shadow:
                mat = scene.materials.get(part.material)
                _add_part(plotter, part, mat, lit=False)
        plotter.camera.position = tuple(eye)
        plotter.camera.focal_point = tuple(centre)
        plotter.camera.up = tuple(up)
        plotter.camera.parallel_projection = True
        plotter.camera.parallel_scale = half
        plotter.camera.clipping_range = (near, far)
        self.depth = _grab(plotter, "depth")
        self.matrix = _projection(plotter, 1.0)
        self.bias = SHADOW_BIAS_TEXELS * self.texel_m / (far - near) * 2.0  # in clip units
        plotter.close()

    def shade(self, points: np.ndarray, slope: np.ndarray | None = None) -> np.ndarray:
        """How much of each point (..., 3) lies in shadow, 0-1, with 2x2 texels filtered.

        ``slope`` (the tangent of the angle between each point's surface and the sun's
        rays' normal) widens the slack on surfaces the rays graze, whose depth changes by
        many texels' worth within one texel.
        """
        flat = points.reshape(-1, 3)
        bias = self.bias * (1.0 + (np.zeros(len(flat)) if slope is None else
                                   np.minimum(slope.reshape(-1), SHADOW_MAX_SLOPE)))
        clip = np.column_stack([flat, np.ones(len(flat))]) @ self.matrix.T
        clip = clip[:, :3] / clip[:, 3:4]
        n = self.size
        fx = (clip[:, 0] + 1.0) / 2.0 * n - 0.5
        fy = (1.0 - clip[:, 1]) / 2.0 * n - 0.5
        x0, y0 = np.floor(fx).astype(np.int64), np.floor(fy).astype(np.int64)
        tx, ty = fx - x0, fy - y0
        z = clip[:, 2]
        dark = np.zeros(len(flat))
        for dx, dy, weight in ((0, 0, (1 - tx) * (1 - ty)), (1, 0, tx * (1 - ty)),
                               (0, 1, (1 - tx) * ty), (1, 1, tx * ty)):
            xs, ys = x0 + dx, y0 + dy
            inside = (xs >= 0) & (xs < n) & (ys >= 0) & (ys < n)
            occluder = np.ones(len(flat))
            occluder[inside] = self.depth[ys[inside], xs[inside]] * 2.0 - 1.0
            dark += weight * (z > occluder + bias)
        return dark.reshape(points.shape[:-1])


@dataclass
class RenderOptions:
    """What the ``png`` output's options ask of a render (see its parameters)."""

    width: int = 1600
    height: int = 1000
    azimuth_deg: float = 150.0
    elevation_deg: float = 40.0
    fov_deg: float = 30.0
    background: str | None = None  # None: the atmosphere's sky
    ground: bool = True
    shadows: bool = True
    camera: str | None = None  # a named camera of the scene, else framed on the buildings


def view_for(scene: Scene, options: RenderOptions) -> Camera:
    """The camera a render uses: the named one (with the picture's aspect), or a framing one."""
    if options.camera is not None:
        for cam in scene.cameras:
            if cam.name == options.camera:
                return Camera(cam.name, cam.position, cam.target, cam.yfov_deg, options.width / options.height)
        raise KeyError(options.camera)
    return frame_camera(scene, azimuth_deg=options.azimuth_deg, elevation_deg=options.elevation_deg,
                        aspect=options.width / options.height, yfov_deg=options.fov_deg)


class Renderer:
    """Renders one scene, perhaps many times under different suns (a time-lapse): the
    meshes are built once."""

    def __init__(self, scene: Scene, options: RenderOptions) -> None:
        import pyvista as pv

        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
        self.scene, self.options = scene, options
        self.parts = list(_parts(scene))
        self.lines = _line_meshes(scene)
        self.bounds = framed_bounds(scene)
        if options.ground and scene.ground is None and self.bounds is not None:
            self.parts.append(_Part(-1, _ground_plane(pv, self.bounds), True))
        self.shadow_bounds = _union([p.mesh.bounds for p in self.parts if p.casts_shadow])
        self.geometry_bounds = _union([p.mesh.bounds for p in self.parts if p.material != -1])  # not the plane

    def _material(self, part: _Part) -> Material | None:
        if part.material == -1:
            return _GROUND
        return self.scene.materials.get(part.material)

    def _depth_range(self, cam: Camera) -> tuple[float, float]:
        """Near and far planes that hold the whole scene, the near one as far out as the
        nearest of what is framed allows: the depth buffer's precision, which the shadow
        test reads and which keeps land cover off the ground beneath it, depends on it."""
        everything = self.geometry_bounds
        if everything is None:
            return 0.1, 1000.0
        eye = np.asarray(cam.position)

        def reach(bounds: np.ndarray) -> tuple[float, float]:
            gap = np.maximum(np.maximum(bounds[0] - eye, eye - bounds[1]), 0.0)
            corners = np.array([[x, y, z] for x in bounds[:, 0] for y in bounds[:, 1] for z in bounds[:, 2]])
            return float(np.linalg.norm(gap)), float(np.linalg.norm(corners - eye, axis=1).max())

        content = self.shadow_bounds if self.shadow_bounds is not None else everything
        nearest, content_far = reach(content)
        far = reach(everything)[1] * 1.05 + 1.0
        return max(nearest * 0.9, content_far * 1e-4, 0.05), far

    def _plotter(self, cam: Camera, *, emissive_only: bool = False):
        import pyvista as pv

        o = self.options
        plotter = pv.Plotter(off_screen=True, window_size=(o.width, o.height), lighting="none")
        reach = _place_camera(plotter, cam)
        plotter.camera.clipping_range = self._depth_range(cam)
        for part in self.parts:
            mat = self._material(part)
            if emissive_only:
                _add_emissive(plotter, part, mat)
            else:
                _add_part(plotter, part, mat)
        for material, width, mesh in self.lines:
            mat = self.scene.materials.get(material)
            color = (0.0, 0.0, 0.0) if emissive_only or mat is None else _srgb(mat.color)
            plotter.add_mesh(mesh, color=color, line_width=width, lighting=False)
        return plotter, reach

    def render(self) -> np.ndarray:
        """The picture, (height, width, 3) uint8."""
        return self.compose()[0]

    def compose(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The picture, every pixel's point in the scene (h, w, 3) and whether it shows
        geometry at all (h, w), not the sky."""
        import pyvista as pv

        scene, atmosphere = self.scene, self.scene.atmosphere
        cam = view_for(scene, self.options)
        plotter, reach = self._plotter(cam)
        if self.options.background is not None:
            plotter.set_background(self.options.background)
        else:
            plotter.set_background(_srgb(atmosphere.sky_horizon), top=_srgb(atmosphere.sky_zenith))
        target = np.asarray(cam.target)
        sky = pv.Light(position=tuple(target + np.array([0.0, 0.0, reach])), focal_point=tuple(target),
                       color=atmosphere.sky_light,
                       intensity=SKY_LIGHT * atmosphere.sky_strength, light_type="scene light")
        sky.positional = False
        plotter.add_light(sky)
        _ambient(plotter, atmosphere.sky_strength)
        sun_up = scene.sun.up and atmosphere.sun_strength > 0
        sun = None
        if sun_up:
            sun = pv.Light(position=tuple(target + scene.sun.direction_to_sun() * reach), focal_point=tuple(target),
                           color=scene.sun.color, intensity=atmosphere.sun_strength, light_type="scene light")
            sun.positional = False
            plotter.add_light(sun)
        picture = _grab(plotter, "rgb").astype(np.float64)
        depth = _grab(plotter, "depth")
        solid = depth < 1.0
        points = _unproject(depth, _projection(plotter, self.options.width / self.options.height))
        if sun is not None and self.options.shadows and self.shadow_bounds is not None:
            sun.switch_off()
            in_shade = _grab(plotter, "rgb").astype(np.float64)
            pixel_m = 2.0 * reach * math.tan(math.radians(cam.yfov_deg) / 2.0) / self.options.height
            shadow_map = _ShadowMap(scene, self.parts, self.shadow_bounds, pixel_m)
            dark = shadow_map.shade(points, _slope_to(points, scene.sun.direction_to_sun())) * solid
            picture = picture * (1.0 - dark[..., None]) + in_shade * dark[..., None]
        plotter.close()
        if any(m.emissive_png is not None or any(m.emissive) for m in scene.materials.values()):
            glow, _ = self._plotter(cam, emissive_only=True)
            glow.set_background((0.0, 0.0, 0.0))
            picture = picture + _grab(glow, "rgb").astype(np.float64)
            glow.close()
        if atmosphere.fog is not None:
            distance = np.linalg.norm(points - np.asarray(cam.position), axis=-1)
            keep = np.where(solid, atmosphere.fog.visibility(distance), 1.0)[..., None]
            fog = np.array(_srgb(atmosphere.fog.color)) * 255.0
            picture = picture * keep + fog * (1.0 - keep)
        return np.clip(np.rint(picture), 0, 255).astype(np.uint8), points, solid


def _union(boxes: list) -> np.ndarray | None:
    """The box holding VTK bounds ``(xmin, xmax, ymin, ymax, zmin, zmax)``, as [[min], [max]]."""
    if not boxes:
        return None
    b = np.array(boxes, dtype=np.float64)
    return np.array([b[:, 0::2].min(axis=0), b[:, 1::2].max(axis=0)])


_GROUND = Material(id=-1, name="ground", color=(0.69, 0.71, 0.66, 1.0))


def _ground_plane(pv, bounds: np.ndarray):
    """A flat ground under the framed content, with a margin."""
    size = bounds[1][:2] - bounds[0][:2]
    margin = float(max(size.max() * GROUND_MARGIN_SHARE, GROUND_MARGIN_MIN_M))
    centre = bounds.mean(axis=0)
    return pv.Plane(center=(centre[0], centre[1], bounds[0][2] - 0.05), direction=(0, 0, 1),
                    i_size=float(size[0]) + 2 * margin, j_size=float(size[1]) + 2 * margin)


def _slope_to(points: np.ndarray, towards: np.ndarray) -> np.ndarray:
    """Per pixel, the tangent of the angle between its surface's normal (from its
    neighbours' points) and ``towards``."""
    dx = np.zeros_like(points)
    dy = np.zeros_like(points)
    dx[:, :-1] = points[:, 1:] - points[:, :-1]
    dy[:-1] = points[1:] - points[:-1]
    normal = np.cross(dx, dy)
    length = np.linalg.norm(normal, axis=-1)
    cos = np.abs(normal @ towards) / np.maximum(length, 1e-12)
    cos = np.where(length > 0, np.clip(cos, 1e-3, 1.0), 1.0)
    return np.sqrt(1.0 - cos * cos) / cos


def _ambient(plotter, strength: float) -> None:
    """Scale every actor's flat (ambient) light by the atmosphere's sky strength."""
    for actor in plotter.renderer.actors.values():
        prop = actor.GetProperty()
        if prop.GetLighting():
            prop.SetAmbient(AMBIENT * strength)


def _add_emissive(plotter, part: _Part, mat: Material | None) -> None:
    """``part`` in the light it gives off alone: black where it gives none (it still hides
    what stands behind it)."""
    culling = None if mat is None or mat.double_sided else "back"
    flat = dict(ambient=1.0, diffuse=0.0, specular=0.0, lighting=False, smooth_shading=False, culling=culling)
    if mat is not None and mat.emissive_png is not None and part.mesh.active_texture_coordinates is not None:
        from PIL import Image

        rgb = np.asarray(Image.open(io.BytesIO(mat.emissive_png)).convert("RGB"), dtype=np.float64)
        rgb = np.clip(rgb * np.array(_srgb(mat.emissive)), 0, 255).astype(np.uint8) if any(mat.emissive) else rgb
        import pyvista as pv

        plotter.add_mesh(_scaled_uvs(part.mesh, mat.emissive_uv_scale), texture=pv.Texture(rgb), **flat)
    elif mat is not None and any(mat.emissive):
        plotter.add_mesh(part.mesh, color=_srgb(mat.emissive), **flat)
    else:
        plotter.add_mesh(part.mesh, color=(0.0, 0.0, 0.0), **flat)


def render_png(scene: Scene, path: Path, **options) -> None:
    """Render ``scene`` to ``path`` as a PNG (options: :class:`RenderOptions`)."""
    from PIL import Image

    image = Renderer(scene, RenderOptions(**options)).render()
    Image.fromarray(image).save(path, format="PNG")
