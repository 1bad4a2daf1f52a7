"""The scene model that generators fill, shaders and reducers change, and exporters write.

Geometry is kept as plain numpy arrays in the local ENU frame (metres, z up), so a
generator can build a whole city in a few vectorised passes; :meth:`Primitive.to_trimesh`
gives a :class:`trimesh.Trimesh` view for mesh algorithms and checks.
"""

from __future__ import annotations

from dataclasses import InitVar, dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from vcm_core.colour import hex_to_linear
from vcm_core.geo import GeoFrame

if TYPE_CHECKING:
    from vcm_core.ground import Ground

#: Material IDs plugins share by convention, so that a later step (a shader, a
#: texture keyed by ID in a recipe) finds walls and roofs whichever generator made them.
WALL_MATERIAL = 1
ROOF_MATERIAL = 2
#: The node kind of a sky dome (an environment step's): drawn in pictures, but it casts
#: no shadow, frames nothing and is never merged into tiles, since it holds them all.
SKY_KIND = "sky"


@dataclass
class Material:
    """A named material with the integer material ID that recipes and plugins refer to."""

    id: int
    name: str
    color: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)  # linear RGBA
    metallic: float = 0.0
    roughness: float = 0.9
    double_sided: bool = False
    texture_png: bytes | None = None  # base-colour image, embedded by exporters
    #: Texels whose alpha is below this are cut away (glTF's alphaMode MASK), as for
    #: billboard trees; None: opaque unless ``color`` has alpha below 1 (then blended).
    alpha_cutoff: float | None = None
    #: Light the surface gives off itself (linear RGB), multiplied by ``emissive_png``
    #: where there is one (lit windows at night). ``emissive_uv_scale`` repeats that image
    #: ``1 / scale`` times per UV unit (``KHR_texture_transform``), so that it can tile
    #: differently from the base-colour image.
    emissive: tuple[float, float, float] = (0.0, 0.0, 0.0)
    emissive_png: bytes | None = None
    emissive_uv_scale: float = 1.0
    #: Shown in its own colour, without lighting (``KHR_materials_unlit``): skies, baked tones.
    unlit: bool = False


_F32, _F64, _U32 = np.dtype(np.float32), np.dtype(np.float64), np.dtype(np.uint32)


