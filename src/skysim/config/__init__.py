"""Configuration: frozen dataclasses holding the paper's defaults, loadable from TOML.

The larger sections live in modules of their own beside this one (`skysim.config.cbf`,
`.llm`, `.quadrotor`); ``[ros2]`` lives with its adapter (`skysim.ros2.params`).

Validated once, at the boundary: a wrong field raises `ConfigError` naming the field and why.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from skysim.config.cbf import CbfParams
from skysim.config.llm import LlmParams
from skysim.config.quadrotor import QuadrotorParams
from skysim.errors import ConfigError
from skysim.ros2.params import Ros2Params

MAX_DRONES = 10_000
"""Largest swarm SkySim accepts; anything above is refused with a clear error."""
START_MODES = ("hover", "ground")
PLANNER_FALLBACKS = ("gemini", "openai", "local")
"""LLM planners that ``--planner auto`` may ask what the offline parser does not understand."""
"""``sim.start``: the spawn grid at hover height, or resting on the ground (z = 0)."""


@dataclass(frozen=True)
class Geofence:
    """The paper's waypoint guard box, m, world frame."""

    x_min: float = -10.0
    x_max: float = 10.0
    y_min: float = -10.0
    y_max: float = 10.0
    z_min: float = 0.2
    z_max: float = 5.0
    min_safe_altitude_m: float = 0.5
    """Planners keep goals at or above this (the paper's system instruction: Z >= 0.5)."""

    def validate(self) -> None:
        for lo, hi in (("x_min", "x_max"), ("y_min", "y_max"), ("z_min", "z_max")):
            if not getattr(self, lo) < getattr(self, hi):
                raise ConfigError(f"geofence.{lo} must be below geofence.{hi}")
        if not self.z_min <= self.min_safe_altitude_m < self.z_max:
            raise ConfigError("geofence.min_safe_altitude_m must lie within [z_min, z_max)")

    @property
    def lower(self) -> tuple[float, float, float]:
        """Lower corner (x, y, z), m."""
        return (self.x_min, self.y_min, self.z_min)

    @property
    def upper(self) -> tuple[float, float, float]:
        """Upper corner (x, y, z), m."""
        return (self.x_max, self.y_max, self.z_max)


@dataclass(frozen=True)
class ApfParams:
    """The paper's artificial potential field (Eqs. 2-5)."""

    kp: float = 1.0
    """Attraction gain, 1/s."""
    krep: float = 2.0
    """Repulsion gain, 1/s."""
    r_min: float = 0.8
    """Safety radius below which repulsion acts, m."""
    v_max: float = 0.5
    """Speed limit, m/s."""
    clamp_attraction: bool = True
    """Clamp v_att at v_max before adding repulsion, as the paper's own code does."""
    deadlock: bool = True
    """Turn the attraction of drones the repulsion stops short of their goals to the right
    (`skysim.safety.deadlock`, with the ``[cbf]`` ``deadlock_*`` thresholds), so symmetric
    equilibria resolve; false is the paper's exact Eqs. 2-5."""

    def validate(self) -> None:
        for name in ("kp", "krep", "r_min", "v_max"):
            _positive(f"apf.{name}", getattr(self, name), allow_zero=name == "krep")


@dataclass(frozen=True)
class SimParams:
    """Control loop and backend settings."""

    rate_hz: float = 20.0
    """Control (safety filter) rate, Hz."""
    goal_tolerance_m: float = 0.1
    """A drone has reached its goal within this distance, m."""
    drone_radius_m: float = 0.055
    """Physical radius; a collision is a centre distance below twice this, m."""
    max_time_s: float = 120.0
    """Per-command time limit before moving on, s."""
    settle_time_s: float = 1.0
    """Keep flying this long after convergence before the next command, s."""
    velocity_lag_s: float = 0.0
    """First-order lag of the kinematic backend's velocity response, s (0 = ideal)."""
    hover_height_m: float = 1.0
    """Altitude of the spawn grid, m."""
    spawn_spacing_m: float = 1.0
    """Spacing of the spawn grid, m."""
    spawn_jitter_m: float = 0.0
    """Seeded uniform jitter added to the spawn grid, m (0 = exact grid)."""
    start: str = "hover"
    """Where the spawn grid starts: one of START_MODES ("ground": landed, z = 0)."""

    def validate(self) -> None:
        for name in ("rate_hz", "goal_tolerance_m", "drone_radius_m", "max_time_s",
                     "hover_height_m", "spawn_spacing_m"):
            _positive(f"sim.{name}", getattr(self, name))
        for name in ("settle_time_s", "velocity_lag_s", "spawn_jitter_m"):
            _positive(f"sim.{name}", getattr(self, name), allow_zero=True)
        if self.start not in START_MODES:
            raise ConfigError(f"sim.start must be one of {', '.join(START_MODES)}, "
                              f"got {self.start!r}")

    @property
    def dt(self) -> float:
        """Control period, s."""
        return 1.0 / self.rate_hz

    @property
    def collision_distance_m(self) -> float:
        """Centre distance below which two drones touch, m."""
        return 2.0 * self.drone_radius_m


