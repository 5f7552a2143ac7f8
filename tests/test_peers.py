"""The rival policies: every term of UBC Thunderbots' and TIGERs Mannheim's ratings against values by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fuzzypass
from fuzzypass import evaluation
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.peers import best_valid, open_goal_angle
from fuzzypass.peers import thunderbots as tb
from fuzzypass.peers import tigers as tg
from fuzzypass.policies import POLICIES, Situation
from fuzzypass.world import FIELD_PRESETS, random_scenes

SSL_A = FIELD_PRESETS["ssl-a"].field  # 12 x 9, defense areas 3.6 x 1.8
PAPER = FIELD_PRESETS["paper"].field  # no defense areas
NONE = np.full((1, 2), np.nan)  # one absent opponent


def logistic(z: float) -> float:
    return 1.0 / (1.0 + math.exp(-z))


# -- UBC Thunderbots -------------------------------------------------------------------------


def test_sigmoid_is_a_half_at_its_offset_and_steepens_with_8_over_width() -> None:
    assert tb.sigmoid(1.5, 1.5, 2.0) == 0.5
    assert tb.sigmoid(0.0, 1.0, 2.0) == pytest.approx(logistic(-4.0))
    assert tb.sigmoid(1.1, 1.0, 0.1) == pytest.approx(logistic(8.0))


def test_field_position_terms() -> None:
    # rectangle sigmoid over the field shrunk by 0.3 m: 0.5 on the shrunk edge, about 1 inside
    assert tb.on_field([[5.7, 0.0], [0.0, 4.2]], SSL_A) == pytest.approx([0.5, 0.5], abs=1e-12)
    assert tb.on_field([0.0, 0.0], SSL_A) == pytest.approx(1.0, abs=1e-12)
    assert tb.on_field([6.0, 0.0], SSL_A) == pytest.approx(logistic(-80 * 0.3), rel=1e-6)
    # our goal at (-6, 0): 1 - exp(-0.3 * 5^(d - 2))
    d = np.array([2.0, 3.0, 1.0])
    got = tb.near_own_goal(np.stack([-6.0 + d, np.zeros(3)], axis=1), SSL_A)
    assert got == pytest.approx([1 - math.exp(-0.3), 1 - math.exp(-1.5), 1 - math.exp(-0.06)])
    # the opponent's defense area x in [4.2, 6], |y| <= 1.8: 0.5 on its edge, 0 inside, 1 away
    pts = [[4.2, 0.0], [5.0, 0.0], [4.15, 0.0], [0.0, 0.0], [-5.0, 0.0]]
    want = [0.5, logistic(-80 * 0.8), logistic(80 * 0.05), 1.0, 1.0]  # our own area does not count
    assert tb.off_enemy_defense_area(pts, SSL_A) == pytest.approx(want, abs=1e-12)
    assert tb.enemy_defense_distance([[5.0, 0.0], [3.2, 2.8]], SSL_A) == pytest.approx([-0.8, math.sqrt(2)])
    assert tb.off_enemy_defense_area([[7.0, 0.0]], PAPER).tolist() == [1.0]  # no areas


def test_not_too_close_and_forward() -> None:
    got = tb.not_too_close([[1.5, 0.0], [0.0, 0.5], [2.5, 0.0]], [0.0, 0.0])
    assert got == pytest.approx([0.5, logistic(-4.0), logistic(4.0)])
    # forward: sigmoid(x, min(0, x_passer) - 1, 4)
    assert tb.forward([-1.0, 0.0], [2.0, 1.0]) == 0.5
    assert tb.forward([-4.0, 0.0], [-3.0, 0.0]) == 0.5
    assert tb.forward([1.0, 0.0], [2.0, 0.0]) == pytest.approx(logistic(4.0))


def test_friendly_capability_counts_only_the_nearest_teammate() -> None:
    # pass of 3 m kicked at 3 m/s: t_ball = 1 + 0.3; a teammate 0.5 m away is still accelerating
    t_robot = math.sqrt(2 * 0.5 / 3.0)
    want = logistic((8 / 0.4) * (1.3 - (t_robot + 0.1)))
    got = tb.friendly_capability([[3.0, 0.0]], [0.0, 0.0], [[3.0, 0.5], [3.0, -0.6], [0.0, 2.0]], 3.0)
    assert got == pytest.approx([want])
    # 5 m away: accelerate 2.5 / 3 s over 2.5^2 / 6 m, then cruise at 2.5 m/s
    t_far = 2.5 / 3 + (5 - 2.5**2 / 6) / 2.5
    got = tb.friendly_capability([[3.0, 0.0]], [0.0, 0.0], [[3.0, 5.0], [np.nan, np.nan]], 3.0)
    assert got == pytest.approx([logistic(20 * (1.3 - (t_far + 0.1)))])


def test_enemy_arrival_time_accelerates_cruises_and_brakes_to_half_a_metre_per_second() -> None:
    v, a, ve = 3.0, 4.0, 0.5
    t_ramp = (2 * math.sqrt(a * 2.0 + ve**2 / 2) - ve) / a  # 2 m: the peak stays under 3 m/s
    t_cruise = (2 * v - ve) / a + (5.0 - (2 * v * v - ve * ve) / (2 * a)) / v
    got = tb.arrival_time([0.0, 0.02, 2.0, 5.0], v, a, ve)
    assert got == pytest.approx([0.0, math.sqrt(2 * 0.02 / a), t_ramp, t_cruise])


def _tb_ball_time(v0: float, d: float) -> float:
    """The two-phase ball's time to ``d`` by hand: slide at 6.9 m/s^2 to 5/7 v0, then roll at 0.5."""
    v1 = 5 / 7 * v0
    d1 = (v0 * v0 - v1 * v1) / (2 * 6.9)
    if d <= d1:
        return 2 * d / (v0 + math.sqrt(v0 * v0 - 2 * 6.9 * d))
    v_end = math.sqrt(v1 * v1 - 2 * 0.5 * (d - d1))
    return (v0 - v1) / 6.9 + 2 * (d - d1) / (v1 + v_end)


