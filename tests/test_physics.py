from __future__ import annotations

import dataclasses
import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fuzzypass
from fuzzypass.physics import (
    PHYSICS,
    BallModel,
    PaperPhysics,
    RealisticPhysics,
    RobotModel,
    get_physics,
    physics_from_dict,
)
from fuzzypass.world import BALL_RADIUS, ROBOT_RADIUS, Scenario, ScenarioError, SceneBatch

# -- the ball ---------------------------------------------------------------------------------


def stepped_ball(
    ball: BallModel, v0: float, dt: float, every: int
) -> tuple[list[float], list[float], list[float]]:
    """Explicit time stepping of the two-phase ball: times, distances and speeds every ``every`` steps.

    The deceleration is chosen from the state (sliding while faster than k_switch * v0); the step
    that crosses the switch speed or zero is split there (event location), and the position
    advances by each part's mean speed.
    """
    switch = ball.k_switch * v0
    x, v, t, n = 0.0, v0, 0.0, 0
    ts, xs, vs = [0.0], [0.0], [v0]
    while v > 0.0:
        left = dt
        while left > 0.0 and v > 0.0:
            sliding = v > switch
            a = ball.acc_slide if sliding else ball.acc_roll
            floor = switch if sliding else 0.0
            h = min(left, (floor - v) / a)  # up to the event, if it comes within the step
            v_new = floor if h < left else v + a * h
            x += 0.5 * (v + v_new) * h
            v, left, t = v_new, left - h, t + h
        n += 1
        if n % every == 0:
            ts.append(t)
            xs.append(x)
            vs.append(v)
    ts.append(t)
    xs.append(x)
    vs.append(v)
    return ts, xs, vs


@pytest.mark.parametrize(
    ("ball", "v0"),
    [
        (BallModel(), 6.5),
        (BallModel(), 2.0),
        (BallModel(acc_slide=-4.0, acc_roll=-1.0, k_switch=0.7), 5.0),
        (BallModel(acc_slide=-3.0, acc_roll=-0.8, k_switch=1.0), 3.0),  # no sliding phase
    ],
)
def test_ball_closed_form_matches_time_stepping_at_1e5_s(ball: BallModel, v0: float) -> None:
    ts, xs, vs = (np.array(a) for a in stepped_ball(ball, v0, dt=1e-5, every=2000))
    assert np.abs(ball.distance(v0, ts) - xs).max() < 1e-6
    assert np.abs(ball.speed(v0, ts) - vs).max() < 1e-6
    assert abs(float(ball.reach(v0)) - xs[-1]) < 1e-6
    assert abs(float(ball.stop_time(v0)) - ts[-1]) < 1e-6
    # time_to and speed_at invert the stepped trajectory where the ball still moves (a time error is
    # a distance error over the speed)
    moving = vs > 0.05
    assert np.abs(ball.time_to(v0, xs[moving]) - ts[moving]).max() < 1e-6
    assert np.abs(ball.speed_at(v0, xs[moving]) - vs[moving]).max() < 1e-6


ball_models = st.builds(
    BallModel,
    acc_slide=st.floats(-10.0, -0.5),
    acc_roll=st.floats(-2.0, -0.05),
    k_switch=st.floats(0.05, 1.0),
)


@given(ball_models, st.floats(0.1, 10.0), st.floats(0.0, 1.0))
def test_ball_time_to_and_distance_are_inverse(ball: BallModel, v0: float, frac: float) -> None:
    d = frac * float(ball.reach(v0))
    t = ball.time_to(v0, d)
    assert math.isfinite(t)
    assert float(ball.distance(v0, t)) == pytest.approx(d, abs=1e-9, rel=1e-9)
    t_back = 0.99 * frac * float(ball.stop_time(v0))  # away from the stop, where speed -> 0
    assert float(ball.time_to(v0, ball.distance(v0, t_back))) == pytest.approx(t_back, abs=1e-9, rel=1e-7)


@given(ball_models, st.floats(0.0, 30.0), st.floats(0.0, 6.0))
def test_kick_speed_for_arrives_with_exactly_v_receive(ball: BallModel, d: float, v_r: float) -> None:
    v0 = ball.kick_speed_for(d, v_r)
    assert float(v0) >= v_r
    # squared: near a stop the speed is sqrt(2 |acc| * distance left), so rounding of v0 shows as sqrt(eps)
    assert float(ball.speed_at(v0, d)) ** 2 == pytest.approx(
        v_r**2, abs=1e-9 * (1 + float(v0) ** 2), rel=1e-9
    )
    if v_r > 1e-3:  # it gets there (a ball that should stop at d may stop an ulp short)
        assert math.isfinite(ball.time_to(v0, d))


