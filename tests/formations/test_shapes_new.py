"""Rectangle, ellipse, rings, arc, heart and letters; spacing on closed shapes."""

import math

import numpy as np
import pytest
from fitting import assert_fits_and_spaced
from scipy.integrate import quad

from skysim.config import Geofence
from skysim.errors import PlanRejected
from skysim.formations import shapes
from skysim.formations.curves import HEART_TOP, HEART_WIDTH
from skysim.formations.layout import FormationSpec, build_formation
from skysim.formations.letters import GLYPH_GAP, GLYPH_WIDTH, STROKES
from skysim.formations.primitives import min_spacing
from skysim.formations.shapes import SHAPES

FENCE = Geofence()
NEW_FLAT = ["rectangle", "ellipse", "rings", "arc", "heart", "letter"]
EXTRA = {"letter": {"text": "SKY"}}
SPACED = ["circle", "polygon", "triangle", "square", "star", "rectangle", "ellipse", "rings",
          "arc", "heart"]


def call(name, n, **params):
    extra = {"polygon": {"sides": 5}, **EXTRA}.get(name, {})
    return SHAPES[name](n, **{**extra, **params})


def gaps(points):
    """Distances from each point to the next, wrapping round: (n,) m."""
    return np.linalg.norm(points - np.roll(points, -1, axis=0), axis=1)


# -- any n ------------------------------------------------------------------------------


@pytest.mark.parametrize("name", NEW_FLAT)
def test_every_n_from_1_to_1000_gives_distinct_flat_points(name):
    for n in range(1, 1001):
        points = call(name, n)
        assert points.shape == (n, 3) and np.isfinite(points).all()
        assert np.all(points[:, 2] == 0.0)
        assert n == 1 or min_spacing(points) > 1e-6, n


@pytest.mark.parametrize("name", SPACED)
def test_every_n_from_1_to_300_takes_a_spacing(name):
    for n in range(1, 301):
        points = call(name, n, spacing=1.5)
        if n > 1:
            assert min_spacing(points) == pytest.approx(1.5, rel=1e-9), n


# -- rectangle --------------------------------------------------------------------------


def test_rectangle_corners_first_and_every_point_on_the_perimeter():
    points = shapes.rectangle(30, length=4.0, width=2.0)
    np.testing.assert_allclose(points[:4, :2], [[2, 1], [-2, 1], [-2, -1], [2, -1]])
    x, y = points[:, 0], points[:, 1]
    on_edge = np.isclose(np.abs(x), 2.0) | np.isclose(np.abs(y), 1.0)
    assert on_edge.all() and np.abs(x).max() <= 2 + 1e-12 and np.abs(y).max() <= 1 + 1e-12


@pytest.mark.parametrize(("n", "gap"), [(12, 1.0), (6, 2.0), (24, 0.5)])
def test_rectangle_spacing_is_equal_along_the_perimeter_when_n_suits_the_sides(n, gap):
    points = shapes.rectangle(n, length=4.0, width=2.0)
    angle = np.mod(np.arctan2(points[:, 1] / 1.0, points[:, 0] / 2.0), 2 * math.pi)
    ring = points[np.argsort(angle)]
    np.testing.assert_allclose(gaps(ring), gap, rtol=1e-12)  # straight steps, no corner cut


def test_rectangle_edges_get_drones_in_proportion_to_length():
    points = shapes.rectangle(20, length=6.0, width=2.0)  # 16 m perimeter
    long_edge = np.isclose(points[:, 1], 1.0) & (np.abs(points[:, 0]) < 3 - 1e-9)
    short_edge = np.isclose(points[:, 0], 3.0) & (np.abs(points[:, 1]) < 1 - 1e-9)
    assert long_edge.sum() > 2 * short_edge.sum()


def test_rectangle_few_drones_take_corners_and_defaults_are_two_to_one():
    np.testing.assert_allclose(shapes.rectangle(2)[:, :2], [[2, 1], [-2, -1]])
    np.testing.assert_allclose(shapes.rectangle(4, length=6.0)[:, :2].max(axis=0), [3.0, 1.5])
    np.testing.assert_allclose(shapes.rectangle(4, width=3.0)[:, :2].max(axis=0), [3.0, 1.5])


# -- ellipse ----------------------------------------------------------------------------


