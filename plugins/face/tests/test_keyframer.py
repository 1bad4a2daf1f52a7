"""The keyframer: visemes from phonemes, emotion keys, and the paper's secondary motion."""

from __future__ import annotations

import numpy as np
import pytest

from vcm_face.head import default_head
from vcm_face.keyframer import BLINK_MEAN_S, explicit_analysis, keyframe, level_at
from vcm_face.phonemes import letter_to_sound, phonemes
from vcm_face.sampling import sample

LONG = ("We walked along the river for a while and talked about the weather, the markets, the old bridge "
        "and the new library that the city is building near the station, and then we went home. ") * 3


@pytest.fixture(scope="module")
def head():
    return default_head()


def test_viseme_keys_follow_the_phonemes_of_a_known_sentence():
    perf = keyframe("Hello world")
    assert [p.phoneme for p in perf.phones] == ["HH", "AH0", "L", "OW1", "W", "ER1", "L", "D"]
    # OW is a diphthong: it moves from O to U within its duration.
    assert [k.viseme for k in perf.visemes] == ["kk", "aa", "nn", "O", "U", "WW", "RR", "nn", "DD"]
    starts = [k.start for k in perf.visemes]
    assert starts == sorted(starts) and starts[0] == pytest.approx(perf.speech[0])
    for a, b in zip(perf.visemes, perf.visemes[1:]):
        assert b.start == pytest.approx(a.end)  # no gaps inside a phrase
    assert perf.visemes[-1].end == pytest.approx(perf.speech[1])


def test_sampled_visemes_peak_in_their_phoneme(head):
    perf = keyframe("Papa")
    frames = sample(perf, head, fps=200)
    col = {name: i for i, name in enumerate(frames_names())}
    for key in perf.visemes:
        mid = (key.start + key.end) / 2
        i = int(round(mid * 200))
        row = frames.weights[i]
        assert row[col[f"viseme_{key.viseme}"]] == row[[col[f"viseme_{v}"] for v in ("PP", "aa")]].max()


def frames_names():
    from vcm_face.controls import TARGET_NAMES

    return TARGET_NAMES


def test_speaking_rate_scales_durations():
    slow, fast = keyframe(LONG, wpm=120), keyframe(LONG, wpm=240)
    words = len(LONG.split())
    for perf, wpm in ((slow, 120), (fast, 240)):
        minutes = (perf.speech[1] - perf.speech[0]) / 60
        assert words / minutes == pytest.approx(wpm, rel=0.3)


def test_unknown_words_get_letter_to_sound_rules():
    ph, known = phonemes("blorftastic")
    assert not known and ph[0] == "B" and "T" in ph
    assert letter_to_sound("cake") == ("K", "EY", "K")  # magic e
    assert letter_to_sound("city")[0] == "S"  # soft c
    assert phonemes("happy") == (("HH", "AE1", "P", "IY0"), True)


def _intervals(emotion, intensity, seeds=range(25)):
    starts, lengths = [], []
    for seed in seeds:
        perf = keyframe(LONG, explicit_analysis(LONG, emotion, intensity), seed=seed)
        s = [b[0] for b in perf.blinks]
        lengths += [b[1] for b in perf.blinks]
        gaps = np.diff(s)
        starts += list(gaps[gaps > 0.7])  # the second blink of a double comes within 0.7 s
    return np.array(starts), np.array(lengths)


@pytest.mark.parametrize(("emotion", "intensity", "state"), [
    (None, 0, "normal"), ("happy", 1, "normal"), ("anger", 2, "anger"), ("fear", 3, "extreme"),
])
def test_blink_intervals_per_emotion(emotion, intensity, state):
    gaps, lengths = _intervals(emotion, intensity)
    assert np.mean(gaps) == pytest.approx(BLINK_MEAN_S[state], rel=0.2)
    assert np.std(gaps) > 0.1 * BLINK_MEAN_S[state]  # jittered, not a metronome
    assert lengths.min() >= 0.1 and lengths.max() <= 0.4


def test_double_blinks_happen_sometimes():
    perfs = [keyframe(LONG, seed=s) for s in range(25)]
    doubles = sum(1 for p in perfs for a, b in zip(p.blinks, p.blinks[1:]) if b[0] - (a[0] + a[1]) < 0.2)
    total = sum(len(p.blinks) for p in perfs)
    assert 0 < doubles < 0.3 * total


