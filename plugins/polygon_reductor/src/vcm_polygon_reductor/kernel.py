"""The Polygon Reductor's kernel: the energy's weights and every tolerance, by name.

The collapse loop (:mod:`vcm_polygon_reductor.collapse`) takes every number from here,
so each has one name and one meaning; nothing in it is a raw constant. Lengths are in
metres and energies in square metres times square metres (a quadric's squared distance
weighted by the area of the plane it comes from), as in Garland and Heckbert's quadrics.
Compiled by mypyc with the loop (see ``COMPILED``): the ``Final`` constants are inlined.
"""

from __future__ import annotations

from typing import Final

#: Hoppe's spring constant κ, per square metre of edge length: a tie-breaker that
#: collapses short edges first among equally faithful ones, so that well-shaped
#: triangles remain. Small against any real geometric error (a 10 m edge adds 0.1).
SPRING: Final = 1e-3

#: The weight of a discontinuity's constraint plane (the plane through a material
#: boundary edge, perpendicular to its face), per square metre of edge length: it keeps
#: a storey line from sliding off its height. Light, since a storey line's place costs
#: no volume: a heavier weight keeps storey lines at the price of the buildings' shape.
BOUNDARY_PLANE_WEIGHT: Final = 0.01

#: Added, per square metre of the edge's length, to the energy of a collapse that
#: changes the topology of the discontinuity curves (material boundaries and creases,
#: Hoppe 1996 §4.2): it moves a vertex where curves meet, moves a curve's vertex off
#: its curve, or joins two curves. A penalty, not a ban: the budget can force it.
DISCONTINUITY_PENALTY: Final = 1.0

#: Added to the energy of a collapse that removes the last faces of a material key (a
#: storey, the roof): a storey's line may move, but the storey stays while the budget
#: allows. As much as moving a wall a metre (FOOTPRINT_PENALTY).
MATERIAL_LOSS_PENALTY: Final = 1e9

#: Added, per square metre of the sideways move, to the energy of a collapse that moves
#: a vertex of a wall sideways off its planes (a quadric energy above
#: NO_FOOTPRINT_CHANGE): the footprint, at every height, is kept before the roof's
#: details (benchmarks/reduce.py measures the footprints' IoU).
FOOTPRINT_PENALTY: Final = 1e9
NO_FOOTPRINT_CHANGE: Final = 1e-6

#: A face whose normal's vertical part is below this sine squared (5 degrees) is a wall.
WALL_SINE2: Final = 0.0076

#: Added to the energy of a collapse that takes a vertex at a building's full height
#: down: the height is kept before the footprint's and roof's details, so a building
#: tends towards a prism of its simplified footprint at its height.
HEIGHT_PENALTY: Final = 1e12

#: A dihedral angle's cosine below which the edge between two faces is a crease (a sharp
#: feature, kept like a material boundary): 30 degrees between their normals.
CREASE_COS: Final = 0.8660254037844387

#: A collapse may turn no remaining face by more than this (the cosine of the angle
#: between its normals before and after): 90 degrees, so nothing folds over. Nor may a
#: face come to face away from its first direction.
FOLD_COS: Final = 0.0

#: Faces whose unit normals agree to 1/PLANE_NORMAL_STEPS in each component and whose
#: planes' offsets agree to PLANE_OFFSET_M lie in one plane (a wall, a roof slope).
PLANE_NORMAL_STEPS: Final = 1e4
PLANE_OFFSET_M: Final = 1e-2

#: Twice a triangle's area (m²) below which a face left by a collapse counts as none.
NO_AREA_M2: Final = 1e-10

#: Heights within this of a building's lowest point are its base: base vertices move
#: only along the ground, so the footprint stays on it.
BASE_TOL_M: Final = 1e-3

#: A building keeps at least this many corners on its base and this many above it: its
#: coarsest form is a prism of its footprint reduced to a quadrilateral (a box's 12
#: triangles), never less.
MIN_CORNERS: Final = 4

#: A closed solid keeps at least this share of its volume at its coarsest.
MIN_VOLUME_SHARE: Final = 0.5

#: The valence at or below which a vertex cannot lose a neighbour: a collapse leaving a
#: vertex with two neighbours would make two faces lie back to back (a tetrahedron,
#: the least closed solid, is never collapsed).
MIN_VALENCE: Final = 3

#: The energy of a deviation in square metres under which the distance it stands for
#: is taken as none (for the error in metres, :func:`collapse.deviation`).
NO_ENERGY: Final = 1e-18
