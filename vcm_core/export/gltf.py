"""glTF 2.0 writer: one deterministic pass from a :class:`~vcm_core.scene.Scene` to bytes.

Positions are converted from ENU (z up) to glTF's y-up axes as
``(x, y, z) = (east, up, -north)``. Output depends only on the scene, so the same
recipe and inputs give byte-identical files.
"""

from __future__ import annotations

import array as _array
import base64
import io
import math
import struct
from typing import Any, BinaryIO

import numpy as np
import orjson

from vcm_core import __version__
from vcm_core.scene import Camera, Lines, Node, Primitive, Scene

ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
FLOAT, UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5121, 5123, 5125
_ALIGN = 8  # EXT_structural_metadata wants 8-byte aligned property buffers
_SHARE_BYTES = 256  # arrays up to this size are looked up by content for an identical accessor
_JSON_BATCH = 20_000  # items of a long list (accessors, meshes, nodes) serialised at a time
_ENU_CHUNK_ROWS = 1 << 20  # positions converted to glTF axes at a time
_STREAMED = ("nodes", "meshes", "accessors")  # the document's lists that a city makes long


def enu_to_gltf(v: np.ndarray) -> np.ndarray:
    """``(e, n, u)`` rows -> ``(e, u, -n)`` rows, as float32."""
    out = np.empty((len(v), 3), dtype=np.float32)
    out[:, 0] = v[:, 0]
    out[:, 1] = v[:, 2]
    out[:, 2] = -v[:, 1]
    return out


def _clean(value: Any) -> Any:
    """Make metadata JSON-safe and deterministic (numpy scalars, NaN, tuples)."""
    kind = type(value)
    if kind is str or kind is int or kind is bool or value is None:
        return value
    if kind is float:
        return value if math.isfinite(value) else None
    if kind is dict:
        out = {}
        for k, v in value.items():
            t = type(v)
            if t is str or t is int or t is bool or v is None:
                out[k if type(k) is str else str(k)] = v
            elif t is float:
                out[k if type(k) is str else str(k)] = v if math.isfinite(v) else None
            else:
                out[k if type(k) is str else str(k)] = _clean(v)
        return out
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return _clean(value.tolist())
    if isinstance(value, np.generic):
        return _clean(value.item())
    if isinstance(value, float):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, (str, int)):
        return value
    return str(value)


