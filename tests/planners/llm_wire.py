"""A loopback HTTP server speaking the real OpenAI chat-completions and Gemini
generateContent wire formats, with scripted answers (text, HTTP status, delay).

Bound to 127.0.0.1 on a free port; every request is recorded (path, headers, JSON body).
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/: loopback_http
from loopback_http import ScriptedServer, send_json  # noqa: E402


@dataclass
class Reply:
    """One scripted answer: the model's text, or an HTTP error status, after a delay."""

    text: str = ""
    status: int = 200
    delay_s: float = 0.0


@dataclass
class WireServer(ScriptedServer):
    """Scripted replies (`Reply`, or the model's text) are served in order; the last one
    repeats when the script runs out."""

    last: Reply = field(default_factory=lambda: Reply("[]"))

    def answer(self, item: Reply | str) -> Reply:
        return item if isinstance(item, Reply) else Reply(item)

    def handle(self, request: BaseHTTPRequestHandler) -> None:
        length = int(request.headers.get("content-length") or 0)
        body = json.loads(request.rfile.read(length) or b"{}")
        self.requests.append({"path": request.path, "headers": dict(request.headers),
                              "body": body})
        reply = self.next()
        if reply.delay_s:
            time.sleep(reply.delay_s)
        gemini = ":generateContent" in request.path
        model = body.get("model", request.path.split("/models/")[-1].split(":")[0])
        if reply.status != 200:
            payload = _error_body(reply.status, gemini)
        elif gemini:
            payload = _gemini_body(reply.text, model)
        else:
            payload = _openai_body(reply.text, model)
        send_json(request, reply.status, payload)


def _openai_body(text: str, model: str) -> dict[str, Any]:
    return {"id": "chatcmpl-test", "object": "chat.completion", "created": int(time.time()),
            "model": model,
            "choices": [{"index": 0, "finish_reason": "stop",
                         "message": {"role": "assistant", "content": text}}],
            "usage": {"prompt_tokens": 111, "completion_tokens": 22, "total_tokens": 133}}


def _gemini_body(text: str, model: str) -> dict[str, Any]:
    return {"candidates": [{"content": {"role": "model", "parts": [{"text": text}]},
                            "finishReason": "STOP", "index": 0}],
            "usageMetadata": {"promptTokenCount": 111, "candidatesTokenCount": 22,
                              "totalTokenCount": 133},
            "modelVersion": model}


def _error_body(status: int, gemini: bool) -> dict[str, Any]:
    message = "rate limited" if status == 429 else "server error"
    if gemini:
        return {"error": {"code": status, "message": message,
                          "status": "RESOURCE_EXHAUSTED" if status == 429 else "INTERNAL"}}
    return {"error": {"message": message, "type": "server_error", "code": None}}
