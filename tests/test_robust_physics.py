"""Planning while the physics is uncertain: PhysicsRange, the robust rating, the CLI and the page."""

from __future__ import annotations

import argparse
import io
import json
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

import fuzzypass
from fuzzypass.cli import main
from fuzzypass.cli.options import UsageError, physics_of
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.model import PAPER
from fuzzypass.physics import PhysicsRange, RealisticPhysics, RobotModel, physics_from_dict
from fuzzypass.physics.ranges import KEYS, LEAGUE_RANGE, value_of, with_values
from fuzzypass.planner import _passers_and_receivers, decide
from fuzzypass.simulate import COMPLETED, INTERCEPTED, simulate_kicks
from fuzzypass.web import create_app
from fuzzypass.world import Scenario, ScenarioError, SceneBatch

LEAGUE = LEAGUE_RANGE  # the league's spread (README, "Planning while the physics is uncertain")
WHOLE = PhysicsRange.from_params({}, LEAGUE)


def run(*argv: str, stdin: str = "") -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(stdin))
    return code, out.getvalue(), err.getvalue()


def with_physics(scene: Scenario, physics: dict[str, Any]) -> dict[str, Any]:
    obj = scene.to_dict()
    obj["physics"] = physics
    return obj


# -- the value and the scene file ---------------------------------------------------------------


def test_the_league_range_its_middle_and_its_corners() -> None:
    n = WHOLE.nominal
    assert type(n) is RealisticPhysics and isinstance(WHOLE, RealisticPhysics)
    assert (n.ball.acc_roll, n.ball.acc_slide, n.ball.k_switch) == (-0.33, -3.35, 0.67)
    assert (n.opponent_robot.v_max, n.opponent_robot.a_max, n.delay_opponent) == (2.7, 2.5, 0.2)
    assert n.robot == RobotModel()  # ours are not in the range
    slow, fast = WHOLE.corners
    assert (slow.ball.acc_roll, slow.ball.acc_slide, slow.ball.k_switch) == (-0.40, -3.9, 0.64)
    assert (fast.ball.acc_roll, fast.ball.acc_slide, fast.ball.k_switch) == (-0.26, -2.8, 0.70)
    for c in (slow, fast):  # both with the fastest, most alert opponents
        assert (c.opponent_robot.v_max, c.opponent_robot.a_max, c.delay_opponent) == (3.2, 3.5, 0.15)
        assert c.robot == RobotModel() and c.delay_receiver == n.delay_receiver
    assert WHOLE.intervals == {k: LEAGUE[k] for k in KEYS if k in LEAGUE}


def test_robot_limits_time_the_opponents_only_when_they_have_none_of_their_own() -> None:
    ours = PhysicsRange.from_params({}, {"robot.v_max": [2.0, 3.0]})
    assert ours.opponent is None and [c.opponent_robot.v_max for c in ours.corners] == [3.0]
    theirs = PhysicsRange.from_params({"opponent.v_max": 2.4}, {"robot.v_max": [2.0, 3.0]})
    assert [c.opponent_robot.v_max for c in theirs.corners] == [2.4]  # a faster receiver only
    receiver = PhysicsRange.from_params({}, {"delay_receiver": [0.0, 0.1]})
    assert receiver.corners == ()  # only the receiver moves: the region is the nominal's


def test_the_scene_file_reads_and_writes_the_interval() -> None:
    scene = fuzzypass.random_scenario(4, "ssl-a")
    obj = with_physics(
        scene,
        {
            "model": "realistic",
            "ball": {"acc_roll": -0.3},
            "interval": {"ball.acc_roll": [-0.40, -0.26], "opponent.v_max": [2.2, 3.2]},
        },
    )
    s = Scenario.from_dict(obj)
    assert isinstance(s.physics, PhysicsRange)
    assert s.physics.ball.acc_roll == -0.3  # given: kept
    assert s.physics.opponent_robot.v_max == 2.7  # not given: the middle
    text = s.to_json()
    assert json.loads(text)["physics"]["interval"] == {
        "ball.acc_roll": [-0.4, -0.26],
        "opponent.v_max": [2.2, 3.2],
    }
    again = Scenario.from_json(text)
    assert again == s and again.to_json() == text
    # a file without the interval: the same bytes back, and plain realistic physics
    plain = Scenario.from_dict(with_physics(scene, {"model": "realistic", "robot": {"v_max": 3}}))
    assert type(plain.physics) is RealisticPhysics
    assert Scenario.from_json(plain.to_json()).to_json() == plain.to_json()
    assert "interval" not in plain.to_json()
    for path in ("docs/example-scene.json",):
        with open(path, encoding="utf-8") as fh:
            original = fh.read()
        assert Scenario.from_json(original).to_json() == Scenario.from_json(original).to_json()


