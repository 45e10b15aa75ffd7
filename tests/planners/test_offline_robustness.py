"""The offline planner on odd, hostile and chained input: refuse cleanly, never crash."""

import contextlib
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skysim.errors import CommandNotUnderstood, SkySimError
from skysim.formations.layout import FormationSpec
from skysim.planners import PlanContext
from skysim.planners.offline import OfflinePlanner, parse_command
from skysim.types import SwarmState

WORDS = ["form", "a", "circle", "grid", "5x6", "radius", "of", "2", "m", "at", "height",
         "move", "forward", "left", "rotate", "90", "degrees", "swap", "opposite", "(",
         ")", ",", "-1", "half", "twenty", "by", "rows", "columns", "star", "points", "cm",
         "converge", "the", "and", "clockwise", "tall", "across", "x", "=", "%"]


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=200))
def test_arbitrary_text_parses_or_is_refused(text):
    try:
        parse_command(text)
    except CommandNotUnderstood as error:
        assert "\n" not in str(error)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(WORDS), max_size=14))
def test_word_salad_plans_or_raises_skysim_errors(words):
    state = SwarmState.at_rest(np.column_stack([np.arange(6.0), np.zeros(6), np.ones(6)]))
    try:
        plan = OfflinePlanner().plan(" ".join(words), state, PlanContext())
    except SkySimError:
        return
    assert plan.goals.shape == (6, 3)
    assert np.isfinite(plan.goals).all()


@pytest.mark.parametrize("text", [
    "Form a circle with a radius of 2 meters and then move up 1 m",
    "fly forward two meters then turn left", "form a grid, afterwards rotate it",
])
def test_chained_commands_are_refused(text):
    with pytest.raises(CommandNotUnderstood, match="one command at a time"):
        parse_command(text)


@pytest.mark.parametrize("text", [
    "form a 2 m by 3 m grid", "move north 2 m", "form a circle of radius 2 m facing north",
    "make a circle with the drones apart", "__import__('os').system('ls')",
    "{{7*7}}", "' OR 1=1 --", "\x00\x01\x02", "🚁🚁🚁",
])
def test_unsupported_or_hostile_commands_are_refused(text):
    with pytest.raises(CommandNotUnderstood):
        parse_command(text)


def test_text_is_data_never_code():
    with pytest.raises(CommandNotUnderstood, match='understood a circle, but not "import os"'):
        parse_command("form a circle; import os")


def test_label_between_two_numbers_goes_to_the_unlabelled_one():
    spec = parse_command("form a circle at 2 m altitude 3 m radius")
    assert isinstance(spec, FormationSpec)
    assert (spec.params, spec.altitude) == ({"radius": 3.0}, 2.0)


def test_scientific_notation():
    spec = parse_command("form a circle of radius 2e0 m")
    assert isinstance(spec, FormationSpec) and spec.params == {"radius": 2.0}


def test_pathological_repetition_is_fast():
    text = ("1 by " * 190)[:999]
    start = time.perf_counter()
    with contextlib.suppress(SkySimError):
        parse_command("grid " + text[:990])
    assert time.perf_counter() - start < 1.0
