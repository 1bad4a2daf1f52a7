"""One node's progressive mesh: weld it, collapse it as far as it goes, record the splits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vcm_core.scene import Node, Primitive
from vcm_polygon_reductor import kernel
from vcm_polygon_reductor.collapse import Energy, simplify
from vcm_polygon_reductor.mesh import Welded, morph_attributes, primitives, protected, weld
from vcm_polygon_reductor.record import ProgressiveMesh


@dataclass(frozen=True)
class KindOptions:
    """How one kind of node is reduced (a recipe's ``kinds:`` entry).

    ``solid`` welds the node into a closed solid (flat shading rebuilt per level);
    ``building`` adds the building rules (the base stays on the ground, the height is
    kept first, at least a quadrilateral prism remains); ``protect`` names morph
    targets (glob patterns, ``mouth*``) whose vertices weigh ``protect_weight`` times
    as much; ``attribute_weight`` weighs the change of morph offsets (E_scalar).
    """

    solid: bool = False
    building: bool = False
    crease_deg: float = 30.0
    protect: tuple[str, ...] = ()
    protect_weight: float = 100.0
    attribute_weight: float = 1.0


@dataclass
class Reduced:
    """A node's welded mesh, its progressive record and each collapse's energy (in
    collapse order: the last split's first)."""

    welded: Welded
    record: ProgressiveMesh
    energy: np.ndarray

    def primitives(self, splits: int) -> list[Primitive]:
        """The node's primitives after ``splits`` splits (all of them: the input mesh)."""
        positions, faces, face_index = self.record.level(splits)
        welded_positions = np.empty((len(self.welded.positions), 3))
        welded_positions[self.record.vertex_order[:len(positions)]] = positions
        faces = self.record.vertex_order[faces]
        return primitives(self.welded, welded_positions, faces, self.record.face_order[face_index])


def vertex_classes(welded: Welded, options: KindOptions) -> tuple[list[int], list[int], list[bool]]:
    """Each vertex's class and each class's least count, and which vertices are at full
    height: for buildings, base (0) and above it (1), each keeping
    :data:`~.kernel.MIN_CORNERS`; otherwise one class keeping a tetrahedron's 4."""
    n = len(welded.positions)
    if not options.building or not n:
        return [0] * n, [4], [False] * n
    z = welded.positions[:, 2]
    base = z <= z.min() + kernel.BASE_TOL_M
    top = z >= z.max() - kernel.BASE_TOL_M
    vclass = np.where(base, 0, 1)
    counts = np.bincount(vclass, minlength=2)
    floors = [min(kernel.MIN_CORNERS, int(c)) for c in counts]
    return vclass.tolist(), floors, top.tolist()


def reduce_node(node: Node, options: KindOptions) -> Reduced:
    """Weld ``node`` and collapse it to its coarsest valid form, recording every split."""
    welded = weld(node, options.solid)
    vclass, floors, top = vertex_classes(welded, options)
    weight = np.ones(len(welded.positions))
    weight[protected(welded, list(options.protect))] = options.protect_weight
    attrs = morph_attributes(welded)
    energy = Energy(crease_cos=float(np.cos(np.radians(options.crease_deg))),
                    attribute_weight=options.attribute_weight, keep_height=options.building,
                    keep_volume=options.solid)
    seq = simplify(welded.positions.reshape(-1).tolist(), welded.faces.reshape(-1).tolist(), welded.key.tolist(),
                   vclass, floors, top, weight.tolist(), attrs.reshape(-1).tolist(), attrs.shape[1], energy)
    record = ProgressiveMesh.from_sequence(welded.positions, welded.faces, welded.material, seq,
                                           uv_maps=welded.uv_maps)
    return Reduced(welded, record, np.asarray(seq.energy, dtype=np.float64))
