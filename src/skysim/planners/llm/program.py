"""Formation programs: the LLM's short JSON answer, compiled by the offline geometry.

A program is one of four JSON objects (``PROGRAM_SCHEMA``), whose length does not grow
with N:

- ``{"kind": "shape", "shape": "circle", "params": {"radius": 2}, "altitude": 1.5,
  "center": [x, y, z], "plane": "horizontal"|"vertical", "axis": "x"|"y"|"z"}``: a
  formation from ``skysim.formations.build_formation`` (unordered slots);
- ``{"kind": "transform", "action": "move", "offset": [dx, dy, dz], ...}``: a relative
  command on the current formation (``RelativeSpec``; drone order kept);
- ``{"kind": "motion", "motion": "spin", "rate_deg_s": 12, "duration_s": 15, "point":
  [x, y], "clockwise": false, ...}``: a moving formation of the current one
  (``skysim.planners.timed``: spin, orbit, breathe, wave, hold; checked against v_max and
  the fence along its whole path);
- ``{"kind": "points", "points": [[x, y, z], ...]}``: explicit slots, exactly N.

Compiling reuses the offline planner's shape and relative paths, so an LLM plan gets the
same defaults, notes and warnings as an offline one.
"""

from __future__ import annotations

import copy
import inspect
import math
from typing import Any

import numpy as np

from skysim.errors import PlanRejected
from skysim.formations import SHAPE_ALIASES, SHAPES, FormationSpec
from skysim.formations.motion import MOTIONS
from skysim.planners.base import PlanContext
from skysim.planners.llm.parsing import AnswerInvalid
from skysim.planners.offline.planner import _relative_goals, _shape_goals
from skysim.planners.offline.relative import RelativeSpec
from skysim.planners.timed import MotionRequest, motion_goals
from skysim.types import SwarmState

ACTIONS = ("move", "move_to", "altitude", "rotate", "scale", "swap", "converge", "hold",
           "land", "takeoff", "home", "mirror")
INT_PARAMS = frozenset({"rows", "cols", "sides", "points"})
"""Shape keywords that are counts (a JSON 5.0 is accepted as 5)."""
MAX_POINTS = 10_000


def shape_params() -> list[str]:
    """Every numeric keyword of every shape generator (``skysim.formations.SHAPES``)."""
    names: set[str] = set()
    for generator in SHAPES.values():
        for key, parameter in inspect.signature(generator).parameters.items():
            if key not in ("n", "mode") and parameter.kind is parameter.POSITIONAL_OR_KEYWORD:
                names.add(key)
    return sorted(names)


_NUMBER = {"type": "number"}
_VECTOR = {"type": "array", "items": _NUMBER, "minItems": 3, "maxItems": 3}
_POSITIVE = {"type": "number", "exclusiveMinimum": 0}
MOTION_NUMBERS = ("rate_deg_s", "duration_s", "period_s", "turns", "angle_deg",
                  "amplitude_m")
"""A motion program's numbers (all > 0; the sense is ``clockwise``), as `MotionRequest`."""

PROGRAM_SCHEMA: dict[str, Any] = {
    "anyOf": [
        {"type": "object", "additionalProperties": False, "required": ["kind", "shape"],
         "properties": {
             "kind": {"const": "shape"},
             "shape": {"enum": sorted([*SHAPES, *SHAPE_ALIASES])},
             "params": {"type": "object", "additionalProperties": False,
                        "properties": {key: _NUMBER for key in shape_params()}},
             "altitude": _NUMBER, "center": _VECTOR,
             "plane": {"enum": ["horizontal", "vertical"]},
             "axis": {"enum": ["x", "y", "z"]}}},
        {"type": "object", "additionalProperties": False, "required": ["kind", "action"],
         "properties": {
             "kind": {"const": "transform"}, "action": {"enum": list(ACTIONS)},
             "offset": _VECTOR, "point": _VECTOR, "altitude": _NUMBER,
             "angle_deg": _NUMBER, "factor": _NUMBER, "axis": {"enum": ["x", "y", "xy"]}}},
        {"type": "object", "additionalProperties": False, "required": ["kind", "motion"],
         "properties": {
             "kind": {"const": "motion"}, "motion": {"enum": list(MOTIONS)},
             **{key: _POSITIVE for key in MOTION_NUMBERS},
             "point": {"type": "array", "items": _NUMBER, "minItems": 2, "maxItems": 3},
             "clockwise": {"type": "boolean"}}},
        {"type": "object", "additionalProperties": False, "required": ["kind", "points"],
         "properties": {
             "kind": {"const": "points"},
             "points": {"type": "array", "items": _VECTOR, "minItems": 1,
                        "maxItems": MAX_POINTS}}},
    ],
}
"""JSON schema of a formation program (also handed to providers' structured output)."""


