import numpy as np
import pytest

from skysim.config import Geofence
from skysim.errors import PlanRejected
from skysim.guard import check_goals

FENCE = Geofence()


def test_accepts_goals_inside_the_fence_including_its_edges():
    goals = [[-10, -10, 0.2], [10, 10, 5.0], [0, 0, 2]]
    np.testing.assert_array_equal(check_goals(goals, 3, FENCE), np.array(goals, dtype=float))


@pytest.mark.parametrize(
    ("goal", "axis_text"),
    [([10.01, 0, 2], "x = 10.01 m > 10 m"), ([0, -12, 2], "y = -12.00 m < -10 m"),
     ([0, 0, 0.1], "z = 0.10 m < 0.2 m"), ([0, 0, 5.5], "z = 5.50 m > 5 m")],
)
def test_rejects_the_whole_plan_when_one_goal_leaves_the_fence(goal, axis_text):
    goals = [[0, 0, 2], goal]
    with pytest.raises(PlanRejected) as error:
        check_goals(goals, 2, FENCE)
    assert "1 of 2 goals are outside the geofence" in str(error.value)
    assert f"goal 1 has {axis_text}" in str(error.value)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_rejects_non_finite_goals(bad):
    with pytest.raises(PlanRejected, match="not finite"):
        check_goals([[0, 0, 2], [bad, 0, 2]], 2, FENCE)


def test_rejects_a_wrong_goal_count_and_shape():
    with pytest.raises(PlanRejected, match="2 goals for 3 drones"):
        check_goals([[0, 0, 2], [1, 0, 2]], 3, FENCE)
    with pytest.raises(PlanRejected, match="N×3"):
        check_goals([[0, 0], [1, 0]], 2, FENCE)
    with pytest.raises(PlanRejected, match="not a list"):
        check_goals([["a", "b", "c"]], 1, FENCE)


def test_a_landing_plan_may_put_goals_on_the_ground_and_only_there():
    goals = [[0, 0, 0.0], [1, 2, 1e-10], [3, 0, 2.0]]
    accepted = check_goals(goals, 3, FENCE, landing=True)
    np.testing.assert_array_equal(accepted[:, 2], [0.0, 0.0, 2.0])
    for z in (0.1, -0.01, 1e-6):  # hovering low or underground is still below the fence
        with pytest.raises(PlanRejected, match="outside the geofence"):
            check_goals([[0, 0, 0.0], [1, 0, z]], 2, FENCE, landing=True)


def test_other_plans_may_not_go_to_the_ground():
    with pytest.raises(PlanRejected, match="z = 0.00 m < 0.2 m"):
        check_goals([[0, 0, 2.0], [1, 0, 0.0]], 2, FENCE)


@pytest.mark.parametrize("goal", [[10.5, 0, 0.0], [0, -11, 0.0], [np.nan, 0, 0.0]])
def test_a_landing_plan_is_still_fenced_in_x_and_y_and_finite(goal):
    with pytest.raises(PlanRejected):
        check_goals([[0, 0, 0.0], goal], 2, FENCE, landing=True)
    with pytest.raises(PlanRejected, match="3 drones"):
        check_goals([[0, 0, 0.0]] * 2, 3, FENCE, landing=True)


def test_plan_landing_reads_the_spec_action():
    from skysim.types import Plan

    goals = np.zeros((2, 3))
    assert Plan("land", "offline", goals, ordered=True, spec={"action": "land"}).landing
    assert not Plan("take off", "offline", goals, spec={"action": "takeoff"}).landing
    assert not Plan("circle", "offline", goals).landing
