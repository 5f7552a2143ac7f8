"""The rules of the game in the judge: passes a standing teammate blocks, receptions in a defense area."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import ArrayLike

import fuzzypass
from fuzzypass.cli import main
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.judge_rules import apply_rules, line_entries
from fuzzypass.physics import Physics, RealisticPhysics, get_physics
from fuzzypass.policies import Situation
from fuzzypass.simulate import (
    BLOCKED,
    CAPTURE_RADIUS,
    COMPLETED,
    ILLEGAL,
    INTERCEPTED,
    OUT,
    OUTCOME_NAMES,
    STOPPED,
    KickOutcomes,
    simulate_kicks,
    simulate_pass,
)
from fuzzypass.tallies import Tally
from fuzzypass.world import FIELD_PRESETS, ROBOT_RADIUS, Field, Scenario, Speeds, random_scenes

FIELD = Field(12.0, 9.0, 1.8)  # the size of Division A's field, without defense areas
PHYSICS = ("paper", "realistic")
REAL = get_physics("realistic")


def touch(physics: str) -> float:
    """The distance from a robot's centre at which the ball meets it."""
    return CAPTURE_RADIUS if physics == "paper" else REAL.touch


def kick(
    b: ArrayLike,
    opponents: ArrayLike,
    teammates: ArrayLike | None,
    physics: str | Physics,
    *,
    target: ArrayLike | None = None,
    field: Field = FIELD,
    a: ArrayLike = (0.0, 0.0),
) -> KickOutcomes:
    """One kick without direction error from ``a`` (the centre spot) to ``b`` (aimed at ``target``, ``b``)."""
    mates = None if teammates is None else np.asarray(teammates, dtype=float).reshape(-1, 2)
    return simulate_kicks(
        a,
        b,
        b if target is None else target,
        np.asarray(opponents, dtype=float).reshape(-1, 2),
        field,
        Speeds(),
        [0.0],
        physics=physics,
        teammates=mates,
    )


def ball_time(physics: str, s: float, target: ArrayLike = (4.0, 0.0)) -> float:
    """When the ball of a pass from the centre spot aimed at ``target`` has run ``s``."""
    if physics == "paper":
        return s / Speeds().ball
    v0, _ = REAL.kick_speed(float(np.hypot(*np.asarray(target, dtype=float))))
    return float(REAL.ball.time_to(v0, s))


@pytest.mark.parametrize("physics", PHYSICS)
def test_a_teammate_on_the_line_blocks_and_is_named(physics: str) -> None:
    mates = [[-3.0, 2.0], [3.0, 0.0], [2.0, 0.05], [1.0, 1.0]]
    out = kick([4.0, 0.0], [], mates, physics)
    assert (
        out.outcome.tolist() == [BLOCKED] and out.blocker.tolist() == [2] and out.interceptor.tolist() == [-1]
    )
    s = 2.0 - np.sqrt(touch(physics) ** 2 - 0.05**2)  # where the ball's line enters its disk
    assert out.point[0] == pytest.approx([s, 0.0], abs=1e-9)
    assert out.time[0] == pytest.approx(ball_time(physics, s), rel=1e-9)
    assert np.isfinite(out.receiver_time[0])  # the receiver would have had it: the block came first


@pytest.mark.parametrize("physics", PHYSICS)
def test_a_teammate_just_outside_capture_distance_does_not_block(physics: str) -> None:
    r = touch(physics)
    alone = kick([4.0, 0.0], [], None, physics)
    outside = kick([4.0, 0.0], [], [[2.0, r + 1e-6], [2.5, -r - 1e-6]], physics)
    assert outside.outcome.tolist() == [COMPLETED] and outside.blocker.tolist() == [-1]
    assert outside.time.tolist() == alone.time.tolist()
    inside = kick([4.0, 0.0], [], [[2.0, r - 1e-6]], physics)
    assert inside.outcome.tolist() == [BLOCKED]


