"""``skysim plan``: turn a command into goals and print them (no flight)."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

import numpy as np

from skysim.cli.options import (
    add_start_option,
    add_swarm_options,
    config_from_args,
    print_json,
    swarm_from_args,
)
from skysim.cli.voice import add_audio_options, command_or_audio, transcript_fields, voice_config

if TYPE_CHECKING:
    from skysim.types import Plan


def add(commands: argparse._SubParsersAction) -> None:
    """Register the ``plan`` subcommand."""
    parser = commands.add_parser(
        "plan", help="turn a command into goals (no flight)",
        description="Plan a command against the current swarm and print the goals, in drone "
                    "order, after the geofence guard and the drone-to-slot assignment. "
                    "Exit 3 if not understood, 4 if rejected as unsafe; nothing is printed "
                    "on stdout then.")
    parser.add_argument("text", metavar="TEXT", nargs="?",
                        help='e.g. "Form a circle of radius 2 m" (or --audio FILE.wav)')
    add_audio_options(parser)
    add_swarm_options(parser)
    add_start_option(parser)
    parser.add_argument("--timeout", type=float, metavar="S", help="planner time limit, s")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Plan ``args.text``, guard and assign the goals, print them (or one JSON object)."""
    from skysim.assignment import assigned_goals
    from skysim.control.session import load_components
    from skysim.control.worker import submit_plan
    from skysim.guard import check_goals
    from skysim.planners.base import PlanContext
    from skysim.spawn import start_positions
    from skysim.types import SwarmState

    config = voice_config(config_from_args(args), args)
    text, spoken = command_or_audio(args, config)
    positions, n = swarm_from_args(args)
    if positions is None:
        positions = start_positions(n, config.sim, config.geofence, config.seed)
    planner, _, _ = load_components(config)
    ctx = PlanContext(geofence=config.geofence, r_min=config.apf.r_min,
                      v_max=config.apf.v_max)
    pending = submit_plan(planner, text, SwarmState.at_rest(positions), ctx,
                          config.planner.timeout_s)
    while (plan := pending.poll()) is None:
        pending.wait(0.05)
    goals = check_goals(plan.goals, n, config.geofence, landing=plan.landing)
    if not plan.ordered:
        goals = assigned_goals(positions, goals)
    if args.json:
        print_json({**plan.to_dict(), "goals": np.round(goals, 6).tolist(),
                    **transcript_fields(spoken)})
    else:
        _print_plan(plan, goals, n)
    return 0


def _print_plan(plan: Plan, goals: np.ndarray, n: int) -> None:
    print(f"planned {n} goals in {plan.latency_s * 1e3:.1f} ms ({plan.planner})")
    for line in (*plan.notes, *(f"warning: {w}" for w in plan.warnings)):
        print(f"  {line}")
    for k, step in enumerate(plan.steps[:-1], 1):
        print(f"  step {k}: {step.command}")
        _print_goals(step.goals, "slot" if not step.ordered else "drone")
    if plan.steps:
        print(f"  step {len(plan.steps)}: {plan.steps[-1].command}")
    _print_goals(goals, "drone")


def _print_goals(goals: np.ndarray, row: str) -> None:
    for i, (x, y, z) in enumerate(goals):
        print(f"  {row} {i:>4}: x {x:8.3f}  y {y:8.3f}  z {z:7.3f}  m")
