"""The drone directly opposite: exact against brute force and a dense assignment, on every
path (symmetric bijection, lattice staircase, its shortest-path finish, dense, sparse)."""

import itertools

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

from skysim.formations import opposite, shapes, staircase
from skysim.formations.opposite import opposite_permutation
from skysim.formations.staircase import staircase_matching
from skysim.spawn import spawn_grid


def is_involution(perm):
    return np.array_equal(perm[perm], np.arange(len(perm)))


def assignment_cost(points, perm):
    mirrored = 2 * points.mean(axis=0) - points
    return float(((points[perm] - mirrored) ** 2).sum())


def dense_optimum(points):
    mirrored = 2 * points.mean(axis=0) - points
    cost = cdist(mirrored, points, "sqeuclidean")
    return float(cost[linear_sum_assignment(cost)].sum())


def test_opposite_on_a_ten_drone_circle_is_the_half_turn():
    points = shapes.circle(10, radius=3.0) + [1.0, 2.0, 2.0]
    perm = opposite_permutation(points)
    np.testing.assert_array_equal(perm, (np.arange(10) + 5) % 10)
    assert is_involution(perm)


def test_opposite_on_a_5x6_grid_is_the_point_reflection():
    points = shapes.grid(30, rows=5, cols=6) + [0.0, 0.0, 2.0]
    perm = opposite_permutation(points)
    assert is_involution(perm)
    centre = points.mean(axis=0)
    np.testing.assert_allclose(points[perm], 2 * centre - points, atol=1e-12)


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("n", [1, 2, 3, 5, 7])
def test_opposite_matches_brute_force(n, seed):
    points = np.random.default_rng(seed).uniform(-2.0, 2.0, size=(n, 3))
    perm = opposite_permutation(points)
    assert sorted(perm) == list(range(n))
    best = min(assignment_cost(points, np.array(p)) for p in itertools.permutations(range(n)))
    assert assignment_cost(points, perm) == pytest.approx(best, abs=1e-9)


@pytest.mark.parametrize("n", [2, 5, 7, 8])
def test_opposite_on_small_lattices_matches_brute_force(n):
    points = spawn_grid(n) * [1.0, 1.0, 1.0]
    points[:, 2] += np.arange(n) % 2  # two layers, unevenly filled
    best = min(assignment_cost(points, np.array(p)) for p in itertools.permutations(range(n)))
    assert assignment_cost(points, opposite_permutation(points)) == pytest.approx(best, abs=1e-9)


@pytest.mark.parametrize("n", [37, 137, 500, 534, 624, 700, 883, 999, 1000])
def test_the_lattice_path_is_exact_on_the_spawn_grid(n):
    # Three layers from 883 on, the top one part-filled.
    points = spawn_grid(n)
    perm = staircase_matching(points)
    assert perm is not None, "the lattice path should apply"
    assert sorted(perm) == list(range(n))
    assert assignment_cost(points, perm) == pytest.approx(dense_optimum(points), abs=1e-6)
    np.testing.assert_array_equal(opposite_permutation(points), perm)


@pytest.mark.parametrize("seed", range(12))
def test_the_lattice_path_is_exact_on_random_partial_lattices(seed):
    rng = np.random.default_rng(seed)
    cells = np.array(list(itertools.product(range(6), range(5), range(3))), float)
    points = cells[rng.choice(len(cells), size=rng.integers(8, 60), replace=False)]
    perm = staircase_matching(points * 0.5 + [1.0, -2.0, 1.0])
    if perm is not None:  # None: more than MAX_LEFT_OVER drones left over
        assert sorted(perm) == list(range(len(points)))
        assert assignment_cost(points, perm) == pytest.approx(dense_optimum(points), abs=1e-9)
    assert assignment_cost(points, opposite_permutation(points)) == pytest.approx(
        dense_optimum(points), abs=1e-9)


def bound_of(points):
    centred = points - points.mean(axis=0)
    ordered = np.sort(centred, axis=0)
    return float(((ordered + ordered[::-1]) ** 2).sum())


def test_random_partial_lattices_exercise_the_shortest_path_finish():
    # Below the bound's reach, one permutation short of the allowed pairs' matching.
    rng = np.random.default_rng(0)
    cells = np.array(list(itertools.product(range(7), range(6), range(2))), float)
    finished = 0
    for _ in range(40):
        points = cells[rng.choice(len(cells), size=rng.integers(20, 80), replace=False)]
        optimum = dense_optimum(points)
        perm = staircase_matching(points)
        if perm is not None and bound_of(points) < optimum - 1e-9:
            finished += 1
            assert sorted(perm) == list(range(len(points)))
            assert assignment_cost(points, perm) == pytest.approx(optimum, abs=1e-9)
    assert finished >= 10


SPAWN_SIZES_BELOW_THE_BOUND = [535, *range(553, 560), *range(571, 584), *range(593, 604),
                               *range(615, 624)]


@pytest.mark.parametrize("n", SPAWN_SIZES_BELOW_THE_BOUND)
def test_where_the_bound_is_out_of_reach_the_shortest_paths_finish_exactly(n):
    points = spawn_grid(n)   # a part-filled second layer
    optimum = dense_optimum(points)
    assert bound_of(points) < optimum - 1e-9
    perm = staircase_matching(points)
    assert perm is not None, "the lattice path should finish the matching"
    assert sorted(perm) == list(range(n))
    assert assignment_cost(points, perm) == pytest.approx(optimum, abs=1e-6)
    np.testing.assert_array_equal(opposite_permutation(points), perm)


def test_with_too_many_left_over_the_dense_solver_answers(monkeypatch):
    points = spawn_grid(578)   # six drones left over by the allowed pairs
    monkeypatch.setattr(staircase, "MAX_LEFT_OVER", 2)
    assert staircase_matching(points) is None
    assert assignment_cost(points, opposite_permutation(points)) == pytest.approx(
        dense_optimum(points), abs=1e-6)


def test_off_a_lattice_the_dense_solver_takes_over():
    for seed in range(5):
        points = np.random.default_rng(seed).normal(size=(200, 3))
        assert staircase_matching(points) is None
        perm = opposite_permutation(points)
        assert assignment_cost(points, perm) == pytest.approx(dense_optimum(points))


def test_an_l_of_five_matches_brute_force():
    points = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [0, 2, 0]], float)
    best = min(assignment_cost(points, np.array(p)) for p in itertools.permutations(range(5)))
    assert assignment_cost(points, opposite_permutation(points)) == pytest.approx(best)


def test_opposite_sparse_path_agrees_with_the_dense_one(monkeypatch):
    points = np.random.default_rng(7).normal(size=(120, 3))
    dense = opposite_permutation(points)
    monkeypatch.setattr(opposite, "DENSE_ASSIGNMENT_MAX", 10)
    sparse = opposite_permutation(points)
    assert sorted(sparse) == list(range(120))
    assert assignment_cost(points, sparse) == pytest.approx(assignment_cost(points, dense))


def test_opposite_of_a_big_symmetric_formation_is_fast_and_exact():
    points = shapes.grid(10_000, rows=100, cols=100)
    perm = opposite_permutation(points)
    assert is_involution(perm)
    np.testing.assert_array_equal(perm, np.arange(10_000)[::-1])
