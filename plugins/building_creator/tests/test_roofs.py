"""Every roof shape on rectangles and L/T/U footprints: closed, right height, right volume."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from vcm_building_creator import kernel, roofs
from vcm_building_creator.solid import FLOOR, ROOF, SLAB, FlatMesh, build
from vcm_core.testing.meshes import is_closed

#: The paper's eight shapes, as the registry marks them.
SHAPES = tuple(name for name, shape in roofs.SHAPES.items() if shape.paper)
RECT = np.array([[0, 0], [10, 0], [10, 6], [0, 6]], float)
FOOTPRINTS = {
    "rectangle": RECT,
    "L": np.array([[0, 0], [20, 0], [20, 6], [6, 6], [6, 16], [0, 16]], float),
    "T": np.array([[0, 0], [24, 0], [24, 6], [15, 6], [15, 18], [9, 18], [9, 6], [0, 6]], float),
    "U": np.array([[0, 0], [20, 0], [20, 16], [14, 16], [14, 6], [6, 6], [6, 16], [0, 16]], float),
}


def solid(built):
    verts = np.concatenate([p.vertices for p in built.primitives])
    offsets = np.cumsum([0] + [len(p.vertices) for p in built.primitives[:-1]])
    faces = np.concatenate([p.faces.astype(np.int64) + o for p, o in zip(built.primitives, offsets)])
    mesh = trimesh.Trimesh(verts, faces, process=False)
    mesh.merge_vertices(digits_vertex=6)
    return mesh


@pytest.mark.parametrize("footprint", list(FOOTPRINTS))
@pytest.mark.parametrize("shape", SHAPES)
def test_every_shape_is_closed_and_reaches_its_ridge(shape, footprint):
    built = build(FOOTPRINTS[footprint], 0.0, 6.0, shape, 3.0, [3.0])
    mesh = solid(built)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    top = max(float(p.vertices[:, 2].max()) for p in built.primitives)
    expected = 6.0 if built.shape == "flat" else 9.0
    assert top == pytest.approx(expected, abs=0.01)
    assert built.shape == shape or built.reason  # a fallback always says why


@pytest.mark.parametrize("shape,roof_volume", [
    ("flat", 0.0),
    ("gabled", 6 * 3 / 2 * 10),  # a triangular prism along the ridge
    ("hipped", 3 * 6 * (3 * 10 - 6) / 6),  # h W (3L - W) / 6
    ("pyramidal", 10 * 6 * 3 / 3),
    ("shed", 10 * 6 * 3 / 2),
])
def test_volumes_match_the_analytic_ones_on_a_rectangle(shape, roof_volume):
    mesh = solid(build(RECT, 0.0, 6.0, shape, 3.0))
    assert mesh.volume == pytest.approx(60 * 6 + roof_volume, rel=1e-6)


def _linf_integral(footprint: np.ndarray, skip: tuple[int, ...] = (), cell: float = 0.04) -> float:
    """The integral over an axis-aligned footprint of the L-infinity distance to its nearest
    edge (leaving out the edges in ``skip``), by the midpoint rule on a fine grid.

    On rectilinear footprints the straight skeleton's wavefront is the L-infinity
    offset, so this is a hipped roof's volume at slope 1; leaving out the gable ends
    gives the gabled roof's, whose slopes run on to the gables."""
    lo, hi = footprint.min(axis=0), footprint.max(axis=0)
    x, y = np.meshgrid(np.arange(lo[0] + cell / 2, hi[0], cell), np.arange(lo[1] + cell / 2, hi[1], cell))
    x, y = x.ravel(), y.ravel()
    n = len(footprint)
    inside = np.zeros(len(x), dtype=bool)
    for i in range(n):  # crossings of the vertical edges to the right
        a, b = footprint[i], footprint[(i + 1) % n]
        if a[0] == b[0]:
            inside ^= (x < a[0]) & (y >= min(a[1], b[1])) & (y < max(a[1], b[1]))
    x, y = x[inside], y[inside]
    nearest = np.full(len(x), np.inf)
    for i in range(n):
        if i in skip:
            continue
        (x0, y0), (x1, y1) = np.sort([footprint[i], footprint[(i + 1) % n]], axis=0)
        dx = np.maximum(np.maximum(x0 - x, x - x1), 0.0)
        dy = np.maximum(np.maximum(y0 - y, y - y1), 0.0)
        nearest = np.minimum(nearest, np.maximum(dx, dy))
    return float(nearest.sum()) * cell * cell