def test_kick_speed_for_is_continuous_across_the_phase_boundary() -> None:
    ball = BallModel()
    v_r = 2.5
    # the arrival switches from sliding to rolling where v_r == k * v0, i.e. at the switch distance of v0 = v_r / k
    v0_switch = v_r / ball.k_switch
    d_switch = (v_r**2 - v0_switch**2) / (2 * ball.acc_slide)
    d = d_switch + np.array([-1e-9, 0.0, 1e-9])
    v0 = ball.kick_speed_for(d, v_r)
    assert np.abs(v0 - v0_switch).max() < 1e-8
    assert np.abs(ball.speed_at(v0, d) - v_r).max() < 1e-9


def test_ball_at_the_phase_boundary_at_zero_and_past_the_stop() -> None:
    ball = BallModel()
    v0 = 5.0
    v1 = ball.k_switch * v0
    t1 = (v1 - v0) / ball.acc_slide
    d1 = (v1**2 - v0**2) / (2 * ball.acc_slide)
    eps = 1e-9
    # continuous at the switch, from both sides, in every function
    assert np.abs(np.diff(ball.distance(v0, [t1 - eps, t1, t1 + eps]))).max() < 1e-8
    assert np.abs(np.diff(ball.speed(v0, [t1 - eps, t1, t1 + eps]))).max() < 1e-8
    assert np.abs(ball.time_to(v0, [d1 - eps, d1, d1 + eps]) - t1).max() < 1e-8
    assert np.abs(ball.speed_at(v0, [d1 - eps, d1, d1 + eps]) - v1).max() < 1e-8
    # d = 0 and t = 0
    assert float(ball.time_to(v0, 0.0)) == 0.0
    assert float(ball.time_to(0.0, 0.0)) == 0.0
    assert float(ball.speed_at(v0, 0.0)) == v0
    assert float(ball.distance(v0, 0.0)) == 0.0
    # the stop and past it
    reach, stop = float(ball.reach(v0)), float(ball.stop_time(v0))
    assert float(ball.time_to(v0, reach)) == pytest.approx(stop, rel=1e-12)
    assert ball.time_to(v0, [reach * (1 + 1e-12), reach + 1.0, np.inf]).tolist() == [np.inf] * 3
    assert ball.speed_at(v0, [reach, reach + 1.0]).tolist() == [0.0, 0.0]
    assert ball.distance(v0, [stop, stop + 1.0, np.inf]).tolist() == [reach] * 3
    assert ball.speed(v0, [stop, stop + 5.0]).tolist() == [0.0, 0.0]
    # a ball not kicked goes nowhere (and no division warning: warnings are errors here)
    assert ball.time_to(0.0, [0.5]).tolist() == [np.inf]
    assert float(ball.reach(0.0)) == 0.0


def test_ball_functions_broadcast_their_arguments() -> None:
    ball = BallModel()
    v0 = np.array([1.0, 3.0, 6.0])[:, None]
    d = np.linspace(0.0, 10.0, 5)[None, :]
    t = ball.time_to(v0, d)
    assert t.shape == (3, 5)
    assert ball.speed_at(v0, d).shape == (3, 5)
    assert ball.distance(v0, t).shape == (3, 5)
    assert ball.kick_speed_for(d, np.array([1.0, 2.5])[:, None]).shape == (2, 5)
    one = ball.time_to(6.0, 2.5)
    assert float(one) == pytest.approx(float(t[2, 1]))


# -- the robots --------------------------------------------------------------------------------


robot_models = st.builds(RobotModel, a_max=st.floats(0.5, 10.0), v_max=st.floats(0.3, 6.0))


@given(robot_models, st.floats(0.0, 20.0), st.floats(0.0, 1.0))
def test_robot_time_to_and_distance_are_inverse(robot: RobotModel, d: float, delay: float) -> None:
    t = robot.time_to(d, delay)
    assert float(robot.distance(t, delay)) == pytest.approx(d, abs=1e-9, rel=1e-9)
    assert float(robot.time_to(robot.distance(t, delay), delay)) == pytest.approx(float(t), rel=1e-9)


