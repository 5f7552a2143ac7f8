"""The rules' geometry (defense areas, robots near a pass line) against brute force, and the fields' areas."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzypass.geometry import (
    defense_area_gap,
    in_defense_area,
    segment_defense_gap,
    segment_gap,
    segments_blocked,
)
from fuzzypass.world import FIELD_PRESETS, Field, Scenario, ScenarioError

HALF, W, D = 6.0, 3.6, 1.8  # Division A
coord = st.floats(-8.0, 8.0, allow_nan=False)


def _area_samples(n: int = 400) -> np.ndarray:
    """Dense points filling both areas (boundary included): (k, 2)."""
    x = np.linspace(HALF - D, HALF, n // 4)
    y = np.linspace(-W / 2, W / 2, n // 4)
    gx, gy = np.meshgrid(x, y)
    right = np.stack([gx.ravel(), gy.ravel()], axis=1)
    return np.concatenate([right, right * [-1.0, 1.0]])


AREAS = _area_samples()


@settings(max_examples=200, deadline=None)
@given(coord, coord)
def test_the_distance_to_an_area_is_the_nearest_point_of_it(x, y):
    brute = np.hypot(AREAS[:, 0] - x, AREAS[:, 1] - y).min()
    got = float(defense_area_gap([x, y], HALF, W, D))
    spacing = np.hypot(D / 99, W / 99)
    assert got <= brute + 1e-12 and brute - got <= spacing


@settings(max_examples=150, deadline=None)
@given(coord, coord, coord, coord)
def test_a_segment_is_as_near_an_area_as_its_nearest_point(ax, ay, bx, by):
    t = np.linspace(0.0, 1.0, 2001)[:, None]
    along = np.array([ax, ay]) + t * (np.array([bx, by]) - [ax, ay])
    brute = defense_area_gap(along, HALF, W, D).min()
    got = float(segment_defense_gap([ax, ay], [bx, by], HALF, W, D))
    step = np.hypot(bx - ax, by - ay) / 2000
    assert got <= brute + 1e-9 and brute - got <= step + 1e-9


@settings(max_examples=150, deadline=None)
@given(coord, coord, coord, coord, coord, coord)
def test_segment_gap_is_the_distance_to_the_nearest_point_of_the_segment(ax, ay, bx, by, px, py):
    t = np.linspace(0.0, 1.0, 4001)[:, None]
    along = np.array([ax, ay]) + t * (np.array([bx, by]) - [ax, ay])
    brute = np.hypot(along[:, 0] - px, along[:, 1] - py).min()
    got = float(segment_gap([ax, ay], [bx, by], [[px, py]])[0])
    assert got <= brute + 1e-9 and brute - got <= np.hypot(bx - ax, by - ay) / 4000 + 1e-9


def test_a_field_without_areas_is_never_near_one():
    pts = np.array([[7.0, 0.0], [np.nan, 0.0]])
    assert defense_area_gap(pts, 7.5, 0.0, 0.0)[0] == np.inf
    assert np.isnan(defense_area_gap(pts, 7.5, 0.0, 0.0)[1])
    assert not in_defense_area(pts, 7.5, 0.0, 1.0, margin=10.0).any()
    assert segment_defense_gap([0, 0], [7, 0], 7.5, 0.0, 0.0) == np.inf


def test_robots_touching_an_area_from_outside_are_in_it():
    r = 0.09
    f = FIELD_PRESETS["ssl-b"].field  # 9 x 6, areas 2 x 1
    edge = 4.5 - 1.0
    pts = [[edge - r, 0.0], [edge - r - 1e-9, 0.0], [4.0, 1.0 + r - 1e-12], [-4.0, -1.0 - r - 1e-6]]
    assert f.in_defense_area(pts, r).tolist() == [True, False, True, False]
    corner = np.array([edge, 1.0]) + r * np.array([-np.sqrt(0.5), np.sqrt(0.5)]) * 1.0001
    assert not f.in_defense_area(corner, r)  # rounded corners: a robot's body is round


def test_presets_and_scene_files_carry_the_areas():
    assert (FIELD_PRESETS["ssl-a"].field.defense_width, FIELD_PRESETS["ssl-a"].field.defense_depth) == (
        3.6,
        1.8,
    )
    assert (FIELD_PRESETS["ssl-b"].field.defense_width, FIELD_PRESETS["ssl-b"].field.defense_depth) == (
        2.0,
        1.0,
    )
    assert not FIELD_PRESETS["paper"].field.has_defense_areas
    spec = {"length": 10, "width": 7, "goal_width": 1.2, "defense_width": 2.4, "defense_depth": 1.2}
    s = Scenario.from_dict(
        {
            "field": spec,
            "team": [{"id": 1, "x": 0, "y": 0}, {"id": 2, "x": 1, "y": 0}],
            "opponents": [],
            "possessor": 1,
        }
    )
    assert s.field == Field(10, 7, 1.2, 2.4, 1.2) and s.to_dict()["field"] == {
        k: float(v) for k, v in spec.items()
    }
    plain = Field(10, 7, 1.2)
    assert "defense_width" not in plain.to_dict()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((12, 9, 1.8, -1.0, 1.0), "defense_width: -1.0 must be at least 0"),
        ((12, 9, 1.8, 10.0, 1.0), r"defense_width: 10.0 is more than the field allows \(9.0\)"),
        ((12, 9, 1.8, 3.6, 6.5), r"defense_depth: 6.5 is more than the field allows \(6.0\)"),
        ((12, 9, 1.8, float("nan"), 1.0), "defense_width: nan is not a finite number"),
    ],
)
def test_bad_area_sizes_are_refused_by_name(args, message):
    with pytest.raises(ScenarioError, match=message):
        Field(*args)


@settings(max_examples=150, deadline=None)
@given(coord, coord, coord, coord, st.floats(0.0, 1.0))
def test_the_fast_near_test_says_what_the_distance_says(ax, ay, bx, by, margin):
    from fuzzypass.geometry import segment_near_defense_area

    exact = bool(segment_defense_gap([ax, ay], [bx, by], HALF, W, D) <= margin)
    assert bool(segment_near_defense_area([ax, ay], [bx, by], HALF, W, D, margin)) == exact
    many = np.array([[ax, ay], [bx, by], [ax, by]])
    other = many[::-1]
    got = segment_near_defense_area(many, other, HALF, W, D, margin)
    assert got.tolist() == (segment_defense_gap(many, other, HALF, W, D) <= margin).tolist()


@pytest.mark.parametrize(
    ("a", "b"),
    [
        ((0.0, 1.8), (8.0, 1.8)),  # along the area's side line
        ((4.2, -3.0), (4.2, 3.0)),  # along its front line
        ((5.0, 2.0), (5.0, 2.0)),  # a point beside it
        ((5.0, 1.0), (5.0, 1.0)),  # a point in it
        ((-4.5, 2.5), (-4.5, 2.5)),  # a point near the other area's corner
        ((-7.0, 0.0), (7.0, 0.0)),  # through both
        ((3.0, 1.9), (4.2, 1.9)),  # ending beside a corner
    ],
)
def test_segments_parallel_to_a_side_or_of_no_length_are_exact(a, b):
    t = np.linspace(0.0, 1.0, 4001)[:, None]
    along = np.array(a) + t * (np.array(b) - np.array(a))
    brute = defense_area_gap(along, HALF, W, D).min()
    assert float(segment_defense_gap(a, b, HALF, W, D)) == pytest.approx(brute, abs=2e-3)


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.05, 1.0))
def test_blocked_lines_are_the_lines_a_robot_stands_near(seed, reach):
    rng = np.random.default_rng(seed)
    a = rng.uniform(-6, 6, (2, 2))
    robots = rng.uniform(-6, 6, (2, 5, 2))
    robots[1, 3] = np.nan  # an absent robot is never in the way
    points = robots[:, :, None, :] + rng.normal(0, 1.5, (2, 5, 7, 2))
    points[0, 1, 0] = a[0]  # a pass of no length
    got = segments_blocked(a, points, robots, reach)
    gap = segment_gap(a[:, None, None, :], points, robots[:, None, None, :, :])  # (2, 5, 7, 5)
    others = ~np.eye(5, dtype=bool)[None, :, None, :]
    want = ((gap <= reach) & others).any(axis=-1)
    close = (np.abs(gap - reach) < 1e-9).any(axis=-1)
    assert (got == want)[~close].all()