#: The wing-end edges of the L, T and U footprints, where gabled roofs have their gables.
GABLE_ENDS = {"L": (1, 4), "T": (1, 4, 7), "U": (2, 6)}


@pytest.mark.parametrize("footprint", ["L", "T", "U"])
@pytest.mark.parametrize("shape", SHAPES)
def test_volumes_on_l_t_u_footprints(shape, footprint):
    ring = FOOTPRINTS[footprint]
    built = build(ring, 0.0, 6.0, shape, 3.0)
    area = solid(build(ring, 0.0, 6.0, "flat", 0.0)).volume / 6.0
    roof = solid(built).volume - area * 6.0
    # Every wing is 6 m wide: the wavefront meets at t = 3, so a 3 m roof has slope 1.
    hipped = _linf_integral(ring)
    if built.shape == "flat":
        expected = 0.0
    elif built.shape in ("hipped", "cross_hipped", "pyramidal"):  # the last two become hipped here
        assert built.shape == "hipped" or shape == built.shape
        expected = hipped
    elif built.shape in ("gabled", "cross_gabled"):
        expected = _linf_integral(ring, GABLE_ENDS[footprint])
    elif built.shape == "shed":  # one plane: the footprint's area times its height over the centroid
        top = next(p for p in built.primitives if p.material == ROOF)
        up = -top.normals[0, :2].astype(np.float64) / np.linalg.norm(top.normals[0, :2])
        along = ring @ up
        mass = solid(build(ring, 0.0, 1.0, "flat", 0.0)).center_mass[:2]
        expected = area * 3.0 * (float(mass @ up) - along.min()) / (along.max() - along.min())
    else:  # mansard: steeper than hipped below its break, flat-topped by the ridge
        assert built.shape == "mansard"
        assert hipped < roof < area * 3.0
        return
    assert roof == pytest.approx(expected, rel=2e-3, abs=1e-6), built.shape


def test_gabled_rectangle_has_gables_on_its_short_ends():
    built = build(RECT, 0.0, 6.0, "gabled", 3.0)
    walls = np.concatenate([p.vertices for p in built.primitives if p.material >= FLOOR])
    high = walls[walls[:, 2] > 8.99]
    assert len(high) and set(np.round(high[:, 0], 6)) <= {0.0, 10.0}  # the apexes stand on the short walls
    assert np.allclose(high[:, 1], 3.0)


def test_storeys_get_their_own_material_ids():
    built = build(RECT, 0.0, 9.0, "hipped", 3.0, [3.0, 6.0])
    materials = {p.material for p in built.primitives}
    assert materials == {SLAB, ROOF, FLOOR, FLOOR + 1, FLOOR + 2}
    ground = next(p for p in built.primitives if p.material == FLOOR)
    assert ground.vertices[:, 2].max() == pytest.approx(3.0)


def test_pyramid_on_an_l_falls_back_and_says_why():
    odd = np.array([[0, 0], [20, 0], [20, 2], [2, 2], [2, 20], [0, 20]], float)
    built = build(odd, 0.0, 6.0, "pyramidal", 3.0)
    assert built.shape == "hipped" and "not star-shaped" in built.reason


def test_cornices_and_plinth_are_closed_bands_of_the_right_size():
    from vcm_building_creator.solid import INSET, Insets

    plain = solid(build(RECT, 0.0, 6.0, "flat", 0.0, [3.0]))
    banded = build(RECT, 0.0, 6.0, "flat", 0.0, [3.0], Insets(cornice_m=0.2, cornice_height_m=0.3,
                                                                 plinth_m=0.1, plinth_height_m=0.5))
    mesh = solid(banded)
    assert mesh.is_watertight and mesh.is_winding_consistent
    band = next(p for p in banded.primitives if p.material == INSET)
    assert band.vertices[:, 0].min() == pytest.approx(-0.2) and band.vertices[:, 0].max() == pytest.approx(10.2)
    inner = 9.998 * 5.998  # bands reach 1 mm into the wall
    ring = (10.4 * 6.4 - inner) * 0.3 * 2 + (10.2 * 6.2 - inner) * 0.5  # two cornices and the plinth
    assert mesh.volume == pytest.approx(plain.volume + ring, rel=1e-6)


