"""What a running step sees besides the scene: options, progress, warnings, counts."""

from __future__ import annotations

import collections
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

import numpy as np

from vcm_core.progress import Progress

if TYPE_CHECKING:
    from vcm_core.geo import GeoFrame
    from vcm_core.recipe.model import LocationQuery


@dataclass
class TileWindow:
    """One tile of a tiled run (vcm-tiles): the features a source step reads, and those it owns.

    A region is built tile by tile; each building belongs to exactly one tile, the
    one its plan assigned it to. ``records`` gives, per source (its resolved path as a
    string), the record numbers to read: the tile's own features and its neighbours'
    within the margin, which later steps may need to see (trees keep clear of them).
    ``owned`` gives the ones the tile owns. A step that builds a node of a neighbour's
    feature appends it to ``borrowed``; the runner takes those out before the outputs.
    A source the window does not name is read whole, as in a run without tiles.
    ``extracts`` names, per source, a smaller file to read in its place, cut to the
    tile by the planner (an OSM extract), whose features keep their record numbers.
    """

    key: str
    records: dict[str, np.ndarray]
    owned: dict[str, np.ndarray]
    borrowed: list[Any] = field(default_factory=list)
    extracts: dict[str, str] = field(default_factory=dict)

    @staticmethod
    def source_key(path: Path) -> str:
        """How the window names a source: its resolved path."""
        return str(Path(path).resolve())

    def records_for(self, path: Path) -> np.ndarray | None:
        return self.records.get(self.source_key(path))

    def file_for(self, path: Path) -> Path:
        """The file to read for the source ``path``: the tile's extract of it, or itself."""
        extract = self.extracts.get(self.source_key(path))
        return Path(extract) if extract is not None else Path(path)

    def owns(self, path: Path, numbers: np.ndarray) -> np.ndarray:
        """Which of the record ``numbers`` of ``path`` this tile owns (all of a source it does not name)."""
        owned = self.owned.get(self.source_key(path))
        numbers = np.asarray(numbers, dtype=np.int64)
        if owned is None:
            return np.ones(len(numbers), dtype=bool)
        return np.isin(numbers, owned)


@dataclass
class StepContext:
    """Handed to each step and exporter by the runner.

    A step sees the scene, its own options and this: the recipe's folder, the place
    the recipe asks for (``location``: its position, radius or box, to keep only what
    lies there), and where to report progress, counts and warnings. It never sees
    the rest of the recipe.
    """

    label: str
    base_dir: Path
    location: LocationQuery | None = None
    stream: TextIO | None = None
    tty: bool | None = None
    warnings: list[str] = field(default_factory=list)
    counts: collections.Counter = field(default_factory=collections.Counter)
    facts: dict[str, Any] = field(default_factory=dict)
    #: Kinds of node a later step of the recipe rebuilds from their footprints
    #: (:attr:`SceneGenerator.rebuilds`): a generator may give such nodes their
    #: footprints and attributes only, since their geometry would be thrown away.
    rebuilt_later: frozenset[str] = frozenset()
    #: The tile this run builds, in a tiled run; None otherwise.
    window: TileWindow | None = None

    def progress(self, total: int, label: str | None = None) -> Progress:
        """A progress display for ``total`` units of work."""
        return Progress(label or self.label, total, stream=self.stream, tty=self.tty)

    def in_area(self, east: np.ndarray, north: np.ndarray, frame: GeoFrame | None) -> np.ndarray:
        """Which points (local metres) lie in the recipe's area: within ``radius_m`` of the
        origin and inside its ``bbox`` (degrees, read through ``frame``); all where it names none."""
        east, north = np.asarray(east, dtype=np.float64), np.asarray(north, dtype=np.float64)
        keep = np.ones(len(east), dtype=bool)
        loc = self.location
        if loc is None:
            return keep
        if loc.radius_m is not None:
            keep &= np.hypot(east, north) <= loc.radius_m
        if loc.bbox is not None and frame is not None and len(east):
            lon, lat = frame.local_to_lonlat(east, north)
            west, south, east_edge, north_edge = loc.bbox
            keep &= (lon >= west) & (lon <= east_edge) & (lat >= south) & (lat <= north_edge)
        return keep

    def warn(self, message: str) -> None:
        self.warnings.append(message)

    def count(self, key: str, n: int = 1) -> None:
        """Count something for the run report, e.g. ``skipped.self_intersection``."""
        if n:
            self.counts[key] += n
