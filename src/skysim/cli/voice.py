"""``--audio FILE.wav`` and ``--transcriber NAME`` for ``skysim plan`` and ``skysim run``:
transcribe, show what was heard, refuse a doubtful transcript with "did you mean ...?"."""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from skysim.errors import CommandNotUnderstood, InvalidInput

if TYPE_CHECKING:
    from skysim.config import Config
    from skysim.voice import Transcript

MAX_AUDIO_BYTES = 64 * 1024 * 1024
"""Largest audio file read, bytes (10 minutes of 48 kHz stereo 16-bit is 115 MB)."""


@dataclass(frozen=True)
class Heard:
    """A transcript and the command it gives the planner."""

    transcript: Transcript
    command: str


def add_audio_options(parser: argparse.ArgumentParser) -> None:
    """``--audio FILE.wav`` (instead of TEXT) and the transcriber options."""
    parser.add_argument("--audio", metavar="FILE.wav",
                        help="speak the command: a WAV file (any rate and channel count)")
    add_transcriber_options(parser)


def add_transcriber_options(parser: argparse.ArgumentParser) -> None:
    """``--transcriber NAME``, ``--whisper-model``, ``--n-best`` and ``--second-opinion``
    (over ``[voice]``)."""
    parser.add_argument("--transcriber", metavar="NAME",
                        help="speech to text: pocketsphinx (default), whisper (both offline) "
                        "or openai (a /v1/audio/transcriptions server)")
    parser.add_argument("--whisper-model", choices=("tiny.en", "base"),
                        help="whisper's model (default: [voice] whisper_model, tiny.en); "
                        "base needs the whisper-base extra")
    parser.add_argument("--n-best", type=int, metavar="N",
                        help="whisper: the planner picks among its N best (1..8; 8 with base "
                        "is the most accurate setting, docs/voice.md)")
    parser.add_argument("--second-opinion", choices=("tiny.en", "base", "none"),
                        help="whisper, n-best > 1: the model also asked when the first is "
                        "unsure or refused (default: [voice] second_opinion, tiny.en)")


def voice_config(config: Config, args: argparse.Namespace) -> Config:
    """``config`` with those of ``--transcriber``, ``--whisper-model``, ``--n-best``,
    ``--second-opinion``, ``--repair`` and ``--ambiguity-weight`` that ``args`` has applied."""
    second = getattr(args, "second_opinion", None)
    given = {field: value for field, value in (
        ("transcriber", getattr(args, "transcriber", None)),
        ("whisper_model", getattr(args, "whisper_model", None)),
        ("n_best", getattr(args, "n_best", None)),
        ("second_opinion", "" if second == "none" else second),
        ("repair", getattr(args, "repair", None)),
        ("ambiguity_weight", getattr(args, "ambiguity_weight", None))) if value is not None}
    return replace(config, voice=replace(config.voice, **given)).validate() if given \
        else config


def read_audio(path: str) -> bytes:
    """The bytes of ``path``; `InvalidInput` (one line) when unreadable or too large."""
    file = Path(path)
    try:
        if file.stat().st_size > MAX_AUDIO_BYTES:
            raise InvalidInput(f"--audio {path} is larger than {MAX_AUDIO_BYTES >> 20} MB")
        return file.read_bytes()
    except OSError as error:
        raise InvalidInput(f"cannot read --audio {path}: {error.strerror}") from None


def heard(data: bytes, config: Config, say: bool = True) -> Heard:
    """Transcribe WAV ``data``; print what was heard on stderr (``say``); refuse it below
    ``[voice] min_confidence`` with the nearest command the planner understands."""
    from skysim.voice import transcribe_wav
    from skysim.voice.spoken import for_planner

    transcript = transcribe_wav(data, config)
    if say:
        print(f'heard: "{transcript.text}" (confidence {transcript.confidence:.2f}, '
              f"{transcript.transcriber})", file=sys.stderr)
    check_sure(transcript, config.voice.min_confidence)
    return Heard(transcript, for_planner(transcript.text))


def check_sure(transcript: Transcript, min_confidence: float) -> None:
    """`CommandNotUnderstood` (exit 3) for an empty or doubtful transcript: it is shown
    with the nearest known command and not flown."""
    from skysim.voice.judge import nearest_command

    if not transcript.text:
        raise CommandNotUnderstood("heard no words: nothing is flown; speak again")
    if transcript.confidence < min_confidence:
        if transcript.heard_otherwise:
            offer = f'it was also heard as "{transcript.heard_otherwise}": speak again'
        else:
            nearest = nearest_command(transcript.text)
            offer = f'did you mean: "{nearest}"?' if nearest else "speak again"
        raise CommandNotUnderstood(
            f'heard "{transcript.text}" with confidence {transcript.confidence:.2f} < '
            f"{min_confidence:g}: not flown; {offer}")


def command_or_audio(args: argparse.Namespace, config: Config) -> tuple[str, Heard | None]:
    """The command: TEXT, or the transcript of ``--audio`` (not both)."""
    from skysim.inputs import command_text

    if args.audio is None:
        return command_text(args.text), None
    if args.text:
        raise InvalidInput("give either TEXT or --audio, not both")
    spoken = heard(read_audio(args.audio), config)
    return command_text(spoken.command), spoken


def transcript_fields(spoken: Heard | None) -> dict[str, object]:
    """``"transcript"`` and ``"confidence"`` for ``--json`` (nothing for typed text)."""
    if spoken is None:
        return {}
    return {"transcript": spoken.transcript.text,
            "confidence": round(spoken.transcript.confidence, 4),
            "transcriber": spoken.transcript.transcriber}
