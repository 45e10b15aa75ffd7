"""A progress bar with ETA on stderr: redrawn in place on a terminal, a line per episode
elsewhere (logs, CI)."""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

BAR_WIDTH = 24


class ProgressBar:
    """``update(row)`` after each finished episode; ``close()`` ends the line."""

    def __init__(self, total: int, done: int = 0, stream: TextIO | None = None,
                 enabled: bool = True) -> None:
        self.total, self.done, self.skipped = total, done, done
        self.failed = 0
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.began = time.perf_counter()
        self.inplace = bool(getattr(self.stream, "isatty", lambda: False)())

    def update(self, row: dict[str, Any]) -> None:
        """Count one finished episode (its ``status``) and redraw."""
        self.done += 1
        self.failed += row.get("status") in ("rejected", "failed", "error")
        if self.enabled:
            end = "" if self.inplace else "\n"
            prefix = "\r" if self.inplace else ""
            self.stream.write(f"{prefix}{self.line()}{end}")
            self.stream.flush()

    def line(self) -> str:
        """``sweep [#####-----] 5/8 62% · 1 failed · 2.1 s/episode · ETA 0:06``."""
        fraction = self.done / self.total if self.total else 1.0
        filled = round(BAR_WIDTH * fraction)
        ran = self.done - self.skipped
        elapsed = time.perf_counter() - self.began
        rate = f" · {elapsed / ran:.1f} s/episode" if ran else ""
        eta = f" · ETA {clock(elapsed / ran * (self.total - self.done))}" if ran else ""
        return (f"sweep [{'#' * filled}{'-' * (BAR_WIDTH - filled)}] {self.done}/{self.total} "
                f"{100 * fraction:.0f}% · {self.failed} failed{rate}{eta}")

    def close(self) -> None:
        """Finish the in-place line."""
        if self.enabled and self.inplace:
            self.stream.write("\n")
            self.stream.flush()


def clock(seconds: float) -> str:
    """``h:mm:ss`` or ``m:ss``."""
    seconds = max(0, round(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"
