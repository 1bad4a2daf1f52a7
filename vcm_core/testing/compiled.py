"""Contract suite for plugins whose hot modules mypyc compiles (see :mod:`vcm_core.compiled`).

Subclass it in the plugin's tests::

    class TestCompiled(CompiledContract):
        package = "vcm_myplugin"
        stale_module = "kernel"
        probe = "result = [kernel_function(x) for x in data]"
        probe_input = [1, 2, 3]
"""

from __future__ import annotations

import importlib
import json
import os
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any, ClassVar

import pytest

from vcm_core.compiled import PURE_ENV, has_build


class CompiledContract:
    """The build and the plain Python give the same results, and a stale build never runs."""

    #: the package whose ``COMPILED`` modules are checked
    package: ClassVar[str]
    #: a module of ``COMPILED`` that the stale-build test makes newer than its build
    stale_module: ClassVar[str]
    #: Python that sets ``result`` (JSON-able) from ``data`` (``probe_input``), with the
    #: package's modules imported as it imports them
    probe: ClassVar[str]
    probe_input: ClassVar[Any] = None

    def _probe(self, **env: str) -> dict:
        code = "\n".join(["import importlib, json, sys", "data = json.load(sys.stdin)", textwrap.dedent(self.probe),
                          f"print(json.dumps({{'compiled': importlib.import_module({self.package!r}).compiled(), "
                          "'result': result}, sort_keys=True))"])
        done = subprocess.run([sys.executable, "-c", code], input=json.dumps(self.probe_input), capture_output=True,
                              text=True, env={**os.environ, **env}, timeout=300, check=False)
        assert done.returncode == 0, done.stderr[-3000:]
        return json.loads(done.stdout.splitlines()[-1])

    def test_compiled_and_plain_python_agree(self):
        package = importlib.import_module(self.package)
        if not has_build(self.package, package.COMPILED):
            pytest.skip(f"{self.package} was installed without its compiled modules: nothing to compare "
                        "the plain Python with (pip install -e the plugin's folder builds them)")
        default = self._probe(**{PURE_ENV: "0"})
        if not default["compiled"]:
            pytest.skip(f"{self.package}'s build is older than its sources, so it does not run: rebuild it "
                        "(pip install -e the plugin's folder) to compare it")
        plain = self._probe(**{PURE_ENV: "1"})
        assert plain["compiled"] is False
        assert default["result"] == plain["result"]

    def test_a_stale_build_runs_the_source(self, tmp_path: Path):
        package = importlib.import_module(self.package)
        if not has_build(self.package, package.COMPILED):
            pytest.skip(f"{self.package} was installed without its compiled modules")
        # A copy of the package whose module is newer than its build: the import warns and
        # runs the source. mypyc's shared library sits in the package or beside it.
        src = Path(package.__file__).parent
        copy = tmp_path / src.name
        shutil.copytree(src, copy, ignore=shutil.ignore_patterns("__pycache__"))
        for shared in src.parent.glob("*__mypyc*"):
            shutil.copy2(shared, tmp_path / shared.name)
        later = time.time() + 5  # newer than the build even within its second
        os.utime(copy / f"{self.stale_module}.py", (later, later))
        done = subprocess.run(
            [sys.executable, "-W", "always", "-c",
             f"import {self.package} as p, {self.package}.{self.stale_module} as m; print(p.compiled(), m.__file__)"],
            capture_output=True, text=True, timeout=120, check=True,
            env={**os.environ, "PYTHONPATH": str(tmp_path), PURE_ENV: "0"})
        assert f"older than their sources ({self.stale_module})" in done.stderr
        compiled, path = done.stdout.split()
        assert compiled == "False" and path.endswith(f"{self.stale_module}.py") and path.startswith(str(tmp_path))
