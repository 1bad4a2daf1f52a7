"""Build hook: compile the package's hot modules with mypyc (the mypy project's compiler
for typed Python), unless ``VCM_PURE=1`` is set at install time.

The compiled modules are the same source, so behaviour is the same (the tests run both
ways). Which modules is the package's ``COMPILED`` tuple, read here rather than kept in a
copy; vcm_core.compiled loads them. Everything else is in pyproject.toml. Each compiled
plugin carries this file, since each is built on its own.
"""

import ast
import os
from pathlib import Path

from setuptools import setup

(PACKAGE,) = (p for p in Path(__file__).with_name("src").iterdir() if (p / "__init__.py").exists())
_INIT = ast.parse((PACKAGE / "__init__.py").read_text())
COMPILED = next(ast.literal_eval(node.value) for node in _INIT.body
                if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", None) == "COMPILED")

ext_modules = []
if os.environ.get("VCM_PURE") != "1":
    from mypyc.build import mypycify

    ext_modules = mypycify([f"src/{PACKAGE.name}/{name}.py" for name in COMPILED] + ["--ignore-missing-imports"],
                           opt_level="3")
setup(ext_modules=ext_modules)
