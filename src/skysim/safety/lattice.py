"""The routing lattice of the CBF filter's traffic layer: cells, lanes and distance tables.

A dense swarm reconfiguring inside a small geofence (1000 drones in three 1 m layers under a
5 m ceiling) has almost no free air: a drone cannot pass between two neighbours 1 m apart
(it needs 2 r_safe = 1.61 m), so purely reactive filters jam like a sliding puzzle. The
traffic layer (`skysim.safety.routes`) therefore plans on a lattice whose cells are as far
apart as the drones already are, and flies the plan through the CBF.

Cells: the points (o_x + s a, o_y + s b, z_0 + h c) (integer a, b, c) inside the geofence:
horizontal spacing s (``cbf.route_spacing_m``), offsets o fitted to the goals
(`fit_offset`), levels every h (``cbf.route_level_spacing_m``) from the minimum safe
altitude z_0 up. Both spacings are >= r_safe, so drones resting on distinct cells are
safe. Moves: to one of the 6 face neighbours, or stay. With s = 1 m and h = 0.85 m a
drone moving along an edge passes every other cell at >= 0.98 m, and two drones on
distinct edges without a common end stay >= 0.85 m apart; only a drone entering a cell as
its occupant leaves it sideways comes closer (0.60-0.71 m if both start at once), which
the CBF resolves by holding the follower back a few tenths of a second. Six levels of
0.85 m fit under the default 5 m ceiling where four of 1 m do: the N = 1000 spawn
(three layers) then fills 38 % of the cells instead of 57 %.

Lanes: the distance tables that steer every drone are weighted so that, in each level,
rows of cells alternate between +X and -X traffic and columns between +Y and -Y (and the
pattern shifts by one per level, like one-way streets stacked in a car park). Moving
against a lane costs ``cbf.route_against_cost`` instead of 1. Opposing flows then pass on
neighbouring lanes instead of meeting head-on; measured on the N = 1000 random
permutation (four 1 m levels, PIBT plan): 95 % -> 99 % of drones at their goals by step 55.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

from skysim.config import Geofence

DIRECTIONS = np.array([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)])
"""The 6 moves, in the column order of `Lattice.neighbours`."""
CEILING_MARGIN_M = 0.25
"""Cells keep at least this far below the geofence top, m."""
EDGE_SLACK = 0.1
"""A cell up to this share of the spacing outside the fence is kept, moved onto its face."""


@dataclass(frozen=True)
class Lattice:
    """centres: (V, 3) m, world; grid: (V, 3) int cell coordinates; neighbours: (V, 6) int
    cell index or -1 (DIRECTIONS order); index: (nx, ny, nz) int cell number; origin: (3,)
    m of cell (0, 0, 0); spacing: (3,) m along X, Y, Z."""

    centres: np.ndarray
    grid: np.ndarray
    neighbours: np.ndarray
    index: np.ndarray
    origin: np.ndarray
    spacing: np.ndarray

    @property
    def size(self) -> int:
        """Number of cells V."""
        return int(self.centres.shape[0])

    def cells_of(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest cell of each point (N, 3) m: (cell (N,) int, -1 outside; |offset| from
        it per axis (N, 3) m, inf outside)."""
        grid = np.rint((points - self.origin) / self.spacing).astype(np.int64)
        shape = np.array(self.index.shape)
        inside = ((grid >= 0) & (grid < shape)).all(axis=1)
        cell = np.full(points.shape[0], -1, dtype=np.int64)
        cell[inside] = self.index[tuple(grid[inside].T)]
        error = np.full(points.shape, math.inf)
        error[inside] = np.abs(points[inside] - self.centres[cell[inside]])
        return cell, error


def fit_offset(points: np.ndarray, spacing: float) -> np.ndarray:
    """(2,) m in [-s/2, s/2]: the X and Y lattice offsets that best fit points (N, 3) m
    (the circular mean of their coordinates modulo the spacing s)."""
    phase = 2.0 * math.pi * points[:, :2] / spacing
    angle = np.arctan2(np.sin(phase).mean(axis=0), np.cos(phase).mean(axis=0))
    return angle / (2.0 * math.pi) * spacing


def build_lattice(fence: Geofence, spacing: float, level_spacing: float,
                  offset: np.ndarray) -> Lattice:
    """All cells inside ``fence``: X and Y at offset (2,) m + k ``spacing``, levels from
    the fence's minimum safe altitude up to CEILING_MARGIN_M below its top, every
    ``level_spacing`` m."""
    step = np.array([spacing, spacing, level_spacing], dtype=np.float64)
    low = np.array([fence.x_min, fence.y_min, fence.min_safe_altitude_m])
    high = np.array([fence.x_max, fence.y_max, fence.z_max - CEILING_MARGIN_M])
    anchor = np.array([offset[0], offset[1], low[2]])
    first = np.ceil((low - anchor) / step - EDGE_SLACK)
    last = np.floor((high - anchor) / step + EDGE_SLACK)
    shape = np.maximum(last - first + 1, 0).astype(int)
    origin = anchor + first * step
    grid = np.indices(shape).reshape(3, -1).T
    index = np.arange(grid.shape[0]).reshape(shape)
    neighbours = np.full((grid.shape[0], 6), -1, dtype=np.int64)
    for k, move in enumerate(DIRECTIONS):
        to = grid + move
        ok = ((to >= 0) & (to < shape)).all(axis=1)
        neighbours[ok, k] = index[tuple(to[ok].T)]
    centres = np.clip(origin + grid * step, low, high)
    return Lattice(centres, grid, neighbours, index, origin, step)


def lane_costs(lattice: Lattice, against: float) -> np.ndarray:
    """(V, 6) cost of each move: 1, or ``against`` for a move against its lane."""
    a, b, c = lattice.grid.T
    x_lane = np.where((b + c) % 2 == 0, 0, 1)  # the allowed X move of row b on level c
    y_lane = np.where((a + c) % 2 == 0, 2, 3)
    costs = np.ones((lattice.size, 6))
    for k in range(4):
        lane = x_lane if k < 2 else y_lane
        costs[lane != k, k] = against
    return costs


def move_graph(lattice: Lattice, costs: np.ndarray) -> csr_matrix:
    """The reversed move graph (V, V), weighted by ``costs`` (V, 6): Dijkstra from a goal
    cell on it gives every cell's cost to reach that goal."""
    rows = np.repeat(np.arange(lattice.size), 6)
    cols = lattice.neighbours.ravel()
    valid = cols >= 0
    graph = csr_matrix((costs.ravel()[valid], (rows[valid], cols[valid])),
                       shape=(lattice.size, lattice.size))
    return graph.T.tocsr()


def distance_tables(lattice: Lattice, costs: np.ndarray, goal_cells: np.ndarray
                    ) -> np.ndarray:
    """(N, V) lane-weighted cost from every cell to each drone's goal cell (Dijkstra on
    the reversed move graph, once per distinct goal)."""
    goals, which = np.unique(goal_cells, return_inverse=True)
    to_goal = shortest_path(move_graph(lattice, costs), method="D", indices=goals)
    return to_goal[which]