# Slotted: a city holds over a million primitives, and a __dict__ each cost ~300 bytes.
@dataclass(slots=True)
class Primitive:
    """A triangle mesh with one material.

    ``vertices`` are ENU metres (float64, or float32), ``faces`` index them counter-clockwise seen
    from outside. ``normals`` are optional per-vertex normals (float32); flat-shaded
    meshes repeat vertices per face so that each face keeps its own normal.
    ``morph_targets`` maps a target name to per-vertex position offsets, and
    ``morph_normals`` (optional, the same names) to the offsets of the normals, so that
    folds and wrinkles shade as a shape forms (glTF's morph ``NORMAL``). Skinned
    primitives (of a node with a :class:`Skeleton`) give each vertex up to four
    ``joints`` (indices into the skeleton, uint8 or uint16) and their ``weights``
    (float32, rows summing to 1). ``colors`` are per-vertex linear RGBA (float32;
    glTF's ``COLOR_0``, written as normalised bytes), multiplied with the material's
    colour, as baked tones.
    """

    vertices: np.ndarray
    faces: np.ndarray
    material: int = 0
    normals: np.ndarray | None = None
    uvs: np.ndarray | None = None
    morph_targets: dict[str, np.ndarray] = field(default_factory=dict)
    morph_normals: dict[str, np.ndarray] = field(default_factory=dict)
    joints: np.ndarray | None = None
    weights: np.ndarray | None = None
    colors: np.ndarray | None = None
    #: False skips the index range check, for generators that build faces themselves.
    check: InitVar[bool] = True

    def __post_init__(self, check: bool) -> None:
        v = self.vertices
        # float32 is kept as is: batched generators build whole cities in it, and
        # glTF stores float32 anyway (0.5 mm resolution 5 km from the origin). The
        # identity tests first: a city makes a million primitives, and comparing a
        # dtype with a type costs five times as much.
        if not (type(v) is np.ndarray and v.ndim == 2 and (v.dtype is _F64 or v.dtype is _F32)) and \
                not (isinstance(v, np.ndarray) and v.dtype in (np.float32, np.float64) and v.ndim == 2):
            self.vertices = np.ascontiguousarray(v, dtype=np.float64).reshape(-1, 3)
        f = self.faces
        if not (type(f) is np.ndarray and f.ndim == 2 and f.dtype is _U32) and \
                not (isinstance(f, np.ndarray) and f.dtype == np.uint32 and f.ndim == 2):
            self.faces = np.ascontiguousarray(f, dtype=np.uint32).reshape(-1, 3)
        if check and len(self.faces) and int(self.faces.max()) >= len(self.vertices):
            raise ValueError("face index out of range")

    @classmethod
    def of_arrays(cls, vertices: np.ndarray, faces: np.ndarray, material: int = 0,
                  normals: np.ndarray | None = None, uvs: np.ndarray | None = None) -> Primitive:
        """A primitive from arrays that already are what the fields ask: ``vertices``
        (n, 3) float64 or float32, ``faces`` (m, 3) uint32 indexing them, ``normals``
        (n, 3) float32 or None. Nothing is converted or checked: for compiled generators
        that make a dozen primitives a building (a third of the usual constructor's time).
        """
        prim = object.__new__(cls)
        prim.vertices, prim.faces, prim.material, prim.normals, prim.uvs = vertices, faces, material, normals, uvs
        prim.morph_targets, prim.joints, prim.weights, prim.colors = {}, None, None, None
        prim.morph_normals = {}
        return prim

    @property
    def triangle_count(self) -> int:
        return int(len(self.faces))

    def to_trimesh(self, merge: bool = True):  # -> trimesh.Trimesh
        """This primitive as a trimesh; ``merge`` welds the split flat-shading vertices."""
        import trimesh

        mesh = trimesh.Trimesh(self.vertices, self.faces, process=False)
        if merge:
            mesh.merge_vertices(digits_vertex=6)
        return mesh


def merge_by_material(prims: list[Primitive]) -> list[Primitive]:
    """One primitive per material (in material order), concatenating the given ones.

    Normals, UVs and colours are kept when every merged primitive has them. A material with
    one primitive keeps that primitive (and the arrays it shares with others).
    """
    by: dict[int, list[Primitive]] = {}
    for p in prims:
        by.setdefault(p.material, []).append(p)
    out = []
    for material in sorted(by):
        group = by[material]
        if len(group) == 1:  # kept as it is: its arrays may be shared with other primitives
            out.append(group[0])
            continue
        base = np.cumsum([0] + [len(p.vertices) for p in group[:-1]])
        normals = np.concatenate([p.normals for p in group]) if all(p.normals is not None for p in group) else None
        uvs = np.concatenate([p.uvs for p in group]) if all(p.uvs is not None for p in group) else None
        colors = np.concatenate([p.colors for p in group]) if all(p.colors is not None for p in group) else None
        out.append(Primitive(np.concatenate([p.vertices for p in group]),
                             np.concatenate([p.faces + np.uint32(b) for p, b in zip(group, base)]),
                             material, normals=normals, uvs=uvs, colors=colors))
    return out


@dataclass
class Lines:
    """Line segments with one material, exported as a glTF primitive of mode LINES.

    ``vertices`` (n, 3) ENU metres, ``segments`` (m, 2) indices into them. Viewers
    draw them one pixel wide (WebGL has no wider lines); ``width_px`` is what renders
    that can draw wider ones use.
    """

    vertices: np.ndarray
    segments: np.ndarray
    material: int = 0
    width_px: float = 1.0

    def __post_init__(self) -> None:
        self.vertices = np.ascontiguousarray(self.vertices, dtype=np.float64).reshape(-1, 3)
        self.segments = np.ascontiguousarray(self.segments, dtype=np.uint32).reshape(-1, 2)
        if len(self.segments) and int(self.segments.max()) >= len(self.vertices):
            raise ValueError("segment index out of range")


