"""OfflinePlanner: registration, the paper's commands at N = 3, 10, 30, relative goals."""

import json
import math
import time

import numpy as np
import pytest

from skysim.config import Config
from skysim.errors import CommandNotUnderstood, PlanRejected
from skysim.planners import PLANNERS, PlanContext
from skysim.planners.offline import OfflinePlanner
from skysim.types import SwarmState

CTX = PlanContext()
PAPER_SHAPES = [
    "Form a circle with a radius of 2 meters.", "Form a sphere of radius 2 meters.",
    "Form a 5x6 grid at a height of 2 meters.", "Form a 3D cube.", "Form a christmas tree.",
    "Form a triangle at height 2m centered at zero.",
    "Form a circle of radius 3m at height 2m centered at zero.",
    "Form a 5x6 grid pattern at height 2m.", "Form a star",
    "Form a circle around the center at a 2m height",
]
PAPER_RELATIVE = [
    "All drones swap positions with the drone directly opposite to you.",
    "Converge on to a single point.",
]


def spawn(n: int) -> SwarmState:
    """A 1 m spawn grid at 1 m height, like the paper's start layout."""
    cols = math.ceil(math.sqrt(n))
    k = np.arange(n)
    return SwarmState.at_rest(np.column_stack([k // cols, k % cols, np.ones(n)]).astype(float))


def plan(command: str, positions) -> np.ndarray:
    result = OfflinePlanner().plan(command, SwarmState.at_rest(positions), CTX)
    assert result.ordered
    return result.goals


def test_registered_under_offline():
    planner = PLANNERS.create("offline", Config())
    assert isinstance(planner, OfflinePlanner)
    assert planner.name == "offline"
    assert "offline" in PLANNERS.names()


@pytest.mark.parametrize("n", [3, 10, 30])
@pytest.mark.parametrize("command", PAPER_SHAPES + PAPER_RELATIVE)
def test_paper_commands_give_n_goals(command, n):
    if "5x6" in command and n != 30:
        with pytest.raises(PlanRejected, match=f"30 places but the swarm has {n} drones"):
            OfflinePlanner().plan(command, spawn(n), CTX)
        return
    result = OfflinePlanner().plan(command, spawn(n), CTX)
    assert result.goals.shape == (n, 3)
    assert np.isfinite(result.goals).all()
    assert result.planner == "offline" and result.command == command
    assert result.ordered == (command in PAPER_RELATIVE)
    assert result.latency_s > 0
    json.dumps(result.to_dict())


def test_paper_circle_geometry():
    result = OfflinePlanner().plan("Form a circle of radius 3m at height 2m centered at zero.",
                                   spawn(10), CTX)
    radii = np.hypot(result.goals[:, 0], result.goals[:, 1])
    assert radii == pytest.approx(np.full(10, 3.0))
    assert result.goals[:, 2] == pytest.approx(np.full(10, 2.0))
    assert result.spec["kind"] == "shape" and result.spec["shape"] == "circle"
    assert result.spec["params"] == {"radius": 3.0}


def test_grid_at_height():
    goals = OfflinePlanner().plan("Form a 5x6 grid at a height of 2 meters.", spawn(30),
                                  CTX).goals
    assert goals[:, 2] == pytest.approx(np.full(30, 2.0))
    assert len(np.unique(goals[:, 0].round(6))) * len(np.unique(goals[:, 1].round(6))) == 30


def test_notes_come_from_parser_and_geometry():
    notes = OfflinePlanner().plan("Form a 5x6 grid", spawn(30), CTX).notes
    assert any("5 rows × 6 columns" in n for n in notes)  # parser
    assert any("assumed" in n for n in notes)  # geometry


def test_drone_count_mismatch_is_refused():
    with pytest.raises(PlanRejected, match="asks for 12 drones but the swarm has 10"):
        OfflinePlanner().plan("form a circle with 12 drones", spawn(10), CTX)
    assert OfflinePlanner().plan("form a circle with 10 drones", spawn(10), CTX).n == 10


def test_move_forward():
    goals = plan("move 2 m forward", [[0, 0, 1], [1, 0, 1]])
    assert goals == pytest.approx(np.array([[2, 0, 1], [3, 0, 1]]))


def test_move_combined_directions():
    goals = plan("move 2 m forward and 1 m left and 50 cm up", [[0, 0, 1], [1, 1, 2]])
    assert goals == pytest.approx(np.array([[2, 1, 1.5], [3, 2, 2.5]]))


def test_rotate_ccw_about_centroid():
    goals = plan("rotate 90 degrees", [[1, 0, 1], [-1, 0, 1]])
    assert goals == pytest.approx(np.array([[0, 1, 1], [0, -1, 1]]), abs=1e-12)


def test_rotate_clockwise_about_centroid():
    goals = plan("rotate a quarter turn clockwise", [[3, 2, 1], [1, 2, 2]])
    assert goals == pytest.approx(np.array([[2, 1, 1], [2, 3, 2]]), abs=1e-12)


def test_swap_on_a_circle_gives_the_antipode():
    theta = 2 * np.pi * np.arange(10) / 10
    circle = np.column_stack([2 * np.cos(theta), 2 * np.sin(theta), np.full(10, 2.0)])
    goals = plan("All drones swap positions with the drone directly opposite to you.", circle)
    expected = circle[(np.arange(10) + 5) % 10]
    assert goals == pytest.approx(expected, abs=1e-12)


def test_converge_on_centroid_and_on_a_point():
    positions = [[0, 0, 1], [2, 0, 1], [1, 3, 2]]
    assert plan("converge on to a single point", positions) == pytest.approx(
        np.tile([1, 1, 4 / 3], (3, 1)))
    assert plan("converge on (1, 2, 3)", positions) == pytest.approx(np.tile([1, 2, 3], (3, 1)))
    # the origin keeps the swarm's current mean altitude
    assert plan("gather at the origin", positions) == pytest.approx(
        np.tile([0, 0, 4 / 3], (3, 1)))


def test_converge_warns_about_the_safety_radius():
    result = OfflinePlanner().plan("converge", spawn(4), CTX)
    assert any("safety" in w for w in result.warnings)


def test_altitude_scale_hold_and_move_to():
    positions = np.array([[0.0, 0, 1], [2, 0, 3]])
    assert plan("climb to 4 m", positions) == pytest.approx(np.array([[0, 0, 3], [2, 0, 5]]))
    assert plan("scale by 2", positions) == pytest.approx(np.array([[-1, 0, 0], [3, 0, 4]]))
    assert plan("hold position", positions) == pytest.approx(positions)
    assert plan("move to (5, 5)", positions) == pytest.approx(np.array([[4, 5, 1], [6, 5, 3]]))


def test_hold_brings_a_drone_just_outside_the_fence_back_to_its_edge():
    fence = CTX.geofence
    positions = np.array([[fence.x_max + 0.02, 0.0, 1.0], [0.0, 0.0, fence.z_min - 0.01],
                          [1.0, 1.0, 2.0]])
    result = OfflinePlanner().plan("hold position", SwarmState.at_rest(positions), CTX)
    assert result.goals == pytest.approx(np.array([[fence.x_max, 0, 1], [0, 0, fence.z_min],
                                                   [1, 1, 2]]))
    assert any("hold at its edge" in note for note in result.notes)
    from skysim.guard import check_goals

    check_goals(result.goals, 3, fence)  # accepted: before, the guard refused the hold
    far = positions.copy()
    far[0, 0] = fence.x_max + 0.5  # far out: not moved, and refused as before
    goals = OfflinePlanner().plan("hold position", SwarmState.at_rest(far), CTX).goals
    assert goals[0] == pytest.approx(far[0])
    with pytest.raises(PlanRejected, match="outside the geofence"):
        check_goals(goals, 3, fence)


def test_relative_spec_in_plan():
    result = OfflinePlanner().plan("move 2 m forward", spawn(3), CTX)
    assert result.spec == {"kind": "relative", "action": "move", "offset_m": [2.0, 0.0, 0.0]}


@pytest.mark.parametrize("command", ["Form a star", "rotate 30 degrees", "swap positions"])
def test_deterministic(command):
    first = OfflinePlanner().plan(command, spawn(30), CTX)
    second = OfflinePlanner().plan(command, spawn(30), CTX)
    assert np.array_equal(first.goals, second.goals)
    assert first.notes == second.notes and first.spec == second.spec


@pytest.mark.parametrize("command", ["Form a sphere of radius 4 meters", "form a cube",
                                     "swap positions", "move 1 m up"])
def test_planning_1000_drones_is_fast(command):
    state = SwarmState.at_rest(np.random.default_rng(0).uniform(0, 5, (1000, 3)))
    start = time.perf_counter()
    result = OfflinePlanner().plan(command, state, CTX)
    assert time.perf_counter() - start < 1.0
    assert result.goals.shape == (1000, 3)


def test_10000_drones():
    result = OfflinePlanner().plan("form a sphere of radius 4.5 m", spawn(10_000), CTX)
    assert result.goals.shape == (10_000, 3)


@pytest.mark.parametrize("command", ["make me a sandwich", "", "   ", "asdf qwer",
                                     "form a dodecahedron of love", "42", "go north"])
def test_nonsense_is_refused_with_examples(command):
    with pytest.raises(CommandNotUnderstood) as error:
        OfflinePlanner().plan(command, spawn(3), CTX)
    message = str(error.value)
    assert "\n" not in message
    assert "form a circle" in message


def test_refusal_says_what_was_understood():
    with pytest.raises(CommandNotUnderstood, match="understood a size of 3 m"):
        OfflinePlanner().plan("do something 3 m", spawn(3), CTX)
    with pytest.raises(CommandNotUnderstood, match="dodecahedron"):
        OfflinePlanner().plan("form a dodecahedron", spawn(3), CTX)


def test_impossible_geometry_is_rejected():
    with pytest.raises(PlanRejected):
        OfflinePlanner().plan("Form a 5x6 grid", spawn(31), CTX)
