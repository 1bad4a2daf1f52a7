"""What users get: the GLB (Khronos validator, three.js), the contact sheet, the GIF, the CLI."""

from __future__ import annotations

import hashlib
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from vcm_core.testing import CommandContract
from vcm_core.testing.gltf import assert_valid_gltf, load_in_three, read_glb
from vcm_face.arkit import ARKIT_NAMES
from vcm_face.controls import TARGET_NAMES, VISEME_TARGETS


class TestFaceCommand(CommandContract):
    command = "face"


def vcm(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "vcm_core.cli", "face", *args], capture_output=True, text=True,
                          timeout=600, check=False, cwd=cwd)


@pytest.fixture(scope="module")
def talk(tmp_path_factory):
    out = tmp_path_factory.mktemp("talk")
    done = vcm("animate", "--text", "I am so happy to see you!", "--text", "But I'm scared of the dark.",
               "-o", str(out / "talk.glb"), "--video", str(out / "talk.gif"))
    assert done.returncode == 0, done.stderr
    return out, done.stdout


def test_glb_passes_the_khronos_validator(talk):
    out, _ = talk
    report = assert_valid_gltf(out / "talk.glb")[0]
    assert report["warnings"] == 0


def test_glb_names_its_targets_and_has_one_clip_per_message(talk):
    out, stdout = talk
    doc, _ = read_glb((out / "talk.glb").read_bytes())
    mesh = doc["meshes"][0]
    assert mesh["extras"]["targetNames"] == list(TARGET_NAMES)
    assert "jawOpen" in TARGET_NAMES and "viseme_sil" in TARGET_NAMES and "viseme_PP" in TARGET_NAMES
    assert [a["name"] for a in doc["animations"]] == ["message_1", "message_2"]
    assert len(doc["skins"]) == 1 and len(doc["skins"][0]["joints"]) == 63
    assert "happy" in stdout and "fear" in stdout


def test_glb_loads_in_three_js_with_morph_targets_skin_and_clips(talk):
    out, _ = talk
    report = load_in_three(out / "talk.glb")[0]
    assert report["ok"], report.get("error")
    meshes = report["meshes"]
    assert meshes and all(m["skinned"] and m["bones"] == 63 for m in meshes)
    assert meshes[0]["morphTargets"] == list(ARKIT_NAMES) + list(VISEME_TARGETS)
    assert "head_jaw" in meshes[0]["boneNames"]
    clips = report["clips"]
    assert [c["name"] for c in clips] == ["message_1", "message_2"]
    for c in clips:
        assert c["duration"] > 1.0 and c["tracks"] > 0 and c["bound"] == c["tracks"]
        assert any(t.endswith(".morphTargetInfluences") for t in c["trackNames"])
        assert any(t.endswith(".quaternion") for t in c["trackNames"])


def test_gif_shows_the_lips_moving(talk):
    out, _ = talk
    gif = Image.open(out / "talk.gif")
    assert gif.n_frames > 60  # two messages of about 3 s each at 15 frames a second
    frames = []
    for i in range(0, gif.n_frames, 5):
        gif.seek(i)
        frames.append(np.asarray(gif.convert("RGB"), dtype=np.int16))
    h = frames[0].shape[0]
    mouth = [f[int(h * 0.55):int(h * 0.8)] for f in frames]
    changes = [np.abs(a - b).mean() for a, b in zip(mouth, mouth[1:])]
    assert sum(c > 0.5 for c in changes) > len(changes) // 3


def test_same_message_same_bytes(tmp_path):
    for name in ("a.glb", "b.glb"):
        done = vcm("animate", "--text", "Hello there, how are you?", "--emotion", "happy", "-o", str(tmp_path / name))
        assert done.returncode == 0, done.stderr
    digest = [hashlib.sha256((tmp_path / n).read_bytes()).hexdigest() for n in ("a.glb", "b.glb")]
    assert digest[0] == digest[1]


def test_contact_sheet(tmp_path):
    done = vcm("sheet", "-o", str(tmp_path / "sheet.png"), "--seed", "4", "--size", "200")
    assert done.returncode == 0, done.stderr
    image = np.asarray(Image.open(tmp_path / "sheet.png").convert("RGB"), dtype=np.int16)
    w, h, m = 200, 238, 150  # expression tiles 200 x 238, viseme tiles three quarters as wide
    assert image.shape == (3 * h + 2 * m, 7 * w, 3)
    rows = [[image[r * h:(r + 1) * h, c * w:(c + 1) * w] for c in range(7)] for r in range(3)]
    # a neutral face leads every row; every expression tile differs from it and from the others
    assert all(np.array_equal(rows[0][0], row[0]) for row in rows)
    tiles = [rows[0][0]] + [t for row in rows for t in row[1:]]
    tiles += [image[3 * h + r * m:3 * h + (r + 1) * m, c * m:(c + 1) * m] for r in range(2) for c in range(8)]
    for i in range(len(tiles)):
        for j in range(i + 1, len(tiles)):
            if tiles[i].shape == tiles[j].shape:
                assert np.abs(tiles[i] - tiles[j]).mean() > 0.05, (i, j)
    refused = vcm("sheet", "-o", str(tmp_path / "tiny.png"), "--size", "40")
    assert refused.returncode == 2 and "160 to 1024" in refused.stderr and not (tmp_path / "tiny.png").exists()