def test_intercept_risk_clamps_four_times_the_ball_and_enemy_time_difference() -> None:
    pts, a = [[4.0, 0.0]] * 4, [0.0, 0.0]
    opp = [[[2.0, 0.5]], [[2.0, 0.05]], [[2.0, 3.0]], [[-1.0, 0.0]]]
    t_enemy = (2 * math.sqrt(4.0 * 0.5 + 0.125) - 0.5) / 4.0
    want = 4 * (_tb_ball_time(4.0, 2.0) - t_enemy)
    assert 0 < want < 1
    got = tb.intercept_risk(pts, a, opp, 4.0)
    assert got == pytest.approx([want, 1.0, 0.0, 0.0])  # on the line: 1; far: 0; behind the passer: 0
    # the max over opponents, absent ones ignored
    both = tb.intercept_risk([4.0, 0.0], a, [[2.0, 3.0], [np.nan, np.nan], [2.0, 0.5]], 4.0)
    assert both == pytest.approx(want)


def test_proximity_risk_sums_gaussians_of_the_distances() -> None:
    r = math.sqrt(0.5 * math.log(2))  # exp(-r^2 / 0.5) = 1/2
    opp = [[[0.0, 0.0], [9.0, 9.0]], [[r, 0.0], [0.0, -r]], [[np.nan, np.nan], [np.nan, np.nan]]]
    got = tb.proximity_risk([[0.0, 0.0]] * 3, opp)
    assert got == pytest.approx([logistic(4.0 * (1 + math.exp(-162 / 0.5) - 1)), 0.5, logistic(-4.0)])
    rating = tb.Rating(*(np.array([x]) for x in (4.0, 1, 1, 1, 1, 1, 1, 0.3, 0.7, 1)))
    assert rating.enemy == pytest.approx([0.3]) and rating.score == pytest.approx([0.3])


