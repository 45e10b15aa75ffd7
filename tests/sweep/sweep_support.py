"""Shared sweep helpers: small sweep files whose episodes take a fraction of a second."""

from pathlib import Path

CIRCLE = "Form a circle of radius 2 m at height 2 m"
SWAP = "All drones swap positions with the drone directly opposite to you."

SMALL = f"""
name = "small"
commands = ["{CIRCLE}", "{SWAP}"]
drones = [4]
filters = ["apf", "cbf"]
seeds = [0, 1]
[config]
sim = {{ spawn_jitter_m = 0.1 }}
"""
"""8 episodes; the jitter makes the seeds differ."""


def write_sweep(folder: Path, text: str, name: str = "sweep.toml") -> Path:
    """Write a sweep file and return its path."""
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path
