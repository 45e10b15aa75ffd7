"""The routing lattice: cells inside the fence, snapping, one-way lanes, distance tables."""

from __future__ import annotations

import numpy as np

from skysim.config import Geofence
from skysim.safety.lattice import DIRECTIONS, build_lattice, distance_tables, fit_offset, lane_costs

FENCE = Geofence()


def lattice_of(fence: Geofence = FENCE, level: float = 0.85):
    return build_lattice(fence, 1.0, level, np.zeros(2))


def test_fit_offset_recovers_a_shifted_grid_with_jitter():
    rng = np.random.default_rng(3)
    points = rng.integers(-5, 5, (200, 3)) + np.array([0.3, -0.2, 0.0])
    points = points + rng.uniform(-0.05, 0.05, points.shape)
    assert np.allclose(fit_offset(points, 1.0), [0.3, -0.2], atol=0.01)


def test_default_fence_lattice_has_six_levels_and_symmetric_neighbours():
    lattice = lattice_of()
    assert lattice.index.shape == (21, 21, 6)
    assert np.allclose(sorted(set(lattice.centres[:, 2])), [0.5, 1.35, 2.2, 3.05, 3.9, 4.75])
    assert lattice_of(level=1.0).index.shape == (21, 21, 5)  # 0.5 ... 4.5 m
    for k in range(6):
        has = np.flatnonzero(lattice.neighbours[:, k] >= 0)
        there = lattice.neighbours[has, k]
        assert (lattice.neighbours[there, k ^ 1] == has).all()
        step = lattice.centres[there] - lattice.centres[has]
        assert np.allclose(step, DIRECTIONS[k] * lattice.spacing)


def test_cells_of_snaps_and_reports_the_error_and_outsiders():
    lattice = lattice_of()
    cell, error = lattice.cells_of(np.array([[0.1, -0.1, 2.05], [0.0, 0.0, 9.0]]))
    assert np.allclose(lattice.centres[cell[0]], [0.0, 0.0, 2.2])
    assert np.allclose(error[0], [0.1, 0.1, 0.15])
    assert cell[1] == -1 and np.isinf(error[1]).all()


def test_lanes_alternate_between_neighbouring_rows_and_levels():
    lattice = lattice_of()
    costs = lane_costs(lattice, 4.0)
    assert set(np.unique(costs[:, :4])) == {1.0, 4.0}
    assert (costs[:, 4:] == 1.0).all()  # vertical moves have no lanes
    assert ((costs[:, 0] == 1.0) ^ (costs[:, 1] == 1.0)).all()  # one cheap X direction
    cell = lattice.index[5, 5, 0]
    for neighbour in (lattice.index[5, 6, 0], lattice.index[5, 5, 1]):
        assert costs[neighbour, 0] != costs[cell, 0]


def test_distance_tables_without_lanes_are_manhattan_distances():
    lattice = lattice_of()
    goals = np.array([lattice.index[0, 0, 0], lattice.index[10, 3, 2]])
    table = distance_tables(lattice, np.ones((lattice.size, 6)), goals)
    manhattan = np.abs(lattice.grid[None] - lattice.grid[goals][:, None]).sum(axis=2)
    assert np.allclose(table, manhattan)
    laned = distance_tables(lattice, lane_costs(lattice, 4.0), goals)
    assert (laned >= table - 1e-9).all() and (laned > table).any()
