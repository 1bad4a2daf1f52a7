"""vcm-terrain: the ground the city stands on, from a DEM or from procedural hills."""

__version__ = "0.1.0"
