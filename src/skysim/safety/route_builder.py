"""Planning lattice routes a little per tick, so no 20 Hz tick waits for the whole plan.

Planning N = 1000 routes at once takes about a second (the distance tables, Dijkstra from
each goal cell, ~0.4 ms per goal; PIBT, ~8 ms per step), and a control loop that stops
for a second leaves real drones flying their last commands. `RouteBuilder` does the same
work in fixed slices (TABLE_GOALS_PER_TICK goal tables, then `plan_steps_per_tick` PIBT
steps per tick; counted in work, not wall time, so runs stay reproducible) while the
swarm holds position, then applies the quality gate of `fit_routes`. (Flying to the start
cells meanwhile was tried: when the plan is then rejected the reactive filter starts from
the moved drones, and the N = 1000 formation change arrived 99.5 % instead of 100 %.)
"""

from __future__ import annotations

import numpy as np
from scipy.sparse.csgraph import shortest_path

from skysim.config import Geofence
from skysim.config.cbf import CbfParams
from skysim.safety.lattice import Lattice, build_lattice, fit_offset, lane_costs, move_graph
from skysim.safety.pibt import PibtPlanner
from skysim.safety.rings import RingPlanner, RingTurn, assign_slots, find_turn, slot_costs
from skysim.safety.routes import HOME_SHARE, SNAP_M, LatticePlanner, RoutePlan

TABLE_GOALS_PER_TICK = 32
"""Dijkstra runs (one per distinct goal cell) per tick: ~22 ms at the default fence."""
PLAN_DRONE_STEPS_PER_TICK = 3000
"""PIBT work per tick once the tables are done, drone-steps: 3 steps (~20 ms) at
N = 1000, 1 step at N >= 1500."""