@pytest.mark.parametrize(
    ("interval", "message"),
    [
        (
            {"ball.acc_rol": [-0.4, -0.3]},
            "physics.interval.ball.acc_rol: unknown key (allowed: ball.acc_slide",
        ),
        ({"ball.acc_roll": -0.3}, "physics.interval.ball.acc_roll: expected [low, high], got -0.3"),
        ({"ball.acc_roll": [-0.3]}, "physics.interval.ball.acc_roll: expected [low, high]"),
        ({"ball.acc_roll": [-0.3, "x"]}, "physics.interval.ball.acc_roll[1]: expected a number"),
        ({"ball.acc_roll": [-0.26, -0.40]}, "physics.interval.ball.acc_roll: the low end -0.26 is above"),
        ({"ball.acc_roll": [0.26, 0.40]}, "physics.interval.ball.acc_roll[0]: 0.26 must be negative"),
        ({"ball.k_switch": [0.5, 1.5]}, "physics.interval.ball.k_switch[1]: 1.5 must be in (0, 1]"),
        ({"opponent.v_max": [0.0, 3.0]}, "physics.interval.opponent.v_max[0]: 0.0 must be positive"),
        ({"delay_opponent": [-0.1, 0.2]}, "physics.interval.delay_opponent[0]: -0.1 must not be negative"),
        ({"v_receive": [2.0, 7.0]}, "physics.interval.v_receive[1]: 7.0 is faster than the fastest kick"),
        ([1, 2], "physics.interval: expected an object"),
    ],
)
def test_a_bad_interval_in_a_scene_file_is_refused_by_its_path(interval: Any, message: str) -> None:
    obj = with_physics(fuzzypass.random_scenario(1), {"model": "realistic", "interval": interval})
    with pytest.raises(ScenarioError) as err:
        Scenario.from_dict(obj)
    assert str(err.value).startswith(message), str(err.value)


def test_a_nominal_outside_its_interval_and_intervals_without_realistic_physics_are_refused() -> None:
    with pytest.raises(
        ScenarioError, match=r"^physics\.interval\.ball\.acc_roll: \[-0\.4, -0\.36\] does not hold"
    ):
        physics_from_dict(
            {"model": "realistic", "ball": {"acc_roll": -0.3}, "interval": {"ball.acc_roll": [-0.4, -0.36]}}
        )
    with pytest.raises(ScenarioError, match=r"^physics\.interval: unknown key \(allowed: model\)"):
        physics_from_dict({"model": "paper", "interval": {}})
    with pytest.raises(ScenarioError, match=r"^interval\.ball\.acc_roll\[0\]: nan is not a finite number"):
        PhysicsRange.of(RealisticPhysics(), {"ball.acc_roll": (float("nan"), -0.3)})


def test_from_params_takes_an_estimators_two_dicts() -> None:
    params = {"ball.acc_roll": -0.31, "opponent.v_max": 2.9, "delay_opponent": 0.18}
    interval = {"ball.acc_roll": [-0.36, -0.28], "opponent.v_max": [2.6, 3.1], "delay_opponent": [0.15, 0.2]}
    r = PhysicsRange.from_params(params, interval)
    assert {k: value_of(r, k) for k in params} == params
    assert r.intervals == {k: tuple(v) for k, v in interval.items()}
    assert PhysicsRange.from_dict(r.to_dict()) == r


# -- point intervals are the nominal physics, bit for bit ---------------------------------------


