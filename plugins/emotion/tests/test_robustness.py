"""Hostile input: random Unicode, control characters, huge lines, emoticon floods; linear time."""

from __future__ import annotations

import gc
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
    """Ten times the text takes well under the hundredfold time a quadratic step would.

    The bound is loose (5x, where linear is 1x and quadratic 10x) because a CI machine's timing
    is noisy; the heap left by earlier tests is frozen so that full garbage collections, whose
    cost depends on everything the process holds, time only what the analyser allocates.
    """
    rng = random.Random(7)
    pieces = ["I am so happy!!!", ":-) :-) :-)", "\x00\x07\u202e", "very " * 20 + "sad.", "a" * 300,
              "Mr. J. R. R. Smith e.g. www.x.com ...", "?!?!?!", "emoji 😀😀😀", "\t\n\r"]
    small = " ".join(rng.choice(pieces) for _ in range(2_000))
    large = small * 10
    gc.collect()
    gc.freeze()
    try:
        _seconds(small)  # warm-up
        t_small = min(_seconds(small) for _ in range(3))
        t_large = min(_seconds(large) for _ in range(3))
    finally:
        gc.unfreeze()
    assert t_large < t_small * 10 * 5, (t_small, t_large)


def test_ten_megabyte_line_and_floods():
    line = ("happy " * 100 + ":-) " * 100 + "x" * 10_000 + " ") * 400
    assert len(line) > 4_000_000
    r = Analyser().analyse(line)
    assert r["emotion"] == "happy"
    flood = ":)" * 2_000_000  # 4 MB of emoticons without spaces: one oversized token
    assert Analyser().analyse(flood)["sentences"]
