"""Every component and command the installed plugins provide, by name."""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass

import pluggy

from vcm_core.catalogue import FIRST_PARTY
from vcm_core.components import KINDS, Component, Exporter
from vcm_core.errors import PluginError
from vcm_core.params import Schema
from vcm_core.plugin.manager import Hooks, get_plugin_manager

_NAME = re.compile(r"^[a-z][a-z0-9_]*\.[a-z][a-z0-9_]*$")


@dataclass(frozen=True)
class ComponentInfo:
    """A registered component and where it came from."""

    name: str
    kind: str
    cls: type[Component]
    plugin: str


class Registry:
    """Components of every kind, checked for well-formed, unique names."""

    def __init__(self, pm: pluggy.PluginManager | None = None) -> None:
        self.hooks = Hooks(pm if pm is not None else get_plugin_manager())
        self.components: dict[str, ComponentInfo] = {}
        self.formats: dict[str, ComponentInfo] = {}
        fetch = {
            "vcm_scene_generators": self.hooks.scene_generators,
            "vcm_shaders": self.hooks.shaders,
            "vcm_reducers": self.hooks.reducers,
            "vcm_text_analysers": self.hooks.text_analysers,
            "vcm_exporters": self.hooks.exporters,
        }
        for hook, get in fetch.items():
            kind = KINDS[hook]
            for provided in get():
                self._add(ComponentInfo(getattr(provided.value, "name", ""), kind, provided.value,
                                        provided.plugin), hook)
        self.commands = {}
        for provided in self.hooks.cli_commands():
            cmd = provided.value
            if cmd.name in self.commands:
                raise PluginError(f"command {cmd.name!r} is provided twice "
                                  f"({self.commands[cmd.name][0]} and {provided.plugin})")
            self.commands[cmd.name] = (provided.plugin, cmd)

    def _add(self, info: ComponentInfo, hook: str) -> None:
        cls = info.cls
        where = f"plugin {info.plugin!r} ({hook})"
        if not isinstance(cls, type) or not issubclass(cls, Component):
            raise PluginError(f"{where} returned {cls!r}, not a Component subclass")
        if cls.kind != info.kind:
            raise PluginError(f"{where}: {cls.__name__} is a {cls.kind or 'component'}, not a {info.kind}")
        if not _NAME.match(info.name):
            raise PluginError(f"{where}: component name {info.name!r} is not '<plugin>.<component>'")
        if not isinstance(cls.params, Schema):
            raise PluginError(f"{where}: {info.name}.params is not a Schema")
        if not (cls.__doc__ or "").strip():
            raise PluginError(f"{where}: {info.name} has no docstring")
        if info.name in self.components:
            other = self.components[info.name].plugin
            raise PluginError(f"component {info.name!r} is provided twice ({other} and {info.plugin})")
        self.components[info.name] = info
        if issubclass(cls, Exporter):
            if not cls.format:
                raise PluginError(f"{where}: exporter {info.name} has no format")
            if cls.format in self.formats:
                raise PluginError(f"output format {cls.format!r} is provided twice")
            self.formats[cls.format] = info

    def of_kind(self, *kinds: str) -> list[ComponentInfo]:
        return [c for c in self.components.values() if c.kind in kinds]

    def suggest(self, name: str, kinds: tuple[str, ...]) -> list[str]:
        """Hints for an unknown component name: close matches, and an install hint."""
        names = [c.name for c in self.of_kind(*kinds)]
        hints = []
        close = difflib.get_close_matches(name, names, n=3, cutoff=0.6)
        if close:
            hints.append(f"did you mean: {', '.join(close)}?")
        namespace = name.split(".", 1)[0]
        known = FIRST_PARTY.get(namespace)
        if known and namespace not in {c.name.split('.', 1)[0] for c in self.components.values()}:
            hints.append(f"'{namespace}.*' components come from the package {known[0]}, which is "
                         f"not installed: pip install {known[1]}")
        if not hints:
            hints.append(f"installed: {', '.join(sorted(names)) or '(none)'}; "
                         "see `vcm plugins` for what each plugin provides")
        return hints
