"""The installed distributions' entry points of one group, read from their metadata files.

Entry points live in each distribution's ``entry_points.txt`` (the PyPA entry-points
specification), in a ``*.dist-info`` or ``*.egg-info`` folder on ``sys.path``. This
module reads those files itself because :mod:`importlib.metadata`'s import alone
(``email``, ``zipfile``, ``csv``) costs about a sixth of a short command's start-up
(``vcm emotion analyse``). It finds what ``importlib.metadata.entry_points`` finds:
the same folders, in ``sys.path`` order, one distribution per normalised name (the
first). Where something else could hold distributions (a zip file on ``sys.path``, an
import hook that finds distributions), it asks :mod:`importlib.metadata` instead.
"""

from __future__ import annotations

import importlib
import os
import re
import sys
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import importlib.metadata

_METADATA_DIRS = (".dist-info", ".egg-info")
#: The PyPA name normalisation: runs of ``-``, ``_`` and ``.`` are one separator.
_SEPARATORS = re.compile(r"[-_.]+")
#: ``module``, ``module:attr`` or ``module:attr.attr``, maybe with ``[extras]`` after.
_REFERENCE = re.compile(r"(?P<module>[\w.]+)\s*(:\s*(?P<attr>[\w.]+)\s*)?(\[.*\])?\s*$")


@dataclass(frozen=True)
class EntryPoint:
    """One entry point: ``name = value`` in ``group`` of the distribution ``dist``."""

    name: str
    value: str
    group: str
    dist: Distribution

    def load(self):
        """The object the entry point names: its module imported, then its attribute path."""
        match = _REFERENCE.match(self.value)
        if match is None:
            raise ValueError(f"entry point {self.name!r}: {self.value!r} is not 'module:attr'")
        found = importlib.import_module(match.group("module"))
        for attr in filter(None, (match.group("attr") or "").split(".")):
            found = getattr(found, attr)
        return found


class Distribution:
    """An installed distribution's metadata folder; its name and version are read when asked."""

    def __init__(self, folder: str) -> None:
        self.folder = folder

    @cached_property
    def _headers(self) -> dict[str, str]:
        name = "METADATA" if self.folder.endswith(".dist-info") else "PKG-INFO"
        headers: dict[str, str] = {}
        try:
            with open(os.path.join(self.folder, name), encoding="utf-8") as fh:
                for line in fh:
                    if not line.strip():
                        break  # the headers end at the first blank line; the description follows
                    key, sep, value = line.partition(":")
                    if sep and key in ("Name", "Version"):
                        headers.setdefault(key, value.strip())
        except OSError:
            pass
        return headers

    @property
    def _stem(self) -> tuple[str, str]:
        """(name, version) as the folder's name spells them: the fall-back for a missing header."""
        name, _, version = os.path.basename(self.folder).rsplit(".", 1)[0].partition("-")
        return name, version

    @property
    def metadata(self) -> dict[str, str]:
        """The headers vcm reads, keyed as ``importlib.metadata``'s ``metadata[...]`` answers."""
        return {"name": self._headers.get("Name", self._stem[0]), "version": self.version}

    @property
    def version(self) -> str:
        return self._headers.get("Version", self._stem[1])

    def __repr__(self) -> str:
        return f"Distribution({self.folder!r})"


def normalized(name: str) -> str:
    """A distribution name compared as PyPA compares names (``Vcm.Gis`` is ``vcm_gis``)."""
    return _SEPARATORS.sub("_", name).lower()


def entry_points(group: str) -> list[EntryPoint] | list[importlib.metadata.EntryPoint]:
    """Every installed distribution's entry points in ``group``, in ``sys.path`` order."""
    if not _paths_are_plain_folders():
        import importlib.metadata

        return list(importlib.metadata.entry_points(group=group))
    out: list[EntryPoint] = []
    seen: set[str] = set()
    for path in sys.path:
        try:
            names = sorted(os.listdir(path or "."))
        except OSError:
            continue
        for name in names:
            if not name.lower().endswith(_METADATA_DIRS):
                continue
            key = normalized(name.rsplit(".", 1)[0].split("-", 1)[0])
            if key in seen:
                continue
            seen.add(key)
            folder = os.path.join(path or ".", name)
            out.extend(_read(folder, group))
    return out


def _paths_are_plain_folders() -> bool:
    """True where ``sys.path`` holds only plain folders (or missing entries: no zip file, no
    ``.egg``) and only the standard path finder finds distributions, so that reading the
    folders finds them all."""
    from importlib.machinery import PathFinder

    if any(getattr(finder, "find_distributions", None) is not None and finder is not PathFinder
           for finder in sys.meta_path):
        return False
    return not any(path and (path.lower().endswith(".egg") or os.path.isfile(path)) for path in sys.path)


def _read(folder: str, group: str) -> list[EntryPoint]:
    """The entries of ``group`` in one metadata folder's ``entry_points.txt`` (INI form)."""
    try:
        with open(os.path.join(folder, "entry_points.txt"), encoding="utf-8") as fh:
            text = fh.read()
    except OSError:  # no entry points, or an old-style .egg-info file rather than a folder
        return []
    dist = Distribution(folder)
    out: list[EntryPoint] = []
    section = None
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("[") and line.endswith("]"):
            section = line[1:-1].strip()
            continue
        if section == group:
            name, sep, value = line.partition("=")
            if sep:
                out.append(EntryPoint(name.strip(), value.strip(), group, dist))
    return out
