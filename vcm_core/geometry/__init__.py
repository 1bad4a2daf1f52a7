"""Geometry helpers shared by generator plugins (footprint extrusion, ring checks)."""
