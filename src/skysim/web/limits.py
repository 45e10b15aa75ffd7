"""What the ground station accepts: swarm size and command text, checked at the boundary."""

from __future__ import annotations

from skysim.errors import InvalidInput
from skysim.spawn import check_drone_count

MAX_WEB_DRONES = 1000
"""Largest swarm the ground station streams (the core goes to 10,000)."""
MAX_COMMAND_CHARS = 2000
"""Longest command text accepted."""


def web_drone_count(n: object) -> int:
    """``n`` as a drone count the ground station flies (1..`MAX_WEB_DRONES`)."""
    n = check_drone_count(n)
    if n > MAX_WEB_DRONES:
        raise InvalidInput(f"the ground station flies at most {MAX_WEB_DRONES} drones, got {n}")
    return n


def command_text(text: object) -> str:
    """``text`` stripped, refused when empty or over `MAX_COMMAND_CHARS`."""
    if not isinstance(text, str) or not text.strip():
        raise InvalidInput("the command text is empty; try \"Form a circle of radius 2 m\"")
    if len(text) > MAX_COMMAND_CHARS:
        raise InvalidInput(f"the command is {len(text)} characters; the limit is "
                           f"{MAX_COMMAND_CHARS}")
    return text.strip()
