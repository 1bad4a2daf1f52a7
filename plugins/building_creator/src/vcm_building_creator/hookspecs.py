"""The hooks vcm-building-creator defines for other plugins (added to the plugin manager
in its ``vcm_configure``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookspec

if TYPE_CHECKING:
    from vcm_building_creator.roofs import RoofShape


@hookspec
def vcm_roof_shapes() -> Sequence[RoofShape]:
    """Return the roof shapes this plugin adds to the Building Creator.

    Each is a `vcm_building_creator.roofs.RoofShape`: its name, its builder
    (`build(site: RoofSite) -> Roof`, raising `ShapeError` where a footprint does
    not take the shape), its fallback and its flags. They are registered before any
    recipe is checked, so `roof_shape: NAME` and OSM's `roof:shape` reach them, and
    the run report counts them like the built-in shapes. A shape whose name or OSM
    value is taken, or whose fallback is not registered, leaves its plugin out.
    Implement it with `hookimpl(optionalhook=True)`: the specification is added
    only when vcm-building-creator is configured. Not firstresult.

    .. versionadded:: 0.2
    """
