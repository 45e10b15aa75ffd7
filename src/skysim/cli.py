"""The ``skysim`` command line: plan, run, experiment, bench.

Exit codes: 0 success; 1 other SkySim error; 2 bad usage or input; 3 command not
understood; 4 plan rejected (unsafe); 5 flown but not converged (``run`` only);
130 interrupted. Errors are one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from skysim.cli_llm import add_llm_options, llm_config_from_args
from skysim.config import MAX_DRONES, PLANNER_FALLBACKS, START_MODES, Config, load_config
from skysim.errors import CommandNotUnderstood, InvalidInput, PlanRejected, SkySimError

EXAMPLES = """examples:
  skysim plan "Form a circle of radius 3m at height 2m centered at zero." --drones 10 --json
  skysim run "Form a 5x6 grid at a height of 2 meters." --drones 30 --out runs/grid
  skysim run --scenario scenarios/swap.toml --drones 10 --out runs/swap
  skysim experiment paper --out runs/paper
  skysim bench control --drones 30,300,1000 --json bench.json
  skysim ros2 bridge --drones 3 --cmd-vel-frame body --out runs/dds

config: --config FILE.toml, sections [planner] [llm] [apf] [geofence] [sim] [cbf]
  [quadrotor] [ros2] (cmd_vel_frame, odom_twist_frame, odom_stale_s); see docs/config.md
"""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``skysim`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "handler"):
        parser.print_help()
        return 2
    try:
        return int(args.handler(args) or 0)
    except CommandNotUnderstood as error:
        return _fail(error, 3)
    except PlanRejected as error:
        return _fail(error, 4)
    except InvalidInput as error:
        return _fail(error, 2)
    except SkySimError as error:
        return _fail(error, 1)
    except KeyboardInterrupt:
        print("skysim: interrupted", file=sys.stderr)
        return 130


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are a single line on stderr (exit code 2)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = OneLineParser(
        prog="skysim", description="Command drone swarms in plain language, safely.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=_version())
    commands = parser.add_subparsers(title="commands", metavar="COMMAND",
                                     parser_class=OneLineParser)
    from skysim.cli_commands import add_bench, add_experiment, add_plan, add_run
    from skysim.cli_ros import add_replay, add_ros2
    from skysim.cli_web import add_serve

    for add in (add_plan, add_run, add_experiment, add_bench, add_serve, add_replay, add_ros2):
        add(commands)
    return parser


def add_swarm_options(parser: argparse.ArgumentParser, out_required: bool = False) -> None:
    """Options shared by plan and run: swarm size, start positions, planner, config."""
    parser.add_argument("--drones", "-n", type=_drone_count, metavar="N",
                        help=f"number of drones, 1..{MAX_DRONES} (default: from --positions, "
                             "the scenario, or 10)")
    parser.add_argument("--positions", metavar="JSON|FILE",
                        help="current positions: a JSON list [[x, y, z], ...] or a JSON/CSV "
                             "file; default: the spawn grid (1 m apart at 1 m height)")
    parser.add_argument("--planner", metavar="NAME",
                        help="planner: offline|auto|gemini|openai|local (default: offline); "
                             "auto = offline, then --fallback for what it does not understand")
    parser.add_argument("--fallback", choices=PLANNER_FALLBACKS,
                        help="with --planner auto: the LLM asked when the offline parser does "
                             "not understand a command ([planner] fallback)")
    parser.add_argument("--yes", action="store_true",
                        help="fly a local model's fallback plan without asking to confirm it")
    add_llm_options(parser)
    parser.add_argument("--config", metavar="FILE", help="TOML config (see docs/config.md)")
    parser.add_argument("--seed", type=int, help="random seed (default: 0)")


def add_start_option(parser: argparse.ArgumentParser) -> None:
    """``--start hover|ground``: where the spawn grid starts (``sim.start``)."""
    parser.add_argument("--start", choices=START_MODES,
                        help="start layout without --positions: hover (the spawn grid at "
                             "hover height, default) or ground (the same grid landed at "
                             "z = 0, motors off)")


def config_from_args(args: argparse.Namespace) -> Config:
    """Defaults, then --config, then individual flags."""
    config = load_config(args.config) if args.config else Config()
    if args.planner:
        config = replace(config, planner=replace(config.planner, name=args.planner))
    if getattr(args, "fallback", None):
        config = replace(config, planner=replace(config.planner, fallback=args.fallback))
    if getattr(args, "yes", False):
        config = replace(config, planner=replace(config.planner, confirm_local=False))
    for flag in ("filter", "backend", "seed"):
        value = getattr(args, flag, None)
        if value is not None:
            config = replace(config, **{flag: value})
    if getattr(args, "max_time", None) is not None:
        config = replace(config, sim=replace(config.sim, max_time_s=args.max_time))
    if getattr(args, "start", None) is not None:
        config = replace(config, sim=replace(config.sim, start=args.start))
    if getattr(args, "timeout", None) is not None:
        config = replace(config, planner=replace(config.planner, timeout_s=args.timeout))
    return llm_config_from_args(config, args).validate()


def _drone_count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    if value > MAX_DRONES:
        raise argparse.ArgumentTypeError(f"{value} exceeds the maximum of {MAX_DRONES}")
    return value


def _fail(error: Exception, code: int) -> int:
    message = " ".join(str(error).split()) or type(error).__name__
    print(f"skysim: error: {message}", file=sys.stderr)
    return code


def _version() -> str:
    from skysim import __version__

    return f"skysim {__version__}"


def print_json(data: object, path: str | None = None) -> None:
    """Write ``data`` as JSON to ``path``, or to stdout when path is None or '-'."""
    text = json.dumps(data, indent=2, allow_nan=False, default=_json_default)
    if path in (None, "-"):
        print(text)
    else:
        Path(path).write_text(text + "\n", encoding="utf-8")


def _json_default(value: object) -> object:
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


if __name__ == "__main__":
    raise SystemExit(main())
