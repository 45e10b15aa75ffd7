"""What people say, each with exact geometry: flight phases, resizing the current formation,
spacing on closed shapes, new shapes, planes, ranges, numbers, verbs, sequences."""

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from skysim.bench.language import run_language_bench
from skysim.bench.language_cases import load_cases
from skysim.errors import CommandNotUnderstood, PlanRejected
from skysim.planners import PlanContext
from skysim.planners.offline import OfflinePlanner, parse_command
from skysim.spawn import spawn_grid
from skysim.types import SwarmState

N = 10
RING = np.column_stack([3 * np.cos(2 * np.pi * np.arange(N) / N),
                        3 * np.sin(2 * np.pi * np.arange(N) / N), np.full(N, 2.0)])


def plan(text, positions=None, n=N):
    start = spawn_grid(n) if positions is None else np.asarray(positions, dtype=float)
    return OfflinePlanner().plan(text, SwarmState.at_rest(start),
                                 PlanContext(home=spawn_grid(n)))


def radii(goals):
    return np.linalg.norm(goals - goals.mean(axis=0), axis=1)


def test_land_puts_every_drone_straight_down_on_the_ground():
    result = plan("all drones, land now", RING)
    assert np.allclose(result.goals[:, :2], RING[:, :2]) and np.all(result.goals[:, 2] == 0)
    assert result.landing


def test_take_off_to_a_height_goes_straight_up():
    start = spawn_grid(N) * [1, 1, 0]
    goals = plan("take off to 1.5 m", start).goals
    assert np.allclose(goals[:, :2], start[:, :2]) and np.allclose(goals[:, 2], 1.5)


def test_return_home_goes_back_to_the_start():
    assert np.allclose(plan("return home", RING).goals, spawn_grid(N))


@pytest.mark.parametrize("text,radius", [
    ("increase the radius to 4 m", 4.0), ("make the circle 1 m wider", 3.5),
    ("shrink the radius by 1 m", 2.0), ("twice as wide", 6.0), ("halve the radius", 1.5),
    ("reduce the circle's size by a third", 2.0), ("make the circle bigger, radius 5 m", 5.0),
    ("shrink the circle to a radius of 2 m", 2.0),
])
def test_resizing_the_current_circle(text, radius):
    goals = plan(text, RING).goals
    assert np.allclose(radii(goals), radius) and np.allclose(goals[:, 2], 2.0)


def test_set_the_spacing_of_the_current_formation():
    goals = plan("set the spacing to 2 m", RING).goals
    chord = np.linalg.norm(goals - np.roll(goals, 1, axis=0), axis=1)
    assert np.allclose(chord, 2.0)


@pytest.mark.parametrize("text,n,spacing", [
    ("a circle with the drones 1.5 m apart", 12, 1.5), ("hexagon of 12 drones 1 m apart", 12,
                                                        1.0)])
def test_spacing_on_closed_shapes(text, n, spacing):
    goals = plan(text, n=n).goals
    distance, _ = cKDTree(goals).query(goals, k=2)
    assert np.allclose(distance[:, 1], spacing)


def test_a_circle_spacing_gives_the_chord_radius():
    goals = plan("form a ring and keep 2 m between neighbours", n=12).goals
    assert np.allclose(radii(goals), 2.0 / (2 * math.sin(math.pi / 12)))


@pytest.mark.parametrize("text,check", [
    ("a rectangle of 4 m by 2 m at 1 m height", lambda g: np.allclose(
        np.ptp(g, axis=0), [4, 2, 0]) and np.allclose(g[:, 2], 1)),
    ("an ellipse 6 m wide and 3 m deep", lambda g: np.isclose(np.ptp(g[:, 1]), 6, atol=0.05)
     and np.isclose(np.ptp(g[:, 0]), 3, atol=0.05)),
    ("two concentric rings of radius 2 m and 4 m", lambda g: set(np.round(radii(g), 6))
     == {2.0, 4.0}),
    ("a torus with a ring radius of 2 m and a tube radius of 0.5 m", lambda g: np.allclose(
        np.hypot(np.hypot(g[:, 0], g[:, 1]) - 2.0, g[:, 2] - g[:, 2].mean()), 0.5)),
    ("a cylinder of radius 2 m and 2 m tall", lambda g: np.allclose(
        np.hypot(g[:, 0], g[:, 1]), 2.0) and np.isclose(np.ptp(g[:, 2]), 2.0)),
])
def test_new_shapes(text, check):
    assert check(plan(text, n=12).goals)


