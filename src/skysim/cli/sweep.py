"""``skysim sweep``: fly the product of a sweep file's axes on a process pool or Ray."""

from __future__ import annotations

import argparse
import sys

from skysim.errors import InvalidInput


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``sweep`` subcommand."""
    parser = commands.add_parser(
        "sweep", help="fly many episodes (commands x drones x filters x ...) in parallel",
        description="Fly every combination of a sweep file's axes (commands, drones, "
                    "filters, backends, planners, seeds, [overrides]) as independent "
                    "episodes on a local process pool or Ray; write results.csv, "
                    "results.parquet, summary.md and summary.png to --out (docs/sweeps.md).")
    parser.add_argument("sweep", metavar="SWEEP.toml", help="the sweep file")
    parser.add_argument("--out", metavar="DIR", required=True, help="results directory")
    parser.add_argument("--workers", type=int, metavar="K",
                        help="processes (default: the CPU count); with --ray and no "
                             "address, the local Ray instance's CPUs")
    parser.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                        help="run each episode as a Ray task: on a local Ray instance, or "
                             "on the cluster at ADDRESS (HOST:6379 or auto)")
    parser.add_argument("--cpus-per-task", type=float, default=1.0, metavar="C",
                        help="with --ray: CPUs each episode asks for (default 1)")
    parser.add_argument("--resume", action="store_true",
                        help="skip the episodes already in DIR (after a kill or a change)")
    parser.add_argument("--episode-reports", action="store_true",
                        help="also write each episode's run directory (metrics.json, "
                             "figures) under DIR/episodes/")
    parser.add_argument("--no-plots", action="store_true", help="skip summary.png")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run the sweep; print where the results are and how many episodes failed."""
    from skysim.sweep import load_sweep, run_sweep

    if args.workers is not None and args.workers < 1:
        raise InvalidInput(f"--workers must be at least 1, got {args.workers}")
    if not args.cpus_per_task > 0:
        raise InvalidInput(f"--cpus-per-task must be positive, got {args.cpus_per_task}")
    spec = load_sweep(args.sweep)
    total = len(spec.episodes())
    where = "Ray" + (f" at {args.ray}" if args.ray else " (local)") if args.ray is not None \
        else f"{args.workers or 'all'} worker(s)"
    print(f"sweep {spec.name}: {total} episodes on {where}", file=sys.stderr)
    try:
        result = run_sweep(spec, args.out, workers=args.workers, ray_address=args.ray,
                           resume=args.resume, cpus_per_task=args.cpus_per_task,
                           episode_reports=args.episode_reports, plots=not args.no_plots,
                           progress=not args.quiet)
    except KeyboardInterrupt:
        print(f"stopped: the episodes finished are in {args.out}/journal.jsonl; the same "
              "command with --resume goes on", file=sys.stderr)
        raise
    print(f"{len(result.rows)} episodes ({result.ran} run now, {result.skipped} already "
          f"done), {result.failed} not flown · wrote {', '.join(str(p) for p in result.files)}")
    return 0
