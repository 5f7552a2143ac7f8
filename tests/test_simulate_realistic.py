"""The simulator under realistic physics: against brute-force time stepping, and its edge cases."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzypass.physics import RealisticPhysics, RobotModel
from fuzzypass.simulate import COMPLETED, INTERCEPTED, OUT, STOPPED, simulate_kicks, simulate_pass
from fuzzypass.util import FloatArray
from fuzzypass.world import Field, Scenario, Speeds

FIELD = Field(12.0, 9.0, 1.8)
PHYS = RealisticPhysics()


def reference(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    o: FloatArray,
    err: FloatArray,
    phys: RealisticPhysics,
    dt: float,
) -> tuple[np.ndarray, FloatArray]:
    """Brute force: step time by ``dt`` and stop at the first step where a robot is within reach.

    a, b, c (n, 2); o (n, m, 2); err (n,). Returns the outcome codes and end times (n,).
    """
    n = a.shape[0]
    heading = np.arctan2(c[:, 1] - a[:, 1], c[:, 0] - a[:, 0]) + err
    u = np.stack([np.cos(heading), np.sin(heading)], axis=-1)
    v0, _ = phys.kick_speed(np.hypot(*(c - a).T))
    half = np.array([FIELD.half_length, FIELD.half_width])
    robots = np.concatenate([b[:, None, :], o], axis=1)  # receiver first
    delays = np.array([phys.delay_receiver] + [phys.delay_opponent] * o.shape[1])
    outcome = np.full(n, -1)
    end = np.full(n, np.nan)
    t_stop = phys.ball.stop_time(v0)
    t = 0.0
    while np.any(outcome < 0):
        p = a + u * phys.ball.distance(v0, t)[:, None]
        rho = phys.robot.distance(t, delays) + phys.touch  # (m + 1,)
        near = np.hypot(*(robots - p[:, None, :]).transpose(2, 0, 1)) <= rho
        off = np.any(np.abs(p) > half, axis=1)
        todo = outcome < 0
        first = np.where(near.any(axis=1), np.argmax(near, axis=1), -1)
        outcome = np.where(todo & (first == 0), COMPLETED, outcome)
        outcome = np.where(todo & (first > 0), INTERCEPTED, outcome)
        outcome = np.where(todo & (first < 0) & off, OUT, outcome)
        outcome = np.where(todo & (first < 0) & ~off & (t > t_stop), STOPPED, outcome)
        end = np.where(todo & (outcome >= 0), t, end)
        t += dt
    return outcome, end


def random_kicks(n: int, m: int, seed: int) -> tuple[FloatArray, ...]:
    rng = np.random.default_rng(seed)
    lo, hi = [-6.0, -4.5], [6.0, 4.5]
    a = rng.uniform(lo, hi, (n, 2))
    b = rng.uniform(lo, hi, (n, 2))
    c = np.clip(b + rng.normal(0.0, 0.8, (n, 2)), lo, hi)
    o = rng.uniform(lo, hi, (n, m, 2))
    err = rng.normal(0.0, np.radians(4.0), n)
    return a, b, c, o, err


def test_simulator_matches_brute_force_time_stepping_on_random_kicks() -> None:
    a, b, c, o, err = random_kicks(3000, 3, seed=11)
    res = simulate_kicks(a, b, c, o, FIELD, Speeds(), err[:, None], physics=PHYS)
    ref, t_ref = reference(a, b, c, o, err, PHYS, dt=1e-3)
    got = res.outcome[:, 0]
    assert set(np.unique(ref)) >= {COMPLETED, INTERCEPTED}
    assert np.mean(got != ref) < 0.005
    same = got == ref
    # where they agree, the end time agrees to the reference's step (plus a step for the first touch)
    assert np.all(np.abs(res.time[same, 0] - t_ref[same]) <= 2e-3)


def test_paper_physics_is_the_default_and_unchanged() -> None:
    a, b, c, o, err = random_kicks(400, 3, seed=2)
    errors = err.reshape(-1, 1)
    default = simulate_kicks(a, b, c, o, FIELD, Speeds(), errors)
    named = simulate_kicks(a, b, c, o, FIELD, Speeds(), errors, physics="paper")
    for name in ("outcome", "time", "point", "receiver_time", "opponent_times", "velocity"):
        np.testing.assert_array_equal(getattr(default, name), getattr(named, name))
    real = simulate_kicks(a, b, c, o, FIELD, Speeds(), errors, physics="realistic")
    assert np.mean(np.abs(real.time - default.time) > 1e-3) > 0.5  # the physics switch switches


def test_simulate_pass_is_deterministic_with_a_seed() -> None:
    s = Scenario.from_json(
        '{"team": [{"id": 1, "x": -2, "y": 0}, {"id": 2, "x": 3, "y": 1}], '
        '"opponents": [{"id": 1, "x": 1, "y": 0.8}, {"id": 2, "x": 4, "y": -2}], "possessor": 1}'
    )
    first = simulate_pass(s, 2, (3.2, 1.1), rng=7, physics="realistic").to_dict()
    assert first == simulate_pass(s, 2, (3.2, 1.1), rng=7, physics="realistic").to_dict()
    other = [simulate_pass(s, 2, (3.2, 1.1), rng=seed, physics="realistic").kick_error_deg for seed in (8, 9)]
    assert first["kick_error_deg"] not in other


def test_simulate_pass_uses_the_scene_physics_when_none_is_given() -> None:
    text = (
        '{"team": [{"id": 1, "x": 0, "y": 0}, {"id": 2, "x": 4, "y": 0}], "opponents": [], "possessor": 1%s}'
    )
    paper = Scenario.from_json(text % "")
    real = Scenario.from_json(text % ', "physics": {"model": "realistic", "delay_receiver": 0.3}')
    assert (
        simulate_pass(real, 2, None, rng=1).to_dict()
        == simulate_pass(paper, 2, None, rng=1, physics=real.physics).to_dict()
    )
    assert simulate_pass(real, 2, None, rng=1).time != simulate_pass(paper, 2, None, rng=1).time


def test_a_ball_kicked_to_the_receiver_standing_on_its_line_is_completed() -> None:
    # the receiver stands on the pass point, no kick error, an opponent far behind it
    out = simulate_kicks(
        [0.0, 0.0], [3.0, 0.0], [3.0, 0.0], [[-5.0, 4.0]], FIELD, Speeds(), [0.0], physics=PHYS
    )
    assert out.outcome.tolist() == [COMPLETED]
    # it touches where ball run + its own run + the touch distance make up the 3 m
    t = out.time[0]
    assert PHYS.ball.distance(out.velocity[0, 0], t) + PHYS.robot.distance(
        t, PHYS.delay_receiver
    ) + PHYS.touch == pytest.approx(3.0, abs=1e-5)  # the bisection: t_end / 2**24 s at <= 8.5 m/s


def test_a_ball_already_at_the_receivers_feet_is_completed_at_once() -> None:
    out = simulate_kicks(
        [0.0, 0.0], [0.05, 0.0], [1.0, 0.0], np.zeros((0, 2)), FIELD, Speeds(), [0.0], physics=PHYS
    )
    assert out.outcome.tolist() == [COMPLETED]
    assert out.time.tolist() == [0.0]


def test_a_kick_too_weak_to_reach_is_not_completed() -> None:
    # the kick reaches 5.6 m and stops in 5.5 s; a slow receiver gets 2.7 m towards it by then
    weak = RealisticPhysics(v_kick_max=3.0, v_receive=2.0, robot=RobotModel(a_max=1.0, v_max=0.5))
    assert weak.kick_speed(10.0)[1].tolist() is False
    out = simulate_kicks(
        [-5.5, 0.0], [5.0, 0.0], [5.0, 0.0], np.zeros((0, 2)), FIELD, Speeds(), [0.0], physics=weak
    )
    assert out.outcome.tolist() == [STOPPED]
    assert out.point[0, 0] == pytest.approx(-5.5 + weak.ball.reach(3.0) + 0.0)
    assert out.receiver_time.tolist() == [np.inf]
    # the same pass with the default (strong kick, quick robots) reaches the receiver
    strong = simulate_kicks(
        [-5.5, 0.0], [5.0, 0.0], [5.0, 0.0], np.zeros((0, 2)), FIELD, Speeds(), [0.0], physics=PHYS
    )
    assert strong.outcome.tolist() == [COMPLETED]


def test_a_ball_that_runs_off_the_field_untouched_is_out() -> None:
    out = simulate_kicks(
        [0.0, 0.0],
        [0.0, 4.0],
        [0.0, 4.0],
        np.zeros((0, 2)),
        FIELD,
        Speeds(),
        [np.radians(60.0)],
        physics=PHYS,
    )
    assert out.outcome.tolist() == [OUT]
    assert abs(out.point[0, 1]) <= FIELD.half_width + 1e-9
    assert max(abs(out.point[0, 0]) - FIELD.half_length, abs(out.point[0, 1]) - FIELD.half_width) > -1e-9


def test_absent_opponents_never_intercept() -> None:
    o = np.array([[[np.nan, np.nan], [1.5, 0.0]]])
    out = simulate_kicks([[0.0, 0.0]], [[4.0, 0.0]], [[4.0, 0.0]], o, FIELD, Speeds(), [[0.0]], physics=PHYS)
    assert out.outcome.tolist() == [[INTERCEPTED]]
    assert out.interceptor.tolist() == [[1]]
    assert out.opponent_times[0, 0, 0] == np.inf


def test_blocks_of_a_large_batch_give_the_same_outcomes(monkeypatch: pytest.MonkeyPatch) -> None:
    import fuzzypass.simulate as simulate

    a, b, c, o, err = random_kicks(60, 2, seed=5)
    errors = np.stack([err, -err, 0.5 * err], axis=1).reshape(20, 3, 3)
    shape = (20, 3)
    args = (a.reshape(*shape, 2), b.reshape(*shape, 2), c.reshape(*shape, 2), o.reshape(*shape, 2, 2))
    whole = simulate_kicks(*args, FIELD, Speeds(), errors, physics=PHYS)
    monkeypatch.setattr(simulate, "REALISTIC_BLOCK", 20)  # two passes a block
    blocks = simulate_kicks(*args, FIELD, Speeds(), errors, physics=PHYS)
    assert whole.outcome.shape == (20, 3, 3) and whole.opponent_times.shape == (20, 3, 3, 2)
    for name in ("outcome", "interceptor", "time", "point", "receiver_time", "opponent_times", "velocity"):
        np.testing.assert_array_equal(getattr(blocks, name), getattr(whole, name))


def test_a_realistic_pass_result_names_its_physics_and_a_paper_one_does_not() -> None:
    s = Scenario.from_json(
        '{"team": [{"id": 1, "x": 0, "y": 0}, {"id": 2, "x": 5, "y": 1}], "opponents": [], "possessor": 1}'
    )
    real = simulate_pass(s, 2, None, rng=3, physics=RealisticPhysics(v_receive=2.0))
    assert real.to_dict()["physics"] == RealisticPhysics(v_receive=2.0).to_dict()
    assert "physics" not in simulate_pass(s, 2, None, rng=3).to_dict()
    # the receiver's run ends where the slowing ball is when it touches it
    run = real.runs[0]
    speed = float(np.hypot(*real.velocity))
    travelled = float(RealisticPhysics(v_receive=2.0).ball.distance(speed, real.time))
    assert np.hypot(*np.subtract(run.target, real.start)) == pytest.approx(travelled)
    assert run.target == pytest.approx(real.point)


def test_simulator_matches_brute_force_with_weak_kicks_that_stop() -> None:
    weak = RealisticPhysics(
        v_kick_max=3.0, v_receive=2.0, robot=RobotModel(a_max=1.5, v_max=1.0), delay_opponent=0.3
    )
    a, b, c, o, err = random_kicks(1000, 2, seed=21)
    res = simulate_kicks(a, b, c, o, FIELD, Speeds(), err[:, None], physics=weak)
    ref, t_ref = reference(a, b, c, o, err, weak, dt=1e-3)
    got = res.outcome[:, 0]
    assert set(np.unique(ref)) >= {COMPLETED, INTERCEPTED, STOPPED}
    assert np.mean(got != ref) < 0.005
    same = got == ref
    assert np.all(np.abs(res.time[same, 0] - t_ref[same]) <= 2e-3)


def test_simulate_pass_keeps_the_scenes_own_parameters_for_the_same_models_name() -> None:
    s = Scenario.from_json(
        '{"team": [{"id": 1, "x": 0, "y": 0}, {"id": 2, "x": 5, "y": 1}], "opponents": [], "possessor": 1,'
        ' "physics": {"model": "realistic", "v_receive": 2.0}}'
    )
    named = simulate_pass(s, 2, None, rng=3, physics="realistic")
    assert named.to_dict()["physics"]["v_receive"] == 2.0
    assert named.to_dict() == simulate_pass(s, 2, None, rng=3).to_dict()
    assert (
        simulate_pass(s, 2, None, rng=3, physics=RealisticPhysics()).to_dict()["physics"]["v_receive"] == 2.5
    )
