"""Build hook: compile the analyser's hot modules with mypyc (the mypy project's compiler
for typed Python), unless ``VCM_EMOTION_PURE=1`` is set at install time.

The compiled modules are the same source, so behaviour is the same (the tests run both
ways); they make the analyser about 1.7 times as fast. Everything else is in pyproject.toml.
"""

import os

from setuptools import setup

COMPILED = ("text", "words", "lexicon", "analyser")  # keep in step with vcm_emotion.COMPILED

ext_modules = []
if os.environ.get("VCM_EMOTION_PURE") != "1":
    from mypyc.build import mypycify

    ext_modules = mypycify([f"src/vcm_emotion/{name}.py" for name in COMPILED] + ["--ignore-missing-imports"],
                           opt_level="3")
setup(ext_modules=ext_modules)
