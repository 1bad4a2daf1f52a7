"""vcm-polygon-reductor: progressive, reversible levels of detail by half-edge collapse.

The collapse loop (:mod:`vcm_polygon_reductor.collapse`, with its weights and
tolerances in :mod:`vcm_polygon_reductor.kernel`) is compiled by mypyc when the
package is installed (see ``setup.py`` and :mod:`vcm_core.compiled`): a stale build
never runs, and ``VCM_PURE=1`` runs the plain Python.
"""

from __future__ import annotations

from vcm_core import compiled as _compiled

__version__ = "0.1.0"

#: The modules setup.py compiles; loaded all compiled or all from source.
COMPILED = ("kernel", "collapse")


def compiled() -> bool:
    """Whether the collapse loop runs compiled (False: plain Python)."""
    return _compiled.compiled(__name__, COMPILED)


_compiled.choose(__name__, COMPILED)
