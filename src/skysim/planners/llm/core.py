"""`LlmPlanner`: the provider-independent loop of every LLM planner.

prompt -> chat backend -> parse (coordinates or program) -> compile -> guard; an invalid
answer goes back to the model with the error, up to ``retries`` times. Transport failures
(timeout, HTTP 429/5xx, refused connection) end the plan at once with a one-line reason;
the session then holds the last goals. Every request is logged (``request_log``).
"""

from __future__ import annotations

import os
import re
import threading
import time
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from skysim.config.llm import LlmParams
from skysim.errors import PlanRejected, SkySimError
from skysim.guard import check_goals
from skysim.planners.base import PlanContext
from skysim.planners.llm.parsing import AnswerInvalid, parse_coordinates, parse_program
from skysim.planners.llm.program import compile_program, program_spec
from skysim.planners.llm.prompt import Message, build_messages, correction_message
from skysim.planners.readback import read_back
from skysim.types import Plan, SwarmState

KEY_VARIABLES = ("GEMINI_API_KEY", "GOOGLE_API_KEY", "OPENAI_API_KEY")
_KEY_PATTERN = re.compile(r"(sk-[A-Za-z0-9_\-]{8,}|AIza[0-9A-Za-z_\-]{16,})")


@dataclass(frozen=True)
class Completion:
    """One model answer: its text and token counts (None where the provider gives none)."""

    text: str
    prompt_tokens: int | None = None
    completion_tokens: int | None = None


class LlmRequestError(SkySimError):
    """The request itself failed (timeout, HTTP error, no connection): not retried."""


class ChatBackend(Protocol):
    """A provider: sends chat messages, returns the answer text."""

    model: str

    def complete(self, messages: list[Message], n: int, mode: str) -> Completion:
        """Answer ``messages`` for ``n`` drones in ``mode`` (structured output where it can).

        Raises `LlmRequestError` (or `PlannerTimeout`) on transport failures.
        """
        ...


def redact(text: str) -> str:
    """``text`` with every API key from the environment (and key-like tokens) masked."""
    for name in KEY_VARIABLES:
        key = os.environ.get(name)
        if key and len(key) >= 4:
            text = text.replace(key, "***")
    return _KEY_PATTERN.sub("***", text)


def one_line(text: str, limit: int = 300) -> str:
    """A redacted single line of at most ``limit`` characters."""
    line = " ".join(redact(str(text)).split())
    return line if len(line) <= limit else line[: limit - 1] + "…"


class LlmPlanner:
    """Plans with a chat model behind ``backend``; see the module docstring."""

    def __init__(self, name: str, backend: ChatBackend, params: LlmParams) -> None:
        self.name = name
        self.backend = backend
        self.params = params
        self.request_log: list[dict[str, Any]] = []
        self._lock = threading.Lock()

    @property
    def mode(self) -> str:
        """"coordinates" or "program"."""
        return self.params.mode

    def plan(self, command: str, state: SwarmState, ctx: PlanContext) -> Plan:
        """Goals (N, 3) m, world, for ``command``; raises `PlanRejected` or `SkySimError`."""
        began = time.perf_counter()
        messages = build_messages(command, state, ctx.geofence, self.mode, ctx.hint)
        error: SkySimError | None = None
        for attempt in range(1 + self.params.retries):
            completion = self._request(command, state.n, messages, attempt)
            try:
                plan = self._answer_to_plan(command, completion.text, state, ctx, began)
            except (AnswerInvalid, PlanRejected) as invalid:
                error = invalid
                self._log_outcome(f"invalid: {one_line(invalid, 160)}")
                messages = [*messages, {"role": "assistant", "content": completion.text[:4000]},
                            correction_message(one_line(invalid, 200), state.n, self.mode)]
                continue
            self._log_outcome("ok")
            return plan
        tries = 1 + self.params.retries
        reason = one_line(error) if error else "no answer"
        raise PlanRejected(f"{self.name} gave no valid plan in {tries} attempt(s): {reason}")

    def _request(self, command: str, n: int, messages: list[Message], attempt: int
                 ) -> Completion:
        started = time.perf_counter()
        row = {"command": command, "planner": self.name, "model": self.backend.model,
               "mode": self.mode, "drones": n, "attempt": attempt + 1}
        try:
            completion = self.backend.complete(messages, n, self.mode)
        except SkySimError as failure:
            message = one_line(failure)
            self._append(row, started, None, f"error: {message}")
            raise type(failure)(message) from None
        except Exception as failure:  # an SDK bug or an unmapped error: one line, no key
            message = one_line(f"{self.name} request failed: {type(failure).__name__}: "
                               f"{failure}")
            self._append(row, started, None, f"error: {message}")
            raise LlmRequestError(message) from None
        self._append(row, started, completion, "pending")
        return completion

    def _append(self, row: dict[str, Any], started: float, completion: Completion | None,
                outcome: str) -> None:
        row = {**row, "latency_s": round(time.perf_counter() - started, 6),
               "prompt_tokens": completion.prompt_tokens if completion else None,
               "completion_tokens": completion.completion_tokens if completion else None,
               "outcome": outcome}
        with self._lock:
            self.request_log.append(row)

    def _log_outcome(self, outcome: str) -> None:
        with self._lock:
            if self.request_log:
                self.request_log[-1]["outcome"] = outcome

    def _answer_to_plan(self, command: str, text: str, state: SwarmState, ctx: PlanContext,
                        began: float) -> Plan:
        if self.mode == "coordinates":
            goals = parse_coordinates(text, state.n)
            ordered, notes, warnings, spec = True, [], [], {"kind": "coordinates"}
        else:
            program = parse_program(text)
            goals, ordered, notes, warnings = compile_program(program, state, ctx)
            spec = program_spec(program, state, ctx)
        landing = spec.get("program", {}).get("action") == "land"
        goals = check_goals(goals, state.n, ctx.geofence, landing=landing)
        said = read_back(spec if spec["kind"] == "motion" else spec.get("program", spec), goals)
        return Plan(command=command, planner=self.name, goals=np.asarray(goals),
                    ordered=ordered, latency_s=time.perf_counter() - began,
                    notes=(said, f"{self.backend.model} ({self.mode} mode)", *notes),
                    warnings=tuple(warnings),
                    spec={**spec, **({"action": "land"} if landing else {})})


def answer_tokens(n: int, mode: str, configured: int = 0) -> int:
    """Token budget of one answer: fixed for programs, ~16 tokens per drone for coordinates."""
    if configured:
        return configured
    return 400 if mode == "program" else 64 + 16 * n
