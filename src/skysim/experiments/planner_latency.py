"""``skysim experiment latency``: the paper's Fig. 5 per planner and answer mode.

Times the Scenario A commands at each N with ``latency.measure_latency`` for every case
("offline", "local:program", "local:coordinates", "gemini:program", ...) and writes
latency.json, latency.md, latency.png (one curve per case beside the paper's) and the LLM
requests as planner_log.csv.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from skysim.bench.planner import make_planner
from skysim.config import Config
from skysim.experiments.latency import latency_markdown, measure_latency, plot_latency
from skysim.planners.llm.log import write_request_log

DEFAULT_CASES = ("offline", "local:program", "local:coordinates")


def run_latency_experiment(cases: Sequence[str], sizes: Sequence[int], out_dir: Path,
                           commands: Sequence[str] | None = None, repeats: int = 1,
                           config: Config | None = None, plots: bool = True,
                           progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """{case: rows of `measure_latency`} for each case, written to ``out_dir``."""
    from skysim.experiments.paper import SCENARIO_A

    config = config or Config()
    commands = list(commands or [text for _, text, only in SCENARIO_A if only is None])
    out_dir.mkdir(parents=True, exist_ok=True)
    series, requests = {}, []
    for case in cases:
        if progress:
            progress(f"latency: {case}, N = {', '.join(map(str, sizes))}, "
                     f"{len(commands)} commands × {repeats}")
        planner = make_planner(case, config)
        series[case] = measure_latency(planner, commands, sizes, repeats, config)
        requests.extend(getattr(planner, "request_log", None) or [])
    report = {"commands": commands, "repeats": repeats, "series": series}
    (out_dir / "latency.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    tables = [f"## {case}\n\n{latency_markdown(rows)}" for case, rows in series.items()]
    (out_dir / "latency.md").write_text("\n\n".join(tables) + "\n", encoding="utf-8")
    write_request_log(requests, out_dir)
    if plots:
        first = next(iter(series.values()))
        plot_latency(first, out_dir / "latency.png", series=series)
    return report


def handle_latency(args: argparse.Namespace, config: Config) -> int:
    """The ``experiment latency`` subcommand: --cases, --drones, --out, --repeats."""
    from skysim.cli.options import drone_count_list, print_json

    cases = [c.strip() for c in (args.cases or ",".join(DEFAULT_CASES)).split(",") if c.strip()]
    out = Path("runs/latency" if args.out == "runs/paper" else args.out)
    report = run_latency_experiment(cases, drone_count_list(args.drones, "--drones"), out,
                                    repeats=max(1, args.repeats), config=config,
                                    plots=not args.no_plots,
                                    progress=lambda line: print(line, file=sys.stderr,
                                                                  flush=True))
    if args.json:
        print_json(report)
    else:
        print(f"wrote {out}/latency.{{json,md,png}} and planner_log.csv")
    return 0