@dataclass
class Skeleton:
    """Joints that deform a node's primitives (a glTF skin).

    ``parents`` index earlier joints (-1 for the root, which comes first); ``rest``
    holds each joint's position in the node's frame (ENU metres). Joints carry no
    rest rotation, so an animation's rotation of a joint turns it about its rest
    position in the node's axes.
    """

    names: list[str]
    parents: list[int]
    rest: np.ndarray


@dataclass
class Instances:
    """Copies of a node's mesh at many places (exported with ``EXT_mesh_gpu_instancing``).

    ``translations`` (k, 3) ENU metres, ``yaw_rad`` (k,) turns about the vertical,
    counter-clockwise seen from above, and ``scales`` (k, 3) along east, north and up.
    """

    translations: np.ndarray
    yaw_rad: np.ndarray
    scales: np.ndarray

    def __len__(self) -> int:
        return int(len(self.translations))

    def placed(self, vertices: np.ndarray) -> np.ndarray:
        """Every copy of ``vertices`` (n, 3) in the scene's frame: (k * n, 3)."""
        c, s = np.cos(self.yaw_rad)[:, None], np.sin(self.yaw_rad)[:, None]
        v = np.asarray(vertices, dtype=np.float64)[None] * self.scales[:, None, :]
        x = v[..., 0] * c - v[..., 1] * s
        y = v[..., 0] * s + v[..., 1] * c
        out = np.stack([x, y, v[..., 2]], axis=-1) + self.translations[:, None, :]
        return out.reshape(-1, 3)


@dataclass
class Node:
    """One object of the scene (a building, a tree, a head) with its source attributes.

    ``lods`` holds coarser versions of ``primitives``, finest first, each with the
    screen coverage below which it should be shown. ``footprint`` keeps, for
    buildings, the polygons their geometry was made from (each a list of (k, 2)
    ENU rings, exterior counter-clockwise first), so later steps such as roof
    builders can rebuild them; it is not exported. ``attachments`` holds binary data a
    plugin keeps with the node (a progressive mesh's record): the glTF exporters write
    each as a bufferView named ``<node>:<key>``, and the node's extras as
    ``{key: {"bufferView": i, "byteLength": n}}``.
    """

    name: str
    primitives: list[Primitive] = field(default_factory=list)
    metadata: dict[str, Any] = field(default_factory=dict)
    kind: str = "object"
    lods: list[tuple[float, list[Primitive]]] = field(default_factory=list)
    translation: tuple[float, float, float] = (0.0, 0.0, 0.0)  # ENU metres
    footprint: list[list[np.ndarray]] | None = None
    skeleton: Skeleton | None = None
    attachments: dict[str, bytes] = field(default_factory=dict)
    #: Copies of this node's primitives (relative to ``translation``), drawn at each place.
    instances: Instances | None = None
    #: Line primitives drawn with the node's triangles (feature edges, outlines).
    lines: list[Lines] = field(default_factory=list)

    @property
    def triangle_count(self) -> int:
        return sum(p.triangle_count for p in self.primitives)


@dataclass
class Sun:
    """A directional light: the sun seen from the scene origin."""

    azimuth_deg: float = 210.0  # clockwise from north
    elevation_deg: float = 40.0
    #: The glTF light's intensity, on the scale viewers expose a sun at (about 3 on a
    #: clear day: a viewer showing a scene at its own exposure would burn a sun of
    #: 100,000 lux to white); the physical illuminance, where known, is ``illuminance_lux``.
    intensity_lux: float = 3.0
    color: tuple[float, float, float] = (1.0, 0.97, 0.92)
    illuminance_lux: float | None = None

    @property
    def up(self) -> bool:
        """Whether the sun's centre is above the horizon (below it, no sunlight)."""
        return self.elevation_deg > 0.0

    def direction_to_sun(self) -> np.ndarray:
        """Unit ENU vector pointing from the ground towards the sun."""
        az, el = np.radians(self.azimuth_deg), np.radians(self.elevation_deg)
        return np.array([np.sin(az) * np.cos(el), np.cos(az) * np.cos(el), np.sin(el)])