def test_shot_score_and_the_open_angle() -> None:
    assert tb.shot_score([0.0, 5.0, 10.0, 20.0]).tolist() == [0.5, 0.75, 1.0, 1.0]
    whole = 2 * math.atan(0.9 / 2.0)  # from (4, 0), the posts at (6, +-0.9)
    got = open_goal_angle(
        [[4.0, 0.0]] * 3, [[[np.nan, np.nan]], [[5.0, 0.0]], [[5.0, 0.4]]], (6.0, 0.0), 1.8, 0.09
    )
    in_middle = math.atan(0.45) - math.asin(0.09)  # the shadow splits the mouth in two equal windows
    beside = math.atan(0.45) + math.atan2(0.4, 1.0) - math.asin(0.09 / math.hypot(1.0, 0.4))
    assert got == pytest.approx([whole, in_middle, beside])
    # a wall of opponents closes it; no opponents at all leaves the whole mouth
    wall = np.stack([np.full(30, 5.5), np.linspace(-1.0, 1.0, 30)], axis=1)
    assert open_goal_angle([4.0, 0.0], wall, (6.0, 0.0), 1.8, 0.09) == 0.0
    assert open_goal_angle([4.0, 0.0], np.empty((0, 2)), (6.0, 0.0), 1.8, 0.09) == pytest.approx(whole)


def test_thunderbots_kick_speed_arrives_at_2_clamped_to_2_and_6() -> None:
    k2 = (5 / 7) ** 2
    rolling = math.sqrt((4 + 2 * 0.5 * 4.0) / (k2 + (1 - k2) * 0.5 / 6.9))  # 4 m: it rolls on arrival
    sliding = math.sqrt(4 + 2 * 6.9 * 0.1)  # 0.1 m: still sliding
    got = tb.kick_speed([0.0, 0.1, 4.0, 20.0])
    assert got == pytest.approx([2.0, sliding, rolling, 6.0])
    assert tb.BALL.speed_at(got[1:3], [0.1, 4.0]) == pytest.approx([2.0, 2.0])
    assert _tb_ball_time(rolling, 4.0) == pytest.approx(float(tb.BALL.time_to(rolling, 4.0)))


def test_thunderbots_rate_multiplies_its_factors() -> None:
    a = np.array([[0.0, 0.0]])
    c = np.array([[[[3.0, 0.0], [3.0, 1.0]]]])
    r = tb.rate(a, c, np.array([[[3.0, 0.5]]]), np.array([[[1.5, 0.02]]]), SSL_A)
    assert r.score.shape == (1, 1, 2)
    factors = [r.on_field, r.near_own_goal, r.defense_area, r.not_too_close, r.friendly, r.forward]
    assert r.score == pytest.approx(np.prod(factors, axis=0) * r.enemy * r.shot)
    assert r.intercept[0, 0, 0] == 1.0 and r.score[0, 0, 0] == 0.0  # an opponent on the line


# -- TIGERs Mannheim -------------------------------------------------------------------------


def test_reach_radii_at_chosen_times() -> None:
    assert tg.reach_fast([0.0, 0.5, 1.0, 2.0]) == pytest.approx(np.array([0.0, 0.375, 1.5, 4.5]) + 0.1415)
    peak = 2.5 / 3.5  # tau = 1 s split 1 : 1/2.5 between speeding up and braking
    want = np.array([0.0, 0.0, 0.5 * peak, 0.5 + 0.2 + 1.0 * (2.4 - 1.4)]) + 0.1415
    assert tg.reach_slow([0.0, 0.08, 1.08, 2.48]) == pytest.approx(want)


