"""Judging one language-benchmark case: its start positions, the planner's outcome, a verdict.

Pure functions: `start_positions` builds P (N, 3) m from a `Case`, and `judge` compares an
`Outcome` (what the planner did, its last step's goals G (N, 3) m) with what the case
expects, using the checks of `skysim.bench.language_checks`. The case format is in
docs/language.md.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skysim.bench.language_checks import (
    DRONE_CHECKS,
    POSE_TOL_M,
    SHAPE_CHECKS,
    check_same_as,
    compare,
    match_deviation,
)
from skysim.spawn import spawn_grid

STARTS = ("spawn", "ground", "circle", "line")
EXPECTS = ("fly", "hold", "refuse")
OUTCOMES = ("flew", "held", "refused")
CHECK_KEYS = frozenset({*SHAPE_CHECKS, *DRONE_CHECKS, "steps", "same_as"})
CIRCLE_RADIUS_M = 3.0
LINE_HEIGHT_M = CIRCLE_HEIGHT_M = 2.0


@dataclass(frozen=True)
class Case:
    """One benchmark case (validated by `skysim.bench.language_cases.load_cases`).

    start: a layout name of `STARTS` or explicit positions, ``drones`` rows of (x, y, z) m.
    check: check name -> value, only for ``expect == "fly"``.
    """

    id: str
    category: str
    command: str
    expect: str
    drones: int = 10
    start: str | tuple[tuple[float, float, float], ...] = "spawn"
    check: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Outcome:
    """What a planner did with a case's command.

    kind: "flew" (a guarded plan that moves), "held" (a plan whose goals equal the start)
        or "refused" (the planner or the guard refused).
    goals: the last step's goals, (N, 3) m, world; None when refused.
    ordered: True when row i of ``goals`` is drone i's goal (through every step).
    steps: how many sequential steps the plan had.
    reason: the refusal's message (or the crash's text).
    proper_refusal: the refusal was `CommandNotUnderstood` or `PlanRejected`.
    crashed: the planner raised something other than a `SkySimError` (the case fails).
    """

    kind: str
    goals: np.ndarray | None = None
    ordered: bool = False
    steps: int = 1
    reason: str = ""
    proper_refusal: bool = False
    crashed: bool = False


def start_positions(case: Case) -> np.ndarray:
    """The case's start P, (N, 3) m, world.

    spawn: the spawn grid (near-square, 1 m apart, z = 1 m, centred on (0, 0));
    ground: the same at z = 0; circle: drone i at (3 cos 2πi/N, 3 sin 2πi/N, 2);
    line: along +Y, 1 m apart, z = 2 m, centred on (0, 0). Raises ValueError for a ground
    start of more drones than one layer of the grid holds.
    """
    n = case.drones
    if not isinstance(case.start, str):
        return np.asarray(case.start, dtype=np.float64).reshape(n, 3)
    if case.start in ("spawn", "ground"):
        points = spawn_grid(n)
        if case.start == "ground":
            if np.ptp(points[:, 2]) > 0:
                raise ValueError(f"a ground start fits one layer of the spawn grid, "
                                 f"{int((points[:, 2] == points[0, 2]).sum())} drones")
            points[:, 2] = 0.0
        return points
    i = np.arange(n)
    if case.start == "circle":
        angle = 2.0 * np.pi * i / n
        return np.column_stack([CIRCLE_RADIUS_M * np.cos(angle),
                                CIRCLE_RADIUS_M * np.sin(angle), np.full(n, CIRCLE_HEIGHT_M)])
    if case.start == "line":
        return np.column_stack([np.zeros(n), i - (n - 1) / 2.0, np.full(n, LINE_HEIGHT_M)])
    raise ValueError(f"unknown start {case.start!r}; expected one of {', '.join(STARTS)}")


def equals_start(goals: np.ndarray, start: np.ndarray, ordered: bool) -> bool:
    """True when no drone would move: goals (N, 3) m within 0.02 m of the start (N, 3) m,
    drone by drone when ordered, as sets otherwise."""
    return match_deviation(goals, start, ordered, POSE_TOL_M)[0] <= POSE_TOL_M


def check_failures(check: Mapping[str, Any], outcome: Outcome, start: np.ndarray) -> list[str]:
    """The reasons of every check of ``check`` that ``outcome``'s goals fail, in order."""
    goals = np.asarray(outcome.goals, dtype=np.float64)
    reasons = []
    for key, value in check.items():
        if key in SHAPE_CHECKS:
            reason = SHAPE_CHECKS[key](goals, value)
        elif key in DRONE_CHECKS:
            expected, cols, tol = DRONE_CHECKS[key](start, value)
            reason = compare(key, goals[:, cols], expected[:, cols], outcome.ordered, tol)
        elif key == "steps":
            reason = None if outcome.steps == value else \
                f"planned as {outcome.steps} step(s), expected {value}"
        elif key == "same_as":
            reason = check_same_as(goals, start)
        else:
            reason = f"unknown check {key!r}"
        if reason:
            reasons.append(reason)
    return reasons


def judge(case: Case, outcome: Outcome) -> tuple[bool, str]:
    """(passed, reason): whether ``outcome`` is what ``case`` expects, and why (or why not)."""
    if outcome.crashed:
        return False, f"planner error: {outcome.reason}"
    if case.expect == "refuse":
        if outcome.kind == "refused":
            if outcome.proper_refusal:
                return True, f"refused: {outcome.reason}"
            return False, f"refused, but not as not understood/rejected: {outcome.reason}"
        return False, f"expected a refusal, but the plan {outcome.kind}"
    if case.expect == "hold":
        if outcome.kind == "refused":
            return True, f"refused: {outcome.reason}"
        if outcome.kind == "held":
            return True, "held: the goals equal the start"
        return False, "expected no motion, but the plan flew"
    if outcome.kind == "refused":
        return False, f"expected a plan, but it was refused: {outcome.reason}"
    reasons = check_failures(case.check, outcome, start_positions(case))
    if reasons:
        return False, "; ".join(reasons)
    return True, f"{outcome.kind}: {len(case.check)} check(s) passed"
