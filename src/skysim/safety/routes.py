"""The CBF filter's traffic layer: lattice routes for dense swarms, flown through the CBF.

When the drones' positions and goals sit on distinct cells of one lattice (the spawn grid
and its permutations do), `skysim.safety.route_builder` plans paths on it with PIBT
(`skysim.safety.pibt`, lane-weighted distances from `skysim.safety.lattice`), a slice per
tick while the swarm holds position, and a `RoutePlan` turns them into nominal
velocities: each drone flies straight at its current waypoint w_i at full speed,
u_i = min(v_max, |w_i - p_i| / dt) (w_i - p_i) / |w_i - p_i|. The CBF then
certifies every command as before, so the separation guarantee does not depend on the
plan being followed exactly.

Execution is asynchronous, ordered by the plan (an action-dependency rule in the spirit of
Hoenig et al., "Persistent and robust execution of MAPF schedules in warehouses", RA-L
2019): first every drone settles on its start cell; then drone i may leave its waypoint
at plan step k for the cell c it occupies at step k + 1 once it is within ADVANCE_M of
the waypoint and the drone that was in c last before it (at plan step s) has moved on
past s. Waits in the plan cost no time. Drones therefore visit every cell in the planned
order and never wait for a drone that waits for them (plans have no rotations), while a
drone ahead never waits for a global step. At the end of its path a drone leaves the
lattice for its exact goal (`RoutePlan.released`) and flies reactively.

If no drone gets a new waypoint for STALL_S (which a correct plan never causes), the plan
is abandoned and the reactive filter with its deadlock resolver takes over; the plan is
also complete after ``cbf.route_max_steps`` steps even if PIBT has not finished, and
drones not yet home then finish reactively.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from scipy.spatial import cKDTree

ADVANCE_M = 0.05
"""A drone this close to its waypoint may head on to the next one, m (small: drones keep
to the lattice edges, which pass every other cell at >= 1.118 spacings)."""
SNAP_M = 0.25
"""Positions and goals must lie this close to their cells' columns (in X and Y) for routes
to be used, m; in Z any level offset (at most half the level spacing) is flown at the
start and at the end."""
STALL_S = 20.0
"""No new waypoint for anyone for this long abandons the plan, s."""
HOME_SHARE = 0.95
"""The plan-quality gate counts the step by which this share of drones is home."""


class LatticePlanner(Protocol):
    """What a `RoutePlan` extends: synchronous lattice steps, one per `step` (PIBT,
    `skysim.safety.pibt`; ring turns, `skysim.safety.rings`)."""

    @property
    def done(self) -> bool:
        """True once every drone is at its goal cell."""
        ...

    @property
    def step_cost(self) -> float:
        """Planning work of the next step, in PIBT steps."""
        ...

    def step(self) -> np.ndarray:
        """The next step's cells, (N,) int."""
        ...


