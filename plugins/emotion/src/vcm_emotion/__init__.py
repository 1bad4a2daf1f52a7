"""vcm-emotion: emotions, intensity and mood from chat text, by explainable rules."""

__version__ = "0.1.0"
