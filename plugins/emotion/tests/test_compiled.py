"""The compiled analyser (mypyc, see setup.py) and the plain Python one agree, and a
stale build is never run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import vcm_emotion
from vcm_emotion.analyser import Analyser

TEXTS = [
    "I'm so happy to see you again!!! :-)",
    "Well , I don ’ t think so . I hate going . It always hurts .",
    "Are you serious? That's a nasty infection you have. WOW, I'M THRILLED.",
    "Mr. Smith is 3.5 m tall... really? I'd be very very sorry if he left, but I'm glad",
    "rock'n'roll isn't dead, students' papers: 90's music, don't.",
    "Ünïcödé — naïve café; Kelvin \u212a and İstanbul!? e.g. www.example.com. Done",
]

CODE = textwrap.dedent("""
    import json, sys
    import vcm_emotion
    from vcm_emotion.analyser import Analyser
    texts = json.load(sys.stdin)
    a = Analyser()
    print(json.dumps({"compiled": vcm_emotion.compiled(), "out": [a.analyse(t) for t in texts]}, sort_keys=True))
""")


def _run(env_extra: dict[str, str]) -> dict:
    env = {**os.environ, **env_extra}
    done = subprocess.run([sys.executable, "-c", CODE], input=json.dumps(TEXTS), capture_output=True, text=True,
                          env=env, timeout=120, check=True)
    return json.loads(done.stdout)


def test_compiled_and_plain_python_agree():
    pure = _run({"VCM_EMOTION_PURE": "1"})
    assert pure["compiled"] is False
    a = Analyser()
    here = json.loads(json.dumps([a.analyse(t) for t in TEXTS], sort_keys=True))
    assert here == pure["out"]


@pytest.mark.skipif(not vcm_emotion.compiled(), reason="vcm-emotion was installed without its compiled modules")
def test_a_stale_build_runs_the_source(tmp_path: Path):
    # A copy of the package whose analyser source is newer than its build: the import
    # warns and runs the source.
    import shutil

    src = Path(vcm_emotion.__file__).parent
    copy = tmp_path / "vcm_emotion"
    shutil.copytree(src, copy, ignore=shutil.ignore_patterns("__pycache__"))
    for shared in src.parent.glob("*__mypyc*"):
        shutil.copy2(shared, tmp_path / shared.name)
    later = time.time() + 5  # newer than the build even within its second
    os.utime(copy / "analyser.py", (later, later))
    done = subprocess.run([sys.executable, "-W", "always", "-c",
                           "import vcm_emotion, vcm_emotion.analyser as a; print(vcm_emotion.compiled(), a.__file__)"],
                          capture_output=True, text=True, timeout=120, check=True,
                          env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert "older than their sources (analyser)" in done.stderr
    compiled, path = done.stdout.split()
    assert compiled == "False" and path.endswith("analyser.py") and path.startswith(str(tmp_path))
