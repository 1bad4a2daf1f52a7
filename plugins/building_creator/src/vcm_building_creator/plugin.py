"""vcm-building-creator's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence

from vcm_building_creator.component import Roofs
from vcm_core.components import SceneGenerator
from vcm_core.plugin import hookimpl


@hookimpl
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    return [Roofs]
