"""A camera that frames what a picture of the scene should show (its buildings): the
preview's view, also exported to glTF."""

from __future__ import annotations

import math

import numpy as np

from vcm_core.scene import SKY_KIND, Camera, Scene

#: What a picture frames when the scene has them; the ground, land cover and sky
#: extend beyond and would shrink the city to a corner of the picture.
FRAMED_KINDS = ("building",)
#: Never framed: a sky dome surrounds everything.
UNFRAMED_KINDS = (SKY_KIND,)


def framed_bounds(scene: Scene) -> np.ndarray | None:
    """The bounds a picture frames: the buildings' when there are any, else everything
    but the sky."""
    kinds = {node.kind for node in scene.nodes}
    if kinds & set(FRAMED_KINDS):
        nodes = [n for n in scene.nodes if n.kind in FRAMED_KINDS]
    else:
        nodes = [n for n in scene.nodes if n.kind not in UNFRAMED_KINDS]
    return Scene(nodes=nodes).bounds()


def frame_camera(scene: Scene, *, azimuth_deg: float = 200.0, elevation_deg: float = 35.0,
                 yfov_deg: float = 30.0, aspect: float = 16 / 10, name: str = "preview",
                 bounds: np.ndarray | None = None) -> Camera:
    """A camera looking at what the scene frames (:func:`framed_bounds`) from the given direction.

    ``azimuth_deg`` is where the camera stands as seen from the scene's centre,
    clockwise from north; the default stands south-south-west, looking north-east,
    so north is up-right in the picture. ``bounds`` replace the framed bounds.
    """
    bounds = framed_bounds(scene) if bounds is None else bounds
    if bounds is None:
        bounds = np.array([[-10.0, -10.0, 0.0], [10.0, 10.0, 10.0]])
    centre = bounds.mean(axis=0)
    az, el = math.radians(azimuth_deg), math.radians(elevation_deg)
    back = np.array([math.sin(az) * math.cos(el), math.cos(az) * math.cos(el), math.sin(el)])
    right = np.cross(-back, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, -back)
    tan_v = math.tan(math.radians(yfov_deg) / 2.0)
    tan_h = tan_v * aspect
    # Each bbox corner must fit in both fields of view: |x| <= tan_h * (d - f), where f
    # is how far the corner stands towards the camera; take the smallest such d.
    corners = np.array([[x, y, z] for x in bounds[:, 0] for y in bounds[:, 1] for z in bounds[:, 2]]) - centre
    x, y, f = corners @ right, corners @ up, corners @ back
    distance = float(np.max(np.maximum(np.abs(x) / tan_h, np.abs(y) / tan_v) + f)) * 1.05
    distance = max(distance, 1.0)
    position = centre + back * distance
    return Camera(name=name, position=tuple(float(v) for v in position),
                  target=tuple(float(v) for v in centre), yfov_deg=yfov_deg, aspect=aspect)
