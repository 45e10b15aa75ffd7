"""A sweep's results: the journal written as it goes, and results.csv/.parquet from it.

The journal (``journal.jsonl``) gets one JSON line per finished episode, flushed and
fsynced before the next, so a sweep killed at any moment (SIGKILL included) keeps every
episode it finished; a line cut short by the kill is ignored on reading. results.csv and
results.parquet are rewritten from the journal: one row per episode, in episode order.
"""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from skysim.sweep.spec import AXES

JOURNAL = "journal.jsonl"
LAST_COLUMNS = ("status", "error", "wall_s", "cpu_s", "key")


class Journal:
    """Append-only JSON lines, one row per finished episode, durable line by line."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)

    def rows(self) -> list[dict[str, Any]]:
        """Every complete row written so far (a torn last line is skipped)."""
        if not self.path.exists():
            return []
        rows = []
        with self.path.open(encoding="utf-8") as lines:
            for line in lines:
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line cut short by a kill
                if isinstance(row, dict) and "key" in row:
                    rows.append(row)
        return rows

    def append(self, row: dict[str, Any]) -> None:
        """Write ``row`` as one line and make it durable before returning."""
        text = json.dumps(row, default=_plain) + "\n"
        with self.path.open("a", encoding="utf-8") as out:
            if out.tell() > 0 and not self._ends_with_newline():
                out.write("\n")  # after a torn line, start afresh
            out.write(text)
            out.flush()
            os.fsync(out.fileno())

    def _ends_with_newline(self) -> bool:
        with self.path.open("rb") as data:
            data.seek(-1, os.SEEK_END)
            return data.read(1) == b"\n"


def results_rows(journal_rows: Iterable[dict[str, Any]],
                 keys: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """One row per episode (the last journaled wins), in episode order; with ``keys``
    only those episodes (the current sweep file's)."""
    latest = {row["key"]: row for row in journal_rows}
    if keys is not None:
        wanted = set(keys)
        latest = {key: row for key, row in latest.items() if key in wanted}
    return sorted(latest.values(), key=lambda row: row.get("episode", 0))


def columns(rows: Sequence[dict[str, Any]], axes: Sequence[str] = ()) -> list[str]:
    """``episode``, the ``axes`` (default the standard ones; overrides after them), status,
    error, wall_s, then the metrics in first-seen order, then ``key``."""
    seen: dict[str, None] = {}
    for row in rows:
        seen.update(dict.fromkeys(row))
    first = [c for c in dict.fromkeys(["episode", *(axes or AXES.values()), *LAST_COLUMNS])
             if c in seen and c != "key"]
    return [*first, *[c for c in seen if c not in first and c != "key"], "key"]


def write_csv(rows: Sequence[dict[str, Any]], path: str | Path,
              axes: Sequence[str] = ()) -> Path:
    """results.csv: a header of `columns`, empty cells where a row has no value."""
    path = Path(path)
    names = columns(rows, axes)
    with path.open("w", newline="", encoding="utf-8") as out:
        writer = csv.DictWriter(out, fieldnames=names, restval="")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: "" if v is None else v for k, v in row.items()})
    return path


def write_parquet(rows: Sequence[dict[str, Any]], path: str | Path,
                  axes: Sequence[str] = ()) -> Path:
    """results.parquet (pyarrow, the ``sweep`` extra): one typed column per `columns`;
    a column whose values mix kinds (numbers and text) is stored as text."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    names = columns(rows, axes)
    arrays = [_arrow_column(pa, [row.get(name) for row in rows]) for name in names]
    pq.write_table(pa.table(arrays, names=names), str(path))
    return Path(path)


def _arrow_column(pa: Any, values: list[Any]) -> Any:
    if all(v is None or isinstance(v, int | float) and not isinstance(v, bool)
           for v in values) and any(isinstance(v, float) for v in values):
        return pa.array([None if v is None else float(v) for v in values], pa.float64())
    try:
        return pa.array(values)
    except (pa.ArrowInvalid, pa.ArrowTypeError, OverflowError):
        return pa.array([None if v is None else str(v) for v in values], pa.string())


def _plain(value: object) -> object:
    """numpy scalars and arrays as plain JSON."""
    item = getattr(value, "tolist", None)
    if callable(item):
        return item()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")
