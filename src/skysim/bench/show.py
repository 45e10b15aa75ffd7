"""Show benchmark: plan, validate and fly a five-scene show at N = 10, 100, 1000.

The show is ``examples/shows/scalable.toml`` (or ``--show FILE``): five scenes whose
formations keep neighbours >= 1 m apart at every N (its geofence is widened so 1000 drones
fit). Per N it reports wall time to plan (planner + guard + assignment + staggers and
detours) and to validate (every 0.05 s), the validated closest pair, fastest drone and
largest acceleration, how many drones were staggered or detoured, and, for N up to
``--fly-max``, the kinematic flight through the APF filter: collisions, the closest pair
flown and how often the filter had to change the nominal command (> 1 cm/s).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from skysim.bench.control import machine_info
from skysim.bench.output import add_json_option, drone_counts, emit_report, progress
from skysim.show import load_show, plan_show, show_series
from skysim.show.fly import fly_show

SHOW = Path(__file__).resolve().parents[3] / "examples" / "shows" / "scalable.toml"


def bench_one(spec: Any, n: int, fly: bool) -> dict[str, Any]:
    """One row: planning, validation and (``fly``) flight numbers at ``n`` drones."""
    began = time.perf_counter()
    plan = plan_show(spec, n)
    planning = time.perf_counter() - began
    began = time.perf_counter()
    summary = show_series(plan.timeline, spec.limits.sample_dt_s).summary(plan.limits)
    rows = [scene.row() for scene in plan.scenes]
    row: dict[str, Any] = {
        "drones": n, "planning_s": planning, "validation_s": time.perf_counter() - began,
        "valid": summary["valid"], "min_distance_m": summary["min_distance_m"],
        "max_speed_mps": summary["max_speed_mps"], "max_accel_mps2": summary["max_accel_mps2"],
        "duration_s": plan.timeline.duration_s,
        "staggered_drones": sum(r["staggered_drones"] for r in rows),
        "detoured_drones": sum(r["detoured_drones"] for r in rows)}
    if fly:
        began = time.perf_counter()
        flight = fly_show(plan)
        m = flight.metrics
        row.update({"flight_s": time.perf_counter() - began, "collisions": m["collisions"],
                    "flown_d_min_m": m["d_min_m"],
                    "intervention_fraction": m["show_flight"]["intervention_fraction"],
                    "max_deviation_mps": m["show_flight"]["max_deviation_mps"]})
    return row


def run_show_bench(counts: Sequence[int], show: Path = SHOW, fly_max: int = 100,
                   progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """The report: {"show", "machine", "results": [row per N]}."""
    spec = load_show(show)
    results = []
    for n in counts:
        if progress:
            progress(f"show at N = {n} ...")
        results.append(bench_one(spec, n, n <= fly_max))
    return {"show": str(show), "machine": machine_info(), "results": results}


def format_table(report: dict[str, Any]) -> str:
    """A plain-text table of the rows."""
    head = (f"{'N':>5} {'plan s':>7} {'valid s':>7} {'valid':>5} {'d_min m':>7} "
            f"{'v max':>5} {'a max':>5} {'show s':>6} {'stag':>5} {'detour':>6} "
            f"{'fly s':>6} {'coll':>4} {'interv %':>8} {'dev m/s':>7}")
    lines = [head]
    for r in report["results"]:
        flown = (f"{r['flight_s']:6.1f} {r['collisions']:4d} "
                 f"{100 * r['intervention_fraction']:8.3f} {r['max_deviation_mps']:7.3f}"
                 if "flight_s" in r else f"{'-':>6} {'-':>4} {'-':>8} {'-':>7}")
        lines.append(f"{r['drones']:5d} {r['planning_s']:7.2f} {r['validation_s']:7.2f} "
                     f"{str(r['valid']):>5} {r['min_distance_m']:7.3f} "
                     f"{r['max_speed_mps']:5.2f} {r['max_accel_mps2']:5.2f} "
                     f"{r['duration_s']:6.1f} {r['staggered_drones']:5d} "
                     f"{r['detoured_drones']:6d} {flown}")
    return "\n".join(lines)


def build_parser(prog: str = "bench_show") -> argparse.ArgumentParser:
    """Options of ``skysim bench show``."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument("--drones", type=drone_counts, default=[10, 100, 1000],
                        metavar="N,N,...", help="swarm sizes (default 10,100,1000)")
    parser.add_argument("--show", type=Path, default=SHOW, metavar="FILE",
                        help="show file (default examples/shows/scalable.toml)")
    parser.add_argument("--fly-max", type=int, default=100, metavar="N",
                        help="fly the show for N up to this (default 100)")
    add_json_option(parser)
    return parser


def main(argv: Sequence[str] | None = None, prog: str = "bench_show") -> int:
    """Run the benchmark; progress on stderr, the table on stdout (or --json)."""
    args = build_parser(prog).parse_args(argv)
    report = run_show_bench(args.drones, args.show, args.fly_max, progress=progress)
    written = emit_report(report, format_table(report), args.json)
    if written:
        print(f"wrote {written}")
    return 0
