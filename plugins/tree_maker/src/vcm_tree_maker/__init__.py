"""vcm-tree-maker: billboard trees from a library of species, placed and instanced."""

__version__ = "0.1.0"
