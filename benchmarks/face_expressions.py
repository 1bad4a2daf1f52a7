"""How the six expressions read: FACS landmark motion, distinctness, and a classifier's verdict.

    .venv/bin/python benchmarks/face_expressions.py            # tables for docs/benchmarks.md
    .venv/bin/python benchmarks/face_expressions.py --curve    # the level curve's measurement

1. The displacement (mm) of the landmarks FACS describes the units by, at levels 3, 6
   and 10, against the neutral face (``vcm_face.measure``).
2. Every pair of expressions at level 6: the distance between their landmark motions.
3. face-api's photo-trained expression classifier (npm ``@vladmandic/face-api``, in
   headless Chromium) on the default head turned -20..20 degrees in five views,
   probabilities averaged: the confusion table at 3, 6 and 10, and how many of the six
   it names. With ``--seeds``, the same on per-user heads.
4. ``--curve``: the classifier's probability for the right expression as the prototypes'
   intensity grows, which sets ``EXPRESSION_GAMMA``.
"""

from __future__ import annotations

import argparse
import itertools
import sys

import numpy as np


def landmark_table(head) -> None:
    from vcm_face.controls import EMOTIONS, control_weights
    from vcm_face.measure import LANDMARKS, landmark_motion, landmark_vertices, motion_vector
    from vcm_face.pose import pose

    where = landmark_vertices(head)
    print("| expression | level | " + " | ".join(LANDMARKS) + " |")
    print("| --- | --- |" + " --- |" * len(LANDMARKS))
    at6 = {}
    for emotion in EMOTIONS:
        for level in (3, 6, 10):
            m = landmark_motion(head, pose(head, control_weights({emotion: level})), where)
            if level == 6:
                at6[emotion] = motion_vector(m)
            print(f"| {emotion} | {level} | " + " | ".join(f"{m[k]:+.1f}" for k in LANDMARKS) + " |")
    pairs = sorted((float(np.linalg.norm(at6[a] - at6[b])), a, b) for a, b in itertools.combinations(EMOTIONS, 2))
    print("\nclosest pairs at level 6 (landmark distance, mm): "
          + ", ".join(f"{a}-{b} {d:.1f}" for d, a, b in pairs[:4]))


def confusion(head, levels, node_modules) -> None:
    from vcm_face.controls import EMOTIONS
    from vcm_face.judge import CLASSES, judge_expressions, recognised

    table = judge_expressions(head, levels, node_modules)
    print("| expression | level | " + " | ".join(CLASSES) + " | named as |")
    print("| --- | --- |" + " --- |" * (len(CLASSES) + 1))
    for cell in [("neutral", 0)] + [(e, level) for level in levels for e in EMOTIONS]:
        p = table[cell]
        print(f"| {cell[0]} | {cell[1]} | " + " | ".join(f"{x:.2f}" for x in p) + f" | {CLASSES[int(np.argmax(p))]} |")
    for level in levels:
        names = recognised(table, level)
        print(f"level {level}: {len(names)} of 6 named ({', '.join(names)})")


def curve(head, node_modules) -> None:
    from vcm_face.arkit import ARKIT_NAMES
    from vcm_face.controls import EMOTIONS, EXPRESSION_MATRIX
    from vcm_face.judge import OURS, VIEWS_DEG, classify
    from vcm_face.pose import pose
    from vcm_face.render import HeadRenderer

    shares = (0.2, 0.4, 0.6, 0.7, 0.8, 0.9, 1.0)
    cells = [(e, s) for e in EMOTIONS for s in shares]
    images = []
    for yaw in VIEWS_DEG:
        renderer = HeadRenderer(head, size=(360, 420), yaw_deg=yaw)
        for emotion, share in cells:
            w = np.clip(share * EXPRESSION_MATRIX[EMOTIONS.index(emotion)], 0.0, 1.0)
            images.append(renderer.frame(pose(head, {ARKIT_NAMES[i]: float(w[i]) for i in np.flatnonzero(w)})))
        renderer.close()
    results = classify(images, node_modules)
    print("probability of the right expression by intensity (share of the prototype):")
    print("| expression | " + " | ".join(f"{s:.1f}" for s in shares) + " |")
    print("| --- |" + " --- |" * len(shares))
    right = np.zeros((len(EMOTIONS), len(shares)))
    for k, (emotion, share) in enumerate(cells):
        ps = [results[v * len(cells) + k]["expressions"][OURS[emotion]] for v in range(len(VIEWS_DEG))]
        right[EMOTIONS.index(emotion), shares.index(share)] = np.mean(ps)
    for i, emotion in enumerate(EMOTIONS):
        print(f"| {emotion} | " + " | ".join(f"{x:.2f}" for x in right[i]) + " |")
    relative = right / np.maximum(right[:, -1:], 1e-9)
    mean = relative.mean(axis=0)
    clear = float(np.interp(2.0 / 3.0, mean, shares))  # where the average reaches 2/3 of its full value
    print(f"\nthe average reaches 2/3 of its full-intensity probability at {clear:.2f} of the prototype; "
          f"level 6 lands there with gamma = ln({clear:.2f}) / ln(0.6) = {np.log(clear) / np.log(0.6):.2f}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--curve", action="store_true", help="measure the level curve instead")
    parser.add_argument("--seeds", type=int, nargs="*", default=[], help="also judge these per-user heads")
    args = parser.parse_args()
    from vcm_core.testing.gltf import node_modules_with, node_tool_problem
    from vcm_face.head import default_head
    from vcm_face.judge import PACKAGE, chromium
    from vcm_face.variation import Look, vary

    head = default_head()
    problem = node_tool_problem(PACKAGE) or (None if chromium() else "Debian's chromium is not installed")
    if args.curve:
        if problem:
            print(problem, file=sys.stderr)
            return 1
        curve(head, node_modules_with(PACKAGE))
        return 0
    landmark_table(head)
    if problem:
        print(f"\nno classifier: {problem}", file=sys.stderr)
        return 1
    print("\ndefault head")
    confusion(head, (3, 6, 10), node_modules_with(PACKAGE))
    for seed in args.seeds:
        print(f"\nhead of seed {seed}")
        confusion(vary(head, Look.from_seed(seed)), (6, 10), node_modules_with(PACKAGE))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