@dataclass
class Fog:
    """Distance fog, written to the scene's extras (glTF has none) and applied by renders.

    ``exponential``: a surface ``d`` metres away keeps ``exp(-density * d)`` of its
    colour; ``linear``: all of it up to ``start_m``, none from ``end_m``.
    """

    mode: str = "exponential"
    color: tuple[float, float, float] = (0.75, 0.79, 0.84)  # linear RGB
    density: float = 0.002  # per metre
    start_m: float = 0.0
    end_m: float = 2000.0

    def visibility(self, distance_m: np.ndarray) -> np.ndarray:
        """How much of a surface's own colour is left at ``distance_m`` (1: all)."""
        d = np.asarray(distance_m, dtype=np.float64)
        if self.mode == "linear":
            return np.clip((self.end_m - d) / max(self.end_m - self.start_m, 1e-9), 0.0, 1.0)
        return np.exp(-self.density * d)

    def describe(self) -> dict[str, Any]:
        out: dict[str, Any] = {"mode": self.mode, "color": [round(c, 6) for c in self.color]}
        if self.mode == "linear":
            out.update(start_m=self.start_m, end_m=self.end_m)
        else:
            out["density"] = self.density
        return out


_DEFAULT_SKY = "#dfe9f3"


@dataclass
class Atmosphere:
    """The sky, the balance of light in renders, and fog.

    ``sky_zenith`` and ``sky_horizon`` (linear RGB) make a render's background
    gradient. ``sun_strength`` and ``sky_strength`` scale a render's sun and sky
    light, as a camera's exposure would balance them (1 and 1: a clear day). The
    default is the light grey-blue, evenly lit day that scenes had before any
    environment step.
    """

    sky_zenith: tuple[float, float, float] = field(default_factory=lambda: hex_to_linear(_DEFAULT_SKY))
    sky_horizon: tuple[float, float, float] = field(default_factory=lambda: hex_to_linear(_DEFAULT_SKY))
    sun_strength: float = 1.0
    sky_strength: float = 1.0
    #: The hue of the sky's light in renders (its strength is ``sky_strength``).
    sky_light: tuple[float, float, float] = (0.85, 0.9, 1.0)
    #: Horizontal illuminance from the sky alone (lux).
    sky_lux: float = 0.0
    #: The glTF's light when the sun is down (on the viewers' scale of ``Sun.intensity_lux``).
    sky_intensity: float = 0.0
    fog: Fog | None = None

    def describe(self) -> dict[str, Any]:
        """The scene extras' ``environment`` entry (see docs/environment.md)."""
        out: dict[str, Any] = {"sky": {"zenith": [round(c, 6) for c in self.sky_zenith],
                                       "horizon": [round(c, 6) for c in self.sky_horizon],
                                       "lux": round(self.sky_lux, 6)}}
        if self.fog is not None:
            out["fog"] = self.fog.describe()
        return out


@dataclass
class Camera:
    """A perspective camera in ENU metres."""

    name: str
    position: tuple[float, float, float]
    target: tuple[float, float, float]
    yfov_deg: float = 40.0
    aspect: float = 16 / 9
    #: An orbiting camera turns about its target once in this many seconds, keeping its
    #: distance and height (exported as a looping glTF animation); None: it stays.
    orbit_period_s: float | None = None


