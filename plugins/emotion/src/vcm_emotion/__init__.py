"""vcm-emotion: emotions, intensity and mood from chat text, by explainable rules.

The analyser's hot modules are compiled by mypyc when the package is installed (see
``setup.py``). The compiled modules are used only when they are newer than their sources:
an edit to a source after the build (in an editable install) or ``VCM_EMOTION_PURE=1``
runs the plain Python instead, and the first says so, so a stale build never runs.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import os
import sys
import warnings
from pathlib import Path

__version__ = "0.1.0"

#: The modules setup.py compiles; they are loaded all compiled or all from source,
#: since compiled modules call each other directly.
COMPILED = ("text", "words", "lexicon", "analyser")
_HERE = Path(__file__).resolve().parent


def _built(name: str) -> Path | None:
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = _HERE / f"{name}{suffix}"
        if path.exists():
            return path
    return None


class _FromSource(importlib.abc.MetaPathFinder):
    """Loads the compiled modules' sources instead of the compiled files."""

    def find_spec(self, fullname, path=None, target=None):
        package, _, name = fullname.rpartition(".")
        if package != __name__ or name not in COMPILED:
            return None
        return importlib.util.spec_from_file_location(fullname, _HERE / f"{name}.py")


def compiled() -> bool:
    """Whether the analyser runs compiled (False: plain Python)."""
    return not any(isinstance(f, _FromSource) for f in sys.meta_path) and _built("analyser") is not None


def _choose() -> None:
    built = {name: _built(name) for name in COMPILED}
    if not any(built.values()) or os.environ.get("VCM_EMOTION_PURE") == "1":
        if any(built.values()):
            sys.meta_path.insert(0, _FromSource())
        return
    stale = [name for name, path in built.items()
             if path is None or (_HERE / f"{name}.py").stat().st_mtime > path.stat().st_mtime]
    if stale:
        warnings.warn(f"vcm_emotion: compiled modules older than their sources ({', '.join(stale)}); running "
                      "the plain Python (rebuild with: pip install -e plugins/emotion)", RuntimeWarning, stacklevel=2)
        sys.meta_path.insert(0, _FromSource())


_choose()
