"""vcm-gis: buildings from GIS sources, extruded at their real positions and heights."""

__version__ = "0.1.0"
