"""What the ground station accepts: swarm size and command text, checked at the boundary."""

from __future__ import annotations

from skysim.errors import InvalidInput
from skysim.inputs import MAX_COMMAND_CHARS, command_text
from skysim.spawn import check_drone_count

__all__ = ["MAX_COMMAND_CHARS", "MAX_WEB_DRONES", "command_text", "web_drone_count"]

MAX_WEB_DRONES = 1000
"""Largest swarm the ground station streams (the core goes to 10,000)."""


def web_drone_count(n: object) -> int:
    """``n`` as a drone count the ground station flies (1..`MAX_WEB_DRONES`)."""
    n = check_drone_count(n)
    if n > MAX_WEB_DRONES:
        raise InvalidInput(f"the ground station flies at most {MAX_WEB_DRONES} drones, got {n}")
    return n


