"""Ring turns: ring geometry, when a turn is used, the plan's safety, and a routed swap."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from flying import fly_home
from scipy.spatial import cKDTree
from scipy.spatial.distance import pdist

from skysim.config import Config, Geofence
from skysim.formations.opposite import opposite_permutation
from skysim.safety.cbf import CbfFilter
from skysim.safety.lattice import build_lattice, fit_offset
from skysim.safety.rings import (
    RingPlanner,
    along_ring,
    find_turn,
    manhattan_rows,
    ring_of,
    turn_slots,
    turned,
)
from skysim.safety.route_builder import fit_routes
from skysim.safety.routes import RoutePlan

FENCE = Geofence(x_min=-4.0, x_max=4.0, y_min=-4.0, y_max=4.0, z_min=0.2, z_max=5.0,
                 min_safe_altitude_m=0.5)
"""9 x 9 columns, six levels of 0.85 m: 486 cells, 243 slots."""
CONFIG = Config(geofence=FENCE)
CONFIG = replace(CONFIG, cbf=replace(CONFIG.cbf, route_min_drones=100))
CENTRE = np.array([4, 4])


def two_layers(seed: int = 0) -> np.ndarray:
    """162 drones: two jittered 9 x 9 layers 1 m apart (as the spawn grid stacks them)."""
    x, y, z = np.meshgrid(np.arange(-4.0, 5.0), np.arange(-4.0, 5.0), [1.0, 2.0],
                          indexing="ij")
    points = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    return points + np.random.default_rng(seed).uniform(-0.05, 0.05, points.shape)


def cells(points: np.ndarray):
    lattice = build_lattice(FENCE, 1.0, 0.85, fit_offset(points, 1.0))
    return lattice, lattice.cells_of(points)[0]


def test_a_column_goes_once_round_its_ring_in_8k_steps_either_way():
    for k in (1, 2, 4):
        column = CENTRE + (k, -1)
        for clockwise in (False, True):
            visited, here = [], column[None, :]
            for _ in range(8 * k):
                here = along_ring(here, CENTRE, clockwise)
                visited.append(tuple(here[0]))
                assert ring_of(here, CENTRE)[0] == k
            assert visited[-1] == tuple(column) and len(set(visited)) == 8 * k
    back = along_ring(along_ring(CENTRE + np.array([[3, 3], [-2, 1]]), CENTRE, False),
                      CENTRE, True)
    assert (back == CENTRE + np.array([[3, 3], [-2, 1]])).all()
    assert (along_ring(CENTRE[None, :], CENTRE, False) == CENTRE).all()


@pytest.mark.parametrize("quarters", [1, 2, 3])
def test_stepping_2kq_columns_along_the_ring_is_q_quarter_turns(quarters):
    columns = np.indices((9, 9)).reshape(2, -1).T
    ring = ring_of(columns, CENTRE)
    here = columns.copy()
    for step in range(2 * quarters * ring.max()):
        moving = step < 2 * quarters * ring
        here[moving] = along_ring(here[moving], CENTRE, False)
    assert (here == turned(columns, CENTRE, quarters)).all()
    assert (turned(turned(columns, CENTRE, quarters), CENTRE, -quarters) == columns).all()


def test_a_swap_is_a_half_turn_and_a_shuffle_is_no_turn():
    start = two_layers()
    lattice, begin = cells(start)
    swap = lattice.cells_of(start[opposite_permutation(start)])[0]
    turn = find_turn(lattice, begin, swap)
    assert turn is not None and turn.quarters == 2 and turn.residual <= 0.25
    quarter = lattice.index[(*turned(lattice.grid[begin, :2], CENTRE, 1).T,
                             lattice.grid[begin, 2])]
    assert find_turn(lattice, begin, quarter).quarters == 1
    shuffle = begin[np.random.default_rng(1).permutation(begin.size)]
    assert find_turn(lattice, begin, shuffle) is None
    assert find_turn(lattice, begin, begin) is None


def test_no_turn_on_a_lattice_without_a_centre_column():
    fence = replace(FENCE, x_max=3.5, y_max=3.5)  # 8 x 8 columns
    lattice = build_lattice(fence, 1.0, 0.85, np.zeros(2))
    start = np.arange(60)
    assert find_turn(lattice, start, start[::-1].copy()) is None


def test_slots_are_distinct_cells_of_even_parity():
    start = two_layers()
    lattice, begin = cells(start)
    goals = lattice.cells_of(start[opposite_permutation(start)])[0]
    slots = turn_slots(lattice, begin, goals, find_turn(lattice, begin, goals))
    assert np.unique(slots).size == begin.size
    assert (lattice.grid[slots].sum(axis=1) % 2 == 0).all()


def test_the_lattice_distance_is_the_l1_distance_of_cells():
    lattice, _ = cells(two_layers())
    row = manhattan_rows(lattice, np.array([0, 100]))[1]
    target = lattice.grid[100]
    for cell in (0, 100, 250, lattice.size - 1):
        assert row[cell] == np.abs(lattice.grid[cell] - target).sum()


def test_the_plan_moves_to_neighbours_and_turning_keeps_everyone_a_level_apart():
    start = two_layers(seed=3)
    lattice, begin = cells(start)
    goals = lattice.cells_of(start[opposite_permutation(start)])[0]
    planner = RingPlanner(lattice, begin, goals, find_turn(lattice, begin, goals))
    previous, closest = begin, np.inf
    for _ in range(200):
        if planner.done:
            break
        phase = planner._phase()
        now = planner.step()
        assert np.unique(now).size == now.size
        moved = now != previous
        moves = set(zip(previous[moved].tolist(), now[moved].tolist(), strict=True))
        assert all(cell in lattice.neighbours[origin] for origin, cell in moves)
        assert not moves & {(cell, origin) for origin, cell in moves}  # no swaps
        if phase == "turn":  # drones all move at once: check between the cells too
            for s in np.linspace(0.0, 1.0, 9):
                between = (1 - s) * lattice.centres[previous] + s * lattice.centres[now]
                closest = min(closest, pdist(between).min())
        previous = now
    assert planner.done
    assert min(planner.phase_steps.values()) > 0
    assert closest >= 0.85 - 1e-9


def turn_goals(start: np.ndarray, degrees: float) -> np.ndarray:
    """Each drone's goal: the start point nearest its start turned by degrees about Z."""
    if degrees == 180:
        return start[opposite_permutation(start)]
    angle = np.radians(degrees)
    rotation = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0],
                         [0, 0, 1]])
    nearest = cKDTree(start).query(start @ rotation.T)[1]
    assert np.unique(nearest).size == start.shape[0]
    return start[nearest]


