"""The Polygon Reductor: closed solids at every level, exact records, level counts,
material boundaries, the step's outputs, selective refinement and heads."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from vcm_core.recipe.load import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.scene import ROOF_MATERIAL, Node, Primitive
from vcm_core.testing import ReducerContract, recipe_error
from vcm_core.testing.gltf import assert_valid_gltf, read_glb
from vcm_core.testing.meshes import is_closed, signed_volume
from vcm_polygon_reductor.lods import RECORD_KEY, cut_pool
from vcm_polygon_reductor.record import ProgressiveMesh, RecordError
from vcm_polygon_reductor.reduce import KindOptions, reduce_node
from vcm_polygon_reductor.refine import View, choose_levels, refine

ROOT = Path(__file__).resolve().parents[3]
BUILDING = KindOptions(solid=True, building=True)
EIGHT = ("flat", "gabled", "cross_gabled", "hipped", "cross_hipped", "pyramidal", "mansard", "shed")


def run(recipe: Path, tmp_path: Path, overrides: list[str] | None = None):
    registry = Registry()
    loaded = load_recipe(recipe, registry, overrides or [], out_dir=tmp_path)
    return run_recipe(loaded, registry, stream=io.StringIO(), tty=False)


@pytest.fixture(scope="module")
def gallery(tmp_path_factory):
    """The paper's eight roof shapes on a rectangle and an L, with storeys, cornices and a plinth."""
    scene, _ = run(ROOT / "recipes" / "roof_gallery.yaml", tmp_path_factory.mktemp("gallery"))
    return scene


@pytest.fixture(scope="module")
def gallery_reduced(gallery):
    return [reduce_node(node, BUILDING) for node in gallery.nodes]