def test_a_tetrahedron_with_vertices_only_needs_four_drones():
    goals = plan("a tetrahedron, vertices only, with 2 m edges", n=4).goals
    pairs = np.linalg.norm(goals[:, None] - goals[None], axis=2)[np.triu_indices(4, 1)]
    assert np.allclose(pairs, 2.0)
    with pytest.raises(PlanRejected, match="4 drones"):
        plan("a tetrahedron, vertices only", n=10)


def test_the_letter_h_is_drawn():
    result = plan("the letter H, standing up, facing forward", n=12)
    assert result.spec["params"]["text"] == "H" and np.ptp(result.goals[:, 0]) < 1e-9


@pytest.mark.parametrize("text,normal", [("form a circle of radius 2 m in the x-z plane", 1),
                                         ("a circle in the y-z plane", 0),
                                         ("a vertical ring facing left", 1),
                                         ("circle standing up facing forward", 0)])
def test_vertical_planes(text, normal):
    assert np.ptp(plan(text).goals[:, normal]) < 1e-9


@pytest.mark.parametrize("text,low,high", [("a helix climbing from 1 m up to 4 m", 1, 4),
                                           ("a christmas tree from 1 m up to 4 m", 1, 4),
                                           ("cone with its base at 1 m and its top at 3.5 m",
                                            1, 3.5),
                                           ("a vertical column from 1 m to 4 m", 1, 4)])
def test_height_ranges(text, low, high):
    z = plan(text).goals[:, 2]
    assert np.isclose(z.min(), low) and np.isclose(z.max(), high)


def test_a_range_on_a_flat_shape_rises_around_it_and_a_grid_is_refused():
    goals = plan("a circle of radius 2 m with heights from 1 m to 3 m").goals
    assert np.isclose(goals[:, 2].min(), 1) and np.isclose(goals[:, 2].max(), 3)
    assert np.allclose(np.hypot(goals[:, 0], goals[:, 1]), 2.0)
    with pytest.raises(CommandNotUnderstood, match="not how a grid spans them"):
        parse_command("a grid from 1 m to 3 m")


@pytest.mark.parametrize("text", ["stagger the heights from 1 m to 3 m",
                                  "spread the drones out between one and three metres high"])
def test_heights_of_the_current_formation_spread_over_a_range(text):
    goals = plan(text, RING).goals
    assert np.allclose(goals[:, :2], RING[:, :2])
    assert np.allclose(np.sort(goals[:, 2]), np.linspace(1, 3, N))


def test_between_one_and_four_is_two_numbers_not_five():
    goals = plan("spread the drones out between one and four metres high", RING).goals
    assert np.isclose(goals[:, 2].max(), 4.0)


def test_a_line_astern_runs_forward():
    goals = plan("line astern at 2 m, one metre spacing").goals
    assert np.ptp(goals[:, 1]) < 1e-9 and np.isclose(np.ptp(goals[:, 0]), 9.0)


@pytest.mark.parametrize("text,value", [
    ("climb to 2,5 m", 2.5), ("climb to two and a half metres", 2.5), ("climb to 2 1/2 m", 2.5),
    ("climb to 5 ft 6 in", 1.6764), ("climb to 60 inches", 1.524), ("climb to 3 yards", 2.7432),
])
def test_numbers_and_units(text, value):
    assert np.allclose(plan(text).goals[:, 2], value)


def test_a_dozen_and_a_hundred():
    assert plan("a circle of a dozen drones", n=12).n == 12
    assert plan("form a grid of a hundred drones", n=100).n == 100


@pytest.mark.parametrize("text,offset", [("back up 2 m", (-2, 0, 0)), ("left 2 m", (0, 2, 0)),
                                         ("go up 18 in", (0, 0, 0.4572)),
                                         ("scoot over to the right by 2 metres", (0, -2, 0))])
def test_verbs_and_bare_directions(text, offset):
    assert np.allclose(plan(text, RING).goals - RING, offset)


def test_mirror_left_to_right_and_through_the_centre():
    start = np.array([[0, 1, 2], [1, 3, 2], [2, -1, 2.0]])
    c = start.mean(axis=0)
    flipped = plan("mirror left to right", start).goals
    assert np.allclose(flipped[:, 1], 2 * c[1] - start[:, 1])
    assert np.allclose(flipped[:, [0, 2]], start[:, [0, 2]])
    opposite = plan("every drone to the point opposite it through the middle", start).goals
    assert np.allclose(opposite[:, :2], 2 * c[:2] - start[:, :2])


@pytest.mark.parametrize("text,spacing", [("a big circle", 2.0), ("a small circle", 0.85)])
def test_size_words_set_the_neighbour_spacing(text, spacing):
    goals = plan(text).goals
    chord = np.linalg.norm(np.diff(goals[np.argsort(np.arctan2(goals[:, 1], goals[:, 0]))],
                                   axis=0), axis=1)
    assert np.allclose(chord.min(), spacing, atol=0.01)