class _Group:
    """One bufferView's worth of arrays, joined only when the file is written.

    Arrays are kept as they are added, so a city's hundreds of thousands of small
    meshes cost one concatenation at the end instead of one conversion each. The
    ``enu`` group holds 3-vectors in ENU order; they are turned to glTF's y-up axes,
    and their accessors' min/max computed, in one vectorised pass.
    """

    def __init__(self, target: int | None, stride: int | None, enu: bool = False) -> None:
        self.target, self.stride, self.enu = target, stride, enu
        self.arrays: list[np.ndarray] = []
        self.size = 0
        # Accessors that want min/max: the array each reads (ascending) and its index in
        # the document, as plain int arrays (a city has millions).
        self.minmax_array = _array.array("q")
        self.minmax_doc = _array.array("q")
        self.bounds = np.zeros((0, 6), dtype=np.float32)

    def add(self, array: np.ndarray) -> int:
        offset = self.size
        self.arrays.append(array)
        # ENU rows may arrive as float64; they are written as float32.
        self.size += len(array) * 12 if self.enu else array.nbytes
        pad = (-self.size) % 4
        if pad:
            # Pad in the array's own type when it can, so a group of uint16 indices
            # stays one dtype and joins with a single concatenate.
            filler = array.dtype if pad % array.dtype.itemsize == 0 else np.uint8
            self.arrays.append(np.zeros(pad // np.dtype(filler).itemsize, dtype=filler))
            self.size += pad
        return offset

    def _enu_chunks(self, gltf_axes: bool = True):
        """``(first, end, rows)``: the arrays ``first:end`` as float32 rows, in glTF axes
        unless ``gltf_axes`` is False, a million rows at a time, so a city's positions are
        never joined in memory at once. The rows are one buffer, reused for every chunk:
        fresh gigabytes would cost a page fault per 4 kB, a fifth of the time."""
        arrays, i, n = self.arrays, 0, len(self.arrays)
        starts = self._row_starts()
        buffer = np.empty((0, 3), dtype=np.float32)
        north = np.empty(0, dtype=np.float32)
        while i < n:
            # as many arrays as fit in a chunk (at least one)
            j = int(np.searchsorted(starts, starts[i] + _ENU_CHUNK_ROWS, side="right")) - 1
            j = min(max(j, i + 1), n)
            rows = int(starts[j] - starts[i])
            if len(buffer) < rows:
                buffer = np.empty((rows, 3), dtype=np.float32)
                north = np.empty(rows, dtype=np.float32)
            out = buffer[:rows]
            np.concatenate(arrays[i:j], out=out, casting="same_kind")
            if gltf_axes:  # (e, n, u) -> (e, u, -n) in place
                np.copyto(north[:rows], out[:, 1])
                out[:, 1] = out[:, 2]
                np.negative(north[:rows], out=out[:, 2])
            yield i, j, out
            i = j

    def _row_starts(self) -> np.ndarray:
        """Each array's first row in the group, and the total rows last (int64): one pass
        in C over a city's million arrays, where a Python loop took 0.4 s."""
        starts = np.zeros(len(self.arrays) + 1, dtype=np.int64)
        np.cumsum(np.fromiter(map(len, self.arrays), dtype=np.int64, count=len(self.arrays)), out=starts[1:])
        return starts

    def fill_minmax(self) -> None:
        """Compute min/max of the ENU accessors that asked for them (a pass over the data).

        They are kept in one float32 array; :meth:`_Accessors.dicts` puts them into the
        accessor dicts, batch by batch, as those are serialised (a city has millions, and
        lists of Python floats in every dict would cost gigabytes).
        """
        wanted = np.frombuffer(self.minmax_array, dtype=np.int64) if len(self.minmax_array) else np.zeros(0, np.int64)
        self.bounds = np.zeros((len(wanted), 6), dtype=np.float32)
        if not (self.enu and len(wanted)):
            return
        # Reduced in ENU axes and then turned: glTF's (e, u, -n) has min (e, u, -max n)
        # and max (e, u, -min n), the same bits without turning every row first.
        row_starts = self._row_starts()
        for first, end, out in self._enu_chunks(gltf_axes=False):
            k0, k1 = np.searchsorted(wanted, [first, end])
            if k0 == k1:
                continue
            lens = np.diff(row_starts[first:end + 1])
            starts = row_starts[first:end] - row_starts[first]
            sel = wanted[k0:k1] - first
            seg, length = starts[sel], lens[sel]
            # reduceat over each requested array's own row range: give it the ranges
            # [start, end) interleaved, and keep every other result.
            bounds = np.column_stack([seg, seg + length]).ravel()
            keep = bounds[1::2] < len(out)
            bounds = np.minimum(bounds, len(out) - 1)
            lo = np.minimum.reduceat(out, bounds, axis=0)[::2]
            hi = np.maximum.reduceat(out, bounds, axis=0)[::2]
            for k in np.flatnonzero(~keep):  # the chunk's last array: reduceat's range runs to the end
                a, b = seg[k], seg[k] + length[k]
                lo[k], hi[k] = out[a:b].min(axis=0), out[a:b].max(axis=0)
            box = self.bounds[k0:k1]
            box[:, 0], box[:, 1], box[:, 2] = lo[:, 0], lo[:, 2], -hi[:, 1]
            box[:, 3], box[:, 4], box[:, 5] = hi[:, 0], hi[:, 2], -lo[:, 1]

    def chunks(self):
        """The group's bytes, in order, as uint8 arrays of bounded size."""
        if self.enu:
            for _, _, out in self._enu_chunks():
                yield out.reshape(-1).view(np.uint8)
            return
        batch: list[np.ndarray] = []
        size = 0
        for a in self.arrays:
            batch.append(a.reshape(-1).view(np.uint8))
            size += a.nbytes
            if size >= 1 << 24:
                yield np.concatenate(batch)
                batch, size = [], 0
        if batch:
            yield np.concatenate(batch)


_TYPES = ("SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4")
_TYPE_CODE = {t: i for i, t in enumerate(_TYPES)}
# An accessor's five numbers as the bytes of its row: appending them with frombytes costs
# a third of what extend does with a tuple (which converts item by item).
_ROW = struct.Struct("=5q").pack


class _Accessors:
    """The document's accessors, in order.

    A city has millions, nearly all plain rows (bufferView, byteOffset, componentType,
    count, type); those are five numbers each in one int array, and become dicts only a
    batch at a time while the JSON is written (a dict each cost about 170 bytes more).
    The rest (sparse, explicit min/max) are dicts. ENU positions get their min/max from
    their group's bounds as they are written out.
    """

    def __init__(self) -> None:
        self.rows = _array.array("q")  # five per accessor; view -1 marks a dict in ``special``
        self.special: dict[int, dict[str, Any]] = {}
        self.remap: dict[int, int] | None = None  # group id -> bufferView index, set when laid out

    def __len__(self) -> int:
        return len(self.rows) // 5

    def add(self, view: int, offset: int, component: int, count: int, type_: str) -> int:
        self.rows.frombytes(_ROW(view, offset, component, count, _TYPE_CODE[type_]))
        return len(self.rows) // 5 - 1

    def add_dict(self, acc: dict[str, Any]) -> int:
        index = len(self)
        self.rows.frombytes(_ROW(-1, 0, 0, 0, 0))
        self.special[index] = acc
        return index

    def remap_views(self, remap: dict[int, int]) -> None:
        """Point rows and dicts at the laid-out bufferViews."""
        self.remap = remap
        for acc in self.special.values():
            if "bufferView" in acc:
                acc["bufferView"] = remap[acc["bufferView"]]
            sparse = acc.get("sparse")
            if sparse:
                for part in (sparse["indices"], sparse["values"]):
                    part["bufferView"] = remap[part["bufferView"]]

    def dicts(self, start: int, end: int, bounds: list[list]) -> list[dict[str, Any]]:
        """Accessors ``start:end`` as dicts, with min/max from ``bounds``: per ENU group a
        list ``[doc indices, bounds rows, next position]`` that this call advances."""
        special, remap = self.special, self.remap
        # The batch's rows as Python ints in one call, not five array look-ups each.
        batch = np.frombuffer(self.rows, dtype=np.int64)[5 * start:5 * end].reshape(-1, 5).tolist()
        out: list[dict[str, Any]] = []
        for i, (view, offset, component, count, code) in enumerate(batch, start):
            if view < 0:
                out.append(special[i])
                continue
            out.append({"bufferView": remap[view] if remap is not None else view, "byteOffset": offset,
                        "componentType": component, "count": count, "type": _TYPES[code]})
        for source in bounds:
            docs, box, k = source
            stop = int(np.searchsorted(np.frombuffer(docs, dtype=np.int64), end)) if len(docs) else 0
            # float32 views, which orjson writes in the shortest text that reads back as
            # the same float32 (glTF's min/max are single precision): "6.97", where the
            # float64 of the same value takes "6.96999979019165", and no Python floats.
            lows, highs = box[:, :3], box[:, 3:]
            for q in range(k, stop):
                acc = out[docs[q] - start]
                acc["min"], acc["max"] = lows[q], highs[q]
            source[2] = max(k, stop)
        return out


class _Prim:
    """A plain primitive's JSON (position, normal, UVs, indices, material), kept as five
    numbers until it is written: a city has over a million of them."""

    __slots__ = ("position", "normal", "texcoord", "indices", "material")

    def __init__(self, position: int, normal: int, texcoord: int, indices: int, material: int) -> None:
        self.position, self.normal, self.texcoord, self.indices, self.material = \
            position, normal, texcoord, indices, material

    def json(self) -> dict[str, Any]:
        attrs = {"POSITION": self.position}
        if self.normal >= 0:
            attrs["NORMAL"] = self.normal
        if self.texcoord >= 0:
            attrs["TEXCOORD_0"] = self.texcoord
        out: dict[str, Any] = {"attributes": attrs, "indices": self.indices}
        if self.material >= 0:
            out["material"] = self.material
        return out


def _default(value: Any) -> Any:
    if type(value) is _Prim:
        return value.json()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


class GltfBuilder:
    """Accumulates glTF JSON and binary data; :meth:`glb` or :meth:`gltf` finishes."""

    def __init__(self) -> None:
        self.doc: dict[str, Any] = {
            "asset": {"version": "2.0", "generator": f"vcm {__version__}"},
            "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [],
            "materials": [], "accessors": _Accessors(), "bufferViews": [], "buffers": [],
        }
        self.groups: dict[str, _Group] = {
            "vec3": _Group(ARRAY_BUFFER, 12, enu=True), "vec2": _Group(ARRAY_BUFFER, 8),
            "scalar": _Group(ARRAY_BUFFER, 4), "index": _Group(ELEMENT_ARRAY_BUFFER, None),
            "joints4": _Group(ARRAY_BUFFER, 4), "joints8": _Group(ARRAY_BUFFER, 8), "vec4": _Group(ARRAY_BUFFER, 16),
            "other": _Group(None, None), "ibm": _Group(None, None),  # validators want skins' matrices apart
        }
        self._group_ids = {name: i for i, name in enumerate(self.groups)}
        self._loose: list[tuple[bytes, str | None]] = []  # (data, bufferView name), laid out at finish
        self._attachment_refs: list[dict[str, Any]] = []  # node extras pointing at loose views
        self.extensions_used: set[str] = set()
        self.material_index: dict[int, int] = {}
        self.textured: set[int] = set()
        self._accessor_cache: dict[tuple, int] = {}
        # Accessors by array identity, one table per variant (see _shared); the arrays are
        # kept referenced (in _kept) so no id can be reused by another array.
        self._accessor_by_id: dict[Any, dict[int, int]] = {None: {}, np.uint16: {}, np.uint32: {}}
        self._kept: list[np.ndarray] = []
        #: "<node>:<joint>" -> glTF node index, for animations of skeletons
        self.joint_nodes: dict[str, int] = {}

    # -- accessors -------------------------------------------------------------
    def accessor(self, group: str, array: np.ndarray, type_: str, *, minmax: bool = False) -> int:
        """An accessor for ``array`` (ENU rows for the ``vec3`` group, converted at the end)."""
        g = self.groups[group]
        if g.enu:
            if array.ndim != 2:
                array = array.reshape(-1, 3)
            component = FLOAT
        else:
            array = np.ascontiguousarray(array)
            component = {np.dtype(np.float32): FLOAT, np.dtype(np.uint8): UNSIGNED_BYTE,
                         np.dtype(np.uint16): UNSIGNED_SHORT, np.dtype(np.uint32): UNSIGNED_INT}[array.dtype]
        offset = g.add(array)
        accessors: _Accessors = self.doc["accessors"]
        if minmax and not g.enu:
            flat = array.reshape(len(array), -1)
            return accessors.add_dict({"bufferView": self._group_ids[group], "byteOffset": offset,
                                       "componentType": component, "count": int(len(array)), "type": type_,
                                       "min": [float(x) for x in flat.min(axis=0)],
                                       "max": [float(x) for x in flat.max(axis=0)]})
        if minmax:
            g.minmax_array.append(len(g.arrays) - 1 - (1 if g.arrays[-1].dtype == np.uint8 else 0))
            g.minmax_doc.append(len(accessors))
        return accessors.add(self._group_ids[group], offset, component, len(array), type_)

    def _color_accessor(self, colors: np.ndarray) -> int:
        """Vertex colours as normalised bytes (RGBA, a quarter of floats' size; 1/255 steps)."""
        rgba = np.asarray(colors, dtype=np.float64)
        if rgba.shape[1] == 3:
            rgba = np.column_stack([rgba, np.ones(len(rgba))])
        data = np.ascontiguousarray(np.rint(np.clip(rgba, 0.0, 1.0) * 255.0).astype(np.uint8))
        offset = self.groups["joints4"].add(data)
        return self.doc["accessors"].add_dict({"bufferView": self._group_ids["joints4"], "byteOffset": offset,
                                               "componentType": UNSIGNED_BYTE, "normalized": True,
                                               "count": int(len(data)), "type": "VEC4"})

    def _vec3_accessor(self, array: np.ndarray) -> int:
        offset = self.groups["vec3"].add(array)
        return self.doc["accessors"].add(self._group_ids["vec3"], offset, FLOAT, len(array), "VEC3")

    def _index_accessor(self, faces: np.ndarray, index_type: type) -> int:
        return self.accessor("index", faces.astype(index_type).ravel(), "SCALAR")

    def _shared(self, array: np.ndarray, variant: Any, make, *args: Any) -> int:
        """The accessor for ``array``: reused when the same array object (or, for tiny
        arrays, the same bytes) was written before, else ``make(*args)``.

        Generators that reuse one array for many meshes (extruded walls of the same
        vertex count share their indices, caps their normals) get one accessor for all.
        ``variant`` is None for normals and the index type for indices; ``make`` takes
        arguments rather than being a closure, since a city calls this millions of times.
        """
        by_id = self._accessor_by_id[variant]
        found = by_id.get(id(array))
        if found is not None:
            return found
        if array.nbytes <= _SHARE_BYTES:
            key = (array.dtype.str, array.shape, array.tobytes(), variant)
            found = self._accessor_cache.get(key)
            if found is None:
                found = self._accessor_cache[key] = make(*args)
        else:
            found = make(*args)
        self._kept.append(array)
        by_id[id(array)] = found
        return found

    def loose_view(self, data: bytes, name: str | None = None) -> int:
        """A bufferView of its own (images, property tables, attachments), 8-byte aligned.

        The index returned counts loose views only; :meth:`_binary` shifts it past
        the group views once it knows how many of those there are.
        """
        self._loose.append((data, name))
        return len(self._loose) - 1

    # -- scene parts -----------------------------------------------------------
    def materials(self, scene: Scene) -> None:
        for mid in sorted(scene.materials):
            mat = scene.materials[mid]
            entry: dict[str, Any] = {
                "name": mat.name,
                "pbrMetallicRoughness": {"baseColorFactor": [float(c) for c in mat.color],
                                         "metallicFactor": float(mat.metallic),
                                         "roughnessFactor": float(mat.roughness)},
                "extras": {"vcm_material_id": int(mid)},
            }
            if mat.double_sided:
                entry["doubleSided"] = True
            if mat.alpha_cutoff is not None:
                entry["alphaMode"] = "MASK"
                entry["alphaCutoff"] = float(mat.alpha_cutoff)
            elif mat.color[3] < 1.0:
                entry["alphaMode"] = "BLEND"
            if mat.texture_png is not None:
                self.textured.add(mid)
                entry["pbrMetallicRoughness"]["baseColorTexture"] = {"index": self._texture(mat.texture_png)}
            if any(mat.emissive):
                entry["emissiveFactor"] = [float(c) for c in mat.emissive]
            if mat.emissive_png is not None:
                self.textured.add(mid)
                info: dict[str, Any] = {"index": self._texture(mat.emissive_png)}
                if mat.emissive_uv_scale != 1.0:
                    info["extensions"] = {"KHR_texture_transform": {"scale": [float(mat.emissive_uv_scale)] * 2}}
                    self.extensions_used.add("KHR_texture_transform")
                entry["emissiveTexture"] = info
            if mat.unlit:
                entry["extensions"] = {"KHR_materials_unlit": {}}
                self.extensions_used.add("KHR_materials_unlit")
            self.material_index[mid] = len(self.doc["materials"])
            self.doc["materials"].append(entry)

    def _texture(self, png: bytes) -> int:
        """A texture of the PNG image ``png`` (repeating, mipmapped), by index."""
        view = self.loose_view(png)
        images = self.doc.setdefault("images", [])
        images.append({"bufferView": view, "mimeType": "image/png"})
        self.doc.setdefault("samplers", [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}])
        textures = self.doc.setdefault("textures", [])
        textures.append({"sampler": 0, "source": len(images) - 1})
        return len(textures) - 1

    def primitive(self, prim: Primitive, extra_attributes: dict[str, int] | None = None) -> dict[str, Any] | _Prim:
        """The primitive's JSON: a compact :class:`_Prim` when it is plain (no skin, morph
        targets or extra attributes), else a dict."""
        # (a city's plain primitives take primitives(), with this inline)
        n = len(prim.vertices)
        position = self.accessor("vec3", prim.vertices, "VEC3", minmax=True)
        normal = texcoord = -1
        if prim.normals is not None:
            normal = self._shared(prim.normals, None, self._vec3_accessor, prim.normals)
        faces = prim.faces
        if prim.uvs is not None and prim.material in self.textured:
            # UVs only where a texture reads them: elsewhere they are dead weight
            # (and "unused object" notes from validators).
            texcoord = self.accessor("vec2", prim.uvs.astype(np.float32), "VEC2")
        skin: dict[str, int] = {}
        if prim.joints is not None and prim.weights is not None:
            weights = np.asarray(prim.weights, dtype=np.float32)
            # glTF wants unused influences to name joint 0.
            joints = np.where(weights > 0, prim.joints, 0)
            joints = joints.astype(np.uint8) if int(joints.max(initial=0)) < 256 else joints.astype(np.uint16)
            skin["JOINTS_0"] = self.accessor("joints4" if joints.dtype == np.uint8 else "joints8", joints, "VEC4")
            skin["WEIGHTS_0"] = self.accessor("vec4", weights, "VEC4")
        index_type = np.uint16 if n < 65536 else np.uint32
        indices = self._shared(faces, index_type, self._index_accessor, faces, index_type)
        plain = _Prim(position, normal, texcoord, indices, self.material_index.get(prim.material, -1))
        if not (skin or extra_attributes or prim.morph_targets or prim.colors is not None):
            return plain
        out = plain.json()
        if prim.colors is not None:
            out["attributes"]["COLOR_0"] = self._color_accessor(prim.colors)
        out["attributes"].update(skin)
        out["attributes"].update(extra_attributes or {})
        if prim.morph_targets:
            out["targets"] = [{"POSITION": self._morph_accessor(np.asarray(delta))}
                              for delta in prim.morph_targets.values()]
            if prim.morph_normals and prim.normals is not None:
                # Every target gets its NORMAL once one has it: loaders (three.js) read the
                # normals of all of a primitive's targets or of none.
                zero = np.zeros((n, 3), dtype=np.float32)
                for target, name in zip(out["targets"], prim.morph_targets, strict=True):
                    target["NORMAL"] = self._morph_accessor(np.asarray(prim.morph_normals.get(name, zero)),
                                                            minmax=False)
        return out

    def primitives(self, prims: list[Primitive]) -> list[dict[str, Any] | _Prim]:
        """:meth:`primitive` for each of ``prims`` with triangles, in order.

        The plain ones (no skin, morph targets or textured UVs: nearly all of a city's
        million) take a path of their own, with the position accessor written inline; it
        gives the same document as :meth:`primitive`.
        """
        vec3, rows = self.groups["vec3"], self.doc["accessors"].rows
        arrays, minmax_array, minmax_doc = vec3.arrays, vec3.minmax_array, vec3.minmax_doc
        vec3_id, vec3_code = self._group_ids["vec3"], _TYPE_CODE["VEC3"]
        shared, vec3_accessor, index_accessor = self._shared, self._vec3_accessor, self._index_accessor
        material_index, textured = self.material_index, self.textured
        add_row = rows.frombytes
        out: list[dict[str, Any] | _Prim] = []
        # The last normals and faces and their accessors: a building's storeys share one
        # array of each, one after another, which saves two look-ups by id a storey.
        last_normals: np.ndarray | None = None
        last_faces: np.ndarray | None = None
        last_normal, last_indices, last_type = -1, -1, None
        for prim in prims:
            faces = prim.faces
            if not len(faces):
                continue
            if (prim.joints is not None or prim.morph_targets or prim.colors is not None
                    or (prim.uvs is not None and prim.material in textured)):
                out.append(self.primitive(prim))
                continue
            vertices = prim.vertices
            n = len(vertices)
            # as _Group.add: 12-byte rows never need padding
            offset = vec3.size
            arrays.append(vertices)
            vec3.size = offset + 12 * n
            position = len(rows) // 5
            minmax_array.append(len(arrays) - 1)
            minmax_doc.append(position)
            add_row(_ROW(vec3_id, offset, FLOAT, n, vec3_code))
            normals = prim.normals
            if normals is not last_normals:
                last_normals = normals
                last_normal = -1 if normals is None else shared(normals, None, vec3_accessor, normals)
            normal = last_normal
            index_type = np.uint16 if n < 65536 else np.uint32
            if faces is not last_faces or index_type is not last_type:
                last_faces, last_type = faces, index_type
                last_indices = shared(faces, index_type, index_accessor, faces, index_type)
            indices = last_indices
            out.append(_Prim(position, normal, -1, indices, material_index.get(prim.material, -1)))
        return out

    def _morph_accessor(self, delta: np.ndarray, minmax: bool = True) -> int:
        """A morph target's offsets, as a sparse accessor when most vertices do not move
        (``minmax``: with the bounds glTF asks of position offsets).

        Face blendshapes move a few hundred of a head's thousands of vertices, so the
        sparse form is several times smaller and every glTF 2.0 loader reads it.
        """
        moved = np.flatnonzero(np.any(delta != 0, axis=1))
        if len(moved) * 2 >= len(delta):
            return self.accessor("vec3", delta, "VEC3", minmax=minmax)
        values = enu_to_gltf(delta[moved].astype(np.float64))
        index_type = np.uint16 if len(delta) < 65536 else np.uint32
        other = self.groups["other"]
        index_offset = other.add(moved.astype(index_type))
        value_offset = other.add(values)
        lo = np.minimum(values.min(axis=0), 0.0) if len(moved) else np.zeros(3)
        hi = np.maximum(values.max(axis=0), 0.0) if len(moved) else np.zeros(3)
        view = self._group_ids["other"]
        acc: dict[str, Any] = {"componentType": FLOAT, "count": int(len(delta)), "type": "VEC3"}
        if minmax:
            acc.update({"min": [float(x) for x in lo], "max": [float(x) for x in hi]})
        if len(moved):
            acc["sparse"] = {"count": int(len(moved)),
                             "indices": {"bufferView": view, "byteOffset": index_offset,
                                         "componentType": UNSIGNED_SHORT if index_type is np.uint16 else UNSIGNED_INT},
                             "values": {"bufferView": view, "byteOffset": value_offset}}
        return self.doc["accessors"].add_dict(acc)

    def mesh(self, name: str, primitives: list[dict[str, Any]], target_names: list[str] | None = None) -> int:
        mesh: dict[str, Any] = {"name": name, "primitives": primitives}
        if target_names:
            mesh["weights"] = [0.0] * len(target_names)
            mesh["extras"] = {"targetNames": target_names}
        self.doc["meshes"].append(mesh)
        return len(self.doc["meshes"]) - 1

    def node(self, entry: dict[str, Any], root: bool = True) -> int:
        self.doc["nodes"].append(entry)
        index = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(index)
        return index

    def line_primitive(self, lines: Lines) -> dict[str, Any]:
        """A primitive of mode LINES (1)."""
        position = self.accessor("vec3", lines.vertices, "VEC3", minmax=True)
        index_type = np.uint16 if len(lines.vertices) < 65536 else np.uint32
        indices = self._index_accessor(lines.segments.reshape(-1, 1), index_type)
        out: dict[str, Any] = {"attributes": {"POSITION": position}, "indices": indices, "mode": 1}
        if lines.material in self.material_index:
            out["material"] = self.material_index[lines.material]
        return out

    def scene_node(self, node: Node) -> int:
        prims: list[Any] = self.primitives(node.primitives)
        prims += [self.line_primitive(lines) for lines in node.lines if len(lines.segments)]
        entry: dict[str, Any] = {"name": node.name}
        names = list(node.primitives[0].morph_targets) if node.primitives else []
        if prims:
            entry["mesh"] = self.mesh(node.name, prims, names or None)
        if node.skeleton is not None and prims:
            # A skinned mesh is placed by its joints: its own node stays at the root
            # with no transform, as the glTF spec asks.
            entry["skin"] = self.skin(node)
        elif any(node.translation):
            e, n, u = node.translation
            entry["translation"] = [float(e), float(u), float(-n)]
        if node.instances is not None and prims:
            entry.setdefault("extensions", {})["EXT_mesh_gpu_instancing"] = self.instancing(node.instances)
            self.extensions_used.add("EXT_mesh_gpu_instancing")
        extras = _clean(node.metadata)
        for key in sorted(node.attachments):
            data = node.attachments[key]
            ref = {"bufferView": self.loose_view(data, f"{node.name}:{key}"), "byteLength": len(data)}
            self._attachment_refs.append(ref)
            extras[key] = ref
        if extras:
            entry["extras"] = extras
        index = self.node(entry)
        if node.lods:
            ids, coverage = [], []
            for i, (screen, lod_prims) in enumerate(node.lods):
                lod_entry: dict[str, Any] = {"name": f"{node.name}:lod{i + 1}"}
                built = self.primitives(lod_prims)
                if built:
                    lod_entry["mesh"] = self.mesh(f"{node.name}:lod{i + 1}", built)
                if "translation" in entry:
                    lod_entry["translation"] = entry["translation"]
                if "skin" in entry and built:  # a coarser skinned mesh is bound to the same joints
                    lod_entry["skin"] = entry["skin"]
                ids.append(self.node(lod_entry, root=False))
                coverage.append(float(screen))
            entry.setdefault("extensions", {})["MSFT_lod"] = {"ids": ids}
            entry.setdefault("extras", {})["MSFT_screencoverage"] = coverage
            self.extensions_used.add("MSFT_lod")
        return index

    def instancing(self, instances) -> dict[str, Any]:
        """``EXT_mesh_gpu_instancing`` attributes: glTF-axis translations, quaternions of
        the turns about the vertical (glTF's +y) and scales. Viewers without the extension
        draw the mesh once, at the node's own place."""
        half = np.asarray(instances.yaw_rad, dtype=np.float64) / 2
        rotation = np.zeros((len(half), 4), dtype=np.float32)
        rotation[:, 1], rotation[:, 3] = np.sin(half), np.cos(half)
        scale = np.asarray(instances.scales, dtype=np.float32)[:, [0, 2, 1]]  # east, up, north
        translation = enu_to_gltf(np.asarray(instances.translations, dtype=np.float64)).astype(np.float32)
        return {"attributes": {"TRANSLATION": self.accessor("other", translation, "VEC3"),
                               "ROTATION": self.accessor("other", rotation, "VEC4"),
                               "SCALE": self.accessor("other", scale, "VEC3")}}

    def skin(self, node: Node) -> int:
        """Joint nodes for ``node``'s skeleton (its root placed at the node's translation)
        and the skin that binds them; returns the skin's index."""
        sk = node.skeleton
        rest = np.asarray(sk.rest, dtype=np.float64) + np.asarray(node.translation, dtype=np.float64)
        world = enu_to_gltf(rest).astype(np.float64)
        indices: list[int] = []
        for i, name in enumerate(sk.names):
            parent = sk.parents[i]
            offset = world[i] - (world[parent] if parent >= 0 else 0.0)
            # glTF names avoid ":", which three.js strips from node names.
            joint: dict[str, Any] = {"name": f"{node.name}_{name}"}
            if np.any(offset):
                joint["translation"] = [float(x) for x in offset]
            indices.append(self.node(joint, root=parent < 0))
            self.joint_nodes[f"{node.name}:{name}"] = indices[-1]
            if parent >= 0:
                self.doc["nodes"][indices[parent]].setdefault("children", []).append(indices[-1])
        ibm = np.tile(np.eye(4, dtype=np.float32), (len(sk.names), 1, 1))
        ibm[:, 3, :3] = -world  # column-major: the translation is the last column
        skins = self.doc.setdefault("skins", [])
        skins.append({"name": node.name, "joints": indices, "skeleton": indices[0],
                      "inverseBindMatrices": self.accessor("ibm", ibm.reshape(-1, 16), "MAT4")})
        return len(skins) - 1

    def sun(self, scene: Scene) -> None:
        """The sun as a directional light; with the sun below the horizon, the sky's
        light (moonless night or twilight) falling straight down instead, if any."""
        extras: dict[str, Any] = {"azimuth_deg": scene.sun.azimuth_deg, "elevation_deg": scene.sun.elevation_deg}
        if scene.sun.up:
            light = {"name": "sun", "type": "directional", "color": [float(c) for c in scene.sun.color],
                     "intensity": float(scene.sun.intensity_lux)}
            towards = scene.sun.direction_to_sun()
            if scene.sun.illuminance_lux is not None:
                extras["illuminance_lux"] = scene.sun.illuminance_lux
        elif scene.atmosphere.sky_intensity > 0.0:
            light = {"name": "sky", "type": "directional",
                     "color": [float(c) for c in scene.atmosphere.sky_zenith],
                     "intensity": float(scene.atmosphere.sky_intensity)}
            towards = np.array([0.0, 0.0, 1.0])
            extras["illuminance_lux"] = scene.atmosphere.sky_lux
        else:
            return
        direction = -enu_to_gltf(towards[None, :].astype(np.float64))[0].astype(np.float64)
        ext = self.doc.setdefault("extensions", {}).setdefault("KHR_lights_punctual", {"lights": []})
        ext["lights"].append(light)
        self.node({"name": light["name"], "rotation": _quat_from_to(np.array([0.0, 0.0, -1.0]), direction),
                   "extensions": {"KHR_lights_punctual": {"light": len(ext["lights"]) - 1}},
                   "extras": extras})
        self.extensions_used.add("KHR_lights_punctual")

    def camera(self, cam: Camera) -> int:
        """The camera as a node looking at its target; returns the node's index."""
        self.doc.setdefault("cameras", []).append({
            "name": cam.name, "type": "perspective",
            "perspective": {"yfov": math.radians(cam.yfov_deg), "znear": 0.5, "zfar": 100000.0,
                            "aspectRatio": float(cam.aspect)}})
        pos = enu_to_gltf(np.array([cam.position], dtype=np.float64))[0].astype(np.float64)
        tgt = enu_to_gltf(np.array([cam.target], dtype=np.float64))[0].astype(np.float64)
        return self.node({"name": cam.name, "camera": len(self.doc["cameras"]) - 1,
                          "translation": [float(x) for x in pos], "rotation": _look_rotation(pos, tgt)})

    #: Keyframes of an orbiting camera's turn (linear rotation between them).
    ORBIT_KEYS = 73

    def orbit(self, cam: Camera, node: int) -> None:
        """A looping animation that turns ``cam`` about its target once per ``orbit_period_s``."""
        eye, target = np.asarray(cam.position, dtype=np.float64), np.asarray(cam.target, dtype=np.float64)
        offset = eye - target
        turns = np.linspace(0.0, 2 * math.pi, self.ORBIT_KEYS)
        tgt = enu_to_gltf(target[None, :])[0].astype(np.float64)
        positions, rotations = [], []
        for a in turns:  # clockwise seen from above, as azimuths run
            c, s = math.cos(a), math.sin(a)
            moved = target + np.array([offset[0] * c + offset[1] * s, -offset[0] * s + offset[1] * c, offset[2]])
            pos = enu_to_gltf(moved[None, :])[0].astype(np.float64)
            positions.append(pos)
            q = np.array(_look_rotation(pos, tgt))
            if rotations and float(np.dot(q, rotations[-1])) < 0:  # the short way between keys
                q = -q
            rotations.append(q)
        times = (turns / (2 * math.pi) * float(cam.orbit_period_s or 1.0)).astype(np.float32)
        time_acc = self.accessor("other", times, "SCALAR", minmax=True)
        samplers = [
            {"input": time_acc, "output": self.accessor("other", np.array(positions, np.float32), "VEC3"),
             "interpolation": "LINEAR"},
            {"input": time_acc, "output": self.accessor("other", np.array(rotations, np.float32), "VEC4"),
             "interpolation": "LINEAR"}]
        channels = [{"sampler": 0, "target": {"node": node, "path": "translation"}},
                    {"sampler": 1, "target": {"node": node, "path": "rotation"}}]
        self.doc.setdefault("animations", []).append({"name": f"orbit:{cam.name}", "samplers": samplers,
                                                      "channels": channels})

    def animations(self, scene: Scene, node_index: dict[str, int]) -> None:
        for anim in scene.animations:
            samplers, channels = [], []
            for node_name, path, times, values in anim.channels:
                if node_name not in node_index:
                    continue
                times = np.asarray(times, dtype=np.float32)
                values = np.asarray(values, dtype=np.float32)
                if path in ("translation", "scale"):
                    values = enu_to_gltf(values.reshape(-1, 3).astype(np.float64))
                    if path == "scale":
                        values = np.abs(values)
                elif path == "rotation":  # the axis turns as a vector does
                    q = values.reshape(-1, 4)
                    values = np.column_stack([q[:, 0], q[:, 2], -q[:, 1], q[:, 3]]).astype(np.float32)
                kind = {"weights": "SCALAR", "translation": "VEC3", "scale": "VEC3", "rotation": "VEC4"}[path]
                shape = {"SCALAR": -1, "VEC3": (-1, 3), "VEC4": (-1, 4)}[kind]
                samplers.append({"input": self.accessor("other", times, "SCALAR", minmax=True),
                                 "output": self.accessor("other", values.reshape(shape), kind),
                                 "interpolation": "LINEAR"})
                channels.append({"sampler": len(samplers) - 1,
                                 "target": {"node": node_index[node_name], "path": path}})
            if channels:
                self.doc.setdefault("animations", []).append(
                    {"name": anim.name, "samplers": samplers, "channels": channels})

    # -- finishing -------------------------------------------------------------
    def _binary(self) -> list[_Group | bytes]:
        """Lay out the buffer: returns its pieces in order, groups (written chunk by chunk
        by :meth:`_write_pieces`) and bytes, each padded to 8 bytes."""
        pieces: list[_Group | bytes] = []
        views: list[dict[str, Any]] = []
        remap: dict[int, int] = {}
        offset = 0
        for name, group in self.groups.items():
            if not group.size:
                continue  # an empty view would be an unused object to validators
            group.fill_minmax()
            view: dict[str, Any] = {"buffer": 0, "byteOffset": offset, "byteLength": int(group.size)}
            if group.target is not None:
                view["target"] = group.target
            if group.stride is not None:
                view["byteStride"] = group.stride
            remap[self._group_ids[name]] = len(views)
            views.append(view)
            pieces += [group, b"\0" * ((-group.size) % _ALIGN)]
            offset += group.size + (-group.size) % _ALIGN
        self.doc["accessors"].remap_views(remap)
        shift = len(views)
        for data, name in self._loose:
            views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(data)})
            if name is not None:
                views[-1]["name"] = name
            pieces += [data, b"\0" * ((-len(data)) % _ALIGN)]
            offset += len(data) + (-len(data)) % _ALIGN
        for holder, key in self._loose_refs():
            holder[key] += shift
        self.doc["bufferViews"] = views
        if offset:
            self.doc["buffers"] = [{"byteLength": offset}]
        else:
            del self.doc["buffers"], self.doc["bufferViews"]
        return pieces

    @staticmethod
    def _write_pieces(pieces: list[_Group | bytes], out: BinaryIO) -> None:
        for piece in pieces:
            if isinstance(piece, _Group):
                for chunk in piece.chunks():
                    out.write(memoryview(chunk))
            else:
                out.write(piece)

    def _loose_refs(self):
        for image in self.doc.get("images", []):
            yield image, "bufferView"
        for ref in self._attachment_refs:
            yield ref, "bufferView"
        meta = self.doc.get("extensions", {}).get("EXT_structural_metadata")
        if meta:
            for table in meta.get("propertyTables", []):
                for prop in table["properties"].values():
                    for key in ("values", "stringOffsets"):
                        if key in prop:
                            yield prop, key

    def _finish_json(self) -> dict[str, Any]:
        doc = self.doc
        for key in ("meshes", "materials", "accessors", "nodes"):
            if not doc[key]:
                del doc[key]
        if self.extensions_used:
            doc["extensionsUsed"] = sorted(self.extensions_used)
        return doc

    def write_glb(self, out: BinaryIO) -> None:
        """Write the GLB to ``out`` piece by piece: a city's buffer is never joined in
        memory, nor (when ``out`` can seek, as files can) its JSON, whose length the
        header then gets afterwards."""
        pieces = self._binary()
        doc = self._finish_json()
        bin_length = sum(p.size if isinstance(p, _Group) else len(p) for p in pieces)
        parts = self._json_parts(doc)
        seekable = out.seekable() if hasattr(out, "seekable") else False
        start = out.tell() if seekable else 0
        if not seekable:
            parts = list(parts)  # the header comes first and holds the JSON's length
        out.write(self._glb_header(0 if seekable else sum(len(p) for p in parts), bin_length))
        size = 0
        for part in parts:
            out.write(part)
            size += len(part)
        pad = (-size) % 4
        out.write(b" " * pad)
        size += pad
        if bin_length:
            out.write(struct.pack("<I4s", bin_length, b"BIN\0"))
            self._write_pieces(pieces, out)
        if seekable:
            end = out.tell()
            out.seek(start)
            out.write(self._glb_header(size, bin_length))
            out.seek(end)

    @staticmethod
    def _glb_header(json_size: int, bin_length: int) -> bytes:
        """The file header and the JSON chunk's header (lengths include the JSON's padding)."""
        json_size += (-json_size) % 4
        total = 12 + 8 + json_size + (8 + bin_length if bin_length else 0)
        return struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", json_size, b"JSON")

    def _json_parts(self, doc: dict[str, Any]):
        """The JSON document as byte strings (or views of them) to write one after another:
        the bytes ``_dumps(doc)`` would give.

        A city's long lists (millions of accessors, a mesh and a node per building) are
        serialised a batch at a time, so their text is never held whole; accessors
        become dicts only for their batch.
        """
        accessors = doc.get("accessors")
        bounds = self._bounds()
        long = [k for k in _STREAMED if k in doc and len(doc[k]) > 2 * _JSON_BATCH]
        if accessors is not None and "accessors" not in long:
            doc["accessors"] = accessors.dicts(0, len(accessors), bounds)
        if not long:
            yield _dumps(doc)
            return
        lists = {k: doc[k] for k in long}
        for k in long:
            doc[k] = f"\u0000vcm-{k}\u0000"  # stands in for the list while the rest is serialised
        text = _dumps(doc)
        marks = sorted((text.index(_dumps(doc[k])), k) for k in long)
        at = 0
        for pos, key in marks:
            yield text[at:pos]
            at = pos + len(_dumps(doc[key]))
            items, n = lists[key], len(lists[key])
            for a in range(0, n, _JSON_BATCH):
                b = min(n, a + _JSON_BATCH)
                batch = items.dicts(a, b, bounds) if key == "accessors" else items[a:b]
                # The batch's text without its brackets, as a view: a city's are 275 MB,
                # which slicing and joining would copy twice over.
                yield b"[" if a == 0 else b","
                yield memoryview(_dumps(batch))[1:-1]
                if b == n:
                    yield b"]"
        yield text[at:]
        for k in long:
            doc[k] = lists[k] if k != "accessors" else []

    def _bounds(self) -> list[list]:
        """Per ENU group, where its accessors' computed min/max go (see :meth:`_Accessors.dicts`)."""
        return [[g.minmax_doc, g.bounds, 0] for g in self.groups.values() if g.enu]

    def glb(self) -> bytes:
        buffer = io.BytesIO()
        self.write_glb(buffer)
        return buffer.getvalue()

    def gltf(self) -> bytes:
        pieces = self._binary()
        doc = self._finish_json()
        if doc.get("accessors"):
            doc["accessors"] = doc["accessors"].dicts(0, len(doc["accessors"]), self._bounds())
        if "buffers" in doc:
            joined = io.BytesIO()
            self._write_pieces(pieces, joined)
            binary = joined.getvalue()
            doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(binary).decode()
        return orjson.dumps(doc, option=orjson.OPT_INDENT_2 | orjson.OPT_SERIALIZE_NUMPY, default=_default) + b"\n"


