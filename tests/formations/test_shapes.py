"""Exact geometry of every formation shape, for many swarm sizes."""

import itertools
import math
import time

import numpy as np
import pytest
from scipy.spatial import cKDTree

from skysim.formations import shapes
from skysim.formations.shapes import SHAPES

NS = [1, 2, 3, 4, 5, 7, 8, 10, 30, 1000]
EXTRA = {"polygon": {"sides": 6}, "letter": {"text": "SKY"}}


def call(name, n, **params):
    return SHAPES[name](n, **{**EXTRA.get(name, {}), **params})


def radial(points):
    return np.hypot(points[:, 0], points[:, 1])


def on_polyline(points, corners, tol=1e-9):
    """True where a 2-D point lies on the closed polyline through ``corners``."""
    a, b = corners, np.roll(corners, -1, axis=0)
    ab = b - a
    t = np.clip(((points[:, None, :] - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    gap = np.linalg.norm(points[:, None, :] - (a + t[..., None] * ab), axis=-1)
    return gap.min(axis=1) < tol


@pytest.mark.parametrize("name", sorted(SHAPES))
@pytest.mark.parametrize("n", NS)
def test_every_shape_gives_n_distinct_finite_points(name, n):
    points = call(name, n)
    assert points.shape == (n, 3) and points.dtype == np.float64
    assert np.isfinite(points).all()
    if n > 1:
        assert cKDTree(points).query(points, k=2)[0][:, 1].min() > 1e-6


@pytest.mark.parametrize("name", ["grid", "line", "v"])
@pytest.mark.parametrize("n", NS)
def test_box_shapes_have_their_bounding_box_centre_at_the_origin(name, n):
    points = call(name, n)
    np.testing.assert_allclose(points.min(axis=0) + points.max(axis=0), 0.0, atol=1e-12)


@pytest.mark.parametrize("name", sorted(shapes.FLAT_SHAPES))
def test_flat_shapes_lie_in_the_xy_plane(name):
    assert np.all(call(name, 30)[:, 2] == 0.0)


@pytest.mark.parametrize("n", NS)
def test_circle_is_exact_and_evenly_spaced(n):
    points = shapes.circle(n, radius=3.0)
    np.testing.assert_allclose(radial(points), 3.0, rtol=1e-12)
    np.testing.assert_allclose(points[0], [3.0, 0.0, 0.0], atol=1e-12)
    if n > 1:
        chords = np.linalg.norm(points - np.roll(points, -1, axis=0), axis=1)
        np.testing.assert_allclose(chords, 2 * 3.0 * math.sin(math.pi / n), rtol=1e-9)


def test_line_runs_along_y_with_the_spacing_or_the_length():
    points = shapes.line(5, spacing=0.5)
    np.testing.assert_allclose(points[:, 1], [1.0, 0.5, 0.0, -0.5, -1.0])
    assert np.all(points[:, [0, 2]] == 0.0)
    np.testing.assert_allclose(np.diff(shapes.line(11, length=4.0)[:, 1]), -0.4)
    np.testing.assert_allclose(shapes.line(1, length=4.0), [[0.0, 0.0, 0.0]])


@pytest.mark.parametrize(("n", "expected"), [(1, (1, 1)), (2, (1, 2)), (10, (3, 4)),
                                             (30, (5, 6)), (36, (6, 6)), (1000, (32, 32))])
def test_grid_size_is_near_square(n, expected):
    rows, cols = shapes.grid_size(n)
    assert (rows, cols) == expected and rows * cols >= n


def test_grid_5x6_has_rows_along_x_and_columns_along_y():
    points = shapes.grid(30, rows=5, cols=6, spacing=1.5)
    xs, ys = np.unique(points[:, 0]), np.unique(points[:, 1])
    assert len(xs) == 5 and len(ys) == 6
    np.testing.assert_allclose(np.diff(xs), 1.5)
    np.testing.assert_allclose(np.diff(ys), 1.5)
    # Row-major: the first six drones form the front row (+X), column 0 on the left (+Y).
    np.testing.assert_allclose(points[:6, 0], 3.0)
    np.testing.assert_allclose(points[:6, 1], [3.75, 2.25, 0.75, -0.75, -2.25, -3.75])


def test_grid_with_spare_places_fills_row_major():
    points = shapes.grid(8, rows=3, cols=3)
    rows = np.round(points[:, 0], 9)
    assert [np.sum(rows == x) for x in np.unique(rows)[::-1]] == [3, 3, 2]
    assert shapes.grid(4, rows=1).shape == (4, 3)
    assert len(np.unique(shapes.grid(6, cols=2)[:, 0])) == 3


def test_grid_too_small_is_a_value_error_saying_so():
    with pytest.raises(ValueError, match="a 5×6 grid has 30 places but the swarm has 40 drones"):
        shapes.grid(40, rows=5, cols=6)


@pytest.mark.parametrize("sides", [3, 4, 5, 6, 8])
@pytest.mark.parametrize("per_edge", [0, 1, 3])
def test_polygon_has_its_vertices_and_equal_steps_on_the_perimeter(sides, per_edge):
    n = sides * (per_edge + 1)
    points = shapes.polygon(n, sides, radius=2.0)
    corners = 2.0 * np.column_stack([np.cos(2 * np.pi * np.arange(sides) / sides),
                                     np.sin(2 * np.pi * np.arange(sides) / sides)])
    np.testing.assert_allclose(points[:sides, :2], corners, atol=1e-12)
    assert on_polyline(points[:, :2], corners).all()
    order = np.argsort(np.mod(np.arctan2(points[:, 1], points[:, 0]), 2 * np.pi))
    ring = points[order]
    steps = np.linalg.norm(ring - np.roll(ring, -1, axis=0), axis=1)
    side = 2 * 2.0 * math.sin(math.pi / sides)
    np.testing.assert_allclose(steps, side / (per_edge + 1), rtol=1e-9)


@pytest.mark.parametrize("n", [1, 2, 5, 7, 11, 100])
def test_polygon_points_are_on_the_perimeter_for_any_n(n):
    points = shapes.polygon(n, 5, side=1.0)
    corners = shapes.polygon(5, 5, side=1.0)[:, :2]
    np.testing.assert_allclose(np.linalg.norm(corners[0] - corners[1]), 1.0)
    assert on_polyline(points[:, :2], corners).all()


def test_fewer_drones_than_vertices_take_evenly_spread_vertices():
    np.testing.assert_allclose(shapes.square(2, side=2.0)[:, :2], [[1, 1], [-1, -1]],
                               atol=1e-12)


def test_triangle_with_three_drones_is_equilateral_with_a_vertex_at_plus_x():
    points = shapes.triangle(3, side=2.0)
    d = [np.linalg.norm(points[i] - points[j]) for i, j in itertools.combinations(range(3), 2)]
    np.testing.assert_allclose(d, 2.0)
    assert points[0, 0] > 0 and abs(points[0, 1]) < 1e-12


def test_square_has_axis_aligned_edges():
    points = shapes.square(20, side=3.0)
    np.testing.assert_allclose(np.sort(np.abs(points[:4, :2]).ravel()), 1.5)
    on_edge = np.isclose(np.abs(points[:, 0]), 1.5) | np.isclose(np.abs(points[:, 1]), 1.5)
    assert on_edge.all() and np.abs(points[:, :2]).max() <= 1.5 + 1e-12
    np.testing.assert_allclose(shapes.square(4)[:, :2].max(axis=0), 1.0)  # default side 2 m


@pytest.mark.parametrize("n", [1, 3, 5, 10, 15, 23, 200])
def test_star_tips_first_at_the_outer_radius_and_all_on_the_outline(n):
    points = shapes.star(n, points=5, outer_radius=2.0)
    tips = min(n, 5)
    np.testing.assert_allclose(radial(points[:tips]), 2.0, rtol=1e-12)
    angles = np.arange(10) * np.pi / 5
    corners = np.column_stack([np.cos(angles), np.sin(angles)]) * np.where(
        np.arange(10) % 2, 2.0 * shapes.STAR_INNER_RATIO, 2.0)[:, None]
    assert on_polyline(points[:, :2], corners).all()
    assert radial(points).min() >= 2.0 * shapes.STAR_INNER_RATIO - 1e-12


def test_ten_drone_star_is_tips_then_notches():
    points = shapes.star(10, outer_radius=2.0, inner_radius=0.8)
    np.testing.assert_allclose(radial(points[:5]), 2.0)
    np.testing.assert_allclose(radial(points[5:]), 0.8)


@pytest.mark.parametrize("n", NS + [10_000])
def test_sphere_points_are_exactly_on_the_radius(n):
    points = shapes.sphere(n, radius=2.0)
    np.testing.assert_allclose(np.linalg.norm(points, axis=1), 2.0, rtol=1e-12)
    if n >= 30:
        assert np.abs(points.mean(axis=0)).max() < 0.2


def test_cube_vertices_are_the_eight_corners():
    corners = shapes.cube(8, side=2.0)
    assert {tuple(c) for c in corners} == set(itertools.product([-1.0, 1.0], repeat=3))
    tetra = shapes.cube(4, side=2.0)
    d = [np.linalg.norm(tetra[i] - tetra[j]) for i, j in itertools.combinations(range(4), 2)]
    np.testing.assert_allclose(d, 2 * math.sqrt(2))
    np.testing.assert_allclose(shapes.cube(3, side=2.0), corners[:3])


@pytest.mark.parametrize("n", [9, 26, 27, 30, 100, 1000])
def test_cube_surface_points_lie_on_the_faces(n):
    points = shapes.cube(n, side=3.0)
    np.testing.assert_allclose(np.abs(points).max(axis=1), 1.5, rtol=1e-12)
    assert cKDTree(points).query(points, k=2)[0][:, 1].min() > 0.1


def test_cube_surface_of_26_is_the_3x3x3_shell():
    points = shapes.cube(26, side=2.0, mode="surface")
    expected = {p for p in itertools.product([-1.0, 0.0, 1.0], repeat=3) if p != (0, 0, 0)}
    assert {tuple(p) for p in np.round(points, 12) + 0.0} == expected


def test_cube_lattice_fills_the_cube_nearest_the_centre_first():
    full = shapes.cube(27, side=2.0, mode="lattice")
    assert {tuple(p) for p in np.round(full, 12) + 0.0} == set(
        itertools.product([-1.0, 0.0, 1.0], repeat=3))
    blob = shapes.cube(19, side=2.0, mode="lattice")  # centre, 6 faces, 12 edges of 3x3x3
    np.testing.assert_allclose(blob[0], 0.0)
    np.testing.assert_allclose(np.sort(np.linalg.norm(blob, axis=1))[[1, 6, 7, 18]],
                               [1, 1, math.sqrt(2), math.sqrt(2)])
    np.testing.assert_allclose(blob.mean(axis=0), 0.0, atol=1e-12)
    assert np.abs(shapes.cube(1, mode="lattice")).max() == 0.0


@pytest.mark.parametrize("n", [1, 2, 5, 12, 30, 1000])
def test_tree_is_a_tip_over_cone_rings(n):
    points = shapes.tree(n, height=3.0, base_radius=1.5)
    np.testing.assert_allclose(points[0], [0.0, 0.0, 1.5])
    rings = points[1:]
    if n > 1:
        np.testing.assert_allclose(rings[:, 2].min(), -1.5)
        np.testing.assert_allclose(radial(rings[rings[:, 2] == rings[:, 2].min()]), 1.5)
        np.testing.assert_allclose(radial(rings), 1.5 * (1.5 - rings[:, 2]) / 3.0, atol=1e-12)


def test_tree_shares_drones_by_ring_circumference():
    points = shapes.tree(31, tiers=3)
    counts = [np.sum(np.isclose(points[1:, 2], z)) for z in (-1.5, -0.5, 0.5)]
    assert counts == [15, 10, 5]
    assert shapes.cone is shapes.tree


@pytest.mark.parametrize("n", [1, 2, 5, 13, 30, 1000])
def test_pyramid_layers_are_squares_shrinking_to_the_apex(n):
    points = shapes.pyramid(n, base=3.0, height=2.0)
    np.testing.assert_allclose(points[0], [0.0, 0.0, 1.0])
    half = np.abs(points[1:, :2]).max(axis=1)
    np.testing.assert_allclose(half, 1.5 * (1.0 - points[1:, 2]) / 2.0, atol=1e-12)
    if n > 1:
        np.testing.assert_allclose(points[:, 2].min(), -1.0)


@pytest.mark.parametrize("n", [1, 2, 10, 100])
def test_helix_radius_height_and_start(n):
    points = shapes.helix(n, radius=1.5, height=3.0, turns=2.0)
    np.testing.assert_allclose(radial(points), 1.5, rtol=1e-12)
    if n > 1:
        np.testing.assert_allclose(points[0], [1.5, 0.0, -1.5], atol=1e-12)
        np.testing.assert_allclose(points[-1], [1.5, 0.0, 1.5], atol=1e-9)
        np.testing.assert_allclose(np.diff(points[:, 2]), 3.0 / (n - 1))


def test_v_formation_leader_in_front_arms_alternate_at_half_angle():
    points = shapes.v_formation(7, spacing=1.0, angle_deg=90.0)
    leader = points[0]
    assert leader[0] == points[:, 0].max()
    offsets = points[1:] - leader
    np.testing.assert_allclose(np.sign(offsets[:, 1]), [1, -1, 1, -1, 1, -1])
    np.testing.assert_allclose(np.degrees(np.arctan2(np.abs(offsets[:, 1]), -offsets[:, 0])),
                               45.0)
    np.testing.assert_allclose(np.linalg.norm(offsets, axis=1), [1, 1, 2, 2, 3, 3])


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_ten_thousand_drones_are_fast(name):
    call(name, 10_000)
    best = math.inf
    for _ in range(3):
        start = time.perf_counter()
        points = call(name, 10_000)
        best = min(best, time.perf_counter() - start)
    assert points.shape == (10_000, 3)
    assert best < 0.05


@pytest.mark.parametrize(("call_", "message"), [
    (lambda: shapes.circle(0), "whole number"),
    (lambda: shapes.circle(3.5), "whole number"),
    (lambda: shapes.circle(5, radius=-1.0), "radius must be positive"),
    (lambda: shapes.sphere(5, radius=float("nan")), "radius must be positive"),
    (lambda: shapes.line(5, spacing=0.0), "spacing"),
    (lambda: shapes.grid(5, rows=0), "rows"),
    (lambda: shapes.polygon(5, 2), "sides"),
    (lambda: shapes.polygon(5, 5, radius=1.0, side=1.0), "not both"),
    (lambda: shapes.star(10, inner_radius=3.0), "inner radius"),
    (lambda: shapes.cube(9, mode="vertices"), "8 corners"),
    (lambda: shapes.cube(9, mode="blob"), "unknown cube mode"),
    (lambda: shapes.tree(9, tiers=0), "tiers"),
    (lambda: shapes.helix(9, turns=0.0), "turns"),
    (lambda: shapes.v_formation(9, angle_deg=0.0), "angle"),
    (lambda: shapes.circle(4, radius="big"), "must be a number"),
])
def test_impossible_parameters_raise_value_error(call_, message):
    with pytest.raises(ValueError, match=message):
        call_()


def test_shape_tables_are_consistent():
    assert set(SHAPES) == {"circle", "line", "grid", "polygon", "triangle", "square", "star",
                           "sphere", "cube", "tree", "pyramid", "helix", "v", "rectangle",
                           "ellipse", "rings", "arc", "heart", "letter", "cylinder", "torus",
                           "tetrahedron", "octahedron"}
    assert set(shapes.FLAT_SHAPES) == {"circle", "line", "grid", "polygon", "triangle", "square",
                                       "star", "v", "rectangle", "ellipse", "rings", "arc",
                                       "heart", "letter"}
    assert set(shapes.BASED_SHAPES) == {"tree", "pyramid", "helix", "cylinder", "tetrahedron"}
    assert all(target in SHAPES for target in shapes.SHAPE_ALIASES.values())
