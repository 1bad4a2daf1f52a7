"""vcm-emotion's hook implementations (each imports what it needs when called)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    from vcm_core.cli_command import Command
    from vcm_core.components import TextAnalyser


@hookimpl
def vcm_text_analysers() -> Sequence[type[TextAnalyser]]:
    from vcm_emotion.component import RulesAnalyser

    return [RulesAnalyser]


@hookimpl
def vcm_cli_commands() -> Sequence[Command]:
    from vcm_emotion.cli import COMMAND

    return [COMMAND]
