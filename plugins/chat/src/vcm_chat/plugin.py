"""vcm-chat's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence

from vcm_core.cli_command import Command
from vcm_core.components import SceneGenerator
from vcm_core.plugin import hookimpl


@hookimpl
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    from vcm_chat.rooms import Rooms

    return [Rooms]


@hookimpl
def vcm_cli_commands() -> Sequence[Command]:
    from vcm_chat.cli import COMMAND

    return [COMMAND]
