"""First-party plugin packages, so an unknown component can say what to install.

Keyed by component namespace: (distribution name, what to pass to pip from the
repository root). Add a line when a plugin package lands.
"""

FIRST_PARTY: dict[str, tuple[str, str]] = {
    "core": ("vcm-core", "."),
    "gis": ("vcm-gis", "./plugins/gis"),
    "emotion": ("vcm-emotion", "./plugins/emotion"),
    "building_creator": ("vcm-building-creator", "./plugins/building_creator"),
    "face": ("vcm-face", "./plugins/face"),
    "chat": ("vcm-chat", "./plugins/chat"),
    "polygon_reductor": ("vcm-polygon-reductor", "./plugins/polygon_reductor"),
    "terrain": ("vcm-terrain", "./plugins/terrain"),
    "tree_maker": ("vcm-tree-maker", "./plugins/tree_maker"),
    "environment": ("vcm-environment", "./plugins/environment"),
    "city_shader": ("vcm-city-shader", "./plugins/city_shader"),
    "aerial": ("vcm-aerial", "./plugins/aerial"),
    "tiles": ("vcm-tiles", "./plugins/tiles"),
}
