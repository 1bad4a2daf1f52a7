"""vcm-terrain: the ground the city stands on, from a DEM or from procedural hills."""

__version__ = "0.1.0"

#: Modules compiled by numba at first use (and cached): type-checked by scripts/typecheck.py,
#: and tested against their plain Python (``NUMBA_DISABLE_JIT=1``).
JIT = ("delatin",)
