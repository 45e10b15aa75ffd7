"""LLM answers are data: the coordinate parser and formation programs, property-tested."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skysim.config import Geofence
from skysim.errors import PlanRejected, SkySimError
from skysim.guard import check_goals
from skysim.planners.base import PlanContext
from skysim.planners.llm.parsing import AnswerInvalid, parse_coordinates, parse_program
from skysim.planners.llm.program import compile_program, validate_program
from skysim.types import SwarmState

FENCE = Geofence()


def test_plain_fenced_and_prose_answers_parse():
    want = [[0.0, 0.0, 1.0], [1.5, -2, 2.0]]
    for text in ("[[0.0, 0.0, 1.0], [1.5, -2, 2.0]]",
                 "```python\n[[0.0, 0.0, 1.0], [1.5, -2, 2.0]]\n```",
                 "Sure! Here are the goals:\n[[0, 0, 1], [1.5, -2, 2]]\nHope this helps."):
        np.testing.assert_allclose(parse_coordinates(text, 2), want)


@pytest.mark.parametrize("text, why", [
    ("", "empty"),
    ("I cannot do that.", "no Python list"),
    ("[[0, 0, 1], [1, 1]]", "not an .x, y, z. triple"),
    ("[[0, 0, 1]]", "exactly 2"),
    ("[[0, 0, 1], [1, 1, float('nan')]]", "literal"),
    ("[[0, 0, 1], [1, 1, 1e999]]", "not a finite"),
    ("[[0, 0, 1], [1, 1, True]]", "not a finite"),
    ("[[0, 0, 1], [1, 1, '2']]", "not a finite"),
    ("[[0, 0, __import__('os').system('true')], [1, 1, 1]]", "literal"),
    ("[[[[[[0]]]]]]", "nests"),
    ("[[0, 0, 1], [1, 1, 1]", "no Python list"),
    ("[[0, 0, 1], [1, 1, " + "9" * 5000 + "]]", "literal"),
])
def test_bad_answers_are_refused_with_a_reason(text, why):
    with pytest.raises(AnswerInvalid, match=why):
        parse_coordinates(text, 2)


@settings(max_examples=300, deadline=None)
@given(st.one_of(st.text(max_size=300),
                 st.lists(st.lists(st.one_of(st.floats(), st.integers(), st.text(max_size=3),
                                             st.booleans(), st.none()), max_size=4),
                          max_size=5).map(repr)))
def test_any_text_never_crashes_and_never_leaves_the_fence(text):
    try:
        goals = check_goals(parse_coordinates(text, 3), 3, FENCE)
    except SkySimError:
        return
    assert goals.shape == (3, 3) and np.isfinite(goals).all()
    assert (goals >= np.array(FENCE.lower)).all() and (goals <= np.array(FENCE.upper)).all()


def test_parsing_never_executes_code(tmp_path):
    marker = tmp_path / "pwned"
    payload = f"[[0,0,1],[0,0,1],[0,0,__import__('pathlib').Path({str(marker)!r}).touch()]]"
    with pytest.raises(AnswerInvalid):
        parse_coordinates(payload, 3)
    with pytest.raises(AnswerInvalid):
        parse_program('{"kind": "points", "points": ' + payload + "}")
    assert not marker.exists()


def _state(n=6):
    return SwarmState.at_rest(np.c_[np.arange(n, dtype=float), np.zeros(n), np.ones(n)])


def test_shape_program_compiles_with_the_offline_geometry():
    program = parse_program('```json\n{"kind": "shape", "shape": "circle", '
                            '"params": {"radius": 2}, "altitude": 1.5}\n```')
    goals, ordered, notes, _ = compile_program(program, _state(), PlanContext())
    assert not ordered and goals.shape == (6, 3)
    np.testing.assert_allclose(np.hypot(goals[:, 0], goals[:, 1]), 2.0)
    np.testing.assert_allclose(goals[:, 2], 1.5)
    assert any("centre" in note for note in notes)


def test_transform_and_points_programs():
    state = _state(3)
    goals, ordered, _, _ = compile_program(
        validate_program({"kind": "transform", "action": "move", "offset": [2, 0, 0]}),
        state, PlanContext())
    assert ordered
    np.testing.assert_allclose(goals, state.positions + [2, 0, 0])
    points = [[0, 0, 1], [1, 0, 1], [2, 0, 1]]
    goals, ordered, _, _ = compile_program(validate_program({"kind": "points", "points": points}),
                                           state, PlanContext())
    assert not ordered and goals.tolist() == points


@pytest.mark.parametrize("program, why", [
    ({"shape": "circle"}, "kind must be"),
    ({"kind": "shape", "shape": "dodecahedron"}, "shape"),
    ({"kind": "shape", "shape": "circle", "params": {"wobble": 2}}, "params"),
    ({"kind": "shape", "shape": "circle", "altitude": "high"}, "altitude"),
    ({"kind": "transform", "action": "teleport"}, "action"),
    ({"kind": "shape", "shape": "circle", "params": {"radius": float("inf")}}, "finite"),
])
def test_programs_off_schema_are_refused(program, why):
    with pytest.raises(AnswerInvalid, match=why):
        validate_program(program)


def test_impossible_geometry_and_wrong_counts_are_refused():
    with pytest.raises(PlanRejected, match="2 places"):
        compile_program({"kind": "shape", "shape": "grid", "params": {"rows": 1, "cols": 2}},
                        _state(6), PlanContext())
    with pytest.raises(AnswerInvalid, match="2 points for 6"):
        compile_program({"kind": "points", "points": [[0, 0, 1], [1, 0, 1]]}, _state(6),
                        PlanContext())
    with pytest.raises(AnswerInvalid, match="needs 'offset'"):
        compile_program({"kind": "transform", "action": "move"}, _state(6), PlanContext())


def test_llm_config_section_from_toml_and_flags(tmp_path):
    from skysim.cli import build_parser
    from skysim.cli.options import config_from_args
    from skysim.config import load_config
    from skysim.errors import ConfigError

    path = tmp_path / "c.toml"
    path.write_text('[llm]\nmodel = "m"\nmode = "coordinates"\nretries = 0\ntimeout_s = 5\n')
    config = load_config(path)
    assert (config.llm.model, config.llm.mode, config.llm.retries, config.llm.timeout_s) == (
        "m", "coordinates", 0, 5.0)
    args = build_parser().parse_args(["plan", "x", "--config", str(path), "--llm-mode",
                                      "program", "--llm-retries", "3", "--llm-timeout", "9",
                                      "--llm-base-url", "http://127.0.0.1:1/v1"])
    config = config_from_args(args)
    assert (config.llm.model, config.llm.mode, config.llm.retries, config.llm.timeout_s,
            config.llm.base_url) == ("m", "program", 3, 9.0, "http://127.0.0.1:1/v1")
    path.write_text('[llm]\nmode = "poetry"\n')
    with pytest.raises(ConfigError, match="llm.mode"):
        load_config(path)
