"""The show routes of the ground station's API (see `skysim.web.show_api`).

``POST /api/show`` takes a show TOML file as the body (any content type but JSON; ``?name=``
names it) or JSON ``{"command": "..."}`` / ``{"example": "five_shapes"}``; it answers with
show.json's fields (valid, duration_s, min_distance_m, max_speed_mps, scenes, ...) and the
player's state once the show is planned and validated (the loop ticks on meanwhile), or
400 and one line, nothing loaded or flown. Then ``POST /api/show/play``, ``/pause``,
``/seek {"t": s}``, ``GET /api/show/preview?t=s`` and ``GET /api/show``; the stream's frames
carry ``show`` (status, t, scene) and ``ahead`` (planned paths) while it plays.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict

from skysim.errors import SkySimError
from skysim.web import show_api
from skysim.web.live import LiveSession
from skysim.web.models import ErrorOut

_ERRORS: dict[int | str, dict[str, Any]] = {400: {"model": ErrorOut}, 404: {"model": ErrorOut}}


class SeekIn(BaseModel):
    """Where to move the show's clock, s."""

    model_config = ConfigDict(extra="forbid")
    t: float


_BODY = {"requestBody": {"content": {
    "application/toml": {"schema": {"type": "string"}},
    "application/json": {"schema": {"type": "object", "properties": {
        "command": {"type": "string"}, "example": {"type": "string"}}}}}}}


def add_show_routes(app: FastAPI, live: LiveSession) -> None:
    """Register the /api/show routes on ``app``."""
    _add_load_routes(app, live)
    _add_player_routes(app, live)


def _add_load_routes(app: FastAPI, live: LiveSession) -> None:
    @app.post("/api/show", responses=_ERRORS, openapi_extra=_BODY)
    async def load(request: Request, name: str = "uploaded show") -> Any:
        """Load a show (TOML body, or JSON command / example): planned and validated."""
        body = await request.body()
        kind = request.headers.get("content-type", "")

        def work() -> dict[str, Any]:
            spec = show_api.spec_from_body(body, kind, live.config, name)
            return show_api.load(live, spec)

        return await asyncio.to_thread(_answer, work)

    @app.get("/api/shows")
    def shows() -> dict[str, Any]:
        """The example shows the page offers (examples/shows/*.toml)."""
        return {"examples": show_api.examples()}

    @app.get("/api/show", responses=_ERRORS)
    def current() -> Any:
        """The loaded show: its validation report and the player's state."""
        return _answer(lambda: show_api.info(live))


def _add_player_routes(app: FastAPI, live: LiveSession) -> None:
    @app.post("/api/show/play", responses=_ERRORS)
    def play() -> Any:
        """Play or resume (rejoining the show's positions first)."""
        return _answer(lambda: show_api.play(live))

    @app.post("/api/show/pause", responses=_ERRORS)
    def pause() -> Any:
        """Stop the show's clock; the swarm holds there."""
        return _answer(lambda: show_api.pause(live))

    @app.post("/api/show/seek", responses=_ERRORS)
    def seek(body: SeekIn) -> Any:
        """Move the show's clock (a playing show pauses first)."""
        return _answer(lambda: show_api.seek(live, body.t))

    @app.get("/api/show/preview", responses=_ERRORS)
    def preview(t: float | None = None) -> Any:
        """The planned formation at t s (default: the clock) and the paths ahead."""
        return _answer(lambda: show_api.preview(live, t))


def _answer(work: Callable[[], dict[str, Any]]) -> Any:
    """``work()``, or its refusal as one line: 400 (bad input), 404 (no show loaded)."""
    try:
        return work()
    except SkySimError as error:
        return JSONResponse({"error": " ".join(str(error).split())[:500]}, status_code=400)
    except LookupError as error:
        return JSONResponse({"error": str(error).strip("'\"")}, status_code=404)
