"""`run_sweep`: run a sweep's episodes (pool or Ray), journal each row as it comes, then
write results.csv, results.parquet, summary.md and summary.png."""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skysim.errors import BackendUnavailable, InvalidInput
from skysim.sweep.progress import ProgressBar
from skysim.sweep.results import JOURNAL, Journal, results_rows, write_csv, write_parquet
from skysim.sweep.spec import Episode, SweepSpec
from skysim.sweep.summary import write_summary

LOCAL = ""
"""``ray_address`` for a local Ray instance (``--ray`` with no address)."""


@dataclass(frozen=True)
class SweepResult:
    """What a sweep did: its rows (episode order), how many ran now and were skipped."""

    rows: list[dict[str, Any]]
    ran: int
    skipped: int
    files: list[Path] = field(default_factory=list)

    @property
    def failed(self) -> int:
        """Episodes not flown (rejected, failed or error)."""
        return sum(row.get("status") in ("rejected", "failed", "error") for row in self.rows)


def run_sweep(spec: SweepSpec, out: str | Path, *, workers: int | None = None,
              ray_address: str | None = None, resume: bool = False,
              cpus_per_task: float = 1.0, episode_reports: bool = False,
              plots: bool = True, progress: bool = True,
              on_row: Callable[[dict[str, Any]], None] | None = None) -> SweepResult:
    """Run every episode of ``spec`` not yet in ``out``'s journal (all of them unless
    ``resume``) on ``workers`` processes (default: the CPU count), or as Ray tasks when
    ``ray_address`` is given (`LOCAL` for a local instance), and write the results.

    episode_reports: also write each episode's run directory (metrics.json, figures) under
    ``out/episodes/``. on_row: called with each row as it is journaled.
    """
    out = Path(out)
    if workers is not None and workers < 1:
        raise InvalidInput(f"workers must be at least 1, got {workers}")
    _require_pyarrow()
    episodes = spec.episodes()
    journal = _open_journal(out, resume)
    write_spec(spec, out)
    done = {row["key"] for row in journal.rows()}
    pending = [episode for episode in episodes if episode.key not in done]
    bar = ProgressBar(len(episodes), len(episodes) - len(pending), enabled=progress)
    report_dir = str(out / "episodes") if episode_reports else None
    rows = _rows(pending, workers, ray_address, cpus_per_task, report_dir)
    try:
        for row in rows:
            journal.append(row)
            bar.update(row)
            if on_row is not None:
                on_row(row)
    finally:
        rows.close()
        bar.close()
    return write_results(spec, out, plots=plots, ran=len(pending),
                         skipped=len(episodes) - len(pending))


def write_results(spec: SweepSpec, out: Path, *, plots: bool = True, ran: int = 0,
                  skipped: int = 0) -> SweepResult:
    """results.csv, results.parquet and the summary from the journal (this spec's rows)."""
    episodes = spec.episodes()
    rows = results_rows(Journal(out / JOURNAL).rows(), [e.key for e in episodes])
    axes = list(episodes[0].axes) if episodes else []
    files = [write_csv(rows, out / "results.csv", axes),
             write_parquet(rows, out / "results.parquet", axes)]
    files += write_summary(out, spec.name, rows, plots=plots)
    return SweepResult(rows, ran, skipped, files)


def default_workers() -> int:
    """The CPUs this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _rows(pending: list[Episode], workers: int | None, ray_address: str | None,
          cpus_per_task: float, report_dir: str | None) -> Iterator[dict[str, Any]]:
    if ray_address is not None:
        from skysim.sweep.ray_tasks import ray_rows

        return ray_rows(pending, ray_address or None, workers=workers,
                        cpus_per_task=cpus_per_task, report_dir=report_dir)
    from skysim.sweep.pool import pool_rows

    return pool_rows(pending, workers or default_workers(), report_dir)


def _require_pyarrow() -> None:
    """results.parquet needs pyarrow: say so before flying anything."""
    import importlib.util

    if importlib.util.find_spec("pyarrow") is None:
        raise BackendUnavailable("skysim sweep writes results.parquet with pyarrow: "
                                 "pip install 'skysim[sweep]'")


def _open_journal(out: Path, resume: bool) -> Journal:
    """The journal in ``out``; a finished or half-done sweep there needs ``resume``."""
    out.mkdir(parents=True, exist_ok=True)
    journal = Journal(out / JOURNAL)
    if not resume and journal.rows():
        raise InvalidInput(f"{out} already holds a sweep ({len(journal.rows())} episodes "
                           "journaled): pass --resume to continue it, or another --out")
    if not resume:
        journal.path.unlink(missing_ok=True)
    return journal


def write_spec(spec: SweepSpec, out: Path) -> Path:
    """sweep.json: the parsed sweep (axes, overrides, base config) beside its results."""
    path = out / "sweep.json"
    path.write_text(json.dumps({"name": spec.name, "axes": spec.axes,
                                "overrides": spec.overrides, "config": spec.config},
                               indent=2, default=str) + "\n", encoding="utf-8")
    return path