def _ellipse_arc_steps(points, a, b):
    t = np.mod(np.arctan2(points[:, 1] / b, points[:, 0] / a), 2 * math.pi)
    t = np.append(t, 2 * math.pi)
    speed = lambda u: math.hypot(a * math.sin(u), b * math.cos(u))  # noqa: E731
    return np.array([quad(speed, t[i], t[i + 1])[0] for i in range(len(t) - 1)])


@pytest.mark.parametrize("n", [1, 2, 3, 8, 13, 40, 200])
def test_ellipse_points_are_on_it_with_its_semi_axes(n):
    points = shapes.ellipse(n, width=6.0, depth=2.0)
    np.testing.assert_allclose((points[:, 0] / 1.0) ** 2 + (points[:, 1] / 3.0) ** 2, 1.0,
                               rtol=1e-12)
    np.testing.assert_allclose(points[0], [1.0, 0.0, 0.0], atol=1e-12)
    if n % 4 == 0:  # the axis ends are drones
        np.testing.assert_allclose(np.abs(points[:, 0]).max(), 1.0, rtol=1e-9)
        np.testing.assert_allclose(np.abs(points[:, 1]).max(), 3.0, rtol=1e-9)


@pytest.mark.parametrize("n", [5, 12, 40, 333])
def test_ellipse_is_evenly_spaced_by_arc_length_not_angle(n):
    steps = _ellipse_arc_steps(shapes.ellipse(n, width=6.0, depth=2.0), 1.0, 3.0)
    np.testing.assert_allclose(steps, steps.sum() / n, rtol=1e-6)
    angle = np.arctan2(*shapes.ellipse(n, width=6.0, depth=2.0)[:, [1, 0]].T)
    assert np.ptp(np.diff(np.unwrap(angle))) > 1e-3  # not equal angles


def test_ellipse_defaults_and_one_axis_given():
    np.testing.assert_allclose(np.abs(shapes.ellipse(4)[:, :2]).max(axis=0), [1.0, 2.0])
    np.testing.assert_allclose(np.abs(shapes.ellipse(4, width=8.0)[:, :2]).max(axis=0), [2, 4])
    np.testing.assert_allclose(np.abs(shapes.ellipse(4, depth=3.0)[:, :2]).max(axis=0),
                               [1.5, 3.0])


# -- rings ------------------------------------------------------------------------------


def _radii(points):
    return np.unique(np.round(np.hypot(points[:, 0], points[:, 1]), 9))[::-1]


@pytest.mark.parametrize(("params", "radii"), [
    ({"rings": 3, "radius": 3.0}, [3, 2, 1]),
    ({"rings": 3, "ring_spacing": 0.5}, [1.5, 1.0, 0.5]),
    ({"radius": 3.0, "ring_spacing": 1.0}, [3, 2, 1]),
    ({"radius": 3.5, "ring_spacing": 1.0}, [3.5, 2.5, 1.5]),
    ({"rings": 2, "radius": 3.0, "ring_spacing": 1.0}, [3, 2]),
    ({"radii": (1.0, 4.0, 2.5)}, [4, 2.5, 1]),
    ({"rings": 4}, [2, 1.5, 1, 0.5]),
])
def test_rings_radii_from_count_radius_and_spacing(params, radii):
    points = shapes.rings(60, **params)
    np.testing.assert_allclose(_radii(points), radii)


def test_rings_share_drones_by_circumference_outer_first_each_from_plus_x():
    points = shapes.rings(60, rings=3, radius=3.0)
    rho = np.hypot(points[:, 0], points[:, 1])
    assert [int(np.sum(np.isclose(rho, r))) for r in (3, 2, 1)] == [30, 20, 10]
    assert np.all(np.diff(rho) <= 1e-12)  # outer ring first
    np.testing.assert_allclose(points[0], [3.0, 0.0, 0.0])
    np.testing.assert_allclose(points[50], [1.0, 0.0, 0.0], atol=1e-12)  # third ring
    for r, k in ((3, 30), (2, 20), (1, 10)):
        ring = points[np.isclose(rho, r)]
        np.testing.assert_allclose(gaps(ring), 2 * r * math.sin(math.pi / k), rtol=1e-9)