def test_robot_accelerates_then_cruises() -> None:
    robot = RobotModel(a_max=3.0, v_max=2.0)
    t_acc, d_acc = 2.0 / 3.0, 2.0**2 / 6.0
    assert float(robot.time_to(d_acc, 0.0)) == pytest.approx(t_acc)
    assert float(robot.time_to(d_acc + 2.0, 0.1)) == pytest.approx(0.1 + t_acc + 1.0)
    assert float(robot.time_to(0.06, 0.0)) == pytest.approx(0.2)  # 0.5 * 3 * 0.2^2
    assert robot.time_to([0.0, -1.0], 0.3).tolist() == [0.3, 0.3]
    assert robot.distance([0.0, 0.3, 0.2], 0.3).tolist() == [0.0, 0.0, 0.0]
    assert float(robot.distance(np.inf, 0.3)) == np.inf


@given(robot_models, st.floats(0.0, 15.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_a_larger_delay_never_shortens_a_time_and_a_faster_robot_never_lengthens_one(
    robot: RobotModel, d: float, delay: float, more: float
) -> None:
    t = float(robot.time_to(d, delay))
    assert float(robot.time_to(d, delay + more)) >= t
    quicker = RobotModel(a_max=robot.a_max * (1 + more), v_max=robot.v_max)
    faster = RobotModel(a_max=robot.a_max, v_max=robot.v_max * (1 + more))
    assert float(quicker.time_to(d, delay)) <= t
    assert float(faster.time_to(d, delay)) <= t
    p = RealisticPhysics(robot=robot)
    assert float(p.robot_time(d, delay + more)) >= float(p.robot_time(d, delay))
    assert float(RealisticPhysics(robot=faster).robot_time(d, delay)) <= float(p.robot_time(d, delay))


# -- the realistic physics -------------------------------------------------------------------------


def test_kick_speed_is_the_fastest_controllable_kick_capped_at_the_maximum() -> None:
    p = RealisticPhysics()
    reach_max = float(p.ball.reach(p.v_kick_max))
    d = np.array([0.0, 1.0, 4.0, 20.0, reach_max, reach_max * (1 + 1e-9), 40.0])
    v0, ok = p.kick_speed(d)
    assert ok.tolist() == [True, True, True, True, True, False, False]
    arrive = p.ball.speed_at(v0, d)
    uncapped = v0 < p.v_kick_max
    assert uncapped[:3].all() and not uncapped[3:].any()
    assert np.abs(arrive[uncapped] - p.v_receive).max() < 1e-9  # exactly v_receive where not capped
    assert (arrive[~uncapped] < p.v_receive).all()  # slower where capped
    assert (v0[~uncapped] == p.v_kick_max).all()
    assert np.isfinite(p.ball_time(d[ok], v0[ok])).all()
    assert np.isinf(p.ball_time(d[~ok], v0[~ok])).all()


def test_robot_time_counts_from_touching_the_ball() -> None:
    p = RealisticPhysics()
    assert p.touch == ROBOT_RADIUS + BALL_RADIUS
    assert p.robot_time([0.0, p.touch], 0.2).tolist() == [0.2, 0.2]
    assert float(p.robot_time(p.touch + 1.0, 0.2)) == pytest.approx(float(p.robot.time_to(1.0, 0.2)))
    assert float(p.receiver_time(3.0)) == float(p.robot_time(3.0, p.delay_receiver))
    assert float(p.opponent_time(3.0)) == float(p.robot_time(3.0, p.delay_opponent))
    bigger = RealisticPhysics(robot_radius=0.2)
    assert float(bigger.robot_time(1.0, 0.0)) < float(p.robot_time(1.0, 0.0))


def test_paper_physics_is_distance_over_speed() -> None:
    p = PaperPhysics()
    assert p.ball_time([3.0, 6.0], 6.0).tolist() == [0.5, 1.0]
    assert p.robot_time(3.0, 2.0).item() == 1.5
    assert p.to_dict() == {"model": "paper"}
    assert PaperPhysics.from_dict({"model": "paper"}) == p
    assert PaperPhysics.from_dict({}) == p


# -- parameters: every bad one named ------------------------------------------------------------


def realistic(**changes: Any) -> dict[str, Any]:
    out = RealisticPhysics().to_dict()
    for key, value in changes.items():
        part, _, name = key.partition("__")
        if name:
            out[part][name] = value
        else:
            out[key] = value
    return out


BAD: list[tuple[dict[str, Any], str]] = [
    (realistic(ball__acc_slide=1.0), r"^physics\.ball\.acc_slide: 1\.0 must be negative"),
    (realistic(ball__acc_slide=0.0), r"^physics\.ball\.acc_slide: 0\.0 must be negative"),
    (realistic(ball__acc_slide=-0.0), r"^physics\.ball\.acc_slide: 0\.0 must be negative"),
    (realistic(ball__acc_roll=0.35), r"^physics\.ball\.acc_roll: 0\.35 must be negative"),
    (realistic(ball__acc_roll=0), r"^physics\.ball\.acc_roll: 0\.0 must be negative"),
    (realistic(ball__acc_roll=-1e6), r"^physics\.ball\.acc_roll: -1000000\.0 is too large"),
    (realistic(ball__k_switch=0.0), r"^physics\.ball\.k_switch: 0\.0 must be in \(0, 1\]"),
    (realistic(ball__k_switch=1.01), r"^physics\.ball\.k_switch: 1\.01 must be in \(0, 1\]"),
    (realistic(ball__k_switch=-0.5), r"^physics\.ball\.k_switch: -0\.5 must be in \(0, 1\]"),
    (realistic(ball__k_switch=float("nan")), r"^physics\.ball\.k_switch: nan is not a finite number"),
    (realistic(ball__acc_slide=float("-inf")), r"^physics\.ball\.acc_slide: -inf is not a finite number"),
    (realistic(ball__acc_slide="-3"), r'^physics\.ball\.acc_slide: expected a number, got "-3"'),
    (realistic(ball__acc_slide=True), r"^physics\.ball\.acc_slide: expected a number, got true"),
    (realistic(robot__a_max=0.0), r"^physics\.robot\.a_max: 0\.0 must be positive"),
    (realistic(robot__a_max=-3.0), r"^physics\.robot\.a_max: -3\.0 must be positive"),
    (realistic(robot__v_max=-0.0), r"^physics\.robot\.v_max: -0\.0 must be positive"),
    (realistic(robot__v_max=float("nan")), r"^physics\.robot\.v_max: nan is not a finite number"),
    (realistic(robot__v_max=float("inf")), r"^physics\.robot\.v_max: inf is not a finite number"),
    (
        realistic(v_receive=7.0),
        r"^physics\.v_receive: 7\.0 is faster than the fastest kick v_kick_max \(6\.5\)",
    ),
    (realistic(v_receive=0.0), r"^physics\.v_receive: 0\.0 must be positive"),
    (realistic(v_receive=-1.0), r"^physics\.v_receive: -1\.0 must be positive"),
    (
        realistic(v_kick_max=2.0),
        r"^physics\.v_receive: 2\.5 is faster than the fastest kick v_kick_max \(2\.0\)",
    ),
    (realistic(v_kick_max=0.0), r"^physics\.v_kick_max: 0\.0 must be positive"),
    (realistic(v_kick_max=float("nan")), r"^physics\.v_kick_max: nan is not a finite number"),
    (realistic(delay_receiver=-0.01), r"^physics\.delay_receiver: -0\.01 must not be negative"),
    (realistic(delay_opponent=-1), r"^physics\.delay_opponent: -1\.0 must not be negative"),
    (realistic(delay_opponent=float("nan")), r"^physics\.delay_opponent: nan is not a finite number"),
    (realistic(delay_opponent=1e9), r"^physics\.delay_opponent: 1000000000\.0 is too large"),
    (realistic(ball_radius=-0.02), r"^physics\.ball_radius: -0\.02 must not be negative"),
    (realistic(robot_radius=0.0), r"^physics\.robot_radius: 0\.0 must be positive"),
    (
        {**realistic(), "gravity": 9.8},
        r"^physics\.gravity: unknown key \(allowed: model, ball, robot, v_receive",
    ),
    (realistic(ball={"acc_slide": -3, "mu": 0.1}), r"^physics\.ball\.mu: unknown key \(allowed: acc_slide"),
    (realistic(robot={"vmax": 2}), r"^physics\.robot\.vmax: unknown key \(allowed: a_max, v_max\)"),
    (realistic(ball=[1, 2]), r"^physics\.ball: expected an object, got \[1, 2\]"),
    (realistic(robot=None), r"^physics\.robot: expected an object, got null"),
    ({"v_receive": 2.0}, r"^physics\.model: missing \(one of: paper, realistic\)"),
    ({"model": "fast"}, r'^physics\.model: unknown model "fast" \(known: paper, realistic\)'),
    ({"model": 3}, r"^physics\.model: unknown model 3 \(known: paper, realistic\)"),
    ({"model": "paper", "v_receive": 2.0}, r"^physics\.v_receive: unknown key \(allowed: model\)"),
]


@pytest.mark.parametrize(("obj", "message"), BAD)
def test_every_bad_physics_parameter_is_refused_by_name(obj: dict[str, Any], message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        physics_from_dict(obj)


def test_bad_parameters_in_code_are_named_too_and_nothing_is_clamped() -> None:
    with pytest.raises(ScenarioError, match=r"^acc_roll: 0\.1 must be negative"):
        BallModel(acc_roll=0.1)
    with pytest.raises(ScenarioError, match=r"^v_max: 0\.0 must be positive"):
        RobotModel(v_max=0.0)
    with pytest.raises(ScenarioError, match=r"^delay_receiver: -0\.1 must not be negative"):
        RealisticPhysics(delay_receiver=-0.1)
    with pytest.raises(ScenarioError, match=r"^ball: expected a BallModel"):
        RealisticPhysics(ball=RobotModel())  # type: ignore[arg-type]
    with pytest.raises(ScenarioError, match=r"^v_receive: 6\.6 is faster"):
        RealisticPhysics(v_receive=6.6)
    assert RealisticPhysics(v_receive=6.5).v_receive == 6.5  # the cap itself is allowed
    assert BallModel(k_switch=1).k_switch == 1.0


def test_minus_zero_delay_is_zero() -> None:
    p = RealisticPhysics(delay_receiver=-0.0, delay_opponent=-0.0, ball_radius=-0.0)
    for value in (p.delay_receiver, p.delay_opponent, p.ball_radius):
        assert value == 0.0 and math.copysign(1.0, value) == 1.0
    assert '"delay_receiver": 0.0' in json.dumps(p.to_dict())


# -- the scene file's "physics" object -----------------------------------------------------------


def test_physics_to_dict_from_dict_round_trip() -> None:
    custom = RealisticPhysics(
        ball=BallModel(acc_slide=-2.5, acc_roll=-0.26, k_switch=0.7),
        robot=RobotModel(a_max=4.0, v_max=3.0),
        v_receive=2.0,
        v_kick_max=6.0,
        delay_receiver=0.0,
        delay_opponent=0.15,
        ball_radius=0.02,
        robot_radius=0.085,
    )
    for p in (custom, RealisticPhysics(), PaperPhysics()):
        text = json.dumps(p.to_dict())
        assert physics_from_dict(json.loads(text)) == p
    # every key optional but the model; integers are numbers
    assert physics_from_dict({"model": "realistic", "robot": {"v_max": 3}}) == RealisticPhysics(
        robot=RobotModel(v_max=3.0)
    )
    assert physics_from_dict({"model": "realistic"}) == PHYSICS["realistic"]
    with pytest.raises(ScenarioError, match=r'^physics\.model: expected "realistic", got "paper"'):
        RealisticPhysics.from_dict({"model": "paper"})
    with pytest.raises(ScenarioError, match=r"^scene\.physics\.ball\.k_switch: "):
        physics_from_dict(realistic(ball__k_switch=2), path="scene.physics")


SCENE: dict[str, Any] = {
    "field": "paper",
    "speeds": {"ball": 6.0, "robot": 2.0},
    "team": [{"id": 1, "x": -4.0, "y": 0.5}, {"id": 2, "x": 1.0, "y": 2.0}],
    "opponents": [{"id": 1, "x": 3.0, "y": -1.0}],
    "possessor": 1,
}


def test_scene_file_reads_and_writes_its_physics_object() -> None:
    plain = Scenario.from_dict(SCENE)
    assert plain.physics is None
    assert "physics" not in plain.to_dict()
    assert list(plain.to_dict()) == ["field", "speeds", "team", "opponents", "possessor"]

    obj = {**SCENE, "physics": {"model": "realistic", "v_receive": 2.0, "robot": {"a_max": 4}}}
    s = Scenario.from_json(json.dumps(obj))
    assert s.physics == RealisticPhysics(v_receive=2.0, robot=RobotModel(a_max=4.0))
    assert s != plain
    again = Scenario.from_json(s.to_json())
    assert again == s and again.physics == s.physics
    assert s.to_dict()["physics"] == s.physics.to_dict()

    paper = Scenario.from_dict({**SCENE, "physics": {"model": "paper"}})
    assert paper.physics == PaperPhysics()
    assert paper.to_dict()["physics"] == {"model": "paper"}
    assert Scenario.from_json(paper.to_json()) == paper


@pytest.mark.parametrize(("obj", "message"), BAD[::4])
def test_scene_file_names_the_bad_physics_field(obj: dict[str, Any], message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        Scenario.from_json(json.dumps({**SCENE, "physics": obj}))


def test_scene_file_refuses_a_physics_that_is_not_an_object() -> None:
    with pytest.raises(ScenarioError, match=r'^physics: expected an object, got "realistic"'):
        Scenario.from_dict({**SCENE, "physics": "realistic"})
    with pytest.raises(ScenarioError, match=r"^physics: expected a physics model or None"):
        dataclasses.replace(Scenario.from_dict(SCENE), physics="realistic")


def test_batches_carry_the_physics_of_their_scenes() -> None:
    s = Scenario.from_dict({**SCENE, "physics": {"model": "realistic"}})
    batch = SceneBatch.of([s, s.with_possessor(2)])
    assert batch.physics == s.physics
    assert batch.scenario(1).physics == s.physics
    assert SceneBatch.one(s).physics is s.physics
    assert batch[1:].physics == s.physics
    with pytest.raises(ValueError, match="physics differ"):
        SceneBatch.of([s, Scenario.from_dict(SCENE)])


# -- the registry ----------------------------------------------------------------------------------


def test_physics_registry_is_read_only_and_get_physics_names_the_choices() -> None:
    assert list(PHYSICS) == ["paper", "realistic"]
    with pytest.raises(TypeError):
        PHYSICS["mine"] = PaperPhysics()  # type: ignore[index]
    assert get_physics(None) is PHYSICS["paper"]
    assert get_physics("realistic") is PHYSICS["realistic"]
    mine = RealisticPhysics(v_receive=1.5)
    assert get_physics(mine) is mine
    with pytest.raises(ValueError, match=r"unknown physics 'rolling' \(known: paper, realistic\)"):
        get_physics("rolling")
    with pytest.raises(TypeError):
        get_physics(3)  # type: ignore[arg-type]
    assert PHYSICS["paper"].name == "paper" and PHYSICS["realistic"].name == "realistic"


def test_physics_is_exported_from_the_package() -> None:
    assert fuzzypass.RealisticPhysics is RealisticPhysics
    assert fuzzypass.PaperPhysics is PaperPhysics
    assert fuzzypass.BallModel is BallModel
    assert fuzzypass.RobotModel is RobotModel
    assert fuzzypass.PHYSICS is PHYSICS
    assert fuzzypass.get_physics is get_physics


@given(st.lists(st.floats(0.0, 40.0), min_size=1, max_size=20))
def test_kick_is_kick_speed_ball_time_and_speed_at_in_one(d: list[float]) -> None:
    p = RealisticPhysics(v_receive=2.0, ball=BallModel(acc_roll=-0.5))
    k = p.kick(d)
    v0, ok = p.kick_speed(d)
    np.testing.assert_array_equal(k.speed, v0)
    np.testing.assert_array_equal(k.ok, ok)
    np.testing.assert_array_equal(k.time, p.ball_time(d, v0))
    np.testing.assert_allclose(k.receive_speed, p.ball.speed_at(v0, d), atol=1e-9)
    assert (k.receive_speed <= p.v_receive).all()
    assert np.isinf(k.time[~k.ok]).all() and (k.receive_speed[~k.ok] == 0).all()


@given(ball_models, st.floats(0.1, 8.0), st.floats(0.0, 2.0), st.floats(0.0, 30.0), st.floats(0.0, 5.0))
def test_a_harder_kick_never_arrives_later_or_slower_and_a_longer_pass_never_needs_a_softer_kick(
    ball: BallModel, v0: float, more: float, d: float, further: float
) -> None:
    ulps = 1 + 1e-12  # rounding may differ in the last digits between two nearly equal arguments
    assert float(ball.time_to(v0 + more, d)) <= float(ball.time_to(v0, d)) * ulps
    assert float(ball.speed_at(v0 + more, d)) * ulps >= float(ball.speed_at(v0, d))
    assert float(ball.time_to(v0, d + further)) * ulps >= float(ball.time_to(v0, d))
    p = RealisticPhysics(ball=ball)
    (near, far), (ok_near, ok_far) = p.kick_speed([d, d + further])
    assert far * ulps >= near and (ok_near or not ok_far)
