"""From a spec to world points: defaults, notes, placement, orientation and warnings."""

import itertools
import json
import math

import numpy as np
import pytest

from skysim.config import Geofence
from skysim.errors import PlanRejected
from skysim.formations import shapes
from skysim.formations.layout import (
    DEFAULT_SPACING_M,
    FormationSpec,
    build_formation,
    min_spacing,
)

FENCE = Geofence()
R_MIN = 0.8


def build(shape, n, **kwargs):
    return build_formation(FormationSpec(shape, **kwargs), n, FENCE, R_MIN)


def inside(points, fence=FENCE):
    return bool(np.all(points >= np.array(fence.lower) - 1e-9)
                and np.all(points <= np.array(fence.upper) + 1e-9)
                and points[:, 2].min() >= fence.min_safe_altitude_m - 1e-9)


def test_default_circle_grows_with_n_and_says_so():
    formation = build("circle", 30)
    radius = np.hypot(formation.points[:, 0], formation.points[:, 1])
    np.testing.assert_allclose(radius, 4.79)
    assert formation.min_spacing_m >= DEFAULT_SPACING_M
    assert "assumed radius 4.79 m so neighbours are at least 1.0 m apart" in formation.notes
    assert "assumed height 2.0 m" in formation.notes
    assert "assumed centre x = 0.0 m, y = 0.0 m" in formation.notes
    np.testing.assert_allclose(formation.points[:, 2], 2.0)
    assert formation.warnings == ()


def test_small_default_circle_keeps_the_standard_radius():
    formation = build("circle", 3)
    np.testing.assert_allclose(np.linalg.norm(formation.points[:, :2], axis=1), 2.0)
    assert "assumed radius 2.0 m" in formation.notes


def test_given_size_is_never_changed_and_a_tight_circle_warns():
    formation = build("circle", 30, params={"radius": 2.0})
    np.testing.assert_allclose(np.linalg.norm(formation.points[:, :2], axis=1), 2.0)
    assert not any("radius" in note for note in formation.notes)
    assert formation.min_spacing_m == pytest.approx(2 * 2.0 * math.sin(math.pi / 30))
    assert formation.warnings == (
        "formation spacing 0.42 m is below the safety radius 0.80 m: the safety filter will "
        "keep drones apart and some may stop short of their goals",)


def test_sphere_of_radius_two_is_lifted_to_centre_two_and_a_half():
    formation = build("sphere", 30, params={"radius": 2.0})
    distances = np.linalg.norm(formation.points - [0.0, 0.0, 2.5], axis=1)
    np.testing.assert_allclose(distances, 2.0, rtol=1e-12)
    assert "assumed centre height 2.5 m so the lowest drone is at 0.5 m" in formation.notes
    assert inside(formation.points) and formation.warnings == ()


def test_given_centre_is_respected_and_not_noted():
    formation = build("circle", 8, params={"radius": 1.0}, center=(1.0, -2.0, 3.0))
    np.testing.assert_allclose(formation.points.mean(axis=0), [1.0, -2.0, 3.0], atol=1e-12)
    assert formation.notes == ()


def test_given_placement_outside_the_fence_is_kept_with_warnings():
    formation = build("circle", 8, params={"radius": 3.0}, center=(8.0, 0.0, None),
                      altitude=0.3)
    np.testing.assert_allclose(formation.points[:, 2], 0.3)
    np.testing.assert_allclose(formation.points[:, 0].max(), 11.0)
    assert any("outside the geofence" in w for w in formation.warnings)
    assert any("below the minimum safe altitude 0.5 m" in w for w in formation.warnings)


def test_too_tall_given_shape_is_lifted_to_the_floor_and_warned():
    formation = build("sphere", 50, params={"radius": 3.0})
    assert formation.points[:, 2].min() >= 0.5 - 1e-9
    assert any("cannot fit between 0.5 m and 5.0 m" in w for w in formation.warnings)


def test_based_shapes_put_their_base_at_the_altitude():
    for shape in sorted(shapes.BASED_SHAPES):
        formation = build(shape, 20, altitude=1.0)
        assert formation.points[:, 2].min() == pytest.approx(1.0)
    cube = build("cube", 8, params={"side": 2.0}, altitude=3.0)
    assert cube.points[:, 2].mean() == pytest.approx(3.0)


def test_default_tree_stands_on_the_minimum_safe_altitude():
    formation = build("tree", 10)
    np.testing.assert_allclose(formation.points[:, 2].min(), 0.5)
    np.testing.assert_allclose(formation.points[0], [0.0, 0.0, 3.5])


@pytest.mark.parametrize("shape", sorted(shapes.SHAPES))
@pytest.mark.parametrize("n", [1, 3, 10, 30, 1000])
def test_default_formations_fit_in_the_geofence(shape, n):
    params = {"polygon": {"sides": 6}, "letter": {"text": "SKY"}}.get(shape, {})
    formation = build(shape, n, params=params)
    assert inside(formation.points), formation.points
    assert not any("geofence" in w or "fit" in w for w in formation.warnings)
    if n <= 30 and shape not in ("line",):
        assert formation.min_spacing_m >= R_MIN


