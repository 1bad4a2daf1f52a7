"""vcm-aerial's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    from vcm_core.cli_command import Command
    from vcm_core.components import Exporter, SceneGenerator


@hookimpl
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    from vcm_aerial.rooftops import Rooftops

    return [Rooftops]


@hookimpl
def vcm_exporters() -> Sequence[type[Exporter]]:
    from vcm_aerial.debug import DebugExporter

    return [DebugExporter]


@hookimpl
def vcm_cli_commands() -> Sequence[Command]:
    from vcm_aerial.cli import COMMAND

    return [COMMAND]
