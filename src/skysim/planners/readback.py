"""Plans read back in words, so a person sees what will fly before it flies.

``describe(spec)`` turns a plan's JSON spec (an offline parse or an LLM program) into a
phrase: "a circle of radius 3 m at 2 m", "a move 2 m forward and 1 m up".
``flight_summary(goals)`` says what the goals themselves are, whatever planner made them:
"10 drones centred at (0.00, 0.00, 2.00) m, 6.00 × 6.00 × 0.00 m, neighbours ≥ 1.85 m apart".
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from skysim.formations import min_spacing

_UNITS = {"angle_deg": "°", "rows": "", "cols": "", "sides": "", "points": "", "tiers": "",
          "layers": "", "turns": "", "rings": ""}
_AXIS_WORDS = (("forward", "back"), ("left", "right"), ("up", "down"))


def describe(spec: dict[str, Any]) -> str:
    """One phrase for a plan spec (``Plan.spec``): shape, transform, points or steps."""
    kind = spec.get("kind", "shape")
    if kind == "shape":
        return _shape(spec)
    if kind in ("relative", "transform"):
        return _relative(spec)
    if kind == "motion":
        return _motion(spec)
    if kind == "steps":
        return ", then ".join(describe(step) for step in spec.get("steps", []))
    return "explicit points"


def _number(value: float) -> str:
    return f"{value + 0.0:.3g}" if abs(value) < 1000 else f"{value:.0f}"


def _shape(spec: dict[str, Any]) -> str:
    params = spec.get("params") or {}
    said = [f"{key.replace('_deg', '').replace('_', ' ')} {_param(key.rstrip('i'), value)}"
            for key, value in params.items()]
    text = f"a {spec['size'] + ' ' if spec.get('size') else ''}{spec.get('shape', 'formation')}"
    if said:
        text += " of " + ", ".join(said)
    center = [c for c in (spec.get("center") or [])[:2] if c is not None]
    if len(center) == 2:
        text += f" centred at ({_number(center[0])}, {_number(center[1])})"
    if spec.get("altitude") is not None:
        text += f" at {_number(spec['altitude'])} m"
    if spec.get("shape") == "line" and spec.get("axis"):
        text += f" along {spec['axis']}"
    elif spec.get("plane") == "vertical":
        text += f" in a vertical plane (normal {spec.get('axis') or 'x'})"
    return text


def _param(key: str, value: Any) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, list | tuple):
        return " and ".join(_param(key, v) for v in value)
    unit = _UNITS.get(key, " m")
    return f"{_number(float(value))}{unit}"


def offset_words(offset: Any) -> str:
    """"2 m forward and 1 m up" for an offset (3,) m, world frame."""
    parts = []
    for k, (plus, minus) in enumerate(_AXIS_WORDS):
        value = float(offset[k])
        if abs(value) > 1e-9:
            parts.append(f"{_number(abs(value))} m {plus if value > 0 else minus}")
    return " and ".join(parts) or "nowhere"


def _relative(spec: dict[str, Any]) -> str:
    action = spec.get("action")
    point = spec.get("point_m") or spec.get("point")
    where = "the formation's centre" if not point else _point(point)
    texts = {
        "move": lambda: "a move " + offset_words(spec.get("offset_m") or spec.get("offset")),
        "move_to": lambda: f"a move of the formation's centre to {where}",
        "altitude": lambda: f"a change of altitude to {_number(_altitude(spec))} m",
        "rotate": lambda: _rotation(spec, where),
        "scale": lambda: _resize(spec),
        "swap": lambda: "every drone swapping with the drone opposite it",
        "converge": lambda: f"everyone converging on {where}",
        "hold": lambda: "holding position",
        "land": lambda: "landing: every drone straight down to the ground",
        "takeoff": lambda: f"take-off straight up to {_number(_altitude(spec))} m",
        "heights": lambda: f"heights spread from {_number(_altitude(spec))} m to "
                           f"{_number(float(spec.get('target', 0)))} m, x and y kept",
        "home": lambda: "every drone back to where it started",
        "mirror": lambda: f"a mirror image {spec.get('mirror', 'left to right')}",
    }
    return texts.get(action, lambda: f"the action '{action}'")()


def _motion(spec: dict[str, Any]) -> str:
    """"spinning at 12 deg/s counter-clockwise for 15 s about (0, 0)" (a resolved motion, or
    what a command said of one)."""
    motion = spec.get("motion")
    duration = spec.get("duration_s")
    ramp = float(spec.get("ramp_s") or 0.0)
    lasting = "" if duration is None else f" for {_number(float(duration) - ramp)} s"
    if ramp:
        lasting += f" (+{_number(ramp)} s to start and stop)"
    if motion == "hold":
        return f"holding position{lasting}"
    if motion in ("spin", "orbit"):
        rate = spec.get("rate_deg_s")
        sense = "clockwise" if spec.get("clockwise") or (rate is not None and rate < 0) \
            else "counter-clockwise"
        speed = f" at {_number(abs(float(rate)))} deg/s" if rate is not None else ""
        if spec.get("period_s") is not None:
            speed += f", one turn every {_number(float(spec['period_s']))} s"
        about = spec.get("about_m") or spec.get("pivot")
        where = f" about {_point(about)}" if about else ""
        verb = "orbiting" if motion == "orbit" else "spinning"
        return f"{verb}{speed} {sense}{lasting}{where}"
    amplitude = spec.get("amplitude_m")
    period = spec.get("period_s")
    every = "" if period is None else f" every {_number(float(period))} s"
    if motion == "breathe":
        size = "" if amplitude is None else f" by {_number(abs(float(amplitude)))} m"
        first = "shrinking and growing" if spec.get("clockwise") or (
            amplitude is not None and amplitude < 0) else "growing and shrinking"
        return f"breathing: {first}{size}{every}{lasting}"
    high = "" if amplitude is None else f" {_number(abs(float(amplitude)))} m high"
    return f"a wave{high} along the formation{every}{lasting}"


def _resize(spec: dict[str, Any]) -> str:
    measure = spec.get("measure")
    if measure is None:
        return f"a resize by a factor of {_number(float(spec.get('factor') or 1))}"
    if spec.get("target") is not None:
        return f"a resize to a {measure} of {_number(float(spec['target']))} m"
    change = float(spec.get("change") or 0.0)
    return f"a resize of the {measure} by {'+' if change >= 0 else '-'}{_number(abs(change))} m"


def _altitude(spec: dict[str, Any]) -> float:
    return float(spec.get("altitude_m", spec.get("altitude", math.nan)))


def _rotation(spec: dict[str, Any], where: str) -> str:
    angle = float(spec.get("angle_deg", 0.0))
    sense = "counter-clockwise" if angle >= 0 else "clockwise"
    return f"a rotation of {_number(abs(angle))}° {sense} about {where}"


def _point(point: Any) -> str:
    return "(" + ", ".join("·" if c is None else _number(float(c)) for c in point) + ")"


def flight_summary(goals: np.ndarray) -> str:
    """What ``goals`` (N, 3) m, world frame, are: count, centre, extent, closest pair."""
    goals = np.asarray(goals, dtype=np.float64)
    n = len(goals)
    if n == 0 or not np.isfinite(goals).all():
        return f"{n} goals"
    centre = np.round(goals.mean(axis=0), 6) + 0.0  # no "-0.00"
    size = goals.max(axis=0) - goals.min(axis=0)
    text = (f"{n} drone{'s' if n != 1 else ''} centred at ({centre[0]:.2f}, {centre[1]:.2f}, "
            f"{centre[2]:.2f}) m, {size[0]:.2f} × {size[1]:.2f} × {size[2]:.2f} m")
    if n > 1:
        text += f", neighbours at least {min_spacing(goals):.2f} m apart"
    return text


def read_back(spec: dict[str, Any], goals: np.ndarray) -> str:
    """The note every plan carries: "flying a circle of radius 3 m: 10 drones centred ..."."""
    return f"read back: {describe(spec)}; {flight_summary(goals)}"
