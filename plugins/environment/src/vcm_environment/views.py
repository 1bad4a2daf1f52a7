"""Named cameras from a recipe: an overview, a street-level view, an orbit.

Each becomes a :class:`~vcm_core.scene.Camera` (a glTF camera; an orbit's turn is an
animation the glTF exporter writes) that the PNG exporter can render by name.
"""

from __future__ import annotations

import difflib
import math
from typing import Any

import numpy as np

from vcm_core.errors import InputError
from vcm_core.framing import frame_camera, framed_bounds
from vcm_core.params import Param, Schema
from vcm_core.scene import Camera, Node, Scene

EYE_HEIGHT_M = 1.7
#: A street view of a named building stands this far from its edge, the first of these
#: that is outside every building's box.
STREET_DISTANCES_M = (15.0, 25.0, 40.0, 60.0, 90.0)

VIEW = Schema(
    name=Param("str", help="the camera's name (a png output renders it with camera: NAME)"),
    kind=Param("choice", "overview", "overview: framed on the buildings from azimuth and elevation; "
               "street: at eye height at lat/lon or before a named building; orbit: an overview turning "
               "about the buildings", choices=("overview", "street", "orbit")),
    azimuth_deg=Param("float", 200.0, "overview and orbit: where the camera stands, clockwise from north; "
                      "street: where it looks", unit="deg", min=0, max=360),
    elevation_deg=Param("float", 35.0, "overview and orbit: height above the horizon", unit="deg", min=1, max=90),
    pitch_deg=Param("float", 6.0, "street: how far the camera looks up", unit="deg", min=-60, max=80),
    lat=Param("float", None, "street: where to stand (WGS 84)", min=-90, max=90),
    lon=Param("float", None, "street: where to stand (WGS 84)", min=-180, max=180),
    place=Param("str", None, "street: stand before the building of this OpenStreetMap name"),
    height_m=Param("float", EYE_HEIGHT_M, "street: eye height above the ground", unit="m", min=0, max=1000),
    yfov_deg=Param("float", 40.0, "vertical field of view", unit="deg", min=5, max=120),
    period_s=Param("float", 30.0, "orbit: seconds per turn", unit="s", min=1, max=3600),
)


def cameras(scene: Scene, views: list[dict[str, Any]], step: str) -> list[Camera]:
    """The cameras the recipe's views describe, in order."""
    out = []
    for index, view in enumerate(views):
        where = f"{step}: views[{index}] ({view['name']})"
        if view["kind"] == "street":
            out.append(_street(scene, view, where))
        else:
            cam = frame_camera(scene, azimuth_deg=view["azimuth_deg"], elevation_deg=view["elevation_deg"],
                               yfov_deg=view["yfov_deg"], name=view["name"])
            if view["kind"] == "orbit":
                cam.orbit_period_s = view["period_s"]
            out.append(cam)
    return out


def _street(scene: Scene, view: dict[str, Any], where: str) -> Camera:
    if view["place"] is not None:
        east, north, look_az = _before_building(scene, view["place"], where)
    elif view["lat"] is not None and view["lon"] is not None:
        if scene.frame is None:
            raise InputError(f"{where}: lat/lon need the scene's place on Earth (scene.location)")
        e, n = scene.frame.lonlat_to_local(np.array([view["lon"]]), np.array([view["lat"]]))
        east, north, look_az = float(e[0]), float(n[0]), view["azimuth_deg"]
    else:
        raise InputError(f"{where}: a street view needs lat and lon, or place")
    ground = float(scene.ground.heights(np.array([east]), np.array([north]))[0]) if scene.ground is not None else 0.0
    eye = np.array([east, north, ground + view["height_m"]])
    az, el = math.radians(look_az), math.radians(view["pitch_deg"])
    target = eye + 100.0 * np.array([math.sin(az) * math.cos(el), math.cos(az) * math.cos(el), math.sin(el)])
    return Camera(view["name"], (float(eye[0]), float(eye[1]), float(eye[2])),
                  (float(target[0]), float(target[1]), float(target[2])), yfov_deg=view["yfov_deg"])


def _named(node: Node) -> str:
    """A building's OpenStreetMap name, else its node's name (a recipe-drawn one's)."""
    attrs = node.metadata.get("attributes") or {}
    return str(attrs.get("name") or node.name)


def _before_building(scene: Scene, place: str, where: str) -> tuple[float, float, float]:
    """A free spot in front of the named building (south of it first, then east, west,
    north, further out each round), and the bearing from there to the building."""
    buildings: dict[str, tuple[str, Node]] = {}
    for node in scene.nodes:
        if node.kind == "building":
            name = _named(node)
            if name:
                buildings.setdefault(name.casefold(), (name, node))
    found = buildings.get(place.casefold())
    if found is None:
        close = difflib.get_close_matches(place.casefold(), list(buildings), n=3, cutoff=0.5)
        hint = f"; did you mean {', '.join(repr(buildings[c][0]) for c in close)}?" if close else \
            f"; the scene has {len(buildings)} named buildings"
        raise InputError(f"{where}: no building named {place!r} in the scene{hint}")
    lo, hi = _box(found[1])
    centre = (lo + hi) / 2.0
    boxes = [_box(n) for n in scene.nodes if n.kind == "building"]
    for distance in STREET_DISTANCES_M:
        for east, north in ((centre[0], lo[1] - distance), (hi[0] + distance, centre[1]),
                            (lo[0] - distance, centre[1]), (centre[0], hi[1] + distance)):
            if not any(b_lo[0] <= east <= b_hi[0] and b_lo[1] <= north <= b_hi[1] for b_lo, b_hi in boxes):
                look = math.degrees(math.atan2(centre[0] - east, centre[1] - north)) % 360.0
                return float(east), float(north), look
    raise InputError(f"{where}: no free spot within {STREET_DISTANCES_M[-1]:.0f} m of {place!r} to stand on")


def _box(node: Node) -> tuple[np.ndarray, np.ndarray]:
    verts = np.concatenate([p.vertices for p in node.primitives]) + node.translation if node.primitives \
        else np.zeros((1, 3))
    return verts.min(axis=0)[:2], verts.max(axis=0)[:2]


def framed_radius(scene: Scene) -> tuple[tuple[float, float, float], float]:
    """The centre (on the ground) and horizontal radius of what pictures frame."""
    bounds = framed_bounds(scene)
    if bounds is None:
        return (0.0, 0.0, 0.0), 100.0
    centre = bounds.mean(axis=0)
    radius = float(np.linalg.norm(bounds[1][:2] - bounds[0][:2])) / 2.0
    return (float(centre[0]), float(centre[1]), float(bounds[0][2])), radius
