"""city_shader.style: cel tones, feature edges, hatching's tone against light,
watercolour washes, styled GLBs that validate, and the recipe's branches."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
import trimesh

from vcm_city_shader import cel, hatching, lines
from vcm_city_shader.faces import face_normals, flat, lambert, light_direction, welded
from vcm_city_shader.kernel import CEL_BASE, LINE_MATERIAL, PAPER_MATERIAL
from vcm_city_shader.style import Style
from vcm_core.components import run_step
from vcm_core.context import StepContext
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.recipe.load import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.scene import Material, Node, Primitive, Scene, Sun
from vcm_core.testing import ShaderContract, recipe_error, scene_digest
from vcm_core.testing.gltf import assert_valid_gltf, read_glb

ROOT = Path(__file__).resolve().parents[3]


def ctx() -> StepContext:
    return StepContext(label="t", base_dir=Path("."), tty=False)


def _scene(*meshes: trimesh.Trimesh) -> Scene:
    scene = Scene(name="t", frame=GeoFrame(GeoPoint(60.17, 24.94)))
    scene.materials[1] = Material(1, "wall", color=(0.7, 0.6, 0.5, 1.0))
    scene.materials[2] = Material(2, "roof", color=(0.5, 0.2, 0.1, 1.0))
    scene.sun = Sun(azimuth_deg=200.0, elevation_deg=35.0)
    for i, mesh in enumerate(meshes):
        scene.add(Node(f"b{i}", [Primitive(mesh.vertices, mesh.faces, 1 + i % 2)], kind="building"))
    return scene


def _style(scene: Scene, **options) -> Scene:
    checked, issues = Style.params.validate(options, ())
    assert not issues
    run_step(Style.configured(checked), scene, ctx())
    return scene


def _gabled_house() -> trimesh.Trimesh:
    """A 10 x 6 m box with a gabled roof (ridge along x), closed."""
    v = np.array([[0, 0, 0], [10, 0, 0], [10, 6, 0], [0, 6, 0], [0, 0, 5], [10, 0, 5], [10, 6, 5], [0, 6, 5],
                  [0, 3, 8], [10, 3, 8]], float)
    f = np.array([[0, 2, 1], [0, 3, 2], [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6],
                  [3, 0, 4], [3, 4, 7], [4, 5, 9], [4, 9, 8], [7, 8, 9], [7, 9, 6], [4, 8, 7], [5, 6, 9]])
    mesh = trimesh.Trimesh(v, f, process=False)
    mesh.fix_normals()
    return mesh


@pytest.mark.parametrize("tones", [2, 3, 4])
def test_cel_gives_each_material_exactly_its_tones_in_the_unlit_glb(tmp_path, tones):
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=8.0)
    sphere.apply_translation((0, 0, 8))
    scene = _style(_scene(sphere, _gabled_house().apply_translation((30, 0, 0))), style="cel", tones=tones)
    from vcm_core.export.gltf_scene import build

    path = tmp_path / "cel.glb"
    path.write_bytes(build(scene).glb())
    assert_valid_gltf(path)
    doc, blob = read_glb(path.read_bytes())
    colours: dict[int, set] = {}
    for mesh in doc["meshes"]:
        for prim in mesh["primitives"]:
            material = doc["materials"][prim["material"]]
            if material["name"] == "outline":
                continue
            assert "KHR_materials_unlit" in material["extensions"]
            accessor = doc["accessors"][prim["attributes"]["COLOR_0"]]
            view = doc["bufferViews"][accessor["bufferView"]]
            start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
            assert accessor["componentType"] == 5121 and accessor["normalized"]  # bytes, a quarter of floats
            stride = view.get("byteStride", 4)
            raw = np.frombuffer(blob, np.uint8, accessor["count"] * stride, start).reshape(-1, stride)[:, :4]
            colours.setdefault(prim["material"], set()).update(map(tuple, raw))
    # The sphere faces every way: its material shows every tone, and no more.
    assert max(len(c) for c in colours.values()) == tones
    assert all(len(c) <= tones for c in colours.values())


def test_cel_tones_follow_the_light_with_hard_steps():
    towards = np.array([0.0, 0.0, 1.0])
    prim = Primitive(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 0, 1], [1, 0, 0]], float),
                     np.array([[0, 1, 2], [3, 5, 4]]), 1)
    colours, tone = cel.cel_colours(flat([prim]), towards, 3, cel.thresholds_for(3, None), 0.4)
    assert list(tone) == [2, 0]  # facing the light: the brightest; upright: the darkest
    assert colours[0, 0] == pytest.approx(1.0) and colours[3, 0] == pytest.approx(0.4)
    scene = _style(_scene(trimesh.creation.box((2, 2, 2))), style="cel", outline=False)
    assert {p.material for p in scene.nodes[0].primitives} == {CEL_BASE + 1}


def test_the_outline_hull_is_the_mesh_pushed_out_and_turned_inside_out():
    box = trimesh.creation.box((4, 4, 4))
    scene = _scene(box)
    mesh = welded([scene.nodes[0]])
    hull = cel.outline_hull(mesh, cel.hull_vertices(mesh, 0.2), 0, 9990)
    shell = trimesh.Trimesh(hull.vertices, hull.faces, process=False)
    assert shell.volume < 0  # inside out: its front faces look inwards
    assert np.abs(hull.vertices).max() == pytest.approx(2.0 + 0.2 / np.sqrt(3), abs=1e-6)


def test_every_feature_edge_above_the_threshold_is_drawn_once():
    box = trimesh.creation.box((4, 4, 4)).subdivide().subdivide()  # coplanar splits are no features
    house = _gabled_house()
    scene = _style(_scene(box, house), style="line", crease_deg=30)
    box_lines, house_lines = scene.nodes[0].lines[0], scene.nodes[1].lines[0]
    assert len(box_lines.segments) == 12
    # The house: its base (4), corners (4), eaves (2), gable rakes (4) and ridge (1), as
    # an edge-by-edge count of dihedrals says (the gable walls are flat up to the rakes):
    mesh = welded([Node("h", [Primitive(house.vertices, house.faces)])])
    edges = np.sort(mesh.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique = np.unique(edges, axis=0)
    expected = 0
    for a, b in unique:
        sides = [i for i, f in enumerate(mesh.faces) if a in f and b in f]
        n = face_normals(mesh.vertices, mesh.faces[sides])
        expected += np.degrees(np.arccos(np.clip(n[0] @ n[1], -1, 1))) > 30
    assert len(house_lines.segments) == expected == 15
    for drawn in (box_lines, house_lines):
        pairs = np.sort(drawn.segments, axis=1)
        assert len(np.unique(pairs, axis=0)) == len(pairs)  # no duplicates
    assert scene.nodes[0].primitives[0].material == PAPER_MATERIAL
    assert box_lines.material == LINE_MATERIAL


def test_silhouettes_are_the_contour_seen_from_the_camera():
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=5.0)
    mesh = welded([Node("s", [Primitive(sphere.vertices, sphere.faces)])])
    contour = lines.silhouette_edges(mesh, np.array([0.0, -100.0, 0.0]))
    points = mesh.vertices[contour.ravel()]
    assert len(contour) > 10
    assert np.abs(points[:, 1]).max() < 2.0  # on the rim facing the camera side-on


def _spearman(a: np.ndarray, b: np.ndarray) -> float:
    def ranks(x):
        order = np.argsort(x, kind="stable")
        r = np.empty(len(x))
        r[order] = np.arange(len(x))
        _, inverse, counts = np.unique(x, return_inverse=True, return_counts=True)
        sums = np.zeros(len(counts))
        np.add.at(sums, inverse, r)
        return (sums / counts)[inverse]

    return float(np.corrcoef(ranks(a), ranks(b))[0, 1])


def _city() -> Scene:
    registry = Registry()
    pbf = ROOT / "recipes" / "data" / "helsinki.osm.pbf"
    if not pbf.exists():
        from vcm_core.testing.data import shared_file

        pbf = shared_file("osm/Helsinki.osm.pbf")
    recipe = ROOT / "recipes" / "default.yaml"
    loaded = load_recipe(recipe, registry, [f"steps[0].with.source={pbf}", "scene.location.radius_m=300"])
    loaded.steps = loaded.steps[:2]
    loaded.outputs = []
    scene, _ = run_recipe(loaded, registry, stream=io.StringIO())
    return scene


def test_hatching_tone_follows_the_light_over_the_citys_faces():
    scene = _city()
    towards = light_direction(scene)
    images, cover = hatching.tonal_art_map(6, seed=0)
    assert cover == sorted(cover) and cover[0] == 0.0 and cover[-1] > 0.3  # nested, darkening tones
    light, coverage = [], []
    for node in scene.nodes:
        for prim in node.primitives:
            shade = lambert(face_normals(prim.vertices, prim.faces), towards)
            light.append(shade)
            coverage.append(np.asarray(cover)[hatching.tone_of(shade, 6)])
    light_all, cover_all = np.concatenate(light), np.concatenate(coverage)
    assert len(light_all) > 5000
    assert _spearman(light_all, cover_all) <= -0.95  # more light, fewer strokes


def test_hatching_strokes_run_along_walls_in_metres():
    house = _gabled_house()
    scene = _style(_scene(house), style="hatching", tile_m=2.0)
    for prim in scene.nodes[0].primitives:
        if prim.uvs is None:
            continue  # the outline
        normals = face_normals(prim.vertices, prim.faces)
        walls = np.abs(normals[:, 2]) < 0.1
        for f in prim.faces[walls]:
            tri, uv = prim.vertices[f], prim.uvs[f]
            # v counts metres up the wall (over tile_m); u metres along it.
            assert np.allclose(np.diff(uv[:, 1]), np.diff(tri[:, 2]) / 2.0, atol=1e-5)
            assert np.allclose(np.abs(np.diff(uv[:, 0])), np.linalg.norm(np.diff(tri[:, :2], axis=0), axis=1) / 2.0,
                               atol=1e-5)


def test_watercolour_maps_materials_to_a_limited_palette_and_washes_each_facet_once():
    house = _gabled_house()
    scene = _style(_scene(house, trimesh.creation.box((3, 3, 3))), style="watercolour")
    used = {p.material for n in scene.nodes for p in n.primitives}
    assert len(used) <= 2
    for mid in used:
        assert scene.materials[mid].unlit and scene.materials[mid].texture_png
    prim = scene.nodes[0].primitives[0]
    assert prim.uvs.min() >= -1e-6 and prim.uvs.max() <= 1 + 1e-6
    # A wall's two triangles share one 0-1 wash.
    assert set(np.round(prim.uvs[:, 0], 6)) >= {0.0, 1.0}


def test_photoreal_leaves_the_scene_as_it_was():
    scene = _scene(_gabled_house())
    before = scene_digest(scene)
    assert scene_digest(_style(scene, style="photoreal")) == before


def test_per_kind_options_apply_to_their_kind_only():
    scene = _scene(trimesh.creation.icosphere(subdivisions=3, radius=5.0))
    ground = np.array([[-50, -50, 0], [50, -50, 0], [50, 50, 0]], float)
    scene.add(Node("g", [Primitive(ground, np.array([[0, 1, 2]]), 1)], kind="terrain"))
    scene = _style(scene, style="cel", tones=4, per_kind={"terrain": {"tones": 2, "shade_floor": 0.5}})
    sphere = np.unique(np.round(scene.nodes[0].primitives[0].colors[:, 0], 5))
    assert len(sphere) == 4
    assert scene.nodes[1].primitives[0].colors[0, 0] == pytest.approx(1.0)  # facing up, lit: the top of 2 tones


RECIPE = """vcm: 1
scene: {name: t, location: {lat: 60.1716, lon: 24.9443}}
steps:
  - use: building_creator.roofs
    with:
      footprints:
        - {name: a, points: [[0, 0], [20, 0], [20, 12], [0, 12]], height_m: 18, levels: 5, roof_shape: gabled}
        - {name: b, points: [[30, 0], [44, 0], [44, 14], [30, 14]], height_m: 30, roof_shape: hipped}
