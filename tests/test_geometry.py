from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.typing import ArrayLike

from fuzzypass.geometry import (
    apollonius_disk,
    candidate_points,
    clip_inputs,
    goal_angle,
    goal_distance,
    inside_field,
    line_danger,
    pass_inputs,
    pass_inputs_many,
    project_on_lines,
    receiver_danger,
)
from fuzzypass.model import PAPER

A = np.array([0.0, 0.0])
C = np.array([4.0, 0.0])
GOAL = np.array([7.5, 0.0])

# -- hand-checked geometry --------------------------------------------------------------


def test_projection_values() -> None:
    o = [[1.0, 0.5], [-1.0, 0.1], [5.0, -0.2], [4.0, 1.0]]
    t, am, h = project_on_lines(A, C, o)
    np.testing.assert_allclose(t, [0.25, -0.25, 1.25, 1.0])
    np.testing.assert_allclose(am, [1.0, -1.0, 5.0, 4.0])
    np.testing.assert_allclose(h, [0.5, 0.1, 0.2, 1.0])


def test_projection_on_passer_has_no_line() -> None:
    t, am, h = project_on_lines(A, A, [[3.0, 4.0]])
    assert t.tolist() == [0.0]
    assert am.tolist() == [0.0]
    assert h.tolist() == [5.0]


def test_opponent_on_the_pass() -> None:
    # t = 0.25, AM = 1, h = 0.5: the paper's AM/h = 2, scaled by 3/k.
    assert float(line_danger(A, C, [[1.0, 0.5]])) == pytest.approx(2.0)
    assert float(line_danger(A, C, [[1.0, 0.5]], k=6.0)) == pytest.approx(1.0)
    assert float(line_danger(A, C, [[1.0, -0.5]], k=1.5)) == pytest.approx(4.0)


def test_opponent_behind_passer_does_not_count() -> None:
    assert float(line_danger(A, C, [[-1.0, 0.1]])) == 0.0
    assert float(line_danger(A, C, [[-1e-9, 0.0]])) == 0.0  # on the line, but t < 0
    assert float(line_danger(A, C, [[0.0, 1.0]])) == 0.0  # t == 0 exactly
    assert float(line_danger(A, C, [[0.0, 0.0]])) == 0.0  # on the passer


def test_opponent_beyond_pass_point_does_not_count() -> None:
    assert float(line_danger(A, C, [[5.0, 0.1]])) == 0.0
    assert float(line_danger(A, C, [[4.0 + 1e-9, 0.0]])) == 0.0  # on the line, t > 1
    # t == 1 exactly counts: AM = 4, h = 1.
    assert float(line_danger(A, C, [[4.0, 1.0]])) == pytest.approx(4.0)


def test_opponent_exactly_on_the_line_is_infinitely_dangerous() -> None:
    assert float(line_danger(A, C, [[2.0, 0.0]])) == math.inf
    diagonal = np.array([3.0, 3.0])
    assert float(line_danger(A, diagonal, [[1.0, 1.0]])) == math.inf
    x = pass_inputs(A, C, [[2.0, 0.0]], GOAL)
    assert x[1] == math.inf
    assert clip_inputs(x, PAPER.universes)[1] == 6.0


def test_opponent_exactly_on_the_pass_point() -> None:
    x = pass_inputs(A, C, [[4.0, 0.0]], GOAL)
    assert x.tolist() == [4.0, math.inf, math.inf, 3.5]
    # A pass point that is not a round number: O == C must still give t == 1 exactly.
    c = np.array([0.1, 0.7])
    t, _, h = project_on_lines(A + 0.3, c, [c])
    assert t.tolist() == [1.0]
    assert h.tolist() == [0.0]
    assert clip_inputs(pass_inputs(A + 0.3, c, [c], GOAL), PAPER.universes)[1:3].tolist() == [6.0, 6.0]


def test_pass_point_on_passer() -> None:
    assert float(line_danger(A, A, [[1.0, 0.0]])) == 0.0
    assert float(receiver_danger(A, A, [[1.0, 0.0]])) == 0.0
    # 0 / 0: an opponent on the passer and the pass point counts as infinitely dangerous.
    assert float(receiver_danger(A, A, [[0.0, 0.0]])) == math.inf


