"""Offscreen pictures of heads with pyvista: single frames, contact sheets and animated GIFs."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

from vcm_core.atomic import atomic_write
from vcm_core.geometry.normals import vertex_normals
from vcm_face.head import HeadModel


class HeadRenderer:
    """One offscreen plotter showing one head, re-posed frame after frame (cheap per frame)."""

    def __init__(self, head: HeadModel, size: tuple[int, int] = (360, 420), yaw_deg: float = 0.0,
                 background: str = "#f4f1ec", focus: str = "face") -> None:
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
        import pyvista as pv

        self.head = head
        self.plotter = pv.Plotter(off_screen=True, window_size=list(size), lighting="three lights")
        self.plotter.set_background(background)
        self.meshes = {}
        for part, faces in head.parts.items():
            if not len(faces):
                continue
            used = np.unique(faces)
            local = np.searchsorted(used, faces)
            cells = np.hstack([np.full((len(local), 1), 3), local]).ravel()
            mesh = pv.PolyData(head.vertices[used].copy(), cells)
            mesh.point_data["Normals"] = vertex_normals(head.vertices[used], local)
            rgb = head.part_rgb(part)
            self.plotter.add_mesh(mesh, color=rgb, smooth_shading=True, specular=0.15 if part == "skin" else 0.5,
                                  specular_power=20, ambient=0.12, diffuse=0.85)
            self.meshes[part] = (mesh, used, local)
        lm = head.landmarks
        span = float(lm["crown"][2] - lm["neck"][2])
        if focus == "mouth":  # the lower face, close up
            centre = (lm["nose_tip"] + lm["chin"]) / 2.0
            distance, angle = span * 2.2, 12.0
        else:
            centre = (lm["crown"] + lm["chin"]) / 2.0
            centre[1] = (lm["nose_tip"][1] + lm["back"][1]) / 2.0
            centre[2] -= span * 0.06
            distance, angle = span * 4.6, 17.0
        yaw = np.radians(yaw_deg)
        direction = np.array([np.sin(yaw), -np.cos(yaw), 0.12])
        self.plotter.camera.position = tuple(centre + direction / np.linalg.norm(direction) * distance)
        self.plotter.camera.focal_point = tuple(centre)
        self.plotter.camera.up = (0.0, 0.0, 1.0)
        self.plotter.camera.view_angle = angle

    def frame(self, vertices: np.ndarray) -> np.ndarray:
        """An RGB image (h, w, 3 uint8) of the head with these vertex positions."""
        for mesh, used, local in self.meshes.values():
            v = vertices[used]
            mesh.points = v
            mesh.point_data["Normals"] = vertex_normals(v, local)
        self.plotter.render()
        return np.asarray(self.plotter.screenshot(return_img=True))[:, :, :3].copy()

    def close(self) -> None:
        self.plotter.close()


def label(image: np.ndarray, text: str) -> np.ndarray:
    """``image`` with ``text`` along its bottom edge, on a light band, in a font that scales
    with the image (a 14th of its height, at least 12 px) so a sheet reads at any size."""
    from PIL import Image, ImageDraw, ImageFont

    pic = Image.fromarray(image)
    draw = ImageDraw.Draw(pic)
    w, h = pic.size
    font = ImageFont.load_default(size=max(12, h // 14))
    ascent, descent = font.getmetrics()  # one baseline for every label, whatever its letters
    pad = max(6, h // 40)
    top = h - ascent - descent - 2 * pad
    draw.rectangle((0, top, w, h), fill=(250, 248, 244))
    draw.text((w / 2, top + pad + ascent), text, fill=(30, 30, 30), font=font, anchor="ms")
    return np.asarray(pic)


def caption(image: np.ndarray, text: str, emotion: str | None = None) -> np.ndarray:
    """``image`` with the words said so far (the last 48 characters) and the emotion on top."""
    from PIL import Image, ImageDraw

    pic = Image.fromarray(image)
    draw = ImageDraw.Draw(pic)
    w, h = pic.size
    shown = text if len(text) <= 48 else "..." + text[-45:]
    draw.rectangle((0, h - 28, w, h), fill=(250, 248, 244))
    draw.text((8, h - 22), shown, fill=(30, 30, 30))
    if emotion:
        draw.text((8, 8), emotion, fill=(120, 40, 40))
    return np.asarray(pic)


def contact_sheet(tiles: list[np.ndarray], columns: int, background=(244, 241, 236)) -> np.ndarray:
    h, w, _ = tiles[0].shape
    rows = -(-len(tiles) // columns)
    sheet = np.empty((rows * h, columns * w, 3), dtype=np.uint8)
    sheet[:] = background
    for i, tile in enumerate(tiles):
        r, c = divmod(i, columns)
        sheet[r * h:(r + 1) * h, c * w:(c + 1) * w] = tile
    return sheet


def write_png(path: Path, image: np.ndarray) -> None:
    from PIL import Image

    with atomic_write(path) as tmp:
        Image.fromarray(image).save(tmp, format="PNG", optimize=True)


def write_gif(path: Path, frames: Iterable[np.ndarray], fps: float,
              progress: Callable[[int], None] | None = None) -> int:
    """An animated GIF of ``frames``; returns the number of frames written."""
    from PIL import Image

    pictures = []
    for i, frame in enumerate(frames):
        pictures.append(Image.fromarray(frame).quantize(colors=128, method=Image.Quantize.MEDIANCUT, dither=0))
        if progress:
            progress(i + 1)
    if not pictures:
        raise ValueError("no frames")
    with atomic_write(path) as tmp:
        pictures[0].save(tmp, format="GIF", save_all=True, append_images=pictures[1:],
                         duration=round(1000 / fps), loop=0, optimize=False)
    return len(pictures)
