"""``skysim replay``: metrics and figures again from a recording.mcap."""

from __future__ import annotations

import argparse
import sys

from skysim.cli.options import print_json


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``replay`` subcommand."""
    parser = commands.add_parser(
        "replay", help="metrics and figures again from a recording.mcap",
        description="Read a run's recording.mcap (also one cut short by a crash) and write "
                    "metrics.json, trajectory.csv, events.json and the figures to --out. "
                    "--verify re-flies the recorded commands on the kinematic backend from "
                    "the recorded config, seed and start positions and checks the trajectory "
                    "matches (exit 1 if not).")
    parser.add_argument("file", metavar="FILE.mcap", help="the recording")
    parser.add_argument("--out", metavar="DIR", help="report directory (default: none written)")
    parser.add_argument("--verify", action="store_true", help="re-fly and compare")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Report the recording again; with --verify, exit 1 if re-flying it differs."""
    from skysim.replay import replay, verify

    result = replay(args.file, args.out, plots=not args.no_plots)
    run, metrics = result.run, result.metrics
    say = (lambda line: print(line, file=sys.stderr)) if args.json else print
    state = "complete" if run.complete else "cut short (read up to its last complete chunk)"
    say(f"{args.file}: {run.recording.n} drones, {run.recording.ticks} ticks, "
        f"{metrics['duration_s']:.1f} s, {state} · converged {metrics['converged']}")
    if result.files:
        say(f"wrote {args.out}/{{{', '.join(p.name for p in result.files)}}}")
    code = 0
    if args.verify:
        check = verify(run)
        say(f"verify {'ok' if check.ok else 'FAILED'}: {check.message}")
        metrics = {**metrics, "verify": check.__dict__}
        code = 0 if check.ok else 1
    if args.json:
        print_json(metrics)
    return code
