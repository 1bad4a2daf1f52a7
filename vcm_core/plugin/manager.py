"""The plugin manager and a typed facade over its hooks.

Built-in plugins (the core's exporters and commands, and every first-party plugin
package) are found through the same ``vcm`` entry-point group as third-party ones.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import pluggy

from vcm_core.plugin import ENTRY_POINT_GROUP, NAME, spec

if TYPE_CHECKING:
    from vcm_core.geo import GeoPoint
    from vcm_core.recipe.model import LocationQuery


def get_plugin_manager(*, entry_points: bool = True, plugins: Iterable[tuple[str, object]] = (),
                       only: Sequence[str] | None = None) -> pluggy.PluginManager:
    """A manager with the hook specs, every installed plugin, and ``plugins`` (name, module).

    ``only`` keeps just the entry-point plugins of those names (tests use it).
    """
    pm = pluggy.PluginManager(NAME)
    pm.add_hookspecs(spec)
    if entry_points:
        if only is None:
            pm.load_setuptools_entrypoints(ENTRY_POINT_GROUP)
        else:
            for name in only:
                pm.load_setuptools_entrypoints(ENTRY_POINT_GROUP, name=name)
    for name, plugin in plugins:
        pm.register(plugin, name=name)
    pm.check_pending()
    return pm


@dataclass(frozen=True)
class Provided:
    """One hook result with the plugin that returned it."""

    plugin: str
    value: Any


class Hooks:
    """Typed access to ``pm.hook``; each call returns results with their plugin name."""

    def __init__(self, pm: pluggy.PluginManager) -> None:
        pm.check_pending()
        self.pm = pm

    def _collect(self, hook_name: str) -> list[Provided]:
        caller = getattr(self.pm.hook, hook_name)
        out: list[Provided] = []
        # pluggy calls implementations last-registered first; keep registration order
        # instead, so listings and name clashes read in install order.
        for impl in caller.get_hookimpls():
            for value in impl.function() or ():
                out.append(Provided(impl.plugin_name, value))
        return out

    def scene_generators(self) -> list[Provided]:
        return self._collect("vcm_scene_generators")

    def shaders(self) -> list[Provided]:
        return self._collect("vcm_shaders")

    def reducers(self) -> list[Provided]:
        return self._collect("vcm_reducers")

    def text_analysers(self) -> list[Provided]:
        return self._collect("vcm_text_analysers")

    def exporters(self) -> list[Provided]:
        return self._collect("vcm_exporters")

    def cli_commands(self) -> list[Provided]:
        out: list[Provided] = []
        for impl in self.pm.hook.vcm_cli_commands.get_hookimpls():
            out.extend(Provided(impl.plugin_name, cmd) for cmd in impl.function() or ())
        return out

    def geocode(self, query: LocationQuery) -> GeoPoint | None:
        return self.pm.hook.vcm_geocode(query=query)

    def distributions(self) -> dict[str, tuple[str, str]]:
        """Plugin name -> (distribution name, version), for entry-point plugins."""
        out = {}
        for plugin, dist in self.pm.list_plugin_distinfo():
            name = self.pm.get_name(plugin)
            if name is not None:
                out[name] = (dist.metadata["name"], dist.version)
        return out

    def hook_names(self) -> dict[str, list[str]]:
        """Plugin name -> the hooks it implements."""
        out: dict[str, list[str]] = {}
        for name in hook_spec_names():
            for impl in getattr(self.pm.hook, name).get_hookimpls():
                out.setdefault(impl.plugin_name, []).append(name)
        return {k: sorted(v) for k, v in out.items()}


def hook_spec_names() -> list[str]:
    """Every hook the core specifies, in alphabetical order."""
    return sorted(n for n in dir(spec) if n.startswith("vcm_") and callable(getattr(spec, n)))


