"""Show files: a TOML storyboard of scenes, each a command the planner understands.

```toml
name = "five shapes"          # optional (default: the file name)
drones = 100                  # optional; --drones overrides
[limits]                      # optional, see `ShowLimits`
a_max_mps2 = 1.0
[config]                      # optional: any skysim config section, e.g.
apf = { r_min = 0.8 }         # ([apf] r_min, v_max are the show's clearance and speed limit)
[[scene]]
command = "form a 10 by 10 grid at height 2 m"
transition_s = 10             # optional: at least this long to get there (s)
hold_s = 3                    # optional: then hold the formation this long (s)
```
Every error is one line naming the file's field (`skysim.errors.InvalidInput`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

from skysim.config import Config, config_from_dict, read_toml
from skysim.errors import ConfigError, InvalidInput

MAX_SCENES = 200
SHOW_KEYS = ("name", "drones", "limits", "config", "scene")
SCENE_KEYS = ("command", "transition_s", "hold_s")


@dataclass(frozen=True)
class ShowLimits:
    """How a show is planned and judged (SI units). Unset speed comes from ``[apf] v_max``
    and the clearance from ``[apf] r_min``, the limits the runtime safety filter enforces."""

    v_max_mps: float | None = None
    """Speed limit every planned path must respect, m/s (None: [apf] v_max, 0.5)."""
    a_max_mps2: float = 1.0
    """Acceleration limit, m/s^2 (about 0.1 g: gentle for a small quadrotor)."""
    speed_fraction: float = 0.9
    """Paths are planned at this fraction of v_max: the rest is headroom for the flight
    controller's feedback on top of the feed-forward velocity."""
    clearance_margin_m: float = 0.05
    """Paths are planned to keep r_min + this apart (flight tracking error), m."""
    sample_dt_s: float = 0.05
    """Validation time step, s (the control period at 20 Hz)."""
    plan_dt_s: float = 0.1
    """Time step of the conflict search while planning, s (validation re-checks finer)."""
    hold_s: float = 2.0
    """Hold time of a scene that gives none, s."""
    max_rounds: int = 8
    """Resolution rounds (staggers and detours) per transition before trying slower."""

    def validate(self) -> ShowLimits:
        """Check the fields; raise `InvalidInput` naming the bad one."""
        for item in fields(self):
            value = getattr(self, item.name)
            if item.name == "v_max_mps" and value is None:
                continue
            allow_zero = item.name in ("clearance_margin_m", "hold_s")
            if not (math.isfinite(value) and (value >= 0 if allow_zero else value > 0)):
                raise InvalidInput(f"limits.{item.name} must be "
                                   f"{'>= 0' if allow_zero else '> 0'}, got {value!r}")
        if self.speed_fraction > 1:
            raise InvalidInput("limits.speed_fraction must be at most 1")
        return self

    def speed_limit(self, config: Config) -> float:
        """The validated speed limit, m/s."""
        return config.apf.v_max if self.v_max_mps is None else self.v_max_mps


@dataclass(frozen=True)
class SceneSpec:
    """One scene: ``command`` text; ``transition_s`` s minimum time to get there (0 = as
    fast as the limits allow); ``hold_s`` s to hold it (None = the limits' default)."""

    command: str
    transition_s: float = 0.0
    hold_s: float | None = None


@dataclass(frozen=True)
class ShowSpec:
    """A show: its scenes in order, swarm size (None = the caller's), limits, config."""

    name: str
    scenes: tuple[SceneSpec, ...]
    drones: int | None = None
    limits: ShowLimits = ShowLimits()
    config: Config = Config()