def test_rings_default_count_grows_with_n_and_every_ring_has_a_drone():
    assert len(_radii(shapes.rings(1))) == 1
    assert len(_radii(shapes.rings(2))) == 2
    assert len(_radii(shapes.rings(30))) == 3
    assert len(_radii(shapes.rings(1000))) == 17
    assert len(_radii(shapes.rings(7, rings=7))) == 7


# -- arc --------------------------------------------------------------------------------


@pytest.mark.parametrize("angle", [30.0, 90.0, 180.0, 270.0])
def test_arc_runs_left_to_right_about_plus_x_with_equal_steps(angle):
    points = shapes.arc(9, radius=3.0, angle_deg=angle)
    np.testing.assert_allclose(np.hypot(points[:, 0], points[:, 1]), 3.0, rtol=1e-12)
    theta = np.degrees(np.arctan2(points[:, 1], points[:, 0]))
    np.testing.assert_allclose(theta[[0, -1]], [angle / 2, -angle / 2], atol=1e-9)
    np.testing.assert_allclose(np.diff(theta), -angle / 8)
    np.testing.assert_allclose(shapes.arc(1, radius=3.0, angle_deg=angle), [[3.0, 0, 0]])


def test_arc_spacing_sets_the_chord_between_neighbours():
    points = shapes.arc(10, angle_deg=120.0, spacing=1.2)
    np.testing.assert_allclose(gaps(points)[:-1], 1.2, rtol=1e-9)


# -- heart ------------------------------------------------------------------------------


def _heart(t):
    return np.stack([13 * np.cos(t) - 5 * np.cos(2 * t) - 2 * np.cos(3 * t) - np.cos(4 * t),
                     16 * np.sin(t) ** 3], axis=-1)


def _heart_speed(t):
    return math.hypot(-13 * math.sin(t) + 10 * math.sin(2 * t) + 6 * math.sin(3 * t)
                      + 4 * math.sin(4 * t), 48 * math.sin(t) ** 2 * math.cos(t))


def _heart_parameters(unit_points):
    """t of each point of the unit heart: nearest of a dense table, then Newton steps."""
    table = np.linspace(0, 2 * math.pi, 400_001)
    curve = _heart(table)
    t = table[np.argmin(((unit_points[:, None, :] - curve[None]) ** 2).sum(-1), axis=1)]
    for _ in range(6):
        h = 1e-6
        f = lambda u: ((unit_points - _heart(u)) ** 2).sum(-1)  # noqa: E731
        d1, d2 = (f(t + h) - f(t - h)) / (2 * h), (f(t + h) - 2 * f(t) + f(t - h)) / h**2
        t = t - np.where(np.abs(d2) > 1e-12, d1 / np.where(d2 == 0, 1, d2), 0.0)
    return np.mod(t, 2 * math.pi), np.linalg.norm(unit_points - _heart(t), axis=1)


@pytest.mark.parametrize("n", [6, 25, 60])
def test_heart_is_on_the_curve_evenly_by_arc_length(n):
    size = 5.0
    scale = size / HEART_WIDTH
    points = shapes.heart(n, size=size)[:, :2] / scale + [(HEART_TOP - 17.0) / 2.0, 0.0]
    t, miss = _heart_parameters(points)
    assert miss.max() < 1e-6
    t = np.append(t, 2 * math.pi)
    steps = np.array([quad(_heart_speed, t[i], t[i + 1], limit=200)[0] for i in range(n)])
    np.testing.assert_allclose(steps, steps.sum() / n, rtol=1e-5)


def test_heart_size_is_its_width_lobes_to_plus_x_notch_first_tip_for_even_n():
    points = shapes.heart(400, size=4.0)
    assert np.ptp(points[:, 1]) == pytest.approx(4.0, rel=1e-4)
    assert np.ptp(points[:, 0]) == pytest.approx(4.0 * (HEART_TOP + 17) / 32, rel=1e-4)
    np.testing.assert_allclose(points.min(axis=0) + points.max(axis=0), 0.0, atol=1e-3)
    notch, tip = points[0], points[200]
    assert notch[1] == pytest.approx(0.0, abs=1e-12) and tip[1] == pytest.approx(0, abs=1e-9)
    assert tip[0] == pytest.approx(points[:, 0].min())  # the tip points to -X
    mirrored = {tuple(p) for p in np.round(points[:, :2] * [1, -1], 6) + 0.0}
    assert mirrored == {tuple(p) for p in np.round(points[:, :2], 6) + 0.0}


