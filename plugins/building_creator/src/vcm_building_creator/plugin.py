"""vcm-building-creator's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence

import pluggy

from vcm_building_creator import hookspecs, roofs
from vcm_building_creator.component import Roofs
from vcm_core.components import SceneGenerator
from vcm_core.plugin import hookimpl
from vcm_core.plugin.manager import Hooks


@hookimpl
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    return [Roofs]


@hookimpl
def vcm_configure(pluginmanager: pluggy.PluginManager) -> None:
    """Add the ``vcm_roof_shapes`` hook and register the shapes other plugins give through it."""
    caller = getattr(pluginmanager.hook, "vcm_roof_shapes", None)
    if caller is None or not caller.has_spec():
        pluginmanager.add_hookspecs(hookspecs)
    roofs.gather(Hooks(pluginmanager))