@pytest.mark.parametrize("physics", PHYSICS)
def test_teammates_behind_the_passer_or_beyond_the_reception_do_not_block(physics: str) -> None:
    alone = kick([4.0, 0.0], [], None, physics)
    mates = [[-0.5, 0.0], [-2.0, 0.0], [4.3, 0.0], [5.0, 0.0]]  # behind the passer; behind the receiver
    out = kick([4.0, 0.0], [], mates, physics)
    assert out.outcome.tolist() == [COMPLETED] and out.blocker.tolist() == [-1]
    assert out.time.tolist() == alone.time.tolist() and out.point.tolist() == alone.point.tolist()


def test_a_teammate_beyond_where_the_ball_stops_or_leaves_does_not_block() -> None:
    # realistic: a kick for 0.5 m that a late receiver never touches stops at its reach
    late = RealisticPhysics(delay_receiver=30.0)
    v0, _ = late.kick_speed(0.5)
    reach = float(late.ball.reach(v0))
    a, b, c = [-5.5, 0.0], [5.5, 4.0], [-5.0, 0.0]
    beyond = kick(b, [], [[reach - 5.5 + 0.2, 0.0]], late, target=c, a=a)
    assert beyond.outcome.tolist() == [STOPPED] and beyond.blocker.tolist() == [-1]
    before = kick(b, [], [[reach - 5.5 - 0.2, 0.0]], late, target=c, a=a)
    assert before.outcome.tolist() == [BLOCKED] and before.blocker.tolist() == [0]
    # both physics: the ball leaves over the goal line before it gets to a teammate behind it
    for physics in PHYSICS:
        out = kick([-5.0, 4.0], [], [[6.3, 0.0]], physics, target=[5.9, 0.0])
        assert out.outcome.tolist() == [OUT] and out.blocker.tolist() == [-1]


@pytest.mark.parametrize("physics", PHYSICS)
def test_an_opponent_that_gets_there_before_the_teammate_still_intercepts(physics: str) -> None:
    out = kick([4.0, 0.0], [[1.0, 0.05]], [[2.0, 0.0]], physics)
    assert out.outcome.tolist() == [INTERCEPTED] and out.interceptor.tolist() == [0]
    assert out.blocker.tolist() == [-1]
    out = kick([4.0, 0.0], [[3.0, 0.0]], [[1.5, 0.0]], physics)  # the teammate first: blocked
    assert out.outcome.tolist() == [BLOCKED] and out.interceptor.tolist() == [-1]


def test_a_tie_goes_to_the_robot_that_runs() -> None:
    outcome = np.array([COMPLETED, INTERCEPTED], dtype=np.int8)
    block = (np.array([0, 0]), np.array([1.0, 0.5]))
    first, receiver = np.array([9.0, 0.5]), np.array([1.0, 2.0])
    got = apply_rules(outcome, np.array([1.0, 0.5]), np.array([-1, 2]), block, first, receiver, np.inf)
    assert got[0].tolist() == [COMPLETED, INTERCEPTED] and got[3].tolist() == [-1, -1]


def test_line_entries_by_hand() -> None:
    s = line_entries([1.0, 1.0], [[0.6, 0.8]], [[4.0, 5.0], [1.0, 1.05], [np.nan, np.nan]], 0.5)
    assert s.shape == (1, 3) and s[0, :2].tolist() == pytest.approx([4.5, 0.0]) and np.isinf(s[0, 2])


def test_the_receiver_and_the_passer_are_never_blockers() -> None:
    batch = random_scenes(8, 50, "ssl-b")
    sit = Situation.draw(batch, fuzzypass.load_system("paper"), kicks=6, rng=3)
    mates = sit.teammates  # (S, R, n, 2)
    rows = np.arange(50)
    passer = batch.possessor_index
    gone = np.isnan(mates[..., 0])
    assert gone[rows, :, passer].all()
    assert gone[rows[:, None], np.arange(mates.shape[1]), sit.receiver_index].all()
    assert gone.sum(axis=2).tolist() == [[2] * mates.shape[1]] * 50  # the others stand
    np.testing.assert_array_equal(mates[~gone], np.broadcast_to(batch.team_xy[:, None], mates.shape)[~gone])
    for r in range(mates.shape[1]):
        b = sit.receiver_xy[:, r]
        out = simulate_kicks(
            sit.a, b, b, sit.opponents, batch.field, batch.speeds, sit.errors, teammates=mates[:, r]
        )
        who = out.blocker
        assert not np.any(who == sit.receiver_index[:, r, None]) and not np.any(who == passer[:, None])
        assert np.all((who >= 0) == (out.outcome == BLOCKED))


