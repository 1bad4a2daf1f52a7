"""vcm-polygon-reductor's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    from vcm_core.components import Exporter, Reducer


@hookimpl
def vcm_reducers() -> Sequence[type[Reducer]]:
    from vcm_polygon_reductor.lods import Lods

    return [Lods]


@hookimpl
def vcm_exporters() -> Sequence[type[Exporter]]:
    from vcm_polygon_reductor.sidecar import SidecarExporter

    return [SidecarExporter]