def test_a_huge_sphere_fits_the_fence():
    goals = plan("form a sphere as big as possible").goals
    assert goals[:, 2].max() <= 5.0 and goals[:, 2].min() >= 0.5 and np.ptp(goals[:, 2]) > 4


def test_a_sequence_plans_each_step_from_the_last():
    result = plan("take off to 1 m, then form a circle of radius 2 m, then land",
                  spawn_grid(N) * [1, 1, 0])
    assert [s.command for s in result.steps] == ["take off to 1 m",
                                                 "form a circle of radius 2 m", "land"]
    assert np.allclose(result.steps[0].goals[:, 2], 1.0)
    assert np.allclose(radii(result.goals), 2.0) and np.all(result.goals[:, 2] == 0)
    assert result.to_dict()["steps"][1]["ordered"] is False


def test_one_step_that_cannot_fly_refuses_the_whole_sequence():
    with pytest.raises(PlanRejected, match="step 1 \\('climb 10 m'\\)"):
        plan("climb 10 m then land")


def test_the_offline_planner_passes_the_packaged_language_benchmark():
    """A regression guard over the 298 written cases (about a second)."""
    report = run_language_bench(["offline"], load_cases())
    overall = report["overall"]["offline"]
    assert overall["passed"] >= 0.95 * overall["total"]
    for row in report["results"]:
        if row["category"] in ("negation", "condition", "question", "refusal"):
            assert row["passed"] == row["total"], row


@pytest.mark.parametrize("text,n", [
    ("3x4 grid standing up like a wall facing forward, bottom row at 1 m, 1 m spacing", 12),
    ("a cube of 8 drones with 2 m edges, its bottom face at 1 m", 8),
    ("a vertical circle of radius 2 m with the lowest drone at 1 m", 10)])
def test_the_bottom_of_a_formation_at_a_height(text, n):
    assert np.isclose(plan(text, n=n).goals[:, 2].min(), 1.0)


@pytest.mark.parametrize("text,offset", [("translate the swarm by (1, -1, 0.5) m", (1, -1, 0.5)),
                                         ("translate +x by 150 cm", (1.5, 0, 0))])
def test_offsets_written_as_vectors(text, offset):
    assert np.allclose(plan(text, RING).goals - RING, offset)


def test_a_range_written_with_z_is_a_range_not_a_point():
    goals = plan("vertical column of 4 drones from z = 1 m to z = 4 m at x = 0, y = 0",
                 n=4).goals
    assert np.allclose(sorted(goals[:, 2]), [1, 2, 3, 4]) and np.allclose(goals[:, :2], 0)


def test_every_drone_to_a_height_flattens_and_a_tall_formation_keeps_its_shape():
    start = np.array([[0, 0, 1.0], [1, 0, 1.0], [0, 1, 2.0]])
    assert np.allclose(plan("bring every drone to 3 m", start).goals[:, 2], 3.0)
    sphere = plan("form a sphere of radius 2 m").goals
    moved = plan("climb to 3 m", sphere).goals
    assert np.isclose(moved[:, 2].mean(), 3.0) and np.isclose(np.ptp(moved[:, 2]),
                                                              np.ptp(sphere[:, 2]))


def test_upright_along_an_axis_spans_that_axis_and_an_ignored_axis_word_is_refused():
    goals = plan("stand a 2 by 5 grid upright along the y axis", n=10).goals
    assert np.ptp(goals[:, 0]) < 1e-9 and np.ptp(goals[:, 1]) > 1
    with pytest.raises(CommandNotUnderstood, match="x axis"):
        parse_command("a grid along the x axis")


@pytest.mark.parametrize("text,size", [("rectangle 4 m along x and 2 m along y, at 2 m", (4, 2)),
                                       ("an oval 6 m long in x and 4 m wide in y", (6, 4)),
                                       ("a rectangle 4 m along y and 2 m along x", (2, 4))])
def test_sizes_along_named_axes(text, size):
    assert np.allclose(np.ptp(plan(text, n=12).goals, axis=0)[:2], size)


@pytest.mark.parametrize("text,low,high", [
    ("form a cone, tip at 4 m, base radius 2 m at 1 m", 1, 4),
    ("square pyramid: base 2 m on a side at 1 m, apex at 3 m", 1, 3)])
def test_a_tip_and_a_base_height(text, low, high):
    z = plan(text).goals[:, 2]
    assert np.isclose(z.min(), low) and np.isclose(z.max(), high)
