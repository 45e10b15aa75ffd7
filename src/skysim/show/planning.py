"""Planning a whole show offline: each scene through the real planner, guard and assignment,
then time-parameterised, conflict-free paths between consecutive formations.

Scene k is planned from the drones' positions at the end of scene k - 1 (the spawn grid
first), exactly as `skysim run` plans a command from the current state: the configured
planner, then `skysim.guard.check_goals`, then `skysim.assignment.assigned_goals` unless
the plan fixed who goes where. A scene of several steps ("take off, then form a circle")
gets one transition per step. Each transition is planned by
`skysim.show.resolve.plan_transition`; a moving formation ("spin it for 10 s") is a
`skysim.show.moving.Moving` segment from where the drones are (a timed hold a `Hold`);
each scene ends with a `Hold`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skysim.assignment import assigned_goals
from skysim.config import Config
from skysim.errors import SkySimError
from skysim.formations.motion import Motion
from skysim.guard import check_goals
from skysim.planners.base import PLANNERS, PlanContext, Planner
from skysim.planners.offline.sequence import split_steps
from skysim.planners.timed import motion_of
from skysim.plugins import load_plugins
from skysim.show.moving import Moving
from skysim.show.resolve import PathLimits, Resolution, plan_transition
from skysim.show.segments import Hold, Segment, Timeline
from skysim.show.spec import SceneSpec, ShowLimits, ShowSpec
from skysim.show.validate import Limits
from skysim.spawn import check_drone_count, start_positions
from skysim.types import SwarmState


@dataclass(frozen=True)
class ScenePlan:
    """One planned scene: its command, step texts, time span [start_s, end_s] s, how long
    the move took (transition_s) and the hold (hold_s), the planner's notes and warnings,
    and each step's `Resolution`."""

    index: int
    command: str
    steps: tuple[str, ...]
    start_s: float
    end_s: float
    transition_s: float
    hold_s: float
    notes: tuple[str, ...]
    warnings: tuple[str, ...]
    resolutions: tuple[Resolution, ...]

    @property
    def conflicts(self) -> int:
        """Pairs left closer than the planning clearance."""
        return sum(len(r.conflicts) for r in self.resolutions)

    def row(self) -> dict[str, Any]:
        """JSON-able planning facts (show.json adds the validation numbers)."""
        return {"scene": self.index, "command": self.command, "steps": list(self.steps),
                "start_s": self.start_s, "end_s": self.end_s,
                "transition_s": self.transition_s, "hold_s": self.hold_s,
                "staggered_drones": sum(r.staggered for r in self.resolutions),
                "max_delay_s": max((float(r.transition.delays.max())
                                    for r in self.resolutions), default=0.0),
                "detoured_drones": sum(r.detoured for r in self.resolutions),
                "resolution_rounds": sum(r.rounds for r in self.resolutions),
                "slowed_by": max((r.stretch for r in self.resolutions), default=1.0),
                "unresolved_pairs": self.conflicts,
                "notes": list(self.notes), "warnings": list(self.warnings)}


@dataclass(frozen=True)
class ShowPlan:
    """A planned show: ``n`` drones from ``start`` (N, 3) m along ``timeline``."""

    spec: ShowSpec
    n: int
    config: Config
    start: np.ndarray
    timeline: Timeline
    scenes: tuple[ScenePlan, ...]
    limits: Limits
    planning_s: float = 0.0
    settings: dict[str, Any] = field(default_factory=dict)


def path_limits(config: Config, limits: ShowLimits) -> PathLimits:
    """The planning limits of a config and a show's [limits] (see `ShowLimits`)."""
    fence = config.geofence
    return PathLimits(limits.speed_limit(config) * limits.speed_fraction, limits.a_max_mps2,
                      config.apf.r_min + limits.clearance_margin_m, limits.plan_dt_s,
                      fence.min_safe_altitude_m, fence.z_max, limits.max_rounds,
                      config.apf.r_min)


