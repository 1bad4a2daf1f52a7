"""vcm-face: 3D heads whose faces follow what their users type."""

__version__ = "0.1.0"