def test_point_intervals_plan_exactly_as_their_nominal_physics() -> None:
    nominal = with_values(RealisticPhysics(), {"ball.acc_roll": -0.31, "opponent.v_max": 2.8})
    points = PhysicsRange.of(nominal, {k: (value_of(nominal, k),) * 2 for k in LEAGUE})
    assert points.corners == ()
    system = fuzzypass.load_system("tuned-realistic")
    scenes = [fuzzypass.random_scenario(i, "ssl-a") for i in range(6)] + [fuzzypass.random_scenario(7)]
    for s in scenes:
        a, b = fuzzypass.plan(s, system, physics=nominal), fuzzypass.plan(s, system, physics=points)
        assert a.to_dict() == b.to_dict()
        for name in ("candidate_grades", "candidates", "valid", "disks", "regions", "refused"):
            assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
        r = int(s.receivers[0][0])
        assert fuzzypass.evaluate_pass(s, r, physics=nominal) == fuzzypass.evaluate_pass(s, r, physics=points)
        assert np.array_equal(
            fuzzypass.grade_map(s, 24, 16, system, physics=nominal).grades,
            fuzzypass.grade_map(s, 24, 16, system, physics=points).grades,
        )
    batch = SceneBatch.of(scenes[:6])
    d0, d1 = decide(batch, system, physics=nominal), decide(batch, system, physics=points)
    for name in ("grades", "inputs", "kick_speed", "ball_time", "choice", "best"):
        assert np.array_equal(getattr(d0, name), getattr(d1, name), equal_nan=True), name
    many = fuzzypass.plan_many(scenes, system, physics=points)
    assert [p.to_dict() for p in many] == [
        fuzzypass.plan(s, system, physics=nominal).to_dict() for s in scenes
    ]


# -- the robust rating --------------------------------------------------------------------------


def test_a_robust_grade_is_never_above_the_nominal_grade() -> None:
    rng = np.random.default_rng(2027)
    systems = [fuzzypass.load_system(n) for n in ("paper", "tuned", "tuned-realistic")]
    for i in range(12):
        preset = ("paper", "ssl-a", "ssl-b")[i % 3]
        s = fuzzypass.random_scenario(int(rng.integers(1 << 30)), preset)
        keys = rng.choice(list(LEAGUE), size=int(rng.integers(1, len(LEAGUE) + 1)), replace=False)
        interval = {}
        for k in keys:  # a random sub-interval of the league's: the nominal is its middle, inside
            lo, hi = LEAGUE[k]
            a, b = np.sort(rng.uniform(lo, hi, 2))
            interval[str(k)] = [float(a), float(b)]
        r = PhysicsRange.from_params({}, interval)
        system = systems[i % 3]
        robust, nominal = fuzzypass.plan(s, system, physics=r), fuzzypass.plan(s, system, physics=r.nominal)
        assert np.array_equal(robust.valid, nominal.valid)  # the same candidates: the region is nominal
        ok = robust.valid
        assert np.all(robust.candidate_grades[ok] <= nominal.candidate_grades[ok])
        # the kick of each pass point is the nominal ball's
        kicks = {o.pass_point: o.kick_speed for o in nominal.options}
        assert all(kicks[o.pass_point] == o.kick_speed for o in robust.options if o.pass_point in kicks)
    s = fuzzypass.random_scenario(5, "ssl-a")
    batch = SceneBatch.one(s)  # the rating itself: the kinder corner, never above the nominal
    a, b, _, _ = _passers_and_receivers(batch)
    settings = PAPER.settings(systems[2], physics=WHOLE)
    cands = PAPER.candidates(a, b, batch.field, batch.speeds, settings)
    _, robust_g = PAPER.rate(a, batch.opponent_xy, cands, batch.field, batch.speeds, settings)
    each = [
        PAPER.rate(a, batch.opponent_xy, cands, batch.field, batch.speeds, settings._replace(physics=p))[1]
        for p in (WHOLE.nominal, *WHOLE.corners)
    ]
    assert np.array_equal(robust_g, robust_of(each))