def test_head_motion_keys_exist_only_while_speaking(head):
    perf = keyframe("I am so happy to see you! Tell me everything about your trip.")
    start, end = perf.speech
    times = [k[0] for k in perf.head]
    assert len(times) > 4
    assert min(times) >= start - 1e-9 and max(times) <= end + 1e-9
    assert perf.head[0][1:] == (0.0, 0.0, 0.0) and perf.head[-1][1:] == (0.0, 0.0, 0.0)
    frames = sample(perf, head)
    q = frames.rotations["head"]
    outside = (frames.times < start) | (frames.times > end)
    assert np.allclose(q[outside], [0, 0, 0, 1], atol=1e-9)
    inside = (frames.times > start + 0.3) & (frames.times < end - 0.3)
    assert np.abs(q[inside, :3]).max() > 0.005  # it does move while speaking


def test_gaze_returns_to_the_listener_at_the_end(head):
    perf = keyframe(LONG[:200], seed=3)
    away = [g for t, g in perf.gaze if g != perf.listener]
    assert away, "no saccades while speaking"
    assert perf.gaze[-1][1] == perf.listener and perf.gaze[-1][0] >= perf.speech[1]
    frames = sample(perf, head)
    from vcm_face.pose import quat_to_matrix

    rig = head.rig
    eye = rig.rest[rig.index("eye.L")]
    direction = quat_to_matrix(frames.rotations["eye.L"][-1]) @ np.array([0.0, -1.0, 0.0])
    want = np.asarray(perf.listener) - eye
    assert np.degrees(np.arccos(direction @ want / np.linalg.norm(want))) < 1.0


def test_emotion_ramps_in_with_intensity_and_settles_toward_the_mood():
    text = "I am so happy to see you! It is a long way."
    analysis = {"sentences": [
        {"start": 0, "end": 25, "emotion": "happy", "intensity": 3, "mood": {"emotion": "happy", "intensity": 3.0}},
        {"start": 26, "end": 43, "emotion": None, "intensity": 0, "mood": {"emotion": "happy", "intensity": 1.8}}]}
    perf = keyframe(text, analysis)
    keys = perf.expressions["happy"]
    assert max(keys.values) == 10.0
    assert keys.values[-1] == pytest.approx(1.8 / 3 * 10 * 0.6)
    assert max(perf.expressions["sad"].values) == 0.0
    lower = keyframe(text, {**analysis, "sentences": [{**analysis["sentences"][0], "intensity": 1},
                                                      analysis["sentences"][1]]})
    assert level_at(lower.expressions["happy"], 1.2) == 4.0
    neutral_second = level_at(perf.expressions["happy"], perf.words[-1][1])
    assert neutral_second == pytest.approx(6.0)  # the mood's level, carried through a neutral sentence


def test_breaths_at_sentence_ends_and_a_gasp_at_high_intensity():
    text = "Oh no! The bridge is gone. We have to go back."
    calm = keyframe(text, explicit_analysis(text, "fear", 1))
    assert [kind for _, kind, _ in calm.breaths] == ["breath"]  # explicit analysis: one sentence
    analysis = {"sentences": [
        {"start": 0, "end": 6, "emotion": "fear", "intensity": 3},
        {"start": 7, "end": 26, "emotion": "fear", "intensity": 2},
        {"start": 27, "end": 46, "emotion": None, "intensity": 0}]}
    perf = keyframe(text, analysis)
    kinds = [kind for _, kind, _ in perf.breaths]
    assert kinds.count("breath") == 3 and kinds.count("gasp") == 1
    gasp = next(t for t, kind, _ in perf.breaths if kind == "gasp")
    assert gasp < perf.speech[0]


def test_the_same_message_gives_the_same_performance(head):
    a = sample(keyframe(LONG, seed=1), head)
    b = sample(keyframe(LONG, seed=1), head)
    assert np.array_equal(a.weights, b.weights)
    assert not np.array_equal(a.weights, sample(keyframe(LONG, seed=2), head).weights)


@pytest.mark.parametrize("text", ["", "   ", "!!! ???"])
def test_nothing_to_say_is_an_error(text):
    with pytest.raises(ValueError, match="nothing to say"):
        keyframe(text)


def test_analyser_output_drives_the_keyframer():
    pytest.importorskip("vcm_emotion")
    from vcm_face.talk import analyser

    component = analyser()
    text = "I am so happy to see you! But I'm scared of the dark."
    perf = keyframe(text, component.analyse(text, "user"))
    assert max(perf.expressions["happy"].values) == 10.0
    assert max(perf.expressions["fear"].values) > 0
