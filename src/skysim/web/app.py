"""The ground station's ASGI app (FastAPI): a documented API over one `LiveSession`.

Routes live under /api (OpenAPI at /api/openapi.json); / serves the page from static/,
which uses nothing but this API. Errors are ``{"error": "..."}`` with a 4xx status; request
bodies over `MAX_BODY_BYTES` are refused (413); hosts and WebSocket origins other than the
bound one are refused (DNS-rebinding and cross-site protection); ``POST /api/voice`` takes a
WAV recording up to `skysim.web.voice.MAX_VOICE_BYTES`. No API key or other secret from the
server's environment is ever part of a reply.
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import AsyncIterator, Awaitable, Callable
from contextlib import asynccontextmanager
from importlib.resources import files
from typing import Any
from urllib.parse import urlsplit

from fastapi import FastAPI, Request, WebSocket, WebSocketDisconnect
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles

from skysim.errors import BackendUnavailable, InvalidInput, SkySimError
from skysim.web import controls, downloads
from skysim.web.live import LiveSession
from skysim.web.models import (
    CommandIn,
    CommandInfo,
    ConfirmIn,
    ErrorOut,
    PatternIn,
    SettingsIn,
    StateOut,
)
from skysim.web.show_routes import add_show_routes
from skysim.web.stream import handle_message
from skysim.web.voice import MAX_VOICE_BYTES, VoiceInput, add_voice_routes

MAX_BODY_BYTES = 64 * 1024
"""Largest request body accepted."""
STREAM_HZ = 20.0
"""Frames per second sent to each WebSocket client."""
BODY_LIMITS = {"/api/voice": MAX_VOICE_BYTES}
"""Paths that take larger bodies than `MAX_BODY_BYTES`, bytes."""
STATIC = files("skysim.web") / "static"
_ERRORS: dict[int | str, dict[str, Any]] = {400: {"model": ErrorOut}, 422: {"model": ErrorOut}}


def create_app(live: LiveSession, allowed_hosts: tuple[str, ...] = ("127.0.0.1", "localhost"),
               start_loop: bool = True) -> FastAPI:
    """The app around ``live``; its loop thread runs while the app is up (``start_loop``)."""
    voice = VoiceInput()

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        if start_loop:
            live.start()
        try:
            yield
        finally:
            live.close()
            voice.close()

    app = FastAPI(title="SkySim ground station", version="1", lifespan=lifespan,
                  docs_url=None, redoc_url=None, openapi_url="/api/openapi.json",
                  description="Command a simulated drone swarm in plain language. The page "
                              "at / uses only this API; state streams on /api/stream.")
    app.add_middleware(_Guard, hosts=allowed_hosts)
    _add_error_handlers(app)
    _add_routes(app, live)
    add_voice_routes(app, live, voice)
    add_show_routes(app, live)
    app.state.voice = voice
    app.add_api_websocket_route("/api/stream", _stream_endpoint(live, allowed_hosts))
    app.mount("/static", _Static(directory=str(STATIC)), name="static")
    return app


def _add_routes(app: FastAPI, live: LiveSession) -> None:
    _add_command_routes(app, live)
    _add_state_routes(app, live)


def _add_command_routes(app: FastAPI, live: LiveSession) -> None:
    @app.post("/api/command", status_code=202, response_model=CommandInfo, responses=_ERRORS)
    def command(body: CommandIn) -> dict[str, Any]:
        """Send a plain-language command; it is planned off the loop (watch its status)."""
        return live.command(body.text, body.source).to_dict()

    @app.post("/api/pattern", status_code=202, response_model=CommandInfo, responses=_ERRORS)
    def pattern(body: PatternIn) -> dict[str, Any]:
        """Fly a drawn pattern through the same guard and assignment as a command."""
        return live.pattern(body.points).to_dict()

    @app.post("/api/confirm", response_model=CommandInfo,
              responses={**_ERRORS, 404: {"model": ErrorOut}, 409: {"model": ErrorOut}})
    def confirm(body: ConfirmIn) -> Any:
        """Fly (fly: true) or cancel a local model's plan awaiting confirmation."""
        with live.lock:
            record = live.log.get(body.id)
            if record is None:
                return JSONResponse({"error": f"no command {body.id}"}, status_code=404)
            if record.status != "awaiting_confirmation":
                return JSONResponse({"error": f"command {body.id} is not awaiting "
                                              f"confirmation (it is {record.status})"},
                                    status_code=409)
            return live.confirm(body.id, body.fly).to_dict()

    @app.post("/api/stop", response_model=CommandInfo)
    def stop_all() -> dict[str, Any]:
        """Stop all: every drone holds where it is now; a pending plan is dropped."""
        return live.stop_all().to_dict()

    @app.post("/api/reset", response_model=StateOut)
    def reset() -> dict[str, Any]:
        """Back to the spawn grid (a new recording episode)."""
        controls.reset(live)
        return controls.frame(live)

    @app.get("/api/commands", response_model=list[CommandInfo])
    def commands() -> list[dict[str, Any]]:
        """The command log, oldest first."""
        with live.lock:
            return live.log.to_list()

    @app.get("/api/commands/{command_id}", response_model=CommandInfo, responses=_ERRORS)
    def one_command(command_id: int) -> Any:
        """One command by id."""
        with live.lock:
            record = live.log.get(command_id)
            if record is None:
                return JSONResponse({"error": f"no command {command_id}"}, status_code=404)
            return record.to_dict()


