"""vcm-building-creator: roofs, floors and materials on any footprint.

The roof pipeline's hot modules are compiled by mypyc when the package is installed
(see ``setup.py`` and :mod:`vcm_core.compiled`): a stale build never runs, and
``VCM_PURE=1`` runs the plain Python.
"""

from __future__ import annotations

from vcm_core import compiled as _compiled

__version__ = "0.1.0"

#: The modules setup.py compiles; they are loaded all compiled or all from source,
#: since compiled modules call each other directly.
COMPILED = ("kernel", "speed", "skeleton", "shapes", "solid")


def compiled() -> bool:
    """Whether the roof pipeline runs compiled (False: plain Python)."""
    return _compiled.compiled(__name__, COMPILED)


_compiled.choose(__name__, COMPILED)