def test_terrace_sets_the_top_storey_back():
    from vcm_building_creator.solid import Insets

    built = build(RECT, 0.0, 9.0, "hipped", 2.0, [3.0, 6.0], Insets(terrace_m=1.0))
    mesh = solid(built)
    assert mesh.is_watertight and mesh.is_winding_consistent
    top = np.concatenate([p.vertices for p in built.primitives])
    above = top[top[:, 2] > 6.0 + 1e-6]
    assert above[:, 0].min() == pytest.approx(1.0) and above[:, 0].max() == pytest.approx(9.0)
    upper_roof = 2.0 * 4.0 * (3 * 8.0 - 4.0) / 6  # hipped on the 8 x 4 set-back storey
    assert mesh.volume == pytest.approx(60 * 6 + 8 * 4 * 3 + upper_roof, rel=1e-6)


@pytest.mark.parametrize("shape,expected", [("hipped", "hipped"), ("gabled", "gabled"), ("flat", "flat"),
                                            ("shed", "shed"), ("pyramidal", "hipped"), ("mansard", "hipped")])
def test_courtyard_buildings_are_closed(shape, expected):
    outer = np.array([[0, 0], [20, 0], [20, 14], [0, 14]], float)
    yard = np.array([[6, 4], [6, 10], [14, 10], [14, 4]], float)  # clockwise
    built = build(outer, 0.0, 6.0, shape, 2.0, [3.0], holes=[yard])
    mesh = solid(built)
    assert built.shape == expected
    assert mesh.is_watertight and mesh.is_winding_consistent
    inner = (20 * 14 - 8 * 6) * 6.0  # the block without its yard, to the eaves
    assert mesh.volume > inner - 1e-6
    if shape == "flat":
        assert mesh.volume == pytest.approx(inner)


@pytest.mark.parametrize("shape", ["dome", "onion"])
@pytest.mark.parametrize("footprint", ["rectangle", "octagon"])
def test_domes_are_closed_and_reach_their_top(shape, footprint):
    ring = RECT if footprint == "rectangle" else np.column_stack(
        [np.cos(np.linspace(0, 2 * np.pi, 9)[:-1]), np.sin(np.linspace(0, 2 * np.pi, 9)[:-1])]) * 6
    built = build(ring, 0.0, 8.0, shape, 5.0, [4.0])
    mesh = solid(built)
    assert built.shape == shape and mesh.is_watertight and mesh.is_winding_consistent
    assert is_closed(built.primitives, float32=False)  # the lowest ring is the walls' top, to the bit
    assert max(float(p.vertices[:, 2].max()) for p in built.primitives) == pytest.approx(13.0, abs=0.01)
    if shape == "onion":  # it swells past the walls
        roof = next(p for p in built.primitives if p.material == ROOF)
        assert np.abs(roof.vertices[:, :2]).max() > np.abs(ring).max() * 1.1


@pytest.mark.parametrize("shape", ["dome", "onion", "pyramidal"])
def test_domes_off_the_grid_close_to_the_bit(shape):
    # A centroid off the grid: c + (x - c) * 1.0 is not always x, so the eave ring takes the corners.
    ring = np.array([[0.1, 0.3], [7.3, 0.7], [9.9, 5.1], [4.7, 8.3], [0.3, 6.1]]) + [385012.37, 6672013.91]
    built = build(ring - ring.mean(axis=0) + [0.123456789, -3.3333333], 0.0, 8.0, shape, 4.0, [4.0])
    assert built.shape == shape and is_closed(built.primitives, float32=False)