@dataclass(frozen=True)
class PlannerParams:
    """Which planner to use and how long to wait for it."""

    name: str = "offline"
    timeout_s: float = 60.0
    """A plan not ready after this is abandoned and the swarm holds, s."""
    fallback: str = ""
    """With ``name = "auto"``: the LLM planner (gemini, openai, local) asked when the offline
    parser does not understand a command; "" for none."""
    confirm_local: bool = True
    """Ask a person to confirm a local model's plan (its read-back) before it flies."""

    def validate(self) -> None:
        _positive("planner.timeout_s", self.timeout_s)
        if self.fallback not in ("", *PLANNER_FALLBACKS):
            raise ConfigError(f"planner.fallback must be {', '.join(PLANNER_FALLBACKS)} (or "
                              f"empty), got {self.fallback!r}")


@dataclass(frozen=True)
class VoiceParams:
    """Spoken commands (``skysim plan|run --audio``, ``skysim listen``, the ground station).

    base_url/model: the ``openai`` transcriber's server ("" = OpenAI, whisper-1); its key
    comes from ``OPENAI_API_KEY`` only, never from configuration. For ``whisper``, model is
    a local CTranslate2 model directory ("" = the wheel model named by whisper_model).
    """

    transcriber: str = "pocketsphinx"
    """Registry name (``skysim.voice.TRANSCRIBERS``): pocketsphinx or whisper (offline), or
    openai."""
    min_confidence: float = 0.5
    """A transcript less sure than this (0..1) is shown with "did you mean" and not flown."""
    max_seconds: float = 30.0
    """Longest audio accepted, s."""
    model: str = ""
    whisper_model: str = "tiny.en"
    """The ``whisper`` transcriber's model from its wheel: tiny.en or base (multilingual,
    decoded as English); ignored when model names a directory."""
    n_best: int = 1
    """``whisper``: hypotheses kept from its beam (1..8; the beam is at least 5 wide and at
    least n_best); above 1, a transcript the offline planner refuses may be replaced by a
    close alternative it understands."""
    repair: bool = True
    """``whisper`` with n_best > 1: a transcript the planner refuses may also be repaired by
    sound into the planner's words ("blend" -> "land"), if Whisper, judging the repaired
    text against the audio, is at least min_confidence sure of it; numbers, negations,
    conditions and questions are never touched (``skysim.voice.repair``)."""
    ambiguity_weight: float = 1.5
    """``whisper`` with n_best > 1: confidence is at most 1 - this x the share of the beam on
    hypotheses the planner would fly otherwise ("form a square" behind "form a sphere");
    0 turns the check off, 2 refuses at a quarter."""
    second_opinion: str = "tiny.en"
    """``whisper`` with n_best > 1: the wheel model (tiny.en or base; "" for none) asked
    too when the first is refused or under 0.9 sure; its transcript is flown when the first
    is not flyable, and when both would fly other plans neither is
    (``skysim.voice.second_opinion``). Ignored when it is whisper_model itself."""
    base_url: str = ""
    timeout_s: float = 30.0
    """Per-request time limit of a transcription server, s."""
    language: str = "en"

    def validate(self) -> None:
        if not self.transcriber:
            raise ConfigError("voice.transcriber must name a transcriber, got ''")
        if not (math.isfinite(self.min_confidence) and 0.0 <= self.min_confidence <= 1.0):
            raise ConfigError(f"voice.min_confidence must lie in [0, 1], got "
                              f"{self.min_confidence!r}")
        if self.whisper_model not in ("tiny.en", "base"):
            raise ConfigError(f"voice.whisper_model must be tiny.en or base, got "
                              f"{self.whisper_model!r}")
        if self.second_opinion not in ("", "tiny.en", "base"):
            raise ConfigError(f"voice.second_opinion must be tiny.en, base or '', got "
                              f"{self.second_opinion!r}")
        if self.n_best not in range(1, 9):
            raise ConfigError(f"voice.n_best must be 1..8, got {self.n_best!r}")
        if not (math.isfinite(self.ambiguity_weight) and 0.0 <= self.ambiguity_weight <= 10.0):
            raise ConfigError(f"voice.ambiguity_weight must lie in [0, 10], got "
                              f"{self.ambiguity_weight!r}")
        if not self.max_seconds <= 600.0:
            raise ConfigError(f"voice.max_seconds must be <= 600, got {self.max_seconds!r}")
        for name in ("max_seconds", "timeout_s"):
            _positive(f"voice.{name}", getattr(self, name))


