"""Sentence splitting and tokens: where sentences end and where they do not."""

from __future__ import annotations

import pytest

from vcm_emotion.lexicon import Lexicon
from vcm_emotion.text import split_sentences, tokenize

EMOTICONS = Lexicon.base().emoticon_set


def texts(text):
    return [s.text for s in split_sentences(text, EMOTICONS)]


@pytest.mark.parametrize("text,expected", [
    ("I'm happy. You're sad!", ["I'm happy.", "You're sad!"]),
    ("It costs 3.50 today. Fine.", ["It costs 3.50 today.", "Fine."]),
    ("Mr. Smith is here. Dr. Who too.", ["Mr. Smith is here.", "Dr. Who too."]),
    ("See J. R. Tolkien books.", ["See J. R. Tolkien books."]),
    ("Write to a.b@example.com today. Thanks", ["Write to a.b@example.com today.", "Thanks"]),
    ("Go to www.example.com now. Ok", ["Go to www.example.com now.", "Ok"]),
    ("Wait... what? Really?!", ["Wait... what?", "Really?!"]),
    ("I love it :-) see you.", ["I love it :-) see you."]),
    ("fruit, e.g. apples. Done", ["fruit, e.g. apples.", "Done"]),
    ("no punctuation at all", ["no punctuation at all"]),
])
def test_split(text, expected):
    assert texts(text) == expected


def test_runs_are_recorded():
    s = split_sentences("Great!!! Really???", EMOTICONS)
    assert (s[0].exclamations, s[0].question) == (3, False)
    assert (s[1].exclamations, s[1].question) == (0, True)


def test_tokens_expand_contractions_and_keep_emoticons():
    (s,) = split_sentences("I'm VERY happy, don't worry :)", EMOTICONS)
    tokenize(s, EMOTICONS)
    assert s.tokens == ["i", "am", "very", "happy", ",", "do", "not", "worry"]
    assert s.emoticons == [":)"] and 2 in s.shouted
