"""Training sentences of the recogniser's language model, as spoken (lower-case words).

Three sources: the paper's commands, every command of the language benchmark
(``skysim/bench/data/language_cases.toml``, numbers spelled out), and sentences composed
from the planner's tables (shapes x sizes x heights x placements, moves, turns, phases),
sampled with a fixed seed so the model is the same on every run.
"""

from __future__ import annotations

import functools
import random
import tomllib

from skysim.voice.spoken import say_integer, spell_out

PAPER_COMMANDS = (
    "Form a circle around the center at a 2m height.",
    "Form a triangle around the center.",
    "Form a circle with a radius of 2 meters.",
    "Form a sphere of radius 2 meters.",
    "Form a 5x6 grid at a height of 2 meters.",
    "Form a 3D cube.",
    "Form a christmas tree.",
    "Form a triangle at height 2m centered at zero.",
    "Form a circle of radius 3m at height 2m centered at zero.",
    "Form a 5x6 grid pattern at height 2m.",
    "All drones swap positions with the drone directly opposite to you.",
    "Form a star.",
    "All drones converge on one point.",
)
"""The commands the paper gives its swarm (`seed/skysim-paper.md`), as typed."""

_NUMBERS = [say_integer(n) for n in (*range(1, 13), 15, 20, 30, 45, 60, 90, 180)] + [
    "zero point five", "one point five", "two point five", "one and a half",
    "three point five", "zero point two five", "one point two"]
_SHAPES = ("circle", "sphere", "triangle", "square", "star", "cube", "three d cube",
           "christmas tree", "tree", "pyramid", "line", "straight line", "helix", "spiral",
           "hexagon", "pentagon", "octagon", "grid", "five by six grid", "ring", "v formation",
           "rectangle", "ellipse", "heart", "arc", "cylinder", "torus", "wedge", "column",
           "two by five grid", "three by ten grid", "vertical circle", "big circle",
           "small sphere", "regular hexagon", "five pointed star", "hollow cube")
_SIZES = ("", " of radius {n} meters", " with a radius of {n} meters", " {n} meters across",
          " with radius {n} meters", " with side {n} meters", " with spacing {n} meters",
          " {n} meters wide", " of side {n} meters", " {n} meters apart",
          " with a diameter of {n} meters", " {n} meters tall")
_HEIGHTS = ("", " at a height of {n} meters", " at height {n} meters", " at {n} meters height",
            " {n} meters high", " at an altitude of {n} meters", " at a {n} meter height")
_PLACES = ("", " centered at zero", " around the center", " at the origin",
           " in the x z plane", " in the vertical plane")
_LEADS = ("", "", "", "please ", "drones ", "all drones ", "now ", "swarm ")
_VERBS = ("form", "form", "form", "make", "create", "arrange into", "fly into", "build")
_MOVES = ("move {n} meters {d}", "move {d} {n} meters", "go {d} {n} meters",
          "fly {n} meters {d}", "shift {d} by {n} meters", "climb {n} meters",
          "descend {n} meters", "rise {n} meters", "move {d} by {n} meters",
          "rotate {n} degrees clockwise", "rotate {n} degrees counterclockwise",
          "turn {n} degrees to the left", "rotate by {n} degrees", "scale by {n}",
          "climb to {n} meters", "go up {n} meters", "move {n} centimeters {d}",
          "move {n} feet {d}", "spread out to {n} meters", "descend to {n} meters")
_DIRECTIONS = ("forward", "back", "backward", "left", "right", "up", "down", "ahead")
_PHRASES = ("take off", "land", "return home", "go home", "hold position", "stop",
            "stay where you are", "converge on one point", "all drones converge on one point",
            "gather at the center", "spread out", "come closer together",
            "swap with the drone opposite you", "mirror left and right", "shrink",
            "double the size", "make it bigger", "make it smaller", "land now", "hover",
            "take off then form a circle then land", "don't move", "do not land",
            "where are you", "cancel that")


_NOT_NOW = ("do not ", "don't ", "never ", "please do not ", "can you ", "could you ",
            "wait then ", "if you can ", "do not ", "don't ")
"""Negations, questions and conditions: the planner refuses them, so the recogniser must
not drop them ("do not land" heard as "land" would fly); one composed sentence in five
starts with one."""


def _compose(rng: random.Random, count: int) -> list[str]:
    out = []
    for _ in range(count):
        lead = rng.choice(_NOT_NOW) if rng.random() < 0.2 else ""
        if rng.random() < 0.15:
            out.append(lead + rng.choice(_PHRASES))
            continue
        if rng.random() < 0.7:
            parts = [rng.choice(_LEADS), rng.choice(_VERBS), " a ", rng.choice(_SHAPES),
                     rng.choice(_SIZES), rng.choice(_HEIGHTS), rng.choice(_PLACES)]
            text = "".join(parts)
        else:
            text = rng.choice(_LEADS) + rng.choice(_MOVES).format(
                n="{n}", d=rng.choice(_DIRECTIONS))
        while "{n}" in text:
            text = text.replace("{n}", rng.choice(_NUMBERS), 1)
        out.append(" ".join((lead + text).replace(" a eight", " an eight")
                            .replace(" a eleven", " an eleven").split()))
    return out


def benchmark_commands() -> list[str]:
    """The language benchmark's commands, as typed (``language_cases.toml``)."""
    from skysim.bench.language_cases import DEFAULT_CASES

    data = tomllib.loads(DEFAULT_CASES.read_text(encoding="utf-8"))
    return [case["command"] for case in data.get("case", [])]


@functools.cache
def training_sentences(composed: int = 4000, seed: int = 0) -> tuple[str, ...]:
    """Spoken training sentences: the paper's and the benchmark's commands (each three
    times, spelled out), the fixed phrases, and ``composed`` sampled sentences."""
    typed = [*PAPER_COMMANDS, *benchmark_commands()]
    spoken = [s for s in map(spell_out, typed) if s]
    return tuple(spoken * 3 + list(_PHRASES) * 2 + _compose(random.Random(seed), composed))