def test_receiver_danger_values() -> None:
    o = [[6.0, 1.0], [9.0, 9.0]]
    assert float(receiver_danger(A, [6.0, 0.0], o)) == pytest.approx(6.0)  # max, nearest
    assert float(receiver_danger(A, [6.0, 0.0], o, k=6.0)) == pytest.approx(3.0)
    assert float(receiver_danger(A, [6.0, 0.0], [[6.0, 0.0]])) == math.inf


def test_no_opponents() -> None:
    c = np.array([[[1.0, 2.0], [3.0, -1.0], [0.0, 0.0]]])  # (1, 3, 2)
    empties: tuple[ArrayLike, ...] = (np.empty((0, 2)), [], np.empty(0))
    for o in empties:
        t, am, h = project_on_lines(A, c, o)
        assert t.shape == am.shape == h.shape == (1, 3, 0)
        assert line_danger(A, c, o).tolist() == [[0.0, 0.0, 0.0]]
        assert receiver_danger(A, c, o).tolist() == [[0.0, 0.0, 0.0]]
        x = pass_inputs(A, c, o, GOAL)
        assert x.shape == (1, 3, 4)
        assert x[..., 1:3].tolist() == [[[0.0, 0.0]] * 3]


def test_shapes_and_batch_equals_rows() -> None:
    rng = np.random.default_rng(1)
    a = rng.uniform(-5, 5, 2)
    c = rng.uniform(-7, 7, (3, 5, 2))
    o = rng.uniform(-7, 7, (4, 2))
    x = pass_inputs(a, c, o, GOAL, k=2.5)
    assert x.shape == (3, 5, 4)
    t, am, h = project_on_lines(a, c, o)
    assert t.shape == am.shape == h.shape == (3, 5, 4)
    assert line_danger(a, c, o).shape == receiver_danger(a, c, o).shape == (3, 5)
    for i in range(3):
        for j in range(5):
            row = pass_inputs(a, c[i, j], o, GOAL, k=2.5)
            assert row.shape == (4,)
            np.testing.assert_array_equal(row, x[i, j])
            np.testing.assert_array_equal(project_on_lines(a, c[i, j], o)[0], t[i, j])
    # Single pass point: 0-d per-pass results.
    assert line_danger(a, c[0, 0], o).shape == ()
    assert receiver_danger(a, c[0, 0], o).shape == ()
    assert goal_distance(c[0, 0], GOAL).shape == ()


def test_pass_inputs_match_the_separate_functions() -> None:
    rng = np.random.default_rng(2)
    a = rng.uniform(-5, 5, 2)
    c = rng.uniform(-7, 7, (10, 66, 2))
    o = rng.uniform(-7, 7, (11, 2))
    x = pass_inputs(a, c, o, GOAL, k=3.25)
    np.testing.assert_allclose(x[..., 0], np.linalg.norm(c - a, axis=-1))
    np.testing.assert_array_equal(x[..., 1], line_danger(a, c, o, k=3.25))
    np.testing.assert_array_equal(x[..., 2], receiver_danger(a, c, o, k=3.25))
    np.testing.assert_array_equal(x[..., 3], goal_distance(c, GOAL))
    # Against the textbook formulas.
    t, am, h = project_on_lines(a, c, o)
    ref_line = np.where((t > 0) & (t <= 1), am / h, 0.0).max(axis=-1) * 3 / 3.25
    np.testing.assert_allclose(x[..., 1], ref_line, rtol=1e-12)
    co = np.linalg.norm(c[..., None, :] - o, axis=-1)
    ref_recv = (x[..., 0, None] / co).max(axis=-1) * 3 / 3.25
    np.testing.assert_allclose(x[..., 2], ref_recv, rtol=1e-12)


def test_goal_distance() -> None:
    assert goal_distance([[7.5, 0.0], [4.5, 4.0]], GOAL).tolist() == [0.0, 5.0]


def test_goal_angle_hand_checked() -> None:
    c = [[6.6, 0.0], [7.5, 0.0], [7.5, 0.9], [0.0, 0.0], [0.0, 3.0], [0.0, -3.0]]
    got = goal_angle(c, GOAL, 1.8)
    assert got.shape == (6,)
    assert got[:3] == pytest.approx([math.pi / 2, math.pi, 0.0])  # in front, between the posts, on one
    assert got[3] == pytest.approx(2 * math.atan(0.9 / 7.5))
    assert got[4] == got[5]  # mirrored in y
    assert goal_angle([6.6, 0.0], GOAL, 1.8).shape == ()