def test_default_size_is_capped_by_the_geofence_and_noted():
    formation = build("line", 30)
    assert "assumed spacing 0.67 m, the largest that fits in the geofence" in formation.notes
    assert any("below the safety radius" in w for w in formation.warnings)
    assert inside(formation.points)


def test_vertical_plane_faces_plus_x_with_the_first_drone_on_top():
    formation = build("circle", 8, params={"radius": 2.0}, plane="vertical")
    points = formation.points
    np.testing.assert_allclose(points[:, 0], 0.0, atol=1e-12)
    centre = [0.0, 0.0, 2.5]
    np.testing.assert_allclose(np.linalg.norm(points - centre, axis=1), 2.0)
    np.testing.assert_allclose(points[0], [0.0, 0.0, 4.5], atol=1e-12)
    side = build("triangle", 3, params={"side": 2.0}, plane="vertical", axis="y")
    np.testing.assert_allclose(side.points[:, 1], 0.0, atol=1e-12)
    assert side.points[0, 2] == side.points[:, 2].max()


def test_vertical_grid_rows_are_stacked_in_height():
    formation = build("grid", 30, params={"rows": 5, "cols": 6}, plane="vertical")
    points = formation.points
    assert len(np.unique(points[:, 2].round(9))) == 5
    assert len(np.unique(points[:, 1].round(9))) == 6
    np.testing.assert_allclose(points[:, 0], 0.0, atol=1e-12)
    assert points[:, 2].min() >= 0.5 - 1e-9


@pytest.mark.parametrize(("axis", "column"), [("x", 0), ("y", 1), ("z", 2)])
def test_line_axis_sets_its_direction(axis, column):
    points = build("line", 5, axis=axis).points
    assert np.ptp(points[:, column]) == pytest.approx(4.0)
    others = [c for c in range(3) if c != column]
    assert np.ptp(points[:, others], axis=0).max() == pytest.approx(0.0)


def test_helix_axis_lays_it_down():
    points = build("helix", 40, params={"radius": 1.0, "height": 4.0}, axis="x").points
    np.testing.assert_allclose(np.ptp(points[:, 0]), 4.0)
    np.testing.assert_allclose(np.linalg.norm(points[:, 1:] - points[:, 1:].mean(0), axis=1),
                               1.0, atol=0.05)


def test_grid_notes_for_assumed_layout_and_spare_places():
    formation = build("grid", 28, params={"rows": 5, "cols": 6})
    assert ("the 5×6 grid has 30 places for 28 drones: the first 28 are filled row by row"
            in formation.notes)
    assert "assumed a 5×6 grid (rows × columns)" in build("grid", 30).notes


def test_grid_too_small_is_rejected_with_the_shape_message():
    with pytest.raises(PlanRejected, match="a 5×6 grid has 30 places but the swarm has 40"):
        build("grid", 40, params={"rows": 5, "cols": 6})


@pytest.mark.parametrize(("spec", "message"), [
    (FormationSpec("blob"), "unknown formation 'blob'; valid: circle, line, grid"),
    (FormationSpec("circle", {"colour": "red"}), "no parameter 'colour'; valid: radius"),
    (FormationSpec("circle", {"radius": -2.0}), "radius must be positive"),
    (FormationSpec("circle", plane="diagonal"), "plane"),
    (FormationSpec("circle", axis="w"), "axis"),
    (FormationSpec("circle", plane="vertical", axis="z"), "normal must be horizontal"),
    (FormationSpec("cube", {"mode": "vertices"}), "8 corners"),
    (FormationSpec("polygon"), "a polygon needs its 'sides'"),
])
def test_bad_specs_are_rejected(spec, message):
    with pytest.raises(PlanRejected, match=message):
        build_formation(spec, 10, FENCE, R_MIN)


@pytest.mark.parametrize("n", [0, 10_001, 2.5])
def test_bad_counts_are_rejected(n):
    with pytest.raises(PlanRejected, match="drones"):
        build("circle", n)


def test_alias_cone_builds_a_tree():
    np.testing.assert_allclose(build("cone", 12).points, build("tree", 12).points)


def test_spec_to_dict_is_json():
    spec = FormationSpec("grid", {"rows": np.int64(5), "spacing": np.float64(1.5)},
                         center=(1.0, None, None), altitude=2.0)
    data = json.loads(json.dumps(spec.to_dict()))
    assert data == {"shape": "grid", "params": {"rows": 5, "spacing": 1.5},
                    "center": [1.0, None, None], "altitude": 2.0, "plane": "horizontal",
                    "axis": None}


def test_min_spacing_matches_brute_force():
    points = np.random.default_rng(3).uniform(-3, 3, size=(60, 3))
    brute = min(np.linalg.norm(a - b) for a, b in itertools.combinations(points, 2))
    assert min_spacing(points) == pytest.approx(brute)
    assert min_spacing(points[:1]) == math.inf
    assert build("sphere", 1).min_spacing_m == math.inf