def _tg_ball(v0: float, d: float) -> tuple[float, float]:
    """TIGERs' two-phase ball by hand: time and speed at ``d`` (slide at 3, roll at 0.26 after 0.64 v0)."""
    v1 = 0.64 * v0
    d1 = (v0 * v0 - v1 * v1) / 6.0
    if d <= d1:
        v = math.sqrt(v0 * v0 - 6.0 * d)
        return 2 * d / (v0 + v), v
    v = math.sqrt(v1 * v1 - 2 * 0.26 * (d - d1))
    return (v0 - v1) / 3.0 + 2 * (d - d1) / (v1 + v), v


def test_tigers_kick_speed_arrives_at_3_2_capped_at_6_2() -> None:
    k2 = 0.64**2
    rolling = math.sqrt((3.2**2 + 2 * 0.26 * 4.0) / (k2 + (1 - k2) * 0.26 / 3.0))
    got = tg.kick_speed([0.0, 1.0, 4.0, 15.0])
    assert got == pytest.approx([3.2, math.sqrt(3.2**2 + 6.0), rolling, 6.2])
    assert _tg_ball(rolling, 4.0)[1] == pytest.approx(3.2)
    assert tg.BALL.speed_at(6.2, 15.0) < 3.2  # the cap arrives slower


def test_interception_score_one_opponent(monkeypatch: pytest.MonkeyPatch) -> None:
    a, p = [0.0, 0.0], [4.0, 0.0]
    v = float(tg.kick_speed(4.0))
    on_line, far = tg.interception(a, [p, p], [[[2.0, 0.0]], [[2.0, 6.0]]], v).tolist()
    assert on_line == 0.0 and far == 1.0
    # one time sample: the ball at the pass point at T; an opponent 1 m from it
    monkeypatch.setattr(tg, "TIME_SAMPLES", 1)
    t, _ = _tg_ball(v, 4.0)
    r_fast = 1.5 + 3.0 * (t - 1.0) + 0.1415  # T > 1 s: past the 1 s of acceleration
    tau = t - 0.08
    r_slow = 0.5 * (tau / 3.5 * 2.5) * tau + 0.1415
    want = (1.0 - r_slow) / (r_fast - r_slow)
    assert 0 < want < 1
    assert tg.interception(a, p, [[5.0, 0.0]], v) == pytest.approx(want)


def test_a_score_of_0_makes_the_pass_worth_0_and_teammates_near_the_passer_block() -> None:
    a = np.zeros((1, 2))
    c = np.array([[[[4.0, 0.0]], [[0.0, 4.0]], [[-4.0, 0.0]]]])  # one candidate per receiver
    mates = np.array([[[4.0, 0.0], [2.0, 0.0], [-2.0, 5.0]]])  # receiver 1 stands on receiver 0's line
    r = tg.rate(a, c, mates, np.array([[[0.0, 2.0]]]), SSL_A)  # an opponent on receiver 1's line
    assert r.interception[0, :, 0].tolist() == [0.0, 0.0, 1.0]  # receiver 2 (5.4 m away) blocks nothing
    for phase in tg.PHASES:
        assert r.phase_score(phase)[0, :2, 0].tolist() == [0.0, 0.0]
    near = tg.blockers(a, mates)
    assert np.isnan(near[0, :, :, 0]).tolist() == [
        [True, False, True],
        [True, True, True],
        [True, False, True],
    ]


def test_passability_pressure_and_goal_rating() -> None:
    receive = [float(tg.BALL.speed_at(k, 0.5)) for k in (0.5, 1.5, 3.0)]
    d1 = (1.5**2 - 0.96**2) / 6.0  # the 1.5 m/s kick rolls before 0.5 m
    assert receive[1:] == pytest.approx([math.sqrt(0.96**2 - 0.52 * (0.5 - d1)), math.sqrt(9 - 3)])
    assert tg.passability([0.5, 1.5, 3.0], receive) == pytest.approx([0.0, receive[1] / 2, 1.0])
    got = tg.pressure([[0.0, 0.0]] * 3, [[[0.3, 0.4]], [[3.0, 0.0]], [[np.nan, np.nan]]])
    assert got == pytest.approx([0.5, 1.0, 1.0])
    assert tg.goal_rating([0.0, 0.15, 0.3, 1.0]) == pytest.approx([0.0, 0.5, 1.0, 1.0])


