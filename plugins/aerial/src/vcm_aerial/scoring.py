"""Detection scores against labelled footprints: precision, recall, F1 at an IoU, median IoU.

Matching is one to one, greedy by IoU (the SpaceNet challenge's rule): the pair of a
detection and a label with the highest IoU is matched first, and so on while IoU is
at least the threshold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely


@dataclass
class Scores:
    detections: int
    labels: int
    matched: int
    precision: float
    recall: float
    f1: float
    median_iou: float
    pairs: list[tuple[int, int, float]]  # (detection, label, IoU)


def score(detected: list[shapely.Geometry], labelled: list[shapely.Geometry], iou_at: float = 0.5) -> Scores:
    """Scores of ``detected`` against ``labelled`` polygons (one CRS, any units)."""
    det = np.array([shapely.make_valid(p) for p in detected], dtype=object)
    lab = np.array([shapely.make_valid(p) for p in labelled], dtype=object)
    candidates: list[tuple[float, int, int]] = []
    if len(det) and len(lab):
        tree = shapely.STRtree(lab)
        d_idx, l_idx = tree.query(det, predicate="intersects")
        inter = shapely.area(shapely.intersection(det[d_idx], lab[l_idx]))
        union = shapely.area(shapely.union(det[d_idx], lab[l_idx]))
        iou = np.where(union > 0, inter / np.maximum(union, 1e-12), 0.0)
        candidates = sorted(((float(v), int(a), int(b)) for v, a, b in zip(iou, d_idx, l_idx) if v >= iou_at),
                            key=lambda c: (-c[0], c[1], c[2]))
    used_d: set[int] = set()
    used_l: set[int] = set()
    pairs = []
    for v, a, b in candidates:
        if a in used_d or b in used_l:
            continue
        used_d.add(a)
        used_l.add(b)
        pairs.append((a, b, v))
    matched = len(pairs)
    precision = matched / len(det) if len(det) else 0.0
    recall = matched / len(lab) if len(lab) else 0.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    median = float(np.median([p[2] for p in pairs])) if pairs else 0.0
    return Scores(len(det), len(lab), matched, precision, recall, f1, median, pairs)
