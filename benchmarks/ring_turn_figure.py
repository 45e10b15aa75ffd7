"""Top views of the N = 1000 swap flown as a ring turn (docs/images/ring-turn.png).

python benchmarks/ring_turn_figure.py [--out PATH] [--drones N]

Each drone is coloured by the direction of its start point from the centre, so the half
turn shows as the colours trading sides; gather, turn and settle are visible as the
swarm first spreads onto its slots, then rides its square rings round.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from skysim.backends.kinematic import KinematicBackend  # noqa: E402
from skysim.bench.safety_scenarios import make_case  # noqa: E402
from skysim.config import Config  # noqa: E402
from skysim.safety.cbf import CbfFilter  # noqa: E402

SNAPSHOTS_S = (0.0, 20.0, 50.0, 80.0, 115.0)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/images/ring-turn.png", help="PNG to write")
    parser.add_argument("--drones", type=int, default=1000, help="swarm size (default 1000)")
    args = parser.parse_args()
    config = Config()
    case = make_case("swap-opposite", args.drones, config=config)
    safety, backend = CbfFilter(config), KinematicBackend(velocity_lag_s=0.0)
    state, dt = backend.reset(case.start), config.sim.dt
    hue = (np.arctan2(case.start[:, 1], case.start[:, 0]) / (2 * np.pi)) % 1.0
    figure, axes = plt.subplots(1, len(SNAPSHOTS_S), figsize=(3.2 * len(SNAPSHOTS_S), 3.6))
    tick = 0
    for ax, when in zip(axes, SNAPSHOTS_S, strict=True):
        while tick * dt < when:
            state = backend.step(safety.filter(state, case.goals, dt).velocities, dt)
            tick += 1
        home = np.linalg.norm(state.positions - case.goals, axis=1) <= config.sim.goal_tolerance_m
        ax.scatter(state.positions[:, 0], state.positions[:, 1], c=hue, cmap="hsv", s=4,
                   vmin=0, vmax=1)
        ax.set_title(f"t = {tick * dt:.0f} s · {home.mean():.0%} home", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(-10.8, 10.8)
        ax.set_ylim(-10.8, 10.8)
        ax.tick_params(labelsize=7)
    figure.suptitle(f"N = {args.drones} swap as a ring turn ({safety.route_note}); colour: "
                    "direction of the start point", fontsize=9)
    figure.tight_layout()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.out, dpi=90)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
