"""A loopback HTTP server speaking OpenAI's ``/v1/audio/transcriptions`` wire format: a
multipart/form-data upload (file, model, response_format, language, ...) answered with
``json`` ({"text"}) or ``verbose_json`` (text, duration, segments with avg_logprob and
no_speech_prob), or a scripted HTTP error. Bound to 127.0.0.1 on a free port; every request
is recorded (path, headers, form fields, the uploaded file's bytes and name).
"""

from __future__ import annotations

import json
import threading
from collections import deque
from dataclasses import dataclass, field
from email.parser import BytesParser
from email.policy import HTTP
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any


@dataclass
class Answer:
    """One scripted answer: a transcript with a segment log-probability, or an HTTP error."""

    text: str = ""
    avg_logprob: float = -0.1
    no_speech_prob: float = 0.01
    status: int = 200


@dataclass
class WhisperServer:
    """Scripted answers in order; the last repeats when the script runs out."""

    answers: deque = field(default_factory=deque)
    requests: list[dict[str, Any]] = field(default_factory=list)
    last: Answer = field(default_factory=Answer)
    server: ThreadingHTTPServer | None = None

    @property
    def url(self) -> str:
        host, port = self.server.server_address[:2]
        return f"http://{host}:{port}/v1"

    def script(self, *answers: Answer | str) -> None:
        self.answers = deque(a if isinstance(a, Answer) else Answer(a) for a in answers)

    def next_answer(self) -> Answer:
        if self.answers:
            self.last = self.answers.popleft()
        return self.last

    def start(self) -> WhisperServer:
        self.server = ThreadingHTTPServer(("127.0.0.1", 0), _handler(self))
        self.server.daemon_threads = True
        threading.Thread(target=self.server.serve_forever, daemon=True).start()
        return self

    def stop(self) -> None:
        self.server.shutdown()
        self.server.server_close()


def parse_multipart(content_type: str, body: bytes) -> tuple[dict[str, str], dict[str, Any]]:
    """(form fields, {"name", "bytes", "content_type"} of the uploaded file)."""
    message = BytesParser(policy=HTTP).parsebytes(
        f"Content-Type: {content_type}\r\n\r\n".encode() + body)
    fields: dict[str, str] = {}
    upload: dict[str, Any] = {}
    for part in message.iter_parts():
        name = part.get_param("name", header="content-disposition")
        data = part.get_payload(decode=True) or b""
        if part.get_filename():
            upload = {"field": name, "name": part.get_filename(), "bytes": data,
                      "content_type": part.get_content_type()}
        else:
            fields[name] = data.decode()
    return fields, upload


def _body(answer: Answer, fields: dict[str, str]) -> dict[str, Any]:
    if answer.status != 200:
        return {"error": {"message": "server error", "type": "server_error", "code": None}}
    if fields.get("response_format") != "verbose_json":
        return {"text": answer.text}
    return {"task": "transcribe", "language": fields.get("language", "english"),
            "duration": 2.0, "text": answer.text,
            "segments": [{"id": 0, "seek": 0, "start": 0.0, "end": 2.0, "text": answer.text,
                          "tokens": [50364, 50414], "temperature": 0.0,
                          "avg_logprob": answer.avg_logprob, "compression_ratio": 1.0,
                          "no_speech_prob": answer.no_speech_prob}]}


def _handler(state: WhisperServer) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        def log_message(self, *args: object) -> None:
            pass

        def do_POST(self) -> None:  # noqa: N802 (http.server's name)
            raw = self.rfile.read(int(self.headers.get("content-length") or 0))
            fields, upload = parse_multipart(self.headers.get("content-type", ""), raw)
            state.requests.append({"path": self.path, "headers": dict(self.headers),
                                   "fields": fields, "file": upload})
            answer = state.next_answer()
            data = json.dumps(_body(answer, fields)).encode()
            self.send_response(answer.status)
            self.send_header("content-type", "application/json")
            self.send_header("content-length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

    return Handler
