"""Relative commands -> RelativeSpec: move, altitude, rotate, scale, swap, converge, hold."""

import pytest

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline import RelativeSpec, parse, parse_command

FT = 0.3048


def relative(text: str) -> RelativeSpec:
    spec = parse_command(text)
    assert isinstance(spec, RelativeSpec), spec
    return spec


MOVES = [
    ("move 2 m forward", (2, 0, 0)),
    ("move forward by 2 meters", (2, 0, 0)),
    ("Move forward 2m", (2, 0, 0)),
    ("fly two metres ahead", (2, 0, 0)),
    ("go back 1 m", (-1, 0, 0)),
    ("move backwards two metres", (-2, 0, 0)),
    ("shift 0.5 m to the left", (0, 0.5, 0)),
    ("move left by half a metre", (0, 0.5, 0)),
    ("move right 50 cm", (0, -0.5, 0)),
    ("slide 3 ft to the right", (0, -3 * FT, 0)),
    ("fly 3 feet up", (0, 0, 3 * FT)),
    ("go up 1 m", (0, 0, 1)),
    ("move down 0.5 m", (0, 0, -0.5)),
    ("move 2 m forward and 1 m left", (2, 1, 0)),
    ("move forward 2 m and left 1 m", (2, 1, 0)),
    ("move 2 m forward 1 m left", (2, 1, 0)),
    ("move 1 m forward, 1 m right and 0.5 m down", (1, -1, -0.5)),
    ("move the swarm 2 m forward", (2, 0, 0)),
    ("everyone shift 1 metre backward", (-1, 0, 0)),
    ("move -2 m forward", (-2, 0, 0)),
    ("move 2 m along x", (2, 0, 0)),
    ("shift along y by -1 m", (0, -1, 0)),
    ("move forward", (1, 0, 0)),
    ("climb 1 m", (0, 0, 1)),
    ("climb 1 m higher", (0, 0, 1)),
    ("ascend by 50 cm", (0, 0, 0.5)),
    ("descend 0.5 m", (0, 0, -0.5)),
    ("drop by 50 cm", (0, 0, -0.5)),
    ("lower the swarm by 1 m", (0, 0, -1)),
    ("rise", (0, 0, 1)),
    ("increase the altitude by 1 m", (0, 0, 1)),
    ("reduce the height by 50 cm", (0, 0, -0.5)),
]

ALTITUDES = [
    ("climb to 3 m", 3.0), ("ascend to an altitude of 4 m", 4.0), ("descend to 1 m", 1.0),
    ("move up to 3 m", 3.0), ("hover at 2.5 m", 2.5), ("fly at 3 m altitude", 3.0),
    ("change the altitude to 2 m", 2.0), ("set the height to 1.2 m", 1.2),
    ("go to a height of 150 cm", 1.5), ("drop to one metre", 1.0),
    ("rise to 3 m above the ground", 3.0), ("stay at 2 m", 2.0),
]

ROTATIONS = [
    ("rotate by 45 degrees", 45.0), ("rotate 90 degrees clockwise", -90.0),
    ("rotate the formation 90° counterclockwise", 90.0), ("rotate 90 anticlockwise", 90.0),
    ("rotate 30 degrees counter-clockwise", 30.0), ("turn 30 degrees to the right", -30.0),
    ("turn 30 degrees left", 30.0), ("spin pi/2 radians", 90.0),
    ("rotate a quarter turn", 90.0), ("rotate a half turn clockwise", -180.0),
    ("do a quarter turn clockwise", -90.0), ("turn around", 180.0), ("turn left", 90.0),
    ("turn right", -90.0), ("rotate the circle by -90 degrees", -90.0),
    ("spin the grid 1 rad", 57.29577951308232), ("rotate 15 deg cw", -15.0),
    ("rotate 15 deg ccw", 15.0), ("yaw the formation by sixty degrees", 60.0),
]

SCALES = [
    ("scale by 2", 2.0), ("scale the formation by a factor of 0.5", 0.5),
    ("make it twice as big", 2.0), ("make the circle bigger", 1.5),
    ("make the grid smaller", 1 / 1.5), ("shrink by 50%", 0.5), ("expand by 50%", 1.5),
    ("expand by 20%", 1.2), ("shrink by 20 percent", 0.8), ("scale to half", 0.5),
    ("shrink to half its size", 0.5), ("make it half the size", 0.5),
    ("double the size", 2.0), ("double the formation", 2.0), ("halve the formation", 0.5),
    ("triple the size", 3.0), ("grow the swarm 3 times", 3.0),
    ("make the formation 3 times smaller", 1 / 3), ("shrink by a factor of 2", 0.5),
    ("scale by 150%", 1.5), ("scale to 50%", 0.5), ("spread out", 1.5),
    ("scale up by 2", 2.0), ("scale down by 2", 0.5), ("expand by half", 1.5),
    ("enlarge the star by a factor of 1.2", 1.2),
]