def fractions(record: ProgressiveMesh) -> list[int]:
    k = record.splits
    return sorted({0, k // 4, k // 2, (3 * k) // 4, k})


def test_every_roof_shape_stays_a_closed_solid_at_every_split_count(gallery, gallery_reduced):
    assert {n.metadata.get("roof_shape", n.name.rsplit("_", 1)[0]) for n in gallery.nodes} >= set(EIGHT)
    for node, red in zip(gallery.nodes, gallery_reduced):
        assert red.record.splits > 0, node.name
        for splits in range(red.record.splits + 1):
            prims = red.primitives(splits)
            assert is_closed(prims), (node.name, splits)
            assert sum(p.triangle_count for p in prims) == red.record.face_ends[splits]
            assert signed_volume(prims) > 0, (node.name, splits)


def test_the_footprint_stays_on_the_ground_and_the_height_is_kept_first(gallery, gallery_reduced):
    for node, red in zip(gallery.nodes, gallery_reduced):
        z = np.concatenate([p.vertices[:, 2] for p in node.primitives])
        half = cut_pool([red], faces=int(red.record.face_ends[-1]) // 2)
        for splits in (0, half.splits[0]):
            zs = np.concatenate([p.vertices[:, 2] for p in red.primitives(splits)])
            assert zs.min() == z.min(), node.name
            if splits:
                assert zs.max() == z.max(), node.name  # the height goes last
        coarsest = red.primitives(0)
        base = np.concatenate([p.vertices for p in coarsest])
        assert (np.abs(base[:, 2] - z.min()) < 1e-3).sum() >= 4  # at least a quadrilateral on the ground


def test_material_boundaries_survive_the_first_level(gallery, gallery_reduced):
    """At 75% of its faces every building still has its roof and its storeys' materials,
    and no roof face comes below the eaves it had."""
    for node, red in zip(gallery.nodes, gallery_reduced):
        cut = cut_pool([red], faces=int(round(red.record.face_ends[-1] * 0.75)))
        prims = red.primitives(cut.splits[0])
        before = {p.material for p in node.primitives}
        assert {p.material for p in prims} == before, node.name
        roof_low = min(p.vertices[:, 2].min() for p in node.primitives if p.material == ROOF_MATERIAL)
        now_low = min(p.vertices[:, 2].min() for p in prims if p.material == ROOF_MATERIAL)
        assert now_low >= roof_low - 1e-6, node.name


def test_the_full_record_gives_back_the_input_bit_for_bit(gallery_reduced):
    for red in gallery_reduced:
        positions, faces = red.record.original()
        assert positions.tobytes() == red.welded.positions.tobytes()
        assert np.array_equal(faces, red.welded.faces)


def test_the_binary_record_reads_back_the_same(gallery_reduced):
    for red in gallery_reduced:
        data = red.record.to_bytes()
        back = ProgressiveMesh.from_bytes(data)
        assert back.to_bytes() == data
        for splits in fractions(red.record):
            for a, b in zip(back.level(splits), red.record.level(splits)):
                assert np.array_equal(a, b)


def test_cut_or_foreign_records_are_refused():
    with pytest.raises(RecordError, match="at least"):
        ProgressiveMesh.from_bytes(b"VCMPM")
    with pytest.raises(RecordError, match="not a vcm progressive mesh"):
        ProgressiveMesh.from_bytes(b"x" * 64)


def naive_level(record: ProgressiveMesh, splits: int) -> list[tuple[int, ...]]:
    """The mesh after ``splits`` splits, made the slow way: from the full mesh, collapse
    the vertices one by one (last split first), dropping the faces that close up."""
    faces = [tuple(int(v) for v in f) for f in record.faces]
    for i in range(record.splits - 1, splits - 1, -1):
        moved, onto = record.base_vertices + i, int(record.parent[i])
        faces = [tuple(onto if v == moved else v for v in f) for f in faces]
        faces = [f for f in faces if len(set(f)) == 3]
    return faces


def test_applying_the_first_splits_is_collapsing_the_rest(gallery_reduced):
    for red in gallery_reduced[:6]:
        for splits in fractions(red.record):
            _, faces, _ = red.record.level(splits)
            assert [tuple(int(v) for v in f) for f in faces] == naive_level(red.record, splits)


def test_coplanar_faces_of_one_material_merge_before_anything_lossy():
    """A box whose sides are each split into a grid: the first collapses lose nothing,
    and the box's 12 triangles are what remains of the lossless ones."""
    import trimesh

    box = trimesh.creation.box(extents=(10.0, 6.0, 8.0)).subdivide().subdivide()
    box.apply_translation((0, 0, 4.0))
    node = Node("box", [Primitive(box.vertices, box.faces, 1)], kind="building")
    red = reduce_node(node, BUILDING)
    splits = red.record.splits_for(0.0)  # the coarsest mesh that deviates by nothing
    assert red.record.base_vertices + splits == 8  # only the corners are left
    assert red.record.face_ends[splits] == 12
    assert (red.record.error_m[:splits] > 0).all()
    prims = red.primitives(splits)
    assert abs(signed_volume(prims) - 480.0) < 1e-6
    assert is_closed(prims)


def test_neighbouring_buildings_never_fuse(gallery):
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_polygon_reductor.lods import Lods

    step = Lods(levels=4)
    run_step(step, gallery, StepContext(label="t", base_dir=Path("."), tty=False))
    for node in gallery.nodes:
        lo = np.min([p.vertices.min(axis=0) for p in node.primitives], axis=0)
        hi = np.max([p.vertices.max(axis=0) for p in node.primitives], axis=0)
        for _, prims in node.lods:
            v = np.concatenate([p.vertices for p in prims])
            assert (v >= lo - 1e-9).all() and (v <= hi + 1e-9).all(), node.name
    gallery.nodes[:] = [Node(n.name, n.primitives, n.metadata, n.kind) for n in gallery.nodes]  # undo for others


def test_pooled_levels_meet_their_face_counts(gallery_reduced):
    total = sum(int(r.record.face_ends[-1]) for r in gallery_reduced)
    floor = sum(r.record.base_faces for r in gallery_reduced)
    for share in (0.75, 0.5, 0.25):
        want = int(round(total * share))
        cut = cut_pool(gallery_reduced, faces=want)
        if want >= floor:
            assert want - 2 <= cut.faces <= want, share
        else:
            assert cut.faces == floor
    vertices = sum(len(r.record.positions) for r in gallery_reduced)
    cut = cut_pool(gallery_reduced, vertices=vertices // 2)
    assert cut.vertices == vertices // 2


def test_the_lods_recipe_writes_four_levels_a_valid_glb_and_the_records(tmp_path):
    if not (ROOT / "recipes" / "data" / "helsinki.osm.pbf").exists():
        pytest.skip("the Helsinki sample is fetched by scripts/setup.sh (vcm gis fetch-sample)")
    scene, report = run(ROOT / "recipes" / "lods.yaml", tmp_path)
    glb = tmp_path / "out" / "helsinki_lods.glb"
    assert_valid_gltf(glb)
    doc, binary = read_glb(glb.read_bytes())
    assert "MSFT_lod" in doc["extensionsUsed"]
    buildings = [n for n in doc["nodes"] if "MSFT_lod" in n.get("extensions", {})]
    assert len(buildings) == len(scene.nodes) == 410
    from vcm_polygon_reductor.sidecar import read

    sidecar = read(tmp_path / "out" / "helsinki_lods.vpm")
    for entry in buildings[:50]:
        assert len(entry["extensions"]["MSFT_lod"]["ids"]) == 3
        coverage = entry["extras"]["MSFT_screencoverage"]
        assert coverage == sorted(coverage, reverse=True)
        ref = entry["extras"][RECORD_KEY]
        view = doc["bufferViews"][ref["bufferView"]]
        assert view["name"] == f"{entry['name']}:{RECORD_KEY}"
        data = binary[view.get("byteOffset", 0):view.get("byteOffset", 0) + view["byteLength"]]
        assert data == sidecar[entry["name"]].to_bytes()
    for node in scene.nodes:  # every level of every OSM building is a closed solid
        for _, prims in node.lods:
            assert is_closed(prims), node.name
    # Material boundaries at 75%: every roof stays, and nearly every storey (the pooled
    # budget takes the storeys of a few buildings whose other collapses cost more).
    materials = [({p.material for p in n.primitives}, {p.material for p in n.lods[0][1]}) for n in scene.nodes]
    assert all(ROOF_MATERIAL in after for before, after in materials if ROOF_MATERIAL in before)
    assert sum(before == after for before, after in materials) >= 0.95 * len(materials)
    levels = report.entries[2][2]
    total = levels["building.faces"]
    for i, share in ((1, 0.75), (2, 0.5), (3, 0.25)):
        assert abs(levels[f"building.level{i}.faces"] - total * share) <= 2


def test_the_same_recipe_gives_the_same_bytes(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    recipe = tmp_path / "r.yaml"
    recipe.write_text((ROOT / "recipes" / "roof_gallery.yaml").read_text().replace(
        "outputs:", "  - use: polygon_reductor.lods\n    with: {levels: 3}\noutputs:").replace(
        "{format: png, path: out/roof_gallery.png, with: {width: 1800, height: 800, azimuth_deg: 150, "
        "elevation_deg: 26, fov_deg: 18}}", "{format: vpm, path: out/roof_gallery.vpm}"))
    digests = []
    for out in (a, b):
        run(recipe, out)
        digests.append(((out / "out" / "roof_gallery.glb").read_bytes(),
                        (out / "out" / "roof_gallery.vpm").read_bytes()))
    assert digests[0] == digests[1]
    assert_valid_gltf(a / "out" / "roof_gallery.glb")


def test_a_target_replaces_the_mesh_with_one_level(gallery):
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_polygon_reductor.lods import Lods

    floor = sum(r.record.base_faces for r in [reduce_node(n, BUILDING) for n in gallery.nodes])
    for target, measure in (({"percent": 60.0}, "faces"), ({"faces": 1500}, "faces"), ({"vertices": 800}, "vertices"),
                            ({"percent": 10.0}, "faces")):
        scene = type(gallery)(nodes=[Node(n.name, list(n.primitives), dict(n.metadata), n.kind)
                                     for n in gallery.nodes])
        before = scene.stats()["triangles"]
        ctx = StepContext(label="t", base_dir=Path("."), tty=False)
        run_step(Lods(target=target), scene, ctx)
        assert not any(n.lods for n in scene.nodes)
        got = ctx.facts["levels"]["building"]["target"][measure]
        want = before * target["percent"] / 100 if "percent" in target else target[measure]
        if measure == "faces" and want < floor:  # out of reach: every building at its coarsest, and said so
            assert got == floor
            assert any("cannot go lower" in w for w in ctx.warnings)
            continue
        assert want - 2 <= got <= want, target
        if measure == "faces":
            assert scene.stats()["triangles"] == got


def test_a_target_with_two_measures_is_refused_before_the_run(tmp_path):
    message = recipe_error(tmp_path, "- use: polygon_reductor.lods\n  with: {target: {faces: 10, percent: 50}}")
    assert "give exactly one of faces, vertices or percent (it has faces, percent)" in message
    assert "r.yaml:5" in message and "==> At key: steps[0].with.target" in message


def test_selective_refinement_refines_what_is_near(gallery):
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_polygon_reductor.lods import Lods

    scene = type(gallery)(nodes=[Node(n.name, list(n.primitives), dict(n.metadata), n.kind) for n in gallery.nodes])
    run_step(Lods(levels=4), scene, StepContext(label="t", base_dir=Path("."), tty=False))
    near = View(position=(5.0, -30.0, 10.0))
    far = View(position=(5.0, -100_000.0, 10.0))
    at_near, at_far = refine(scene.nodes, near), refine(scene.nodes, far)
    assert all(at_far[n] <= at_near[n] for n in at_near)
    assert sum(at_far.values()) < sum(at_near.values())
    first = scene.nodes[0].name  # flat_rect, at the origin, nearest the near camera
    record = ProgressiveMesh.from_bytes(scene.nodes[0].attachments[RECORD_KEY])
    assert at_near[first] > record.splits // 2
    levels_near, levels_far = choose_levels(scene.nodes, near), choose_levels(scene.nodes, far)
    assert levels_near[first] == 0 and levels_far[first] == 3


@pytest.fixture(scope="module")
def head(tmp_path_factory):
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_core.scene import Scene
    from vcm_face.component import Heads

    scene = Scene()
    run_step(Heads(origin=[60.17, 24.94], heads=[{"name": "a"}]), scene,
             StepContext(label="t", base_dir=Path("."), tty=False))
    return scene.nodes[0]


def test_a_head_keeps_its_attributes_and_its_protected_mouth(head):
    plain = reduce_node(head, KindOptions(attribute_weight=0.0))
    kept = reduce_node(head, KindOptions(protect=("mouth*", "jaw*"), protect_weight=1000.0, attribute_weight=0.0))
    total = int(plain.record.face_ends[-1])
    mouth = kept.welded
    from vcm_polygon_reductor.mesh import protected

    region = protected(mouth, ["mouth*", "jaw*"])
    assert region.sum() > 100

    def left_in_mouth(red) -> int:
        splits = cut_pool([red], faces=total // 4).splits[0]
        present = red.record.vertex_order[:red.record.base_vertices + splits]
        return int(region[present].sum())

    assert left_in_mouth(kept) > 1.5 * left_in_mouth(plain)
    prims = kept.primitives(cut_pool([kept], faces=total // 2).splits[0])
    skin = next(p for p in head.primitives if p.material == 1000)
    small = next(p for p in prims if p.material == 1000)
    assert small.joints is not None and small.weights is not None and small.morph_targets
    index = {tuple(v): i for i, v in enumerate(skin.vertices.tolist())}
    rows = np.array([index[tuple(v)] for v in small.vertices.tolist()])
    for name, offsets in small.morph_targets.items():
        assert np.array_equal(offsets, skin.morph_targets[name][rows])
    assert np.array_equal(small.weights, skin.weights[rows])


class TestLodsContract(ReducerContract):
    component = "polygon_reductor.lods"

    def valid_params(self, tmp_path):
        return {"target": {"percent": 50.0}}


def test_the_loop_keeps_its_sharp_edge_counts_as_a_recount_finds_them(gallery):
    from vcm_polygon_reductor.collapse import Energy, _Loop
    from vcm_polygon_reductor.mesh import weld
    from vcm_polygon_reductor.reduce import vertex_classes

    for node in gallery.nodes[:4]:
        welded = weld(node, True)
        vclass, floors, top = vertex_classes(welded, BUILDING)
        loop = _Loop(welded.positions.reshape(-1).tolist(), welded.faces.reshape(-1).tolist(), welded.key.tolist(),
                     vclass, floors, top, [1.0] * len(vclass), [], 0, Energy(keep_height=True, keep_volume=True))
        loop.run()
        alive = [v for v in range(loop.mesh.n) if loop.alive[v]]
        kept = [loop.mesh.sharp[v] for v in alive]
        loop.mesh.count_sharp()
        assert kept == [loop.mesh.sharp[v] for v in alive], node.name
        assert sum(kept) > 0


def test_a_whole_city_replays_in_one_pass_as_each_record_does(gallery_reduced):
    from vcm_polygon_reductor.record import replay

    records = [r.record for r in gallery_reduced]
    for pick in (lambda r: 0, lambda r: r.splits // 3, lambda r: r.splits):
        splits = [pick(r) for r in records]
        for r, s, faces in zip(records, splits, replay(records, splits)):
            assert np.array_equal(faces, r.level(s)[1])


def test_worker_processes_give_the_same_records_as_one(gallery, monkeypatch):
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_polygon_reductor import lods

    monkeypatch.setattr(lods, "PARALLEL_FROM", 2)
    records = []
    for workers in (1, 2):
        scene = type(gallery)(nodes=[Node(n.name, list(n.primitives), dict(n.metadata), n.kind) for n in gallery.nodes])
        run_step(lods.Lods(levels=3, workers=workers), scene, StepContext(label="t", base_dir=Path("."), tty=False))
        records.append([(n.attachments[RECORD_KEY], [lod[0] for lod in n.lods]) for n in scene.nodes])
    assert records[0] == records[1]


def test_heads_with_levels_write_a_valid_glb_that_three_loads(tmp_path):
    from vcm_core.testing.gltf import load_in_three

    recipe = tmp_path / "heads.yaml"
    text = (ROOT / "recipes" / "heads.yaml").read_text()
    recipe.write_text(text.split("outputs:")[0] + "  - use: polygon_reductor.lods\n    with: {levels: 3}\n"
                      "outputs:\n  - {format: glb, path: heads.glb}\n")
    scene, _ = run(recipe, tmp_path)
    heads = [n for n in scene.nodes if n.kind == "head"]
    assert heads and all(len(n.lods) == 2 for n in heads)
    assert_valid_gltf(tmp_path / "heads.glb")
    (loaded,) = load_in_three(tmp_path / "heads.glb")
    assert loaded["ok"]
    skinned = [m for m in loaded["meshes"] if m["skinned"]]
    assert len(skinned) >= 3 * len(heads)  # each head's own mesh and its two levels, bound to its joints
