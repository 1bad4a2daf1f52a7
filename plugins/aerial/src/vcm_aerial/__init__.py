"""vcm-aerial: rooftops detected in aerial images, heights from their shadows (after Lin & Nevatia)."""

__version__ = "0.1.0"