def plan_steps_per_tick(n: int) -> int:
    """PIBT steps per tick for n drones."""
    return max(1, PLAN_DRONE_STEPS_PER_TICK // max(n, 1))


class RouteBuilder:
    """Builds one `RoutePlan` over several calls of `work`.

    start, goal_cells: (N,) int distinct cells; goals: (N, 3) m exact goals; straight: m,
    the longest straight flight (for the gate); turn: plan a ring turn
    (`skysim.safety.rings`) instead of direct PIBT paths.
    """

    def __init__(self, lattice: Lattice, start: np.ndarray, goal_cells: np.ndarray,
                 goals: np.ndarray, params: CbfParams, straight: float, seed: int = 0,
                 turn: RingTurn | None = None) -> None:
        self.lattice, self.start, self.goal_cells, self.goals = lattice, start, goal_cells, goals
        self.params, self.straight, self.seed, self.turn = params, straight, seed, turn
        self._graph = move_graph(lattice, lane_costs(lattice, params.route_against_cost))
        self._sources, self._which = np.unique(goal_cells, return_inverse=True)
        self._tables: list[list[float]] = []  # a row per distinct goal, as lists for PIBT
        self._slot_costs: tuple[np.ndarray, np.ndarray] | None = None  # for a ring turn
        self.plan: RoutePlan | None = None
        self.finished = False
        self.note = "planning routes"

    def work(self) -> None:
        """One tick's slice of the planning; sets ``finished``, ``plan`` and ``note``."""
        if self.finished:
            return
        if self.turn is not None:
            self._work_turn()
            return
        done = len(self._tables)
        if done < self._sources.size:
            batch = self._sources[done: done + TABLE_GOALS_PER_TICK]
            self._tables += shortest_path(self._graph, method="D", indices=batch).tolist()
            return
        if self.plan is None:  # a slice of its own: ~15 ms at N = 1000
            rows = [self._tables[w] for w in self._which.tolist()]
            self._begin(PibtPlanner(self.start, self.goal_cells, self.lattice.neighbours,
                                    rows, self.seed))
            return
        self.plan.extend(plan_steps_per_tick(self.start.size))
        if self.plan.complete or self._too_slow_already():
            self.finished = True
            self._judge()

    def _work_turn(self) -> None:
        """A slice of a ring turn plan: the slot costs, the slot assignment, then steps
        (N = 1000: 25 ms, 55 ms, 20 ms slices). A turn is flown if it completes (its
        premise, a rotation, is the gate)."""
        assert self.turn is not None
        if self._slot_costs is None:
            self._slot_costs = slot_costs(self.lattice, self.start, self.goal_cells, self.turn)
            return
        if self.plan is None:
            self._begin(RingPlanner(self.lattice, self.start, self.goal_cells, self.turn,
                                    assign_slots(*self._slot_costs), self.seed))
            return
        self.plan.extend(plan_steps_per_tick(self.start.size))
        if self.plan.complete:
            self.finished = True
            if self.plan.planner.done:
                self.note = (f"routes planned: ring turn of {self.turn.degrees} deg, "
                             f"{self.plan.planned} lattice steps")
            else:
                self.plan = None
                self.note = f"ring turn not complete after {self.params.route_max_steps} steps"

    def _begin(self, planner: LatticePlanner) -> None:
        """The plan that ``planner`` will extend, from the start cells."""
        self.plan = RoutePlan(self.lattice.centres, self.start, self.goal_cells, self.goals,
                              planner, self.params.route_max_steps)

    def _step_limit(self) -> float:
        """The gate: HOME_SHARE must be home within this many lattice steps."""
        spacing = self.params.route_spacing_m
        return self.params.route_stretch * max(self.straight, spacing) / spacing

    def _too_slow_already(self) -> bool:
        """True when the gate must fail whatever the rest of the plan does: the step limit
        has passed and too few drones are home at it (home_step can only be later)."""
        assert self.plan is not None
        return (self.plan.planned > self._step_limit()
                and self.plan.home_step() > self.plan.planned)

    def _judge(self) -> None:
        """The quality gate (see `fit_routes`)."""
        assert self.plan is not None
        steps = self.plan.home_step()
        if steps > self._step_limit():
            when = (f"after {steps} lattice steps" if steps <= self.plan.planned else
                    f"not after {self.plan.planned} lattice steps")
            self.plan = None
            self.note = (f"plan too slow: {HOME_SHARE:.0%} home {when}, the longest "
                         f"straight flight is {self.straight:.1f} m")
        else:
            self.note = "routes planned"


def start_routes(positions: np.ndarray, goals: np.ndarray, params: CbfParams,
                 fence: Geofence, seed: int = 0) -> tuple[RouteBuilder | None, str]:
    """A builder for routes from positions to goals (N, 3) m, or None with the reason:
    they do not sit on distinct cells of one lattice within SNAP_M (in X and Y)."""
    spacing = params.route_spacing_m
    lattice = build_lattice(fence, spacing, params.route_level_spacing_m,
                            fit_offset(goals, spacing))
    if lattice.size < positions.shape[0]:
        return None, "more drones than lattice cells"
    start, start_error = lattice.cells_of(positions)
    goal_cells, goal_error = lattice.cells_of(goals)
    sideways = np.concatenate([start_error[:, :2], goal_error[:, :2]]).max(initial=0.0)
    n = positions.shape[0]
    distinct = np.unique(start).size == n and np.unique(goal_cells).size == n
    if sideways > SNAP_M or not distinct or (start < 0).any() or (goal_cells < 0).any():
        return None, "positions or goals not on distinct lattice cells"
    straight = float(np.linalg.norm(goals - positions, axis=1).max(initial=0.0))
    builder = RouteBuilder(lattice, start, goal_cells, goals, params, straight, seed,
                           find_turn(lattice, start, goal_cells))
    return builder, builder.note


def fit_routes(positions: np.ndarray, goals: np.ndarray, params: CbfParams,
               fence: Geofence, seed: int = 0) -> tuple[RoutePlan | None, str]:
    """A complete route plan from positions to goals (N, 3) m, or None, with the reason.

    None when they do not sit on distinct cells of one lattice (`start_routes`), or when
    the plan is slow: HOME_SHARE of the drones home only after more lattice steps (of
    ``route_spacing_m``) than ``route_stretch`` times the longest straight flight, m. A
    slow plan means either heavy crossing traffic the lattice cannot organise (the
    N = 1000 antipodal swap, every path through the centre, took 66 PIBT steps for 28 m
    and 0 % arrived in 120 s routed, 44 % reactive: it is now planned as a ring turn,
    `skysim.safety.rings`, and all arrive in 111 s) or an easy reconfiguration the
    reactive filter flies straight (the N = 1000 formation change: 12 steps for 6.7 m,
    routed 51 s, reactive 15 s); the N = 1000 random permutation plans 38 steps for 27 m.
    A ring turn (`find_turn`) is planned instead of PIBT paths whenever it applies.
    """
    builder, why = start_routes(positions, goals, params, fence, seed)
    if builder is None:
        return None, why
    while not builder.finished:
        builder.work()
    return builder.plan, builder.note