@dataclass
class Animation:
    """A clip: per node, keyframed morph weights or transforms.

    Each channel is ``(node_name, path, times, values)`` with ``path`` one of
    ``"weights"``, ``"translation"``, ``"rotation"``, ``"scale"`` as in glTF.
    Vectors and rotation quaternions (x, y, z, w) are in ENU axes; a joint of a
    node's skeleton is addressed as ``"<node>:<joint>"``.
    """

    name: str
    channels: list[tuple[str, str, np.ndarray, np.ndarray]] = field(default_factory=list)


@dataclass
class Scene:
    """Everything a recipe builds."""

    name: str = "scene"
    frame: GeoFrame | None = None
    nodes: list[Node] = field(default_factory=list)
    materials: dict[int, Material] = field(default_factory=dict)
    sun: Sun = field(default_factory=Sun)
    atmosphere: Atmosphere = field(default_factory=Atmosphere)
    cameras: list[Camera] = field(default_factory=list)
    animations: list[Animation] = field(default_factory=list)
    extras: dict[str, Any] = field(default_factory=dict)
    #: The ground things stand on, set by a terrain step (:mod:`vcm_core.ground`); None is
    #: the plane at height 0. Not exported.
    ground: Ground | None = None
    #: What a step leaves for an exporter of its own plugin to write on request (an aerial
    #: step's detections, for its debug picture), keyed by the step's name. Not exported
    #: into the scene's own formats; shared, read-only, with outputs' copies of the scene.
    products: dict[str, Any] = field(default_factory=dict)

    def material(self, id: int, name: str, **kwargs: Any) -> Material:
        """Return material ``id``, creating it with ``name`` and ``kwargs`` if new."""
        found = self.materials.get(id)
        if found is None:
            found = self.materials[id] = Material(id=id, name=name, **kwargs)
        return found

    def add(self, node: Node) -> Node:
        self.nodes.append(node)
        return node

    def building_materials(self) -> None:
        """The shared wall and roof materials (WALL_MATERIAL, ROOF_MATERIAL) in their default
        colours, where no step has made them yet: what extruded buildings are drawn with."""
        self.material(WALL_MATERIAL, "wall", color=(0.82, 0.74, 0.60, 1.0), roughness=0.9)
        self.material(ROOF_MATERIAL, "roof", color=(0.30, 0.31, 0.34, 1.0), roughness=0.8)

    def stats(self) -> dict[str, int]:
        """Counts of nodes, triangles, vertices and materials."""
        tris = verts = 0
        for node in self.nodes:  # one pass: a city has a million primitives
            for p in node.primitives:
                tris += len(p.faces)
                verts += len(p.vertices)
        return {"nodes": len(self.nodes), "triangles": tris, "vertices": verts, "materials": len(self.materials)}

    def bounds(self) -> np.ndarray | None:
        """``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` of all geometry, or None if empty."""
        lo, hi = [], []
        chunk: list[np.ndarray] = []

        def flush() -> None:
            # Concatenating a few thousand small arrays, then one reduction, is far
            # cheaper than a reduction per array; and a column at a time, since numpy
            # reduces an (n, 3) array over its rows about ten times slower.
            joined = np.concatenate(chunk)
            lo.append([joined[:, k].min() for k in range(joined.shape[1])])
            hi.append([joined[:, k].max() for k in range(joined.shape[1])])
            chunk.clear()

        for node in self.nodes:
            moved = any(node.translation)
            for prim in node.primitives:
                if len(prim.vertices):
                    if node.instances is not None:  # every copy's corners of the mesh's box
                        box = np.array(np.meshgrid(*zip(prim.vertices.min(0), prim.vertices.max(0)))).T.reshape(-1, 3)
                        chunk.append(node.instances.placed(box) + node.translation)
                        continue
                    chunk.append(prim.vertices + node.translation if moved else prim.vertices)
                    if len(chunk) >= 4096:
                        flush()
        if chunk:
            flush()
        if not lo:
            return None
        return np.array([np.min(lo, axis=0), np.max(hi, axis=0)], dtype=np.float64)
