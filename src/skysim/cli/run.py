"""``skysim run``: plan and fly a command (or a scenario) and write a report."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from skysim.cli.options import (
    add_start_option,
    add_swarm_options,
    config_from_args,
    print_json,
    swarm_from_args,
)
from skysim.cli.voice import add_audio_options, command_or_audio, transcript_fields, voice_config
from skysim.errors import InvalidInput
from skysim.inputs import command_text
from skysim.scenario import Scenario, Step, load_scenario, slugify

if TYPE_CHECKING:
    from skysim.config import Config
    from skysim.run import RunResult


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``run`` subcommand."""
    parser = commands.add_parser(
        "run", help="plan and fly a command (or a scenario) and write a report",
        description="Fly one command, or a TOML scenario of several, on a simulated swarm "
                    "through the 20 Hz safety filter; write metrics.json, trajectory.csv, "
                    "events.json and the paper's figures to --out. Exit 5 if flown but not "
                    "converged, 3/4 if the (last) command was not understood/rejected.")
    parser.add_argument("text", metavar="TEXT", nargs="?", help="the command to fly")
    add_audio_options(parser)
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
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Fly the command or scenario, write the report, say how it went."""
    from skysim.cli.interrupts import interrupt_once
    from skysim.run import MEMORY_DRONE_TICKS, fly_and_report

    config = voice_config(config_from_args(args), args)
    spoken = None
    if args.audio is not None:
        if args.scenario:
            raise InvalidInput("give either --audio or --scenario, not both")
        args.text, spoken = command_or_audio(args, config)
    scenario = _scenario(args)
    positions, n = swarm_from_args(args, scenario.drones)
    out = Path(args.out or Path("runs") / slugify(scenario.name))
    memory = MEMORY_DRONE_TICKS if args.memory_drone_ticks is None else args.memory_drone_ticks
    if memory < 2:
        raise InvalidInput(f"--memory-drone-ticks must be at least 2, got {memory}")
    quiet = args.json
    say = (lambda line: print(line, file=sys.stderr)) if quiet else print
    if len(scenario.steps) > 1:
        say(f"flying {len(scenario.steps)} commands on {n} drones "
            f"({config.filter}, {config.backend}, {config.sim.rate_hz:g} Hz)")
    with interrupt_once():  # Ctrl-C or SIGTERM stops the flight; a second waits for the report
        result = fly_and_report(config, n, scenario.steps, out, positions=positions,
                                realtime=args.realtime, plots=not args.no_plots,
                                gif=not (args.no_gif or args.no_plots),
                                title=scenario.name if len(scenario.steps) > 1 else None,
                                progress=say if len(scenario.steps) > 1 else None,
                                heartbeat=lambda line: print(line, file=sys.stderr),
                                max_drone_ticks=memory)
        return _report(result, config, n, out, say, as_json=args.json,
                       extra=transcript_fields(spoken))


def _report(result: RunResult, config: Config, n: int, out: Path,
            say: Callable[[str], None], as_json: bool, extra: dict | None = None) -> int:
    """The summary lines of a flown run, then its exit code."""
    from skysim.control.session import describe_outcome

    metrics = result.metrics
    safety = _safety(metrics, n)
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
    if as_json:
        print_json({**metrics, **(extra or {})})
    if last.outcome in ("rejected", "failed"):
        print(f"skysim: error: {last.reason}", file=sys.stderr)
        return 4 if last.outcome == "rejected" else 3
    return 0 if all(o.outcome == "converged" for o in result.outcomes) else 5


def _safety(metrics: dict, n: int) -> str:
    safety = (f"d_min {_metres(metrics['d_min_m'], n)} · v_peak "
              f"{metrics['v_peak_mps']:.2f} m/s · collisions {metrics['collisions']}")
    if "contacts" in metrics:  # engine-detected (the quadrotor backend)
        safety += f" · contacts {metrics['contacts']['drone_drone']} (MuJoCo)"
    if metrics.get("motors_off"):  # the quadrotor backend: drones resting on the ground
        safety += f" · landed {len(metrics['motors_off'])}/{n} (motors off)"
    return safety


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
