"""Offline planning time per command against swarm size: every language-benchmark command
planned (or refused) at N = 10, 100 and 1000 drones, from the spawn grid.

    python benchmarks/language_latency.py [--drones 10,100,1000] [--repeats 3] [--json PATH]

Prints p50 / p99 / max per N and the ratio of each to the N = 10 row of the same run
(machines here are noisy; the ratio is the figure to compare). Target: under 10 ms per
command at every N up to 1000.
"""

from __future__ import annotations

import argparse
import contextlib
import time

import numpy as np

from skysim.bench.language_cases import load_cases
from skysim.bench.output import add_json_option, drone_counts, emit_report
from skysim.errors import SkySimError
from skysim.formations.primitives import min_spacing
from skysim.planners.base import PlanContext
from skysim.planners.offline import OfflinePlanner
from skysim.spawn import spawn_grid
from skysim.types import SwarmState


def time_commands(commands: list[str], n: int, repeats: int) -> np.ndarray:
    """Wall time, ms, of each plan (a refusal counts: it is an answer too), repeats × each."""
    planner, state = OfflinePlanner(), SwarmState.at_rest(spawn_grid(n))
    ctx = PlanContext(home=state.positions)
    times = []
    for _ in range(repeats):
        for command in commands:
            min_spacing.cache_clear()  # each plan pays in full, as a user's single command does
            started = time.perf_counter()
            with contextlib.suppress(SkySimError):
                planner.plan(command, state, ctx)
            times.append((time.perf_counter() - started) * 1e3)
    return np.asarray(times)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--drones", type=drone_counts, default=[10, 100, 1000])
    parser.add_argument("--repeats", type=int, default=3)
    add_json_option(parser)
    args = parser.parse_args(argv)
    commands = [case.command for case in load_cases()]
    rows = []
    for n in args.drones:
        ms = time_commands(commands, n, args.repeats)
        rows.append({"drones": n, "plans": len(ms), "p50_ms": float(np.percentile(ms, 50)),
                     "p99_ms": float(np.percentile(ms, 99)), "max_ms": float(ms.max())})
    base = rows[0]
    lines = ["| drones | plans | p50 ms | p99 ms | max ms | p50 / first row | under 10 ms |",
             "|---|---|---|---|---|---|---|"]
    for row in rows:
        row["p50_ratio"] = row["p50_ms"] / base["p50_ms"]
        lines.append(f"| {row['drones']} | {row['plans']} | {row['p50_ms']:.2f} | "
                     f"{row['p99_ms']:.2f} | {row['max_ms']:.2f} | {row['p50_ratio']:.2f}× | "
                     f"{'yes' if row['max_ms'] < 10 else 'no'} |")
    emit_report({"commands": len(commands), "rows": rows}, "\n".join(lines), args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
