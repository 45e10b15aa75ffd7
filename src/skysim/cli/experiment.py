"""``skysim experiment paper|latency``: reproduce the paper's experiments."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from skysim.cli.llm_options import add_llm_options, llm_config_from_args
from skysim.cli.options import drone_count_list, print_json
from skysim.config import Config


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``experiment`` subcommand."""
    parser = commands.add_parser(
        "experiment", help="reproduce the paper's experiments",
        description="paper: Scenario A (each formation at N = 3, 10, 30) and B (converge, "
                    "swap at N = 10); writes one run directory per case and summary.md with "
                    "the paper's figures beside ours.")
    parser.add_argument("name", choices=["paper", "latency"],
                        help="which experiment (latency: Fig. 5 per planner and mode)")
    parser.add_argument("--cases", metavar="LIST", help="latency: planner[:mode] list "
                        "(default offline,local:program,local:coordinates)")
    parser.add_argument("--repeats", type=int, default=1, help="latency: plans per command")
    add_llm_options(parser)
    parser.add_argument("--drones", default="3,10,30", metavar="LIST",
                        help="swarm sizes for Scenario A (default 3,10,30)")
    parser.add_argument("--out", default="runs/paper", metavar="DIR")
    parser.add_argument("--no-plots", action="store_true", help="metrics only, no figures")
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run the named experiment; exit 5 if the paper's cases did not all pass."""
    from skysim.experiments.paper import run_paper_experiment

    if args.name == "latency":
        from skysim.experiments.planner_latency import handle_latency

        return handle_latency(args, llm_config_from_args(Config(), args).validate())
    sizes = drone_count_list(args.drones, "--drones")
    report = run_paper_experiment(sizes, Path(args.out), plots=not args.no_plots,
                                  progress=lambda line: print(line, file=sys.stderr))
    if args.json:
        print_json(report)
    else:
        print(f"wrote {Path(args.out) / 'summary.md'}")
    return 0 if report["all_ok"] else 5
