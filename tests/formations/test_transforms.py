"""Relative commands on the current swarm, checked against hand-computed cases."""

import math

import numpy as np
import pytest

from skysim.formations.transforms import (
    converge,
    rotate_about_vertical,
    scale_about_centre,
    set_altitude,
    translate,
)

SQUARE = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 2.0], [-1.0, 0.0, 3.0], [0.0, -1.0, 2.0]])


def test_translate_moves_every_drone():
    np.testing.assert_allclose(translate(SQUARE, [2.0, 0.0, -0.5]),
                               SQUARE + [2.0, 0.0, -0.5])


def test_set_altitude_keeps_the_shape():
    goals = set_altitude(SQUARE, 4.0)
    np.testing.assert_allclose(goals[:, 2], [3.0, 4.0, 5.0, 4.0])
    np.testing.assert_allclose(goals[:, :2], SQUARE[:, :2])


def test_rotation_is_counter_clockwise_seen_from_above():
    goals = rotate_about_vertical(SQUARE, math.pi / 2)
    np.testing.assert_allclose(goals[0], [0.0, 1.0, 1.0], atol=1e-12)  # +X turns to +Y
    np.testing.assert_allclose(goals[1], [-1.0, 0.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(goals[:, 2], SQUARE[:, 2])


def test_rotation_about_a_given_centre():
    goals = rotate_about_vertical([[2.0, 0.0, 1.0]], math.pi, centre=[1.0, 0.0])
    np.testing.assert_allclose(goals, [[0.0, 0.0, 1.0]], atol=1e-12)
    goals = rotate_about_vertical([[2.0, 0.0, 1.0]], -math.pi / 2, centre=[1.0, 0.0, 9.0])
    np.testing.assert_allclose(goals, [[1.0, -1.0, 1.0]], atol=1e-12)


def test_scale_about_the_centroid_and_a_given_centre():
    np.testing.assert_allclose(scale_about_centre(SQUARE, 2.0),
                               2.0 * (SQUARE - [0, 0, 2]) + [0, 0, 2])
    np.testing.assert_allclose(scale_about_centre([[2.0, 2.0, 2.0]], 0.5, centre=[0, 0, 0]),
                               [[1.0, 1.0, 1.0]])
    with pytest.raises(ValueError, match="positive"):
        scale_about_centre(SQUARE, 0.0)


def test_converge_sends_everyone_to_the_point():
    np.testing.assert_allclose(converge(SQUARE, [1.0, 2.0, 3.0]), np.tile([1.0, 2.0, 3.0],
                                                                          (4, 1)))


@pytest.mark.parametrize("call", [
    lambda: translate(SQUARE, [1.0, 2.0]),
    lambda: translate(np.zeros((3, 2)), [1.0, 2.0, 3.0]),
    lambda: set_altitude(SQUARE, float("nan")),
    lambda: converge(SQUARE, [0.0, 0.0, float("inf")]),
])
def test_bad_inputs_raise_value_error(call):
    with pytest.raises(ValueError):
        call()
