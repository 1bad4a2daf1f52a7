"""Hook specifications: the whole contract between the core and its plugins.

``docs/hooks.md`` is generated from these docstrings (``python -m vcm_core.reference``;
a test fails when it is stale), and each hook has a test named ``test_hook_<name>``
(checked by a meta-test). Docstrings are Markdown: they are printed as they stand.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookspec

if TYPE_CHECKING:
    import pluggy

    from vcm_core.cli_command import Command
    from vcm_core.components import Exporter, Reducer, SceneGenerator, Shader, TextAnalyser
    from vcm_core.geo import GeoPoint
    from vcm_core.recipe.model import LocationQuery


@hookspec
def vcm_scene_generators() -> Sequence[type[SceneGenerator]]:
    """Return the scene generator classes this plugin provides.

    A scene generator is a recipe step that adds content (nodes, materials, lights)
    to the scene in its local east-north-up frame (metres): GIS import, terrain,
    trees, heads. `generate(scene, ctx)` sets `scene.frame` from its data when the
    recipe gave no location. `ctx.location` is the recipe's `scene.location` (to keep
    only what lies in its radius or box). Use `ctx.progress(total)` for long work,
    `ctx.count(key)` for the run report (e.g. `skipped.self_intersection`) and
    `ctx.warn(text)` for warnings. A classmethod `check(options)` may return
    problems only the component can see (a source of the wrong format), reported
    at validation with the recipe's file:line. Not firstresult: the lists of every
    plugin are collected; component names must be unique across plugins.
    Contract: `GeneratorContract`.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_shaders() -> Sequence[type[Shader]]:
    """Return the shader classes this plugin provides.

    A shader is a recipe step that changes how nodes look, through geometry and
    materials that survive export (outlines as meshes, hatching as textures), not
    only in renders. `shade(scene, ctx)` must keep every node. Not firstresult.
    Contract: `ShaderContract`.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_reducers() -> Sequence[type[Reducer]]:
    """Return the mesh reducer classes this plugin provides.

    A reducer is a recipe step that lowers polygon counts of scene nodes.
    `reduce_primitive(primitive, target_faces)` reduces one mesh; `reduce(scene, ctx)`
    is the step, and may keep the coarser meshes as a node's `lods` (exported with
    `MSFT_lod`) and binary data such as a progressive record in `node.attachments`
    (exported as a named bufferView that the node's extras point to). Not
    firstresult. Contract: `ReducerContract`.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_text_analysers() -> Sequence[type[TextAnalyser]]:
    """Return the text analyser classes this plugin provides.

    `analyse(text, speaker)` returns a JSON-ready mapping with at least `text`,
    `emotion` (one of happy, sad, anger, fear, disgust, surprise, or `None`),
    `intensity` (0-3), `sentences` and `mood`: the markup a face keyframer reads.
    Text analysers are not recipe steps. Not firstresult.
    Contract: `TextAnalyserContract`.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_exporters() -> Sequence[type[Exporter]]:
    """Return the exporter classes this plugin provides.

    An exporter writes a scene to the file format named in a recipe's
    `outputs[].format`. `write(scene, path, ctx)` writes the whole file to `path`, a
    temporary name that the runner renames only when every output succeeded; the
    runner has checked, before the first step, that every destination can be
    written. The same scene must give the same bytes. Not firstresult; formats must
    be unique across plugins. Contract: `ExporterContract`.

    .. versionadded:: 0.1
    """


@hookspec(firstresult=True)
def vcm_geocode(query: LocationQuery) -> GeoPoint | None:
    """Resolve a recipe's place name (for example a postcode) to a point on Earth.

    Return a `vcm_core.geo.GeoPoint` (WGS 84), or `None` when this plugin cannot
    answer this kind of query, so that the next plugin is asked. A plugin that can
    answer but finds the place unknown raises `vcm_core.errors.LocationError` naming
    the nearest valid names. The query is `scene.location` as written, with
    `query.sources`: the input files the recipe's steps name, so a plugin can search
    the scene's own data (vcm-gis looks for `addr:postcode` tags there); a hook sees
    nothing else of the recipe. **firstresult**: the first non-`None` answer wins.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_cli_commands() -> Sequence[Command]:
    """Return the sub-commands this plugin adds to the `vcm` command line.

    Return `vcm_core.cli_command.Command(name, help, configure, run)` objects; each
    becomes `vcm NAME`. `configure(parser)` adds arguments to an argparse parser,
    `run(args)` returns the exit status. Raise a `vcm_core.errors.VcmError` for an
    error the user should read without a traceback. The core's own `plugins`,
    `describe`, `validate` and `run` come through this hook. Not firstresult: every
    plugin's commands are collected; names must be unique across plugins.
    Contract: `CommandContract`.

    .. versionadded:: 0.1
    """


@hookspec
def vcm_configure(pluginmanager: pluggy.PluginManager) -> None:
    """Called once every plugin is loaded, before any component is collected.

    A plugin that defines hooks of its own for other plugins adds their specifications
    here (`pluginmanager.add_hookspecs(module)`, as pytest plugins do in
    `pytest_addhooks`) and gathers what the other plugins give through them, with
    `vcm_core.plugin.manager.Hooks(pluginmanager).collect(name)`. vcm-building-creator
    adds `vcm_roof_shapes` this way. A plugin implementing a hook that another plugin
    defines marks its implementation `hookimpl(optionalhook=True)`, since the
    specification arrives only now. Each plugin is called on its own; one that raises
    is left out. Not firstresult.

    .. versionadded:: 0.2
    """
