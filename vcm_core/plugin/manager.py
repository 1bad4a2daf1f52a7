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
from vcm_core.plugin.entry_points import EntryPoint, entry_points

if TYPE_CHECKING:
    import importlib.metadata

    from vcm_core.geo import GeoPoint
    from vcm_core.recipe.model import LocationQuery


@dataclass(frozen=True)
class BrokenPlugin:
    """A plugin left out because it failed: at import, in a hook, or against the contract."""

    name: str
    error: str
    #: what failed: ``"import"``, a hook's name, or ``"contract"``
    stage: str
    distribution: str | None = None
    version: str | None = None

    def __str__(self) -> str:
        dist = f" ({self.distribution} {self.version})" if self.distribution else ""
        stage = "failed to load" if self.stage == "import" else (
            "broke the plugin contract" if self.stage == "contract" else f"failed in {self.stage}")
        return f"plugin {self.name!r}{dist} {stage} and is left out: {self.error}"


class VcmPluginManager(pluggy.PluginManager):
    """pluggy's manager, keeping a record of the entry-point plugins that failed to load.

    One broken plugin must not take every ``vcm`` command down with it (pytest and
    datasette work the same way): it is left out, named in :attr:`broken`, and
    ``vcm plugins`` shows it with its error.
    """

    def __init__(self) -> None:
        super().__init__(NAME)
        self.broken: dict[str, BrokenPlugin] = {}
        #: Entry-point plugin name -> the distribution that installed it.
        self.entry_point_dists: dict[str, Any] = {}

    def load_entry_point(self, ep: EntryPoint | importlib.metadata.EntryPoint) -> None:
        """Import and register one entry point, as ``load_setuptools_entrypoints`` does for
        each, without scanning every installed distribution again per plugin: with a hundred
        distributions installed, those scans would be most of a short command's start-up."""
        if self.has_plugin(ep.name) or self.is_blocked(ep.name):
            return
        plugin = ep.load()
        self.register(plugin, name=ep.name)
        if ep.dist is not None:
            self.entry_point_dists[ep.name] = ep.dist


def describe_exception(exc: BaseException) -> str:
    """``Type: message`` with the innermost frame of the plugin's own code, on one line."""
    tb = exc.__traceback__
    where = ""
    while tb is not None:
        frame = tb.tb_frame
        if "importlib" not in frame.f_code.co_filename and "pluggy" not in frame.f_code.co_filename:
            where = f" (at {frame.f_code.co_filename}:{tb.tb_lineno})"
        tb = tb.tb_next
    message = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {message}{where}"


def _entry_points() -> list[EntryPoint | importlib.metadata.EntryPoint]:
    seen: dict[str, EntryPoint | importlib.metadata.EntryPoint] = {}
    for ep in entry_points(ENTRY_POINT_GROUP):
        seen.setdefault(ep.name, ep)
    return [seen[name] for name in sorted(seen)]


def get_plugin_manager(*, entry_points: bool = True, plugins: Iterable[tuple[str, object]] = (),
                       only: Sequence[str] | None = None) -> VcmPluginManager:
    """A manager with the hook specs, every installed plugin, and ``plugins`` (name, module).

    ``only`` keeps just the entry-point plugins of those names (tests use it). An
    entry-point plugin that raises at import, or whose hooks pluggy refuses, is left
    out and recorded in ``pm.broken``; the ``plugins`` given here are a caller's own
    and their errors are raised.
    """
    pm = VcmPluginManager()
    pm.add_hookspecs(spec)
    if entry_points:
        for ep in _entry_points():
            if only is not None and ep.name not in only:
                continue
            try:
                pm.load_entry_point(ep)
                pm.check_pending()
            except Exception as exc:  # noqa: BLE001 - any error in a plugin's import leaves it out
                plugin = pm.get_plugin(ep.name)
                if plugin is not None:
                    pm.unregister(plugin)
                dist = ep.dist
                pm.broken[ep.name] = BrokenPlugin(
                    ep.name, describe_exception(exc), "import",
                    dist.metadata["name"] if dist is not None else None,
                    dist.version if dist is not None else None)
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
    """Typed access to ``pm.hook``; each call returns results with their plugin name.

    The collecting hooks (components and commands) are called once per plugin, through
    ``pm.subset_hook_caller`` (so pluggy's tracing and call monitoring see each call),
    rather than once for all: each result must carry the name of the plugin that gave
    it, for name clashes and ``vcm plugins``, and a plugin whose hook raises is left
    out alone (:attr:`broken`) instead of failing every command. Plugins are asked in
    registration order, so listings read in install order.
    """

    def __init__(self, pm: pluggy.PluginManager) -> None:
        pm.check_pending()
        self.pm = pm
        # the manager's own record where it keeps one, so that every facade over it agrees
        self.broken: dict[str, BrokenPlugin] = pm.broken if isinstance(pm, VcmPluginManager) else {}

    def configure(self) -> None:
        """Call ``vcm_configure`` of each plugin on its own; one that raises is left out."""
        impls = self.pm.hook.vcm_configure.get_hookimpls()
        plugins = [impl.plugin for impl in impls]
        for impl in impls:
            if impl.plugin_name in self.broken:
                continue
            caller = self.pm.subset_hook_caller("vcm_configure", [p for p in plugins if p is not impl.plugin])
            try:
                caller(pluginmanager=self.pm)
            except Exception as exc:  # noqa: BLE001 - a plugin's failure leaves that plugin out
                self.set_aside(impl.plugin_name, describe_exception(exc), "vcm_configure")

    def collect(self, hook_name: str) -> list[Provided]:
        """Every plugin's results of one collecting hook, each with its plugin's name."""
        impls = getattr(self.pm.hook, hook_name).get_hookimpls()
        plugins = [impl.plugin for impl in impls]
        out: list[Provided] = []
        for impl in impls:
            if impl.plugin_name in self.broken:
                continue
            caller = self.pm.subset_hook_caller(hook_name, [p for p in plugins if p is not impl.plugin])
            try:
                results = caller()
            except Exception as exc:  # noqa: BLE001 - a plugin's failure leaves that plugin out
                self.set_aside(impl.plugin_name, describe_exception(exc), hook_name)
                continue
            for result in results:
                out.extend(Provided(impl.plugin_name, value) for value in result or ())
        return out

    def set_aside(self, plugin_name: str, error: str, stage: str) -> None:
        """Leave a plugin out from here on: record why and unregister it."""
        dist = self.distributions().get(plugin_name)
        self.broken[plugin_name] = BrokenPlugin(plugin_name, error, stage, *(dist or (None, None)))
        plugin = self.pm.get_plugin(plugin_name)
        if plugin is not None:
            self.pm.unregister(plugin)

    def geocode(self, query: LocationQuery) -> GeoPoint | None:
        return self.pm.hook.vcm_geocode(query=query)

    def distributions(self) -> dict[str, tuple[str, str]]:
        """Plugin name -> (distribution name, version), for entry-point plugins."""
        out = {}
        dists = self.pm.entry_point_dists if isinstance(self.pm, VcmPluginManager) else {}
        for name, dist in dists.items():
            if self.pm.has_plugin(name):
                out[name] = (dist.metadata["name"], dist.version)
        for plugin, dist in self.pm.list_plugin_distinfo():  # plugins loaded by pluggy itself
            name = self.pm.get_name(plugin)
            if name is not None:
                out.setdefault(name, (dist.metadata["name"], dist.version))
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


