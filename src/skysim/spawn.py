"""The start layout: drones on a spawn grid 1 m apart at hover height, as the paper's repo.

The grid is near-square and centred on the origin. It fills one horizontal layer up to
what fits inside the geofence, then stacks further layers one spacing higher, so even a
thousand drones start inside the fence. `start_positions` applies ``sim.start``: with
"ground" the same grid rests on the ground (z = 0), one layer only. Deterministic; an
optional seeded jitter breaks the perfect symmetry that reactive filters can get stuck on.
"""

from __future__ import annotations

import math

import numpy as np

from skysim.config import MAX_DRONES, Geofence, SimParams
from skysim.errors import InvalidInput


def check_drone_count(n: object) -> int:
    """Return ``n`` as an int in [1, MAX_DRONES] or raise `InvalidInput` saying why."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer):
        raise InvalidInput(f"drone count must be a whole number, got {n!r}")
    if n < 1:
        raise InvalidInput(f"drone count must be at least 1, got {n}")
    if n > MAX_DRONES:
        raise InvalidInput(f"drone count {n} exceeds the maximum of {MAX_DRONES}")
    return int(n)


def spawn_grid(n: int, sim: SimParams | None = None, geofence: Geofence | None = None,
               seed: int = 0) -> np.ndarray:
    """Start positions, (n, 3) m, world: a centred grid at ``sim.hover_height_m``.

    Row-major order: drone 0 is at the back-right corner, drones fill along +Y then +X.
    """
    n = check_drone_count(n)
    sim = sim or SimParams()
    geofence = geofence or Geofence()
    spacing = sim.spawn_spacing_m
    per_side = _per_side(sim, geofence)
    per_layer = min(n, per_side * per_side)
    cols = min(per_side, math.ceil(math.sqrt(per_layer)))
    rows = math.ceil(per_layer / cols)
    index = np.arange(n)
    layer, in_layer = np.divmod(index, rows * cols)
    row, col = np.divmod(in_layer, cols)
    points = np.column_stack([
        (row - (rows - 1) / 2) * spacing,
        (col - (cols - 1) / 2) * spacing,
        sim.hover_height_m + layer * spacing,
    ]).astype(np.float64)
    if sim.spawn_jitter_m > 0:
        rng = np.random.default_rng(seed)
        points += rng.uniform(-sim.spawn_jitter_m, sim.spawn_jitter_m, size=points.shape)
    return points


def start_positions(n: int, sim: SimParams | None = None, geofence: Geofence | None = None,
                    seed: int = 0) -> np.ndarray:
    """The start layout of ``sim.start``, (n, 3) m, world: `spawn_grid` at hover height, or
    for "ground" the same grid landed at z = 0 (jitter in x and y only).

    Raises `InvalidInput` when a ground start needs more than one layer of the grid.
    """
    sim = sim or SimParams()
    geofence = geofence or Geofence()
    points = spawn_grid(n, sim, geofence, seed)
    if sim.start == "ground":
        fits = _per_side(sim, geofence) ** 2
        if n > fits:
            raise InvalidInput(f"a ground start fits {fits} drones on one layer of the "
                               f"{sim.spawn_spacing_m:g} m spawn grid inside the geofence, "
                               f"got {n}; use --start hover")
        points[:, 2] = 0.0
    return points


def _per_side(sim: SimParams, geofence: Geofence) -> int:
    """Drones per side of one spawn-grid layer that fit inside the fence."""
    return 1 + int(min(geofence.x_max - geofence.x_min,
                       geofence.y_max - geofence.y_min) // sim.spawn_spacing_m)
