"""The ground station's command log: one `CommandRecord` per command, control or drawing.

A record moves through statuses as the live session handles it:

    planning -> flying -> converged | stalled | superseded | stopped | interrupted
    planning -> rejected | failed | superseded | stopped | interrupted
    planning -> awaiting_confirmation -> flying ... | cancelled | superseded | stopped
    held (a "stop all")

A command of several steps keeps one record; ``steps`` says what became of each step
(pending, planning, flying, converged, stalled, time_limit, rejected, failed, skipped, ...)
and ``step`` which one is current. Each record says in words what happened (``message``),
e.g. "converged in 14.2 s", and carries the plan's read-back line ("read back: ...").
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from skysim.types import Plan

FINAL = ("converged", "stalled", "rejected", "failed", "superseded", "stopped", "interrupted",
         "held", "cancelled")
"""Statuses after which a record no longer changes."""


@dataclass
class CommandRecord:
    """One command and what became of it (mutable; owned by the live session's lock).

    source: "text" (command box or API), "voice" (a transcript sent), "canvas" (a drawn
    pattern) or "control" (stop all).
    submitted_s / applied_s: simulated time the command arrived / its goals took effect, s.
    """

    id: int
    text: str
    source: str = "text"
    status: str = "planning"
    submitted_s: float = 0.0
    planner: str | None = None
    latency_s: float | None = None
    notes: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    reason: str = ""
    applied_s: float | None = None
    convergence_time_s: float | None = None
    message: str = "planning…"
    read_back: str = ""
    steps: list[dict[str, str]] = field(default_factory=list)
    step: int | None = None

    @property
    def done(self) -> bool:
        """True once the status is final."""
        return self.status in FINAL

    def take_plan(self, plan: Plan) -> None:
        """Copy what the planner said (planner, latency, notes, warnings) into the record."""
        self.planner = plan.planner
        self.latency_s = float(plan.latency_s)
        self.notes = list(plan.notes)
        self.warnings = list(plan.warnings)
        self.read_back = read_back_line(plan.notes)

    def set_steps(self, steps: list[tuple[str, str]]) -> None:
        """Start a command of several steps: (command, read-back) each, the first current."""
        self.steps = [{"command": text, "status": "pending", "read_back": said}
                      for text, said in steps]
        self.step = 0

    def mark_step(self, index: int, status: str, read_back: str | None = None) -> None:
        """Set step ``index``'s status (and its read-back after a re-plan)."""
        if 0 <= index < len(self.steps):
            self.steps[index]["status"] = status
            if read_back is not None:
                self.steps[index]["read_back"] = read_back

    def end_steps(self, status: str) -> None:
        """The command ended: the current step takes ``status`` unless it already has a
        final one; the steps after it are skipped."""
        if self.step is None:
            return
        current = self.steps[self.step]
        if current["status"] not in (*FINAL, "time_limit"):
            current["status"] = status
        for later in self.steps[self.step + 1:]:
            later["status"] = "skipped"

    def finish(self, status: str, message: str, reason: str = "") -> None:
        """Set a final (or flying) status with its one-line message."""
        self.status, self.message, self.reason = status, message, reason

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form (the API's CommandInfo)."""
        return {
            "id": self.id, "text": self.text, "source": self.source, "status": self.status,
            "submitted_s": round(self.submitted_s, 3), "planner": self.planner,
            "latency_s": self.latency_s, "notes": self.notes, "warnings": self.warnings,
            "reason": self.reason,
            "applied_s": None if self.applied_s is None else round(self.applied_s, 3),
            "convergence_time_s": (None if self.convergence_time_s is None
                                   else round(self.convergence_time_s, 2)),
            "message": self.message, "read_back": self.read_back,
            "steps": [dict(step) for step in self.steps], "step": self.step,
        }


def read_back_line(notes: tuple[str, ...] | list[str]) -> str:
    """The plan's read-back note ("read back: ..."), else a sequence's "N steps: ..." line,
    else ""."""
    return next((n for n in notes if n.startswith("read back: ")),
                next((n for n in notes if n.split(" ", 2)[1:2] == ["steps:"]), ""))


class CommandLog:
    """The last `limit` records, newest last, with a version that changes on every update."""

    def __init__(self, limit: int = 200) -> None:
        self.limit = limit
        self.records: list[CommandRecord] = []
        self.version = 0
        self._next_id = 1

    def add(self, text: str, source: str, time_s: float) -> CommandRecord:
        """Start a new record."""
        record = CommandRecord(self._next_id, text, source, submitted_s=time_s)
        self._next_id += 1
        self.records = [*self.records, record][-self.limit:]
        self.touch()
        return record

    def touch(self) -> None:
        """Mark the log changed (a record was updated)."""
        self.version += 1

    def get(self, command_id: int) -> CommandRecord | None:
        """The record with ``command_id``, if still kept."""
        return next((r for r in self.records if r.id == command_id), None)

    def to_list(self) -> list[dict[str, Any]]:
        """Every kept record as JSON-able dicts, oldest first."""
        return [record.to_dict() for record in self.records]