def test_profile_heights_follow_numpy_interp_to_the_bit():
    from vcm_building_creator.shapes import _interp

    xs, ys = [0.0, 0.36, 1.0], [0.0, 0.68, 1.0]
    for x in [-1.0, 0.0, 1e-9, 0.2, 0.36, 0.5000001, 0.99, 1.0, 2.0, *np.random.default_rng(0).uniform(0, 1, 200)]:
        assert _interp(float(x), xs, ys) == float(np.interp(x, xs, ys))


def test_dome_on_an_l_falls_back():
    built = build(np.array([[0, 0], [20, 0], [20, 2], [2, 2], [2, 20], [0, 20]], float), 0.0, 6.0, "dome", 3.0)
    assert built.shape == "hipped" and "not star-shaped" in built.reason


def test_round_roof_is_a_barrel_vault_over_the_long_side():
    built = build(RECT, 0.0, 6.0, "round", 3.0)
    mesh = solid(built)
    assert built.shape == "round" and mesh.is_watertight and mesh.is_winding_consistent
    # A half-cylinder of radius 3 (the 6 m width) and height 3 along the 10 m side, as 10 segments.
    vault = 10 * 0.5 * 3 * 3 * 10 * np.sin(2 * np.pi / 20)  # polygon area of the half-circle x length
    assert mesh.volume == pytest.approx(60 * 6 + vault, rel=1e-6)
    assert built.ridge_z == pytest.approx(9.0)
    l_shape = build(FOOTPRINTS["L"], 0.0, 6.0, "round", 3.0)
    assert l_shape.shape == "round" and l_shape.reason is None  # vaulted over each wing


@pytest.mark.parametrize("footprint", ["L", "T", "U"])
@pytest.mark.parametrize("shape", ["gambrel", "round"])
def test_profiled_roofs_on_l_t_u_footprints(shape, footprint):
    built = build(FOOTPRINTS[footprint], 0.0, 6.0, shape, 3.0, [3.0])
    mesh = solid(built)
    assert built.shape == shape and mesh.is_watertight and mesh.is_winding_consistent
    assert max(float(p.vertices[:, 2].max()) for p in built.primitives) == pytest.approx(9.0, abs=0.01)
    roof = next(p for p in built.primitives if p.material == ROOF)
    assert (roof.normals[:, 2] >= 0).all()
    # Between the gabled roof (straight slopes) and the walls carried up to the ridge.
    gabled = solid(build(FOOTPRINTS[footprint], 0.0, 6.0, "gabled", 3.0, [3.0])).volume
    area = solid(build(FOOTPRINTS[footprint], 0.0, 6.0, "flat", 0.0)).volume / 6.0
    assert gabled < mesh.volume < area * 9.0
    if footprint == "L":  # equal wings: the profile's area over the straight slope's, exactly
        share = {"gambrel": 0.66, "round": None}[shape]
        if share is not None:
            assert mesh.volume - area * 6.0 == pytest.approx((gabled - area * 6.0) * share / 0.5, rel=1e-6)


def _near_rect() -> np.ndarray:
    """RECT with one corner 0.1 mm off square: the skeleton's way, not the closed form's
    (its area, and so its volume, is 8.3e-6 larger)."""
    from vcm_building_creator import shapes
    from vcm_building_creator.skeleton import points_of

    near = RECT.copy()
    near[2] = [10.0, 6.0 + 1e-4]
    assert shapes._rectangular(points_of(RECT), []) and not shapes._rectangular(points_of(near), [])
    return near


@pytest.mark.parametrize("shape", ["gambrel", "round"])
def test_profiled_roof_on_a_rectangle_matches_the_closed_form(shape):
    closed_form = solid(build(RECT, 0.0, 6.0, shape, 3.0)).volume
    general = build(_near_rect(), 0.0, 6.0, shape, 3.0)
    mesh = solid(general)
    assert general.shape == shape and mesh.is_watertight
    assert mesh.volume == pytest.approx(closed_form * (1 + 8.3e-6), rel=1e-6)


