"""Safety benchmark: filters against scenarios and swarm sizes, on the kinematic backend.

For each (scenario, filter, N) the swarm flies at 20 Hz from its start until every drone is
within the goal tolerance, the swarm has stopped (every speed below the session's stall
speed for its stall time), or ``--max-time`` passes. Measured per run:

- collisions: distinct pairs whose centre distance fell below 2 x drone radius (0.11 m);
- d_min_m: the smallest centre distance over the run (checked after every tick);
- converged_fraction: share of drones within the goal tolerance at the end;
- convergence_time_s: time until all were (None if never);
- deadlocks: drones stopped (speed < stall speed) short of their goals at the end;
- tick_ms_p50 / p99 / max: wall time of ``filter.filter`` alone, ms, in this process (for
  cbf at N >= 500 they include the ticks that plan lattice routes, ~20 ms slices);
- traffic (cbf): "routes planned", "reactive" or why routes were not used;
- intervention_mps: mean over drone-ticks of |u - u_nominal|, with u_nominal the clamped
  APF attraction (what every filter starts from), m/s.

Targets (issue 7) for cbf: zero collisions and d_min >= r_min - 1 cm everywhere, >= 99 %
arrive where the goals are spaced at least r_min, tick p99 < 50 ms at N = 1000.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from skysim.backends.kinematic import KinematicBackend
from skysim.bench.control import machine_info
from skysim.bench.output import add_json_option, drone_counts, emit_report, progress
from skysim.bench.safety_scenarios import SCENARIOS, Case, make_case, scenarios_for
from skysim.config import Config
from skysim.control.session import STALL_SPEED_MPS, STALL_TIME_S
from skysim.errors import BackendUnavailable
from skysim.plugins import load_plugins
from skysim.safety.apf import attraction, row_norms
from skysim.safety.base import FILTERS

DEFAULT_DRONES = (3, 10, 30, 100, 300, 1000)
DEFAULT_FILTERS = ("apf", "cbf", "orca", "none")
TARGET_TICK_MS = 50.0
TARGET_ARRIVED = 0.99
TARGET_DMIN_SLACK_M = 0.01


def _closest(p: np.ndarray, below: float, hits: np.ndarray) -> float:
    """Smallest centre distance of p (N, 3) m; marks pairs closer than ``below`` in hits,
    an (N, N) bool matrix (upper triangle)."""
    if p.shape[0] < 2:
        return math.inf
    tree = cKDTree(p)
    d = float(tree.query(p, k=2)[0][:, 1].min())
    if d < below:
        pairs = tree.query_pairs(below, output_type="ndarray")
        close = np.linalg.norm(p[pairs[:, 0]] - p[pairs[:, 1]], axis=1) < below
        hits[pairs[close, 0], pairs[close, 1]] = True
    return d


def run_case(case: Case, filter_name: str, config: Config, max_time_s: float
             ) -> dict[str, Any]:
    """Fly one case with one filter; returns the row of the results table."""
    safety = FILTERS.create(filter_name, config)
    backend, sim, dt = KinematicBackend(velocity_lag_s=0.0), config.sim, config.sim.dt
    state, goals = backend.reset(case.start), case.goals
    hits = np.zeros((case.start.shape[0],) * 2, dtype=bool)
    d_min, tick_ms, change = math.inf, [], 0.0
    settled, still, info = None, 0.0, {}
    ticks = 0
    for ticks in range(1, math.ceil(max_time_s / dt) + 1):
        began = time.perf_counter()
        result = safety.filter(state, goals, dt)
        tick_ms.append((time.perf_counter() - began) * 1e3)
        nominal, _ = attraction(state.positions, goals, config.apf)
        change += float(row_norms(result.velocities - nominal).mean())
        info = result.info
        state = backend.step(result.velocities, dt)
        d_min = min(d_min, _closest(state.positions, sim.collision_distance_m, hits))
        error = row_norms(state.positions - goals)
        if error.max() <= sim.goal_tolerance_m:
            settled = ticks * dt
            break
        still = still + dt if row_norms(state.velocities).max() <= STALL_SPEED_MPS else 0.0
        if still >= STALL_TIME_S:
            break
    error = row_norms(state.positions - goals)
    stopped = row_norms(state.velocities) <= STALL_SPEED_MPS
    times = np.asarray(tick_ms)
    return {
        "scenario": case.scenario, "filter": filter_name, "drones": int(case.start.shape[0]),
        "collisions": int(hits.sum()), "d_min_m": None if math.isinf(d_min) else d_min,
        "converged_fraction": float((error <= sim.goal_tolerance_m).mean()),
        "convergence_time_s": settled,
        "deadlocks": int(((error > sim.goal_tolerance_m) & stopped).sum()),
        "deadlocks_detected": info.get("deadlocks_detected"),
        "tick_ms_p50": float(np.percentile(times, 50)),
        "tick_ms_p99": float(np.percentile(times, 99)),
        "tick_ms_max": float(times.max()),
        "intervention_mps": change / ticks, "ticks": ticks, "sim_time_s": ticks * dt,
        "goals_spaced": case.spaced, "solver": info.get("solver"),
        "traffic": info.get("routes"),
    }


def meets_targets(row: dict[str, Any], r_min: float) -> bool:
    """Issue 7's targets for one row (they are set for cbf; reported for every filter)."""
    d_min = row["d_min_m"]
    return (row["collisions"] == 0
            and (d_min is None or d_min >= r_min - TARGET_DMIN_SLACK_M)
            and (not row["goals_spaced"] or row["converged_fraction"] >= TARGET_ARRIVED)
            and (row["drones"] < 1000 or row["tick_ms_p99"] < TARGET_TICK_MS))