def test_errors_leave_no_partial_outputs(tmp_path):
    bad = tmp_path / "broken.obj"
    bad.write_text("v 1 2\nf 1 2 3\n")
    done = vcm("animate", "--text", "Hi", "--head", str(bad), "-o", str(tmp_path / "x.glb"),
               "--video", str(tmp_path / "x.gif"))
    assert done.returncode == 2 and "broken.obj" in done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.obj"]
    done = vcm("animate", "--text", "   ", "-o", str(tmp_path / "x.glb"))
    assert done.returncode == 2 and "nothing to say" in done.stderr
    assert not (tmp_path / "x.glb").exists()


def test_output_folders_are_refused_before_any_work(tmp_path):
    (tmp_path / "clips").mkdir()
    done = vcm("animate", "--text", "Hi", "-o", str(tmp_path / "clips"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert f"-o {tmp_path / 'clips'}: {tmp_path / 'clips'} is a folder; name a file in it" in done.stderr
    done = vcm("animate", "--text", "Hi", "-o", str(tmp_path / "a.glb"), "--sheet", str(tmp_path / "clips"))
    assert done.returncode == 2 and "--sheet" in done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clips"]


def test_animate_a_user_head_mesh(tmp_path):
    import trimesh

    from vcm_face.head import default_head

    head = default_head()
    skin = np.unique(head.parts["skin"])
    v = head.vertices[skin] * [1.1, 1.0, 0.95]
    trimesh.Trimesh(np.column_stack([v[:, 0], v[:, 2], -v[:, 1]]), np.searchsorted(skin, head.parts["skin"]),
                    process=False).export(tmp_path / "user.glb")
    done = vcm("animate", "--text", "Nice to meet you.", "--head", str(tmp_path / "user.glb"), "--emotion", "happy",
               "-o", str(tmp_path / "user_talk.glb"))
    assert done.returncode == 0, done.stderr
    assert_valid_gltf(tmp_path / "user_talk.glb")


def test_animate_takes_the_analysers_json(tmp_path):
    pytest.importorskip("vcm_emotion")
    analysed = subprocess.run([sys.executable, "-m", "vcm_core.cli", "emotion", "analyse", "--jsonl"],
                              input="I am so happy!\nI am terrified of spiders.\n", capture_output=True, text=True,
                              timeout=120, check=True).stdout
    (tmp_path / "a.jsonl").write_text(analysed)
    done = vcm("animate", "--analysis", str(tmp_path / "a.jsonl"), "-o", str(tmp_path / "a.glb"))
    assert done.returncode == 0, done.stderr
    assert "happy" in done.stdout and "fear" in done.stdout
    doc, _ = read_glb((tmp_path / "a.glb").read_bytes())
    assert [a["name"] for a in doc["animations"]] == ["message_1", "message_2"]
    (tmp_path / "bad.jsonl").write_text('{"text": "hi", "sentences": []}\n{oops\n')
    done = vcm("animate", "--analysis", str(tmp_path / "bad.jsonl"), "-o", str(tmp_path / "b.glb"))
    assert done.returncode == 2 and "bad.jsonl:2" in done.stderr and not (tmp_path / "b.glb").exists()
    (tmp_path / "latin1.jsonl").write_bytes(b'{"text": "caf\xe9", "sentences": []}\n')
    done = vcm("animate", "--analysis", str(tmp_path / "latin1.jsonl"), "-o", str(tmp_path / "c.glb"))
    assert done.returncode == 2 and "latin1.jsonl: not UTF-8 text" in done.stderr and "Traceback" not in done.stderr


def test_an_analysis_file_that_never_ends_is_refused_not_read_into_memory(tmp_path):
    # /dev/zero was read whole, until the memory ran out.
    done = vcm("animate", "--analysis", "/dev/zero", "-o", str(tmp_path / "a.glb"))
    assert done.returncode == 2 and "/dev/zero: more than 256 MiB, not analyses" in done.stderr
    assert "Traceback" not in done.stderr and not (tmp_path / "a.glb").exists()


def test_animate_says_when_stdin_is_closed(tmp_path):
    import shlex

    command = " ".join(shlex.quote(a) for a in [sys.executable, "-m", "vcm_core.cli", "face", "animate",
                                                   "--analysis", "-", "-o", str(tmp_path / "a.glb")])
    done = subprocess.run(["bash", "-c", f"{command} <&-"], capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 2 and "<stdin>: stdin is closed" in done.stderr and "Traceback" not in done.stderr


@pytest.mark.parametrize("option,value,message", [("--fps", "0", "must be 5 to 120, got 0"),
                                                  ("--wpm", "1e9", "must be 60 to 400, got 1e9")])
def test_rates_out_of_range_are_usage_errors(tmp_path, option, value, message):
    done = vcm("animate", "--text", "hi", option, value, "-o", str(tmp_path / "a.glb"))
    assert done.returncode == 2 and f"argument {option}: {message}" in done.stderr
    assert not (tmp_path / "a.glb").exists()


def test_a_folder_given_for_a_file_suggests_a_file_of_its_kind(tmp_path):
    done = vcm("sheet", "-o", str(tmp_path))
    assert done.returncode == 2 and f"name a file in it, e.g. {tmp_path / 'out.png'}" in done.stderr
    done = vcm("animate", "--text", "hi", "-o", str(tmp_path / "a.glb"), "--video", str(tmp_path))
    assert done.returncode == 2 and f"e.g. {tmp_path / 'out.gif'}" in done.stderr


def test_fetch_assets_names_a_destination_that_is_a_file(tmp_path):
    (tmp_path / "file").write_text("")
    done = vcm("fetch-assets", "--dest", str(tmp_path / "file"))
    assert done.returncode == 2 and "--dest" in done.stderr and "file is a file, not a folder" in done.stderr
