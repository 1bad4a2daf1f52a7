"""vcm-tiles: a region built tile by tile on Dask, written as 3D Tiles 1.1."""
