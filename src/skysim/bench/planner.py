"""Planner benchmark: latency and tokens vs N for offline, local coordinates, local program.

Each case plans one command from the spawn grid of N drones, ``--repeats`` times, through
the planner's ``plan`` (parse, compile and guard included; no retries, so a failure shows
as one). Coordinates answers grow with N (≈16 tokens per drone, and the prompt holds every
position); a formation program is the same few dozen tokens at any N.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from skysim.bench.control import machine_info
from skysim.bench.output import add_json_option, drone_counts, emit_report, progress
from skysim.config import Config
from skysim.errors import SkySimError
from skysim.planners.base import PLANNERS, PlanContext, Planner
from skysim.plugins import load_plugins
from skysim.spawn import spawn_grid
from skysim.types import SwarmState

DEFAULT_COMMAND = "Form a circle of radius 3m at height 2m centered at zero."
DEFAULT_CASES = ("offline", "local:coordinates", "local:program")


def make_planner(case: str, config: Config, retries: int | None = 0) -> Planner:
    """The planner for a case "NAME" or "NAME:MODE" (retries None = the config's; the
    benchmark uses 0, so a failure counts as one)."""
    name, _, mode = case.partition(":")
    llm = replace(config.llm, **({"mode": mode} if mode else {}),
                  **({} if retries is None else {"retries": retries}))
    load_plugins()
    return PLANNERS.create(name, replace(config, llm=llm).validate())


def bench_case(planner: Planner, n: int, command: str, repeats: int,
               config: Config) -> dict[str, Any]:
    """Time ``planner`` on ``command`` for N drones; tokens from its request log."""
    state = SwarmState.at_rest(spawn_grid(n, config.sim, config.geofence, config.seed))
    ctx = PlanContext(geofence=config.geofence, r_min=config.apf.r_min,
                      v_max=config.apf.v_max)
    log = getattr(planner, "request_log", None)
    samples, errors = [], []
    for _ in range(repeats):
        began = time.perf_counter()
        try:
            planner.plan(command, state, ctx)
        except SkySimError as error:
            errors.append(str(error))
        samples.append(time.perf_counter() - began)
    rows = log[-repeats:] if log else []
    return {"drones": n, "samples": repeats, "valid": repeats - len(errors),
            "latency_s_p50": float(np.median(samples)), "latency_s_max": float(max(samples)),
            "prompt_tokens": _mean(rows, "prompt_tokens"),
            "completion_tokens": _mean(rows, "completion_tokens"),
            "error": errors[0][:200] if errors else None}


def run_planner_bench(cases: Sequence[str], sizes: Sequence[int], command: str = DEFAULT_COMMAND,
                      repeats: int = 1, config: Config | None = None,
                      progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """One result row per (case, N): planner, mode, model and `bench_case`'s numbers."""
    config = config or Config()
    results = []
    for case in cases:
        planner = make_planner(case, config)
        mode = getattr(planner, "mode", "-")
        model = getattr(getattr(planner, "backend", None), "model", "-")
        for n in sizes:
            if progress:
                progress(f"bench planner: {case} N={n}")
            row = bench_case(planner, n, command, repeats, config)
            results.append({"planner": planner.name, "mode": mode, "model": model, **row})
    return {"command": command, "results": results, "machine": machine_info()}


def format_table(report: dict[str, Any]) -> str:
    """A fixed-width table of a `run_planner_bench` report."""
    header = (f"{'planner':<8}{'mode':<13}{'model':<10}{'N':>5}{'valid':>7}{'p50 s':>9}"
              f"{'max s':>9}{'prompt tok':>12}{'answer tok':>12}  error")
    lines = [header, "-" * len(header)]
    for r in report["results"]:
        lines.append(f"{r['planner']:<8}{r['mode']:<13}{str(r['model'])[:9]:<10}"
                     f"{r['drones']:>5}{r['valid']:>4}/{r['samples']:<2}"
                     f"{r['latency_s_p50']:>9.3f}{r['latency_s_max']:>9.3f}"
                     f"{_tokens(r['prompt_tokens']):>12}{_tokens(r['completion_tokens']):>12}"
                     f"  {(r['error'] or '')[:70]}")
    m = report["machine"]
    lines.append(f"command: {report['command']!r}; python {m['python']}, "
                 f"{m['cpu_count']} CPUs, {m['platform']}")
    return "\n".join(lines)


def _mean(rows: list[dict[str, Any]], key: str) -> float | None:
    values = [r[key] for r in rows if r.get(key) is not None]
    return float(np.mean(values)) if values else None


def _tokens(value: float | None) -> str:
    return "-" if value is None else f"{value:.0f}"


def build_parser(prog: str = "bench_planner") -> argparse.ArgumentParser:
    """Options of ``skysim bench planner``."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument("--drones", type=drone_counts, default=[3, 10, 30, 100, 300],
                        help="comma-separated swarm sizes (default 3,10,30,100,300)")
    parser.add_argument("--cases", default=",".join(DEFAULT_CASES),
                        help="planner[:mode] list (default offline,local:coordinates,"
                             "local:program; also gemini:program, openai:coordinates, ...)")
    parser.add_argument("--llm-model", default="", help="model for the LLM cases")
    parser.add_argument("--llm-base-url", default="", help="endpoint for gemini/openai cases")
    parser.add_argument("--command", default=DEFAULT_COMMAND, help="the command to plan")
    parser.add_argument("--repeats", type=int, default=1, help="plans per case (default 1)")
    add_json_option(parser)
    return parser


def main(argv: Sequence[str] | None = None, prog: str = "bench_planner") -> int:
    """Run the benchmark from the command line; progress lines go to stderr."""
    args = build_parser(prog).parse_args(argv)
    config = Config()
    config = replace(config, llm=replace(config.llm, model=args.llm_model,
                                         base_url=args.llm_base_url))
    cases = [c.strip() for c in args.cases.split(",") if c.strip()]
    report = run_planner_bench(cases, args.drones, args.command, max(1, args.repeats), config,
                               progress=progress)
    written = emit_report(report, format_table(report), args.json)
    if written:
        print(f"wrote {written}")
    return 0
