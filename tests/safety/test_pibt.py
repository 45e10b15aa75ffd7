"""PIBT on the routing lattice: valid steps, no swaps, no rotations, everyone home."""

from __future__ import annotations

import numpy as np
import pytest

from skysim.config import Geofence
from skysim.safety.lattice import build_lattice, distance_tables, lane_costs
from skysim.safety.pibt import PibtPlanner

SMALL = Geofence(x_min=-3.0, x_max=3.0, y_min=-3.0, y_max=3.0, z_min=0.2, z_max=3.0,
                 min_safe_altitude_m=0.5)


def check_step(before: np.ndarray, after: np.ndarray, neighbours: np.ndarray) -> None:
    """No two drones in one cell, moves to a neighbour or stay, no swaps, no rotations."""
    assert np.unique(after).size == after.size
    moved = np.flatnonzero(after != before)
    for i in moved:
        assert after[i] in neighbours[before[i]]
    where = {int(c): int(d) for d, c in enumerate(before)}
    successor = {int(i): where.get(int(after[i])) for i in moved}
    for i, j in successor.items():
        assert j is None or after[j] != before[i], "swap"
    for start in successor:  # follow the chain of drones moving into occupied cells
        seen, i = set(), start
        while i is not None and i in successor:
            assert i not in seen, "rotation"
            seen.add(i)
            i = successor[i]


@pytest.mark.parametrize("n, seed", [(40, 0), (120, 1), (150, 2)])
def test_random_permutations_on_a_dense_lattice_all_get_home(n, seed):
    lattice = build_lattice(SMALL, 1.0, 1.0, np.zeros(2))  # 7 x 7 x 3 = 147 cells
    rng = np.random.default_rng(seed)
    n = min(n, int(lattice.size * 0.85))
    start = rng.choice(lattice.size, n, replace=False)
    goal = rng.permutation(start)
    table = distance_tables(lattice, lane_costs(lattice, 4.0), goal)
    planner = PibtPlanner(start, goal, lattice.neighbours, table, seed)
    cells = start.copy()
    for _ in range(300):
        if planner.done:
            break
        after = planner.step()
        check_step(cells, after, lattice.neighbours)
        cells = after
    assert planner.done and (cells == goal).all()


def test_drones_at_home_with_no_one_to_let_through_stay_put():
    lattice = build_lattice(SMALL, 1.0, 1.0, np.zeros(2))
    cells = np.array([0, 5, 17])
    table = distance_tables(lattice, lane_costs(lattice, 4.0), cells)
    planner = PibtPlanner(cells, cells, lattice.neighbours, table)
    assert planner.done and (planner.step() == cells).all()