def test_the_paper_systems_grade_is_never_lower_against_slower_opponents() -> None:
    # why the robust rating leaves out the opponents' slow end: every danger is higher at the fast end
    slow_end = {"opponent.v_max": 2.2, "opponent.a_max": 1.5, "delay_opponent": 0.25}
    system = fuzzypass.load_system("paper")
    settings = PAPER.settings(system, physics=WHOLE.nominal)
    for seed in range(8):
        batch = SceneBatch.one(fuzzypass.random_scenario(seed, "ssl-a"))
        a, b, _, _ = _passers_and_receivers(batch)
        cands = PAPER.candidates(a, b, batch.field, batch.speeds, settings)
        for corner in WHOLE.corners:
            slow = with_values(corner, slow_end)
            fast_in, fast_g = PAPER.rate(
                a, batch.opponent_xy, cands, batch.field, batch.speeds, settings._replace(physics=corner)
            )
            slow_in, slow_g = PAPER.rate(
                a, batch.opponent_xy, cands, batch.field, batch.speeds, settings._replace(physics=slow)
            )
            ok = cands.valid
            assert np.all(fast_in[ok][:, 1:3] >= slow_in[ok][:, 1:3])  # every danger at least as high
            assert np.all(fast_g[ok] <= slow_g[ok])


def test_a_contested_scene_the_robust_plan_passes_safely_against_fast_opponents() -> None:
    # paper field, 5 a side: an opponent stands 0.9 m from receiver 2's best point
    s = fuzzypass.random_scenario(13)
    nominal = RealisticPhysics()  # opponents like ours: 2 m/s, 3 m/s^2, 0.2 s to react
    r = PhysicsRange.of(
        nominal, {"opponent.v_max": (2.0, 3.2), "opponent.a_max": (3.0, 3.5), "delay_opponent": (0.15, 0.2)}
    )
    (fast,) = r.corners
    assert (fast.opponent_robot.v_max, fast.opponent_robot.a_max, fast.delay_opponent) == (3.2, 3.5, 0.15)
    plain, robust = fuzzypass.plan(s, physics=nominal).best, fuzzypass.plan(s, physics=r).best
    assert plain.receiver == 2 and robust.receiver == 5
    assert np.allclose(plain.pass_point, (7.0296, -1.3401), atol=1e-4)
    assert np.allclose(robust.pass_point, (6.1984, 4.4804), atol=1e-4)
    assert round(plain.grade, 3) == 15.525 and round(robust.grade, 3) == 14.021
    # the nominal's choice against fast opponents: the receiver danger passes the crisp 3
    at_fast = fuzzypass.evaluate_pass(s, 2, plain.pass_point, physics=fast)
    assert (
        round(at_fast.inputs["receiver_danger"], 3) == 3.747
        and round(plain.inputs["receiver_danger"], 3) == 2.961
    )
    assert round(at_fast.grade, 3) == 9.722
    assert (
        fuzzypass.evaluate_pass(s, 2, plain.pass_point, physics=r).grade == at_fast.grade
    )  # one corner: robust = worst
    assert fuzzypass.evaluate_pass(s, 5, robust.pass_point, physics=r).grade == robust.grade
    # and the judge with fast opponents: 20 kicks each, the same errors
    errors = np.radians(np.random.default_rng(0).normal(0.0, 2.0, 20))
    outcomes = {}
    for name, best in (("plain", plain), ("robust", robust)):
        b = s.team_xy[s.team_ids == best.receiver][0]
        out = simulate_kicks(
            s.possessor_xy, b, best.pass_point, s.opponent_xy, s.field, s.speeds, errors, physics=fast
        )
        outcomes[name] = out.outcome
    assert np.count_nonzero(outcomes["plain"] == INTERCEPTED) >= 16
    assert np.all(outcomes["robust"] == COMPLETED)


def robust_of(each: list[np.ndarray]) -> np.ndarray:
    """The robust grade from the grades at the nominal physics (first) and at the corners."""
    return np.minimum(each[0], np.maximum.reduce(each[1:]))


def test_the_grade_map_under_a_range_is_the_kinder_corner_never_above_the_nominal() -> None:
    s = fuzzypass.random_scenario(2, "ssl-b")
    got = fuzzypass.grade_map(s, 30, 20, physics=WHOLE).grades
    each = [fuzzypass.grade_map(s, 30, 20, physics=p).grades for p in (WHOLE.nominal, *WHOLE.corners)]
    assert np.array_equal(got, robust_of(each), equal_nan=True)
    assert np.any(got > np.minimum.reduce(each))  # not the least of the three: the kinder carpet counts


# -- evaluate with a judge at one end -----------------------------------------------------------