def run_safety_bench(drone_counts: Sequence[int] = DEFAULT_DRONES,
                     filters: Sequence[str] = DEFAULT_FILTERS,
                     scenarios: Sequence[str] = SCENARIOS, max_time_s: float = 120.0,
                     seed: int = 0, progress: Callable[[str], None] | None = None
                     ) -> dict[str, Any]:
    """All rows, ``{"results": [...], "skipped": [...], "machine": ..., "limits": ...}``."""
    load_plugins()
    config = Config()
    results, skipped = [], []
    available = []
    for name in filters:
        try:
            FILTERS.create(name, config)
            available.append(name)
        except BackendUnavailable as error:
            skipped.append({"filter": name, "reason": str(error)})
    for n in drone_counts:
        for scenario in scenarios_for(n, tuple(scenarios)):
            case = make_case(scenario, n, seed, config)
            for name in available:
                row = run_case(case, name, config, max_time_s)
                row["meets_targets"] = meets_targets(row, config.apf.r_min)
                results.append(row)
                if progress:
                    progress(_progress_line(row))
    return {"results": results, "skipped": skipped, "machine": machine_info(),
            "limits": {"r_min_m": config.apf.r_min, "max_time_s": max_time_s,
                       "collision_distance_m": config.sim.collision_distance_m,
                       "goal_tolerance_m": config.sim.goal_tolerance_m}}


def _progress_line(row: dict[str, Any]) -> str:
    return (f"bench safety: {row['scenario']} {row['filter']} N={row['drones']}: "
            f"{row['converged_fraction']:.1%} arrived, d_min {_num(row['d_min_m'], 3)} m, "
            f"p99 {row['tick_ms_p99']:.1f} ms")


def _num(value: float | None, digits: int) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


COLUMNS = ("scenario", "filter", "N", "collisions", "d_min m", "arrived", "t_conv s",
           "deadlocks", "tick p50 ms", "tick p99 ms", "interv. m/s", "targets")


