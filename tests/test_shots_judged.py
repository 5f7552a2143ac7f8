"""Shots judged and counted: the shot's judge (goal, intercepted, out, blocked) and evaluate --shots."""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json

import numpy as np
import pytest

from fuzzypass.cli import main
from fuzzypass.evaluation import evaluate_policies, goal_value
from fuzzypass.judge_rules import BLOCKED, GOAL, INTERCEPTED, OUT, OUTCOME_NAMES, STOPPED
from fuzzypass.physics import PHYSICS
from fuzzypass.shot_judge import simulate_shots
from fuzzypass.tallies import Tally
from fuzzypass.world import FIELD_PRESETS, Speeds

FIELD = FIELD_PRESETS["ssl-a"].field  # goal line at x = 6, mouth 1.8 m
BOTH = ("paper", "realistic")
NOBODY = np.zeros((1, 0, 2))
ERRORS = np.radians(np.linspace(-2.0, 2.0, 9))[None, :]  # the model's kick error, +-1 sigma


@pytest.mark.parametrize("physics", BOTH)
def test_a_shot_at_an_open_goal_scores(physics: str) -> None:
    for a in ([4.0, 0.0], [0.0, 1.5], [-4.0, -2.0]):
        o = simulate_shots([a], [[6.0, 0.0]], NOBODY, FIELD, Speeds(), ERRORS, physics=physics)
        assert (o.outcome == GOAL).all(), (a, o.outcome)
        assert np.allclose(o.point[..., 0], 6.0) and (o.interceptor == -1).all()
        assert np.isinf(o.receiver_time).all()
    assert OUTCOME_NAMES[GOAL] == "goal"


@pytest.mark.parametrize("physics", BOTH)
def test_a_shot_at_the_keepers_body_is_intercepted(physics: str) -> None:
    keeper = [[[5.85, 0.0], [0.0, 4.0]]]  # on the goal line, in the middle; a field player far off
    o = simulate_shots([[3.0, 0.0]], [[6.0, 0.0]], keeper, FIELD, Speeds(), ERRORS, physics=physics)
    assert (o.outcome == INTERCEPTED).all() and (o.interceptor == 0).all()
    assert (o.point[..., 0] < 6.0).all()


@pytest.mark.parametrize("physics", BOTH)
def test_a_shot_wide_of_the_posts_is_out(physics: str) -> None:
    wide = np.radians([[20.0, -20.0]])  # from 3 m, 20 degrees off: 1.1 m off centre at the line
    o = simulate_shots([[3.0, 0.0]], [[6.0, 0.0]], NOBODY, FIELD, Speeds(), wide, physics=physics)
    assert (o.outcome == OUT).all()
    post = simulate_shots([[3.0, 0.0]], [[6.0, 0.9]], NOBODY, FIELD, Speeds(), [[0.0]], physics=physics)
    assert post.outcome[0, 0] == OUT  # at the post's centre: the ball would touch it


@pytest.mark.parametrize("physics", BOTH)
def test_a_standing_teammate_blocks_a_shot(physics: str) -> None:
    mates = [[[4.5, 0.02], [-3.0, 0.0]]]
    o = simulate_shots(
        [[3.0, 0.0]], [[6.0, 0.0]], NOBODY, FIELD, Speeds(), [[0.0]], physics=physics, teammates=mates
    )
    assert o.outcome[0, 0] == BLOCKED and o.blocker[0, 0] == 0


def test_a_realistic_shot_that_stops_short_is_stopped() -> None:
    weak = dataclasses.replace(PHYSICS["realistic"], v_kick_max=2.5, v_receive=2.0)  # rolls ~3.5 m
    o = simulate_shots([[-5.0, 0.0]], [[6.0, 0.0]], NOBODY, FIELD, Speeds(), [[0.0]], physics=weak)
    assert o.outcome[0, 0] == STOPPED and o.point[0, 0, 0] < 6.0


def test_vectorised_over_scenes_and_kicks() -> None:
    rng = np.random.default_rng(3)
    a = np.column_stack([rng.uniform(-5, 5, 40), rng.uniform(-4, 4, 40)])
    o = rng.uniform(-5, 5, (40, 3, 2))
    errs = rng.normal(0, 0.05, (40, 6))
    for ph in BOTH:
        whole = simulate_shots(a, np.tile([6.0, 0.0], (40, 1)), o, FIELD, Speeds(), errs, physics=ph)
        one = [simulate_shots(a[i], [6.0, 0.0], o[i], FIELD, Speeds(), errs[i], physics=ph) for i in (0, 17)]
        assert whole.outcome.shape == (40, 6)
        assert [w.outcome.tolist() for w in one] == [whole.outcome[0].tolist(), whole.outcome[17].tolist()]


def test_a_goal_gains_and_a_missed_shot_loses_the_penalty() -> None:
    t = Tally(shots=True)
    outcome = np.array([[GOAL, OUT], [0, INTERCEPTED]], dtype=np.int8)
    progress = np.array([[12.0, 0.0], [2.0, 0.0]])
    t.add(outcome, progress, 3.0, np.array([True, False]))
    s = t.stats()
    assert s.expected_gain == pytest.approx((12.0 - 3.0 + 2.0 - 3.0) / 4)
    assert (s.shots, s.goals, s.shot_share, s.goal_rate) == (2, 1, 0.5, 0.5)
    assert s.mean_progress == 2.0  # a goal is not a completed pass
    assert goal_value(12.0) == 12.0 and goal_value(12.0, 4.0) == 4.0


