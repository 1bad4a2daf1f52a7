"""The pytest plugin: fixtures giving a plugin manager or registry with chosen plugins."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from vcm_core.plugin.manager import get_plugin_manager
from vcm_core.registry import Registry


@pytest.fixture
def vcm_plugin_manager() -> Callable:
    """A factory: ``vcm_plugin_manager("core", "gis", extra=[("name", module)])``.

    The manager holds only the installed plugins named (all when none are), plus
    the ``extra`` (name, object) pairs, so a test sees exactly the plugins it asks for.
    """

    def make(*names: str, extra=()):
        return get_plugin_manager(entry_points=True, only=list(names) if names else None, plugins=extra)

    return make


@pytest.fixture
def vcm_registry(vcm_plugin_manager) -> Callable:
    """A factory like ``vcm_plugin_manager`` that returns a :class:`~vcm_core.registry.Registry`.

    The registry is strict: a plugin that breaks the contract raises
    :class:`~vcm_core.errors.PluginError` instead of being left out quietly.
    """

    def make(*names: str, extra=(), strict: bool = True):
        return Registry(vcm_plugin_manager(*names, extra=extra), strict=strict)

    return make
