"""A performance sampled into frames: morph weights for every target and joint rotations.

Frames are what the GLB's animation clip stores (sampled at a fixed rate with
linear interpolation, which every glTF player handles) and what the renderer poses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vcm_face.arkit import ARKIT_NAMES
from vcm_face.controls import EMOTIONS, TARGET_NAMES, VISEME_SHAPES, VISEMES, expression_arkit
from vcm_face.head import HeadModel
from vcm_face.keyframer import Performance
from vcm_face.pose import quat_mul, yaw_pitch_roll

COARTICULATION_S = 0.06  # how far a viseme reaches into its neighbours
ARTICULATION = 0.9       # conversational speech does not reach the visemes' full shapes
BREATH_PERIOD_S = 4.2
FORWARD = np.array([0.0, -1.0, 0.0])  # the eyes' rest direction (the head looks south)
_COL = {name: i for i, name in enumerate(TARGET_NAMES)}
ROTATED_JOINTS = ("neck01", "head", "eye.L", "eye.R")


@dataclass
class Frames:
    """``weights``: (frames, targets) in 0-1, columns in :data:`TARGET_NAMES` order;
    ``rotations``: joint -> (frames, 4) local quaternions (x, y, z, w), ENU axes."""

    times: np.ndarray
    weights: np.ndarray
    rotations: dict[str, np.ndarray]

    def weights_at(self, i: int) -> dict[str, float]:
        return {name: float(w) for name, w in zip(TARGET_NAMES, self.weights[i]) if w > 1e-4}

    def rotations_at(self, i: int) -> dict[str, np.ndarray]:
        return {j: q[i] for j, q in self.rotations.items()}


def _envelope(t: np.ndarray, points: list[tuple[float, float]]) -> np.ndarray:
    xs, ys = zip(*points)
    return np.interp(t, xs, ys, left=ys[0], right=ys[-1])


def sample(perf: Performance, head: HeadModel, fps: float = 30.0) -> Frames:
    n = int(math.ceil(perf.duration * fps)) + 1
    t = np.arange(n) / fps
    weights = np.zeros((n, len(TARGET_NAMES)))
    levels = np.column_stack([np.interp(t, perf.expressions[e].times, perf.expressions[e].values) for e in EMOTIONS])
    weights[:, :len(ARKIT_NAMES)] = expression_arkit(levels)
    for key in perf.visemes:
        if key.viseme == "sil":
            continue
        d = key.end - key.start
        edge = min(COARTICULATION_S, d / 2)
        sel = (t > key.start - COARTICULATION_S) & (t < key.end + COARTICULATION_S)
        if not sel.any():
            continue
        env = key.weight * ARTICULATION * _envelope(t[sel], [
            (key.start - COARTICULATION_S, 0.0), (key.start + edge, 1.0), (key.end - edge, 1.0),
            (key.end + COARTICULATION_S, 0.0)])
        col = _COL[f"viseme_{key.viseme}"]
        weights[sel, col] = np.maximum(weights[sel, col], env)
    blink = np.zeros(n)
    for start, length in perf.blinks:
        sel = (t >= start) & (t <= start + length)
        if sel.any():
            blink[sel] = np.maximum(blink[sel], _envelope(t[sel], [
                (start, 0.0), (start + 0.4 * length, 1.0), (start + 0.55 * length, 1.0), (start + length, 0.0)]))
    for side in ("Left", "Right"):
        col = _COL[f"eyeBlink{side}"]
        weights[:, col] = np.maximum(weights[:, col], blink)
    breath_pitch = np.radians(0.5) * np.sin(2 * np.pi * t / BREATH_PERIOD_S)
    for when, kind, strength in perf.breaths:
        if kind == "gasp":
            env = _envelope(t, [(when, 0.0), (when + 0.18, 1.0), (when + 0.3, 1.0), (when + 0.6, 0.0)])
            for shape, w in (("jawOpen", 0.35), ("browInnerUp", 0.45), ("eyeWideLeft", 0.4), ("eyeWideRight", 0.4)):
                weights[:, _COL[shape]] += w * env
            breath_pitch -= np.radians(4.0) * env
        else:
            env = strength * _envelope(t, [(when, 0.0), (when + 0.3, 1.0), (when + 0.75, 0.0)])
            for shape, w in (("jawOpen", 0.07), ("noseSneerLeft", 0.12), ("noseSneerRight", 0.12)):
                weights[:, _COL[shape]] += w * env
            breath_pitch -= np.radians(1.2) * env
    np.clip(weights, 0.0, 1.0, out=weights)
    # Pitch is about east: negative lifts the chin of a head looking south.
    ht, yaw, pitch, roll = (np.array(c) for c in zip(*perf.head))
    head_q = [yaw_pitch_roll(y, p, r) for y, p, r in zip(np.interp(t, ht, yaw), np.interp(t, ht, pitch),
                                                        np.interp(t, ht, roll))]
    neck_q = [yaw_pitch_roll(0.0, p) for p in breath_pitch]
    gt = np.array([g[0] for g in perf.gaze])
    targets = np.array([g[1] for g in perf.gaze])
    aim = np.column_stack([np.interp(t, gt, targets[:, k]) for k in range(3)])
    eyes = _aim_eyes(head, neck_q, head_q, aim)
    rotations = {"neck01": np.array(neck_q), "head": np.array(head_q), **eyes}
    return Frames(t, weights.astype(np.float32), rotations)


def _aim_eyes(head: HeadModel, neck_q, head_q, aim: np.ndarray) -> dict[str, np.ndarray]:
    """Local eye rotations that point each eye at its frame's target (an aim constraint)."""
    from vcm_face.pose import quat_to_matrix

    rig = head.rig
    neck, head_rest = rig.rest[rig.index("neck01")], rig.rest[rig.index("head")]
    out = {}
    for joint in ("eye.L", "eye.R"):
        eye_rest = rig.rest[rig.index(joint)]
        quats = np.zeros((len(aim), 4))
        for i, (qn, qh) in enumerate(zip(neck_q, head_q)):
            rn, rh = quat_to_matrix(qn), quat_to_matrix(qh)
            head_pos = neck + rn @ (head_rest - neck)
            parent = rn @ rh  # the joints between head and eye carry no rotation
            eye_pos = head_pos + parent @ (eye_rest - head_rest)
            d = aim[i] - eye_pos
            world = _from_to(FORWARD, d / np.linalg.norm(d))
            quats[i] = quat_mul(_conj(quat_mul(qn, qh)), world)
        out[joint] = quats
    return out


def _conj(q: np.ndarray) -> np.ndarray:
    return np.array([-q[0], -q[1], -q[2], q[3]])


def _from_to(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    c = np.cross(a, b)
    q = np.array([c[0], c[1], c[2], 1.0 + float(a @ b)])
    return q / np.linalg.norm(q)


def viseme_targets(head: HeadModel) -> dict[str, np.ndarray]:
    """The ``viseme_*`` morph targets of a head, built from its ARKit blendshapes."""
    out = {}
    for v in VISEMES:
        delta = np.zeros_like(head.targets[ARKIT_NAMES[0]], dtype=np.float64)
        for name, w in VISEME_SHAPES[v].items():
            delta += w * head.targets[name]
        out[f"viseme_{v}"] = delta.astype(np.float32)
    return out