@pytest.mark.parametrize("footprint", ["L", "T", "U"])
def test_half_hipped_on_l_t_u_footprints(footprint):
    ring = FOOTPRINTS[footprint]
    built = build(ring, 0.0, 6.0, "half_hipped", 3.0, [3.0])
    assert built.shape == "half_hipped" and is_closed(built.primitives)
    assert max(float(p.vertices[:, 2].max()) for p in built.primitives) == pytest.approx(9.0, abs=0.01)
    walls = np.concatenate([p.vertices for p in built.primitives if p.material >= FLOOR])
    assert walls[:, 2].max() == pytest.approx(7.5)  # the gables stop at half the roof's height
    # A half-hip cuts less off the gabled roof than a full hip does.
    volume = solid(built).volume
    assert solid(build(ring, 0.0, 6.0, "hipped", 3.0)).volume < volume
    assert volume < solid(build(ring, 0.0, 6.0, "gabled", 3.0)).volume


def test_half_hipped_from_the_skeleton_matches_the_closed_form_on_a_rectangle():
    closed_form = solid(build(RECT, 0.0, 6.0, "half_hipped", 3.0)).volume
    general = build(_near_rect(), 0.0, 6.0, "half_hipped", 3.0)
    assert general.shape == "half_hipped" and is_closed(general.primitives)
    assert solid(general).volume == pytest.approx(closed_form * (1 + 8.3e-6), rel=1e-6)


@pytest.mark.parametrize("shape", SHAPES + ("gambrel", "round", "half_hipped", "saltbox", "dome"))
def test_corners_on_straight_sides_and_a_repeated_first_corner_close(shape):
    # OSM outlines often have a corner on a straight side (a node shared with the
    # neighbour) and GIS rings repeat their first corner: the walls follow the same
    # cleaned ring as the roof's wall tops.
    for ring in ([[0, 0], [10, 0], [20, 0], [20, 6], [6, 6], [6, 16], [0, 16], [0, 0]],
                 [[0, 0], [5, 0], [10, 0], [10, 6], [0, 6]]):
        built = build(np.array(ring, float), 0.0, 6.0, shape, 3.0, [3.0])
        assert is_closed(built.primitives), (shape, ring)
        assert solid(built).is_watertight


@pytest.mark.parametrize("shape", SHAPES + ("gambrel", "round", "half_hipped", "saltbox", "dome"))
def test_footprints_off_the_grid_close_too(shape):
    # A T turned and scaled off integer coordinates: its straight sides have collinear
    # corners whose floor slivers must stay, and a rectangle's closed-form roofs must
    # meet the walls at the very corners.
    turn = np.radians(37.0)
    rot = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    spike = np.array([[0, 0], [10, 0], [10, 10], [5.0, 10], [5.0, 30], [4.9, 10], [0, 10]], float)
    # (a thin spike: its skeleton face has a corner where the ring runs straight on)
    for footprint in (FOOTPRINTS["T"] * 1.37 @ rot.T + (385012.3, 12.7), RECT * 0.83 @ rot.T, spike):
        built = build(footprint - footprint.mean(axis=0), 0.0, 9.0, shape, 3.0, [3.0, 6.0])
        assert is_closed(built.primitives), (shape, built.shape)


def test_a_shed_whose_wall_top_ends_a_rounding_off_the_eaves_closes():
    # An L from the benchmark city (tagged skillion): its wall tops end 6e-14 m below
    # the eaves, so the gable fan over them had slivers of a near-zero edge, joined to
    # nothing, that left it open.
    outline = np.array([[5652.63125597184, 462.38513076518893], [5677.63112088641, 478.6592994265164],
                        [5664.611784772101, 498.65919108015464], [5657.111825705284, 493.77694000916017],
                        [5665.248910531543, 481.27700804092467], [5655.2489648233, 474.7673404537481],
                        [5647.1118804261905, 487.26727221804634], [5639.611921574221, 482.38502160307826]])
    built = build(outline, 0.0, 16.94 - 3.0, "shed", 3.0, [3.0, 6.0, 9.0, 12.0], uvs=False)
    assert built.shape == "shed"
    assert is_closed(built.primitives)