def test_simulate_pass_a_receiver_in_front_of_a_teammate_completes_and_a_teammate_in_front_blocks() -> None:
    text = """{"team": [{"id": 1, "x": 0, "y": 0}, {"id": 2, "x": 3, "y": 0}, {"id": 7, "x": 4.5, "y": 0}],
               "opponents": [], "possessor": 1}"""
    s = Scenario.from_json(text)
    for physics in PHYSICS:
        near = simulate_pass(s, 2, None, rng=0, kick_sigma_deg=0, physics=physics)
        assert near.outcome == "completed" and near.blocker is None
        far = simulate_pass(s, 7, None, rng=0, kick_sigma_deg=0, physics=physics)
        assert far.outcome == "blocked" and far.blocker == 2 and far.interceptor is None
        assert far.point[0] == pytest.approx(3 - touch(physics)) and far.to_dict()["blocker"] == 2
        assert [r.id for r in far.runs] == [7]  # the blocker stands: it has no run


@pytest.mark.parametrize("physics", PHYSICS)
def test_a_completed_pass_received_in_the_grown_defense_area_is_illegal(physics: str) -> None:
    b = [4.6, 0.3]
    plain = kick(b, [], None, physics)
    assert plain.outcome.tolist() == [COMPLETED]
    x = float(plain.point[0, 0])  # the reception point's x: move the area's edge to it
    margin = ROBOT_RADIUS if physics == "paper" else REAL.robot_radius

    def with_depth(depth: float) -> KickOutcomes:
        return kick(b, [], None, physics, field=Field(12.0, 9.0, 1.8, 3.6, depth))

    inside, outside = with_depth(6.0 - x - margin + 1e-6), with_depth(6.0 - x - margin - 1e-6)
    assert inside.outcome.tolist() == [ILLEGAL] and outside.outcome.tolist() == [COMPLETED]
    for got in (inside, outside):  # the same pass, whatever the verdict
        assert got.time.tolist() == plain.time.tolist() and got.point.tolist() == plain.point.tolist()
    # an interception in the area stays an interception; the areas at both goals count
    ssl_a = FIELD_PRESETS["ssl-a"].field
    stolen = kick([5.9, 0.0], [[5.5, 0.0]], None, physics, field=ssl_a, a=[3.0, 0.0])
    assert stolen.outcome.tolist() == [INTERCEPTED] and ssl_a.in_defense_area(stolen.point, margin).all()
    own_goal = kick([-5.5, 0.5], [], None, physics, field=ssl_a, a=[-3.0, 0.0])
    assert own_goal.outcome.tolist() == [ILLEGAL]


def test_illegal_is_exactly_a_completion_in_the_grown_area_on_random_kicks() -> None:
    field = FIELD_PRESETS["ssl-a"].field
    rng = np.random.default_rng(5)
    a = rng.uniform([-6, -4.5], [6, 4.5], size=(300, 2))
    b = rng.uniform([-6, -4.5], [6, 4.5], size=(300, 2))
    o = rng.uniform([-6, -4.5], [6, 4.5], size=(300, 3, 2))
    e = rng.normal(0, 0.05, size=(300, 4))
    for physics in PHYSICS:
        plain = simulate_kicks(a, b, b, o, FIELD, Speeds(), e, physics=physics)
        ruled = simulate_kicks(a, b, b, o, field, Speeds(), e, physics=physics)
        inside = field.in_defense_area(plain.point, ROBOT_RADIUS)
        expected = np.where((plain.outcome == COMPLETED) & inside, ILLEGAL, plain.outcome)
        np.testing.assert_array_equal(ruled.outcome, expected)
        assert (ruled.outcome == ILLEGAL).any()


