"""Language benchmark: does a planner fly what a command means, and refuse what it must?

Each case (docs/language.md) is one command from a start layout, planned through the
planner's ``plan`` and the waypoint guard as a real run does, and judged geometrically:
``fly`` cases must pass every check, ``hold`` cases must not move the swarm, ``refuse``
cases must be refused. ``skysim bench language [--planner offline,gemini] [--cases FILE]
[--category C,..] [--json [PATH]] [--failures]``.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from skysim.bench.language_cases import CATEGORIES, load_cases
from skysim.bench.language_judge import Case, Outcome, equals_start, judge, start_positions
from skysim.bench.output import add_json_option, emit_report, progress
from skysim.bench.planner import make_planner
from skysim.cli.llm_options import add_llm_options, llm_config_from_args
from skysim.config import Config, Geofence
from skysim.errors import CommandNotUnderstood, InvalidInput, PlanRejected, SkySimError
from skysim.guard import check_goals
from skysim.planners.base import PlanContext, Planner
from skysim.types import Plan, SwarmState

PROGRESS_EVERY = 50
"""LLM planners are slow: a progress line on stderr every this many cases."""


def one_line(error: BaseException, limit: int = 300) -> str:
    """``error`` as one line of at most ``limit`` characters (its type when it has no text)."""
    text = " ".join(str(error).split()) or type(error).__name__
    return text[:limit]


def plan_steps(plan: Plan) -> list[tuple[np.ndarray, bool, bool]]:
    """(goals (N, 3) m, ordered, landing) of each sequential step of ``plan``: its ``steps``
    when it has them (records with ``.goals``), else the plan itself as one step."""
    steps = getattr(plan, "steps", None) or (plan,)
    return [(step.goals, bool(getattr(step, "ordered", plan.ordered)), _landing(step))
            for step in steps]


def _landing(step: object) -> bool:
    """A landing step (its ``landing``, else ``spec["action"] == "land"``)."""
    landing = getattr(step, "landing", None)
    if landing is not None:
        return bool(landing)
    spec = getattr(step, "spec", None)
    return isinstance(spec, dict) and spec.get("action") == "land"


def guarded(goals: np.ndarray, n: int, geofence: Geofence, landing: bool) -> np.ndarray:
    """`check_goals` as a run calls it; a landing step's goals may rest on the ground."""
    extra = {"landing": True} if landing else {}
    return check_goals(goals, n, geofence, **extra)


def outcome_of_plan(plan: Plan, start: np.ndarray, geofence: Geofence) -> Outcome:
    """Guard every step as a run does (`PlanRejected` propagates); "held" when no step
    moves a drone from ``start`` (N, 3) m, else "flew", with the last step's goals."""
    steps = [(guarded(goals, len(start), geofence, landing), ordered)
             for goals, ordered, landing in plan_steps(plan)]
    ordered = all(flag for _, flag in steps)
    held = all(equals_start(goals, start, flag) for goals, flag in steps)
    return Outcome("held" if held else "flew", goals=steps[-1][0], ordered=ordered,
                   steps=len(steps))


def run_case(planner: Planner, case: Case, config: Config) -> tuple[Outcome, float]:
    """Plan ``case`` with ``planner`` (home = the case's start) and guard it: the outcome
    and the latency, s.

    A `SkySimError` is a refusal; any other exception is recorded as a crash (one line).
    """
    start = start_positions(case)
    ctx = PlanContext(geofence=config.geofence, r_min=config.apf.r_min, home=start,
                      v_max=config.apf.v_max)
    began = time.perf_counter()
    try:
        plan = planner.plan(case.command, SwarmState.at_rest(start), ctx)
        latency = time.perf_counter() - began
        return outcome_of_plan(plan, start, config.geofence), latency
    except SkySimError as error:
        proper = isinstance(error, CommandNotUnderstood | PlanRejected)
        outcome = Outcome("refused", reason=one_line(error), proper_refusal=proper)
    except Exception as error:  # a planner bug must not stop the benchmark
        outcome = Outcome("refused", reason=f"{type(error).__name__}: {one_line(error)}",
                          crashed=True)
    return outcome, time.perf_counter() - began


def case_row(name: str, case: Case, outcome: Outcome, latency: float) -> dict[str, Any]:
    """The JSON row of one judged case."""
    passed, reason = judge(case, outcome)
    return {"id": case.id, "planner": name, "category": case.category,
            "command": case.command, "expect": case.expect, "outcome": outcome.kind,
            "passed": passed, "reason": reason, "latency_s": round(latency, 6)}


def run_planner(name: str, planner: Planner, cases: Sequence[Case], config: Config,
                report: Callable[[str], None] | None = None) -> list[dict[str, Any]]:
    """One row per case for the planner ``name``; ``report`` gets a line every 50 cases."""
    rows: list[dict[str, Any]] = []
    for case in cases:
        rows.append(case_row(name, case, *run_case(planner, case, config)))
        if report and len(rows) % PROGRESS_EVERY == 0:
            passed = sum(r["passed"] for r in rows)
            report(f"bench language: {name} {len(rows)}/{len(cases)} cases, {passed} passed")
    return rows


