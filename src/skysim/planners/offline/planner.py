"""`OfflinePlanner`: the default planner. No network, deterministic, milliseconds.

New shapes go through ``skysim.formations.build_formation`` (unordered slots, assigned to
drones later); relative commands transform ``state.positions`` (N, 3) m into goals in
drone order.
"""

from __future__ import annotations

import math
import time

import numpy as np

from skysim.config import Config
from skysim.errors import NotFlown, PlanRejected, SkySimError
from skysim.formations import (
    build_formation,
    converge,
    min_spacing,
    opposite_permutation,
    rotate_about_vertical,
    scale_about_centre,
    set_altitude,
    translate,
)
from skysim.formations.layout import SPACING_TOLERANCE_M, FormationSpec
from skysim.formations.transforms import at_height, measure_formation, mirror, ramp_heights
from skysim.guard import check_goals
from skysim.planners.base import PLANNERS, PlanContext
from skysim.planners.offline.parser import ParseResult, parse
from skysim.planners.offline.relative import RelativeSpec
from skysim.planners.offline.sequence import split_steps
from skysim.planners.readback import describe, flight_summary, read_back
from skysim.planners.timed import MotionRequest, motion_goals
from skysim.types import Plan, PlanStep, SwarmState


class OfflinePlanner:
    """Plans from English with the rule-based parser (see ``parser``)."""

    name = "offline"

    def plan(self, command: str, state: SwarmState, ctx: PlanContext) -> Plan:
        """Goals (N, 3) m, world frame, for ``command`` given ``state``.

        A command of several steps is planned step by step, each from the goals of the one
        before (each step guarded), and returns them all in ``Plan.steps``. Slots are not
        assigned to drones between steps (a Hungarian solve per step would cost a second at
        N = 1000): a flight re-plans each step from where the drones are.
        Raises `CommandNotUnderstood` (language) or `PlanRejected` (impossible geometry).
        """
        start = time.perf_counter()
        texts = split_steps(command)
        if len(texts) == 1:
            return self._plan_step(command, state, ctx, start)
        steps, current = [], state
        for number, text in enumerate(texts, 1):
            try:
                plan = self._plan_step(text, current, ctx, time.perf_counter())
                goals = check_goals(plan.goals, state.n, ctx.geofence, landing=plan.landing)
            except SkySimError as error:
                raise type(error)(f"step {number} ('{text}'): {error}") from None
            steps.append(PlanStep(text, goals, plan.notes, plan.warnings, plan.spec,
                                  plan.ordered))
            current = SwarmState.at_rest(goals)
        return _sequence_plan(command, self.name, steps, time.perf_counter() - start)

    def _plan_step(self, command: str, state: SwarmState, ctx: PlanContext,
                   start: float) -> Plan:
        result = _parse(command, state)
        if isinstance(result.spec, FormationSpec):
            goals, notes, warnings = _shape_goals(result.spec, result.drones, state, ctx)
            if result.bottom is not None:  # "bottom row at 1 m": lift the lowest drone there
                goals = goals + [0.0, 0.0, result.bottom - float(goals[:, 2].min())]
                notes.append(f"placed the lowest drone at {result.bottom:g} m")
            if result.heights is not None:
                goals = ramp_heights(goals, *result.heights)
                notes.append("heights rise from {:g} m to {:g} m around the figure".format(
                    *result.heights))
            spec = {"kind": "shape", **result.spec.to_dict()}
            ordered = False
        elif isinstance(result.spec, MotionRequest):
            goals, notes, warnings, spec = motion_goals(result.spec, state, ctx)
            ordered = True
        else:
            goals, notes, warnings = _relative_goals(result.spec, state, ctx)
            spec = result.spec.to_dict()
            ordered = True
        return Plan(command=command, planner=self.name, goals=goals, ordered=ordered,
                    latency_s=time.perf_counter() - start,
                    notes=(read_back(spec, goals), *result.notes, *notes),
                    warnings=(*result.warnings, *warnings), spec=spec)


