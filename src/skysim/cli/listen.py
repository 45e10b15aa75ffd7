"""``skysim listen``: speak a command into the microphone (push-to-talk with Enter), see the
transcript, confirm, and fly it as ``skysim run`` does (``--yes`` skips the question).

Recording needs ``sounddevice`` (and the PortAudio library); without it one line says how
to install it. Nothing flies that was not shown as text first.
"""

from __future__ import annotations

import argparse
import io
import sys
import threading
from collections.abc import Callable
from typing import Any

import numpy as np

from skysim.cli.options import add_start_option, add_swarm_options
from skysim.cli.voice import add_transcriber_options, heard, voice_config
from skysim.errors import BackendUnavailable, CommandNotUnderstood

RATE = 16_000
"""Recording rate, Hz (mono float32)."""


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``listen`` subcommand."""
    parser = commands.add_parser(
        "listen", help="speak a command (microphone, push-to-talk), confirm, fly it",
        description="Press Enter, speak, press Enter: the transcript is shown and, once "
                    "confirmed (or with --yes), flown as skysim run flies a typed command. "
                    "Needs sounddevice (pip install sounddevice).")
    add_transcriber_options(parser)
    add_swarm_options(parser)
    add_start_option(parser)
    parser.add_argument("--out", metavar="DIR", help="run directory (default: runs/<command>)")
    parser.add_argument("--json", action="store_true", help="print metrics.json to stdout")
    parser.add_argument("--no-plots", action="store_true", help="skip PNG figures and GIF")
    parser.set_defaults(handler=handle, scenario=None, audio=None, filter=None, backend=None,
                        max_time=None, timeout=None, realtime=False, no_gif=True,
                        memory_drone_ticks=None)


def handle(args: argparse.Namespace, ask: Callable[[str], str] | None = None) -> int:
    """Record, transcribe, confirm, fly (``skysim.cli.run.handle``); ``ask``: a prompt ->
    the line typed (default ``input``)."""
    from skysim.cli import run
    from skysim.cli.options import config_from_args

    ask = ask or input
    config = voice_config(config_from_args(args), args)
    sd = _sounddevice()
    wav = record(sd, ask, config.voice.max_seconds)
    spoken = heard(wav, config)
    if not args.yes:
        answer = ask(f'fly "{spoken.command}"? [y/N] ').strip().lower()
        if answer not in ("y", "yes"):
            raise CommandNotUnderstood("not confirmed: nothing is flown")
    args.text = spoken.command
    return run.handle(args)


def _sounddevice() -> Any:
    try:
        import sounddevice
    except (ImportError, OSError) as error:
        why = "PortAudio is missing" if isinstance(error, OSError) else "it is not installed"
        raise BackendUnavailable(f"skysim listen records with sounddevice, but {why}: "
                                 "pip install sounddevice (and apt-get install "
                                 "libportaudio2)") from None
    return sounddevice


def record(sd: Any, ask: Callable[[str], str], max_seconds: float) -> bytes:
    """Push-to-talk: Enter starts, Enter stops (or ``max_seconds`` pass). 16 kHz mono WAV."""
    from scipy.io import wavfile

    chunks: list[np.ndarray] = []
    lock = threading.Lock()

    def collect(block: np.ndarray, frames: int, time: Any, status: Any) -> None:
        with lock:
            if sum(len(c) for c in chunks) < max_seconds * RATE:
                chunks.append(block[:, 0].copy())

    ask("press Enter and speak; press Enter again when done ")
    with sd.InputStream(samplerate=RATE, channels=1, dtype="float32", callback=collect):
        print("listening ...", file=sys.stderr)
        ask("")
    with lock:
        audio = np.concatenate(chunks) if chunks else np.zeros(0, np.float32)
    out = io.BytesIO()
    wavfile.write(out, RATE, audio.astype(np.float32))
    return out.getvalue()
