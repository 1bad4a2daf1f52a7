"""vcm-face's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence

from vcm_core.cli_command import Command
from vcm_core.components import SceneGenerator
from vcm_core.plugin import hookimpl
from vcm_face.component import Heads


@hookimpl
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    return [Heads]


@hookimpl
def vcm_cli_commands() -> Sequence[Command]:
    from vcm_face.cli import COMMAND

    return [COMMAND]
