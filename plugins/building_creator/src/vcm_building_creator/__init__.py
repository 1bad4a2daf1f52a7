"""vcm-building-creator: roofs, floors and materials on any footprint."""

__version__ = "0.1.0"
