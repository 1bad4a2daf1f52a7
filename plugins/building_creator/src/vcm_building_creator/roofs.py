"""The roof shapes: one registered entry each, saying how a shape is built and what to
build instead where it cannot be.

The step's parameters, the OSM ``roof:shape`` tags, the fallbacks and the solid builder
all read this registry, so adding a shape is one :func:`register` call with its
builder. A third-party plugin registers its shapes when its module is imported (vcm
imports every plugin's entry-point module at start, before recipes are checked)::

    from vcm_building_creator.roofs import RoofShape, register

    register(RoofShape("tent", build_tent, fallback="pyramidal", osm=("tent",)))

A builder is called as ``build(outline, eave, height, holes, **options)``: the
counter-clockwise outline as a list of (x, y), the heights of the eaves and of the roof
above them, the courtyard rings (clockwise), and only the options its entry declares
(``across`` where it is ``orientable``, ``direction_deg`` where it is ``directed``,
``clean`` where it takes ``clean_rings``). It returns a
:class:`~vcm_building_creator.shapes.Roof`, or raises
:class:`~vcm_building_creator.shapes.ShapeError` where this footprint does not take the
shape; the solid builder then tries the entry's ``fallback``, and so on down to
``flat``, and the run report counts each fallback with its reason.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from vcm_building_creator import shapes
from vcm_building_creator.shapes import Roof

#: The shape every fallback chain ends in; it is built on any footprint.
LAST_RESORT = "flat"


@dataclass(frozen=True)
class RoofShape:
    """One roof shape."""

    #: the name recipes give (``default_shape``, ``roof_shape``) and the report counts
    name: str
    #: ``build(outline, eave, height, holes, **options) -> Roof`` (see the module's docstring)
    build: Callable[..., Roof]
    #: the shape to build where this one cannot be; chains end in :data:`LAST_RESORT`
    fallback: str = LAST_RESORT
    #: built over courtyards; without it a footprint with holes falls back at once
    holes: bool = False
    #: roof:orientation=across turns its ridge to the short side (the builder takes ``across``)
    orientable: bool = False
    #: roof:direction turns it (the builder takes ``direction_deg``)
    directed: bool = False
    #: built from the straight skeleton on the solid builder's cleaned rings (takes ``clean``)
    clean_rings: bool = False
    #: OSM roof:shape values built exactly as this shape
    osm: tuple[str, ...] = ()
    #: OSM roof:shape values built as this shape for want of their own (counted as approximated)
    osm_near: tuple[str, ...] = ()
    #: one of the paper's eight shapes (the others are Simple 3D Buildings' and plugins')
    paper: bool = False

    def options(self, *, across: bool, direction_deg: float | None, clean: bool) -> dict[str, Any]:
        """The keyword arguments this shape's builder takes, from a building's orientation."""
        out: dict[str, Any] = {}
        if self.directed and direction_deg is not None:
            out["direction_deg"] = direction_deg
        if self.orientable and across:
            out["across"] = True
        if self.clean_rings and clean:
            out["clean"] = True
        return out


#: Every shape by name, in registration order (the built-in ones first).
SHAPES: dict[str, RoofShape] = {}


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
register(RoofShape("hipped", shapes.hipped, holes=True, clean_rings=True, osm=("hipped",), osm_near=("side_hipped",),
                   paper=True))
register(RoofShape("gabled", shapes.gabled, fallback="hipped", holes=True, orientable=True, clean_rings=True,
                   osm=("gabled",), paper=True))
register(RoofShape("cross_gabled", shapes.cross_gabled, fallback="gabled", clean_rings=True,
                   osm=("cross_gabled", "crosspitched"), paper=True))
register(RoofShape("cross_hipped", shapes.cross_hipped, fallback="hipped", clean_rings=True, osm=("cross_hipped",),
                   paper=True))
register(RoofShape("pyramidal", shapes.pyramidal, fallback="hipped", osm=("pyramidal",), paper=True))
register(RoofShape("mansard", shapes.mansard, fallback="hipped", clean_rings=True, osm=("mansard",), paper=True))
register(RoofShape("shed", shapes.shed, holes=True, directed=True, osm=("skillion",), paper=True))
register(RoofShape("dome", shapes.dome, fallback="pyramidal", osm=("dome",)))
register(RoofShape("onion", shapes.onion, fallback="dome", osm=("onion",)))
register(RoofShape("round", shapes.round_roof, fallback="gabled", holes=True, orientable=True, clean_rings=True,
                   osm=("round",)))
register(RoofShape("gambrel", shapes.gambrel, fallback="gabled", holes=True, orientable=True, clean_rings=True,
                   osm=("gambrel",)))
register(RoofShape("saltbox", shapes.saltbox, fallback="gabled", orientable=True, osm=("saltbox",)))
register(RoofShape("half_hipped", shapes.half_hipped, fallback="hipped", holes=True, orientable=True,
                   clean_rings=True, osm=("half-hipped",)))
