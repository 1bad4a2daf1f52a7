"""espeak-ng phoneme timings (optional): installed by CI, skipped elsewhere when absent."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from vcm_face import espeak
from vcm_face.keyframer import keyframe

if not espeak.available():
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail("espeak-ng unavailable under CI (apt install espeak-ng)", pytrace=False)
    pytest.skip("espeak-ng is not installed", allow_module_level=True)


def test_espeak_and_the_dictionary_agree_on_the_visemes_of_a_known_sentence():
    by_dictionary = [k.viseme for k in keyframe("Hello world").visemes]
    by_espeak = [k.viseme for k in keyframe("Hello world", phonemizer="espeak").visemes]
    assert by_espeak == by_dictionary == ["kk", "aa", "nn", "O", "U", "WW", "RR", "nn", "DD"]


def test_espeak_timings_are_ordered_and_follow_the_rate():
    text = "We walked along the river for a while and talked about the weather."
    slow, fast = keyframe(text, phonemizer="espeak", wpm=120), keyframe(text, phonemizer="espeak", wpm=240)
    for perf in (slow, fast):
        starts = [p.start for p in perf.phones]
        assert starts == sorted(starts) and all(p.end > p.start for p in perf.phones)
        assert [w[0] for w in perf.words][:3] == ["We", "walked", "along"]
    assert (slow.speech[1] - slow.speech[0]) > 1.5 * (fast.speech[1] - fast.speech[0])


def test_espeak_sentence_spans_drive_the_emotion_keys():
    text = "I am so happy! I am scared."
    analysis = {"sentences": [{"start": 0, "end": 14, "emotion": "happy", "intensity": 3},
                              {"start": 15, "end": 27, "emotion": "fear", "intensity": 2}]}
    perf = keyframe(text, analysis, phonemizer="espeak")
    happy_peak = max(t for t, v in zip(perf.expressions["happy"].times, perf.expressions["happy"].values) if v == 10)
    fear_start = next(t for t, v in zip(perf.expressions["fear"].times, perf.expressions["fear"].values) if v > 0)
    assert happy_peak < fear_start
    assert [kind for _, kind, _ in perf.breaths].count("gasp") == 1


def test_cli_animates_with_espeak_timings(tmp_path):
    done = subprocess.run([sys.executable, "-m", "vcm_core.cli", "face", "animate", "--text", "Nice to see you.",
                           "--emotion", "happy", "--phonemes", "espeak", "-o", str(tmp_path / "e.glb")],
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    from vcm_core.testing.gltf import assert_valid_gltf

    assert_valid_gltf(tmp_path / "e.glb")
