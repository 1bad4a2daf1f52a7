"""vcm core: plugin registry, geo-referenced scene model, YAML recipes and exporters."""

__version__ = "0.1.0"

__all__ = ["__version__"]