def test_nothing_is_illegal_on_the_paper_preset() -> None:
    field = FIELD_PRESETS["paper"].field
    assert not field.has_defense_areas
    rng = np.random.default_rng(9)
    hl, hw = field.half_length, field.half_width
    a = rng.uniform([-hl, -hw], [hl, hw], size=(200, 2))
    b = rng.uniform([hl - 1.5, -1.0], [hl, 1.0], size=(200, 2))  # receivers in front of the goal
    for physics in PHYSICS:
        out = simulate_kicks(
            a, b, b, np.zeros((200, 0, 2)), field, Speeds(), np.zeros((200, 3)), physics=physics
        )
        assert not (out.outcome == ILLEGAL).any() and (out.outcome == COMPLETED).any()


# What the code before the rules gave on these kicks (no teammates, no defense areas): outcome and
# interceptor codes, the sums of the times and points.
BEFORE = {
    "paper": (
        (
            "220020000000000000000000011111000000000011111111110000000000101110000000000000000000011111000000"
            "100100000200001111100000000000000000000111110000000000100000010100000222220000000000111110000011"
            "11100100"
        ),
        (
            "-------------------------22222----------0000033333----------1-111--------------------00000------"
            "3--3----------00000--------------------11111----------1------1-1--------------------11111-----00"
            "000--1--"
        ),
        111.128930076,
        70.740910525,
    ),
    "realistic": (
        (
            "000000000000000000000000011111000000000000000000010000000000000000000000000000000000011111000000"
            "000000000000001111100000000000000000000111110000000000111100000000000222220000000000111110000011"
            "11100000"
        ),
        (
            "-------------------------22222-------------------3-----------------------------------00000------"
            "--------------00000--------------------11111----------1111--------------------------11111-----03"
            "030-----"
        ),
        201.4524166,
        74.653740776,
    ),
}


@pytest.mark.parametrize("physics", PHYSICS)
def test_without_teammates_the_outcomes_are_the_old_codes_exactly(physics: str) -> None:
    rng = np.random.default_rng(2026)
    n, k, m = 40, 5, 4
    a = rng.uniform([-6, -4.5], [6, 4.5], size=(n, 2))
    b = rng.uniform([-6, -4.5], [6, 4.5], size=(n, 2))
    c = b + rng.normal(0, 0.5, size=(n, 2))
    o = rng.uniform([-6, -4.5], [6, 4.5], size=(n, m, 2))
    e = rng.normal(0, np.radians(3), size=(n, k))
    none = simulate_kicks(a, b, c, o, FIELD, Speeds(), e, physics=physics)
    codes, who, times, points = BEFORE[physics]
    assert "".join(map(str, none.outcome.ravel())) == codes
    assert "".join("-" if i < 0 else str(i) for i in none.interceptor.ravel()) == who
    assert round(float(none.time.sum()), 9) == times and round(float(none.point.sum()), 9) == points
    assert (none.blocker == -1).all()
    for mates in (np.zeros((n, 0, 2)), np.full((n, 3, 2), np.nan)):  # no teammate, absent teammates
        same = simulate_kicks(a, b, c, o, FIELD, Speeds(), e, physics=physics, teammates=mates)
        for name in ("outcome", "interceptor", "blocker", "time", "point", "receiver_time", "velocity"):
            np.testing.assert_array_equal(getattr(same, name), getattr(none, name), err_msg=name)


positions = st.tuples(st.floats(-5.9, 5.9), st.floats(-4.4, 4.4))


@settings(max_examples=40, deadline=None)
@given(
    a=positions,
    b=positions,
    opponents=st.lists(positions, max_size=4),
    errors=st.lists(st.floats(-0.2, 0.2), min_size=1, max_size=4),
    physics=st.sampled_from(PHYSICS),
)
def test_no_teammates_and_no_areas_never_block_nor_make_illegal(
    a: tuple[float, float],
    b: tuple[float, float],
    opponents: list[tuple[float, float]],
    errors: list[float],
    physics: str,
) -> None:
    o = np.asarray(opponents, dtype=float).reshape(-1, 2)
    for mates in (None, np.full((2, 2), np.nan)):
        out = simulate_kicks(a, b, b, o, FIELD, Speeds(), errors, physics=physics, teammates=mates)
        assert not np.isin(out.outcome, [BLOCKED, ILLEGAL]).any() and (out.blocker == -1).all()