def _cells(r: dict[str, Any]) -> list[str]:
    return [r["scenario"], r["filter"], str(r["drones"]), str(r["collisions"]),
            _num(r["d_min_m"], 3), f"{r['converged_fraction']:.1%}",
            _num(r["convergence_time_s"], 1), str(r["deadlocks"]),
            f"{r['tick_ms_p50']:.2f}", f"{r['tick_ms_p99']:.2f}",
            f"{r['intervention_mps']:.3f}", "yes" if r["meets_targets"] else "no"]


def format_table(report: dict[str, Any]) -> str:
    """A fixed-width table of a `run_safety_bench` report."""
    rows = [list(COLUMNS)] + [_cells(r) for r in report["results"]]
    widths = [max(len(row[k]) for row in rows) for k in range(len(COLUMNS))]
    lines = ["  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)) for row in rows]
    lines.insert(1, "-" * len(lines[0]))
    lines += [f"skipped {s['filter']}: {s['reason']}" for s in report["skipped"]]
    return "\n".join(lines)


def format_markdown(report: dict[str, Any]) -> str:
    """The same table as markdown."""
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_cells(r)) + " |" for r in report["results"]]
    m = report["machine"]
    lines.append(f"\n{m['cpu_count']} CPUs, python {m['python']}, numpy {m['numpy']}, "
                 f"{m['platform']}")
    return "\n".join(lines) + "\n"


def _csv(text: str, kind: Callable[[str], Any]) -> list[Any]:
    try:
        values = [kind(part.strip()) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a comma-separated list, got {text!r}"
                                         ) from None
    if not values:
        raise argparse.ArgumentTypeError("the list is empty")
    return values


def _scenarios(text: str) -> list[str]:
    names = _csv(text, str)
    unknown = [s for s in names if s not in SCENARIOS]
    if unknown:
        raise argparse.ArgumentTypeError(f"unknown scenario {unknown[0]!r}; valid: "
                                         f"{', '.join(SCENARIOS)}")
    return names


def build_parser(prog: str = "bench_safety") -> argparse.ArgumentParser:
    """Options of ``skysim bench safety``."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument("--drones", type=drone_counts, default=list(DEFAULT_DRONES),
                        help="comma-separated swarm sizes (default 3,10,30,100,300,1000)")
    parser.add_argument("--filter", type=lambda t: _csv(t, str),
                        default=list(DEFAULT_FILTERS),
                        help="comma-separated filters (default apf,cbf,orca,none)")
    parser.add_argument("--scenario", type=_scenarios, default=list(SCENARIOS),
                        help=f"comma-separated scenarios (default all: {','.join(SCENARIOS)})")
    parser.add_argument("--max-time", type=float, default=120.0,
                        help="simulated seconds per run before giving up (default 120)")
    parser.add_argument("--seed", type=int, default=0, help="start jitter seed (default 0)")
    parser.add_argument("--out", default="runs/bench_safety", metavar="DIR",
                        help="writes results.json, results.md and figures here")
    parser.add_argument("--no-plots", action="store_true", help="no figures")
    add_json_option(parser)
    return parser


def main(argv: Sequence[str] | None = None, prog: str = "bench_safety") -> int:
    """Run the benchmark from the command line; progress lines go to stderr."""
    from skysim.bench.safety_report import write_outputs

    args = build_parser(prog).parse_args(argv)
    load_plugins()
    unknown = [f for f in args.filter if f not in FILTERS.names()]
    if unknown:
        print(f"{prog}: error: unknown filter {unknown[0]!r}; valid: "
              f"{', '.join(FILTERS.names())}", file=sys.stderr)
        return 2
    report = run_safety_bench(args.drones, args.filter, args.scenario, args.max_time,
                              args.seed, progress)
    files = write_outputs(Path(args.out), report, format_markdown(report),
                          plots=not args.no_plots)
    written = emit_report(report, format_table(report), args.json)
    if args.json == "-":
        return 0
    files += [written] if written else []
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0
