"""Counting the contacts MuJoCo detects: drone-drone pairs and drones touching the world.

MuJoCo lists every touching geom pair of a step in ``data.contact`` (penetration depth
>= 0, margin 0). A geom belongs to drone ``geom_drone[g]`` (its body id - 1), or to the
world (ground, obstacles) where that is -1. A drone resting on, landing on or taking off
from the ground plane (``ground_geom``, marked by `set_ground_ok` each control tick) is
not touching it by accident: it counts in ``landed``, not in ``grounded``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

LISTED_PAIRS = 50
"""The summary lists at most this many touching drone pairs."""


_FEW = 32
"""Up to this many contacts in a step are counted in plain Python, more with numpy."""


class ContactCounter:
    """Accumulates contacts over physics steps; `count` is called only when ncon > 0."""

    def __init__(self, geom_drone: np.ndarray, ground_geom: int | None = None) -> None:
        self.geom_drone = np.asarray(geom_drone)
        self.ground_geom = -1 if ground_geom is None else int(ground_geom)
        self.pairs: set[tuple[int, int]] = set()
        self.grounded: set[int] = set()
        """Drones that touched the world by accident (an obstacle, or the ground in flight)."""
        self.landed: set[int] = set()
        """Drones that rested on the ground plane (landed, or before a takeoff)."""
        self._ground_ok: list[bool] = [False] * int(self.geom_drone.max(initial=-1) + 1)
        self.drone_drone_steps = 0
        self.drone_world_steps = 0
        self._owner: list[int] = self.geom_drone.tolist()
        self._last: tuple[bytes, int, int] = (b"", 0, 0)  # geom pairs, their two flags

    def set_ground_ok(self, ground_ok: np.ndarray) -> None:
        """Drones (N,) bool whose contacts with the ground plane are landings from now on."""
        flags = np.asarray(ground_ok, dtype=bool).tolist()
        if flags != self._ground_ok:
            self._ground_ok = flags
            self._last = (b"", 0, 0)  # the same geoms may now count differently

    def count(self, data: Any) -> None:
        """Add the contacts of the step just taken (``data`` is a mujoco.MjData)."""
        geom = data.contact.geom
        key = geom.tobytes()
        last, drone_drone, drone_world = self._last
        if key == last:  # the same touching geoms as the step before: nothing new to add
            self.drone_drone_steps += drone_drone
            self.drone_world_steps += drone_world
            return
        if len(geom) <= _FEW:
            self._count_few(key, geom.tolist())
            return
        owners = self.geom_drone[geom]  # (ncon, 2)
        both = (owners >= 0).all(axis=1)
        drone_drone = int(both.any())
        if drone_drone:
            pairs = np.sort(owners[both], axis=1)
            self.pairs.update(map(tuple, pairs.tolist()))
        world = ~both
        drone_world = 0
        if world.any():
            drone_world = self._world(geom[world].tolist(), owners[world].max(axis=1).tolist())
        self.drone_drone_steps += drone_drone
        self.drone_world_steps += drone_world
        self._last = (key, drone_drone, drone_world)

    def _count_few(self, key: bytes, geom: list[list[int]]) -> None:
        """`count` for a few contacts, in plain Python (cheaper than numpy there)."""
        owner, drone_drone, drone_world = self._owner, 0, 0
        for g1, g2 in geom:
            a, b = owner[g1], owner[g2]
            if a >= 0 and b >= 0:
                drone_drone = 1
                self.pairs.add((a, b) if a < b else (b, a))
            elif self._world_one(g1 if a < 0 else g2, max(a, b)):
                drone_world = 1
        self.drone_drone_steps += drone_drone
        self.drone_world_steps += drone_world
        self._last = (key, drone_drone, drone_world)

    def _world(self, geoms: list[list[int]], drones: list[int]) -> int:
        """Count drone-world contacts (geom pairs, their drones); 1 if any was an accident."""
        accident = 0
        for (g1, g2), drone in zip(geoms, drones, strict=True):
            world_geom = g1 if self._owner[g1] < 0 else g2
            accident |= self._world_one(world_geom, drone)
        return accident

    def _world_one(self, world_geom: int, drone: int) -> bool:
        """Count one drone-world contact; True if it was an accident, not a landing."""
        if world_geom == self.ground_geom and self._ground_ok[drone]:
            self.landed.add(drone)
            return False
        self.grounded.add(drone)
        return True

    def summary(self) -> dict[str, Any]:
        """JSON-able counts: distinct touching pairs/drones and physics steps with contact."""
        return {
            "drone_drone": len(self.pairs),
            "drone_ground": len(self.grounded),  # the ground plane or a static obstacle
            "drone_landed": len(self.landed),  # rested on the ground: landed, or took off
            "drone_drone_steps": self.drone_drone_steps,
            "drone_ground_steps": self.drone_world_steps,
            "drone_drone_pairs": sorted(self.pairs)[:LISTED_PAIRS],
            "source": "MuJoCo contacts (engine-detected), counted every physics step",
        }