def test_goal_angle_is_the_difference_of_the_bearings_to_the_posts() -> None:
    rng = np.random.default_rng(3)
    c = np.stack([rng.uniform(-7.5, 7.4, 500), rng.uniform(-5, 5, 500)], axis=-1).reshape(10, 50, 2)
    up = np.arctan2(0.9 - c[..., 1], 7.5 - c[..., 0])
    down = np.arctan2(-0.9 - c[..., 1], 7.5 - c[..., 0])
    np.testing.assert_allclose(goal_angle(c, GOAL, 1.8), up - down, rtol=1e-12, atol=1e-15)
    # farther back, the mouth looks smaller
    assert np.all(
        np.diff(goal_angle(np.stack([np.linspace(7.0, -7.5, 20), np.zeros(20)], -1), GOAL, 1.8)) < 0
    )


def test_clip_inputs() -> None:
    x = np.array([[20.0, math.inf, 2.0, -1.0], [1.0, 7.0, math.inf, 18.5]])
    assert clip_inputs(x, PAPER.universes).tolist() == [[18.0, 6.0, 2.0, 0.0], [1.0, 6.0, 6.0, 18.0]]
    assert clip_inputs(x, [(0, 10)] * 4).tolist() == [[10, 10, 2, 0], [1, 7, 10, 10]]
    assert x[0, 1] == math.inf  # not modified in place
    with pytest.raises(ValueError, match="ranges"):
        clip_inputs(x, [(0, 1)] * 3)
    assert PAPER.input_names == ("distance", "line_danger", "receiver_danger", "goal_distance")
    assert PAPER.universes.tolist() == [[0, 18], [0, 6], [0, 6], [0, 18]]


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="k must be"):
        line_danger(A, C, [], k=0.0)
    with pytest.raises(ValueError, match="k must be"):
        receiver_danger(A, C, [], k=math.nan)
    with pytest.raises(ValueError, match=r"a must have shape \(2,\)"):
        pass_inputs([0, 0, 0], C, [], GOAL)
    with pytest.raises(ValueError, match=r"c must have shape \(\.\.\., 2\)"):
        pass_inputs(A, [1, 2, 3], [], GOAL)
    with pytest.raises(ValueError, match=r"o must have shape \(m, 2\)"):
        pass_inputs(A, C, [1.0, 2.0], GOAL)
    with pytest.raises(ValueError, match="goal"):
        pass_inputs(A, C, [], [7.5])


def test_apollonius_disk_paper_k3() -> None:
    # Paper (9): for k = 3 the centre is D/8 beyond B and the radius 3D/8.
    a = np.array([1.0, 1.0])
    b = np.array([[5.0, 4.0], [1.0, -7.0]])  # D = 5 and 8
    q, rho = apollonius_disk(a, b, 3.0)
    np.testing.assert_allclose(q, [[5.5, 4.375], [1.0, -8.0]])
    np.testing.assert_allclose(rho, [15 / 8, 3.0])


@pytest.mark.parametrize("k", [1.0, 0.5, -3.0, math.nan, math.inf])
def test_apollonius_rejects_slow_ball(k: float) -> None:
    with pytest.raises(ValueError, match="k = ball speed / robot speed"):
        apollonius_disk(A, C, k)
    with pytest.raises(ValueError, match="k = ball speed / robot speed"):
        candidate_points(A, C, k, 4, 16)