@dataclass(frozen=True)
class Config:
    """Everything a run needs; each section has the paper's defaults."""

    geofence: Geofence = field(default_factory=Geofence)
    apf: ApfParams = field(default_factory=ApfParams)
    sim: SimParams = field(default_factory=SimParams)
    planner: PlannerParams = field(default_factory=PlannerParams)
    llm: LlmParams = field(default_factory=LlmParams)
    cbf: CbfParams = field(default_factory=CbfParams)
    quadrotor: QuadrotorParams = field(default_factory=QuadrotorParams)
    ros2: Ros2Params = field(default_factory=Ros2Params)
    voice: VoiceParams = field(default_factory=VoiceParams)
    filter: str = "apf"
    backend: str = "kinematic"
    seed: int = 0

    def validate(self) -> Config:
        """Check every section; return self so calls chain."""
        for section in (self.geofence, self.apf, self.sim, self.planner, self.llm, self.cbf,
                        self.quadrotor, self.ros2, self.voice):
            section.validate()
        return self


_SECTIONS = {"geofence": Geofence, "apf": ApfParams, "sim": SimParams, "planner": PlannerParams,
             "llm": LlmParams, "cbf": CbfParams, "quadrotor": QuadrotorParams,
             "ros2": Ros2Params, "voice": VoiceParams}


def config_from_dict(data: dict[str, Any], base: Config | None = None) -> Config:
    """Build a validated `Config` from a TOML-shaped dict; unknown keys are errors."""
    config = base or Config()
    updates: dict[str, Any] = {}
    for key, value in data.items():
        if key in _SECTIONS:
            if not isinstance(value, dict):
                raise ConfigError(f"[{key}] must be a table")
            updates[key] = _section(key, getattr(config, key), value)
        elif key in ("filter", "backend"):
            updates[key] = _typed(key, value, str)
        elif key == "seed":
            updates[key] = _typed(key, value, int)
        else:
            raise ConfigError(f"unknown config key {key!r}; valid: "
                              f"{', '.join([*_SECTIONS, 'filter', 'backend', 'seed'])}")
    return replace(config, **updates).validate()


def load_config(path: str | Path, base: Config | None = None) -> Config:
    """Read a TOML file into a validated `Config`."""
    return config_from_dict(read_toml(path, "config", ConfigError), base)


def read_toml(path: str | Path, what: str,
              error: type[Exception] = ConfigError) -> dict[str, Any]:
    """Parse the TOML file at ``path``; failures raise ``error`` naming ``what`` and why."""
    try:
        return tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as failure:
        raise error(f"cannot read {what} {path}: {failure.strerror}") from None
    except tomllib.TOMLDecodeError as failure:
        raise error(f"{what} {path} is not valid TOML: {failure}") from None


def _section(name: str, current: Any, values: dict[str, Any]) -> Any:
    known = {f.name: f for f in fields(current)}
    updates = {}
    for key, value in values.items():
        if key not in known:
            raise ConfigError(f"unknown field {name}.{key}; valid: {', '.join(known)}")
        kind = type(getattr(current, key))
        updates[key] = _typed(f"{name}.{key}", value, kind)
    return replace(current, **updates)


def _typed(name: str, value: Any, kind: type) -> Any:
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
        raise ConfigError(f"{name} must be {kind.__name__}, got {value!r}")
    if kind is float and not math.isfinite(value):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    return value


def _positive(name: str, value: float, allow_zero: bool = False) -> None:
    ok = math.isfinite(value) and (value >= 0 if allow_zero else value > 0)
    if not ok:
        raise ConfigError(f"{name} must be {'>= 0' if allow_zero else '> 0'}, got {value!r}")
