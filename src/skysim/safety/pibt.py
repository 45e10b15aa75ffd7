"""Multi-drone path finding on the routing lattice: PIBT, one synchronous step at a time.

Priority Inheritance with Backtracking (Okumura et al., "Priority inheritance with
backtracking for iterative multi-agent path finding", AIJ 2022). Every step each drone, in
order of priority, picks the free neighbouring cell (or its own) nearest its goal by the
lane-weighted distance table; a drone that wants the cell of a drone not yet decided lends
that drone its priority, which must then move away first, or the asker tries its next
choice (backtracking). Priorities grow by one per step for drones away from their goals and
drop back to a small random tie-breaker at the goal, so no drone waits forever.

Changes for flying drones (`skysim.safety.routes` flies the plan through the CBF):

- Ties in distance: a pushed drone goes on in its pusher's direction, or steps aside when
  pushed out of its own goal (without that rule two drones that must trade places in a
  column shuttle up and down it forever: the N = 1000 random permutation on six levels
  had 98.6 % home after 300 steps; with it, all home at step 45); then a free cell beats
  one whose drone leaves straight on, which beats one whose drone turns away.
- No rotations: a drone may not enter the cell of a drone whose own move is still being
  decided (it is the parent of the chain). Every cycle of drones moving into each other's
  cells needs such a move, so the plan never asks a ring of drones to move at once, which
  no continuous execution could do safely (four drones rotating about a 1 m square come
  within 0.71 m). Chains ("follow the leader") remain: a drone moves into a cell its
  occupant leaves in the same step, and the executor lets it start once the leader has.
- No swaps (two drones exchanging cells), as in PIBT.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

MAX_CHAIN = 200
"""Priority inheritance deeper than this fails (the asker tries its next choice)."""


class PibtPlanner:
    """Plans one lattice step per call of `step`.

    start_cells, goal_cells: (N,) int, distinct; neighbours: (V, 6) int, -1 for none;
    distance: (N, V) cost from each cell to each drone's goal (an array, or its rows as
    lists, which PIBT reads fastest, or any rows indexable by cell).
    """

    step_cost = 1.0
    """Planning work of a step (the unit of `RoutePlan.extend`)."""

    def __init__(self, start_cells: np.ndarray, goal_cells: np.ndarray,
                 neighbours: np.ndarray, distance: np.ndarray | Sequence[Sequence[float]],
                 seed: int = 0) -> None:
        self.n, self.cells = start_cells.size, neighbours.shape[0]
        self.current = np.asarray(start_cells, dtype=np.int64).copy()
        self.goals = np.asarray(goal_cells, dtype=np.int64)
        self._adjacent = [[int(v) for v in row if v >= 0] for row in neighbours]
        self._distance = distance.tolist() if isinstance(distance, np.ndarray) else distance
        self._rng = np.random.default_rng(seed)
        self._base = self._rng.random(self.n)
        self.priority = self._base + (self.current != self.goals)

    @property
    def done(self) -> bool:
        """True once every drone is at its goal cell."""
        return bool((self.current == self.goals).all())

    def step(self) -> np.ndarray:
        """Advance the plan one step; returns the new cells (N,) int."""
        self._occupant = [-1] * self.cells
        self._current = self.current.tolist()
        for drone, cell in enumerate(self._current):
            self._occupant[cell] = drone
        self._next = [-1] * self.n
        self._taken = [-1] * self.cells
        self._pending = [False] * self.n
        self._tie = self._rng.random(self.cells).tolist()
        for drone in np.argsort(-self.priority, kind="stable").tolist():
            if self._next[drone] < 0:
                self._choose(drone, -1, 0)
        self.current = np.asarray(self._next, dtype=np.int64)
        home = self.current == self.goals
        self.priority = np.where(home, self._base, self.priority + 1.0)
        return self.current.copy()

    def _candidates(self, drone: int, parent: int) -> list[int]:
        """The cells drone may take, best first: nearest its goal by the distance table;
        among equals, a drone pushed by ``parent`` goes on in the parent's direction (a
        straight follow costs the flight no time), unless it is pushed out of its own goal:
        then it steps aside (pushed straight on, two drones that must trade places shuttle
        back and forth along the line forever); then by `_crowding`."""
        here = self._current[drone]
        banned = self._current[parent] if parent >= 0 else -1
        options = [v for v in self._adjacent[here] if v != banned]
        if parent < 0:
            options.append(here)
        ahead = 2 * here - banned if parent >= 0 else -1  # the parent's direction, onwards
        cost, tie = self._distance[drone], self._tie
        aside = bool(here == self.goals[drone])  # pushed out of its goal: step aside
        options.sort(key=lambda v: (cost[v], (v == ahead) == aside,
                                    self._crowding(here, v), tie[v]))
        return options

    def _crowding(self, here: int, cell: int) -> int:
        """0: cell free (or staying); 1: its drone is undecided or leaves straight on;
        2: its drone turns away (following costs the ~0.3 s the turn needs to open r_safe)."""
        other = self._occupant[cell]
        if other < 0 or cell == here:
            return 0
        after = self._next[other]
        return 2 if after >= 0 and after - cell != cell - here else 1

    def _choose(self, drone: int, parent: int, depth: int) -> bool:
        """PIBT for one drone; True if it found a cell (a top-level call always does)."""
        here = self._current[drone]
        for cell in self._candidates(drone, parent):
            if self._taken[cell] >= 0:
                continue
            other = self._occupant[cell]
            if cell != here and other >= 0 and self._pending[other]:
                continue  # entering the cell of a drone still deciding would be a rotation
            if cell == here or other < 0 or self._next[other] >= 0:
                self._take(drone, cell)
                return True
            if depth >= MAX_CHAIN:
                continue
            self._take(drone, cell)
            self._pending[drone] = True
            moved = self._choose(other, drone, depth + 1)
            self._pending[drone] = False
            if moved:
                return True
            self._taken[cell], self._next[drone] = -1, -1
            self._take(other, cell)  # the other drone could not move: it stays
        if parent < 0:
            self._take(drone, here)
            return True
        return False

    def _take(self, drone: int, cell: int) -> None:
        self._taken[cell], self._next[drone] = drone, cell