def test_candidate_points_layout() -> None:
    b = np.array([8.0, 0.0])
    pts = candidate_points(A, b, 3.0, 4, 16)
    assert pts.shape == (66, 2)
    np.testing.assert_array_equal(pts[0], b)
    np.testing.assert_allclose(pts[1], [9.0, 0.0])  # Q
    # Rings radius-major, angles from 0: rho = 3, r = 0.75, 1.5, 2.25, 3.
    np.testing.assert_allclose(pts[2], [9.75, 0.0])
    np.testing.assert_allclose(pts[2 + 4], [9.0, 0.75], atol=1e-12)  # 90 degrees
    np.testing.assert_allclose(pts[2 + 16], [10.5, 0.0])
    np.testing.assert_allclose(pts[-16], [12.0, 0.0])
    ring = pts[2:].reshape(4, 16, 2)
    radii = np.linalg.norm(ring - pts[1], axis=-1)
    np.testing.assert_allclose(radii, np.repeat([[0.75], [1.5], [2.25], [3.0]], 16, axis=1))
    assert candidate_points(A, np.zeros((10, 3, 2)) + 1, 3.0, radii=2, angles=5).shape == (
        10,
        3,
        12,
        2,
    )
    assert candidate_points(A, b, 3.0, radii=0, angles=0).shape == (2, 2)
    with pytest.raises(ValueError, match="non-negative"):
        candidate_points(A, b, 3.0, radii=-1, angles=16)


def test_candidate_points_for_receiver_on_passer() -> None:
    pts = candidate_points(A, A, 3.0, 4, 16)
    np.testing.assert_array_equal(pts, np.zeros((66, 2)))


def test_inside_field() -> None:
    p = np.array([[7.5, 5.0], [-7.5, -5.0], [7.5001, 0.0], [0.0, 5.0001], [np.nan, 0.0]])
    assert inside_field(p, 15, 10).tolist() == [True, True, False, False, False]
    assert inside_field(p, 15, 10, margin=0.09).tolist() == [False] * 5
    assert inside_field(np.zeros((3, 4, 2)), 15, 10).shape == (3, 4)


# -- properties --------------------------------------------------------------------------

coord = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
point = st.tuples(coord, coord).map(np.array)
points = st.lists(point, min_size=0, max_size=6)
speed_ratio = st.floats(1.2, 10.0)


def _opponent_array(ps: list[np.ndarray]) -> np.ndarray:
    return np.array(ps).reshape(-1, 2)


def _textbook_am_over_h(a: np.ndarray, c: np.ndarray, o: np.ndarray) -> tuple[float, float]:
    """``(t, AM/h)`` with plain Python maths, straight from pass-model.md."""
    (ax, ay), (cx, cy), (ox, oy) = a.tolist(), c.tolist(), o.tolist()
    acx, acy = cx - ax, cy - ay
    l2 = acx * acx + acy * acy
    t = ((ox - ax) * acx + (oy - ay) * acy) / l2
    am = t * math.sqrt(l2)
    h = math.hypot(ox - (ax + t * acx), oy - (ay + t * acy))
    return t, (am / h if h > 0 else math.copysign(math.inf, am))


@given(a=point, c=point, o=point, k=st.one_of(st.just(3.0), speed_ratio))
def test_line_danger_crisp_threshold(a: np.ndarray, c: np.ndarray, o: np.ndarray, k: float) -> None:
    """Dangerous on the line (danger > 3) exactly when 0 < t <= 1 and AM/h > k (3 for k=3)."""
    assume(np.linalg.norm(c - a) > 1e-3)
    t, ratio = _textbook_am_over_h(a, c, o)
    assume(abs(t) > 1e-9 and abs(t - 1) > 1e-9 and abs(ratio - k) > 1e-6 * k)
    dangerous = float(line_danger(a, c, [o], k=k)) > 3.0
    assert dangerous == (0 < t <= 1 and ratio > k)


@given(a=point, b=point, o=point, k=st.one_of(st.just(3.0), speed_ratio))
def test_receiver_danger_crisp_threshold(a: np.ndarray, b: np.ndarray, o: np.ndarray, k: float) -> None:
    """Static analysis (C = B): dangerous exactly when d_AB / d_BO > k (3 for k=3)."""
    d_bo = math.dist(b, o)
    assume(d_bo > 1e-9)
    ratio = math.dist(a, b) / d_bo
    assume(abs(ratio - k) > 1e-9 * k)
    assert (float(receiver_danger(a, b, [o], k=k)) > 3.0) == (ratio > k)


