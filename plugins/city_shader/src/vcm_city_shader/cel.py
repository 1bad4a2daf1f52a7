"""Cel shading (Lake et al. 2000): a hard boundary between a few flat tones per
material instead of smooth shading, each face's tone picked from the light's
direction, baked into vertex colours of unlit materials so that any viewer shows
the bands; and the inverted-hull outline."""

from __future__ import annotations

import numpy as np

from vcm_city_shader.faces import Flat, Welded, lambert, tone_levels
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


def cel_colours(faces: Flat, towards_light: np.ndarray, tones: int, thresholds: np.ndarray,
                floor: float) -> tuple[np.ndarray, np.ndarray]:
    """Per corner, the grey of its face's tone (RGBA, multiplied with the material's
    colour), and per face its tone."""
    tone = tone_index(lambert(faces.normals, towards_light), thresholds)
    grey = tone_levels(tones, floor)[tone].astype(np.float32)
    colours = np.ones((3 * faces.count, 4), dtype=np.float32)
    colours[:, :3] = np.repeat(grey, 3)[:, None]
    return colours, tone


def cel_material(scene: Scene, material: int) -> int:
    """The unlit copy of ``material`` that cel-shaded faces use (its colour, its image)."""
    mid = CEL_BASE + material
    if mid not in scene.materials:
        base = scene.materials.get(material) or Material(material, f"material {material}")
        scene.materials[mid] = Material(mid, f"{base.name} (cel)", color=base.color, texture_png=base.texture_png,
                                        alpha_cutoff=base.alpha_cutoff, double_sided=base.double_sided, unlit=True)
    return mid


def hull_vertices(mesh: Welded, width_m: float) -> np.ndarray:
    """The welded corners pushed out along their normals by ``width_m``. Each face's
    normal counts by its angle at the corner, so that a corner moves the same way however
    its faces were split into triangles."""
    v, f = mesh.vertices, mesh.faces
    normals = np.zeros_like(v)
    for k in range(3):
        a = v[f[:, (k + 1) % 3]] - v[f[:, k]]
        b = v[f[:, (k + 2) % 3]] - v[f[:, k]]
        cos = (a * b).sum(axis=1) / np.maximum(np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1), 1e-12)
        weighted = mesh.normals * np.arccos(np.clip(cos, -1.0, 1.0))[:, None]
        for axis in range(3):
            normals[:, axis] += np.bincount(f[:, k], weights=weighted[:, axis], minlength=len(v))
    normals /= np.maximum(np.linalg.norm(normals, axis=1), 1e-12)[:, None]
    return v + normals * width_m


def outline_hull(mesh: Welded, pushed: np.ndarray, node: int, material: int) -> Primitive | None:
    """Node ``node``'s inverted hull: its surface pushed out and turned inside out, so
    that back-face culling, which every viewer does for single-sided materials, leaves
    only a rim around the silhouette."""
    v0, v1 = mesh.vertex_starts[node], mesh.vertex_starts[node + 1]
    f0, f1 = mesh.face_starts[node], mesh.face_starts[node + 1]
    if f1 == f0:
        return None
    faces = (mesh.faces[f0:f1, ::-1] - v0).astype(np.uint32)
    return Primitive.of_arrays(pushed[v0:v1], np.ascontiguousarray(faces), material)
