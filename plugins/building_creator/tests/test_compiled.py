"""The compiled roof pipeline (mypyc, see setup.py) and the plain Python one give the same
bits, and a stale build is never run."""

from __future__ import annotations

import numpy as np

from vcm_core.testing import CompiledContract


def _star(k: int, seed: int) -> list[list[float]]:
    rng = np.random.default_rng(seed)
    angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    return (np.column_stack([np.cos(angles), np.sin(angles)]) * rng.uniform(4, 15, k)[:, None]).tolist()


class TestCompiledSkeleton(CompiledContract):
    package = "vcm_building_creator"
    stale_module = "skeleton"
    # Footprints with reflex corners, a courtyard (merge events) and one large enough for
    # the vectorised event search.
    probe = """
        from vcm_building_creator.skeleton import SkeletonError, hipped_faces
        result = []
        for outline, holes in data:
            try:
                rings, faces = hipped_faces(outline, holes)
                result.append([[r.tolist() for r in rings], faces])
            except SkeletonError as exc:
                result.append(str(exc))
    """
    probe_input = [
        ([[0, 0], [20, 0], [20, 6], [6, 6], [6, 16], [0, 16]], []),
        ([[0, 0], [24, 0], [24, 6], [15, 6], [15, 18], [9, 18], [9, 6], [0, 6]], []),
        ([[0, 0], [20, 0], [20, 16], [14, 16], [14, 6], [6, 6], [6, 16], [0, 16]], []),
        ([[0, 0], [30, 0], [30, 30], [0, 30]], [[[5, 5], [12, 5], [12, 25], [5, 25]]]),
        ([[0, 0], [1, 0], [2, 0]], []),
        *((_star(k, k), []) for k in (7, 12, 16, 120)),
    ]
