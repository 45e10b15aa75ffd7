"""``skysim bench NAME ...``: the benchmarks (a table, and JSON with --json)."""

from __future__ import annotations

import argparse

BENCHMARKS = {
    "control": ("skysim.bench.control", "APF tick time per N against the paper's per-drone loop"),
    "safety": ("skysim.bench.safety", "filters (apf, cbf, orca, none) x scenarios x N: "
               "separation, arrival, tick time"),
    "planner": ("skysim.bench.planner", "planning latency and tokens per N, per planner and mode"),
    "sim": ("skysim.bench.sim", "real-time factor of each backend per N (quadrotor: MuJoCo)"),
    "show": ("skysim.bench.show", "plan, validate and fly a five-scene show per N"),
    "language": ("skysim.bench.language", "commands judged geometrically per category: "
                 "fly, hold or refuse, per planner"),
    "voice": ("skysim.bench.voice", "spoken commands per voice x speed x noise: word error "
              "rate, command accuracy, latency"),
}
"""``skysim bench NAME ...`` runs ``main(argv, prog)`` of the module named here."""


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``bench`` subcommand."""
    lines = "\n".join(f"  {name:<10} {about}" for name, (_, about) in BENCHMARKS.items())
    parser = commands.add_parser(
        "bench", help="benchmarks (a table, and JSON with --json)",
        description=f"benchmarks:\n{lines}\n\nskysim bench NAME --help lists its options.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("name", choices=sorted(BENCHMARKS), help="which benchmark")
    parser.add_argument("options", nargs=argparse.REMAINDER,
                        help="options of that benchmark (e.g. --drones 30,300,1000 --json)")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run the named benchmark's ``main`` with the remaining options."""
    import importlib

    module = importlib.import_module(BENCHMARKS[args.name][0])
    return int(module.main(args.options, prog=f"skysim bench {args.name}") or 0)
