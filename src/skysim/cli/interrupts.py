"""Stopping a flight: the first Ctrl-C or SIGTERM stops it, later ones wait for its report.

Inside `interrupt_once`, the first SIGINT or SIGTERM raises KeyboardInterrupt wherever the
flight is, and ``skysim run`` and ``skysim ros2 bridge`` stop mid-flight and write their
reports. A second signal, from an impatient second Ctrl-C or a supervisor that signals
twice, used to land inside that writing and lose the whole report (exit 130, no
events.json). Now every later one is noted on stderr and the writing goes on; SIGKILL (or
Ctrl-\\) still ends the process at once.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Iterator

STOPPING = ("skysim: stopping: writing the report of the stopped flight first "
            "(kill -9 abandons it)")
"""Said once, at the second signal."""


@contextlib.contextmanager
def interrupt_once() -> Iterator[None]:
    """SIGINT and SIGTERM as above while the block runs; the previous handlers after it.
    Outside the main thread (where Python cannot take signals) it changes nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    said = []

    def later(signum: int, frame: object) -> None:
        if not said:
            print(STOPPING, file=sys.stderr, flush=True)
            said.append(signum)

    def first(signum: int, frame: object) -> None:
        for each in (signal.SIGINT, signal.SIGTERM):
            signal.signal(each, later)
        raise KeyboardInterrupt

    previous = {each: signal.signal(each, first) for each in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for each, handler in previous.items():
            signal.signal(each, handler)
