"""Hostile input: random Unicode, control characters, huge lines, emoticon floods; linear time."""

from __future__ import annotations

import random
import time

from hypothesis import given, settings
from hypothesis import strategies as st

from vcm_emotion.analyser import Analyser

ANALYSER = Analyser()


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=400))
def test_any_text_gives_well_formed_markup(text):
    r = ANALYSER.analyse(text, "fuzz")
    assert r["emotion"] is None or r["intensity"] >= 1
    for s in r["sentences"]:
        assert 0 <= s["start"] <= s["end"] <= len(text)


def _seconds(text: str) -> float:
    a = Analyser()
    t0 = time.perf_counter()
    a.analyse(text)
    return time.perf_counter() - t0


def test_time_grows_linearly():
    rng = random.Random(7)
    pieces = ["I am so happy!!!", ":-) :-) :-)", "\x00\x07\u202e", "very " * 20 + "sad.", "a" * 300,
              "Mr. J. R. R. Smith e.g. www.x.com ...", "?!?!?!", "emoji 😀😀😀", "\t\n\r"]
    small = " ".join(rng.choice(pieces) for _ in range(2_000))
    large = small * 10
    _seconds(small)  # warm-up
    t_small = min(_seconds(small) for _ in range(3))
    t_large = min(_seconds(large) for _ in range(2))
    assert t_large < t_small * 10 * 2.5, (t_small, t_large)


def test_ten_megabyte_line_and_floods():
    line = ("happy " * 100 + ":-) " * 100 + "x" * 10_000 + " ") * 400
    assert len(line) > 4_000_000
    r = Analyser().analyse(line)
    assert r["emotion"] == "happy"
    flood = ":)" * 2_000_000  # 4 MB of emoticons without spaces: one oversized token
    assert Analyser().analyse(flood)["sentences"]
