"""The roof shapes: one registered entry each, saying how a shape is built and what to
build instead where it cannot be.

The step's parameters, the OSM ``roof:shape`` tags, the fallbacks and the solid builder
all read this registry, so adding a shape is one :class:`RoofShape` entry with its
builder. The built-in shapes are registered below with :func:`register`; a third-party
plugin returns its entries from the ``vcm_roof_shapes`` hook
(:mod:`vcm_building_creator.hookspecs`), and they are registered (:func:`gather`)
before any recipe is checked::

    @hookimpl(optionalhook=True)
    def vcm_roof_shapes():
        return [RoofShape("tent", build_tent, fallback="pyramidal", osm=("tent",))]

Every builder is called as ``build(site)`` with a
:class:`~vcm_building_creator.shapes.RoofSite` (the outline, the courtyards, the eave
and roof heights, and the orientation its entry's flags let through). It returns a
:class:`~vcm_building_creator.shapes.Roof`, or raises
:class:`~vcm_building_creator.shapes.ShapeError` where this footprint does not take the
shape; the solid builder then tries the entry's ``fallback``, and so on down to
``flat``, and the run report counts each fallback with its reason.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from vcm_building_creator import shapes
from vcm_building_creator.shapes import Roof, RoofSite

if TYPE_CHECKING:
    from vcm_core.plugin.manager import Hooks

#: The shape every fallback chain ends in; it is built on any footprint.
LAST_RESORT = "flat"


@dataclass(frozen=True)
class RoofShape:
    """One roof shape."""

    #: the name recipes give (``default_shape``, ``roof_shape``) and the report counts
    name: str
    #: ``build(site) -> Roof`` (see the module's docstring)
    build: Callable[[RoofSite], Roof]
    #: the shape to build where this one cannot be; chains end in :data:`LAST_RESORT`
    fallback: str = LAST_RESORT
    #: built over courtyards; without it a footprint with holes falls back at once
    holes: bool = False
    #: roof:orientation=across turns its ridge to the short side (the site's ``across``)
    orientable: bool = False
    #: roof:direction turns it (the site's ``direction_deg``)
    directed: bool = False
    #: OSM roof:shape values built exactly as this shape
    osm: tuple[str, ...] = ()
    #: OSM roof:shape values built as this shape for want of their own (counted as approximated)
    osm_near: tuple[str, ...] = ()
    #: one of the paper's eight shapes (the others are Simple 3D Buildings' and plugins')
    paper: bool = False


#: Every shape by name, in registration order (the built-in ones first).
SHAPES: dict[str, RoofShape] = {}

#: The shapes :func:`gather` registered, by name, with the plugin that gave each.
FROM_PLUGINS: dict[str, str] = {}


def register(shape: RoofShape) -> RoofShape:
    """Add ``shape`` to the registry; a name already taken, or a fallback not registered, is refused."""
    if shape.name in SHAPES:
        raise ValueError(f"roof shape {shape.name!r} is registered already")
    if shape.fallback not in SHAPES and shape.name != LAST_RESORT:
        raise ValueError(f"roof shape {shape.name!r}: its fallback {shape.fallback!r} is not a registered "
                         f"shape (known: {', '.join(SHAPES)})")
    taken = {value: other.name for other in SHAPES.values() for value in (*other.osm, *other.osm_near)}
    for value in (*shape.osm, *shape.osm_near):
        if value in taken:
            raise ValueError(f"roof shape {shape.name!r}: OSM roof:shape={value} is built as {taken[value]!r} already")
    SHAPES[shape.name] = shape
    return shape


def gather(hooks: Hooks) -> None:
    """Register the shapes every plugin gives through ``vcm_roof_shapes``, in place of
    those an earlier call registered. A plugin whose shape is refused is left out,
    with the registry's reason, and none of its shapes stay."""
    for name in reversed(list(FROM_PLUGINS)):  # later ones may fall back to earlier ones
        del SHAPES[name]
    FROM_PLUGINS.clear()
    for provided in hooks.collect("vcm_roof_shapes"):
        if provided.plugin in hooks.broken:
            continue
        shape = provided.value
        try:
            if not isinstance(shape, RoofShape):
                raise ValueError(f"vcm_roof_shapes returned {shape!r}, not a RoofShape")
            register(shape)
        except ValueError as exc:
            for name in [n for n, plugin in FROM_PLUGINS.items() if plugin == provided.plugin]:
                del SHAPES[name], FROM_PLUGINS[name]
            hooks.set_aside(provided.plugin, str(exc), "vcm_roof_shapes")
            continue
        FROM_PLUGINS[shape.name] = provided.plugin


def unregister(name: str) -> None:
    """Remove a shape that no other registered shape falls back to (tests use it)."""
    users = [s.name for s in SHAPES.values() if s.fallback == name and s.name != name]
    if users:
        raise ValueError(f"roof shape {name!r} is the fallback of {', '.join(users)}")
    del SHAPES[name]


def unknown(name: str) -> str:
    """What to say of a name no shape has."""
    close = difflib.get_close_matches(name, list(SHAPES), n=3, cutoff=0.5)
    hint = f"; did you mean: {', '.join(close)}?" if close else ""
    return f"unknown roof shape {name!r}{hint} (registered: {', '.join(SHAPES)})"


def osm_shape(value: str) -> tuple[str, bool] | None:
    """The shape OSM's ``roof:shape=value`` is built as, and whether exactly; None if none is."""
    for shape in SHAPES.values():
        if value in shape.osm:
            return shape.name, True
        if value in shape.osm_near:
            return shape.name, False
    return None


# The built-in shapes: the paper's eight, then Simple 3D Buildings' others.
register(RoofShape("flat", shapes.flat, holes=True, osm=("flat",), paper=True))
register(RoofShape("hipped", shapes.hipped, holes=True, osm=("hipped",), osm_near=("side_hipped",), paper=True))
register(RoofShape("gabled", shapes.gabled, fallback="hipped", holes=True, orientable=True, osm=("gabled",),
                   paper=True))
register(RoofShape("cross_gabled", shapes.cross_gabled, fallback="gabled", osm=("cross_gabled", "crosspitched"),
                   paper=True))
register(RoofShape("cross_hipped", shapes.cross_hipped, fallback="hipped", osm=("cross_hipped",), paper=True))
register(RoofShape("pyramidal", shapes.pyramidal, fallback="hipped", osm=("pyramidal",), paper=True))
register(RoofShape("mansard", shapes.mansard, fallback="hipped", osm=("mansard",), paper=True))
register(RoofShape("shed", shapes.shed, holes=True, directed=True, osm=("skillion",), paper=True))
register(RoofShape("dome", shapes.dome, fallback="pyramidal", osm=("dome",)))
register(RoofShape("onion", shapes.onion, fallback="dome", osm=("onion",)))
register(RoofShape("round", shapes.round_roof, fallback="gabled", holes=True, orientable=True, osm=("round",)))
register(RoofShape("gambrel", shapes.gambrel, fallback="gabled", holes=True, orientable=True, osm=("gambrel",)))
register(RoofShape("saltbox", shapes.saltbox, fallback="gabled", orientable=True, osm=("saltbox",)))
register(RoofShape("half_hipped", shapes.half_hipped, fallback="hipped", holes=True, orientable=True,
                   osm=("half-hipped",)))
