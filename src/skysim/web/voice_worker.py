"""The ground station's transcription worker: ``python -m skysim.web.voice_worker``.

A plain child process of the server (`skysim.web.voice.WorkerProcess`): requests and
replies are length-prefixed pickles on its stdin and stdout, between two ends of the same
program (nothing from the network is unpickled: the server sends decoded float32 audio).
Its stdout is kept for replies only; anything a library prints goes to stderr. It builds
the transcriber once per ``[voice]`` settings (`skysim.voice.cached_transcriber`) and
reuses it, and exits when the server closes its stdin.
"""

from __future__ import annotations

import os
import pickle
import struct
import sys
import time
from typing import Any, BinaryIO

from skysim.config import Config
from skysim.errors import InvalidInput, SkySimError

HEADER = struct.Struct("<Q")
"""Every message: its length in bytes (8, little-endian), then the pickle."""


def handle(request: tuple[str, Config, Any]) -> tuple[str, Any]:
    """("build", config, None) -> ("ok", None); ("transcribe", config, (audio, rate)) ->
    ("ok", the transcript's fields, latency_s, and the nearest known command when it is
    doubtful, unless it was also heard as another command). Failures come back as
    ("invalid" | "failed", a one-line reason): plain data, never a pickled exception."""
    kind, config, args = request
    from skysim.voice import cached_transcriber
    from skysim.voice.judge import known_commands

    began = time.perf_counter()
    try:
        transcriber = cached_transcriber(config)
        if kind == "build":
            known_commands()  # what "did you mean" searches, loaded once
            return "ok", None
        transcript = transcriber.transcribe(*args)
    except InvalidInput as error:
        return "invalid", _line(error)
    except SkySimError as error:
        return "failed", _line(error)
    except Exception as error:  # a transcriber's bug must not lose the reply
        return "failed", f"{type(error).__name__}: {_line(error)}"
    return "ok", {"text": transcript.text, "confidence": float(transcript.confidence),
                  "duration_s": float(transcript.duration_s),
                  "transcriber": transcript.transcriber,
                  "latency_s": time.perf_counter() - began,
                  "heard_otherwise": transcript.heard_otherwise,
                  "nearest": nearest(transcript.text) if transcript.confidence <
                  config.voice.min_confidence and not transcript.heard_otherwise else None}


def nearest(text: str) -> str | None:
    """The command the offline planner understands nearest to ``text``, as the planner
    reads it ("did you mean ...?"); None for no words, or when the offer would drop a
    negation, condition or question ("do not land" is not offered "land")."""
    from skysim.voice.judge import nearest_command
    from skysim.voice.spoken import for_planner

    command = nearest_command(text) if text else None
    return for_planner(command) if command else None


def read_message(stream: BinaryIO) -> Any | None:
    """The next message on ``stream``, or None at its end."""
    header = stream.read(HEADER.size)
    if len(header) < HEADER.size:
        return None
    (size,) = HEADER.unpack(header)
    body = stream.read(size)
    return pickle.loads(body) if len(body) == size else None


def write_message(stream: BinaryIO, message: Any) -> None:
    """``message`` on ``stream``, framed, flushed."""
    body = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(HEADER.pack(len(body)) + body)
    stream.flush()


def main() -> None:
    """Answer requests until stdin closes."""
    replies = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # C libraries' prints go to stderr
    requests = sys.stdin.buffer
    while (request := read_message(requests)) is not None:
        write_message(replies, handle(request))


def _line(error: Exception) -> str:
    return " ".join(str(error).split())


if __name__ == "__main__":
    main()