#: sha256 of the JSON of two small runs (paper and realistic) made before shots existed.
TODAY = "27f4777e4130fcfb2e6f947c9777aab78ee4b96fe84b57e8f7976f6939d360bc"


def test_without_shots_the_report_is_todays_bit_for_bit() -> None:
    names = ["fuzzy-dynamic", "fuzzy-static", "nearest"]
    runs = [evaluate_policies(60, 5, kicks=4, physics=ph, policies=names).to_dict() for ph in BOTH]
    assert hashlib.sha256(json.dumps(runs, sort_keys=True).encode()).hexdigest() == TODAY
    off = evaluate_policies(60, 5, kicks=4, policies=names, shots=False).to_dict()
    assert off == runs[0] and "shots" not in off["settings"]
    assert "shots" not in off["policies"]["fuzzy-dynamic"]


@pytest.mark.parametrize("physics", BOTH)
def test_evaluate_counts_shots_and_goals(physics: str) -> None:
    names = ["fuzzy-dynamic", "fuzzy-static", "nearest"]
    r = evaluate_policies(200, 2, kicks=5, physics=physics, policies=names, shots=True, calibration=False)
    assert r.settings["shots"] is True and r.settings["goal_gain"] == 15.0  # the paper field's length
    dyn = r.policies["fuzzy-dynamic"]
    assert dyn.shots is not None and dyn.goals is not None
    assert 0 < dyn.shots < dyn.passes and 0 < dyn.goals <= dyn.shots and dyn.shots % 5 == 0
    rates = dyn.completion_rate + dyn.interception_rate + dyn.out_rate + dyn.blocked_rate + dyn.illegal_rate
    assert rates + (dyn.stopped_rate or 0.0) + dyn.goals / dyn.passes == pytest.approx(1.0)
    assert r.policies["nearest"].shots == 0 and r.policies["nearest"].goals == 0
    d = r.to_dict()["policies"]["fuzzy-dynamic"]
    assert d["shots"] == dyn.shots and d["goal_rate"] == pytest.approx(dyn.goals / dyn.shots)
    plain = evaluate_policies(200, 2, kicks=5, physics=physics, policies=["nearest"], calibration=False)
    assert plain.policies["nearest"].expected_gain == r.policies["nearest"].expected_gain


def test_shots_on_workers_give_the_same_report() -> None:
    kw = {"kicks": 3, "policies": ["fuzzy-dynamic", "fuzzy-static"], "shots": True, "calibration": False}
    assert (
        evaluate_policies(320, 4, jobs=1, **kw).to_dict() == evaluate_policies(320, 4, jobs=2, **kw).to_dict()
    )


def test_cli_evaluate_shots() -> None:
    out, err = io.StringIO(), io.StringIO()
    args = ["evaluate", "--scenarios", "60", "--kicks", "3", "--policies", "fuzzy-dynamic,nearest", "--shots"]
    assert main([*args, "--json", "--goal-gain", "10"], stdout=out, stderr=err) == 0
    got = json.loads(out.getvalue())
    assert got["settings"]["goal_gain"] == 10.0 and "goals" in got["policies"]["fuzzy-dynamic"]
    out = io.StringIO()
    assert main(args, stdout=out, stderr=err) == 0
    assert "| shots | goals | shot share | goal rate |" in out.getvalue()
    err = io.StringIO()
    assert main(["evaluate", "--scenarios", "10", "--goal-gain", "5"], stderr=err) == 2
    assert "--goal-gain" in err.getvalue()
    err = io.StringIO()
    assert (
        main(["evaluate", "--shots", "--goal-gain", "x"], stderr=err) == 2 and "--goal-gain" in err.getvalue()
    )


def test_a_held_shot_and_a_pass_compare_by_the_same_rule() -> None:
    from fuzzypass.hysteresis import SHOT, HoldRule, hold_choice

    def plan(shot: float, pass_: float) -> dict[str, object]:
        options = [
            {"action": "shot", "receiver": None, "grade": shot, "pass_point": [6.0, 0.4]},
            {"action": "pass", "receiver": 2, "grade": pass_, "pass_point": [1.0, 0.0]},
        ]
        return {"possessor": 1, "options": sorted(options, key=lambda o: -float(o["grade"]))}  # type: ignore[arg-type]

    rule = HoldRule()
    first = hold_choice(None, plan(16.0, 15.0), rule)
    assert first is not None and (first.kind, first.receiver) == (SHOT, None)
    held = hold_choice(first, plan(16.0, 16.5), rule)  # the pass is better, by less than 10%
    assert held is not None and held.key == ("shot", None) and held.kept and held.best_receiver == 2
    gone = hold_choice(held, plan(14.0, 16.5), rule)  # now by more: the pass
    assert gone is not None and gone.key == ("pass", 2) and gone.switched == "better"
    back = hold_choice(gone, plan(17.0, 16.5), rule)  # the shot is better by less: the pass is kept
    assert back is not None and back.key == ("pass", 2) and back.kept and back.best_receiver is None
    assert back.to_dict()["kind"] == "pass" and first.to_dict()["receiver"] is None
    no_shot = {"possessor": 1, "options": [{"receiver": 2, "grade": 15.0, "pass_point": [1.0, 0.0]}]}
    lost = hold_choice(first, no_shot, rule)
    assert lost is not None and lost.key == ("pass", 2) and lost.switched == "infeasible"
