"""A photo-trained classifier (face-api's, in headless Chromium) names the expressions."""

from __future__ import annotations

import os

import numpy as np
import pytest

from vcm_core.testing.gltf import node_modules_with, node_tool_problem
from vcm_face.judge import CLASSES, PACKAGE, chromium, judge_expressions, recognised

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def table():
    from vcm_face.head import default_head

    missing = node_tool_problem(PACKAGE) or (None if chromium() else "Debian's chromium is not installed")
    if missing:
        if os.environ.get("CI") == "true":
            pytest.fail(missing)
        pytest.skip(missing)
    return judge_expressions(default_head(), (6, 10), node_modules_with(PACKAGE))


def test_the_neutral_face_reads_neutral(table):
    assert CLASSES[int(np.argmax(table[("neutral", 0)]))] == "neutral"


def test_five_of_six_read_at_ten_and_four_at_six(table):
    # The bar: at least 5 of the 6 at level 10 and 4 at level 6, over five views.
    # Disgust is the one this classifier does not name (it reads as sad), see docs/face.md.
    assert len(recognised(table, 10)) >= 5, recognised(table, 10)
    assert len(recognised(table, 6)) >= 4, recognised(table, 6)
