"""The recipe step ``face.heads``: the generator contract and a whole recipe run."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from vcm_core.recipe.load import load_recipe
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_core.testing import GeneratorContract
from vcm_core.testing.gltf import assert_valid_gltf

ROOT = Path(__file__).resolve().parents[3]


class TestHeads(GeneratorContract):
    closed_solids = False  # a head is an open surface: the neck is cut off
    component = "face.heads"

    def valid_params(self, tmp_path):
        return {"origin": [60.17, 24.94], "heads": [{"name": "a", "text": "Hello there!", "emotion": "happy"},
                          {"name": "b", "position": [1.0, 0.0], "seed": 5, "facing_deg": 270}]}


def test_heads_recipe_runs_to_a_valid_glb_and_a_picture(tmp_path):
    registry = Registry()
    recipe = load_recipe(ROOT / "recipes" / "heads.yaml", registry, [], out_dir=tmp_path)
    report = run_recipe(recipe, registry, stream=io.StringIO(), tty=False)
    assert report is not None
    assert_valid_gltf(tmp_path / "heads.glb")
    assert (tmp_path / "heads.png").stat().st_size > 10_000


def test_heads_stand_where_and_face_where_they_are_told():
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_core.scene import Scene
    from vcm_face.component import Heads

    scene = Scene()
    step = Heads(origin=[60.17, 24.94],
                 heads=[{"name": "east", "position": [5.0, 2.0], "facing_deg": 90.0, "eye_height_m": 1.5}])
    run_step(step, scene, StepContext(label="t", base_dir=Path("."), tty=False))
    (node,) = scene.nodes
    skin = next(p for p in node.primitives if p.material == 1000)
    nose = skin.vertices[np.argmax(skin.vertices[:, 0])]  # looking east, the nose is the easternmost point
    assert abs(nose[1]) < 0.01
    e, n, u = node.translation
    assert (e, n) == (5.0, 2.0)
    eye = node.skeleton.rest[node.skeleton.names.index("eye.L")]
    assert u + eye[2] == 1.5


def test_explicit_look_options_override_the_seed():
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_core.scene import Scene
    from vcm_face.component import Heads
    from vcm_face.variation import SKIN_TONES

    scene = Scene()
    step = Heads(origin=[60.17, 24.94], heads=[
        {"name": "plain"}, {"name": "deep", "seed": 3, "skin_tone": 5, "width": 1.2}])
    run_step(step, scene, StepContext(label="t", base_dir=Path("."), tty=False))
    plain, deep = scene.nodes
    skin_of = {n.name: next(p for p in n.primitives if p.material % 10 == 0) for n in scene.nodes}
    colour = scene.materials[skin_of["deep"].material].color
    lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in SKIN_TONES[5]]
    assert np.allclose(colour[:3], lin)
    width = {n: float(np.ptp(p.vertices[:, 0])) for n, p in skin_of.items()}
    assert width["deep"] / width["plain"] > 1.1


def test_two_heads_of_one_name_or_a_position_of_one_number_are_recipe_errors(tmp_path):
    from vcm_core.testing import recipe_error

    for heads, message in (("[{name: ann}, {name: ann, position: [2, 0]}]", "head 'ann' is named twice (heads[0])"),
                           ("[{name: ann, position: [2]}]", "must have 2 entries, got 1")):
        text = recipe_error(tmp_path, f"- use: face.heads\n  with: {{heads: {heads}}}")
        assert message in text and "r.yaml:5:" in text
