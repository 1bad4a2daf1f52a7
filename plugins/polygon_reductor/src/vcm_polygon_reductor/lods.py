"""The recipe step ``polygon_reductor.lods``: levels of detail for every node, or one target.

Each node is collapsed as far as it validly goes once (:mod:`.reduce`), which gives
its whole progressive record; the levels are then cuts through the records. The nodes
of one kind share the budget: the collapses of all of them are taken cheapest first
(each node's energies made non-decreasing along its own sequence), so a city at 50%
has simplified its plain boxes more and its detailed landmarks less, and every level
meets its face count to within the two faces a collapse removes, wherever the
buildings can go that low at all.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from vcm_core.components import Reducer
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import Node, Primitive, Scene
from vcm_polygon_reductor.reduce import KindOptions, Reduced, reduce_node

#: The node attachment (and GLB extras key) holding each node's record.
RECORD_KEY = "vcm_progressive_mesh"

KIND = Schema(
    solid=Param("bool", None, "weld the node into a closed solid and rebuild flat shading per level "
                "(default: true for buildings)"),
    crease_deg=Param("float", 30.0, "edges whose faces turn by more than this are creases, kept like "
                     "material boundaries", unit="deg", min=0, max=180),
    protect=Param("list", [], "morph targets (glob patterns such as mouth*) whose vertices weigh "
                  "protect_weight times as much", item=Param("str")),
    protect_weight=Param("float", 100.0, "how much more protected vertices weigh", min=1, max=1e9),
    attribute_weight=Param("float", 1.0, "weight of the change of morph-target offsets (E_scalar), "
                           "per square metre", min=0, max=1e9),
)

TARGET = Schema(
    faces=Param("int", None, "the face count to reach, for the nodes of each kind together", min=0),
    vertices=Param("int", None, "the count of distinct corners to reach (welded vertices, not the flat-shaded "
                   "copies a GLB stores)", min=0),
    percent=Param("float", None, "the share of the faces to keep", unit="%", min=0, max=100),
)

#: Below this many nodes a pool is collapsed in this process: starting workers costs more.
PARALLEL_FROM = 200

#: Heads keep their mouths and eyes unless told otherwise.
DEFAULT_KINDS: dict[str, dict[str, Any]] = {
    "head": {"protect": ["jaw*", "mouth*", "eye*", "viseme_*"]},
}


@dataclass(frozen=True)
class Cut:
    """How far each node of a pool is refined: its split count."""

    splits: list[int]
    faces: int
    vertices: int
    unreached: str = ""  # why the target was not met, when it was not


class Lods(Reducer):
    """Progressive, reversible levels of detail by edge collapse that keep buildings buildings.

    Every node (or those of the kinds named in ``only``) gets a progressive record:
    its coarsest form and the vertex splits back to its full mesh, kept with the node
    (in the GLB as a bufferView its extras name, and in a ``vpm`` output). With
    ``levels: N`` the node keeps its mesh and gains N-1 coarser ones as ``MSFT_lod``
    levels, at 100, 75, 50 and 25% of the faces for N = 4; with ``target`` its mesh
    is replaced by the one level that meets it. Buildings stay closed solids on
    their footprints and keep their height first; heads keep their mouths and eyes.
    """

    name = "polygon_reductor.lods"
    params: ClassVar[Schema] = Schema(
        levels=Param("int", 4, "levels of detail, the node's own mesh first, each with 1/N fewer of the "
                     "faces (4: 100, 75, 50 and 25%)", min=1, max=16),
        target=Param("mapping", None, "one level instead of levels: {faces: N}, {vertices: N} or "
                     "{percent: P}", fields=TARGET),
        only=Param("list", None, "the node kinds to reduce (null: every kind)", item=Param("str")),
        kinds=Param("mapping", {}, "options per node kind: {head: {protect: [mouth*]}}",
                    item=Param("mapping", fields=KIND)),
        workers=Param("int", 0, "processes that collapse nodes side by side (0: one per core; 1: none); the "
                      "result is the same", min=0, max=256),
        pixel_error=Param("float", 1.0, "the screen-space error, in pixels of a 1080-pixel-high view, "
                          "at which a level's MSFT_lod screen coverage is set", unit="px", min=0.01, max=100),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list[Issue]:
        target = options.get("target")
        if target is None:
            return []
        given = [k for k in ("faces", "vertices", "percent") if target.get(k) is not None]
        if len(given) != 1:
            return [Issue(("target",), "give exactly one of faces, vertices or percent"
                          + (f" (it has {', '.join(given)})" if given else ""))]
        return []

    def kind_options(self, kind: str) -> KindOptions:
        given = {**DEFAULT_KINDS.get(kind, {}), **(self.options["kinds"].get(kind) or {})}
        checked, _ = KIND.validate(given)
        solid = checked["solid"] if checked["solid"] is not None else kind == "building"
        return KindOptions(solid=solid, building=kind == "building" and solid, crease_deg=checked["crease_deg"],
                           protect=tuple(checked["protect"]), protect_weight=checked["protect_weight"],
                           attribute_weight=checked["attribute_weight"])

    def reduce(self, scene: Scene, ctx: StepContext) -> None:
        only = self.options["only"]
        pools: dict[str, list[Node]] = {}
        for node in scene.nodes:
            # Instanced nodes (billboard trees) are a few planes drawn many times: nothing to reduce.
            if node.primitives and node.instances is None and (only is None or node.kind in only):
                pools.setdefault(node.kind, []).append(node)
        if not pools:
            ctx.warn(f"{self.name}: no node to reduce" + (f" of the kinds {only}" if only else ""))
            return
        progress = ctx.progress(sum(len(nodes) for nodes in pools.values()), f"{ctx.label}: collapsing")
        for kind, nodes in sorted(pools.items()):
            reduced = []
            for red in self._collapse(nodes, self.kind_options(kind)):
                reduced.append(red)
                progress.advance()
            self._apply(kind, nodes, reduced, ctx)
        progress.close()

    def _collapse(self, nodes: list[Node], options: KindOptions) -> Iterator[Reduced]:
        """Each node's reduction, in order: in worker processes for large pools (each node
        is reduced on its own, so the result does not depend on how they are shared out)."""
        workers = self.options["workers"] or os.cpu_count() or 1
        if workers == 1 or len(nodes) < PARALLEL_FROM:
            for node in nodes:
                yield reduce_node(node, options)
            return
        methods = multiprocessing.get_all_start_methods()
        context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
        jobs = [Node(n.name, n.primitives, kind=n.kind) for n in nodes]  # only what the collapse reads
        with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
            yield from pool.map(reduce_node, jobs, [options] * len(jobs), chunksize=max(1, len(jobs) // (8 * workers)))

    def _apply(self, kind: str, nodes: list[Node], reduced: list[Reduced], ctx: StepContext) -> None:
        for node, red in zip(nodes, reduced):
            node.attachments[RECORD_KEY] = red.record.to_bytes()
            ctx.count(f"{kind}.splits", red.record.splits)
            ctx.count(f"{kind}.faces_without_area_dropped", red.welded.dropped)
        total = sum(r.record.face_ends[-1] for r in reduced)
        floor = sum(r.record.base_faces for r in reduced)
        ctx.count(f"{kind}.faces", int(total))
        ctx.count(f"{kind}.coarsest_faces", int(floor))
        target = self.options["target"]
        if target is not None:
            cut = cut_pool(reduced, **_target_faces(target, reduced))
            self._report(kind, "target", cut, ctx)
            for node, red, splits in zip(nodes, reduced, cut.splits):
                node.primitives = red.primitives(splits)
            return
        levels = self.options["levels"]
        for level in range(1, levels):
            cut = cut_pool(reduced, faces=int(round(total * (levels - level) / levels)))
            self._report(kind, f"level{level}", cut, ctx)
            for node, red, splits in zip(nodes, reduced, cut.splits):
                coverage = screen_coverage(node, red.record.error_m[splits], self.options["pixel_error"])
                node.lods.append((coverage, red.primitives(splits)))
        for node in nodes:  # MSFT_lod wants coarser levels at smaller coverage
            for i in range(1, len(node.lods)):
                if node.lods[i][0] > node.lods[i - 1][0]:
                    node.lods[i] = (node.lods[i - 1][0], node.lods[i][1])

    def _report(self, kind: str, label: str, cut: Cut, ctx: StepContext) -> None:
        ctx.count(f"{kind}.{label}.faces", cut.faces)
        if cut.unreached:
            ctx.warn(f"{self.name}: {kind} {label}: {cut.unreached}")
        ctx.facts.setdefault("levels", {}).setdefault(kind, {})[label] = {"faces": cut.faces,
                                                                           "vertices": cut.vertices}

    def reduce_primitive(self, primitive: Primitive, target_faces: int) -> Primitive:
        """One primitive, as a solid when it is closed (else as a surface), to ``target_faces``."""
        from vcm_core.testing.meshes import is_closed

        node = Node("primitive", [primitive])
        red = reduce_node(node, KindOptions(solid=is_closed([primitive], float32=False)))
        cut = cut_pool([red], faces=target_faces)
        prims = red.primitives(cut.splits[0])
        return prims[0] if len(prims) == 1 else Primitive(primitive.vertices[:0], primitive.faces[:0],
                                                          primitive.material)


def _target_faces(target: dict[str, Any], reduced: list[Reduced]) -> dict[str, int]:
    total = sum(int(r.record.face_ends[-1]) for r in reduced)
    if target.get("faces") is not None:
        return {"faces": int(target["faces"])}
    if target.get("vertices") is not None:
        return {"vertices": int(target["vertices"])}
    if target.get("percent") is not None:
        return {"faces": int(round(total * float(target["percent"]) / 100.0))}
    raise InputError("polygon_reductor.lods: target needs one of faces, vertices or percent")


def cut_pool(reduced: list[Reduced], faces: int | None = None, vertices: int | None = None) -> Cut:
    """Each node's split count for the pool to have ``faces`` (or ``vertices``) in all.

    The collapses of every node are taken cheapest first, each node's energies made
    non-decreasing along its sequence so that a node's collapses stay in their order;
    the cut stops at the first count at or below the target (or at the coarsest
    forms, where the target is below them).
    """
    if (faces is None) == (vertices is None):
        raise ValueError("give faces or vertices")
    energies, owners, steps, removed = [], [], [], []
    for i, red in enumerate(reduced):
        rec = red.record
        k = rec.splits
        if not k:
            continue
        # Collapse j (in collapse order) undoes split k-1-j.
        energy = np.maximum.accumulate(red.energy)
        energies.append(energy)
        owners.append(np.full(k, i))
        steps.append(np.arange(k))
        removed.append(rec.revealed[::-1].astype(np.int64) if faces is not None else np.ones(k, np.int64))
    full_faces = [int(r.record.face_ends[-1]) for r in reduced]
    full_vertices = [len(r.record.positions) for r in reduced]
    have = sum(full_faces) if faces is not None else sum(full_vertices)
    want = faces if faces is not None else vertices
    assert want is not None
    applied = np.zeros(len(reduced), np.int64)
    if energies and have > want:
        energy, owner, step = np.concatenate(energies), np.concatenate(owners), np.concatenate(steps)
        order = np.lexsort((step, owner, energy))
        gone = np.cumsum(np.concatenate(removed)[order])
        take = min(int(np.searchsorted(gone, have - want)) + 1, len(order))
        applied = np.bincount(owner[order[:take]], minlength=len(reduced))
    splits = [int(r.record.splits - a) for r, a in zip(reduced, applied)]
    cut = Cut(splits, sum(int(r.record.face_ends[s]) for r, s in zip(reduced, splits)),
              sum(r.record.base_vertices + s for r, s in zip(reduced, splits)))
    reached = cut.faces if faces is not None else cut.vertices
    if reached > want:
        return Cut(cut.splits, cut.faces, cut.vertices, unreached=_why_not(reduced, want, reached))
    return cut


def _why_not(reduced: list[Reduced], want: int, reached: int) -> str:
    """Why a pool stays above its target: every node is at its coarsest form."""
    boxes = sum(1 for r in reduced if r.record.base_faces <= 12)
    return (f"the target of {want} is out of reach: {len(reduced)} node(s) cannot go lower than {reached} in all. "
            f"Each is at its coarsest valid form: {boxes} at a box's 12 triangles or fewer (buildings keep a "
            f"quadrilateral prism), the others where every further collapse would fold a face over, break the "
            f"closed surface, take a building off its footprint or lose half its volume")


def screen_coverage(node: Node, error_m: float, pixel_error: float, view_px: float = 1080.0) -> float:
    """The share of the view's height below which a level deviating by ``error_m`` shows
    less than ``pixel_error`` pixels of error: the node's size over the error, scaled."""
    lo = np.min([p.vertices.min(axis=0) for p in node.primitives], axis=0)
    hi = np.max([p.vertices.max(axis=0) for p in node.primitives], axis=0)
    size = float(np.linalg.norm(hi - lo))
    if error_m <= 0 or size <= 0:
        return 1.0
    return float(min(1.0, pixel_error * size / (float(error_m) * view_px)))