def decoding_schema() -> dict[str, Any]:
    """A stricter `PROGRAM_SCHEMA` for grammar-constrained decoding (local models): one
    branch per shape holding only that shape's own keywords, so a small model cannot give
    a cube a radius; and no 10,000 bound on points (llama.cpp would unroll it). Every
    program it admits is also valid under ``PROGRAM_SCHEMA``."""
    general = copy.deepcopy(PROGRAM_SCHEMA["anyOf"])
    shape, transform, motion, points = general
    del points["properties"]["points"]["maxItems"]
    branches = []
    for name, generator in SHAPES.items():
        keys = [k for k, p in inspect.signature(generator).parameters.items()
                if k not in ("n", "mode") and p.kind is p.POSITIONAL_OR_KEYWORD]
        branch = copy.deepcopy(shape)
        branch["properties"]["shape"] = {"const": name}
        branch["properties"]["params"]["properties"] = {k: _NUMBER for k in keys}
        branches.append(branch)
    return {"anyOf": [*branches, transform, motion, points]}


def validate_program(program: dict[str, Any]) -> dict[str, Any]:
    """``program`` if it matches ``PROGRAM_SCHEMA`` (jsonschema), else `AnswerInvalid`."""
    import jsonschema

    branches = {"shape": 0, "transform": 1, "motion": 2, "points": 3}
    kind = program.get("kind")
    if kind not in branches:
        raise AnswerInvalid(f"invalid formation program: kind must be 'shape', 'transform', "
                            f"'motion' or 'points', got {str(kind)[:30]!r}")
    schema = PROGRAM_SCHEMA["anyOf"][branches[kind]]
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(program),
                    key=lambda e: list(map(str, e.path)))
    if errors:
        where = "/".join(str(p) for p in errors[0].path) or "program"
        raise AnswerInvalid(f"invalid {kind} program at {where}: {errors[0].message[:160]}")
    if not _finite(program):
        raise AnswerInvalid(f"the {kind} program holds a number that is not finite")
    return program


def _finite(value: Any) -> bool:
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, list):
        return all(_finite(v) for v in value)
    return not isinstance(value, float) or math.isfinite(value)


def compile_program(program: dict[str, Any], state: SwarmState, ctx: PlanContext
                    ) -> tuple[np.ndarray, bool, list[str], list[str]]:
    """(goals (N, 3) m world, ordered, notes, warnings) for a validated program.

    Raises `PlanRejected` when the geometry is impossible (the message goes back to the model).
    """
    kind = program["kind"]
    if kind == "shape":
        goals, notes, warnings = _shape_goals(_formation_spec(program), None, state, ctx)
        return goals, False, notes, warnings
    if kind == "transform":
        goals, notes, warnings = _relative_goals(_relative_spec(program), state, ctx)
        return goals, True, notes, warnings
    if kind == "motion":
        goals, notes, warnings, _ = motion_goals(motion_request(program), state, ctx)
        return goals, True, notes, warnings
    points = np.asarray(program["points"], dtype=np.float64)
    if len(points) != state.n:
        raise AnswerInvalid(f"the program gives {len(points)} points for {state.n} drones")
    return points, False, [], []


def motion_request(program: dict[str, Any]) -> MotionRequest:
    """The `MotionRequest` of a validated motion program (resolved like an offline one)."""
    point = program.get("point")
    numbers = {key: float(program[key]) for key in MOTION_NUMBERS if key in program}
    return MotionRequest(program["motion"], **numbers,
                         pivot=None if point is None else (float(point[0]), float(point[1])),
                         clockwise=bool(program.get("clockwise", False)))


def program_spec(program: dict[str, Any], state: SwarmState, ctx: PlanContext
                 ) -> dict[str, Any]:
    """A plan's spec for a compiled program: {"kind": "program", "program": ...}, or for a
    motion the resolved motion ({"kind": "motion", ...}, what the session flies) with it."""
    if program["kind"] != "motion":
        return {"kind": "program", "program": program}
    return {**motion_goals(motion_request(program), state, ctx)[3], "program": program}


def _formation_spec(program: dict[str, Any]) -> FormationSpec:
    params = {key: _count(key, value) if key in INT_PARAMS else float(value)
              for key, value in program.get("params", {}).items()}
    center = tuple(float(c) for c in program["center"]) if "center" in program else (
        None, None, None)
    altitude = program.get("altitude")
    return FormationSpec(shape=program["shape"], params=params, center=center,
                         altitude=None if altitude is None else float(altitude),
                         plane=program.get("plane", "horizontal"), axis=program.get("axis"))


def _relative_spec(program: dict[str, Any]) -> RelativeSpec:
    def vector(key: str) -> tuple[float, float, float] | None:
        value = program.get(key)
        return None if value is None else tuple(float(v) for v in value)

    def number(key: str) -> float | None:
        value = program.get(key)
        return None if value is None else float(value)

    action = program["action"]
    spec = RelativeSpec(action=action, offset=vector("offset"), altitude=number("altitude"),
                        angle_deg=number("angle_deg"), factor=number("factor"),
                        point=vector("point"), axis=program.get("axis"))
    missing = {"move": "offset", "altitude": "altitude", "rotate": "angle_deg",
               "scale": "factor", "move_to": "point", "takeoff": "altitude"}.get(action)
    if missing and getattr(spec, missing) is None:
        raise AnswerInvalid(f"a {action!r} transform needs {missing!r}")
    return spec


def _count(key: str, value: float) -> int:
    if float(value) != int(value):
        raise PlanRejected(f"{key} must be a whole number, got {value}")
    return int(value)
