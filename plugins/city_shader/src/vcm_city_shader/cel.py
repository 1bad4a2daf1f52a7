"""Cel shading (Lake et al. 2000): a hard boundary between a few flat tones per
material instead of smooth shading, each face's tone picked from the light's
direction, baked into vertex colours of unlit materials so that any viewer shows
the bands; and the inverted-hull outline."""

from __future__ import annotations

import numpy as np

from vcm_city_shader.faces import Welded, flat, lambert, tone_levels
from vcm_city_shader.kernel import CEL_BASE
from vcm_core.scene import Material, Primitive, Scene


def thresholds_for(tones: int, given: list[float] | None) -> np.ndarray:
    """Where one tone gives way to the next, in Lambert's cosine: the given ones, or even steps."""
    if given:
        return np.array(sorted(given), dtype=np.float64)
    return np.arange(1, tones) / tones


def tone_index(light: np.ndarray, thresholds: np.ndarray) -> np.ndarray:
    """Per face, its tone (0 darkest) from its Lambert cosine."""
    return np.searchsorted(thresholds, light, side="right")


def cel_primitive(prim: Primitive, towards_light: np.ndarray, tones: int, thresholds: np.ndarray,
                  floor: float) -> tuple[Primitive, np.ndarray]:
    """``prim`` with each face one flat tone (vertex colours) of the unlit cel copy of its
    material; and the tone of each face."""
    faces = flat(prim)
    tone = tone_index(lambert(faces.normals, towards_light), thresholds)
    brightness = tone_levels(tones, floor)[tone]
    colors = np.repeat(np.column_stack([brightness, brightness, brightness, np.ones(faces.count)]), 3, axis=0)
    out = Primitive(faces.corners, np.arange(3 * faces.count, dtype=np.uint32).reshape(-1, 3),
                    CEL_BASE + prim.material, uvs=faces.uvs, colors=colors.astype(np.float32))
    out.normals = np.repeat(faces.normals, 3, axis=0).astype(np.float32)
    return out, tone


def cel_material(scene: Scene, material: int) -> None:
    """The unlit copy of ``material`` that cel-shaded faces use (its colour, its image)."""
    if CEL_BASE + material in scene.materials:
        return
    base = scene.materials.get(material) or Material(material, f"material {material}")
    scene.materials[CEL_BASE + material] = Material(CEL_BASE + material, f"{base.name} (cel)", color=base.color,
                                                    texture_png=base.texture_png, alpha_cutoff=base.alpha_cutoff,
                                                    double_sided=base.double_sided, unlit=True)


def outline_hull(mesh: Welded, width_m: float, material: int) -> Primitive | None:
    """The inverted hull: the surface pushed out along its vertex normals by ``width_m``
    and turned inside out, so that back-face culling, which every viewer does for
    single-sided materials, leaves only a rim around the silhouette."""
    if not len(mesh.faces):
        return None
    v, f = mesh.vertices, mesh.faces
    # Each face's normal weighted by its angle at the corner, so that a corner moves the
    # same way however its faces were split into triangles.
    normals = np.zeros_like(v)
    for k in range(3):
        a = v[f[:, (k + 1) % 3]] - v[f[:, k]]
        b = v[f[:, (k + 2) % 3]] - v[f[:, k]]
        cos = (a * b).sum(axis=1) / np.maximum(np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1), 1e-12)
        np.add.at(normals, f[:, k], mesh.normals * np.arccos(np.clip(cos, -1.0, 1.0))[:, None])
    normals /= np.maximum(np.linalg.norm(normals, axis=1), 1e-12)[:, None]
    return Primitive(v + normals * width_m, f[:, ::-1].copy(), material)
