"""Lattice routes flown through the CBF: when they are used, plan order, safety, arrival."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from flying import fly_home

from skysim.backends.kinematic import KinematicBackend
from skysim.config import Config, Geofence
from skysim.safety import routes
from skysim.safety.cbf import CbfFilter
from skysim.safety.route_builder import fit_routes

SMALL = Geofence(x_min=-3.0, x_max=3.0, y_min=-3.0, y_max=3.0, z_min=0.2, z_max=3.0,
                 min_safe_altitude_m=0.5)
CONFIG = Config(geofence=SMALL)
CONFIG = replace(CONFIG, cbf=replace(CONFIG.cbf, route_min_drones=10, route_stretch=4.0))


def permutation_case(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """n drones on the 1 m lattice of SMALL (7 x 7 x 2 cells), jittered; goals permuted."""
    rng = np.random.default_rng(seed)
    grid = np.stack(np.meshgrid(np.arange(-3, 4), np.arange(-3, 4), [1.0, 2.0],
                                indexing="ij"), axis=-1).reshape(-1, 3).astype(float)
    start = grid[rng.choice(len(grid), n, replace=False)]
    start += rng.uniform(-0.05, 0.05, start.shape)
    return start, start[rng.permutation(n)]


def test_off_lattice_goals_or_slow_plans_stay_reactive():
    start, goals = permutation_case(30)
    angle = np.linspace(0, 2 * np.pi, 30, endpoint=False)
    circle = np.column_stack([2.5 * np.cos(angle), 2.5 * np.sin(angle), np.full(30, 1.5)])
    plan, why = fit_routes(start, circle, CONFIG.cbf, SMALL)
    assert plan is None and "lattice cells" in why
    plan, why = fit_routes(start, goals, replace(CONFIG.cbf, route_stretch=0.01), SMALL)
    assert plan is None and why.startswith("plan too slow")
    plan, why = fit_routes(start, goals, CONFIG.cbf, SMALL)
    assert plan is not None and plan.complete and why == "routes planned"


def test_ideal_execution_visits_every_cell_in_the_planned_order():
    start, goals = permutation_case(70, seed=4)
    plan, _ = fit_routes(start, goals, CONFIG.cbf, SMALL)
    assert plan is not None
    n = start.shape[0]
    planned = {}
    for t in range(plan.planned + 1):
        for drone, cell in enumerate(plan.cells[t]):
            visits = planned.setdefault(int(cell), [])
            if not visits or visits[-1] != drone:
                visits.append(drone)
    flown = {int(cell): [drone] for drone, cell in enumerate(plan.cells[0])}
    positions = plan.centres[plan.cells[0]].copy()
    rng = np.random.default_rng(0)
    for _ in range(5000):
        if plan.finished().all():
            break
        plan.advance(positions, 0.05)
        lagging = rng.random(n) < 0.5  # half the drones reach their waypoints late
        positions = np.where(lagging[:, None], positions, plan.waypoints())
        for drone, cell in enumerate(plan.cells[plan.target, np.arange(n)]):
            visits = flown.setdefault(int(cell), [])
            if not visits or visits[-1] != drone:
                visits.append(drone)
    assert plan.finished().all()
    assert flown == planned


def test_a_dense_permutation_flies_its_routes_safely_and_everyone_arrives():
    start, goals = permutation_case(70, seed=1)
    safety = CbfFilter(CONFIG)
    state, closest, notes = fly_home(safety, start, goals, CONFIG)
    assert notes == {"planning routes", "routes planned"}
    assert safety.route_note == "routes planned"
    assert closest >= CONFIG.apf.r_min + CONFIG.cbf.margin_m - 1e-6
    assert np.linalg.norm(state.positions - goals, axis=1).max() <= CONFIG.sim.goal_tolerance_m


def test_a_plan_nobody_can_follow_is_abandoned():
    start, goals = permutation_case(40, seed=2)
    plan, _ = fit_routes(start, goals, CONFIG.cbf, SMALL)
    assert plan is not None
    stuck = start + (0.0, 0.0, 0.5)  # never within ADVANCE_M of a waypoint
    for _ in range(int(routes.STALL_S / 0.05) + 1):
        plan.advance(stuck, 0.05)
    assert plan.abandoned


def test_small_swarms_and_route_off_never_plan():
    start, goals = permutation_case(40, seed=3)
    for cbf in (replace(CONFIG.cbf, route_min_drones=41), replace(CONFIG.cbf, route="off")):
        safety = CbfFilter(replace(CONFIG, cbf=cbf))
        result = safety.filter(KinematicBackend().reset(start), goals, CONFIG.sim.dt)
        assert safety.routes is None and result.info["routes"] == "reactive"


@pytest.mark.parametrize("seed", [2, 3, 7])
def test_drones_leave_the_lattice_only_when_no_one_will_use_a_cell_near_their_goal(seed):
    start, goals = permutation_case(60, seed=seed)  # goals 0.2-0.35 m off their levels
    plan, _ = fit_routes(start, goals, CONFIG.cbf, SMALL)
    assert plan is not None
    r_safe = CONFIG.apf.r_min + CONFIG.cbf.margin_m
    positions, before = plan.centres[plan.cells[0]].copy(), np.zeros(60, dtype=bool)
    rng = np.random.default_rng(1)
    for _ in range(5000):
        plan.advance(positions, 0.05)
        released = plan.released(r_safe)
        assert (released >= before).all()  # release is final
        before = released
        cells = plan.cells[plan.target, np.arange(60)]
        held = ~released
        # every cell a drone still on the lattice sits in or will use stays clear of the
        # goals of the drones that left
        steps = np.arange(plan.planned + 1)[:, None] >= plan.target[None, :]
        future = np.unique(plan.cells[: plan.planned + 1][steps & held[None, :]])
        for i in np.flatnonzero(released):
            d = np.linalg.norm(plan.centres[future] - goals[i], axis=1)
            own = future == plan.goal_cells[i]
            assert (d[~own] >= r_safe).all()
        moving = rng.random(60) < 0.6
        target = np.where(released[:, None], goals, plan.centres[cells])
        positions = np.where(moving[:, None], target, positions)
        if released.all():
            break
    assert before.all()


def test_the_plan_is_made_in_slices_while_the_swarm_holds_position():
    from skysim.safety import route_builder

    start, goals = permutation_case(70, seed=6)
    safety, backend = CbfFilter(CONFIG), KinematicBackend(velocity_lag_s=0.0)
    state, dt, ticks = backend.reset(start), CONFIG.sim.dt, 0
    while True:
        result = safety.filter(state, goals, dt)
        if result.info["routes"] != "planning routes":
            break
        ticks += 1
        inside = (np.abs(state.positions[:, :2]) <= 3.0).all(axis=1)  # jitter crosses the fence
        assert np.abs(result.velocities[inside]).max() == 0.0
        state = backend.step(result.velocities, dt)
    plan = safety.routes
    assert result.info["routes"] == "routes planned" and plan is not None
    tables = -(-np.unique(plan.goal_cells).size // route_builder.TABLE_GOALS_PER_TICK)
    steps = -(-plan.planned // route_builder.plan_steps_per_tick(70))
    assert ticks == tables + 1 + steps - 1  # tables, the planner, its steps; the last slice
    # and the first flight share a tick
    assert ticks > 1


def test_planning_stops_as_soon_as_the_gate_cannot_pass(monkeypatch):
    from skysim.safety import route_builder

    monkeypatch.setattr(route_builder, "PLAN_DRONE_STEPS_PER_TICK", 1)  # a step per slice
    start, goals = permutation_case(30)
    plan, why = fit_routes(start, goals, replace(CONFIG.cbf, route_stretch=0.01), SMALL)
    assert plan is None and "home not after 1 lattice steps" in why
