"""The project's plugin identity: its name, the hook markers and the entry-point group.

Third-party plugins import :data:`hookimpl` from here and declare an entry point in
the :data:`ENTRY_POINT_GROUP` group of their distribution's metadata.
"""

from __future__ import annotations

import pluggy

#: The project name pluggy uses to pair hook specifications with implementations.
NAME = "vcm"

#: The entry-point group that the plugin manager loads plugins from.
ENTRY_POINT_GROUP = "vcm"

#: Marker for hook implementations in plugins.
hookimpl = pluggy.HookimplMarker(NAME)

#: Marker for hook specifications (used by :mod:`vcm_core.plugin.hookspec` only).
hookspec = pluggy.HookspecMarker(NAME)

__all__ = ["ENTRY_POINT_GROUP", "NAME", "hookimpl", "hookspec"]
