"""``skysim show FILE.toml --out DIR``: plan, validate, export and fly a show."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from skysim.cli.options import print_json


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``show`` subcommand."""
    parser = commands.add_parser(
        "show", help="plan a show of scenes offline, validate it, export and fly it",
        description="Plan every [[scene]] of a show file through the planner, guard and "
                    "assignment; time the paths (minimum jerk within v_max and a_max) with "
                    "staggered departures and vertical detours where they would pass closer "
                    "than r_min; validate at fine time steps; fly it through the safety "
                    "filter. Writes show.json, trajectories.csv, crazyswarm2/, "
                    "validation.png and the flight's metrics.json, figures, flight.gif and "
                    "recording.mcap (docs/shows.md). Exit 5 if the show is not valid or the "
                    "flight collided.")
    parser.add_argument("file", metavar="FILE.toml", nargs="?",
                        help="show file (docs/shows.md)")
    parser.add_argument("--command", metavar="TEXT",
                        help="instead of a file: a command of several steps, one scene each "
                             "(\"form a circle, spin it for 10 s, then make a star and land\")")
    parser.add_argument("--out", metavar="DIR", help="output directory (default: runs/show-<name>)")
    parser.add_argument("--drones", "-n", type=int, metavar="N",
                        help="number of drones (default: the file's drones, else 10)")
    parser.add_argument("--backend", metavar="NAME", help="backend to fly: kinematic (default)")
    parser.add_argument("--filter", metavar="NAME", help="runtime safety filter: apf (default)")
    parser.add_argument("--planner", metavar="NAME", help="planner (default: offline)")
    parser.add_argument("--config", metavar="FILE", help="TOML config under the file's [config]")
    parser.add_argument("--seed", type=int, help="random seed (default: 0)")
    parser.add_argument("--no-fly", action="store_true", help="plan, validate, export only")
    parser.add_argument("--no-resolve", action="store_true",
                        help="keep straight synchronised paths (no staggers or detours)")
    parser.add_argument("--no-plots", action="store_true", help="skip PNG figures and GIF")
    parser.add_argument("--no-gif", action="store_true", help="skip the animated GIF")
    parser.add_argument("--json", action="store_true", help="print show.json to stdout")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run the show; 0 valid and flown clean, 5 invalid or collided."""
    from dataclasses import replace

    from skysim.config import Config, load_config
    from skysim.errors import InvalidInput
    from skysim.scenario import slugify
    from skysim.show.runner import run_show
    from skysim.show.spec import load_show, show_from_command

    base = load_config(args.config) if args.config else Config()
    if args.planner:
        base = replace(base, planner=replace(base.planner, name=args.planner))
    if args.seed is not None:
        base = replace(base, seed=args.seed)
    if (args.file is None) == (args.command is None):
        raise InvalidInput("give a show file or --command TEXT (one of them)")
    spec = load_show(args.file, base) if args.file else show_from_command(args.command,
                                                                          base=base)
    out = Path(args.out or Path("runs") / f"show-{slugify(spec.name)}")
    say = (lambda line: print(line, file=sys.stderr)) if args.json else print
    result = run_show(spec, out, n=args.drones, fly=not args.no_fly, backend=args.backend,
                      safety_filter=args.filter, plots=not args.no_plots,
                      gif=not (args.no_gif or args.no_plots), resolve=not args.no_resolve,
                      progress=say)
    report = result.report
    verdict = "valid" if result.valid else "NOT valid: " + "; ".join(report["problems"])
    closest = report["min_distance_m"]
    pair = "no pair" if closest is None else f"{closest:.3f} m"
    say(f"show {verdict} · closest pair {pair} · fastest "
        f"{report['max_speed_mps']:.2f} m/s · largest accel {report['max_accel_mps2']:.2f} "
        f"m/s² · {report['duration_s']:.1f} s")
    flight = report.get("flight")
    if flight is not None:
        say(f"flown ({flight['filter']}, {flight['backend']}): {flight['collisions']} "
            f"collisions · filter intervened on {100 * flight['intervention_fraction']:.2f} % "
            f"of drone-ticks (max {flight['max_deviation_mps']:.3f} m/s)")
    flown = " and the flight's files" if flight is not None else ""
    say(f"wrote {out}/show.json, trajectories.csv, crazyswarm2/{flown}")
    if args.json:
        print_json(report)
    collided = bool(flight and flight["collisions"])
    return 0 if result.valid and not collided else 5