class RoutePlan:
    """A PIBT plan on a lattice and its execution state; made by
    `skysim.safety.route_builder` (`start_routes`, `fit_routes`)."""

    def __init__(self, centres: np.ndarray, start: np.ndarray, goal_cells: np.ndarray,
                 goals: np.ndarray, planner: LatticePlanner, max_steps: int) -> None:
        n = start.size
        self.centres, self.goal_cells, self.goals = centres, goal_cells, goals
        self.planner, self.max_steps = planner, max_steps
        self.cells = np.zeros((max_steps + 1, n), dtype=np.int64)
        self.cells[0] = start
        self.before = np.full((max_steps + 1, n), -1, dtype=np.int64)  # last other occupant
        self.before_step = np.zeros((max_steps + 1, n), dtype=np.int64)
        self._last_owner = np.full(centres.shape[0], -1, dtype=np.int64)
        self._last_step = np.zeros(centres.shape[0], dtype=np.int64)
        self._last_owner[start], self._last_step[start] = np.arange(n), 0
        self.planned = 0
        self.target = np.zeros(n, dtype=np.int64)
        self.abandoned = False
        self.started = False
        self._since_advance = 0.0
        self._near_goal: list[np.ndarray] | None = None
        self._released = np.zeros(n, dtype=bool)

    @property
    def complete(self) -> bool:
        """True once the plan reaches every goal cell or its step limit."""
        return self.planner.done or self.planned >= self.max_steps

    def finished(self) -> np.ndarray:
        """(N,) bool: drones at the end of a complete plan."""
        return (self.target >= self.planned) & self.complete

    def released(self, r_safe: float) -> np.ndarray:
        """(N,) bool: drones that have left the lattice for their exact goals (they fly
        reactively). A goal off its cell (up to half a level) can lie closer than r_safe
        to a neighbouring cell, so a drone home in its goal cell leaves only once no cell
        within r_safe of its goal will be used again: by the remaining path of a drone not
        finished yet, or by a finished drone still waiting there (else the leaving drone
        presses it off its cell, through the filter's recovery rows, and it may never get
        back). A drone the plan did not bring home leaves when everyone has finished.
        Release is final: nothing enters such a cell again."""
        done = self.finished()
        if done.all() or self._released.all():
            self._released |= done
            return self._released.copy()
        if self._near_goal is None:
            tree = cKDTree(self.centres)
            near = tree.query_ball_point(self.goals, r_safe)
            self._near_goal = [np.array([c for c in cells if c != own], dtype=np.int64)
                               for cells, own in zip(near, self.goal_cells, strict=True)]
        steps = np.arange(self.planned + 1)[:, None]
        ahead = (steps >= self.target[None, :]) & ~done[None, :]
        in_use = np.zeros(self.centres.shape[0], dtype=bool)
        in_use[self.cells[: self.planned + 1][ahead]] = True
        home = self.cells[self.planned] == self.goal_cells
        free = done & home & ~self._released
        free[free] = [not in_use[self._near_goal[i]].any() for i in np.flatnonzero(free)]
        waiting = np.full(self.centres.shape[0], -1, dtype=np.int64)
        stay = done & ~self._released
        waiting[self.goal_cells[stay]] = np.flatnonzero(stay)
        changed = True
        while changed:  # a drone still waiting near a goal keeps that goal's drone waiting
            changed = False
            for i in np.flatnonzero(free):
                others = waiting[self._near_goal[i]]
                if ((others >= 0) & ~free[np.maximum(others, 0)]).any():
                    free[i], changed = False, True
        self._released |= free
        return self._released.copy()

    def extend(self, work: float) -> None:
        """Plan more lattice steps, as many as ``work`` allows (a step costs the
        planner's ``step_cost``: 1 for a PIBT step)."""
        while work > 0 and not self.complete:
            work -= self.planner.step_cost
            t = self.planned + 1
            now = self.planner.step()
            movers = np.flatnonzero(now != self.cells[t - 1])
            self.before[t, movers] = self._last_owner[now[movers]]
            self.before_step[t, movers] = self._last_step[now[movers]]
            self.cells[t] = now
            self._last_owner[now], self._last_step[now] = np.arange(now.size), t
            self.planned = t

    def home_step(self, share: float = HOME_SHARE) -> int:
        """The first plan step at which ``share`` of the drones sit in their goal cells."""
        home = (self.cells[: self.planned + 1] == self.goal_cells).mean(axis=1)
        reached = np.flatnonzero(home >= share)
        return int(reached[0]) if reached.size else self.max_steps + 1

    def waypoints(self) -> np.ndarray:
        """(N, 3) m: the centre of each drone's current waypoint cell."""
        return self.centres[self.cells[self.target, np.arange(self.target.size)]]

    def advance(self, positions: np.ndarray, dt: float) -> None:
        """Move each drone's waypoint on as far as the dependency rule allows."""
        moved = False
        ready = np.linalg.norm(positions - self.waypoints(), axis=1) <= ADVANCE_M
        if not self.started:  # everyone first settles on its start cell
            self.started = bool(ready.all())
            ready &= self.started
        for _ in range(self.max_steps):
            entering, clear = self._next_step()
            step = (self.target < self.planned) & (~entering | (ready & clear))
            if not step.any():
                break
            moved |= bool((step & entering).any())
            ready &= ~(step & entering)  # the new waypoint is 1 cell away
            self.target = self.target + step
        self._since_advance = 0.0 if moved else self._since_advance + dt
        if self._since_advance >= STALL_S and not self.finished().all():
            self.abandoned = True

    def _next_step(self) -> tuple[np.ndarray, np.ndarray]:
        """(entering, clear), (N,) bool: the next plan step enters a new cell; and the
        drone last in that cell before it has moved on."""
        k, drones = self.target, np.arange(self.target.size)
        nxt = np.minimum(k + 1, self.planned)
        entering = (self.cells[nxt, drones] != self.cells[k, drones]) & (k < self.planned)
        other, left_at = self.before[nxt, drones], self.before_step[nxt, drones]
        clear = (other < 0) | (self.target[np.maximum(other, 0)] > left_at)
        return entering, clear

    def nominal(self, positions: np.ndarray, v_max: float, dt: float) -> np.ndarray:
        """(N, 3) m/s straight at the current waypoints at full speed, landing on a waypoint
        within the tick when it is closer than v_max dt. The velocity is re-chosen every
        tick and the CBF certifies it, so a drone whose next step is not clear yet simply
        stops there. Steering back onto the lattice edge after the CBF pushed a drone
        sideways was tried and is worse (N = 1000 random permutation: 92 % -> 39 %
        arrived): the push is how a follower gets round a leader turning."""
        error = self.waypoints() - positions
        distance = np.linalg.norm(error, axis=1)
        speed = np.minimum(v_max, distance / dt)
        return error * (speed / np.maximum(distance, 1e-300))[:, None]
