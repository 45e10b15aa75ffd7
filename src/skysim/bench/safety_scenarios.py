"""Scenarios of the safety benchmark: start positions and goals (N, 3) m, world frame.

Every scenario starts on the spawn grid (1 m lattice at hover height, layers stacked 1 m
up past 21 x 21, seeded +-5 cm jitter so no filter rides on perfect symmetry).

- swap-opposite: the planner's "swap with the drone directly opposite" (each drone's goal
  is the start point nearest its point reflection through the swarm's centroid, in 3D:
  with a partial top layer the centroid sits off the grid's centre, so layers trade
  places too; the goals are the start points permuted).
- converge: "converge on one point" (all goals equal: the goals are *not* spaced r_min
  apart, so no filter can bring everyone there; the arrival target does not apply).
- random-permutation: every drone flies to another drone's start point (seeded).
- star, christmas-tree: the paper's dense N = 30 formations from the offline planner,
  assigned by the Hungarian method (run only at N = 30).
- formation-change: the 1-3 layer spawn lattice into a compact 5-layer box lattice, 1 m
  spacing (for N = 1000: 15 x 15 x 5 minus the corners), assigned.
- swap-off-centre: the swap of swap-opposite, but the swarm is a compact block (three 1 m
  layers from 1 m up, 15 x 15 x 3 at N = 675, jittered) centred at OFF_CENTRE_M = (2, 0)
  instead of on the fence's centre: dense-swarm tricks tied to the fence's own lattice
  (ring turns about its centre column) do not apply to it. Run up to N = 768 (LARGEST).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skysim.assignment import assigned_goals
from skysim.config import Config
from skysim.formations import min_spacing
from skysim.planners.base import PlanContext
from skysim.planners.offline.planner import OfflinePlanner
from skysim.spawn import spawn_grid
from skysim.types import SwarmState

SCENARIOS = ("swap-opposite", "converge", "random-permutation", "star", "christmas-tree",
             "formation-change", "swap-off-centre")
PAPER_ONLY = {"star": 30, "christmas-tree": 30}
"""Scenarios run only at the paper's swarm size."""
LARGEST = {"swap-off-centre": 3 * 16 * 16}
"""Scenarios run only up to a size: three off-centre layers fit 16 x 16 well inside the fence."""
_SWAP = "All drones swap positions with the drone directly opposite to you."
_TEXT = {"swap-opposite": _SWAP, "swap-off-centre": _SWAP,
         "converge": "All drones converge on one point.",
         "star": "Form a star.", "christmas-tree": "Form a christmas tree."}
JITTER_M = 0.05
OFF_CENTRE_M = (2.0, 0.0)
"""Where swap-off-centre's block is centred in X and Y, m."""
OFF_CENTRE_LAYERS = 3


@dataclass(frozen=True)
class Case:
    """One scenario at one size: start (N, 3) m, goals (N, 3) m, and whether the goals are
    spaced at least r_min (only then must >= 99 % arrive)."""

    scenario: str
    start: np.ndarray
    goals: np.ndarray
    spaced: bool


def start_positions(n: int, seed: int = 0) -> np.ndarray:
    """The spawn grid with seeded jitter, (n, 3) m."""
    rng = np.random.default_rng(seed)
    return spawn_grid(n) + rng.uniform(-JITTER_M, JITTER_M, (n, 3))


def box_lattice(n: int, spacing: float = 1.0, layers: int = 5, z0: float = 0.7) -> np.ndarray:
    """n points of a compact box lattice (the n nearest its axis), (n, 3) m."""
    layers = max(1, min(layers, math.ceil(n ** (1 / 3))))
    side = math.ceil(math.sqrt(n / layers))
    axis = (np.arange(side) - (side - 1) / 2) * spacing
    x, y, z = np.meshgrid(axis, axis, z0 + spacing * np.arange(layers), indexing="ij")
    points = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    radial = np.hypot(points[:, 0], points[:, 1]) + 1e-6 * np.arange(len(points))
    return points[np.argsort(radial, kind="stable")[:n]]


def off_centre_block(n: int, seed: int = 0) -> np.ndarray:
    """n points of a compact three-layer 1 m box lattice from 1 m up, centred at
    OFF_CENTRE_M, with the spawn grid's seeded jitter, (n, 3) m."""
    block = box_lattice(n, layers=OFF_CENTRE_LAYERS, z0=1.0)
    block[:, :2] += np.asarray(OFF_CENTRE_M)
    rng = np.random.default_rng(seed)
    return block + rng.uniform(-JITTER_M, JITTER_M, (n, 3))


def make_case(scenario: str, n: int, seed: int = 0, config: Config | None = None) -> Case:
    """Start and goals for ``scenario`` with ``n`` drones."""
    config = config or Config()
    start = off_centre_block(n, seed) if scenario == "swap-off-centre" \
        else start_positions(n, seed)
    if scenario == "random-permutation":
        goals = start[np.random.default_rng(seed + 1).permutation(n)]
    elif scenario == "formation-change":
        goals = assigned_goals(start, box_lattice(n))
    elif scenario in _TEXT:
        plan = OfflinePlanner().plan(_TEXT[scenario], SwarmState.at_rest(start),
                                     PlanContext(config.geofence, config.apf.r_min,
                                                 v_max=config.apf.v_max))
        goals = plan.goals if plan.ordered else assigned_goals(start, plan.goals)
    else:
        raise ValueError(f"unknown scenario {scenario!r}; valid: {', '.join(SCENARIOS)}")
    spaced = n < 2 or min_spacing(goals) >= config.apf.r_min - 1e-9
    return Case(scenario, start, np.asarray(goals, dtype=np.float64), bool(spaced))


def scenarios_for(n: int, names: tuple[str, ...] = SCENARIOS) -> list[str]:
    """The scenarios that run at size n."""
    return [s for s in names if PAPER_ONLY.get(s, n) == n and n <= LARGEST.get(s, n)]
