import numpy as np
import pytest
from scipy.spatial.distance import pdist

from skysim.config import Geofence, SimParams
from skysim.errors import InvalidInput
from skysim.spawn import check_drone_count, spawn_grid


@pytest.mark.parametrize("n", [1, 3, 10, 30, 441, 1000])
def test_spawn_grid_is_one_metre_apart_at_hover_height_inside_the_fence(n):
    points = spawn_grid(n)
    assert points.shape == (n, 3)
    if n > 1:
        assert pdist(points).min() == pytest.approx(1.0)
    fence = Geofence()
    assert (points >= np.array(fence.lower)).all() and (points <= np.array(fence.upper)).all()
    assert points[:, 2].min() == pytest.approx(1.0)


def test_first_layer_is_centred_on_the_origin():
    points = spawn_grid(30)
    np.testing.assert_allclose(points[:, :2].mean(axis=0), 0.0, atol=1e-12)


def test_spawn_is_deterministic_for_a_seed_and_jitter_depends_on_it():
    sim = SimParams(spawn_jitter_m=0.05)
    np.testing.assert_array_equal(spawn_grid(10, sim, seed=3), spawn_grid(10, sim, seed=3))
    assert not np.array_equal(spawn_grid(10, sim, seed=3), spawn_grid(10, sim, seed=4))
    assert np.abs(spawn_grid(10, sim, seed=3) - spawn_grid(10)).max() <= 0.05


@pytest.mark.parametrize(("n", "message"), [(0, "at least 1"), (-3, "at least 1"),
                                             (1_000_000, "exceeds the maximum"),
                                             (2.5, "whole number"), (True, "whole number")])
def test_drone_count_is_checked(n, message):
    with pytest.raises(InvalidInput, match=message):
        check_drone_count(n)


def test_a_ground_start_is_the_spawn_grid_at_z_0():
    from dataclasses import replace

    from skysim.spawn import start_positions

    hover, ground = SimParams(), SimParams(start="ground")
    np.testing.assert_array_equal(start_positions(10, hover), spawn_grid(10, hover))
    points = start_positions(10, ground)
    np.testing.assert_array_equal(points[:, :2], spawn_grid(10)[:, :2])
    assert (points[:, 2] == 0.0).all()
    jittered = start_positions(10, replace(ground, spawn_jitter_m=0.05), seed=3)
    assert (jittered[:, 2] == 0.0).all() and not np.array_equal(jittered, points)
    assert len(start_positions(441, ground)) == 441  # one full 21 x 21 layer
    with pytest.raises(InvalidInput, match="a ground start fits 441 drones"):
        start_positions(442, ground)
