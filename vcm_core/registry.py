"""Every component and command the installed plugins provide, by name."""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import pluggy

from vcm_core.catalogue import FIRST_PARTY
from vcm_core.errors import PluginError
from vcm_core.plugin.manager import BrokenPlugin, Hooks, Provided, get_plugin_manager

if TYPE_CHECKING:
    from vcm_core.components import Component

_NAME = re.compile(r"^[a-z][a-z0-9_]*\.[a-z][a-z0-9_]*$")


@dataclass(frozen=True)
class ComponentInfo:
    """A registered component and where it came from."""

    name: str
    kind: str
    cls: type[Component]
    plugin: str


def _precedence(plugin: str) -> int:
    """0 for the core, 1 for the first-party plugins, 2 for the rest (a stable sort keeps their order)."""
    return 0 if plugin == "core" else 1 if plugin in FIRST_PARTY else 2


def command_table(offered: list[Provided], broken: dict[str, BrokenPlugin],
                  refuse: Callable[[str, str], None]) -> dict[str, tuple[str, Any]]:
    """Command name -> (plugin, command), from the collected ``vcm_cli_commands`` in order of
    precedence; a plugin offering a name already taken is refused."""
    commands: dict[str, tuple[str, Any]] = {}
    for provided in offered:
        if provided.plugin in broken:
            continue
        cmd = provided.value
        if cmd.name in commands:
            refuse(provided.plugin, f"command {cmd.name!r} is provided twice ({commands[cmd.name][0]} and "
                   f"{provided.plugin})")
            continue
        commands[cmd.name] = (provided.plugin, cmd)
    return commands


class Commands:
    """Only the installed plugins' commands: what ``vcm`` needs to read its command line.

    No component is collected, so a command's start-up imports only the plugins' hook
    modules and that command's own code (``vcm emotion analyse`` loads no geometry); the
    commands that need components build a :class:`Registry`.
    """

    def __init__(self, pm: pluggy.PluginManager | None = None) -> None:
        self.hooks = Hooks(pm if pm is not None else get_plugin_manager())
        offered = sorted(self.hooks.collect("vcm_cli_commands"), key=lambda p: _precedence(p.plugin))
        self.commands = command_table(offered, self.broken,
                                      lambda plugin, message: self.hooks.set_aside(plugin, message, "contract"))

    @property
    def broken(self) -> dict[str, BrokenPlugin]:
        return self.hooks.broken