def _dumps(doc: dict[str, Any]) -> bytes:
    """Compact UTF-8 JSON. orjson writes a city's 100 MB of glTF JSON about 14 times
    faster than the standard library (measured: 0.13 s against 1.8 s for 400,000
    accessors), with the same shortest round-trip floats, and numpy arrays (position
    bounds) directly. Metadata has been through :func:`_clean`, so no NaN or infinity
    can reach it."""
    return orjson.dumps(doc, default=_default, option=orjson.OPT_SERIALIZE_NUMPY)


def _quat_from_to(a: np.ndarray, b: np.ndarray) -> list[float]:
    """Unit quaternion (x, y, z, w) rotating unit vector ``a`` onto ``b``."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    cross = np.cross(a, b)
    dot = float(np.dot(a, b))
    if dot < -0.999999:
        axis = np.cross(a, [1.0, 0.0, 0.0])
        if np.linalg.norm(axis) < 1e-6:
            axis = np.cross(a, [0.0, 1.0, 0.0])
        axis /= np.linalg.norm(axis)
        return [float(axis[0]), float(axis[1]), float(axis[2]), 0.0]
    q = np.array([cross[0], cross[1], cross[2], 1.0 + dot])
    q /= np.linalg.norm(q)
    return [float(x) for x in q]


def _look_rotation(eye: np.ndarray, target: np.ndarray) -> list[float]:
    """Quaternion turning a glTF camera (looking down -z, y up) at ``target``."""
    forward = target - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    if np.linalg.norm(right) < 1e-9:
        right = np.array([1.0, 0.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    m = np.column_stack([right, up, -forward])  # camera axes in world coordinates
    return _quat_from_matrix(m)


def _quat_from_matrix(m: np.ndarray) -> list[float]:
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 0.5 / math.sqrt(trace + 1.0)
        q = [(m[2, 1] - m[1, 2]) * s, (m[0, 2] - m[2, 0]) * s, (m[1, 0] - m[0, 1]) * s, 0.25 / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    norm = math.sqrt(sum(x * x for x in q))
    return [float(x / norm) for x in q]
