"""Styles for deforming primitives (skinned, or with morph targets: the heads), baked
per vertex so that every corner, and with it the rig's joints, weights and targets,
stays as it was and the face still speaks."""

from __future__ import annotations

from typing import Any

import numpy as np

from vcm_city_shader import cel, hatching, watercolour
from vcm_city_shader.faces import lambert, plane_axes, tone_levels
from vcm_core.geometry.normals import vertex_normals as core_vertex_normals
from vcm_core.scene import Primitive

#: The line style's shaded tone on a rigged surface, a share of the paper's colour.
LINE_SHADE = 0.78


def is_rigged(prim: Primitive) -> bool:
    return prim.joints is not None or bool(prim.morph_targets)


def vertex_normals(prim: Primitive) -> np.ndarray:
    if prim.normals is None:
        return core_vertex_normals(prim.vertices, prim.faces)
    n = np.asarray(prim.normals, dtype=np.float64)
    return n / np.maximum(np.linalg.norm(n, axis=1), 1e-12)[:, None]


def _same_rig(prim: Primitive, faces: np.ndarray, material: int, *, colors: np.ndarray | None = None,
              uvs: np.ndarray | None = None) -> Primitive:
    return Primitive(prim.vertices, faces, material, normals=prim.normals, uvs=uvs if uvs is not None else prim.uvs,
                     morph_targets=prim.morph_targets, joints=prim.joints, weights=prim.weights, colors=colors)


def _greys(values: np.ndarray) -> np.ndarray:
    out = np.ones((len(values), 4), dtype=np.float32)
    out[:, :3] = values[:, None]
    return out


def _vertex_uvs(prim: Primitive, normals: np.ndarray, tile_m: float) -> np.ndarray:
    along, up = plane_axes(normals)
    v = prim.vertices.astype(np.float64)
    return (np.column_stack([(v * along).sum(axis=1), (v * up).sum(axis=1)]) / tile_m).astype(np.float32)


def restyle(prim: Primitive, style: str, opt: dict[str, Any], towards: np.ndarray,
            materials: dict[str, int]) -> list[Primitive]:
    """``prim`` in ``style``, its corners and rig untouched. ``materials`` names the
    styled materials made for it: ``cel``, ``paper``, ``hatching`` (the first tone's ID,
    the others following) or ``watercolour``."""
    light = lambert(vertex_normals(prim), towards)
    if style == "cel":
        tone = cel.tone_index(light, cel.thresholds_for(opt["tones"], opt["thresholds"]))
        return [_same_rig(prim, prim.faces, materials["cel"],
                          colors=_greys(tone_levels(opt["tones"], opt["shade_floor"])[tone]))]
    if style == "line":  # no lines on a moving face: paper in two tones, as a quick drawing
        return [_same_rig(prim, prim.faces, materials["paper"], colors=_greys(np.where(light > 0.5, 1.0, LINE_SHADE)))]
    if style == "hatching":
        # A face's strokes are its corners' mean light's.
        tone = hatching.tone_of(light[prim.faces.astype(np.int64)].mean(axis=1), opt["hatching_tones"])
        uvs = _vertex_uvs(prim, vertex_normals(prim), opt["tile_m"])
        return [_same_rig(prim, np.ascontiguousarray(prim.faces[tone == k]), materials["hatching"] + int(k), uvs=uvs)
                for k in np.unique(tone)]
    step = np.digitize(light, (0.33, 0.66))
    density = np.array(watercolour.DENSITY_STEPS[::-1])[step]
    size = float(np.ptp(prim.vertices, axis=0).max()) or 1.0  # one wash over the whole surface
    return [_same_rig(prim, prim.faces, materials["watercolour"], colors=_greys(density),
                      uvs=_vertex_uvs(prim, vertex_normals(prim), size) + 0.5)]
