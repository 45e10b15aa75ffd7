"""Live settings of the ground station: planner and model, filter, backend, drone count,
pause, time scale and reset; and the read-only views (settings, stream frames).

Functions over a `LiveSession`, each under its lock. A filter or planner switch takes effect
on the next tick (the paper's ``use_apf`` toggle); a backend switch, a drone-count change
or a reset rebuilds the `Session` around the current (or spawn) positions, which starts a
new recording episode.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from skysim.backends.base import BACKENDS
from skysim.errors import InvalidInput
from skysim.planners.base import PLANNERS
from skysim.plugins import load_plugins
from skysim.safety.base import FILTERS
from skysim.web import show_api
from skysim.web.limits import MAX_WEB_DRONES, web_drone_count
from skysim.web.live import LiveSession
from skysim.web.pattern import added_positions
from skysim.web.voice import MAX_VOICE_BYTES

MAX_TIME_SCALE = 20.0
"""Fastest simulated time against the wall clock."""
_ORDER = ("backend", "drones", "model", "planner", "filter", "time_scale", "paused")


def apply_settings(live: LiveSession, changes: dict[str, Any]) -> dict[str, Any]:
    """Apply ``changes`` (keys of `settings`; None = unchanged) in a safe order; return the
    new settings. A bad value raises `InvalidInput` (or `BackendUnavailable`) and leaves
    the settings before it applied. A new planner (a local model loads for seconds) is
    built before the lock is taken, so the loop keeps ticking meanwhile."""
    unknown = set(changes) - set(_ORDER)
    if unknown:
        raise InvalidInput(f"unknown setting(s) {sorted(unknown)}; valid: {', '.join(_ORDER)}")
    planner = _new_planner(live.config, changes.get("model"), changes.get("planner"))
    with live.lock:
        for key in _ORDER:
            value = changes.get(key)
            if value is not None and key not in ("model", "planner"):
                _SETTERS[key](live, value)
            if key == "planner" and planner is not None:
                built, live.session.planner = planner
                live.config = live.session.config = replace(
                    live.config, planner=built.planner, llm=built.llm)
        return settings(live)


def settings(live: LiveSession) -> dict[str, Any]:
    """The current settings and the choices the page offers (no secrets, ever)."""
    load_plugins()
    config = live.config
    with live.lock:
        return {
            "planner": config.planner.name, "planners": PLANNERS.names(),
            "model": _model(config), "has_model": _model(config) is not None,
            "filter": config.filter, "filters": FILTERS.names(),
            "backend": config.backend, "backends": BACKENDS.names(),
            "drones": live.session.n, "max_drones": MAX_WEB_DRONES, "paused": live.paused,
            "time_scale": live.time_scale, "rate_hz": config.sim.rate_hz,
            "limits": {"r_min_m": config.apf.r_min, "v_max_mps": config.apf.v_max,
                       "collision_distance_m": config.sim.collision_distance_m,
                       "goal_tolerance_m": config.sim.goal_tolerance_m},
            "geofence": {"lower": list(config.geofence.lower),
                         "upper": list(config.geofence.upper)},
            "voice": {"transcriber": config.voice.transcriber,
                      "min_confidence": config.voice.min_confidence,
                      "max_seconds": config.voice.max_seconds, "max_bytes": MAX_VOICE_BYTES},
        }


def reset(live: LiveSession) -> None:
    """Back to the spawn grid, same drone count; a pending plan and flight are dropped."""
    with live.lock:
        _rebuild(live, live.session.n, None, "reset")


def frame(live: LiveSession, goals_seen: int = -1, log_seen: int = -1) -> dict[str, Any]:
    """One stream frame: state every time; goals and the log only when they changed."""
    with live.lock:
        s = live.session
        out: dict[str, Any] = {
            "type": "state", "t": round(s.time_s, 3), "n": s.n, "episode": live.episode,
            "status": live.status, "filter": live.config.filter,
            "positions": np.round(s.state.positions, 3).tolist(),
            "stats": live.stats, "health": live.health.to_dict(),
            "goals_version": live.goals_version,
            "log_version": live.log.version,
        }
        if goals_seen != live.goals_version:
            out["goals"] = np.round(s.goals, 3).tolist()
        if log_seen != live.log.version:
            out["log"] = live.log.to_list()[-50:]
        out.update(show_api.frame_fields(live))
        if "ahead" in out:  # moving goals: sent every frame while they move
            out["goals"] = np.round(s.goals, 3).tolist()
        return out


def _new_planner(config: Any, model: object, name: object) -> tuple[Any, Any] | None:
    """(config, planner) with the ``model`` and planner ``name`` changes (None: unchanged)
    built; None when neither changes."""
    if model is None and name is None:
        return None
    if model is not None:
        if _model(config) is None:
            raise InvalidInput("the planners here take no model setting")
        if not isinstance(model, str) or len(model) > 100:
            raise InvalidInput("model must be a name of at most 100 characters")
        config = replace(config, llm=replace(config.llm, model=model))
    if name is not None:
        config = replace(config, planner=replace(config.planner, name=_name(name, "planner")))
    return config, PLANNERS.create(config.planner.name, config)


def _set_filter(live: LiveSession, name: object) -> None:
    name = _name(name, "filter")
    config = replace(live.config, filter=name)
    live.session.safety = FILTERS.create(name, config)
    live.config = live.session.config = config
    live.session.emit("filter", f"safety filter: {name}", filter=name)


def _set_backend(live: LiveSession, name: object) -> None:
    name = _name(name, "backend")
    if name == live.config.backend:
        return
    old = live.config
    live.config = replace(old, backend=name)
    try:
        _rebuild(live, live.session.n, live.session.state.positions.copy(), "backend change")
    except Exception:
        live.config = old
        raise


def _set_drones(live: LiveSession, n: object) -> None:
    n = web_drone_count(n)
    s = live.session
    if n == s.n:
        return
    if n < s.n:
        positions, goals = s.state.positions[:n].copy(), s.goals[:n].copy()
    else:
        new = added_positions(s.state.positions, n - s.n, live.config.sim, live.config.geofence)
        positions, goals = np.vstack([s.state.positions, new]), np.vstack([s.goals, new])
    _rebuild(live, n, positions, f"{n} drones")
    live._set_goals(goals)


def _set_paused(live: LiveSession, paused: object) -> None:
    if not isinstance(paused, bool):
        raise InvalidInput(f"paused must be true or false, got {paused!r}")
    live.paused = paused


def _set_time_scale(live: LiveSession, scale: object) -> None:
    if isinstance(scale, bool) or not isinstance(scale, int | float) or \
            not 0.05 <= float(scale) <= MAX_TIME_SCALE:
        raise InvalidInput(f"time_scale must be a number in [0.05, {MAX_TIME_SCALE:g}]")
    live.time_scale = float(scale)


def _rebuild(live: LiveSession, n: int, positions: np.ndarray | None, why: str) -> None:
    live._supersede_pending(f"interrupted: {why}", status="interrupted")
    live._end_flight("interrupted", f"interrupted: {why}")
    live.stop_show(f"stopped: {why}")
    session = live._new_session(n, positions)
    live.session = session
    live.episode += 1
    live._set_goals(session.goals)
    session.emit(why.split(" ")[0], f"new episode: {why}")


def _model(config: Any) -> str | None:
    """The LLM model setting, or None where the config has no LLM section."""
    llm = getattr(config, "llm", None)
    return getattr(llm, "model", None) if llm is not None else None


def _name(value: object, what: str) -> str:
    if not isinstance(value, str) or not 0 < len(value) <= 100:
        raise InvalidInput(f"{what} must be a name of 1 to 100 characters")
    return value


_SETTERS = {"backend": _set_backend, "drones": _set_drones, "filter": _set_filter,
            "time_scale": _set_time_scale, "paused": _set_paused}