def _well_conditioned(a: np.ndarray, c: np.ndarray, o: np.ndarray) -> bool:
    """Away from the cases where rounding decides (t near 0 or 1, O near the line or C)."""
    ac, ao = c - a, o - a
    lac, lao = np.linalg.norm(ac), np.linalg.norm(ao)
    if lao < 0.5 or np.linalg.norm(o - c) < 0.5:
        return False
    t = float(ac @ ao) / lac**2
    sin = abs(ac[0] * ao[1] - ac[1] * ao[0]) / (lac * lao)
    return bool(sin > 0.05 and abs(t) > 1e-6 and abs(t - 1) > 1e-6)


@st.composite
def configurations(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    a = draw(point)
    c = draw(point)
    assume(np.linalg.norm(c - a) > 0.5)
    o = [p for p in draw(points) if _well_conditioned(a, c, p)]
    return a, c, _opponent_array(o), draw(point)


def _rotation(theta: float) -> np.ndarray:
    return np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])


@given(cfg=configurations(), shift=point, theta=st.floats(-math.pi, math.pi), k=speed_ratio)
def test_inputs_invariant_under_rigid_motion(
    cfg: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    shift: np.ndarray,
    theta: float,
    k: float,
) -> None:
    a, c, o, goal = cfg
    x = pass_inputs(a, c, o, goal, k)
    moved = pass_inputs(a + shift, c + shift, o + shift, goal + shift, k)
    np.testing.assert_allclose(moved, x, rtol=1e-9, atol=1e-12)
    r = _rotation(theta)
    turned = pass_inputs(r @ a, r @ c, o @ r.T, r @ goal, k)
    np.testing.assert_allclose(turned, x, rtol=1e-9, atol=1e-12)


@given(a=point, c=st.lists(point, min_size=1, max_size=5), o=points, goal=point, k=speed_ratio)
def test_inputs_invariant_under_mirror(
    a: np.ndarray, c: list[np.ndarray], o: list[np.ndarray], goal: np.ndarray, k: float
) -> None:
    flip = np.array([1.0, -1.0])
    cs, os_ = np.array(c), _opponent_array(o)
    x = pass_inputs(a, cs, os_, goal, k)
    mirrored = pass_inputs(a * flip, cs * flip, os_ * flip, goal * flip, k)
    np.testing.assert_array_equal(mirrored, x)  # negation is exact


@given(a=point, c=st.lists(point, min_size=1, max_size=5), o=points, extra=point, k=speed_ratio)
def test_adding_an_opponent_never_lowers_a_danger(
    a: np.ndarray, c: list[np.ndarray], o: list[np.ndarray], extra: np.ndarray, k: float
) -> None:
    before = pass_inputs(a, c, _opponent_array(o), (7.5, 0.0), k)
    after = pass_inputs(a, c, _opponent_array([*o, extra]), (7.5, 0.0), k)
    assert np.all(after[:, 1:3] >= before[:, 1:3])
    np.testing.assert_array_equal(after[:, [0, 3]], before[:, [0, 3]])


@given(a=point, c=st.lists(point, min_size=1, max_size=5), o=points, data=st.data())
def test_opponent_order_does_not_matter(
    a: np.ndarray, c: list[np.ndarray], o: list[np.ndarray], data: st.DataObject
) -> None:
    shuffled = data.draw(st.permutations(o))
    np.testing.assert_array_equal(
        pass_inputs(a, c, _opponent_array(shuffled), (7.5, 0.0)),
        pass_inputs(a, c, _opponent_array(o), (7.5, 0.0)),
    )


@settings(max_examples=200)
@given(
    a=point,
    b=st.lists(point, min_size=1, max_size=4),
    k=st.floats(1.05, 10.0),
    radii=st.integers(0, 5),
    angles=st.integers(0, 20),
)
def test_candidates_lie_in_the_apollonius_disk(
    a: np.ndarray, b: list[np.ndarray], k: float, radii: int, angles: int
) -> None:
    """The receiver reaches every candidate no later than the ball: k |BC| <= |AC|."""
    bs = np.array(b)
    pts = candidate_points(a, bs, k, radii=radii, angles=angles)
    assert pts.shape == (len(b), 2 + radii * angles, 2)
    bc = np.linalg.norm(pts - bs[:, None, :], axis=-1)
    ac = np.linalg.norm(pts - a, axis=-1)
    scale = 1.0 + np.linalg.norm(bs - a, axis=-1)[:, None] * k / (k * k - 1)
    assert np.all(k * bc <= ac + 1e-9 * scale)
    q, rho = apollonius_disk(a, bs, k)
    assert np.all(np.linalg.norm(pts - q[:, None, :], axis=-1) <= rho[:, None] * (1 + 1e-9) + 1e-12)


