"""The subcommands of ``skysim``: each adds its parser and has one handler."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from skysim.cli import add_start_option, add_swarm_options, config_from_args, print_json
from skysim.cli_llm import add_llm_options, llm_config_from_args
from skysim.config import Config
from skysim.errors import InvalidInput
from skysim.inputs import command_text
from skysim.scenario import Scenario, Step, load_scenario, slugify

DEFAULT_DRONES = 10


def add_plan(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "plan", help="turn a command into goals (no flight)",
        description="Plan a command against the current swarm and print the goals, in drone "
                    "order, after the geofence guard and the drone-to-slot assignment. "
                    "Exit 3 if not understood, 4 if rejected as unsafe; nothing is printed "
                    "on stdout then.")
    parser.add_argument("text", metavar="TEXT", help='e.g. "Form a circle of radius 2 m"')
    add_swarm_options(parser)
    add_start_option(parser)
    parser.add_argument("--timeout", type=float, metavar="S", help="planner time limit, s")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=handle_plan)


def handle_plan(args: argparse.Namespace) -> int:
    from skysim.assignment import assigned_goals
    from skysim.control.session import load_components
    from skysim.control.worker import submit_plan
    from skysim.guard import check_goals
    from skysim.planners.base import PlanContext
    from skysim.spawn import start_positions
    from skysim.types import SwarmState

    text = command_text(args.text)
    config = config_from_args(args)
    positions, n = _swarm(args, config, None)
    if positions is None:
        positions = start_positions(n, config.sim, config.geofence, config.seed)
    planner, _, _ = load_components(config)
    ctx = PlanContext(geofence=config.geofence, r_min=config.apf.r_min)
    pending = submit_plan(planner, text, SwarmState.at_rest(positions), ctx,
                          config.planner.timeout_s)
    while (plan := pending.poll()) is None:
        pending.wait(0.05)
    goals = check_goals(plan.goals, n, config.geofence, landing=plan.landing)
    if not plan.ordered:
        goals = assigned_goals(positions, goals)
    if args.json:
        print_json({**plan.to_dict(), "goals": np.round(goals, 6).tolist()})
        return 0
    print(f"planned {n} goals in {plan.latency_s * 1e3:.1f} ms ({plan.planner})")
    for line in (*plan.notes, *(f"warning: {w}" for w in plan.warnings)):
        print(f"  {line}")
    for k, step in enumerate(plan.steps[:-1], 1):
        print(f"  step {k}: {step.command}")
        _print_goals(step.goals, "slot" if not step.ordered else "drone")
    if plan.steps:
        print(f"  step {len(plan.steps)}: {plan.steps[-1].command}")
    _print_goals(goals, "drone")
    return 0


def _print_goals(goals: np.ndarray, row: str) -> None:
    for i, (x, y, z) in enumerate(goals):
        print(f"  {row} {i:>4}: x {x:8.3f}  y {y:8.3f}  z {z:7.3f}  m")


def add_run(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "run", help="plan and fly a command (or a scenario) and write a report",
        description="Fly one command, or a TOML scenario of several, on a simulated swarm "
                    "through the 20 Hz safety filter; write metrics.json, trajectory.csv, "
                    "events.json and the paper's figures to --out. Exit 5 if flown but not "
                    "converged, 3/4 if the (last) command was not understood/rejected.")
    parser.add_argument("text", metavar="TEXT", nargs="?", help="the command to fly")
    parser.add_argument("--scenario", metavar="FILE", help="TOML file of [[step]] commands")
    add_swarm_options(parser)
    add_start_option(parser)
    parser.add_argument("--filter", metavar="NAME", help="safety filter: apf (default), none")
    parser.add_argument("--backend", metavar="NAME", help="backend: kinematic (default)")
    parser.add_argument("--max-time", type=float, metavar="S",
                        help="time limit per command, simulated s (default 120)")
    parser.add_argument("--timeout", type=float, metavar="S", help="planner time limit, s")
    parser.add_argument("--realtime", action="store_true",
                        help="tick on the wall clock at 20 Hz instead of as fast as possible")
    parser.add_argument("--out", metavar="DIR", help="run directory (default: runs/<command>)")
    parser.add_argument("--no-plots", action="store_true", help="skip PNG figures and GIF")
    parser.add_argument("--no-gif", action="store_true", help="skip the animated GIF")
    parser.add_argument("--json", action="store_true", help="print metrics.json to stdout")
    parser.add_argument("--memory-drone-ticks", type=int, metavar="N",
                        help="keep every tick in memory up to N ticks x drones (default "
                             "2000000); beyond, trajectory.csv and the figures use a copy "
                             "thinned in time, metrics cover every tick")
    parser.set_defaults(handler=handle_run)


def handle_run(args: argparse.Namespace) -> int:
    from skysim.control.session import describe_outcome
    from skysim.run import MEMORY_DRONE_TICKS, fly_and_report

    scenario = _scenario(args)
    config = config_from_args(args)
    positions, n = _swarm(args, config, scenario.drones)
    out = Path(args.out or Path("runs") / slugify(scenario.name))
    memory = MEMORY_DRONE_TICKS if args.memory_drone_ticks is None else args.memory_drone_ticks
    if memory < 2:
        raise InvalidInput(f"--memory-drone-ticks must be at least 2, got {memory}")
    quiet = args.json
    say = (lambda line: print(line, file=sys.stderr)) if quiet else print
    if len(scenario.steps) > 1:
        say(f"flying {len(scenario.steps)} commands on {n} drones "
            f"({config.filter}, {config.backend}, {config.sim.rate_hz:g} Hz)")
    result = fly_and_report(config, n, scenario.steps, out, positions=positions,
                            realtime=args.realtime, plots=not args.no_plots,
                            gif=not (args.no_gif or args.no_plots),
                            title=scenario.name if len(scenario.steps) > 1 else None,
                            progress=say if len(scenario.steps) > 1 else None,
                            heartbeat=lambda line: print(line, file=sys.stderr),
                            max_drone_ticks=memory)
    metrics = result.metrics
    safety = (f"d_min {_metres(metrics['d_min_m'], n)} · v_peak "
              f"{metrics['v_peak_mps']:.2f} m/s · collisions {metrics['collisions']}")
    if "contacts" in metrics:  # engine-detected (the quadrotor backend)
        safety += f" · contacts {metrics['contacts']['drone_drone']} (MuJoCo)"
    if metrics.get("motors_off"):  # the quadrotor backend: drones resting on the ground
        safety += f" · landed {len(metrics['motors_off'])}/{n} (motors off)"
    interrupted = any(event.kind == "interrupted" for event in result.recording.events)
    last = result.outcomes[-1] if result.outcomes else None
    if interrupted or last is None:
        say(f"interrupted after {len(result.outcomes)} finished command(s) · {safety}")
        say(f"wrote {out}/{{{', '.join(p.name for p in result.files)}}}")
        print("skysim: interrupted", file=sys.stderr)
        return 130
    if last.flown:
        summary = describe_outcome(last).replace(
            " · ", f" · flying at {config.sim.rate_hz:g} Hz · ", 1)
        say(f"{summary} · {safety}")
    else:
        say(f"holding position: the last command was not flown · {safety}")
    say(f"wrote {out}/{{{', '.join(p.name for p in result.files)}}}")
    if args.json:
        print_json(metrics)
    if last.outcome in ("rejected", "failed"):
        print(f"skysim: error: {last.reason}", file=sys.stderr)
        return 4 if last.outcome == "rejected" else 3
    return 0 if all(o.outcome == "converged" for o in result.outcomes) else 5


def add_experiment(commands: argparse._SubParsersAction) -> None:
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
    parser.set_defaults(handler=handle_experiment)


def handle_experiment(args: argparse.Namespace) -> int:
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


BENCHMARKS = {
    "control": ("skysim.bench.control", "APF tick time per N against the paper's per-drone loop"),
    "safety": ("skysim.bench.safety", "filters (apf, cbf, orca, none) x scenarios x N: "
               "separation, arrival, tick time"),
    "planner": ("skysim.bench.planner", "planning latency and tokens per N, per planner and mode"),
    "sim": ("skysim.bench.sim", "real-time factor of each backend per N (quadrotor: MuJoCo)"),
    "language": ("skysim.bench.language", "commands judged geometrically per category: "
                 "fly, hold or refuse, per planner"),
}
"""``skysim bench NAME ...`` runs ``main(argv, prog)`` of the module named here."""


def add_bench(commands: argparse._SubParsersAction) -> None:
    lines = "\n".join(f"  {name:<10} {about}" for name, (_, about) in BENCHMARKS.items())
    parser = commands.add_parser(
        "bench", help="benchmarks (a table, and JSON with --json)",
        description=f"benchmarks:\n{lines}\n\nskysim bench NAME --help lists its options.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("name", choices=sorted(BENCHMARKS), help="which benchmark")
    parser.add_argument("options", nargs=argparse.REMAINDER,
                        help="options of that benchmark (e.g. --drones 30,300,1000 --json)")
    parser.set_defaults(handler=handle_bench)


def handle_bench(args: argparse.Namespace) -> int:
    import importlib

    module = importlib.import_module(BENCHMARKS[args.name][0])
    return int(module.main(args.options, prog=f"skysim bench {args.name}") or 0)


def _metres(value: float | None, n: int) -> str:
    if value is None:  # no pair, or every pair parked on the ground all along
        return "n/a (one drone)" if n == 1 else "n/a (all on the ground)"
    return f"{value:.2f} m"


def _scenario(args: argparse.Namespace) -> Scenario:
    if args.scenario and args.text:
        raise InvalidInput("give either TEXT or --scenario, not both")
    if args.scenario:
        return load_scenario(args.scenario)
    from skysim.planners.offline.sequence import split_steps

    text = command_text(args.text)
    steps = split_steps(text)
    return Scenario(text, tuple(Step(step) for step in steps) if len(steps) > 1
                    else (Step(text),))


def _swarm(args: argparse.Namespace, config, scenario_drones: int | None
           ) -> tuple[np.ndarray | None, int]:
    from skysim.inputs import parse_positions
    from skysim.spawn import check_drone_count

    positions = parse_positions(args.positions) if args.positions else None
    n = args.drones or scenario_drones or (len(positions) if positions is not None
                                           else DEFAULT_DRONES)
    n = check_drone_count(n)
    if positions is not None and len(positions) != n:
        raise InvalidInput(f"--positions holds {len(positions)} drones but --drones is {n}")
    return positions, n


def drone_count_list(text: str, flag: str) -> list[int]:
    """``--drones 3,10,30`` for the experiment commands: the benchmarks' parser
    (`skysim.bench.output.drone_counts`), its error raised as `InvalidInput` naming
    ``flag``."""
    import argparse

    from skysim.bench.output import drone_counts

    try:
        return drone_counts(text)
    except argparse.ArgumentTypeError as error:
        raise InvalidInput(f"{flag}: {error}") from None
