"""Pass outcomes: hand-solved cases, the closed form against a time-stepped search."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzypass
from fuzzypass.simulate import (
    CAPTURE_RADIUS,
    COMPLETED,
    INTERCEPTED,
    OUT,
    exit_times,
    reach_times,
    simulate_kicks,
    simulate_pass,
)
from fuzzypass.world import Field, Speeds

FIELD = Field(15, 10, 1.8)
SPEEDS = Speeds()
NO_OPP = np.zeros((0, 2))


def kick(a, b, c, opp, errors=(0.0,)):  # type: ignore[no-untyped-def]
    return simulate_kicks(a, b, c, np.asarray(opp, dtype=float).reshape(-1, 2), FIELD, SPEEDS, list(errors))


def test_opponent_standing_on_the_line_intercepts() -> None:
    out = kick([0, 0], [4, 0], [4, 0], [[2, 0]])
    assert out.outcome[0] == INTERCEPTED and out.interceptor[0] == 0
    # it meets the ball when 2 - 6 t = 2 t + r: t = (2 - r) / 8
    assert out.time[0] == pytest.approx((2 - CAPTURE_RADIUS) / 8)


def test_opponent_far_behind_the_passer_never_intercepts() -> None:
    out = kick([0, 0], [4, 0], [4, 0], [[-6, 0]], errors=np.linspace(-0.1, 0.1, 21))
    assert np.all(out.outcome == COMPLETED)
    assert np.all(np.isinf(out.opponent_times))


def test_no_opponents_no_error_completes_inside_the_field() -> None:
    rng = np.random.default_rng(0)
    a = rng.uniform([-7, -4.5], [7, 4.5], size=(200, 2))
    b = rng.uniform([-7, -4.5], [7, 4.5], size=(200, 2))
    out = simulate_kicks(a, b, b, np.zeros((200, 0, 2)), FIELD, SPEEDS, np.zeros((200, 1)))
    assert np.all(out.outcome == COMPLETED)
    assert np.all(FIELD.contains(out.point[:, 0]))
    # the receiver runs toward the ball: it gets it no later than at its spot
    assert np.all(out.time[:, 0] <= np.hypot(*(b - a).T) / SPEEDS.ball + 1e-12)


def test_pass_aimed_off_the_field_goes_out() -> None:
    out = kick([6, 0], [7.4, 4.9], [20, 30], [])
    assert out.outcome[0] == OUT
    assert out.time[0] == pytest.approx(exit_times([6, 0], out.velocity, FIELD)[0])


def test_exit_times_by_hand() -> None:
    t = exit_times([[1.0, 1.0]], [[[6.0, 0.0], [0.0, -2.0], [-3.0, 4.0]]], FIELD)
    np.testing.assert_allclose(t, [[6.5 / 6, 3.0, 1.0]])


def test_robot_already_within_reach() -> None:
    t = reach_times([[0.05, 0.0]], [0.0, 0.0], [[6.0, 0.0]], 2.0)
    assert t[0, 0] == 0.0


@settings(max_examples=200, deadline=None)
@given(
    r=st.tuples(st.floats(-8, 8), st.floats(-5, 5)),
    angle=st.floats(-np.pi, np.pi),
    vb=st.floats(3.0, 8.0),
    vp=st.floats(0.5, 2.9),
)
def test_closed_form_matches_a_time_stepped_search(
    r: tuple[float, float], angle: float, vb: float, vp: float
) -> None:
    v = np.array([np.cos(angle), np.sin(angle)]) * vb
    t = reach_times(np.array([r]), np.zeros(2), v[None], vp)[0, 0]
    ts = np.linspace(0, 10, 200_001)
    gap = np.hypot(r[0] - v[0] * ts, r[1] - v[1] * ts) - (vp * ts + CAPTURE_RADIUS)
    hit = np.flatnonzero(gap <= 0)
    if hit.size == 0:
        assert np.isinf(t) or t > 10 - 1e-4
    else:
        assert t == pytest.approx(ts[hit[0]], abs=1e-4 + 1e-4 * ts[hit[0]])


def test_simulate_pass_is_reproducible_and_animatable() -> None:
    s = fuzzypass.random_scenario(5)
    p = fuzzypass.plan(s)
    r1 = simulate_pass(s, p.best.receiver, p.best.pass_point, rng=42)
    r2 = simulate_pass(s, p.best.receiver, p.best.pass_point, rng=42)
    assert r1 == r2 and r1.seed == 42
    assert r1.outcome in ("completed", "intercepted", "out")
    assert {(r.side, r.id) for r in r1.runs} == {("team", p.best.receiver)} | {
        ("opponents", int(i)) for i in s.opponent_ids
    }
    if r1.outcome == "intercepted":
        assert r1.interceptor is not None
    d = r1.to_dict()
    assert d["seed"] == 42 and len(d["runs"]) == 1 + len(s.opponent_ids)
    with pytest.raises(ValueError, match="receiver"):
        simulate_pass(s, s.possessor, None, rng=0)
    with pytest.raises(TypeError, match="seed"):
        simulate_pass(s, p.best.receiver, None, rng=None)  # type: ignore[arg-type]