#: A T from the benchmark city whose arms are all about as wide: every wavefront collapses
#: at once, and near-antiparallel edges meet there.
EVEN_T = np.array([[1480.7651224254341, -582.4558162167282], [1498.3243177431534, -581.8449620465825],
                   [1498.1716041711516, -577.4551631177072], [1491.5869058333794, -577.6842335092275],
                   [1491.2814785408975, -568.9046358086787], [1486.8916797176503, -569.057349504522],
                   [1487.1971070060015, -577.8369471031023], [1480.6124088616036, -578.0660174889576]])


@pytest.mark.parametrize("shape", ["hipped", "gabled"])
def test_a_t_whose_arms_collapse_at_once_gets_its_roof(shape):
    # Unless it stays put (kernel.ANTIPARALLEL_SINE), the wavefront corner between
    # near-antiparallel edges shoots off along the ridge (its speed 2 / det, some 1e8)
    # and leaves the roof open.
    built = build(EVEN_T, 0.0, 21.32 - 3.0, shape, 3.0, [3.0 * k for k in range(1, 7)], uvs=False)
    assert built.shape == shape
    assert is_closed(built.primitives)
    top = max(float(p.vertices[:, 2].max()) for p in built.primitives)
    assert top == pytest.approx(21.32, abs=0.01)


def test_a_hipped_roof_that_does_not_close_falls_back(monkeypatch):
    # With the skeleton's antiparallel tolerance back at rounding level, the T's hipped
    # roof does not close: the closure check catches it and the building takes a flat top.
    monkeypatch.setattr(kernel, "ANTIPARALLEL_SINE", 1e-12)
    built = build(EVEN_T, 0.0, 21.32 - 3.0, "hipped", 3.0, [3.0 * k for k in range(1, 7)], uvs=False)
    assert is_closed(built.primitives)
    assert built.shape == "flat"
    assert built.reason == "hipped: the roof does not close over this footprint's skeleton"  # the shape named once


def test_flat_mesh_drops_triangles_with_two_corners_in_one_place():
    mesh = FlatMesh(FLOOR)
    mesh.add(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    mesh.add(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1e-10)  # two corners a tenth of a nanometre apart
    mesh.add(0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0)  # a sliver over collinear corners: it stays
    prim = mesh.primitive()
    assert prim.triangle_count == 2
    assert prim.vertices.tolist()[3:] == [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0]]
    # the sliver takes the mean normal of the rest; every normal has unit length
    assert prim.normals.tolist() == [[0.0, 0.0, 1.0]] * 6


@pytest.mark.parametrize("shape", ["gambrel", "saltbox", "half_hipped", "round"])
def test_rectangle_only_shapes_are_closed(shape):
    built = build(RECT, 0.0, 6.0, shape, 3.0, [3.0])
    mesh = solid(built)
    assert built.shape == shape and mesh.is_watertight and mesh.is_winding_consistent
    assert max(float(p.vertices[:, 2].max()) for p in built.primitives) == pytest.approx(9.0, abs=0.01)
    roof = next(p for p in built.primitives if p.material == ROOF)
    assert (roof.normals[:, 2] > 0).all()


def test_saltbox_and_half_hipped_volumes():
    saltbox = solid(build(RECT, 0.0, 6.0, "saltbox", 3.0))
    assert saltbox.volume == pytest.approx(60 * 6 + 6 * 3 / 2 * 10)  # any triangle over the span: W h / 2
    half = solid(build(RECT, 0.0, 6.0, "half_hipped", 3.0))
    full_gable = 60 * 6 + 6 * 3 / 2 * 10
    # Each half-hip cuts a pyramid off the gabled prism: base (W/2) wide at the gable's top, run W/4, height H/2.
    cut = 2 * (1 / 3) * (0.5 * 3.0 * 1.5) * 3.0 * 0.5 / 1.0
    assert half.volume < full_gable and half.volume == pytest.approx(full_gable - cut, rel=0.02)


def _ridge_direction(built):
    """Unit (east, north) direction of the top edge of the roof (its ridge)."""
    roof = next(p for p in built.primitives if p.material == ROOF)
    v = roof.vertices
    top = v[np.abs(v[:, 2] - v[:, 2].max()) < 1e-6][:, :2]
    d = top.max(axis=0) - top.min(axis=0)
    return d / np.linalg.norm(d)