def _sequence_plan(command: str, planner: str, steps: list[PlanStep], latency_s: float) -> Plan:
    """One plan flying ``steps`` in order; its goals are the last step's (drone order)."""
    specs = [step.spec for step in steps]
    said = "; ".join(f"{k}. {describe(spec)}" for k, spec in enumerate(specs, 1))
    warnings = tuple(f"step {k}: {w}" for k, step in enumerate(steps, 1) for w in step.warnings)
    spec = {"kind": "steps", "action": specs[-1].get("action"), "steps": specs}
    ordered = all(step.ordered for step in steps)
    return Plan(command=command, planner=planner, goals=steps[-1].goals, ordered=ordered,
                latency_s=latency_s, notes=(f"{len(steps)} steps: {said}",),
                warnings=warnings, spec=spec, steps=tuple(steps))


def _parse(command: str, state: SwarmState) -> ParseResult:
    """`parse`, with a question about the swarm answered from ``state`` in the refusal."""
    try:
        return parse(command)
    except NotFlown as error:
        if error.kind != "question":
            raise
        moving = float(np.linalg.norm(state.velocities, axis=1).max()) if state.n else 0.0
        raise NotFlown(f"{error}. Now: {flight_summary(state.positions)}; fastest drone "
                       f"{moving:.2f} m/s", error.kind, error.word) from None


def _shape_goals(spec: FormationSpec, drones: int | None, state: SwarmState,
                 ctx: PlanContext) -> tuple[np.ndarray, list[str], list[str]]:
    """Formation slots (N, 3) m; ``drones`` is the count the command said, if any."""
    _check_slots(spec, drones, state.n)
    formation = build_formation(spec, state.n, ctx.geofence, ctx.r_min)
    return formation.points, list(formation.notes), list(formation.warnings)


def _check_slots(spec: FormationSpec, drones: int | None, n: int) -> None:
    """Refuse a formation whose stated size does not match the swarm's ``n`` drones."""
    if drones is not None and drones != n:
        raise PlanRejected(f"the command asks for {drones} drones but the swarm has {n}; "
                           "nothing is flown")
    rows, cols = spec.params.get("rows"), spec.params.get("cols")
    if spec.shape == "grid" and rows and cols and rows * cols != n:
        raise PlanRejected(f"a {rows}×{cols} grid has {rows * cols} places but the swarm has "
                           f"{n} drones; give rows × columns = {n} or leave the counts out")


def _relative_goals(spec: RelativeSpec, state: SwarmState,
                    ctx: PlanContext) -> tuple[np.ndarray, list[str], list[str]]:
    positions = np.asarray(state.positions, dtype=np.float64)
    if state.n == 0:
        raise PlanRejected("the swarm has no drones to move")
    notes: list[str] = []
    if spec.action == "home":
        return _home_goals(positions, ctx), notes, []
    if spec.action == "hold":
        return _hold_goals(positions, ctx, notes), notes, []
    try:
        goals = _transform(spec, positions, notes)
    except ValueError as error:
        raise PlanRejected(str(error)) from None
    return goals, notes, _relative_warnings(spec, goals, ctx)


HOLD_INSIDE_M = 0.1
"""A drone at most this far outside the geofence (a filter's overshoot after a dense
manoeuvre) holds at the nearest point inside it; one farther out, or on the ground below
the fence floor, keeps its own position as the goal, which the guard refuses as it would
any goal there."""


def _hold_goals(positions: np.ndarray, ctx: PlanContext, notes: list[str]) -> np.ndarray:
    """positions: (N, 3) m -> hold goals, (N, 3) m: each drone where it is, or just inside
    the fence when it has drifted up to `HOLD_INSIDE_M` out of it."""
    inside = np.clip(positions, ctx.geofence.lower, ctx.geofence.upper)
    near = np.abs(inside - positions).max(axis=1) <= HOLD_INSIDE_M
    goals = np.where(near[:, None], inside, positions)
    moved = int((goals != positions).any(axis=1).sum())
    if moved:
        notes.append(f"{moved} drone(s) just outside the geofence hold at its edge")
    return goals


