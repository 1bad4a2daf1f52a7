"""vcm-gis's hook implementations (each imports what it needs when called)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    from vcm_core.cli_command import Command
    from vcm_core.components import SceneGenerator
    from vcm_core.geo import GeoPoint
    from vcm_core.recipe.model import LocationQuery


@hookimpl
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    from vcm_gis.buildings import Buildings

    return [Buildings]


@hookimpl
def vcm_geocode(query: LocationQuery) -> GeoPoint | None:
    """Postcodes: from a Code-Point Open zip, else from the recipe's GIS sources."""
    from vcm_core.errors import InputError, LocationError
    from vcm_gis.postcodes import lookup_codepoint, lookup_in_source
    from vcm_gis.readers import source_kind

    if query.postcode is None:
        return None
    if query.gazetteer is not None:
        return lookup_codepoint(query.gazetteer, query.postcode)
    sources = []
    for source in query.sources:
        try:
            source_kind(source)
        except InputError:  # not a GIS file (a texture, a join table)
            continue
        sources.append(source)
    if not sources:
        return None
    error = None
    for source in sources:
        try:
            return lookup_in_source(source, query.postcode)
        except LocationError as exc:
            error = exc
    raise error


@hookimpl
def vcm_cli_commands() -> Sequence[Command]:
    from vcm_gis.sample import COMMAND

    return [COMMAND]
