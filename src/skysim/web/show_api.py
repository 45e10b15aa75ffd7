"""Shows in the ground station: load (plan + validate off the loop), play, pause, seek,
preview, and what the stream says of them.

A show comes as a TOML file (the body of ``POST /api/show``), as ``{"example": NAME}`` (one
of examples/shows/*.toml) or as ``{"command": TEXT}`` (a command of several scenes, through
`skysim.show.show_from_command`). It is planned for the swarm flying now, from where its
drones are, with the live planner and config, *without* the live lock: the 20 Hz loop ticks
on meanwhile (the lock is taken twice, for a snapshot of the swarm and to install the
result). Bad input raises `InvalidInput` with one line and changes nothing.
"""

from __future__ import annotations

import itertools
import json
import math
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from skysim.config import Config
from skysim.errors import InvalidInput
from skysim.show import ShowSpec, load_show, plan_show, show_from_command, show_from_dict
from skysim.show.export import show_report
from skysim.show.validate import show_series
from skysim.web.live import LiveSession
from skysim.web.show_player import ShowPlayer

EXAMPLES = Path(__file__).resolve().parents[3] / "examples" / "shows"
"""examples/shows of a source checkout (absent from an installed wheel: no examples)."""
FLIGHT_SECTIONS = ("geofence", "apf", "sim", "filter", "backend")
"""Config a show may not change: the live swarm flies the ground station's own."""
AHEAD_POINTS = 6
"""Samples of each drone's path ahead in a stream frame (3 above 200 drones)."""
_versions = itertools.count(1)


def examples() -> list[str]:
    """Names of the example shows offered by the page."""
    return sorted(p.stem for p in EXAMPLES.glob("*.toml")) if EXAMPLES.is_dir() else []


def spec_from_body(body: bytes, content_type: str, base: Config, name: str = "uploaded show"
                   ) -> ShowSpec:
    """The show a request body describes: JSON {"command": ...} or {"example": ...}, or
    else the text of a show TOML file. Raises `InvalidInput` (one line)."""
    if content_type.split(";")[0].strip() == "application/json":
        return _spec_from_json(body, base)
    try:
        data = tomllib.loads(body.decode("utf-8"))
    except UnicodeDecodeError:
        raise InvalidInput("the show file is not UTF-8 text") from None
    except tomllib.TOMLDecodeError as error:
        raise InvalidInput(f"the show file is not valid TOML: {error}") from None
    return show_from_dict(data, default_name=name[:60] or "uploaded show", base=base)


def _spec_from_json(body: bytes, base: Config) -> ShowSpec:
    try:
        data = json.loads(body or b"null")
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise InvalidInput("the body is not valid JSON") from None
    if not isinstance(data, dict) or len(data) != 1 or not {"command", "example"} & set(data):
        raise InvalidInput('send a show TOML file, {"command": "..."} or {"example": "..."}')
    if "command" in data:
        text = data["command"]
        if not isinstance(text, str) or len(text) > 2000:
            raise InvalidInput("command must be text of at most 2000 characters")
        return show_from_command(text, base=base)
    if data["example"] not in examples():
        raise InvalidInput(f"no example show {data['example']!r}; valid: "
                           f"{', '.join(examples()) or 'none here'}")
    return load_show(EXAMPLES / f"{data['example']}.toml", base=base)


def check_config(spec: ShowSpec, live: Config) -> None:
    """Refuse a show whose [config] changes how the live swarm flies."""
    changed = [key for key in FLIGHT_SECTIONS
               if getattr(spec.config, key) != getattr(live, key)]
    if changed:
        raise InvalidInput(f"this show's [config] changes {', '.join(changed)}, which the "
                           "ground station's swarm does not fly; use `skysim show FILE` or "
                           "start `skysim serve --config` with them")