# -- letters ----------------------------------------------------------------------------


def test_letter_l_is_not_mirrored_for_the_operator():
    formation = build_formation(FormationSpec("letter", {"text": "L", "height": 3.0},
                                              plane="vertical"), 40, FENCE, 0.8)
    y, z = formation.points[:, 1], formation.points[:, 2]
    np.testing.assert_allclose(formation.points[:, 0], 0.0, atol=1e-12)
    upper = z > z.min() + 0.5
    # The stem is on the operator's left (+Y); the foot runs from it to the right (-Y).
    np.testing.assert_allclose(y[upper], y.max(), atol=1e-9)
    assert y[~upper].min() < y.max() - 1.5


def test_text_runs_from_left_to_right_for_the_operator():
    points = build_formation(FormationSpec("letter", {"text": "AB7"}, plane="vertical"), 90,
                             FENCE, 0.8).points
    flat = shapes.letter(90, text="AB7")
    first = flat[:, 1] > flat[:, 1].max() - 4 / 6 * 2.0 - 1e-9  # the A's 4-unit column
    assert points[first, 1].min() > points[~first, 1].max()
    seven = shapes.letter(60, text="7", height=6.0)
    top = seven[np.isclose(seven[:, 0], 3.0)]  # the 7's bar is at the top ...
    foot = seven[seven[:, 0] < -2.0]  # ... and its foot is to the left of the top-right corner
    assert top[:, 1].min() < foot[:, 1].min()


def test_letter_box_height_and_width_for_several_characters():
    points = shapes.letter(500, text="H1 H", height=3.0)
    unit = 3.0 / 6.0
    assert np.ptp(points[:, 0]) == pytest.approx(3.0, rel=0.02)
    box = (4 * (GLYPH_WIDTH + GLYPH_GAP) - GLYPH_GAP) * unit
    assert np.abs(points[:, 1]).max() <= box / 2 + 1e-9
    assert points[:, 1].max() == pytest.approx(box / 2, rel=0.02)


def test_letter_accepts_every_glyph_and_lower_case():
    text = "".join(c for c in STROKES if c != " ")
    assert shapes.letter(len(text) * 12, text=text).shape == (len(text) * 12, 3)
    np.testing.assert_allclose(shapes.letter(30, text="sky"), shapes.letter(30, text="SKY"))


@pytest.mark.parametrize("glyph", sorted(c for c in STROKES if c != " "))
def test_each_glyph_keeps_its_drones_apart(glyph):
    for n in (1, 2, 5, 17, 60, 200):
        points = shapes.letter(n, text=glyph, height=6.0)
        assert n == 1 or min_spacing(points) > 0.05 * 40 / n


# -- spacing ----------------------------------------------------------------------------


def test_circle_of_12_with_spacing_1_5_has_every_neighbour_1_5_apart():
    points = shapes.circle(12, spacing=1.5)
    np.testing.assert_allclose(gaps(points), 1.5, atol=1e-6)
    np.testing.assert_allclose(np.hypot(points[:, 0], points[:, 1]),
                               1.5 / (2 * math.sin(math.pi / 12)))


@pytest.mark.parametrize(("name", "n", "params"), [
    ("square", 12, {}), ("triangle", 9, {}), ("polygon", 12, {"sides": 6}),
    ("rectangle", 12, {}),
])
def test_evenly_divided_outlines_have_every_neighbour_at_the_spacing(name, n, params):
    points = call(name, n, spacing=1.5, **params)
    angle = np.mod(np.arctan2(points[:, 1], points[:, 0]), 2 * math.pi)
    np.testing.assert_allclose(gaps(points[np.argsort(angle)]), 1.5, rtol=1e-9)


def test_rings_spacing_is_the_closest_pair_here_on_the_inner_ring():
    points = shapes.rings(60, rings=3, spacing=1.5)
    rho = np.hypot(points[:, 0], points[:, 1])
    inner = points[np.isclose(rho, rho.min())]
    np.testing.assert_allclose(gaps(inner), 1.5, rtol=1e-9)
    assert min_spacing(points) == pytest.approx(1.5, rel=1e-9)
    np.testing.assert_allclose(_radii(points) / _radii(points)[-1], [3, 2, 1])


