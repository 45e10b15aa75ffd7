"""The live loop's health: does the 20 Hz loop tick, and what broke if not.

A tick that raises (a filter or backend bug, a bad plugin) must not kill the loop thread
while the API goes on serving the last state. `LoopHealth` counts such failures, keeps the
last error, and emits one "tick_failed" event per distinct error (not one per tick at
20 Hz); `/api/state` carries `to_dict()` as its ``health`` field.
"""

from __future__ import annotations

import time
from typing import Any, Protocol


class _Emitter(Protocol):
    def emit(self, kind: str, message: str = "", **data: object) -> Any: ...


class LoopHealth:
    """ok / failing, with the count of failed ticks and the last error (one line)."""

    def __init__(self) -> None:
        self.failed_ticks = 0
        self.last_error: str | None = None
        self.failing = False
        self.last_tick_wall = time.monotonic()

    def ticked(self) -> None:
        """A tick went through: healthy again."""
        self.failing = False
        self.last_tick_wall = time.monotonic()

    def failed(self, error: str, session: _Emitter) -> None:
        """A tick raised ``error`` (one line); the first of a kind is an event."""
        error = " ".join(error.split())[:300]
        self.failed_ticks += 1
        if not self.failing or error != self.last_error:
            session.emit("tick_failed", f"tick failed: {error}; holding position",
                         error=error, failed_ticks=self.failed_ticks)
        self.failing, self.last_error = True, error

    def to_dict(self) -> dict[str, Any]:
        """JSON-able: ok, failed_ticks, last_error, seconds since the last good tick."""
        return {"ok": not self.failing, "failed_ticks": self.failed_ticks,
                "last_error": self.last_error,
                "since_last_tick_s": round(time.monotonic() - self.last_tick_wall, 3)}
