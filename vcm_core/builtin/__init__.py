"""The core's own plugin: glTF and PNG exporters and the base commands.

It is registered through the ``vcm`` entry-point group like any other plugin.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    from vcm_core.cli_command import Command
    from vcm_core.components import Exporter


@hookimpl
def vcm_exporters() -> Sequence[type[Exporter]]:
    from vcm_core.builtin.exporters import GeoJsonExporter, GlbExporter, GltfExporter, PngExporter

    return [GlbExporter, GltfExporter, PngExporter, GeoJsonExporter]


@hookimpl
def vcm_cli_commands() -> Sequence[Command]:
    from vcm_core.builtin.commands import COMMANDS

    return COMMANDS