def _add_state_routes(app: FastAPI, live: LiveSession) -> None:
    @app.get("/", include_in_schema=False)
    def page() -> FileResponse:
        return FileResponse(str(STATIC / "index.html"), headers={"Cache-Control": "no-store"})

    @app.get("/api/state", response_model=StateOut)
    def state() -> dict[str, Any]:
        """The swarm now: positions, goals, stats and the command log."""
        return controls.frame(live)

    @app.get("/api/settings")
    def get_settings() -> dict[str, Any]:
        """Planner, filter, backend, drone count, ... and the valid choices."""
        return controls.settings(live)

    @app.patch("/api/settings", responses=_ERRORS)
    def patch_settings(body: SettingsIn) -> dict[str, Any]:
        """Change settings live (filter as the paper's use_apf; drones add/remove)."""
        return controls.apply_settings(live, body.model_dump(exclude_none=True))

    @app.get("/api/metrics", responses=_ERRORS)
    def metrics() -> dict[str, Any]:
        """Metrics of the current episode (d_min, speeds, convergence, latency, ...)."""
        return downloads.metrics(live)

    @app.get("/api/recording", responses=_ERRORS, response_class=Response)
    def recording() -> Response:
        """The current episode as a zip: metrics.json, events.json, trajectory.csv."""
        return Response(downloads.recording_zip(live), media_type="application/zip",
                        headers={"Content-Disposition": 'attachment; filename="skysim.zip"'})


def _stream_endpoint(live: LiveSession, hosts: tuple[str, ...]
                     ) -> Callable[[WebSocket], Awaitable[None]]:
    async def stream(ws: WebSocket) -> None:
        """State frames at STREAM_HZ; client messages answered (see skysim.web.stream)."""
        if not _origin_ok(ws.headers.get("origin"), hosts):
            await ws.close(code=1008)
            return
        await ws.accept()
        lock = asyncio.Lock()
        sender = asyncio.create_task(_send_frames(ws, live, lock))
        try:
            while True:
                message = await ws.receive()
                if message["type"] == "websocket.disconnect":
                    break
                text = message.get("text", message.get("bytes"))
                reply = await asyncio.to_thread(handle_message, live, text)
                async with lock:
                    await ws.send_text(json.dumps(reply))
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            sender.cancel()

    return stream


async def _send_frames(ws: WebSocket, live: LiveSession, lock: asyncio.Lock) -> None:
    goals_seen = log_seen = -1
    try:
        while True:
            frame = await asyncio.to_thread(controls.frame, live, goals_seen, log_seen)
            goals_seen, log_seen = frame["goals_version"], frame["log_version"]
            async with lock:
                await ws.send_text(json.dumps(frame))
            await asyncio.sleep(1.0 / STREAM_HZ)
    except (WebSocketDisconnect, RuntimeError, asyncio.CancelledError):
        return
    except Exception:  # a closed socket raises transport-specific errors
        return


def _add_error_handlers(app: FastAPI) -> None:
    @app.exception_handler(RequestValidationError)
    async def invalid(_: Request, error: RequestValidationError) -> JSONResponse:
        first = error.errors()[0] if error.errors() else {}
        where = ".".join(str(part) for part in first.get("loc", ()) if part != "body")
        return JSONResponse({"error": f"{where or 'request'}: {first.get('msg', 'invalid')}"},
                            status_code=422)

    @app.exception_handler(SkySimError)
    async def refused(_: Request, error: SkySimError) -> JSONResponse:
        status = 422 if isinstance(error, InvalidInput) else \
            409 if isinstance(error, BackendUnavailable) else 400
        return JSONResponse({"error": " ".join(str(error).split())}, status_code=status)


def _origin_ok(origin: str | None, hosts: tuple[str, ...]) -> bool:
    if origin is None or "*" in hosts:
        return True  # not a browser, or the server was told to accept any host
    return urlsplit(origin).hostname in hosts


class _Static(StaticFiles):
    """The page's files, revalidated on every load so an upgrade is never served stale."""

    def file_response(self, *args: Any, **kwargs: Any) -> Response:
        response = super().file_response(*args, **kwargs)
        response.headers["Cache-Control"] = "no-cache"
        return response


class _Guard:
    """ASGI middleware: refuse unknown Host headers (421) and bodies over the limit (413)."""

    def __init__(self, app: Any, hosts: tuple[str, ...]) -> None:
        self.app, self.hosts = app, hosts

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope["type"] not in ("http", "websocket"):
            return await self.app(scope, receive, send)
        host = dict(scope.get("headers", [])).get(b"host", b"").decode("latin-1")
        if "*" not in self.hosts and urlsplit(f"//{host}").hostname not in self.hosts:
            if scope["type"] == "websocket":
                return await send({"type": "websocket.close", "code": 1008})
            return await _reply(send, 421, "unknown host; open the station via 127.0.0.1")
        if scope["type"] == "websocket":
            return await self.app(scope, receive, send)
        limit = BODY_LIMITS.get(scope.get("path", ""), MAX_BODY_BYTES)
        declared = dict(scope.get("headers", [])).get(b"content-length", b"0")
        if declared.isdigit() and int(declared) > limit:
            return await _reply(send, 413, f"request body over {limit} bytes")
        chunks, size, more = [], 0, True
        while more:
            message = await receive()
            if message["type"] == "http.disconnect":
                return None
            chunks.append(message.get("body", b""))
            size += len(chunks[-1])
            more = message.get("more_body", False)
            if size > limit:
                return await _reply(send, 413, f"request body over {limit} bytes")
        body = b"".join(chunks)
        replayed = False

        async def replay() -> dict:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        return await self.app(scope, replay, send)


async def _reply(send: Any, status: int, error: str) -> None:
    payload = json.dumps({"error": error}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(payload)).encode())]})
    await send({"type": "http.response.body", "body": payload})
