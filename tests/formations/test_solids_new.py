"""Cylinder, torus, tetrahedron and octahedron: exact geometry, any n, and the layout."""

import itertools
import math

import numpy as np
import pytest
from fitting import assert_fits_and_spaced

from skysim.config import Geofence
from skysim.formations import shapes
from skysim.formations.layout import FormationSpec, build_formation
from skysim.formations.primitives import min_spacing
from skysim.formations.shapes import SHAPES

FENCE = Geofence()
NEW_SOLIDS = ["cylinder", "torus", "tetrahedron", "octahedron"]


def on_segments(points, vertices, pairs, tol=1e-9):
    """True where a point lies on one of the segments ``pairs`` between ``vertices``."""
    a, b = vertices[pairs[:, 0]], vertices[pairs[:, 1]]
    ab = b - a
    t = np.clip(((points[:, None, :] - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    gap = np.linalg.norm(points[:, None, :] - (a + t[..., None] * ab), axis=-1)
    return gap.min(axis=1) < tol


@pytest.mark.parametrize("name", NEW_SOLIDS)
def test_every_n_from_1_to_1000_gives_distinct_points(name):
    for n in range(1, 1001):
        points = SHAPES[name](n)
        assert points.shape == (n, 3) and np.isfinite(points).all()
        assert n == 1 or min_spacing(points) > 1e-6, n


# -- cylinder ---------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1, 2, 3, 7, 30, 101, 1000])
def test_cylinder_radius_and_height_are_exact(n):
    points = shapes.cylinder(n, radius=1.2, height=2.5)
    np.testing.assert_allclose(np.hypot(points[:, 0], points[:, 1]), 1.2, rtol=1e-12)
    if n > 1:
        np.testing.assert_allclose([points[:, 2].min(), points[:, 2].max()], [-1.25, 1.25])
    else:
        np.testing.assert_allclose(points, [[1.2, 0.0, 0.0]])


def test_cylinder_rings_are_stacked_evenly_with_equal_counts():
    points = shapes.cylinder(22, radius=1.0, height=3.0, rings=4)
    levels, counts = np.unique(points[:, 2].round(9), return_counts=True)
    np.testing.assert_allclose(levels, [-1.5, -0.5, 0.5, 1.5])
    assert counts.tolist() == [6, 6, 5, 5]
    np.testing.assert_allclose(points[0], [1.0, 0.0, -1.5])  # bottom ring first, from +X
    second = points[np.isclose(points[:, 2], -0.5)]
    np.testing.assert_allclose(np.degrees(np.arctan2(second[0, 1], second[0, 0])), 30.0)


def test_cylinder_default_rings_make_ring_gaps_close_to_drone_gaps():
    points = shapes.cylinder(100, radius=1.5, height=3.0)
    levels = np.unique(points[:, 2].round(9))
    ring_gap = np.diff(levels)[0]
    drone_gap = 2 * math.pi * 1.5 / (100 / len(levels))
    assert 0.6 < ring_gap / drone_gap < 1.6


# -- torus ------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1, 2, 5, 30, 400, 1000])
def test_torus_points_are_minor_radius_from_the_tube_centre_line(n):
    points = shapes.torus(n, major_radius=3.0, minor_radius=0.8)
    rho = np.hypot(points[:, 0], points[:, 1])
    np.testing.assert_allclose(np.hypot(rho - 3.0, points[:, 2]), 0.8, rtol=1e-12)
    if n >= 30:
        assert np.abs(points.mean(axis=0)).max() < 0.1 * 3.0


def test_torus_is_spread_evenly_over_its_surface():
    n, big, small = 2000, 3.0, 1.0
    points = shapes.torus(n, big, small)
    gaps = np.sort(np.linalg.norm(points[:, None] - points[None], axis=-1), axis=1)[:, 1]
    expected = math.sqrt(4 * math.pi**2 * big * small / n)  # side of each drone's patch
    assert 0.5 * expected < gaps.min() and np.median(gaps) < 1.3 * expected
    outer = np.hypot(points[:, 0], points[:, 1]) > big  # the outer half has more area
    share = (big + 2 * small / math.pi) / (2 * big)
    assert outer.mean() == pytest.approx(share, abs=0.03)


# -- tetrahedron and octahedron ---------------------------------------------------------


def test_tetrahedron_vertices_are_side_apart_base_flat_apex_up():
    vertices = shapes.tetrahedron(4, side=3.0)
    distances = [np.linalg.norm(a - b) for a, b in itertools.combinations(vertices, 2)]
    np.testing.assert_allclose(distances, 3.0, rtol=1e-12)
    height = 3.0 * math.sqrt(2 / 3)
    np.testing.assert_allclose(vertices[:3, 2], -height / 2)
    np.testing.assert_allclose(vertices[3], [0.0, 0.0, height / 2], atol=1e-12)
    assert vertices[0, 0] > 0 and vertices[0, 1] == pytest.approx(0.0)


@pytest.mark.parametrize("n", [1, 2, 3, 5, 10, 11, 31, 500])
def test_tetrahedron_has_its_vertices_first_and_the_rest_on_its_edges(n):
    vertices = shapes.tetrahedron(4, side=2.0)
    points = shapes.tetrahedron(n, side=2.0)
    np.testing.assert_allclose(points[: min(n, 4)], vertices[: min(n, 4)])
    assert on_segments(points, vertices, np.array(list(itertools.combinations(range(4), 2)))
                       ).all()


def test_tetrahedron_with_one_drone_per_edge_has_them_at_the_middles():
    points = shapes.tetrahedron(10, side=2.0)
    assert min_spacing(points) == pytest.approx(1.0)
    middles = {tuple(np.round((points[a] + points[b]) / 2, 9) + 0.0)
               for a, b in itertools.combinations(range(4), 2)}
    assert {tuple(p) for p in np.round(points[4:], 9) + 0.0} == middles


def test_octahedron_vertices_on_the_axes_adjacent_ones_side_apart():
    vertices = shapes.octahedron(6, side=2.0)
    half = 2.0 / math.sqrt(2)
    np.testing.assert_allclose(np.abs(vertices).max(axis=1), half)
    distances = sorted(np.linalg.norm(a - b) for a, b in itertools.combinations(vertices, 2))
    np.testing.assert_allclose(distances[:12], 2.0)
    np.testing.assert_allclose(distances[12:], 2.0 * math.sqrt(2))
    np.testing.assert_allclose(shapes.octahedron(4, side=2.0)[:, 2], 0.0)  # the middle square


@pytest.mark.parametrize("n", [7, 18, 30, 1000])
def test_octahedron_extra_drones_lie_on_its_twelve_edges(n):
    vertices = shapes.octahedron(6, side=2.0)
    pairs = np.array([(a, b) for a, b in itertools.combinations(range(6), 2)
                      if np.linalg.norm(vertices[a] - vertices[b]) < 2.5])
    assert len(pairs) == 12
    points = shapes.octahedron(n, side=2.0)
    assert on_segments(points, vertices, pairs).all()
    if n == 18:
        assert min_spacing(points) == pytest.approx(1.0)


# -- errors -----------------------------------------------------------------------------


@pytest.mark.parametrize(("make", "message"), [
    (lambda: shapes.cylinder(5, radius=0.0), "radius must be positive"),
    (lambda: shapes.cylinder(5, rings=0), "rings must be a whole number"),
    (lambda: shapes.cylinder(3, rings=4), "4 rings needs at least 4 drones"),
    (lambda: shapes.torus(5, major_radius=1.0, minor_radius=1.0), "below its major radius"),
    (lambda: shapes.torus(5, minor_radius=-1.0), "minor_radius must be positive"),
    (lambda: shapes.tetrahedron(5, side=float("nan")), "side must be positive"),
    (lambda: shapes.octahedron(5, side="big"), "must be a number"),
])
def test_impossible_parameters_raise_value_error(make, message):
    with pytest.raises(ValueError, match=message):
        make()


# -- layout -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", NEW_SOLIDS)
@pytest.mark.parametrize("n", [1, 2, 3, 4, 6, 10, 20, 30, 100, 1000])
def test_default_solids_fit_and_are_at_least_a_metre_apart(name, n):
    formation = build_formation(FormationSpec(name), n, FENCE, 0.8)
    assert_fits_and_spaced(formation, FENCE)


@pytest.mark.parametrize("name", ["cylinder", "tetrahedron"])
def test_based_solids_stand_on_the_given_altitude(name):
    formation = build_formation(FormationSpec(name, altitude=1.0), 20, FENCE, 0.8)
    assert formation.points[:, 2].min() == pytest.approx(1.0)


def test_cylinder_axis_lays_it_down_along_x():
    points = build_formation(FormationSpec("cylinder", {"radius": 1.0, "height": 4.0},
                                           axis="x"), 40, FENCE, 0.8).points
    np.testing.assert_allclose(np.ptp(points[:, 0]), 4.0)
    centre = points[:, 1:].mean(axis=0)
    np.testing.assert_allclose(np.linalg.norm(points[:, 1:] - [0.0, centre[1]], axis=1), 1.0)


def test_torus_is_centred_at_its_given_altitude():
    formation = build_formation(FormationSpec("torus", {"major_radius": 2.0,
                                                        "minor_radius": 0.5}, altitude=3.0),
                                60, FENCE, 0.8)
    rho = np.hypot(formation.points[:, 0], formation.points[:, 1])
    np.testing.assert_allclose(np.hypot(rho - 2.0, formation.points[:, 2] - 3.0), 0.5)
