"""The server's end of the transcription worker (`skysim.web.voice_worker`): one child
process, started on first use, one request at a time, replaced after it dies or hangs.

A child process and not a thread: the decoder of pocketsphinx holds the GIL while it
decodes, which would silence the 20 Hz loop (measured on 2 cores, 22 s of speech: the
loop's longest gap is 2.0 s with the decoder in a thread, 58 ms with it in this process).
A plain ``python -m`` child and not `multiprocessing`: spawn re-imports the server's main
script, which breaks under an unguarded launcher.
"""

from __future__ import annotations

import contextlib
import select
import subprocess
import sys
import threading
import time
from typing import Any

from skysim.web.voice_worker import read_message, write_message


class WorkerGone(Exception):
    """The worker exited, or did not answer in time (`WorkerLate`; it was stopped)."""


class WorkerLate(WorkerGone):
    """No answer in time."""


class WorkerProcess:
    """``call`` sends one request and waits for its reply (see `voice_worker.handle`)."""

    def __init__(self) -> None:
        self._process: subprocess.Popen[bytes] | None = None
        self._lock = threading.Lock()  # one request at a time; never the loop's lock
        self.started = 0
        """How many worker processes this has started (1 while all goes well)."""

    def call(self, request: tuple[str, Any, Any], timeout_s: float) -> tuple[str, Any]:
        """The worker's reply to ``request`` within ``timeout_s`` (waiting for an earlier
        request included); raises `WorkerGone` (and stops the worker) otherwise."""
        deadline = time.monotonic() + timeout_s
        if not self._lock.acquire(timeout=timeout_s):
            raise WorkerLate(f"busy for over {timeout_s:g} s")
        try:
            process = self._running()
            try:
                write_message(process.stdin, request)
                return self._reply(process, deadline, timeout_s)
            except (OSError, EOFError, WorkerGone):
                self._stop()
                raise
        finally:
            self._lock.release()

    def try_call(self, request: tuple[str, Any, Any], timeout_s: float) -> None:
        """``call`` in a daemon thread unless a request is under way (to warm up)."""
        if self._lock.locked():
            return

        def run() -> None:
            with contextlib.suppress(OSError, WorkerGone):  # the next request reports it
                self.call(request, timeout_s)

        threading.Thread(target=run, name="skysim-voice-warm", daemon=True).start()

    def close(self) -> None:
        """Stop the worker (idempotent; it also exits on its own when the server does)."""
        with self._lock:
            self._stop()

    def _running(self) -> subprocess.Popen[bytes]:
        if self._process is None or self._process.poll() is not None:
            self._process = subprocess.Popen(
                [sys.executable, "-m", "skysim.web.voice_worker"], stdin=subprocess.PIPE,
                stdout=subprocess.PIPE)
            self.started += 1
        return self._process

    def _reply(self, process: subprocess.Popen[bytes], deadline: float,
               timeout_s: float) -> tuple[str, Any]:
        assert process.stdout is not None
        left = deadline - time.monotonic()
        ready, _, _ = select.select([process.stdout], [], [], max(0.0, left))
        if not ready:
            raise WorkerLate(f"no answer within {timeout_s:g} s")
        reply = read_message(process.stdout)
        if reply is None:
            raise WorkerGone(f"the worker exited (code {process.wait(timeout=5)})")
        return reply

    def _stop(self) -> None:
        process, self._process = self._process, None
        if process is not None and process.poll() is None:
            process.kill()
            process.wait(timeout=5)
