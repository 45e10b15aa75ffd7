"""The LLM program schema speaks moving formations: validated as data, resolved and checked
exactly like an offline motion, and flown by the session."""

import json

import numpy as np
import pytest

from skysim.config import ApfParams, Config
from skysim.config.llm import LlmParams
from skysim.control.session import Session
from skysim.planners.base import PlanContext
from skysim.planners.llm.core import Completion, LlmPlanner
from skysim.planners.llm.parsing import AnswerInvalid
from skysim.planners.llm.program import decoding_schema, validate_program
from skysim.planners.timed import motion_of
from skysim.types import SwarmState

SPIN = {"kind": "motion", "motion": "spin", "rate_deg_s": 12, "duration_s": 15}


class Scripted:
    """A chat backend that answers with the given texts in turn (no network)."""

    model = "scripted"

    def __init__(self, *answers: str) -> None:
        self.answers = list(answers)
        self.asked: list[list[dict]] = []

    def complete(self, messages, n, mode):
        self.asked.append(messages)
        return Completion(self.answers.pop(0))


def _circle(radius: float = 3.0, n: int = 10) -> SwarmState:
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return SwarmState.at_rest(np.c_[radius * np.cos(angles), radius * np.sin(angles),
                                    np.full(n, 2.0)])


@pytest.mark.parametrize(("program", "why"), [
    ({**SPIN, "motion": "teleport"}, "motion"),
    ({**SPIN, "rate_deg_s": -12}, "rate_deg_s"),
    ({**SPIN, "speed": 3}, "speed"),
    ({**SPIN, "point": [1]}, "point"),
    ({**SPIN, "clockwise": "yes"}, "clockwise"),
])
def test_bad_motion_programs_are_refused(program, why):
    with pytest.raises(AnswerInvalid, match=why):
        validate_program(program)


def test_the_decoding_schema_has_a_motion_branch():
    kinds = [branch["properties"]["kind"]["const"] for branch in decoding_schema()["anyOf"]]
    assert "motion" in kinds


def test_a_motion_program_plans_reads_back_and_a_too_fast_one_goes_back_to_the_model():
    fast = json.dumps({**SPIN, "rate_deg_s": 40})
    backend = Scripted(fast, json.dumps({**SPIN, "clockwise": True}))
    planner = LlmPlanner("scripted", backend, LlmParams(retries=1))
    plan = planner.plan("spin the circle", _circle(), PlanContext(v_max=1.0))
    assert "at most" in backend.asked[1][-1]["content"]  # the refusal went back
    motion = motion_of(plan.spec)
    assert motion is not None and motion.rate_deg_s == -12.0
    assert plan.notes[0].startswith("read back: spinning at 12 deg/s clockwise for 15 s")
    assert plan.ordered


def test_the_session_flies_an_llm_motion():
    backend = Scripted(json.dumps({"kind": "shape", "shape": "circle",
                                   "params": {"radius": 3}, "altitude": 2}),
                       json.dumps({"kind": "motion", "motion": "hold", "duration_s": 3}))
    session = Session(Config(apf=ApfParams(v_max=1.0)), 6,
                      planner=LlmPlanner("scripted", backend, LlmParams(retries=0)))
    assert session.command("a circle").outcome == "converged"
    before = session.time_s
    assert session.command("hold for 3 s").outcome == "converged"
    assert session.time_s - before >= 3.0
    done = [e for e in session.recorder.recording().events if e.kind == "motion_done"]
    assert len(done) == 1 and done[0].data["motion"]["motion"] == "hold"