# -- the batched kernels give the numbers of one scene at a time --------------------------


def _awkward_scenes(n_s: int, shape: tuple[int, ...], m: int, seed: int) -> tuple[np.ndarray, ...]:
    """Random scenes with the exact cases in them: opponents on a pass point, on a pass line and on
    the passer, a pass point on the passer, and absent (NaN) opponents."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-6, 6, (n_s, 2))
    c = rng.uniform(-7, 7, (n_s, *shape, 2))
    o = rng.uniform(-7, 7, (n_s, m, 2))
    first = (slice(None), *([0] * len(shape)))
    o[:, 0] = c[first]  # on the first pass point
    c[(slice(None), *([1] * len(shape)))] = a  # a pass point on the passer
    o[:, 1] = a  # an opponent on the passer
    a[::3] = 0.0
    c[(slice(None, None, 3), *([2] * len(shape)))] = (4.0, 0.0)
    o[::3, 2] = (2.0, 0.0)  # exactly on that pass line
    return a, c, o


def test_many_scenes_in_chunks_equal_each_scene_alone() -> None:
    # 240 scenes x 66 points x 7 opponents: several chunks of the batched kernel
    a, c, o = _awkward_scenes(240, (3, 22), 7, seed=5)
    o[::4, -2:] = np.nan  # padded: those scenes have 5 opponents
    x = pass_inputs_many(a, c, o, GOAL, k=2.5)
    assert x.shape == (240, 3, 22, 4)
    assert np.isinf(x[..., 1]).any() and np.isinf(x[..., 2]).any()
    assert not np.signbit(x).any()  # no -0: a zero danger is +0 whatever its place in memory
    for s in range(240):
        present = ~np.isnan(o[s]).any(axis=1)
        alone = pass_inputs(a[s], c[s], o[s][present], GOAL, k=2.5)
        np.testing.assert_array_equal(alone, x[s])
        assert np.array_equal(np.signbit(alone), np.signbit(x[s]))


def test_one_large_scene_equals_its_points_one_by_one() -> None:
    # 700 points x 11 opponents: one scene's products go through BLAS; each point alone does not
    a, c, o = _awkward_scenes(1, (700,), 11, seed=6)
    x = pass_inputs(a[0], c[0], o[0], GOAL)
    assert np.isinf(x[:, 1]).any() and np.isinf(x[:, 2]).any() and (x[:, 1] == 0.0).any()
    assert not np.signbit(x).any()
    one_by_one = np.array([pass_inputs(a[0], p, o[0], GOAL) for p in c[0]])
    np.testing.assert_array_equal(x, one_by_one)
    np.testing.assert_array_equal(
        x, pass_inputs_many(np.repeat(a, 2, 0), np.repeat(c, 2, 0), np.repeat(o, 2, 0), GOAL)[1]
    )
    np.testing.assert_array_equal(line_danger(a[0], c[0], o[0]), x[:, 1])
    np.testing.assert_array_equal(receiver_danger(a[0], c[0], o[0]), x[:, 2])


def test_clip_inputs_reads_either_layout() -> None:
    a, c, o = _awkward_scenes(1, (40,), 3, seed=7)
    x = pass_inputs(a[0], c[0] * 3.0, o[0], GOAL)  # one row per input in memory
    x[5] = np.nan
    assert not x.flags.c_contiguous
    ranges = [(0, 18), (0, 6), (0, 6), (0, 18)]
    got, want = clip_inputs(x, ranges), clip_inputs(np.ascontiguousarray(x), ranges)
    assert got.shape == want.shape == (40, 4)
    np.testing.assert_array_equal(got, want)
    assert np.array_equal(np.signbit(got), np.signbit(want))
    assert (np.nanmax(got, axis=0) <= [18.0, 6.0, 6.0, 18.0]).all() and np.isnan(got[5]).all()
    assert (np.nanmax(got, axis=0)[:2] == [18.0, 6.0]).all()  # clipped