@pytest.mark.parametrize("shape", ["gabled", "round", "gambrel", "saltbox", "half_hipped"])
def test_orientation_across_turns_the_ridge(shape):
    from vcm_building_creator.solid import Orientation

    along = build(RECT, 0.0, 6.0, shape, 3.0)
    across = build(RECT, 0.0, 6.0, shape, 3.0, orientation=Orientation(across=True))
    assert abs(_ridge_direction(along)[0]) > 0.99  # RECT is long east-west: the ridge too
    assert abs(_ridge_direction(across)[1]) > 0.99
    mesh = solid(across)
    assert mesh.is_watertight and mesh.is_winding_consistent
    top = max(float(p.vertices[:, 2].max()) for p in across.primitives)
    assert top == pytest.approx(9.0, abs=0.01)
    if shape == "gabled":  # a triangular prism across a 10 x 6 rectangle: 10 * 3 / 2 * 6
        assert mesh.volume == pytest.approx(10 * 6 * 6 + 10 * 3 / 2 * 6, rel=1e-6)


@pytest.mark.parametrize(("direction", "low"), [(0.0, "north"), (90.0, "east"), (180.0, "south"), (270.0, "west")])
def test_roof_direction_points_a_shed_roof_downhill(direction, low):
    from vcm_building_creator.solid import Orientation

    built = build(RECT, 0.0, 6.0, "shed", 3.0, orientation=Orientation(direction_deg=direction))
    roof = next(p for p in built.primitives if p.material == ROOF).vertices
    lowest = roof[roof[:, 2] < roof[:, 2].min() + 1e-6][:, :2].mean(axis=0)
    centre = RECT.mean(axis=0)
    axis = {"north": (0, 1), "east": (1, 0), "south": (0, -1), "west": (-1, 0)}[low]
    assert float(np.dot(lowest - centre, axis)) > 0
    assert solid(built).is_watertight


def test_roof_direction_and_orientation_tags_parse():
    from vcm_building_creator.tags import roof_across, roof_direction

    assert roof_direction({"roof:direction": "SW"}) == 225.0
    assert roof_direction({"roof:direction": "370"}) == 10.0
    assert roof_direction({"roof:direction": "uphill"}) is None
    assert roof_direction({"roof:direction": "nan"}) is None
    assert roof_across({"roof:orientation": "Across"}) and not roof_across({"roof:orientation": "along"})


def test_ear_clipping_covers_each_polygon_once():
    from vcm_building_creator.shapes import _ear_clip, _flat_triangles

    rng = np.random.default_rng(7)
    clipped = 0
    for k in range(300):
        n = int(rng.integers(3, 20))
        ang = np.sort(rng.uniform(0, 2 * np.pi, n))
        ring = np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(3, 12, n)[:, None] + [385000.0, 6672000.0]
        if k % 2:
            ring = ring[::-1]  # either winding
        xy = [(float(x), float(y)) for x, y in ring]
        tris = _ear_clip(xy)
        if tris is None:
            continue
        clipped += 1
        assert tris == _flat_triangles(xy, [len(xy)]) and len(tris) == n - 2
        pts = np.array(xy) - xy[0]
        corners = pts[np.array(tris)]  # (n - 2, 3, 2)
        u, v = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
        cross = (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]).tolist()
        assert min(cross) > 0  # counter-clockwise, none flat
        area = 0.5 * abs(float(np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])))
        assert sum(cross) / 2 == pytest.approx(area, rel=1e-9)
        # each side of the ring once, each cut twice: the triangles tile the polygon
        edges: dict = {}
        for a, b, c in tris:
            for e in ((a, b), (b, c), (c, a)):
                edges[frozenset(e)] = edges.get(frozenset(e), 0) + 1
        sides = {frozenset((i, (i + 1) % n)) for i in range(n)}
        assert all(edges[s] == 1 for s in sides) and all(v == 2 for e, v in edges.items() if e not in sides)
    assert clipped > 250
    # a flat corner (a T's straight side) is left to earcut
    assert _ear_clip([(0.0, 0.0), (5.0, 0.0), (10.0, 0.0), (10.0, 4.0), (0.0, 4.0)]) is None
