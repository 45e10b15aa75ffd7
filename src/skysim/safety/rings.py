"""Ring turns: the lattice plan for a dense swarm that turns about its centre (swaps).

"Swap with the drone opposite" and quarter turns of a formation send every drone across
the middle of the swarm. On the routing lattice (`skysim.safety.lattice`) that is the
worst case for PIBT: every path crosses the centre, the N = 1000 swap plans 66 steps and
then crawls (~3.7 s per step, everyone waiting on the crossing traffic). But a quarter
turn about the lattice's centre column maps every *ring* of columns (those at Chebyshev
distance k from the centre: 8k columns, k = 1 ... K) onto itself, shifted 2k columns
along it. So the swarm can turn ring by ring like conveyor belts: every drone of ring k
steps one column along its ring per plan step, 2kq steps for q quarter turns, all in the
same sense (counter-clockwise seen from above; three quarters turn one quarter clockwise).

Belts need gaps. Two drones in neighbouring columns of one ring and level would come
within 0.71 spacings of each other round a corner, and a full belt would be a rotation,
which the executor (`skysim.safety.routes`) never starts. Drones therefore turn on
*slots*: cells whose level index has the parity of the column's checkerboard colour,
(a + b + c) even. Neighbouring columns of a ring have opposite colours, so on every level
a belt has a free cell between any two drones, which stay >= sqrt(2) spacings apart at
corners; drones on other rings are >= 1 spacing away, on other levels >= 1 level spacing.
Half the cells are slots (the N = 1000 spawn needs 1000 of 1323 on the default lattice).

The plan (`RingPlanner`, three phases of synchronous lattice steps):

- gather: PIBT from the start cells to the slots;
- turn: every ring turns, as above (cheap: no search);
- settle: PIBT from the turned slots to the goal cells.

Which drone rides which slot (`turn_slots`): the Hungarian method on the cost
alpha |s - p|^2 + (1 - alpha) |s - R^-1 g|^2 (m^2: p start, g goal, R the turn, s the
slot's centre), alpha = k / K the slot's ring. A slot at R^-1 g needs no settling, one at
p no gathering; drones on the outer rings turn longest and their belt starts only when
all its drones have gathered, so they should not gather much, while drones on the inner
rings finish turning early and should not settle much (the settling traffic waits for the
outer rings). On the N = 1000 swap, weighting all on one side: all home after 114 s
(gather only) or 112 s (settle only) if flown as planned; split by alpha: 106 s.

PIBT's distance is the lattice distance, which on a box lattice without obstacles is the
L1 distance of cell coordinates (`ManhattanRow`, computed when asked: no tables to build).

A turn is about the lattice's centre or the column or corner nearest the swarm's own centre
(`turn_centres`): a swarm away from the middle of the fence turns about itself, on the
rings that fit in the lattice round that point (`ring_radius`). About a corner between four
columns (a swarm an even number of columns wide) the rings are k = 1/2, 3/2, ...: again 8k
columns, 2k steps a quarter turn. It is used (`find_turn`)
when every start and goal column lies on those rings, they hold enough slots, and the best
quarter turn leaves the drones at most RESIDUAL_SHARE of their straight displacement (mean
X-Y lattice distance) to gather and settle. Measured (kinematic backend, N = 1000 spawn,
antipodal swap, `skysim bench safety --drones 1000 --filter cbf --scenario swap-opposite`):
gather 15, turn 40, settle 14 steps, planned in 12 ticks (0.6 s) while the swarm holds;
all 1000 home after 111.0 s, d_min 0.805 m (reactive: 38.5 % in 120 s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from skysim.safety.lattice import Lattice
from skysim.safety.pibt import PibtPlanner

RESIDUAL_SHARE = 0.25
"""A turn is used when gathering and settling leave at most this share of the straight
moves (mean X-Y lattice distance): the N = 1000 swap leaves 0.09."""
TURN_STEP_COST = 0.02
"""Planning work of a turn step relative to a PIBT step (for the per-tick budget)."""


@dataclass(frozen=True)
class RingTurn:
    """quarters: 1, 2 or 3 counter-clockwise quarter turns; centre: (2,) the centre, a
    column (a, b) or the corner between four (a + 1/2, b + 1/2); residual: mean X-Y
    lattice distance left to gather and settle, over the straight one (the mean
    start-to-goal X-Y lattice distance), dimensionless; radius: the outermost ring that
    turns (slots lie on rings up to it)."""

    quarters: int
    centre: np.ndarray
    residual: float
    radius: float

    @property
    def degrees(self) -> int:
        """The turn as flown, counter-clockwise positive: 90, 180 or -90 (three quarters
        counter-clockwise are one quarter clockwise, the shorter way round)."""
        return -90 if self.quarters == 3 else 90 * self.quarters


class ManhattanRow:
    """Lattice distance from each cell to one goal cell, cells (0 ... V-1) as indices:
    the L1 distance of cell coordinates (exact on a box lattice without obstacles)."""

    def __init__(self, axes: tuple[list[int], list[int], list[int]], goal: tuple[int, int, int]
                 ) -> None:
        self._a, self._b, self._c = axes
        self._goal = goal

    def __getitem__(self, cell: int) -> int:
        ga, gb, gc = self._goal
        return abs(self._a[cell] - ga) + abs(self._b[cell] - gb) + abs(self._c[cell] - gc)


def manhattan_rows(lattice: Lattice, goal_cells: np.ndarray) -> list[ManhattanRow]:
    """One `ManhattanRow` per drone, for PIBT's distance argument."""
    axes = tuple(lattice.grid[:, k].tolist() for k in range(3))
    return [ManhattanRow(axes, tuple(cell)) for cell in lattice.grid[goal_cells].tolist()]


