"""Nothing is flown that was not fully understood: a generated corpus of forbidding,
conditional and questioning commands never moves a drone, and an unknown meaningful word
appended to any understood command is either used or refused."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skysim.errors import CommandNotUnderstood, NotFlown, SkySimError
from skysim.planners import PlanContext
from skysim.planners.offline import OfflinePlanner, parse_command
from skysim.spawn import spawn_grid
from skysim.types import SwarmState

ACTIONS = [
    "climb 1 m", "fly left", "move 2 m forward", "swap positions with the drone opposite",
    "form a circle of radius 2 m", "land", "take off", "rotate 90 degrees", "go up",
    "form a 2x5 grid", "descend to 1 m", "spread out", "converge on one point",
    "make a star", "move back 3 feet", "turn clockwise", "go home", "mirror left to right",
]
NEGATIONS = ["don't {a}", "do not {a}", "never {a}", "you must not {a}", "please don't {a}",
             "no, {a}", "we don't want you to {a}", "I do not want you to {a}",
             "dont {a}", "you shouldn't {a}", "avoid having to {a}", "{a}? no",
             "you can't {a}", "don't ever {a}", "not now: {a}"]
CONDITIONS = ["if it gets windy, {a}", "{a} if the battery is low", "unless I say so, {a}",
              "when I clap, {a}", "{a} when ready", "wait for my signal and {a}",
              "{a} until I say stop", "after 5 seconds {a}", "as soon as you can, {a}",
              "{a} in case of rain", "maybe {a}", "perhaps {a}", "{a} later",
              "before landing, {a}", "once you hear me, {a}"]
QUESTIONS = ["can you {a}?", "could you {a}?", "should I tell you to {a}?",
             "what happens if you {a}?", "why would you {a}?", "are you able to {a}?",
             "do you {a}?", "how would you {a}?", "is it safe to {a}?", "will you {a}?"]
FILLERS = ["", "please ", "guys, ", "okay drones, "]
PLAIN_QUESTIONS = ["where are you?", "are you ready?", "how high are you", "is everyone ok?",
                   "what is your altitude?", "where is drone 3?", "are you all there",
                   "how many drones are flying?", "which drone is lowest?"]


def _corpus() -> list[str]:
    out = []
    for form, action, filler in itertools.product(NEGATIONS + CONDITIONS, ACTIONS, FILLERS[:2]):
        out.append(filler + form.format(a=action))
    for form, action in itertools.product(QUESTIONS, ACTIONS):
        if not form.startswith(("can you", "could you", "will you")):
            out.append(form.format(a=action))
    return out + PLAIN_QUESTIONS


CORPUS = _corpus()


def test_the_corpus_is_large_enough():
    assert len(CORPUS) >= 500


def _state() -> SwarmState:
    return SwarmState.at_rest(spawn_grid(10))


def test_no_forbidding_conditional_or_questioning_command_moves_a_drone():
    planner, state, ctx = OfflinePlanner(), _state(), PlanContext(home=spawn_grid(10))
    moved = []
    for text in CORPUS:
        try:
            plan = planner.plan(text, state, ctx)
        except SkySimError:
            continue
        if not np.allclose(plan.goals, state.positions):
            moved.append(text)
    assert moved == []


@pytest.mark.parametrize("text", ["Don't climb 1 m", "Never fly left",
                                  "You must not swap positions with the drone opposite",
                                  "If it gets windy, land", "Where are you?"])
def test_the_issue_examples_are_refused_and_say_why(text):
    with pytest.raises(NotFlown) as caught:
        parse_command(text)
    assert "\n" not in str(caught.value)


def test_a_question_is_answered_from_the_state():
    with pytest.raises(NotFlown, match=r"10 drones centred at \(-0.20, -0.20, 1.00\) m"):
        OfflinePlanner().plan("where are you?", _state(), PlanContext())


@pytest.mark.parametrize("text", ["can you form a circle of radius 2 m?",
                                  "could you please land", "will you take off to 1.5 m?"])
def test_a_polite_request_is_an_order(text):
    OfflinePlanner().plan(text, _state(), PlanContext())


def test_switch_means_swap_only_with_places_or_positions():
    with pytest.raises(CommandNotUnderstood, match='"switch"'):
        parse_command("Switch to hover mode")
    assert parse_command("switch places with the drone opposite").action == "swap"


@pytest.mark.parametrize("text", ["stop climbing", "cancel the landing", "abort"])
def test_halting_orders_hold_position(text):
    state = _state()
    plan = OfflinePlanner().plan(text, state, PlanContext())
    assert np.allclose(plan.goals, state.positions)


UNDERSTOOD = [
    "form a circle of radius 2 m at 2 m height", "form a 2x5 grid", "move 2 m forward",
    "rotate 90 degrees clockwise", "climb to 3 m", "swap with the drone opposite",
    "form a sphere 3 m across", "make a star with 5 points", "land", "take off to 1.5 m",
    "form a line 6 m long", "spread out", "form a triangle at height 2m centered at zero",
    "shrink by 50%", "form a pyramid", "move 1 m left and 0.5 m up",
]
MEANINGFUL = ["slowly", "north", "diagonally", "upside", "twice", "hollow", "wobbly",
              "continuously", "sideways", "7", "3 m", "40 degrees", "inverted", "x", "big",
              "zigzag", "except", "tree", "quickly", "backwards", "drone 3", "nan"]


@settings(max_examples=400, deadline=None)
@given(st.sampled_from(UNDERSTOOD), st.sampled_from(MEANINGFUL), st.booleans())
def test_an_appended_meaningful_word_is_used_or_refused(command, word, front):
    """Either the word changes the plan (it was used) or the planner refuses."""
    state, ctx, planner = _state(), PlanContext(home=spawn_grid(10)), OfflinePlanner()
    base = planner.plan(command, state, ctx)
    text = f"{word} {command}" if front else f"{command} {word}"
    try:
        plan = planner.plan(text, state, ctx)
    except SkySimError:
        return
    same_goals = plan.goals.shape == base.goals.shape and np.allclose(
        np.sort(plan.goals, axis=0), np.sort(base.goals, axis=0))
    assert not same_goals or plan.spec != base.spec, f"'{word}' was silently ignored"


@pytest.mark.parametrize("text,number", [("form a circle of radius nan m", "nan"),
                                         ("move inf m forward", "inf"),
                                         ("form a circle of radius 1e308 m", "too large")])
def test_non_finite_or_absurd_numbers_are_refused(text, number):
    with pytest.raises(CommandNotUnderstood, match=number):
        parse_command(text)


@pytest.mark.parametrize("text,n,said", [("Form a 100000x100000 grid", 10, "grid"),
                                         ("Form a 5x6 grid at 2 m", 10, "30 places"),
                                         ("form a circle with 12 drones", 10, "12 drones")])
def test_slots_that_do_not_match_the_swarm_are_refused_with_the_numbers(text, n, said):
    state = SwarmState.at_rest(spawn_grid(n))
    with pytest.raises(SkySimError, match=said):
        OfflinePlanner().plan(text, state, PlanContext())


def test_every_plan_is_read_back_in_words():
    plan = OfflinePlanner().plan("Form a circle of radius 3m at height 2m centered at zero.",
                                 _state(), PlanContext())
    assert plan.notes[0].startswith("read back: a circle of radius 3 m")
    assert "10 drones centred at (0.00, 0.00, 2.00) m" in plan.notes[0]


def test_refusal_names_what_was_understood_and_what_was_not():
    with pytest.raises(CommandNotUnderstood,
                       match='understood a circle of radius 2 m, but not "wobbly"'):
        parse_command("form a wobbly circle of radius 2 m")


@pytest.mark.parametrize("text,why", [
    ("form a circle and a line", "one formation at a time"),
    ("put half the drones in a circle", "part of the swarm"),
    ("form a circle with 3 of the drones", "part of the swarm"),
    ("reduce the size by", "cut off"),
])
def test_two_formations_or_part_of_the_swarm_are_refused(text, why):
    with pytest.raises(CommandNotUnderstood, match=why):
        OfflinePlanner().plan(text, _state(), PlanContext())


def test_shape_adjectives_still_describe_one_formation():
    assert parse_command("form a square pyramid").shape == "pyramid"
    assert parse_command("line up in a grid").shape == "grid"