def load(live: LiveSession, spec: ShowSpec) -> dict[str, Any]:
    """Plan and validate ``spec`` for the swarm now (off the loop), then install it,
    stopping a show that played; returns the report (show.json's fields, the status)."""
    check_config(spec, live.config)
    with live.lock:
        s = live.session
        n, start, episode, planner = s.n, s.state.positions.copy(), live.episode, s.planner
    plan = plan_show(spec, n, planner=planner, start=start)
    began = time.perf_counter()
    series = show_series(plan.timeline, spec.limits.sample_dt_s)
    report = _plain(show_report(plan, series, time.perf_counter() - began))
    if spec.drones is not None and spec.drones != n:
        report["notes"] = [f"the show asks for {spec.drones} drones; planned for the {n} "
                           "flying (set drones to fly it as written)"]
    with live.lock:
        if live.episode != episode or live.session.n != n:
            raise InvalidInput("the swarm changed while the show was planned (a reset or a "
                               "new drone count); load it again")
        live.stop_show("stopped: another show was loaded")
        live.show = player = ShowPlayer(plan, report, next(_versions))
        live.session.emit("show_loaded", f"show '{spec.name}': {len(plan.scenes)} scenes, "
                          f"{plan.timeline.duration_s:.1f} s, valid {report['valid']}",
                          show=spec.name, valid=report["valid"])
        return {**report, **_state(player)}


def info(live: LiveSession) -> dict[str, Any]:
    """The loaded show's report and state."""
    with live.lock:
        player = _player(live)
        return {**player.report, **_state(player)}


def play(live: LiveSession) -> dict[str, Any]:
    """Play (or resume) the loaded show; a pending plan or flying command is dropped."""
    with live.lock:
        player = _player(live)
        if player.n != live.session.n:
            raise InvalidInput(f"the show was planned for {player.n} drones and {live.session.n}"
                               " fly now; load it again")
        player.play(live.session.time_s, live.session.emit)
        live._supersede_pending("superseded: a show started")
        live._end_flight("superseded", "superseded by the show")
        live._motion = None
        return _state(player)


def pause(live: LiveSession) -> dict[str, Any]:
    """Stop the show's clock; the swarm holds at the show's positions now."""
    with live.lock:
        player = _player(live)
        held = player.pause(live.session.emit)
        if held is not None:
            live._set_goals(held)
        return _state(player)


def seek(live: LiveSession, t: object) -> dict[str, Any]:
    """Move the show's clock to ``t`` s (a playing show pauses first)."""
    with live.lock:
        player = _player(live)
        held = player.seek(t, live.session.emit)
        if held is not None:
            live._set_goals(held)
        return _state(player)


def preview(live: LiveSession, t: float | None) -> dict[str, Any]:
    """The planned formation at ``t`` s (default: the show's clock): t, scene, positions
    (N, 3) m and each drone's path over the next seconds, ahead (N, K, 3) m."""
    with live.lock:
        player = _player(live)
        if t is not None and not math.isfinite(t):
            raise InvalidInput("t must be a finite number of seconds")
        at = player.t if t is None else float(np.clip(t, 0.0, player.duration_s))
        return {"t": at, "scene": player.scene_at(at), "duration_s": player.duration_s,
                "positions": np.round(player.reference(at), 3).tolist(),
                "ahead": np.round(player.ahead(AHEAD_POINTS, at), 3).tolist()}


def frame_fields(live: LiveSession) -> dict[str, Any]:
    """Under the lock: the stream frame's ``show`` (None without one) and, while a show or
    a moving formation plays, ``ahead``: each drone's planned path (N, K, 3) m."""
    player, out = live.show, {}
    out["show"] = player.to_frame() if player is not None else None
    points = AHEAD_POINTS if live.session.n <= 200 else 3
    if player is not None and player.status in ("playing", "rejoining"):
        out["ahead"] = np.round(player.ahead(points), 2).tolist()
    elif live._motion is not None:
        out["ahead"] = np.round(_motion_ahead(live, points), 2).tolist()
    return out


def _motion_ahead(live: LiveSession, points: int) -> np.ndarray:
    from skysim.formations.motion import sample
    from skysim.web.show_player import AHEAD_S

    motion = live._motion
    assert motion is not None
    now = motion.tick * motion.dt
    times = np.minimum(now + np.linspace(AHEAD_S / points, AHEAD_S, points),
                       motion.motion.duration_s)
    return np.swapaxes(sample(motion.base, motion.motion, times)[0], 0, 1)


def _player(live: LiveSession) -> ShowPlayer:
    if live.show is None:
        raise LookupError("no show is loaded: POST /api/show first")
    return live.show


def _state(player: ShowPlayer) -> dict[str, Any]:
    return {"show": player.to_frame()}


def _plain(value: Any) -> Any:
    """``value`` with numpy scalars as Python numbers and non-finite floats as None."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
