"""The shared half of the wire-format test servers (``planners/llm_wire.py``,
``voice/whisper_wire.py``): a loopback HTTP server on 127.0.0.1 and a free port that serves
scripted answers in order (the last repeats when the script runs out) and records every
request. A format subclasses `ScriptedServer` with `answer` (a script item -> its answer)
and `handle` (one POST: record it, reply with `send_json`)."""

from __future__ import annotations

import json
import threading
from collections import deque
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any, ClassVar


@dataclass
class ScriptedServer:
    """See the module docstring; ``path`` is appended to `url` (e.g. "/v1")."""

    path: ClassVar[str] = ""
    queue: deque = field(default_factory=deque)
    requests: list[dict[str, Any]] = field(default_factory=list)
    last: Any = None
    server: ThreadingHTTPServer | None = None

    def answer(self, item: Any) -> Any:
        raise NotImplementedError

    def handle(self, request: BaseHTTPRequestHandler) -> None:
        raise NotImplementedError

    @property
    def url(self) -> str:
        host, port = self.server.server_address[:2]
        return f"http://{host}:{port}{self.path}"

    def script(self, *items: Any) -> None:
        self.queue = deque(self.answer(item) for item in items)

    def next(self) -> Any:
        if self.queue:
            self.last = self.queue.popleft()
        return self.last

    def start(self) -> ScriptedServer:
        state = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: object) -> None:
                pass

            def do_POST(self) -> None:  # noqa: N802 (http.server's name)
                state.handle(self)

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.server.daemon_threads = True
        threading.Thread(target=self.server.serve_forever, daemon=True).start()
        return self

    def stop(self) -> None:
        self.server.shutdown()
        self.server.server_close()


def send_json(request: BaseHTTPRequestHandler, status: int, payload: Any) -> None:
    """Reply ``payload`` as JSON with ``status``; a client that hung up is not an error."""
    data = json.dumps(payload).encode()
    try:
        request.send_response(status)
        request.send_header("content-type", "application/json")
        request.send_header("content-length", str(len(data)))
        request.end_headers()
        request.wfile.write(data)
    except (BrokenPipeError, ConnectionResetError):
        pass
