"""Reading user-supplied arrays (``--positions JSON|FILE``) with clear one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from skysim.errors import InvalidInput

MAX_POSITIONS_BYTES = 10_000_000
"""Refuse position files larger than this (10 MB is ~100k drones of text)."""


MAX_COMMAND_CHARS = 2000
"""Longest command text the command line and the ground station accept."""


def command_text(text: object) -> str:
    """``text`` stripped; `InvalidInput` when it is empty or over `MAX_COMMAND_CHARS`."""
    if not isinstance(text, str) or not text.strip():
        raise InvalidInput("the command text is empty; try \"Form a circle of radius 2 m\"")
    if len(text) > MAX_COMMAND_CHARS:
        raise InvalidInput(f"the command is {len(text)} characters; the limit is "
                           f"{MAX_COMMAND_CHARS}")
    return text.strip()


def parse_positions(value: str) -> np.ndarray:
    """Positions (N, 3) m, world, from a JSON list ``[[x, y, z], ...]`` or a file.

    A file may be JSON (same list, or {"positions": [...]}) or CSV/whitespace text with
    three numbers per line (a header line is allowed).
    """
    text = value.strip()
    if not text:
        raise InvalidInput("--positions is empty")
    if text[0] in "[{":
        return _from_json(text, "--positions")
    path = Path(value)
    if not path.is_file():
        raise InvalidInput(f"--positions: {value!r} is neither a JSON list nor a readable file")
    if path.stat().st_size > MAX_POSITIONS_BYTES:
        raise InvalidInput(f"--positions file {value} is larger than 10 MB")
    content = path.read_text(encoding="utf-8", errors="replace")
    if content.lstrip()[:1] in ("[", "{"):
        return _from_json(content, str(path))
    return _from_text(content, str(path))


def _from_json(text: str, source: str) -> np.ndarray:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise InvalidInput(f"{source} is not valid JSON: {error.msg} at char {error.pos}") from None
    if isinstance(data, dict):
        data = data.get("positions", data.get("goals"))
    return _validated(data, source)


def _from_text(content: str, source: str) -> np.ndarray:
    rows = []
    for number, line in enumerate(content.splitlines(), start=1):
        fields = line.replace(",", " ").split()
        if not fields or line.lstrip().startswith("#"):
            continue
        try:
            rows.append([float(f) for f in fields])
        except ValueError:
            if rows:  # only the first data line may be a header
                raise InvalidInput(
                    f"{source}:{number}: not numbers: {line.strip()[:60]!r}") from None
    return _validated(rows, source)


def _validated(data: object, source: str) -> np.ndarray:
    try:
        points = np.asarray(data, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidInput(f"{source} must be a list of [x, y, z] numbers") from None
    if points.ndim != 2 or points.shape[1] != 3 or len(points) == 0:
        raise InvalidInput(f"{source} must be a non-empty list of [x, y, z] triples, "
                           f"got shape {points.shape}")
    if not np.isfinite(points).all():
        raise InvalidInput(f"{source} contains NaN or infinite coordinates")
    return points
