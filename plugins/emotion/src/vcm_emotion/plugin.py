"""vcm-emotion's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence

from vcm_core.cli_command import Command
from vcm_core.components import TextAnalyser
from vcm_core.plugin import hookimpl
from vcm_emotion.component import RulesAnalyser


@hookimpl
def vcm_text_analysers() -> Sequence[type[TextAnalyser]]:
    return [RulesAnalyser]


@hookimpl
def vcm_cli_commands() -> Sequence[Command]:
    from vcm_emotion.cli import COMMAND

    return [COMMAND]
