"""The routing lattice of the CBF filter's traffic layer: cells, lanes and distance tables.

A dense swarm reconfiguring inside a small geofence (1000 drones in three 1 m layers under a
5 m ceiling) has almost no free air: a drone cannot pass between two neighbours 1 m apart
(it needs 2 r_safe = 1.61 m), so purely reactive filters jam like a sliding puzzle. The
traffic layer (`skysim.safety.routes`) therefore plans on a lattice whose cells are as far
apart as the drones already are, and flies the plan through the CBF.

Cells: the points o + s (a, b, c) (integer a, b, c) inside the geofence, with spacing s
(``cbf.route_spacing_m`` >= r_safe, so drones resting on distinct cells are safe) and the
offset o fitted to the goals (`fit_offset`). Moves: to one of the 6 face neighbours, or
stay. The cells along a straight move are >= sqrt(s^2 + s^2 / 4) from every other cell,
so a drone moving between free cells passes every resting drone at >= 1.118 s.

Lanes: the distance tables that steer every drone are weighted so that, in each level,
rows of cells alternate between +X and -X traffic and columns between +Y and -Y (and the
pattern shifts by one per level, like one-way streets stacked in a car park). Moving
against a lane costs ``cbf.route_against_cost`` instead of 1. Opposing flows then pass on
neighbouring lanes instead of meeting head-on; measured on the N = 1000 random
permutation (PIBT plan, 120 steps max): 95 % -> 99 % of drones at their goals by step 55.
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
    """centres: (V, 3) m, world; neighbours: (V, 6) int cell index or -1 (DIRECTIONS
    order); index: (nx, ny, nz) int cell number or -1; origin: (3,) m of cell (0, 0, 0);
    spacing: m."""

    centres: np.ndarray
    neighbours: np.ndarray
    index: np.ndarray
    origin: np.ndarray
    spacing: float

    @property
    def size(self) -> int:
        """Number of cells V."""
        return int(self.centres.shape[0])

    def cells_of(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest cell of each point (N, 3) m: (cell (N,) int, -1 outside; error (N,) m)."""
        grid = np.rint((points - self.origin) / self.spacing).astype(np.int64)
        shape = np.array(self.index.shape)
        inside = ((grid >= 0) & (grid < shape)).all(axis=1)
        cell = np.full(points.shape[0], -1, dtype=np.int64)
        cell[inside] = self.index[tuple(grid[inside].T)]
        error = np.full(points.shape[0], math.inf)
        known = cell >= 0
        error[known] = np.linalg.norm(points[known] - self.centres[cell[known]], axis=1)
        return cell, error


def fit_offset(points: np.ndarray, spacing: float) -> np.ndarray:
    """(3,) m in [-s/2, s/2]: the lattice offset per axis that best fits points (N, 3) m
    (the circular mean of their positions modulo the spacing s)."""
    phase = 2.0 * math.pi * points / spacing
    angle = np.arctan2(np.sin(phase).mean(axis=0), np.cos(phase).mean(axis=0))
    return angle / (2.0 * math.pi) * spacing


def build_lattice(fence: Geofence, spacing: float, offset: np.ndarray) -> Lattice:
    """All cells o + s k inside ``fence`` (z from its minimum safe altitude to
    CEILING_MARGIN_M below its top)."""
    low = np.array([fence.x_min, fence.y_min, fence.min_safe_altitude_m])
    high = np.array([fence.x_max, fence.y_max, fence.z_max - CEILING_MARGIN_M])
    first = np.ceil((low - offset) / spacing - EDGE_SLACK)
    last = np.floor((high - offset) / spacing + EDGE_SLACK)
    shape = np.maximum(last - first + 1, 0).astype(int)
    origin = offset + first * spacing
    grid = np.indices(shape).reshape(3, -1).T
    index = np.arange(grid.shape[0]).reshape(shape) if grid.size else np.zeros(shape, int)
    neighbours = np.full((grid.shape[0], 6), -1, dtype=np.int64)
    for k, step in enumerate(DIRECTIONS):
        to = grid + step
        ok = ((to >= 0) & (to < shape)).all(axis=1)
        neighbours[ok, k] = index[tuple(to[ok].T)]
    centres = np.clip(origin + grid * spacing, low, high)
    return Lattice(centres, neighbours, index, origin, float(spacing))


def lane_costs(lattice: Lattice, against: float) -> np.ndarray:
    """(V, 6) cost of each move: 1, or ``against`` for a move against its lane."""
    a, b, c = (np.rint((lattice.centres - lattice.origin) / lattice.spacing).astype(int).T)
    x_lane = np.where((b + c) % 2 == 0, 0, 1)  # the allowed X move of row b on level c
    y_lane = np.where((a + c) % 2 == 0, 2, 3)
    costs = np.ones((lattice.size, 6))
    for k in range(4):
        lane = x_lane if k < 2 else y_lane
        costs[lane != k, k] = against
    return costs


def distance_tables(lattice: Lattice, costs: np.ndarray, goal_cells: np.ndarray
                    ) -> np.ndarray:
    """(N, V) lane-weighted cost from every cell to each drone's goal cell (Dijkstra on
    the reversed move graph, once per distinct goal)."""
    rows = np.repeat(np.arange(lattice.size), 6)
    cols = lattice.neighbours.ravel()
    valid = cols >= 0
    graph = csr_matrix((costs.ravel()[valid], (rows[valid], cols[valid])),
                       shape=(lattice.size, lattice.size))
    goals, which = np.unique(goal_cells, return_inverse=True)
    to_goal = shortest_path(graph.T.tocsr(), method="D", indices=goals)
    return to_goal[which]