SWAPS = [
    "All drones swap positions with the drone directly opposite to you.",
    "swap with the drone directly opposite", "switch places with the opposite drone",
    "swap positions", "trade places with the drone across from you",
    "every drone exchange positions with the one opposite",
    "drones change places with the drone on the opposite side",
]

CONVERGES = [
    ("converge on to a single point", None),
    ("commanding all of the swarm to converge on to a single point", None),
    ("everyone converge to one point", None), ("come together", None),
    ("gather together", None), ("all drones fly to the same point", None),
    ("converge on (1, 2, 3)", (1.0, 2.0, 3.0)), ("converge at x=1 y=1 z=2", (1.0, 1.0, 2.0)),
    ("gather at the origin", (0.0, 0.0, None)), ("all drones meet at the center", (0.0, 0.0, None)),
    ("converge on 1, 2, 2", (1.0, 2.0, 2.0)), ("cluster at (0.5, -0.5)", (0.5, -0.5, None)),
]

HOLDS = ["hold position", "stop", "stay where you are", "freeze", "hover in place",
         "halt and hold position", "Hold!", "stay put", "hover", "keep your positions"]


@pytest.mark.parametrize(("text", "offset"), MOVES)
def test_moves(text, offset):
    spec = relative(text)
    assert spec.action == "move"
    assert spec.offset == pytest.approx(offset)


@pytest.mark.parametrize(("text", "altitude"), ALTITUDES)
def test_altitude_changes(text, altitude):
    spec = relative(text)
    assert (spec.action, spec.altitude) == ("altitude", pytest.approx(altitude))


@pytest.mark.parametrize(("text", "angle"), ROTATIONS)
def test_rotations(text, angle):
    spec = relative(text)
    assert spec.action == "rotate"
    assert spec.angle_deg == pytest.approx(angle)


def test_rotation_about_the_origin_keeps_the_pivot():
    assert relative("rotate 45 degrees about the origin").point == (0.0, 0.0, None)
    assert relative("rotate 45 degrees").point is None


@pytest.mark.parametrize(("text", "factor"), SCALES)
def test_scaling(text, factor):
    spec = relative(text)
    assert spec.action == "scale"
    assert spec.factor == pytest.approx(factor)


@pytest.mark.parametrize("text", SWAPS)
def test_swaps(text):
    assert relative(text).action == "swap"


@pytest.mark.parametrize(("text", "point"), CONVERGES)
def test_converge(text, point):
    spec = relative(text)
    assert (spec.action, spec.point) == ("converge", point)


@pytest.mark.parametrize("text", HOLDS)
def test_hold(text):
    assert relative(text).action == "hold"


@pytest.mark.parametrize(("text", "point"), [
    ("move the formation to (1, 2, 3)", (1.0, 2.0, 3.0)), ("move to x=2 y=3", (2.0, 3.0, None)),
    ("fly to 1, 2", (1.0, 2.0, None)),
])
def test_move_to(text, point):
    spec = relative(text)
    assert (spec.action, spec.point) == ("move_to", point)


def test_many_relative_phrasings_are_covered():
    total = (len(MOVES) + len(ALTITUDES) + len(ROTATIONS) + len(SCALES) + len(SWAPS)
             + len(CONVERGES) + len(HOLDS))
    assert total >= 100


def test_shape_named_with_the_is_the_current_formation():
    assert relative("rotate the circle by 90 degrees").action == "rotate"
    assert relative("shift the grid left by 1 m").offset == pytest.approx((0, 1, 0))


@pytest.mark.parametrize(("text", "note"), [
    ("move forward", "no distance given"),
    ("rotate by 45 degrees", "counter-clockwise"),
    ("converge on to a single point", "centroid"),
    ("swap positions", "directly opposite"),
    ("spread out", "no amount given"),
])
def test_relative_notes(text, note):
    assert any(note in n for n in parse(text).notes)


@pytest.mark.parametrize(("text", "message"), [
    ("move 2 m", "which way"), ("go away", "which way"), ("rotate the formation", "how much"),
    ("turn off the lights", "how much"), ("resize the formation", "how much"),
    ("shrink by 2 m", "but not of what"), ("shrink by 150%", "positive"),
    ("expand and shrink", "both grow and shrink"),
    ("rotate 90 degrees clockwise and counterclockwise", "both clockwise"),
    ("climb to -3 m", "positive"),
])
def test_unclear_relative_commands_are_refused(text, message):
    with pytest.raises(CommandNotUnderstood, match=message):
        parse_command(text)


def test_relative_spec_to_dict():
    assert relative("move 2 m forward").to_dict() == {
        "kind": "relative", "action": "move", "offset_m": [2.0, 0.0, 0.0]}
    assert relative("swap positions").to_dict() == {"kind": "relative", "action": "swap"}
