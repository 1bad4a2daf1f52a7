"""The PNG preview: a real offscreen render, framed on the scene, lit by its sun."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from vcm_core.export.png import render_png
from vcm_core.framing import frame_camera
from vcm_core.testing.contracts import sample_scene


def test_render_shows_the_scene(tmp_path):
    path = tmp_path / "p.png"
    render_png(sample_scene(), path, width=320, height=200)
    img = np.asarray(Image.open(path).convert("RGB")).astype(int)
    assert img.shape == (200, 320, 3)
    background = np.array([0xDF, 0xE9, 0xF3])
    differs = np.abs(img - background).sum(axis=2) > 30
    assert 0.05 < differs.mean() < 0.95  # something is drawn, and it is framed, not clipped
    # The scene is in the middle of the picture.
    assert differs[80:120, 120:200].mean() > 0.5


def test_sun_side_is_brighter(tmp_path):
    scene = sample_scene()
    means = []
    for azimuth in (150.0, 330.0):  # sun behind the camera, then in front of it
        scene.sun.azimuth_deg = azimuth
        path = tmp_path / f"{azimuth}.png"
        render_png(scene, path, width=320, height=200, azimuth_deg=150.0, ground=False)
        img = np.asarray(Image.open(path).convert("L")).astype(float)
        means.append(img[70:130, 100:220].mean())
    assert means[0] > means[1] + 5


def test_same_scene_same_png(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    render_png(sample_scene(), a, width=256, height=160)
    render_png(sample_scene(), b, width=256, height=160)
    assert a.read_bytes() == b.read_bytes()


def test_camera_frames_all_corners():
    scene = sample_scene()
    cam = frame_camera(scene, aspect=1.6)
    bounds = scene.bounds()
    eye, target = np.array(cam.position), np.array(cam.target)
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, [0, 0, 1])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    tan_v = np.tan(np.radians(cam.yfov_deg) / 2)
    for x in bounds[:, 0]:
        for y in bounds[:, 1]:
            for z in bounds[:, 2]:
                d = np.array([x, y, z]) - eye
                depth = d @ forward
                assert abs(d @ up) / depth <= tan_v + 1e-9
                assert abs(d @ right) / depth <= tan_v * 1.6 + 1e-9


def _strip_city():
    """A long strip of buildings along a coast (as Monaco is), on land cover five times as wide."""
    import trimesh

    from vcm_core.scene import Node, Primitive, Scene

    scene = Scene()
    scene.material(1, "wall")
    for i in range(40):
        box = trimesh.creation.box((20, 20, 15))
        box.apply_translation((i * 50.0, (i % 3) * 30.0, 7.5))
        scene.add(Node(f"b{i}", [Primitive(box.vertices, box.faces, 1)], kind="building"))
    ground = np.array([[-5000, -5000, 0.02], [5000, -5000, 0.02], [5000, 5000, 0.02], [-5000, 5000, 0.02]], float)
    scene.add(Node("sea", [Primitive(ground, np.array([[0, 1, 2], [0, 2, 3]]), 1)], kind="landcover"))
    return scene


def test_pictures_frame_the_buildings_not_the_ground_around_them():
    scene = _strip_city()
    framed = frame_camera(scene)
    without_ground = frame_camera(type(scene)(nodes=[n for n in scene.nodes if n.kind == "building"]))
    assert framed.position == without_ground.position and framed.target == without_ground.target


def test_the_flat_ground_covers_the_buildings_with_a_margin_only():
    from vcm_core.export.png import Renderer, RenderOptions

    scene = _strip_city()
    renderer = Renderer(scene, RenderOptions(width=320, height=200))
    plane = renderer.parts[-1]
    assert plane.material == -1
    x0, x1, y0, y1, _, _ = plane.mesh.bounds
    # Buildings span x -10..1960, y -10..70: a margin of 8% of the longer side each way.
    assert x0 == pytest.approx(-10 - 0.08 * 1970, abs=0.5) and x1 == pytest.approx(1960 + 0.08 * 1970, abs=0.5)
    assert y0 == pytest.approx(-10 - 0.08 * 1970, abs=0.5)
    image = renderer.render()
    # The strip fills the picture's width, not a tenth of it.
    walls = np.abs(image.astype(int) - image[0, 0].astype(int)).sum(axis=2) > 40
    columns = np.flatnonzero(walls.any(axis=0))
    assert columns.max() - columns.min() > 0.6 * image.shape[1]