def test_phases_decide_in_order_and_winners_by_interception() -> None:
    one = np.ones((1, 1, 3))

    def key(interception: list[float], pressure: list[float], goal: list[float]) -> list[float]:
        r = tg.Rating(one, one, np.array([[interception]]), one, np.array([[pressure]]), np.array([[goal]]))
        return [round(x, 12) for x in tg.selection_key(r, np.ones((1, 1, 3), dtype=bool))[0, 0]]

    # goal phase reaches 0.5 at candidate 2 only
    assert key([1.0, 1.0, 0.6], [1.0, 1.0, 1.0], [0.1, 0.2, 1.0]) == [0.0, 0.0, 1.6]
    # no goal phase (best 0.2); pressure scores 0.92 and 0.95 are both winners: the higher interception
    assert key([1.0, 0.95, 0.2], [0.92, 1.0, 1.0], [0.2, 0.0, 0.0]) == [2.0, 1.95, 0.0]
    # neither: the last phase (passability x interception)
    assert key([0.2, 0.25, 0.1], [0.1, 0.1, 0.1], [0.0, 0.0, 0.0]) == [0.0, 1.25, 0.0]


# -- both as policies ------------------------------------------------------------------------


def test_best_valid_never_picks_an_invalid_candidate_and_falls_back_to_receiver_0() -> None:
    c = np.arange(16.0).reshape(2, 2, 2, 2)
    score = np.array([[[9.0, -np.inf], [np.nan, 1.0]], [[5.0, 6.0], [7.0, 8.0]]])
    valid = np.array([[[False, True], [True, False]], [[False, False], [False, False]]])
    r, p = best_valid(score, valid, c, c[:, :, 0])
    assert r.tolist() == [0, 0] and p.tolist() == [[2.0, 3.0], [8.0, 9.0]]


@pytest.mark.parametrize("preset", ["paper", "ssl-a"])
def test_the_peers_choose_only_valid_candidates(preset: str) -> None:
    sit = Situation.draw(random_scenes(4, 60, preset), fuzzypass.load_system("paper"), kicks=4, rng=1)
    d = sit.decision(True)
    rows = np.arange(60)
    for name in ("thunderbots", "tigers"):
        r, point = POLICIES[name](sit)
        same = np.all(d.candidates[rows, r] == point[:, None, :], axis=-1)  # (S, n_c)
        assert np.all((same & d.valid[rows, r]).any(axis=1)), name
        assert POLICIES[name].pure
    # no valid candidate at all: receiver 0 at its spot
    none = np.zeros_like(d.valid)
    for choose in (tb.choose, tg.choose):
        r, point = choose(sit.scenes, d.candidates, none)
        assert r.tolist() == [0] * 60 and np.array_equal(point, sit.receiver_xy[:, 0])


def test_both_run_in_evaluate_and_give_the_same_report_whatever_the_jobs(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(evaluation, "MIN_PARALLEL_SCENES", 50)  # 100 scenes go to the workers too
    kw = dict(preset="ssl-b", kicks=3, policies=["thunderbots", "tigers", "nearest"], calibration=False)
    one = evaluate_policies(100, 2, jobs=1, physics="realistic", **kw)  # type: ignore[arg-type]
    for stats in one.policies.values():
        assert 0.0 <= stats.completion_rate <= 1.0
    assert list(one.policies) == ["thunderbots", "tigers", "nearest"]
    two = evaluate_policies(100, 2, jobs=2, physics="realistic", **kw)  # type: ignore[arg-type]
    assert two.to_dict() == one.to_dict()
