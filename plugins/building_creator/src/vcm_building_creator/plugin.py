"""vcm-building-creator's hook implementations (each imports what it needs when called, so
that ``vcm`` starts without loading the roof pipeline)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    import pluggy

    from vcm_core.components import SceneGenerator


@hookimpl
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    from vcm_building_creator.component import Roofs

    return [Roofs]


@hookimpl
def vcm_configure(pluginmanager: pluggy.PluginManager) -> None:
    """Add the ``vcm_roof_shapes`` hook and register the shapes other plugins give through it."""
    from vcm_building_creator import hookspecs, roofs
    from vcm_core.plugin.manager import Hooks

    caller = getattr(pluginmanager.hook, "vcm_roof_shapes", None)
    if caller is None or not caller.has_spec():
        pluginmanager.add_hookspecs(hookspecs)
    roofs.gather(Hooks(pluginmanager))