def turned(columns: np.ndarray, centre: np.ndarray, quarters: int) -> np.ndarray:
    """(N, 2) int columns (a, b) turned counter-clockwise by quarters x 90 deg about
    centre (2,) (a column, or a corner between four: both halves; negative quarters turn
    clockwise)."""
    x, y = (columns - centre).T
    for _ in range(quarters % 4):
        x, y = -y, x
    return _columns(np.column_stack([x, y]) + centre)


def _columns(points: np.ndarray) -> np.ndarray:
    """(N, 2) int: whole-numbered column coordinates as integers."""
    return np.rint(points).astype(np.int64)


def ring_of(columns: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """(N,) Chebyshev ring of each column (N, 2) about centre (2,): whole about a column,
    halves (1/2, 3/2, ...) about a corner."""
    return np.abs(columns - centre).max(axis=1)


def along_ring(columns: np.ndarray, centre: np.ndarray, clockwise: bool) -> np.ndarray:
    """(N, 2) int: each column one step along its ring about centre (2,) (counter-clockwise
    unless clockwise; a centre column stays)."""
    x, y = (columns - centre).T
    if clockwise:  # mirroring y -> -y reverses the sense: step there and mirror back
        y = -y
    k = np.maximum(np.abs(x), np.abs(y))
    right, top = (x == k) & (y < k), (y == k) & (x > -k)
    left, bottom = (x == -k) & (y > -k), (y == -k) & (x < k)
    dy = np.where(right, 1, np.where(left & ~top, -1, 0)) * (k > 0)
    dx = np.where(top & ~right, -1, np.where(bottom & ~left, 1, 0)) * (k > 0)
    x, y = x + dx, y + dy
    if clockwise:
        y = -y
    return _columns(np.column_stack([x, y]) + centre)


def find_turn(lattice: Lattice, start: np.ndarray, goal_cells: np.ndarray) -> RingTurn | None:
    """The quarter turn that best explains start -> goal cells (N,) int, or None: no
    candidate centre (`turn_centres`) has every start and goal column inside its largest
    ring and enough slots there, or the best turn leaves more than RESIDUAL_SHARE of the
    straight moves."""
    begin, end = lattice.grid[start][:, :2], lattice.grid[goal_cells][:, :2]
    straight = np.abs(end - begin).sum(axis=1).mean()
    if straight == 0:
        return None
    best: RingTurn | None = None
    for centre in turn_centres(lattice, begin, end):
        radius = ring_radius(lattice, centre)
        inside = max(ring_of(begin, centre).max(), ring_of(end, centre).max()) <= radius
        if not inside or start.size > _slots(lattice, centre, radius).size:
            continue
        left = [np.abs(turned(end, centre, -q) - begin).sum(axis=1).mean() for q in (1, 2, 3)]
        q = int(np.argmin(left))
        residual = float(left[q] / straight)
        if best is None or residual < best.residual:
            best = RingTurn(q + 1, centre, residual, radius)
    return best if best is not None and best.residual <= RESIDUAL_SHARE else None


def turn_centres(lattice: Lattice, begin: np.ndarray, end: np.ndarray) -> list[np.ndarray]:
    """Candidate centres (2,) of a turn of columns begin -> end (N, 2) int: the lattice's
    own centre, and the column and the corner nearest the swarm's centre (a turn that maps
    the swarm onto itself fixes its centroid), so a swarm away from the middle of the
    fence turns about itself. A centre is a column or a corner between four (both
    coordinates whole or both halves): only then do quarter turns map columns to columns."""
    nx, ny, _ = lattice.index.shape
    mean = np.concatenate([begin, end]).mean(axis=0)
    candidates = [np.array([nx - 1, ny - 1]) / 2.0, np.rint(mean), np.floor(mean) + 0.5]
    centres: list[np.ndarray] = []
    for centre in candidates:
        whole = centre == np.rint(centre)
        if whole[0] == whole[1] and not any((centre == c).all() for c in centres):
            centres.append(centre)
    return centres


def ring_radius(lattice: Lattice, centre: np.ndarray) -> float:
    """The largest ring k about centre (2,) whose 8k columns all lie in the lattice
    (negative when the centre itself is off it)."""
    nx, ny, _ = lattice.index.shape
    return float(min(centre[0], nx - 1 - centre[0], centre[1], ny - 1 - centre[1]))


def _slots(lattice: Lattice, centre: np.ndarray, radius: float) -> np.ndarray:
    """(S,) int the slot cells, (a + b + c) even, on rings up to radius about centre."""
    slot = lattice.grid.sum(axis=1) % 2 == 0
    return np.flatnonzero(slot & (ring_of(lattice.grid[:, :2], centre) <= radius))


def turn_slots(lattice: Lattice, start: np.ndarray, goal_cells: np.ndarray, turn: RingTurn
               ) -> np.ndarray:
    """(N,) int distinct slot cells, one per drone, by the assignment in the module text."""
    return assign_slots(*slot_costs(lattice, start, goal_cells, turn))


def slot_costs(lattice: Lattice, start: np.ndarray, goal_cells: np.ndarray, turn: RingTurn
               ) -> tuple[np.ndarray, np.ndarray]:
    """(slots (S,) int, cost (N, S) m^2) of the assignment in the module text (~25 ms
    at N = 1000)."""
    slots = _slots(lattice, turn.centre, turn.radius)
    goal_grid = lattice.grid[goal_cells]
    before = turned(goal_grid[:, :2], turn.centre, -turn.quarters)  # R^-1 g, columns
    unturned = lattice.centres[lattice.index[before[:, 0], before[:, 1], goal_grid[:, 2]]]
    ring = ring_of(lattice.grid[slots, :2], turn.centre)
    alpha = ring / max(int(ring.max()), 1)
    cost = (alpha * _squared(lattice.centres[start], lattice.centres[slots])
            + (1.0 - alpha) * _squared(unturned, lattice.centres[slots]))
    return slots, cost


def assign_slots(slots: np.ndarray, cost: np.ndarray) -> np.ndarray:
    """(N,) int the slot of each drone minimising the total cost (N, S) (Hungarian
    method, ~55 ms at N = 1000)."""
    drones, chosen = linear_sum_assignment(cost)
    return slots[chosen[np.argsort(drones)]]


def _squared(points: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """(N, S) squared distances, m^2, from points (N, 3) to slot centres (S, 3), as
    |p|^2 + |s|^2 - 2 p.s (one matrix product: ~5 ms at N = 1000, not ~50)."""
    return ((points**2).sum(axis=1)[:, None] + (slots**2).sum(axis=1)[None, :]
            - 2.0 * points @ slots.T)


class RingPlanner:
    """Gather, turn, settle (module text), one synchronous lattice step per `step`, with
    the interface of `PibtPlanner` (``done``, ``step``, ``step_cost``).

    start, goal_cells: (N,) int distinct cells of lattice; turn: from `find_turn`; slots:
    (N,) int from `turn_slots` (computed here when not given).
    """

    def __init__(self, lattice: Lattice, start: np.ndarray, goal_cells: np.ndarray,
                 turn: RingTurn, slots: np.ndarray | None = None, seed: int = 0) -> None:
        self.lattice, self.goals, self.turn, self.seed = lattice, goal_cells, turn, seed
        self.current = np.asarray(start, dtype=np.int64).copy()
        self.slots = turn_slots(lattice, self.current, goal_cells, turn) if slots is None \
            else np.asarray(slots, dtype=np.int64)
        self.phase = "gather"
        self._pibt = PibtPlanner(self.current, self.slots, lattice.neighbours,
                                 manhattan_rows(lattice, self.slots), seed)
        ring = ring_of(lattice.grid[self.slots, :2], turn.centre)
        self._clockwise = turn.degrees < 0
        quarter_steps = 2 * ring  # 2k columns along ring k per quarter turn
        self._turn_steps = np.rint(quarter_steps * (abs(turn.degrees) // 90)).astype(np.int64)
        self._turn_length = int(self._turn_steps.max(initial=0))
        self._turned = 0
        self.phase_steps = {"gather": 0, "turn": 0, "settle": 0}

    @property
    def done(self) -> bool:
        """True once every drone is at its goal cell."""
        return bool((self.current == self.goals).all())

    @property
    def step_cost(self) -> float:
        """Planning work of the next step, in PIBT steps."""
        return TURN_STEP_COST if self._phase() == "turn" else 1.0

    def step(self) -> np.ndarray:
        """Advance the plan one step; returns the new cells (N,) int."""
        phase = self._phase()
        if phase == "settle" and self.phase != "settle":
            self._pibt = PibtPlanner(self.current, self.goals, self.lattice.neighbours,
                                     manhattan_rows(self.lattice, self.goals), self.seed)
        self.phase = phase
        self.current = self._turn_step() if phase == "turn" else self._pibt.step()
        self.phase_steps[phase] += 1
        return self.current.copy()

    def _phase(self) -> str:
        """The phase of the next step."""
        if self.phase == "gather" and self._pibt.done:
            return "settle" if self._turn_length == 0 else "turn"
        if self.phase == "turn" and self._turned >= self._turn_length:
            return "settle"
        return self.phase

    def _turn_step(self) -> np.ndarray:
        """Every drone whose ring has not turned far enough steps one column along it."""
        grid = self.lattice.grid[self.current]
        moving = self._turned < self._turn_steps
        ahead = along_ring(grid[moving, :2], self.turn.centre, self._clockwise)
        grid[moving, :2] = ahead
        self._turned += 1
        return self.lattice.index[grid[:, 0], grid[:, 1], grid[:, 2]]