def show_from_command(text: str, drones: int | None = None, base: Config | None = None,
                      name: str | None = None) -> ShowSpec:
    """The show a command of several steps describes: one scene per step ("form a circle,
    spin it for 10 s, then make a star and land" -> four scenes), each with the defaults a
    show file's ``[[scene]] command = "..."`` gets, so it plans to the same timeline."""
    from skysim.planners.offline.sequence import split_steps

    if not isinstance(text, str) or not text.strip():
        raise InvalidInput("a show from a command needs the command text")
    steps = split_steps(text.strip())
    if len(steps) > MAX_SCENES:
        raise InvalidInput(f"a show may have at most {MAX_SCENES} scenes")
    return ShowSpec(name or text.strip()[:60], tuple(SceneSpec(step) for step in steps),
                    drones, ShowLimits(), base or Config())


def load_show(path: str | Path, base: Config | None = None) -> ShowSpec:
    """Read and validate a show TOML file; ``base`` is the config its [config] overrides."""
    data = read_toml(path, "show file", InvalidInput)
    return show_from_dict(data, default_name=Path(path).stem, base=base)


def show_from_dict(data: dict[str, Any], default_name: str = "show",
                   base: Config | None = None) -> ShowSpec:
    """Validate a TOML-shaped dict into a `ShowSpec`; errors name the bad field."""
    unknown = set(data) - set(SHOW_KEYS)
    if unknown:
        raise InvalidInput(f"unknown show key(s): {', '.join(sorted(unknown))}; "
                           f"valid: {', '.join(SHOW_KEYS)}")
    raw = data.get("scene", [])
    if not isinstance(raw, list) or not raw:
        raise InvalidInput("a show needs at least one [[scene]] with a command")
    if len(raw) > MAX_SCENES:
        raise InvalidInput(f"a show may have at most {MAX_SCENES} scenes")
    scenes = tuple(_scene(i, item) for i, item in enumerate(raw, start=1))
    drones = data.get("drones")
    if drones is not None and (isinstance(drones, bool) or not isinstance(drones, int)
                               or drones < 1):
        raise InvalidInput(f"show drones must be a positive whole number, got {drones!r}")
    return ShowSpec(str(data.get("name", default_name)), scenes, drones,
                    _limits(data.get("limits", {})), _config(data.get("config", {}), base))


def _scene(index: int, raw: object) -> SceneSpec:
    if not isinstance(raw, dict):
        raise InvalidInput(f"scene {index} must be a table with a command")
    extra = set(raw) - set(SCENE_KEYS)
    if extra:
        raise InvalidInput(f"scene {index}: unknown key(s) {', '.join(sorted(extra))}; "
                           f"valid: {', '.join(SCENE_KEYS)}")
    command = raw.get("command")
    if not isinstance(command, str) or not command.strip():
        raise InvalidInput(f"scene {index} needs a command = \"...\" string")
    times = {key: _seconds(index, key, raw[key]) for key in ("transition_s", "hold_s")
             if key in raw}
    return SceneSpec(command.strip(), times.get("transition_s", 0.0), times.get("hold_s"))


def _seconds(index: int, key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or not math.isfinite(value) or value < 0:
        raise InvalidInput(f"scene {index}: {key} must be a number of seconds >= 0, "
                           f"got {value!r}")
    return float(value)


def _limits(raw: object) -> ShowLimits:
    if not isinstance(raw, dict):
        raise InvalidInput("[limits] must be a table")
    known = {item.name for item in fields(ShowLimits)}
    extra = set(raw) - known
    if extra:
        raise InvalidInput(f"unknown limits key(s): {', '.join(sorted(extra))}; "
                           f"valid: {', '.join(sorted(known))}")
    values: dict[str, Any] = {}
    for key, value in raw.items():
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InvalidInput(f"limits.{key} must be a number, got {value!r}")
        values[key] = int(value) if key == "max_rounds" else float(value)
    return replace(ShowLimits(), **values).validate()


def _config(raw: object, base: Config | None) -> Config:
    if not isinstance(raw, dict):
        raise InvalidInput("[config] must be a table")
    try:
        return config_from_dict(raw, base)
    except ConfigError as error:
        raise InvalidInput(f"[config]: {error}") from None
