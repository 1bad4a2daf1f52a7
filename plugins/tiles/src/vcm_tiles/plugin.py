"""vcm-tiles' hook implementations."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    from vcm_core.cli_command import Command


@hookimpl
def vcm_cli_commands() -> Sequence[Command]:
    from vcm_tiles.cli import COMMAND

    return [COMMAND]
