"""The shipped lexicon is what the build script makes from its sources."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent.parent
WORDNET = Path("/usr/share/wordnet")


@pytest.mark.skipif(not (WORDNET / "data.noun").exists(),
                    reason="WordNet 3.0 is not installed (Debian package wordnet-base)")
def test_build_reproduces_the_shipped_lexicon(tmp_path):
    out = tmp_path / "lexicon.tsv"
    done = subprocess.run([sys.executable, str(HERE / "scripts" / "build_lexicon.py"), "--out", str(out)],
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes() == (HERE / "src" / "vcm_emotion" / "data" / "lexicon.tsv").read_bytes()
