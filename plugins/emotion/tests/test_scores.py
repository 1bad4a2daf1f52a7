"""Graded intensity: ``scores`` in [0, 1) for every emotion a text shows (0 for the others),
for the message and each sentence, rising with intensifiers and exclamations."""

from __future__ import annotations

import pytest

from vcm_emotion.analyser import CATEGORIES, graded
from vcm_emotion.dictionaries import make_analyser


def scores(text: str, perspective: str = "speaker") -> dict[str, float]:
    return make_analyser(perspective).analyse(text, "user")["scores"]


def test_intensifiers_and_exclamations_grade_the_score():
    plain, very, very_very = (scores(t)["happy"] for t in ("I am happy", "I am very happy", "I am very very happy!!!"))
    assert 0 < plain < very < very_very < 1


def test_every_emotion_has_a_score_and_those_not_found_have_none():
    found = scores("I am so sad and scared.")
    assert set(found) == set(CATEGORIES)
    assert found["sad"] > 0 and found["fear"] > 0
    assert found["happy"] == found["anger"] == found["disgust"] == found["surprise"] == 0.0
    # kindred negative emotions lend each other strength
    assert scores("I am so sad and scared.")["sad"] > scores("I am so sad.")["sad"]


def test_a_negated_emotion_scores_nothing_and_neutral_text_scores_zero_everywhere():
    assert scores("I am not happy.")["happy"] == 0.0
    assert set(scores("The bus leaves at six.").values()) == {0.0}


def test_the_message_adds_up_its_sentences_and_each_sentence_has_its_own():
    result = make_analyser("speaker").analyse("I am happy. I am really happy!", "user")
    first, second = (s["scores"]["happy"] for s in result["sentences"])
    assert 0 < first < second < result["scores"]["happy"] < 1


@pytest.mark.parametrize(("raw", "expected"), [({}, 0.0), ({"happy": 3.0}, 0.5), ({"happy": 9.0}, 0.75)])
def test_a_score_is_half_at_three_points_of_strength(raw, expected):
    assert graded(raw)["happy"] == expected
