"""Sweeps: the product of axes (commands, drones, filters, backends, planners, seeds,
config overrides) flown as independent episodes on a process pool or a Ray cluster.

`load_sweep` reads a sweep file, `run_sweep` runs it into a directory (journal.jsonl,
results.csv, results.parquet, summary.md, summary.png); see docs/sweeps.md.
"""

from skysim.sweep.episode import TIMING_FIELDS, identity, is_timing, run_episode
from skysim.sweep.runner import LOCAL, SweepResult, default_workers, run_sweep
from skysim.sweep.spec import Episode, SweepSpec, load_sweep, sweep_from_dict

__all__ = ["LOCAL", "TIMING_FIELDS", "Episode", "SweepResult", "SweepSpec", "default_workers",
           "identity", "is_timing", "load_sweep", "run_episode", "run_sweep",
           "sweep_from_dict"]
