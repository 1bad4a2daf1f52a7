"""A validated recipe: what the runner executes."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vcm_core.components import Component, Exporter


@dataclass
class LocationQuery:
    """``scene.location`` as written: a position, or a place name to geocode.

    ``sources`` are the input files the recipe's steps name (their own ``path``
    parameters), so a geocoder can look a postcode up in the scene's own data
    without seeing the rest of the recipe.
    """

    lat: float | None = None
    lon: float | None = None
    height: float = 0.0
    radius_m: float | None = None
    bbox: tuple[float, float, float, float] | None = None  # west, south, east, north (degrees)
    postcode: str | None = None
    gazetteer: Path | None = None
    sources: tuple[Path, ...] = ()

    @property
    def has_position(self) -> bool:
        return self.lat is not None and self.lon is not None


@dataclass
class Step:
    """One ``steps[i]`` entry, resolved to its component class."""

    index: int
    use: str
    options: dict[str, Any]
    component: type[Component]
    label: str

    def instantiate(self) -> Component:
        return self.component.configured(self.options)


@dataclass
class Output:
    """One ``outputs[i]`` entry, resolved to its exporter."""

    index: int
    format: str
    path: Path
    options: dict[str, Any]
    exporter: type[Exporter]
    #: Steps run on a copy of the finished scene before this output is written.
    steps: list[Step] = field(default_factory=list)


@dataclass
class Recipe:
    """A recipe that passed validation."""

    path: Path
    base_dir: Path
    name: str
    location: LocationQuery | None
    steps: list[Step]
    outputs: list[Output]
    digest: str
    sun: dict[str, float] | None = None
    data: dict[str, Any] = field(default_factory=dict, repr=False)
    #: The ``tiling:`` section, validated (vcm tiles run reads it); None when absent.
    tiling: dict[str, Any] | None = None