def test_evaluate_plans_with_a_range_and_judges_at_one_end() -> None:
    judge = with_values(RealisticPhysics(), {"ball.acc_roll": -0.40, "opponent.v_max": 3.2})
    common: dict[str, Any] = {"kicks": 4, "policies": ["fuzzy-dynamic"], "calibration": False}
    r = evaluate_policies(30, 5, physics=judge, planned_with=WHOLE, **common)
    assert r.settings["judge_parameters"] == judge.to_dict()
    assert r.settings["planned_parameters"]["interval"]["ball.acc_roll"] == [-0.4, -0.26]
    # a range as the judge plays its nominal physics
    same = evaluate_policies(30, 5, physics=WHOLE, **common)
    nominal = evaluate_policies(30, 5, physics=WHOLE.nominal, planned_with=WHOLE, **common)
    assert same.policies == nominal.policies and same.settings["judge_parameters"] == WHOLE.nominal.to_dict()
    # the command line: --physics-param an interval, --judge-param one end
    code, out, err = run(
        "evaluate", "--scenarios", "30", "--seed", "5", "--kicks", "4", "--policies", "fuzzy-dynamic", "--json",
        "--physics", "realistic", *[f"--physics-param={k}={lo}:{hi}" for k, (lo, hi) in LEAGUE.items()],
        "--judge-param", "ball.acc_roll=-0.40", "--judge-param", "opponent.v_max=3.2",
    )  # fmt: skip
    assert code == 0, err
    got = json.loads(out)
    assert (
        got["settings"]["judge_parameters"]
        == with_values(WHOLE.nominal, {"ball.acc_roll": -0.4, "opponent.v_max": 3.2}).to_dict()
    )
    want = evaluate_policies(
        30, 5, physics=with_values(WHOLE.nominal, {"ball.acc_roll": -0.4, "opponent.v_max": 3.2}), planned_with=WHOLE,
        kicks=4, policies=["fuzzy-dynamic"],
    )  # fmt: skip
    assert got["policies"]["fuzzy-dynamic"] == json.loads(
        json.dumps(want.policies["fuzzy-dynamic"].to_dict())
    )
    code, out, _ = run("evaluate", "--scenarios", "30", "--seed", "5", "--kicks", "4", "--policies", "fuzzy-dynamic",
                       "--physics", "realistic", "--physics-param", "ball.acc_roll=-0.40:-0.26",
                       "--judge-param", "ball.acc_roll=-0.40")  # fmt: skip
    assert code == 0 and "planned with other realistic parameters over an interval" in out.splitlines()[0]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--judge-param", "ball.acc_roll=-0.4:-0.3"],
            "--judge-param ball.acc_roll: a judge plays one physics",
        ),
        (
            ["--physics", "both", "--judge-param", "ball.acc_roll=-0.4"],
            "--judge-param: takes one planning physics",
        ),
        (["--judge-param", "ball.acc_roll=0.4"], "--judge-param ball.acc_roll: 0.4 must be negative"),
        (["--judge-param", "ball.acc_rol=-0.4"], "--judge-param ball.acc_rol"),
        (
            ["--physics-param", "ball.acc_roll=-0.3:-0.4"],
            "--physics-param ball.acc_roll: the low end -0.3 is above",
        ),
        (
            ["--physics-param", "opponent.v_max=2.2:x"],
            "--physics-param opponent.v_max: expected a number, got 'x'",
        ),
        (
            ["--physics-param", "opponent.v_max=2:3:4"],
            "--physics-param opponent.v_max: expected VALUE or LOW:HIGH",
        ),
        (["--physics-param", "opponent.v_max=0:3"], "--physics-param opponent.v_max: 0.0 must be positive"),
        (["--physics-param", "opponent.vmax=2:3"], "--physics-param opponent.vmax: unknown key"),
    ],
)
def test_evaluate_refuses_bad_intervals_and_judges_with_exit_2(argv: list[str], message: str) -> None:
    physics = [] if "--physics" in argv else ["--physics", "realistic"]
    code, _, err = run("evaluate", "--scenarios", "2", *physics, *argv)
    assert code == 2 and message in err, err


# -- plan and tune on the command line ----------------------------------------------------------


