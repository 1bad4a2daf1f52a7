"""The PNG exporter's shadows: cast by the scene's sun onto flat ground, slopes and
other buildings, measured in the rendered picture."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from vcm_core.export.png import Renderer, RenderOptions
from vcm_core.scene import Camera, Material, Node, Primitive, Scene, Sun

POLE_HEIGHT = 10.0


def _box(name: str, size, centre, material: int = 1) -> Node:
    box = trimesh.creation.box(size)
    box.apply_translation(centre)
    return Node(name, [Primitive(box.vertices, box.faces, material)], kind="building")


def _scene(sun: Sun, *nodes: Node) -> Scene:
    scene = Scene()
    scene.materials[1] = Material(1, "grey", color=(0.6, 0.6, 0.6, 1.0))
    scene.materials[2] = Material(2, "slope", color=(0.6, 0.6, 0.6, 1.0), double_sided=True)
    scene.sun = sun
    for node in nodes:
        scene.add(node)
    return scene


def _top_view(scene: Scene, half_width: float, centre=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    height = 200.0
    fov = math.degrees(2 * math.atan(half_width / height))
    scene.cameras.append(Camera("top", (centre[0], centre[1] - 0.01, height), (centre[0], centre[1], 0.0),
                                yfov_deg=fov, aspect=1.0))
    return Renderer(scene, RenderOptions(width=900, height=900, camera="top")).compose()


def _shadow_points(picture, points, solid, surface) -> np.ndarray:
    """Points of ``surface`` (a mask over pixels) that the picture shows darker than the
    surface's lit brightness: the shadowed ones."""
    brightness = picture.astype(float).mean(axis=-1)
    on = surface & solid
    lit = np.percentile(brightness[on], 95)
    return points[on & (brightness < lit * 0.85)]


@pytest.mark.parametrize("azimuth, elevation", [(30.0, 25.0), (135.0, 45.0), (250.0, 65.0)])
def test_a_poles_shadow_points_away_from_the_sun_as_long_as_tan_zenith_times_height(azimuth, elevation):
    pole = _box("pole", (0.3, 0.3, POLE_HEIGHT), (0, 0, POLE_HEIGHT / 2))
    scene = _scene(Sun(azimuth_deg=azimuth, elevation_deg=elevation), pole)
    length = POLE_HEIGHT * math.tan(math.radians(90 - elevation))
    picture, points, solid = _top_view(scene, length + 6.0)
    shadow = _shadow_points(picture, points, solid, points[..., 2] < 0.01)
    xy = shadow[:, :2]
    away = math.radians(azimuth + 180.0)
    expected = np.array([math.sin(away), math.cos(away)])
    along = xy @ expected
    assert along.max() > 0.5 * length  # a shadow, on the far side
    tip = xy[along > along.max() - 0.3].mean(axis=0)
    direction = (math.degrees(math.atan2(tip[0], tip[1])) - math.degrees(away) + 180) % 360 - 180
    assert abs(direction) < 2.0
    # The tip lies where the ray over the pole's top edge meets the ground (at z = -0.05),
    # half the pole's width beyond its axis.
    assert along.max() == pytest.approx((POLE_HEIGHT + 0.05) * math.tan(math.radians(90 - elevation)) + 0.15,
                                        rel=0.03)


def test_shadows_fall_on_sloping_ground_where_the_rays_meet_it():
    slope_deg, elevation = 20.0, 30.0
    rise = math.tan(math.radians(slope_deg))
    ground = np.array([[-30, -30, -30 * rise], [30, -30, -30 * rise], [30, 30, 30 * rise], [-30, 30, 30 * rise]],
                      float)
    slope = Node("slope", [Primitive(ground, np.array([[0, 1, 2], [0, 2, 3]]), 2)], kind="terrain")
    pole = _box("pole", (0.3, 0.3, POLE_HEIGHT + 1.0), (0, 0, (POLE_HEIGHT - 1.0) / 2))  # foot in the ground
    scene = _scene(Sun(azimuth_deg=180.0, elevation_deg=elevation), slope, pole)
    picture, points, solid = _top_view(scene, 25.0)
    on_slope = np.abs(points[..., 2] - points[..., 1] * rise) < 0.05
    shadow = _shadow_points(picture, points, solid, on_slope)
    north = shadow[np.abs(shadow[:, 0]) < 0.5][:, 1]
    meets = POLE_HEIGHT / (math.tan(math.radians(elevation)) + rise)  # uphill: shorter than on the flat
    assert north.max() == pytest.approx(meets + 0.15, rel=0.03)


def test_a_tall_building_shadows_the_roof_of_a_low_one():
    tall = _box("tall", (4, 4, 20), (0, 0, 10))
    low = _box("low", (20, 6, 3), (0, 8, 1.5))
    scene = _scene(Sun(azimuth_deg=180.0, elevation_deg=45.0), tall, low)
    picture, points, solid = _top_view(scene, 20.0)
    roof = (np.abs(points[..., 2] - 3.0) < 0.05) & solid
    brightness = picture.astype(float).mean(axis=-1)
    behind = roof & (np.abs(points[..., 0]) < 1.5)  # straight north of the tall one
    aside = roof & (np.abs(points[..., 0]) > 5.0)
    assert behind.sum() > 50 and aside.sum() > 50
    assert np.median(brightness[behind]) < 0.8 * np.median(brightness[aside])


def test_no_sun_no_shadow():
    pole = _box("pole", (0.3, 0.3, POLE_HEIGHT), (0, 0, POLE_HEIGHT / 2))
    scene = _scene(Sun(azimuth_deg=180.0, elevation_deg=-5.0), pole)
    picture, points, solid = _top_view(scene, 20.0)
    ground = (points[..., 2] < 0.01) & solid
    brightness = picture.astype(float).mean(axis=-1)[ground]
    # Evenly lit by the sky alone (but for the few pixels at the pole's edge).
    assert np.percentile(brightness, 99.9) - np.percentile(brightness, 0.1) < 3