def plan_show(spec: ShowSpec, n: int | None = None, *, resolve: bool = True,
              planner: Planner | None = None, start: np.ndarray | None = None) -> ShowPlan:
    """Plan ``spec`` for ``n`` drones (default: the file's ``drones``, else 10) from
    ``start`` (N, 3) m, world (default: the config's spawn layout; the ground station
    passes where its swarm is).

    resolve=False keeps the straight synchronised paths (for comparison). Raises
    `CommandNotUnderstood` / `PlanRejected` naming the scene the planner refused.
    """
    began = time.perf_counter()
    config = spec.config.validate()
    n = check_drone_count(n if n is not None else spec.drones or 10)
    if planner is None:
        load_plugins()
        planner = PLANNERS.create(config.planner.name, config)
    start = start_positions(n, config.sim, config.geofence, config.seed) if start is None \
        else np.array(start, dtype=np.float64).reshape(n, 3)
    ctx = PlanContext(geofence=config.geofence, r_min=config.apf.r_min, home=start,
                      v_max=config.apf.v_max)
    limits = path_limits(config, spec.limits)
    current, clock = start, 0.0
    segments: list[Segment] = []
    scenes = []
    for index, scene in enumerate(spec.scenes, start=1):
        planned = _plan_scene(index, scene, current, clock, planner, ctx, config, spec.limits,
                              limits, resolve)
        segments.extend(planned[1])
        scenes.append(planned[0])
        current, clock = planned[2], planned[0].end_s
    judged = Limits(config.apf.r_min, spec.limits.speed_limit(config), spec.limits.a_max_mps2)
    return ShowPlan(spec, n, config, start, Timeline(segments), tuple(scenes), judged,
                    time.perf_counter() - began,
                    {"planned_speed_mps": limits.v_mps, "clearance_m": limits.clearance_m,
                     "plan_dt_s": limits.dt_s, "resolve": resolve})


def _plan_scene(index: int, scene: SceneSpec, current: np.ndarray, clock: float,
                planner: Planner, ctx: PlanContext, config: Config, show: ShowLimits,
                limits: PathLimits, resolve: bool
                ) -> tuple[ScenePlan, list[Segment], np.ndarray]:
    """One scene: (its plan, its segments, the positions (N, 3) m it ends at)."""
    texts = tuple(split_steps(scene.command))
    notes: list[str] = []
    warnings: list[str] = []
    resolutions, segments = [], []
    for text in texts:
        goals, plan_notes, plan_warnings, motion = scene_goals(index, text, current, planner,
                                                               ctx, config)
        notes += plan_notes
        warnings += plan_warnings
        if motion is not None:  # a moving formation: its own segment, from where it is
            segments.append(Hold(current, motion.duration_s) if motion.kind == "hold"
                            else Moving(current, motion))
            current = goals
            continue
        # transition_s is the whole move: shared by the steps of a scene of several
        share = scene.transition_s / len(texts)
        resolution = plan_transition(current, goals, limits, share, resolve)
        resolutions.append(resolution)
        segments.append(resolution.transition)
        current = goals
    moving = sum(segment.duration_s for segment in segments)
    hold = show.hold_s if scene.hold_s is None else scene.hold_s
    if hold > 0:
        segments.append(Hold(current, hold))
    planned = ScenePlan(index, scene.command, texts, clock, clock + moving + hold, moving,
                        hold, tuple(notes), tuple(warnings), tuple(resolutions))
    return planned, segments, current


def scene_goals(index: int, text: str, positions: np.ndarray, planner: Planner,
                ctx: PlanContext, config: Config
                ) -> tuple[np.ndarray, list[str], list[str], Motion | None]:
    """Goals (N, 3) m in drone order for ``text`` planned from ``positions`` (N, 3) m, with
    the plan's notes and warnings, and its `Motion` for a moving formation (the goals are
    then where it ends); errors name scene ``index``."""
    try:
        plan = planner.plan(text, SwarmState.at_rest(positions), ctx)
        goals = check_goals(plan.goals, len(positions), config.geofence, landing=plan.landing)
    except SkySimError as error:
        raise type(error)(f"scene {index} ('{text}'): {error}") from None
    if not plan.ordered:
        goals = assigned_goals(positions, goals)
    return goals, list(plan.notes), list(plan.warnings), motion_of(plan.spec)