def test_plan_takes_an_interval_and_gives_the_librarys_robust_plan() -> None:
    s = fuzzypass.random_scenario(8, "ssl-a")
    args = [f"--physics-param={k}={lo}:{hi}" for k, (lo, hi) in LEAGUE.items()]
    code, out, err = run("plan", "-", "--json", "--physics", "realistic", *args, stdin=s.to_json())
    assert code == 0, err
    assert json.loads(out) == json.loads(json.dumps(fuzzypass.plan(s, physics=WHOLE).to_dict()))
    # a scene file with an interval: planned robustly by default, and a number makes a key a point again
    text = json.dumps(with_physics(s, WHOLE.to_dict()))
    code, out, err = run("plan", "-", "--json", stdin=text)
    assert code == 0 and json.loads(out) == json.loads(json.dumps(fuzzypass.plan(s, physics=WHOLE).to_dict()))
    code, out, err = run("plan", "-", "--physics-param", "ball.acc_roll=-0.3", stdin=text)
    assert code == 0 and "over an interval" in out.splitlines()[0]
    point = PhysicsRange.of(
        with_values(WHOLE, {"ball.acc_roll": -0.3}), {k: v for k, v in LEAGUE.items() if k != "ball.acc_roll"}
    )
    code, out, _ = run("plan", "-", "--json", "--physics-param", "ball.acc_roll=-0.3", stdin=text)
    assert json.loads(out) == json.loads(json.dumps(fuzzypass.plan(s, physics=point).to_dict()))


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("ball.acc_roll=0.26:0.40", "--physics-param ball.acc_roll: 0.26 must be negative"),
        (
            "ball.acc_roll=-0.2:-0.4",
            "--physics-param ball.acc_roll: the low end -0.2 is above the high end -0.4",
        ),
        ("ball.k_switch=0.5:1.2", "--physics-param ball.k_switch: 1.2 must be in (0, 1]"),
        ("delay_opponent=nan:0.2", "--physics-param delay_opponent: nan is not a finite number"),
    ],
)
def test_plan_refuses_a_bad_interval_naming_the_key(value: str, message: str) -> None:
    s = fuzzypass.random_scenario(8)
    code, out, err = run("plan", "-", "--physics", "realistic", "--physics-param", value, stdin=s.to_json())
    assert code == 2 and out == "" and message in err, err
    if "nan" not in value:  # (a number that is no number is refused before the physics is looked at)
        code, _, err = run("plan", "-", "--physics-param", value, stdin=s.to_json())  # the paper's physics
        assert code == 2 and "the paper's physics has no parameters" in err


def test_tune_takes_an_interval_and_live_commands_refuse_one(tmp_path: Any) -> None:
    out = str(tmp_path / "t.fis")
    code, _, err = run(
        "tune",
        "--physics",
        "realistic",
        "--physics-param",
        "ball.acc_roll=0.2:0.3",
        "--scenarios",
        "4",
        "--out",
        out,
    )
    assert code == 2 and "--physics-param ball.acc_roll: 0.2 must be negative" in err
    ns = argparse.Namespace(physics="realistic", physics_param=["opponent.v_max=2.2:3.2"])
    assert isinstance(physics_of(ns), PhysicsRange)
    with pytest.raises(UsageError, match=r"an interval \(LOW:HIGH\) is for plan, evaluate and tune"):
        physics_of(ns, intervals=False)


# -- the page -----------------------------------------------------------------------------------


def test_the_page_plans_a_scene_with_an_interval() -> None:
    client = TestClient(create_app())
    s = fuzzypass.random_scenario(6, "ssl-a")
    sc = with_physics(s, {"model": "realistic", "interval": {k: list(v) for k, v in LEAGUE.items()}})
    body = client.post("/api/plan", json={"scenario": sc}).json()
    want = fuzzypass.plan(s, physics=WHOLE).to_dict()
    assert {k: body[k] for k in want} == json.loads(json.dumps(want))
    assert body["physics"] == "realistic"
    assert want != fuzzypass.plan(s, physics=WHOLE.nominal).to_dict()  # the interval changed the plan
    # the request's own physics object may carry one too
    body2 = client.post("/api/plan", json={"scenario": s.to_dict(), "physics": WHOLE.to_dict()}).json()
    assert {k: body2[k] for k in want} == json.loads(json.dumps(want))
    bad = with_physics(s, {"model": "realistic", "interval": {"ball.acc_roll": [0.26, 0.40]}})
    r = client.post("/api/plan", json={"scenario": bad})
    assert (
        r.status_code == 422 and "scenario.physics.interval.ball.acc_roll[0]: 0.26 must be negative" in r.text
    )