@pytest.mark.parametrize(("degrees", "seed"), [(180, 5), (90, 6), (-90, 7)])
def test_a_dense_turn_flies_a_ring_turn_safely_and_everyone_arrives(degrees, seed):
    start = two_layers(seed=seed)
    goals = turn_goals(start, degrees)
    plan, why = fit_routes(start, goals, CONFIG.cbf, FENCE)
    assert isinstance(plan, RoutePlan) and f"ring turn of {degrees} deg" in why
    state, closest, notes = fly_home(CbfFilter(CONFIG), start, goals, CONFIG)
    assert any("ring turn" in note for note in notes)
    assert closest >= CONFIG.apf.r_min + CONFIG.cbf.margin_m - 1e-6
    assert np.linalg.norm(state.positions - goals, axis=1).max() <= CONFIG.sim.goal_tolerance_m


def off_centre_block(shift: tuple[float, float] = (1.0, 0.0), seed: int = 0, side: int = 5
                     ) -> np.ndarray:
    """2 side^2 drones: two jittered side x side layers 1 m apart, centred at ``shift`` (m),
    so the swarm's own centre is not the 9 x 9 lattice's."""
    axis = np.arange(side) - (side - 1) / 2
    x, y, z = np.meshgrid(axis + shift[0], axis + shift[1], [1.0, 2.0], indexing="ij")
    points = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    return points + np.random.default_rng(seed).uniform(-0.05, 0.05, points.shape)


def test_an_off_centre_swarm_turns_about_its_own_centre_on_the_rings_that_fit():
    start = off_centre_block((1.0, 0.0))
    lattice, begin = cells(start)
    swap = lattice.cells_of(start[opposite_permutation(start)])[0]
    turn = find_turn(lattice, begin, swap)
    assert turn is not None and turn.quarters == 2
    assert tuple(turn.centre) == (5, 4) and turn.radius == 3  # x = 1 m; 3 columns to x = 4
    slots = turn_slots(lattice, begin, swap, turn)
    assert ring_of(lattice.grid[slots, :2], turn.centre).max() <= turn.radius
    assert np.unique(slots).size == slots.size == start.shape[0]


def test_no_turn_when_the_swarm_reaches_past_the_rings_about_its_centre():
    start = off_centre_block((2.0, 0.0))  # columns up to x = 4: ring 2 about x = 2 fits,
    start = np.vstack([start, [[-2.0, 0.0, 3.0]]])  # but one drone 4 columns out does not
    lattice, begin = cells(start)
    swap = lattice.cells_of(start[opposite_permutation(start)])[0]
    assert find_turn(lattice, begin, swap) is None


@pytest.mark.parametrize("shift", [(1.0, 0.0), (-1.0, 1.0)])
def test_an_off_centre_swap_flies_a_ring_turn_about_the_swarm_and_everyone_arrives(shift):
    config = replace(CONFIG, cbf=replace(CONFIG.cbf, route_min_drones=40))
    start = off_centre_block(shift, seed=3)
    goals = start[opposite_permutation(start)]
    plan, why = fit_routes(start, goals, config.cbf, FENCE)
    assert isinstance(plan, RoutePlan) and "ring turn of 180 deg" in why
    state, closest, notes = fly_home(CbfFilter(config), start, goals, config)
    assert any("ring turn" in note for note in notes)
    assert closest >= config.apf.r_min + config.cbf.margin_m - 1e-6
    assert np.linalg.norm(state.positions - goals, axis=1).max() <= config.sim.goal_tolerance_m


def test_a_swarm_an_even_number_of_columns_wide_turns_about_the_corner_at_its_centre():
    config = replace(CONFIG, cbf=replace(CONFIG.cbf, route_min_drones=40))
    start = off_centre_block((0.5, -0.5), seed=4, side=6)  # columns at whole metres
    goals = start[opposite_permutation(start)]
    lattice, begin = cells(start)
    turn = find_turn(lattice, begin, lattice.cells_of(goals)[0])
    assert turn is not None and turn.quarters == 2
    assert np.allclose(lattice.origin[:2] + turn.centre, (0.5, -0.5), atol=0.05)
    assert turn.radius == 3.5
    state, closest, notes = fly_home(CbfFilter(config), start, goals, config)
    assert any("ring turn of 180 deg" in note for note in notes)
    assert closest >= config.apf.r_min + config.cbf.margin_m - 1e-6
    assert np.linalg.norm(state.positions - goals, axis=1).max() <= config.sim.goal_tolerance_m
