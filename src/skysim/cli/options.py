"""What the verbs of ``skysim`` share: the one-line-error parser, the swarm options, the
config built from them, drone counts, and JSON output. Imports no verb module."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from skysim.cli.llm_options import add_llm_options, llm_config_from_args
from skysim.config import MAX_DRONES, PLANNER_FALLBACKS, START_MODES, Config, load_config
from skysim.errors import InvalidInput

DEFAULT_DRONES = 10
"""Swarm size when neither --drones, --positions nor a scenario gives one."""


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are a single line on stderr (exit code 2)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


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


def swarm_from_args(args: argparse.Namespace, scenario_drones: int | None = None
                    ) -> tuple[np.ndarray | None, int]:
    """``--positions`` (None when not given) and the swarm size: --drones, else the
    scenario's, else as many as --positions, else `DEFAULT_DRONES`."""
    from skysim.inputs import parse_positions
    from skysim.spawn import check_drone_count

    positions = parse_positions(args.positions) if args.positions else None
    n = args.drones or scenario_drones or (len(positions) if positions is not None
                                           else DEFAULT_DRONES)
    n = check_drone_count(n)
    if positions is not None and len(positions) != n:
        raise InvalidInput(f"--positions holds {len(positions)} drones but --drones is {n}")
    return positions, n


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


def drone_count_list(text: str, flag: str) -> list[int]:
    """``--drones 3,10,30`` for the experiment commands: the benchmarks' parser
    (`skysim.bench.output.drone_counts`), its error raised as `InvalidInput` naming
    ``flag``."""
    from skysim.bench.output import drone_counts

    try:
        return drone_counts(text)
    except argparse.ArgumentTypeError as error:
        raise InvalidInput(f"{flag}: {error}") from None


def print_json(data: object, path: str | None = None) -> None:
    """Write ``data`` as JSON to ``path``, or to stdout when path is None or '-'."""
    text = json.dumps(data, indent=2, allow_nan=False, default=_json_default)
    if path in (None, "-"):
        print(text)
    else:
        Path(path).write_text(text + "\n", encoding="utf-8")


def _json_default(value: object) -> object:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")
