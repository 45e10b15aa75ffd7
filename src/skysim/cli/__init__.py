"""The ``skysim`` command line: plan, run, experiment, bench, serve, replay, ros2.

One module per verb, each with ``add(commands)`` and its handler(s); the options they
share are in `skysim.cli.options` (and the ``--llm-*`` flags in `skysim.cli.llm_options`).

Exit codes: 0 success; 1 other SkySim error; 2 bad usage or input; 3 command not
understood; 4 plan rejected (unsafe); 5 flown but not converged (``run``), or a show
not valid or collided (``show``);
130 interrupted. Errors are one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence

from skysim.cli import bench, experiment, listen, plan, replay, ros2, run, serve, show, sweep
from skysim.cli.options import OneLineParser
from skysim.errors import CommandNotUnderstood, InvalidInput, PlanRejected, SkySimError

__all__ = ["build_parser", "main"]

VERBS = (plan, run, listen, show, sweep, experiment, bench, serve, replay, ros2)
"""The verb modules, in the order ``skysim --help`` lists them."""

EXAMPLES = """examples:
  skysim plan "Form a circle of radius 3m at height 2m centered at zero." --drones 10 --json
  skysim run "Form a 5x6 grid at a height of 2 meters." --drones 30 --out runs/grid
  skysim run --scenario scenarios/swap.toml --drones 10 --out runs/swap
  skysim experiment paper --out runs/paper
  skysim bench control --drones 30,300,1000 --json bench.json
  skysim plan --audio command.wav --drones 10 --json
  skysim ros2 bridge --drones 3 --cmd-vel-frame body --out runs/dds

config: --config FILE.toml, sections [planner] [llm] [apf] [geofence] [sim] [cbf]
  [quadrotor] [ros2] (cmd_vel_frame, odom_twist_frame, odom_stale_s) [voice]; see docs/config.md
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
    except BrokenPipeError:
        return _reader_gone()


def _reader_gone() -> int:
    """The reader of stdout went away (``skysim plan ... | head``): stop quietly with the
    status a process killed by SIGPIPE has, as Unix tools do (stdout is pointed at
    /dev/null first, so the interpreter's final flush cannot fail again)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return 128 + signal.SIGPIPE


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = OneLineParser(
        prog="skysim", description="Command drone swarms in plain language, safely.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=_version())
    commands = parser.add_subparsers(title="commands", metavar="COMMAND",
                                     parser_class=OneLineParser)
    for verb in VERBS:
        verb.add(commands)
    return parser


def _fail(error: Exception, code: int) -> int:
    message = " ".join(str(error).split()) or type(error).__name__
    print(f"skysim: error: {message}", file=sys.stderr)
    return code


def _version() -> str:
    from skysim import __version__

    return f"skysim {__version__}"
