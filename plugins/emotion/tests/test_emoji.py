"""Unicode emoji as the paper's emoticon rules read them: a clear one overrides the words,
an ambiguous one decides only where the words say nothing, and an emoji reads the same
with any skin tone, presentation selector or zero-width joiner sequence."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

from vcm_emotion.dictionaries import make_analyser

PLUGIN = Path(__file__).resolve().parents[1]


def read(text: str) -> dict:
    analyser = make_analyser("speaker")
    return analyser.analyse(text, "user")


@pytest.mark.parametrize(("text", "emotion"), [
    ("I am sad 😊", "happy"), ("I am happy 😢", "sad"), ("Great news 😀", "happy"), ("Not again 😡", "anger"),
    ("The exam is tomorrow 😱", "fear"), ("Look at that 🤮", "disgust"), ("No way 🤯", "surprise"),
    ("Nice one😀", "happy"),  # stuck to the word
])
def test_a_clear_emoji_overrides_the_words(text, emotion):
    result = read(text)
    assert result["emotion"] == emotion
    assert "emoticon-override" in result["sentences"][0]["rules"]


def test_an_emoji_reads_the_same_in_every_skin_tone_and_presentation():
    plain = read("Well done 👍")
    for variant in ("Well done 👍🏻", "Well done 👍🏿", "Well done 👍\ufe0f"):
        assert read(variant)["emotion"] == plain["emotion"]
    assert read("I love you ❤️")["sentences"][0]["words"][0]["word"] == read("I love you ❤")["sentences"][0][
        "words"][0]["word"] == "❤"


def test_a_zero_width_joiner_sequence_is_one_emoji_and_unknown_ones_are_left_out():
    exhaling = read("Finally home 😮‍💨")
    assert [w["word"] for w in exhaling["sentences"][0]["words"]] == ["😮\u200d💨"]
    family = read("My family 👨‍👩‍👧")  # no emotion of its own: nothing is read into it
    assert family["emotion"] is None and family["sentences"][0]["words"] == []


def test_an_ambiguous_emoji_decides_only_where_the_words_say_nothing():
    quiet = read("Meeting at five 🙂")
    assert quiet["emotion"] == "happy" and quiet["intensity"] == 1
    assert quiet["sentences"][0]["rules"] == ["ambiguous-emoticon"]
    assert read("I hate this 🙂")["emotion"] == "anger"  # the words win: 🙂 is often cold
    assert read("I hate this 😊")["emotion"] == "happy"  # a clear one still overrides


def test_an_exclamation_raises_an_emoji_as_it_raises_an_emoticon():
    assert read("I miss you 😢")["intensity"] == 2 and read("I miss you 😢!!")["intensity"] == 3
    assert read("I miss you :(")["intensity"] == 2 and read("I miss you :( !!")["intensity"] == 3


@pytest.mark.skipif(importlib.util.find_spec("emoji") is None, reason="the emoji package is not installed")
def test_the_shipped_emoji_table_is_what_the_build_script_makes(tmp_path):
    import emoji

    shipped = (PLUGIN / "src" / "vcm_emotion" / "data" / "emoji.tsv").read_text(encoding="utf-8")
    if f"emoji package {emoji.__version__} " not in shipped.splitlines()[0]:
        pytest.skip(f"the table was built with another emoji version than {emoji.__version__}")
    script = PLUGIN / "scripts" / "build_emoji.py"
    out = tmp_path / "emoji.tsv"
    code = (f"import runpy, pathlib, sys; sys.argv = ['x']; g = runpy.run_path({str(script)!r}, run_name='lib'); "
            f"g['OUT'] = pathlib.Path({str(out)!r}); g['main'].__globals__['OUT'] = g['OUT']; g['main']()")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
    assert out.read_text(encoding="utf-8") == shipped