outputs:
"""


@pytest.mark.parametrize("layout", ["nodes", "merged"])
def test_one_recipe_writes_every_style_as_a_validating_glb(tmp_path, layout):
    outputs = "".join(f"  - {{format: glb, path: {s}.glb, with: {{layout: {layout}}}, "
                      f"steps: [{{use: city_shader.style, with: {{style: {s}}}}}]}}\n"
                      for s in ("cel", "line", "hatching", "watercolour", "photoreal"))
    outputs += f"  - {{format: glb, path: plain.glb, with: {{layout: {layout}}}}}\n"
    (tmp_path / "r.yaml").write_text(RECIPE + outputs)
    registry = Registry()
    run_recipe(load_recipe(tmp_path / "r.yaml", registry, []), registry, stream=io.StringIO())
    paths = [tmp_path / f"{s}.glb" for s in ("cel", "line", "hatching", "watercolour", "photoreal", "plain")]
    assert_valid_gltf(*paths)
    sizes = {p.stem: p.stat().st_size for p in paths}
    assert paths[4].read_bytes() == paths[5].read_bytes()  # photoreal is the plain scene
    assert len({sizes[s] for s in ("cel", "line", "hatching", "watercolour")}) == 4
    doc, _ = read_glb(paths[1].read_bytes())
    assert any(p.get("mode") == 1 for m in doc["meshes"] for p in m["primitives"])


@pytest.mark.parametrize("options, message", [
    ("{style: cel, tones: 3, thresholds: [0.5]}", "3 tones need 2 thresholds"),
    ("{style: watercolour, palette: ['#zzzzzz']}", "is not a #rrggbb colour"),
    ("{style: cel, per_kind: {terrain: {tonez: 2}}}", "tonez"),
    ("{style: toon}", "toon"),
])
def test_bad_options_are_named_with_the_recipes_line(tmp_path, options, message):
    error = recipe_error(tmp_path, f"- use: city_shader.style\n  with: {options}")
    assert "r.yaml:" in error and message in error


def test_an_unknown_silhouette_camera_is_named(tmp_path):
    from vcm_core.errors import VcmError

    with pytest.raises(VcmError, match="silhouette_camera 'nowhere' is not a camera"):
        _style(_scene(_gabled_house()), style="line", silhouette_camera="nowhere")


class TestStyleContract(ShaderContract):
    component = "city_shader.style"

    def valid_params(self, tmp_path):
        return {"style": "cel"}


@pytest.mark.parametrize("style", ["cel", "line", "hatching", "watercolour"])
def test_a_styled_head_keeps_its_rig_and_still_validates(tmp_path, style):
    recipe = tmp_path / "r.yaml"
    recipe.write_text("vcm: 1\nscene: {name: t, location: {lat: 60.17, lon: 24.94}}\nsteps:\n"
                      "  - use: face.heads\n"
                      "    with: {heads: [{name: aino, position: [0, 0], text: \"I am so happy!\"}]}\n"
                      f"outputs:\n  - {{format: glb, path: h.glb, steps: [{{use: city_shader.style, "
                      f"with: {{style: {style}}}}}]}}\n")
    registry = Registry()
    loaded = load_recipe(recipe, registry, [])
    plain, _ = run_recipe(loaded, registry, stream=io.StringIO())
    assert_valid_gltf(tmp_path / "h.glb")
    doc, _ = read_glb((tmp_path / "h.glb").read_bytes())
    before = [p for n in plain.nodes for p in n.primitives if p.morph_targets]
    assert before, "the head has morph targets"
    styled = [p for m in doc["meshes"] for p in m["primitives"] if "targets" in p]
    assert styled and all(len(p["targets"]) == len(before[0].morph_targets) for p in styled)
    assert all("JOINTS_0" in p["attributes"] for p in styled)
    assert doc["animations"], "the head's clips still play"


def test_a_kind_no_node_has_is_a_warning_naming_the_kinds_there():
    checked, _ = Style.params.validate({"kinds": ["buildings", "building"]}, ())
    context = ctx()
    scene = _scene(trimesh.creation.box((10, 10, 10)))
    run_step(Style.configured(checked), scene, context)
    assert context.warnings == ["city_shader.style: no node of kind 'buildings' to restyle; the scene's kinds "
                                "are building"]
    assert scene.nodes[0].primitives[0].material != 1  # the building was restyled all the same
    quiet = ctx()
    run_step(Style.configured(Style.params.validate({}, ())[0]), _scene(trimesh.creation.box((5, 5, 5))), quiet)
    assert quiet.warnings == []  # the default kinds a scene lacks are no typo
