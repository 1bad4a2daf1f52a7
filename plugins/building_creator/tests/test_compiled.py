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
    # Footprints with reflex corners, a courtyard (merge events) and stars up to 120 corners.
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


#: Footprint families for the solid probe: a rectangle, L, T and U, one with a corner on
#: a straight side, one off the grid, and a rectangle with a courtyard.
_RING = [[0, 0], [12, 0], [12, 7], [0, 7]]
_FAMILIES = {
    "rectangle": (_RING, []),
    "l": ([[0, 0], [20, 0], [20, 6], [6, 6], [6, 16], [0, 16]], []),
    "t": ([[0, 0], [24, 0], [24, 6], [15, 6], [15, 18], [9, 18], [9, 6], [0, 6]], []),
    "u": ([[0, 0], [20, 0], [20, 16], [14, 16], [14, 6], [6, 6], [6, 16], [0, 16]], []),
    "straight_corner": ([[0, 0], [5, 0], [10, 0], [10, 6], [0, 6]], []),
    "off_grid": ([[1480.7651224254341, -582.4558162167282], [1498.3243177431534, -581.8449620465825],
                  [1498.9, -565.2], [1481.1, -566.0]], []),
    "courtyard": ([[0, 0], [30, 0], [30, 24], [0, 24]], [[[8, 6], [8, 18], [22, 18], [22, 6]]]),
}


class TestCompiledSolids(CompiledContract):
    """solid.build, compiled and plain, gives the same bits for every shape on every footprint
    family, with and without storeys, insets, UVs, orientation and float32."""

    package = "vcm_building_creator"
    stale_module = "solid"
    probe = """
        import hashlib
        from vcm_building_creator.roofs import SHAPES
        from vcm_building_creator.solid import Insets, Orientation, build
        options = [
            {},
            {"floor_heights": [3.0, 6.0], "uvs": False},
            {"insets": Insets(cornice_m=0.2, plinth_m=0.3), "float32": True},
            {"floor_heights": [3.0, 6.0], "insets": Insets(terrace_m=1.5)},
            {"orientation": Orientation(direction_deg=135.0, across=True)},
        ]
        result = {}
        for family, (outline, holes) in sorted(data.items()):
            for shape in SHAPES:
                for k, extra in enumerate(options):
                    built = build(outline, 0.0, 9.0, shape, 3.5, holes=holes, **extra)
                    digest = hashlib.sha256()
                    for prim in built.primitives:
                        for part in (prim.vertices, prim.faces, prim.normals, prim.uvs):
                            digest.update(b"-" if part is None else part.tobytes())
                        digest.update(str(prim.material).encode())
                    result[f"{family}/{shape}/{k}"] = [built.shape, built.reason, built.ridge_z, digest.hexdigest()]
    """
    probe_input = _FAMILIES
