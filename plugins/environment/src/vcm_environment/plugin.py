"""vcm-environment's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    from vcm_core.components import Exporter, SceneGenerator


@hookimpl
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    from vcm_environment.sky import Sky

    return [Sky]


@hookimpl
def vcm_exporters() -> Sequence[type[Exporter]]:
    from vcm_environment.timelapse import GifExporter

    return [GifExporter]
