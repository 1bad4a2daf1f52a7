"""Hook specifications: the whole contract between the core and its plugins.

Each hook is documented under a heading of the same name in ``docs/hooks.md``, and
each has a test named ``test_hook_<name>`` (both are checked by a meta-test).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookspec

if TYPE_CHECKING:
    from vcm_core.cli_command import Command
    from vcm_core.components import Exporter, Reducer, SceneGenerator, Shader, TextAnalyser
    from vcm_core.geo import GeoPoint
    from vcm_core.recipe.model import LocationQuery


@hookspec
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    """Return the scene generator classes this plugin provides.

    A scene generator is a recipe step that adds content (nodes, materials, lights)
    to the scene: GIS import, terrain, trees, heads. Not firstresult: the lists of
    every plugin are collected; component names must be unique across plugins.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_shaders() -> Sequence[type[Shader]]:
    """Return the shader classes this plugin provides.

    A shader is a recipe step that changes the look of existing nodes, as geometry
    and materials that survive export (not only in renders). Not firstresult.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_reducers() -> Sequence[type[Reducer]]:
    """Return the mesh reducer classes this plugin provides.

    A reducer is a recipe step that lowers polygon counts of scene nodes, and may
    record the results as level-of-detail chains. Not firstresult.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_text_analysers() -> Sequence[type[TextAnalyser]]:
    """Return the text analyser classes this plugin provides.

    A text analyser turns a message into an emotion markup (sentences, emotion,
    intensity, mood) that drives a head. Not firstresult.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_exporters() -> Sequence[type[Exporter]]:
    """Return the exporter classes this plugin provides.

    An exporter writes a scene to one file format named in a recipe's
    ``outputs[].format``. Not firstresult; formats must be unique across plugins.

    .. versionadded:: 0.1
    """


@hookspec(firstresult=True)
def vcm_geocode(query: LocationQuery) -> GeoPoint | None:
    """Resolve a recipe's place name (for example a postcode) to a point on Earth.

    Return a :class:`~vcm_core.geo.GeoPoint`, or ``None`` when this plugin cannot
    answer the query. firstresult: the first non-``None`` answer wins. A plugin that
    can answer but finds the place unknown raises
    :class:`~vcm_core.errors.LocationError` with the nearest valid names.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_cli_commands() -> Sequence[Command]:
    """Return the sub-commands this plugin adds to the ``vcm`` command line.

    Not firstresult: every plugin's commands are collected; names must be unique.

    .. versionadded:: 0.1
    """
