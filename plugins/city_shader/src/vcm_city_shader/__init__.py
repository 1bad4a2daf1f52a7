"""vcm-city-shader: non-photorealistic styles baked into geometry and materials."""

__version__ = "0.1.0"