@pytest.mark.parametrize("name", SPACED)
def test_spacing_and_a_size_together_are_refused(name):
    size = {"star": "outer_radius", "rectangle": "length", "ellipse": "width",
            "heart": "size", "square": "side"}.get(name, "radius")
    with pytest.raises(ValueError, match="give either the spacing or the"):
        call(name, 10, spacing=1.0, **{size: 2.0})


@pytest.mark.parametrize("name", SPACED)
def test_spacing_counts_as_a_given_size_in_the_layout(name):
    params = {"polygon": {"sides": 5}}.get(name, {})
    formation = build_formation(FormationSpec(name, {**params, "spacing": 0.9}), 40, FENCE,
                                0.8)
    assert formation.min_spacing_m == pytest.approx(0.9, rel=1e-9)
    assert not any("assumed" in note and "radius" in note for note in formation.notes)


# -- errors -----------------------------------------------------------------------------


@pytest.mark.parametrize(("make", "message"), [
    (lambda: shapes.rectangle(5, length=-1.0), "length must be positive"),
    (lambda: shapes.ellipse(5, width=0.0), "width must be positive"),
    (lambda: shapes.rings(5, rings=0), "rings must be a whole number"),
    (lambda: shapes.rings(3, rings=4), "4 rings need at least 4 drones"),
    (lambda: shapes.rings(9, rings=4, radius=2.0, ring_spacing=1.0), "do not fit"),
    (lambda: shapes.rings(9, radii=[]), "at least one"),
    (lambda: shapes.rings(9, radii=[1.0, 1.0]), "distinct"),
    (lambda: shapes.rings(9, radii=[2.0], rings=1), "not both"),
    (lambda: shapes.rings(9, radii="big"), "list of lengths"),
    (lambda: shapes.arc(5, angle_deg=360.0), "360 is a circle"),
    (lambda: shapes.arc(5, angle_deg=0.0), "angle"),
    (lambda: shapes.heart(5, size=float("inf")), "size must be positive"),
    (lambda: shapes.letter(5, text="A?"), "cannot draw '\\?'"),
    (lambda: shapes.letter(5, text="  "), "letters or digits"),
    (lambda: shapes.letter(5, text=7), "letters or digits"),
    (lambda: shapes.circle(5, spacing=-1.0), "spacing must be positive"),
])
def test_impossible_parameters_raise_value_error(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_a_letter_without_text_is_rejected_by_the_layout():
    with pytest.raises(PlanRejected, match="a letter needs its 'text'"):
        build_formation(FormationSpec("letter"), 10, FENCE, 0.8)


# -- layout defaults --------------------------------------------------------------------


@pytest.mark.parametrize("name", NEW_FLAT)
@pytest.mark.parametrize("plane", ["horizontal", "vertical"])
@pytest.mark.parametrize("n", [1, 2, 3, 5, 10, 20, 30, 60, 1000])
def test_default_new_flat_shapes_fit_and_are_at_least_a_metre_apart(name, plane, n):
    formation = build_formation(FormationSpec(name, dict(EXTRA.get(name, {})), plane=plane),
                                n, FENCE, 0.8)
    assert_fits_and_spaced(formation, FENCE)
    points = formation.points
    if plane == "vertical":
        np.testing.assert_allclose(points[:, 0], 0.0, atol=1e-12)


def test_rectangle_with_length_and_width_builds_with_notes():
    formation = build_formation(FormationSpec("rectangle", {"length": 4, "width": 2}), 12,
                                FENCE, 0.8)
    assert formation.notes == ("assumed centre x = 0.0 m, y = 0.0 m", "assumed height 2.0 m")
    np.testing.assert_allclose(np.ptp(formation.points, axis=0), [4.0, 2.0, 0.0])
    assert formation.min_spacing_m == pytest.approx(1.0)


def test_standing_arc_is_an_arch_with_its_middle_on_top():
    points = build_formation(FormationSpec("arc", {"radius": 2.0}, plane="vertical"), 9,
                             FENCE, 0.8).points
    assert points[4, 2] == pytest.approx(points[:, 2].max())
    assert points[0, 1] > points[-1, 1]  # from the operator's left to right
