"""A loopback HTTP server speaking OpenAI's ``/v1/audio/transcriptions`` wire format: a
multipart/form-data upload (file, model, response_format, language, ...) answered with
``json`` ({"text"}) or ``verbose_json`` (text, duration, segments with avg_logprob and
no_speech_prob), or a scripted HTTP error. Bound to 127.0.0.1 on a free port; every request
is recorded (path, headers, form fields, the uploaded file's bytes and name).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from email.parser import BytesParser
from email.policy import HTTP
from http.server import BaseHTTPRequestHandler
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/: loopback_http
from loopback_http import ScriptedServer, send_json  # noqa: E402


@dataclass
class Answer:
    """One scripted answer: a transcript with a segment log-probability, or an HTTP error."""

    text: str = ""
    avg_logprob: float = -0.1
    no_speech_prob: float = 0.01
    status: int = 200


@dataclass
class WhisperServer(ScriptedServer):
    """Scripted answers (`Answer`, or the transcript) in order; the last repeats when the
    script runs out."""

    path = "/v1"
    last: Answer = field(default_factory=Answer)

    def answer(self, item: Answer | str) -> Answer:
        return item if isinstance(item, Answer) else Answer(item)

    def handle(self, request: BaseHTTPRequestHandler) -> None:
        raw = request.rfile.read(int(request.headers.get("content-length") or 0))
        fields, upload = parse_multipart(request.headers.get("content-type", ""), raw)
        self.requests.append({"path": request.path, "headers": dict(request.headers),
                              "fields": fields, "file": upload})
        answer = self.next()
        send_json(request, answer.status, _body(answer, fields))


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
