"""Accuracy of an LLM planner on the paper's commands, judged against the offline planner.

For each of the paper's Scenario A commands at N = 3, 10, 30 (the Fig. 2 ones at their own
N) and Scenario B's two commands at N = 10, a plan counts as

- valid: it passed parsing, compilation and the guard (it could be flown safely);
- correct: valid, and every goal lies within ``tolerance_m`` of the offline planner's plan
  for the same command (after the same drone-to-slot assignment).

``python -m skysim.bench.planner_accuracy --cases local:program,local:coordinates``
prints a table (``--llm-model gemma3`` for Gemma 3 270M) and ``--json PATH`` the rows.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from skysim.assignment import assigned_goals
from skysim.bench.planner import make_planner
from skysim.config import Config
from skysim.errors import SkySimError
from skysim.planners.base import PlanContext, Planner
from skysim.planners.offline import OfflinePlanner
from skysim.spawn import spawn_grid
from skysim.types import Plan, SwarmState

CONVERGE = "All drones converge on one point."
SWAP = "All drones swap positions with the drone directly opposite to you."


def paper_commands(sizes: Sequence[int] = (3, 10, 30)) -> list[tuple[str, int]]:
    """(command, N) for Scenario A at each size (Fig. 2 commands at theirs) and B at 10."""
    from skysim.experiments.paper import SCENARIO_A

    cases = [(text, n) for _, text, only in SCENARIO_A for n in sizes if only is None]
    cases += [(text, only) for _, text, only in SCENARIO_A if only is not None]
    return [*cases, (CONVERGE, 10), (SWAP, 10)]


def _goals(plan: Plan, state: SwarmState) -> np.ndarray:
    return plan.goals if plan.ordered else assigned_goals(state.positions, plan.goals)


def judge(planner: Planner, command: str, n: int, config: Config,
          tolerance_m: float) -> dict[str, Any]:
    """One command at N: valid, correct, latency and the reason when it was refused."""
    state = SwarmState.at_rest(spawn_grid(n, config.sim, config.geofence, config.seed))
    ctx = PlanContext(geofence=config.geofence, r_min=config.apf.r_min,
                      v_max=config.apf.v_max)
    began = time.perf_counter()
    try:
        plan = planner.plan(command, state, ctx)
    except SkySimError as error:
        return {"command": command, "drones": n, "valid": False, "correct": False,
                "latency_s": time.perf_counter() - began, "error": str(error)[:160]}
    latency = time.perf_counter() - began
    try:
        reference = OfflinePlanner().plan(command, state, ctx)
        error_m = float(np.linalg.norm(_goals(plan, state) - _goals(reference, state),
                                       axis=1).max())
    except SkySimError:
        error_m = float("inf")
    return {"command": command, "drones": n, "valid": True,
            "correct": error_m <= tolerance_m, "max_error_m": error_m, "latency_s": latency,
            "program": plan.spec.get("program")}


def run_accuracy(cases: Sequence[str], config: Config, tolerance_m: float = 0.3,
                 sizes: Sequence[int] = (3, 10, 30)) -> dict[str, Any]:
    """{case: {"valid", "correct", "total", "latency_s_p50", "rows"}} for each case."""
    report: dict[str, Any] = {}
    for case in cases:
        planner = make_planner(case, config, retries=None)
        rows = []
        for command, n in paper_commands(sizes):
            rows.append(judge(planner, command, n, config, tolerance_m))
            print(f"{case} N={n} {command[:40]!r}: valid={rows[-1]['valid']} "
                  f"correct={rows[-1]['correct']}", file=sys.stderr, flush=True)
        report[case] = {"model": planner.backend.model, "total": len(rows),
                        "valid": sum(r["valid"] for r in rows),
                        "correct": sum(r["correct"] for r in rows),
                        "latency_s_p50": float(np.median([r["latency_s"] for r in rows])),
                        "rows": rows}
    return report


def main(argv: Sequence[str] | None = None) -> int:
    """Print one line per case: valid and correct out of the paper's commands."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default="local:program,local:coordinates")
    parser.add_argument("--llm-model", default="")
    parser.add_argument("--tolerance", type=float, default=0.3, help="m (default 0.3)")
    parser.add_argument("--drones", default="3,10,30", help="Scenario A sizes")
    parser.add_argument("--json", metavar="PATH")
    args = parser.parse_args(argv)
    config = Config()
    config = replace(config, llm=replace(config.llm, model=args.llm_model))
    sizes = [int(n) for n in args.drones.split(",") if n.strip()]
    report = run_accuracy([c for c in args.cases.split(",") if c], config, args.tolerance,
                          sizes)
    for case, r in report.items():
        print(f"{case:<20} {r['model']:<10} valid {r['valid']}/{r['total']}  correct "
              f"{r['correct']}/{r['total']}  p50 {r['latency_s_p50']:.2f} s")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(report, handle, indent=2, default=str)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