def test_blocked_and_illegal_are_failed_passes_in_the_tally() -> None:
    t = Tally()
    t.add(
        np.array([[BLOCKED, ILLEGAL, COMPLETED, COMPLETED]], dtype=np.int8), np.full((1, 4), 2.0), penalty=3.0
    )
    s = t.stats()
    assert (s.completion_rate, s.blocked_rate, s.illegal_rate) == (0.5, 0.25, 0.25)
    assert s.expected_gain == pytest.approx((2 + 2 - 3 - 3) / 4) and s.mean_progress == 2.0
    assert OUTCOME_NAMES[BLOCKED] == "blocked" and OUTCOME_NAMES[ILLEGAL] == "illegal"


RATES = ("completion_rate", "interception_rate", "out_rate", "blocked_rate", "illegal_rate")
INTERVALS = ("ci95", "ci95_interception", "ci95_out", "ci95_blocked", "ci95_illegal")


def check_policies(report: dict[str, object], stops: bool) -> None:
    """Every policy has the six outcomes' shares in order, summing to 1."""
    policies = report["policies"]
    assert isinstance(policies, dict) and len(policies) == 9
    for name, stats in policies.items():
        keys = list(stats)
        assert keys[:10] == [*RATES, *INTERVALS], name
        assert ("stopped_rate" in stats) == stops
        total = sum(stats[k] for k in RATES) + (stats["stopped_rate"] if stops else 0.0)
        assert total == pytest.approx(1.0, abs=1e-12), name
        for rate, ci in zip(RATES, INTERVALS, strict=True):
            assert ci in stats and stats[ci][0] <= stats[rate] <= stats[ci][1], (name, rate)


def test_evaluate_reports_blocked_and_illegal_for_every_policy() -> None:
    paper = evaluate_policies(30, 4, preset="ssl-b", kicks=3, calibration=False).to_dict()
    check_policies(paper, stops=False)
    blocked = {n: s["blocked_rate"] for n, s in paper["policies"].items()}
    assert blocked["random"] > 0.0 or blocked["nearest"] > 0.0 or blocked["most-advanced"] > 0.0
    real = evaluate_policies(12, 4, preset="ssl-b", kicks=2, calibration=False, physics="realistic").to_dict()
    check_policies(real, stops=True)


def test_evaluate_json_and_table_from_the_command_line() -> None:
    argv = ["evaluate", "--scenarios", "20", "--kicks", "3", "--seed", "2", "--preset", "ssl-b"]
    out, err = io.StringIO(), io.StringIO()
    assert main([*argv, "--json"], stdout=out, stderr=err) == 0, err.getvalue()
    report = json.loads(out.getvalue())
    check_policies(report, stops=False)
    out = io.StringIO()
    assert main(argv, stdout=out, stderr=err) == 0
    assert "| policy | completed (95% CI) | intercepted | out | blocked | illegal |" in out.getvalue()
    rows = [line for line in out.getvalue().splitlines() if line.startswith("| nearest |")]
    assert len(rows) == 1 and rows[0].count("|") == 9


def test_blocks_of_a_large_realistic_batch_give_the_same_outcomes_with_teammates(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import fuzzypass.simulate as simulate

    rng = np.random.default_rng(4)
    a = rng.uniform([-6, -4.5], [6, 4.5], size=(60, 2))
    b = rng.uniform([-6, -4.5], [6, 4.5], size=(60, 2))
    o = rng.uniform([-6, -4.5], [6, 4.5], size=(60, 3, 2))
    mates = rng.uniform([-6, -4.5], [6, 4.5], size=(60, 4, 2))
    e = rng.normal(0, 0.05, size=(60, 3))
    field = FIELD_PRESETS["ssl-a"].field
    whole = simulate_kicks(a, b, b, o, field, Speeds(), e, physics="realistic", teammates=mates)
    monkeypatch.setattr(simulate, "REALISTIC_BLOCK", 40)  # blocks of 3 passes
    blocks = simulate_kicks(a, b, b, o, field, Speeds(), e, physics="realistic", teammates=mates)
    for name in ("outcome", "interceptor", "blocker", "time", "point"):
        np.testing.assert_array_equal(getattr(blocks, name), getattr(whole, name), err_msg=name)
    assert (whole.outcome == BLOCKED).any()
