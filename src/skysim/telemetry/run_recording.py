"""``recording.mcap`` of a run directory: the McapRecorder attached to a session once it
exists, closed when the run ends."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from skysim.telemetry.mcap_recorder import McapRecorder, mcap_available


class RunRecording:
    """``recording.mcap`` of one run directory, attached to the session once it exists.

    ``with RunRecording(path, steps) as rec: fly(..., attach=rec.attach)``: `attach`
    opens the recorder on the session's start state; leaving the block closes it (also on
    Ctrl-C or an error). Without the mcap library nothing is written and `files` is empty.
    With ``background`` the ticks are written by a thread of their own
    (`skysim.telemetry.background`), for loops on the wall clock.
    """

    def __init__(self, path: str | Path, steps: Sequence[Any] = (), *,
                 background: bool = False) -> None:
        self.path = Path(path)
        self.steps = [(s.command, s.max_time_s) for s in steps]
        self.background = background
        self.recorder: McapRecorder | None = None
        self._attached: Any = None

    @property
    def files(self) -> list[Path]:
        """[path] once written, else []."""
        return [self.path] if self.recorder is not None else []

    def attach(self, session: Any) -> Any:
        """The recorder for ``session`` (a `skysim.control.session.Session`)."""
        if not mcap_available():
            return _NullRecorder()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.recorder = McapRecorder(self.path, session.state.positions,
                                     config=session.config, steps=self.steps)
        self._attached = self.recorder
        if self.background:  # wall-clock loops: chunk ends never delay a tick
            from skysim.telemetry.background import BackgroundRecorder

            self._attached = BackgroundRecorder(self.recorder, "mcap")
        return self._attached

    def __enter__(self) -> RunRecording:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._attached is not None:
            self._attached.close()


class _NullRecorder:
    def record(self, *args: Any, **kwargs: Any) -> None:
        """Discard the tick."""
