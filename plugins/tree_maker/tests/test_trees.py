"""tree_maker.trees: billboards, the species library, placement rules and instanced output."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from vcm_core.components import run_step
from vcm_core.context import StepContext
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.recipe.load import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.scene import Node, Primitive, Scene
from vcm_core.testing import GeneratorContract, recipe_error
from vcm_core.testing.gltf import assert_valid_gltf, load_in_three, read_glb
from vcm_tree_maker.species import SPECIES, for_genus, render, texture_png
from vcm_tree_maker.trees import Trees, billboard

ROOT = Path(__file__).resolve().parents[3]


def ctx() -> StepContext:
    return StepContext(label="t", base_dir=Path("."), tty=False)


@pytest.mark.parametrize("planes", [2, 4, 6, 8])
def test_a_billboard_is_its_planes_crossed_at_the_trunk(planes):
    prim = billboard(planes, 70)
    assert len(prim.vertices) == 4 * planes and prim.triangle_count == 2 * planes
    assert prim.vertices[:, 2].min() == 0 and prim.vertices[:, 2].max() == 1
    quads = prim.vertices.reshape(planes, 4, 3)
    assert np.allclose(quads[:, :, :2].mean(axis=1), 0, atol=1e-6)  # every plane crosses the axis
    directions = quads[:, 1, :2] - quads[:, 0, :2]
    angles = np.degrees(np.arctan2(directions[:, 1], directions[:, 0])) % 180
    assert np.allclose(np.diff(angles), 180 / planes, atol=1e-4)  # evenly turned
    assert np.allclose(np.linalg.norm(directions, axis=1), 1.0, atol=1e-6)


def test_the_library_has_eight_species_each_drawn_the_same_every_time():
    assert len(SPECIES) >= 8
    images = {name: render(s) for name, s in SPECIES.items()}
    for name, image in images.items():
        assert image.shape == (512, 256, 4)
        assert set(np.unique(image[..., 3])) <= {0, 255}  # a mask: cut, not blended
        cover = (image[..., 3] == 255).mean()
        assert 0.05 < cover < 0.8, name
        assert texture_png(name) == texture_png.__wrapped__(name)
    digests = {image.tobytes() for image in images.values()}
    assert len(digests) == len(images)


def test_osm_tags_pick_species():
    assert for_genus("Tilia", None, 1) == "linden"
    assert for_genus("betula pendula", None, 1) == "birch"
    assert SPECIES[for_genus(None, "needleleaved", 7)].needles
    assert not SPECIES[for_genus(None, None, 7)].needles
    assert for_genus(None, None, 7) == for_genus(None, None, 7)


def grid_scene(**options) -> Scene:
    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    run_step(Trees(**options), scene, ctx())
    return scene


def placed(scene: Scene) -> np.ndarray:
    return np.concatenate([n.instances.translations for n in scene.nodes if n.kind == "trees"])


def test_rows_and_columns_at_their_spacing_from_the_origin():
    scene = grid_scene(rows=3, columns=5, spacing_m=8.0, row_spacing_m=6.0, origin=[10.0, -4.0], planes=6)
    where = placed(scene)
    assert len(where) == 15
    assert sorted(set(np.round(where[:, 0], 6))) == [10.0, 18.0, 26.0, 34.0, 42.0]
    assert sorted(set(np.round(where[:, 1], 6))) == [-4.0, 2.0, 8.0]
    assert (where[:, 2] == 0).all()  # no terrain: the plane at height 0
    assert all(n.primitives[0].triangle_count == 12 for n in scene.nodes)  # six planes


def test_jitter_is_seeded():
    a = grid_scene(rows=4, columns=4, jitter={"size": 0.3, "position_m": 2.0}, seed=5)
    b = grid_scene(rows=4, columns=4, jitter={"size": 0.3, "position_m": 2.0}, seed=5)
    c = grid_scene(rows=4, columns=4, jitter={"size": 0.3, "position_m": 2.0}, seed=6)
    assert np.array_equal(placed(a), placed(b))
    assert not np.array_equal(placed(a), placed(c))
    sizes = np.concatenate([n.instances.scales[:, 2] for n in a.nodes])
    assert 0.7 * 10 <= sizes.min() and sizes.max() <= 1.3 * 10 and sizes.std() > 0


def test_trees_stand_on_the_terrain_and_never_inside_a_building():
    from vcm_building_creator.component import Roofs
    from vcm_terrain.ground import Ground

    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    run_step(Ground(size_m=300.0, cell_m=2.0, max_error_m=0.2,
                    hills=[{"position": [0.0, 0.0], "radius_m": 120.0, "height_m": 25.0}]), scene, ctx())
    run_step(Roofs(footprints=[{"name": "house", "points": [[-20, -20], [10, -20], [10, 5], [-20, 5]],
                                "height_m": 9.0}]), scene, ctx())
    step_ctx = ctx()
    run_step(Trees(rows=10, columns=10, spacing_m=8.0, origin=[-40.0, -40.0]), scene, step_ctx)
    where = placed(scene)
    assert step_ctx.counts["trees.skipped.in_building"] == 4 * 3  # the grid points inside the house
    inside = (where[:, 0] > -20) & (where[:, 0] < 10) & (where[:, 1] > -20) & (where[:, 1] < 5)
    assert not inside.any()
    ground = scene.ground.heights(where[:, 0], where[:, 1])
    assert np.allclose(where[:, 2], ground, atol=1e-6)
    assert where[:, 2].max() > 10  # up the hill


def test_planes_other_than_2_4_6_or_8_are_refused_before_the_run(tmp_path):
    message = recipe_error(tmp_path, "- use: tree_maker.trees\n  with: {rows: 2, columns: 2, planes: 3}")
    assert "planes must be one of 2, 4, 6, 8" in message
    assert "r.yaml:5" in message and "==> At key: steps[0].with.planes" in message


def write_trees(tmp_path: Path, rows: int) -> Path:
    recipe = tmp_path / f"r{rows}.yaml"
    recipe.write_text("vcm: 1\nscene: {name: t, location: {lat: 60.17, lon: 24.94}}\nsteps:\n"
                      f"  - use: tree_maker.trees\n    with: {{rows: {rows}, columns: 100, spacing_m: 5, planes: 4}}\n"
                      f"outputs:\n  - {{format: glb, path: o{rows}.glb}}\n")
    registry = Registry()
    run_recipe(load_recipe(recipe, registry, []), registry, stream=io.StringIO(), tty=False)
    return tmp_path / f"o{rows}.glb"


def test_instanced_trees_write_a_valid_glb_that_three_loads(tmp_path):
    glb = write_trees(tmp_path, 100)
    assert_valid_gltf(glb)
    doc, _ = read_glb(glb.read_bytes())
    assert "EXT_mesh_gpu_instancing" in doc["extensionsUsed"]
    assert "EXT_mesh_gpu_instancing" not in doc.get("extensionsRequired", [])  # viewers without it draw one
    material = doc["materials"][0]
    assert material["alphaMode"] == "MASK" and material["doubleSided"]
    more = write_trees(tmp_path, 200)
    per_tree = (more.stat().st_size - glb.stat().st_size) / 10_000
    assert per_tree < 41  # its place (12 bytes), turn (16) and size (12): no geometry
    (loaded,) = load_in_three(glb)
    assert loaded["ok"]
    assert sum(m["instances"] for m in loaded["meshes"]) == 10_000


@pytest.mark.slow
def test_the_helsinki_extract_gives_its_osm_trees(tmp_path):
    source = ROOT / "recipes" / "data" / "helsinki.osm.pbf"
    if not source.exists():
        pytest.skip("the Helsinki sample is fetched by scripts/setup.sh (vcm gis fetch-sample)")
    scene = Scene(frame=GeoFrame(GeoPoint(60.1716, 24.9443)))
    step_ctx = ctx()
    run_step(Trees(source=source, avoid_buildings=False), scene, step_ctx)
    assert step_ctx.counts["trees.osm"] >= 649
    assert len({n.metadata["species"] for n in scene.nodes}) >= 4


class TestTreesContract(GeneratorContract):
    component = "tree_maker.trees"
    closed_solids = False  # billboards are open planes
    location = (60.17, 24.94)

    def valid_params(self, tmp_path):
        return {"rows": 3, "columns": 3}


def _landcover(name: str, cls: str, ring) -> Node:
    ring = np.asarray(ring, float)
    tri = np.column_stack([ring[[0, 1, 2, 0, 2, 3]], np.zeros(6)])
    return Node(name, [Primitive(tri, np.arange(6).reshape(-1, 3), 61)], kind="landcover",
                metadata={"class": cls}, footprint=[[ring]])


def test_woods_and_parks_are_filled_at_their_density_never_on_a_road():
    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    scene.add(_landcover("wood", "wood", [[0, 0], [100, 0], [100, 100], [0, 100]]))  # one hectare
    scene.add(_landcover("park", "park", [[200, 0], [300, 0], [300, 100], [200, 100]]))
    scene.add(_landcover("road", "road", [[0, 45], [100, 45], [100, 55], [0, 55]]))  # a tenth of the wood
    run_step(Trees(fill_per_ha={"wood": 300, "park": 40}, seed=2), scene, ctx())
    placed = [(n.metadata["species"], n.instances.translations) for n in scene.nodes if n.kind == "trees"]
    points = np.concatenate([t for _, t in placed])
    in_wood = (points[:, 0] < 150)
    assert abs(in_wood.sum() - 300 * 0.9) < 0.1 * 300  # the road's tenth stays bare
    assert abs((~in_wood).sum() - 40) <= 8
    assert not ((points[:, 1] > 45) & (points[:, 1] < 55) & in_wood).any()
    wood_species = {s for s, t in placed if (t[:, 0] < 150).any()}
    assert wood_species <= {"pine", "spruce", "birch", "linden", "maple", "oak"}
    assert {"pine", "spruce"} & wood_species


def test_trees_stand_on_a_chosen_node_by_dropping_onto_its_top():
    import trimesh

    scene = Scene(frame=GeoFrame(GeoPoint(60.17, 24.94)))
    deck = trimesh.creation.box((20, 20, 10))
    deck.apply_translation((10, 10, 5))
    scene.add(Node("deck", [Primitive(deck.vertices, deck.faces, 1)], kind="object"))
    c = run_step_ctx(Trees(rows=4, columns=4, spacing_m=8, origin=[2, 2], on="deck", avoid_buildings=False), scene)
    trees = np.concatenate([n.instances.translations for n in scene.nodes if n.kind == "trees"])
    assert np.allclose(trees[:, 2], 10.0)  # on the deck's top, not its base
    assert len(trees) == 9 and c.counts["trees.skipped.off_the_node"] == 7  # 2, 10, 18 of 2..26 lie on it


def run_step_ctx(component, scene):
    context = ctx()
    run_step(component, scene, context)
    return context


def test_an_unknown_fill_class_and_node_are_named(tmp_path):
    error = recipe_error(tmp_path, "- use: tree_maker.trees\n  with: {fill_per_ha: {forest: 100}}")
    assert "r.yaml:5" in error and "'forest' is not a land-cover class" in error and "wood" in error
    from vcm_core.errors import InputError

    with pytest.raises(InputError, match="no node named 'dek'"):
        run_step(Trees(rows=1, columns=1, on="dek"), Scene(frame=GeoFrame(GeoPoint(60.17, 24.94))), ctx())