def _transform(spec: RelativeSpec, positions: np.ndarray, notes: list[str]) -> np.ndarray:
    """Goals in drone order for one relative action."""
    centroid = positions.mean(axis=0)
    if spec.action == "move":
        return translate(positions, spec.offset)
    if spec.action == "move_to":
        target = _fill(spec.point, centroid)
        return translate(positions, target - centroid)
    if spec.action == "altitude":
        if np.ptp(positions[:, 2]) <= FLAT_SPREAD_M or spec.axis == "each":  # every drone
            notes.append(f"every drone to {spec.altitude:g} m")
            return at_height(positions, spec.altitude)
        notes.append(f"the formation's centre to {spec.altitude:g} m, its shape kept")
        return set_altitude(positions, spec.altitude)
    if spec.action == "rotate":
        pivot = None if spec.point is None else _fill(spec.point, centroid)[:2]
        return rotate_about_vertical(positions, math.radians(spec.angle_deg or 0.0), pivot)
    if spec.action == "scale":
        return scale_about_centre(positions, _factor(spec, positions, notes))
    if spec.action == "swap":
        return positions[opposite_permutation(positions)]
    if spec.action == "converge":
        point = _fill(spec.point, centroid)
        notes.append("converging on ({:.2f}, {:.2f}, {:.2f}) m".format(*point))
        return converge(positions, point)
    if spec.action == "heights":
        notes.append(f"heights spread from {spec.altitude:g} m to {spec.target:g} m, x and y "
                     "kept")
        return ramp_heights(positions, spec.altitude or 0.0, spec.target or 0.0)
    if spec.action in ("land", "takeoff"):
        return at_height(positions, 0.0 if spec.action == "land" else spec.altitude)
    if spec.action == "mirror":
        return mirror(positions, spec.axis or "y")
    return positions.copy()


def _factor(spec: RelativeSpec, positions: np.ndarray, notes: list[str]) -> float:
    """The scale factor, from ``spec.factor`` or a measure of ``positions`` (N, 3) m."""
    if spec.measure is None:
        return float(spec.factor or 1.0)
    now = measure_formation(positions, spec.measure)
    if not now > 1e-6:
        raise ValueError(f"the formation has no {spec.measure} to change (it is "
                         f"{now:.2f} m)")
    new = spec.target if spec.target is not None else now + (spec.change or 0.0)
    if not new > 0:
        raise ValueError(f"the {spec.measure} would become {new:.2f} m")
    notes.append(f"{spec.measure} {now:.2f} m -> {new:.2f} m: scaling by {new / now:.3g} "
                 "about the formation's centre")
    return new / now


FLAT_SPREAD_M = 0.6
"""A swarm whose heights differ less than this is flat: "climb to 3 m" puts each drone at 3 m;
a taller formation (a sphere) keeps its shape and moves its centre there."""


def _home_goals(positions: np.ndarray, ctx: PlanContext) -> np.ndarray:
    """Each drone's start position (``ctx.home``, (N, 3) m) as its goal."""
    if ctx.home is None:
        raise PlanRejected("no start positions are known for this swarm, so there is no "
                           "home to return to")
    home = np.asarray(ctx.home, dtype=np.float64)
    if home.shape != positions.shape:
        raise PlanRejected(f"the swarm's start positions are for {len(home)} drones, "
                           f"it has {len(positions)}")
    return home.copy()


def _fill(point: tuple[float | None, ...] | None, default: np.ndarray) -> np.ndarray:
    """``point`` (3,) m with each None taken from ``default`` (the centroid)."""
    if point is None:
        return default.copy()
    return np.array([default[k] if c is None else float(c) for k, c in enumerate(point)])


def _relative_warnings(spec: RelativeSpec, goals: np.ndarray, ctx: PlanContext) -> list[str]:
    warnings = []
    spacing = min_spacing(goals)
    if spacing < ctx.r_min - SPACING_TOLERANCE_M:
        warnings.append(f"goals come within {spacing:.2f} m of each other, below the safety "
                        f"radius {ctx.r_min:.2f} m: the safety filter will keep drones apart")
    lowest = float(goals[:, 2].min())
    if lowest < ctx.geofence.min_safe_altitude_m and spec.action != "land":
        warnings.append(f"the lowest goal is at {lowest:.2f} m, below the minimum safe "
                        f"altitude {ctx.geofence.min_safe_altitude_m:.2f} m")
    return warnings


@PLANNERS.register("offline")
def make_offline_planner(config: Config | None = None) -> OfflinePlanner:
    """Registry factory; the offline planner needs no configuration."""
    del config
    return OfflinePlanner()
