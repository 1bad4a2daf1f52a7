"""Build hook: compile the analyser's hot modules with mypyc (the mypy project's compiler
for typed Python), unless ``VCM_EMOTION_PURE=1`` is set at install time.

The compiled modules are the same source, so behaviour is the same (the tests run both
ways); they make the analyser about twice as fast. Everything else is in pyproject.toml.
"""

import ast
import os
from pathlib import Path

from setuptools import setup

# The module list lives in the package (vcm_emotion.COMPILED), which loads them all
# compiled or all from source; read it from there rather than keep a copy.
_INIT = ast.parse(Path(__file__).with_name("src").joinpath("vcm_emotion", "__init__.py").read_text())
COMPILED = next(ast.literal_eval(node.value) for node in _INIT.body
                if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", None) == "COMPILED")

ext_modules = []
if os.environ.get("VCM_EMOTION_PURE") != "1":
    from mypyc.build import mypycify

    ext_modules = mypycify([f"src/vcm_emotion/{name}.py" for name in COMPILED] + ["--ignore-missing-imports"],
                           opt_level="3")
setup(ext_modules=ext_modules)