class Registry:
    """Components of every kind, checked for well-formed, unique names.

    A plugin that breaks the contract (a malformed component, a name another plugin
    already gave) is left out whole and recorded in :attr:`broken`, with those that
    failed to import or raised in a hook, so the other plugins keep working; with
    ``strict`` (the test fixtures) the first such problem raises :class:`PluginError`.
    """

    def __init__(self, pm: pluggy.PluginManager | None = None, *, strict: bool = False) -> None:
        from vcm_core.components import KINDS  # not at import: Commands, for every command's start-up, needs none

        self.hooks = Hooks(pm if pm is not None else get_plugin_manager())
        self.strict = strict
        self.hooks.configure()
        self.components: dict[str, ComponentInfo] = {}
        self.formats: dict[str, ComponentInfo] = {}
        offered: dict[str, list[tuple[ComponentInfo, str]]] = {}
        for hook, kind in KINDS.items():
            for provided in self.hooks.collect(hook):
                info = ComponentInfo(getattr(provided.value, "name", ""), kind, provided.value, provided.plugin)
                offered.setdefault(provided.plugin, []).append((info, hook))
        commands = sorted(self.hooks.collect("vcm_cli_commands"), key=lambda p: _precedence(p.plugin))
        if strict and self.broken:  # at import or in a hook
            raise PluginError(str(next(iter(self.broken.values()))))
        # On a name clash the core and first-party plugins keep their names and the
        # newcomer is left out, whatever the install order.
        for plugin in sorted(offered, key=_precedence):
            if plugin not in self.broken:
                self._add_plugin(plugin, offered[plugin])
        self.commands = command_table(commands, self.broken, self._refuse)
        # a plugin set aside for its commands takes its components with it
        for table in (self.components, self.formats):
            for name in [n for n, info in table.items() if info.plugin in self.broken]:
                del table[name]

    @property
    def broken(self) -> dict[str, BrokenPlugin]:
        """Plugins left out, by name, with why."""
        return self.hooks.broken

    def _refuse(self, plugin: str, message: str) -> None:
        if self.strict:
            raise PluginError(message)
        self.hooks.set_aside(plugin, message, "contract")

    def _add_plugin(self, plugin: str, infos: list[tuple[ComponentInfo, str]]) -> None:
        """Add all of one plugin's components, or none of them."""
        from vcm_core.components import Exporter

        names: set[str] = set()
        formats: set[str] = set()
        for info, hook in infos:
            problem = self._problem(info, hook, names, formats)
            if problem is not None:
                self._refuse(plugin, problem)
                return
            names.add(info.name)
            if issubclass(info.cls, Exporter):
                formats.add(info.cls.format)
        for info, _ in infos:
            self.components[info.name] = info
            if issubclass(info.cls, Exporter):
                self.formats[info.cls.format] = info

    def _problem(self, info: ComponentInfo, hook: str, names: set[str], formats: set[str]) -> str | None:
        """What is wrong with one offered component, or None."""
        from vcm_core.components import Component, Exporter
        from vcm_core.params import Schema

        cls = info.cls
        where = f"plugin {info.plugin!r} ({hook})"
        if not isinstance(cls, type) or not issubclass(cls, Component):
            return f"{where} returned {cls!r}, not a Component subclass"
        if cls.kind != info.kind:
            return f"{where}: {cls.__name__} is a {cls.kind or 'component'}, not a {info.kind}"
        if not _NAME.match(info.name):
            return f"{where}: component name {info.name!r} is not '<plugin>.<component>'"
        if not isinstance(cls.params, Schema):
            return f"{where}: {info.name}.params is not a Schema"
        if not (cls.__doc__ or "").strip():
            return f"{where}: {info.name} has no docstring"
        if info.name in self.components or info.name in names:
            other = self.components[info.name].plugin if info.name in self.components else info.plugin
            return f"component {info.name!r} is provided twice ({other} and {info.plugin})"
        if issubclass(cls, Exporter):
            if not cls.format:
                return f"{where}: exporter {info.name} has no format"
            if cls.format in self.formats or cls.format in formats:
                return f"output format {cls.format!r} is provided twice"
        return None

    def of_kind(self, *kinds: str) -> list[ComponentInfo]:
        return [c for c in self.components.values() if c.kind in kinds]

    def suggest(self, name: str, kinds: tuple[str, ...]) -> list[str]:
        """Hints for an unknown component name: close matches, and an install hint."""
        import difflib

        names = [c.name for c in self.of_kind(*kinds)]
        hints = []
        close = difflib.get_close_matches(name, names, n=3, cutoff=0.6)
        if close:
            hints.append(f"did you mean: {', '.join(close)}?")
        namespace = name.split(".", 1)[0]
        if namespace in self.broken:
            hints.insert(0, str(self.broken[namespace]))
        elif self.broken and not close:
            hints.append("left out: " + "; ".join(map(str, self.broken.values())))
        known = FIRST_PARTY.get(namespace)
        if known and namespace not in self.broken and \
                namespace not in {c.name.split('.', 1)[0] for c in self.components.values()}:
            hints.append(f"'{namespace}.*' components come from the package {known[0]}, which is "
                         f"not installed: pip install {known[1]}")
        if not hints:
            hints.append(f"installed: {', '.join(sorted(names)) or '(none)'}; "
                         "see `vcm plugins` for what each plugin provides")
        return hints