def summarise(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The report: per (planner, category) counts in first-seen order, the rows, overall."""
    totals: Counter[tuple[str, str]] = Counter()
    passes: Counter[tuple[str, str]] = Counter()
    for row in rows:
        key = (row["planner"], row["category"])
        totals[key] += 1
        passes[key] += bool(row["passed"])
    results = [{"planner": p, "category": c, "passed": passes[p, c], "total": totals[p, c]}
               for p, c in totals]
    overall: dict[str, dict[str, int]] = {}
    for r in results:
        entry = overall.setdefault(r["planner"], {"passed": 0, "total": 0})
        entry["passed"] += r["passed"]
        entry["total"] += r["total"]
    return {"results": results, "cases": list(rows), "overall": overall}


def run_language_bench(planners: Sequence[str], cases: Sequence[Case],
                       config: Config | None = None,
                       report: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Every case with every planner ("NAME" or "NAME:MODE"); see `summarise`. Planners are
    created first, so a missing key or package fails before any case runs."""
    config = config or Config()
    made = [(name, make_planner(name, config, retries=None)) for name in planners]
    rows = []
    for name, planner in made:
        slow = name.partition(":")[0] != "offline"
        rows += run_planner(name, planner, cases, config, report if slow else None)
    return summarise(rows)


def _percent(passed: int, total: int) -> str:
    return f"{100.0 * passed / total:.1f}" if total else "-"


def format_table(report: dict[str, Any], failures: bool = False) -> str:
    """Passed/total per planner and category, an overall line per planner and, with
    ``failures``, one line per failing case."""
    header = f"{'planner':<20}{'category':<14}{'passed':>8}{'total':>7}{'%':>8}"
    lines = [header, "-" * len(header)]
    for r in report["results"]:
        lines.append(f"{r['planner']:<20}{r['category']:<14}{r['passed']:>8}{r['total']:>7}"
                     f"{_percent(r['passed'], r['total']):>8}")
    lines.append("-" * len(header))
    for name, o in report["overall"].items():
        lines.append(f"{name:<20}{'overall':<14}{o['passed']:>8}{o['total']:>7}"
                     f"{_percent(o['passed'], o['total']):>8}")
    if failures:
        failed = [c for c in report["cases"] if not c["passed"]]
        lines.append(f"\nfailures ({len(failed)}):" if failed else "\nno failures")
        lines += [f"  {c['id']} [{c['planner']}] {c['command']!r}: {c['reason']}"
                  for c in failed]
    return "\n".join(lines)


def _names(text: str, option: str) -> list[str]:
    names = [part.strip() for part in text.split(",") if part.strip()]
    if not names:
        raise InvalidInput(f"{option} needs at least one name")
    return names


def select_cases(cases: Sequence[Case], categories: str | None) -> list[Case]:
    """The cases of the comma-separated ``categories`` (all when None)."""
    if not categories:
        return list(cases)
    wanted = _names(categories, "--category")
    unknown = [c for c in wanted if c not in CATEGORIES]
    if unknown:
        raise InvalidInput(f"--category: unknown category {unknown[0]!r}; categories: "
                           f"{', '.join(CATEGORIES)}")
    chosen = [case for case in cases if case.category in wanted]
    if not chosen:
        raise InvalidInput(f"--category {categories}: no case of that category in the file")
    return chosen


def sample_cases(cases: Sequence[Case], per_category: int | None) -> list[Case]:
    """At most ``per_category`` cases of each category, evenly spread over the file (the same
    ones every time), for planners too slow for every case (a local LLM on a CPU)."""
    if not per_category:
        return list(cases)
    if per_category < 1:
        raise InvalidInput(f"--per-category must be at least 1, got {per_category}")
    by_category: dict[str, list[Case]] = {}
    for case in cases:
        by_category.setdefault(case.category, []).append(case)
    keep = set()
    for group in by_category.values():
        stride = max(1, len(group) // per_category)
        keep |= {case.id for case in group[::stride][:per_category]}
    return [case for case in cases if case.id in keep]


def build_parser(prog: str = "bench_language") -> argparse.ArgumentParser:
    """Options of ``skysim bench language``."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument("--planner", default="offline", metavar="NAME[,NAME...]",
                        help="planners to judge: offline (default), gemini, openai, local, "
                             "or NAME:MODE (local:coordinates)")
    parser.add_argument("--cases", metavar="FILE",
                        help="TOML file of [[case]] tables (default: the packaged cases)")
    parser.add_argument("--category", metavar="C[,C...]", help="only these categories")
    parser.add_argument("--per-category", type=int, metavar="K",
                        help="at most K cases per category, evenly spread (for slow planners)")
    parser.add_argument("--failures", action="store_true",
                        help="list each failing case's id, command and reason")
    add_json_option(parser)
    add_llm_options(parser)
    return parser


def main(argv: Sequence[str] | None = None, prog: str = "bench_language") -> int:
    """Run the benchmark from the command line; progress lines go to stderr."""
    args = build_parser(prog).parse_args(argv)
    config = llm_config_from_args(Config(), args).validate()
    cases = sample_cases(select_cases(load_cases(args.cases), args.category),
                         args.per_category)
    report = run_language_bench(_names(args.planner, "--planner"), cases, config, progress)
    written = emit_report(report, format_table(report, args.failures), args.json)
    if written:
        print(f"wrote {written}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
