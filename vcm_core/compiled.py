"""Plugins whose hot modules mypyc compiles at install: run the build, or the source.

mypyc (the mypy project's compiler for typed Python) turns a plugin's typed modules
into C extensions beside their sources. A plugin names them in its package's
``COMPILED`` tuple, which its ``setup.py`` reads, and calls :func:`choose` at the top of
its ``__init__``. The build is used only when every compiled module is newer than its
source: after an edit (in an editable install) the plain Python runs, with a warning,
so a stale build never runs; ``VCM_PURE=1`` at install or run time keeps the plain
Python for every plugin. It is all or none, since compiled modules call each other
directly.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import os
import sys
import warnings
from pathlib import Path

#: Set to 1 (at install or at run time) to run every plugin's plain Python.
PURE_ENV = "VCM_PURE"


def _built(here: Path, name: str) -> Path | None:
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = here / f"{name}{suffix}"
        if path.exists():
            return path
    return None


class _FromSource:
    """Loads a package's compiled modules from their sources instead of their builds (a
    meta path finder: ``find_spec`` is all the import system asks of one; subclassing
    ``importlib.abc.MetaPathFinder`` would import ``importlib.resources`` at every start-up)."""

    def __init__(self, package: str, here: Path, modules: tuple[str, ...]) -> None:
        self.package, self.here, self.modules = package, here, modules

    def find_spec(self, fullname, path=None, target=None):
        package, _, name = fullname.rpartition(".")
        if package != self.package or name not in self.modules:
            return None
        return importlib.util.spec_from_file_location(fullname, self.here / f"{name}.py")


def _here(package: str) -> Path:
    return Path(str(sys.modules[package].__file__)).resolve().parent


def choose(package: str, modules: tuple[str, ...]) -> None:
    """Make ``package``'s ``modules`` load from their build, or from source where the build
    is missing, stale or refused (:data:`PURE_ENV`). Call it from the package's ``__init__``."""
    here = _here(package)
    built = {name: _built(here, name) for name in modules}
    if not any(built.values()) or os.environ.get(PURE_ENV) == "1":
        if any(built.values()):
            sys.meta_path.insert(0, _FromSource(package, here, modules))
        return
    stale = [name for name, path in built.items()
             if path is None or (here / f"{name}.py").stat().st_mtime > path.stat().st_mtime]
    if stale:
        warnings.warn(f"{package}: compiled modules older than their sources ({', '.join(stale)}); running the "
                      f"plain Python (rebuild with: pip install -e <the plugin's folder>)", RuntimeWarning,
                      stacklevel=3)
        sys.meta_path.insert(0, _FromSource(package, here, modules))


def has_build(package: str, modules: tuple[str, ...]) -> bool:
    """Whether every one of ``package``'s ``modules`` was compiled (used or not)."""
    here = _here(package)
    return all(_built(here, name) is not None for name in modules)


def compiled(package: str, modules: tuple[str, ...]) -> bool:
    """Whether ``package`` runs its compiled modules (False: its plain Python)."""
    if any(isinstance(f, _FromSource) and f.package == package for f in sys.meta_path):
        return False
    return has_build(package, modules)
