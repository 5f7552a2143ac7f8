"""Per-team robot limits under realistic physics: ``RealisticPhysics.opponent`` (ours stay ``robot``).

The opponents' limits time every opponent (the line and receiver dangers, the judge's
interceptions, the page's playback); the receiver and the reach region keep ours. ``None`` (the
default) and an opponent model equal to ours are the same physics, bit for bit.
"""

from __future__ import annotations

import dataclasses
import io
import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import fuzzypass
from fuzzypass.cli import main
from fuzzypass.judge_rules import INTERCEPTED, other_teammates
from fuzzypass.physics import RealisticPhysics, RobotModel, physics_from_dict
from fuzzypass.realistic_reach import realistic_reach_times
from fuzzypass.simulate import KickOutcomes, simulate_kicks
from fuzzypass.timing import kick_of, time_dangers_many
from fuzzypass.world import ScenarioError, Speeds, random_scenes

#: The league's lowest figures in TIGERs' bot-parameter database (2025): RoboTeam Twente's top
#: speed and luhbots' acceleration; and its fastest robot, Immortals'.
SLOWEST = RobotModel(a_max=1.5, v_max=2.2)
IMMORTALS = RobotModel(a_max=3.3, v_max=3.2)
SLOW = RealisticPhysics(opponent=SLOWEST)
FAST = RealisticPhysics(opponent=IMMORTALS)

#: A contested pass: 4 m along +x, one opponent 0.5 m off the line half-way.
CONTESTED = fuzzypass.Scenario.from_dict(
    {
        "team": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 2, "x": 4.0, "y": 0.0}],
        "opponents": [{"id": 1, "x": 2.0, "y": 0.5}],
        "possessor": 1,
    }
)


def equal_but_set(physics: RealisticPhysics) -> RealisticPhysics:
    """``physics`` with ``opponent`` a model equal to ``robot`` but set (the constructor stores ``None``).

    So the opponents' code paths run with their own (equal) numbers, not the shortcut of ``None``.
    """
    out = dataclasses.replace(physics)
    object.__setattr__(out, "opponent", dataclasses.replace(physics.robot))
    assert out.opponent is not None and out.opponent == out.robot and out != physics
    return out


def closed_form_time(robot: RobotModel, run: float, delay: float) -> float:
    """``RobotModel.time_to`` written out: the delay, then ``a_max`` up to ``v_max``, then cruise."""
    d_acc = robot.v_max**2 / (2.0 * robot.a_max)
    if run <= d_acc:
        return delay + math.sqrt(2.0 * run / robot.a_max)
    return delay + robot.v_max / robot.a_max + (run - d_acc) / robot.v_max


# ---------------------------------------------------------------- the physics object


def test_none_and_an_equal_model_are_one_physics() -> None:
    p = RealisticPhysics(opponent=RobotModel())
    assert p.opponent is None and p == RealisticPhysics() and hash(p) == hash(RealisticPhysics())
    assert p.opponent_robot is p.robot
    assert SLOW.opponent == SLOWEST and SLOW.opponent_robot == SLOWEST and SLOW.robot == RobotModel()
    # None follows ours: a faster robot of ours is a faster opponent too
    fast_ours = RealisticPhysics(robot=RobotModel(v_max=3.0))
    assert fast_ours.opponent_robot.v_max == 3.0
    with pytest.raises(ScenarioError, match=r"^opponent: expected a RobotModel or None"):
        RealisticPhysics(opponent={"v_max": 2.0})


def test_opponent_time_is_the_opponents_closed_form_and_receiver_time_ours() -> None:
    for d in (0.05, 0.5, 1.0, 3.0, 9.0):
        run = max(d - SLOW.touch, 0.0)
        want = closed_form_time(SLOWEST, run, SLOW.delay_opponent)
        assert float(SLOW.opponent_time(d)) == pytest.approx(want, rel=1e-15, abs=1e-15)
        assert float(SLOW.opponent_time(d)) == float(SLOWEST.time_to(run, SLOW.delay_opponent))
        ours = closed_form_time(RobotModel(), run, SLOW.delay_receiver)
        assert float(SLOW.receiver_time(d)) == pytest.approx(ours, rel=1e-15, abs=1e-15)
    # by hand: 1 m away, 0.8885 m to run (inside the slow opponents' 1.613 m of acceleration), 0.2 s late
    assert float(SLOW.opponent_time(1.0)) == pytest.approx(0.2 + math.sqrt(2 * 0.8885 / 1.5), abs=1e-12)


# ---------------------------------------------------------------- the planner's inputs and grades


def test_slower_opponents_make_a_contested_pass_less_dangerous_and_its_grade_no_worse() -> None:
    a, c, o = np.zeros((1, 2)), np.array([[[4.0, 0.0]]]), np.array([[[2.0, 0.5]]])
    line_same, recv_same = (float(x[0, 0]) for x in time_dangers_many(a, c, o, RealisticPhysics(), Speeds()))
    line_slow, recv_slow = (float(x[0, 0]) for x in time_dangers_many(a, c, o, SLOW, Speeds()))
    assert (round(line_same, 4), round(recv_same, 4)) == (2.2471, 2.5612)
    assert (round(line_slow, 4), round(recv_slow, 4)) == (1.7321, 2.123)
    # by hand: 3 t_ball(|AM| = 2 m, the kick chosen for 4 m) over the opponent's time to cover h = 0.5 m
    v0 = float(kick_of(SLOW, 4.0, Speeds())[0])
    t_ball = float(SLOW.ball.time_to(v0, 2.0))
    t_opp = closed_form_time(SLOWEST, 0.5 - SLOW.touch, SLOW.delay_opponent)  # 0.2 + sqrt(2 * 0.3885 / 1.5)
    assert t_opp == pytest.approx(0.9197, abs=1e-4)
    assert line_slow == pytest.approx(3.0 * t_ball / t_opp, rel=1e-12)
    t_near = closed_form_time(SLOWEST, math.hypot(2.0, 0.5) - SLOW.touch, SLOW.delay_opponent)
    assert recv_slow == pytest.approx(3.0 * float(kick_of(SLOW, 4.0, Speeds())[1]) / t_near, rel=1e-12)
    # the plans: the same candidates (the receiver is ours), each rated safer
    system = fuzzypass.load_system("paper")
    for dynamic, grades in ((False, (14.8765, 15.2050)), (True, (17.6773, 17.8440))):
        same = fuzzypass.plan(CONTESTED, system, physics="realistic", dynamic=dynamic).best
        slow = fuzzypass.plan(CONTESTED, system, physics=SLOW, dynamic=dynamic).best
        assert same.grade is not None and slow.grade is not None
        assert (round(same.grade, 4), round(slow.grade, 4)) == grades
        assert slow.grade >= same.grade and slow.pass_point == same.pass_point
        assert slow.inputs["line_danger"] < same.inputs["line_danger"]
        assert slow.inputs["receiver_danger"] < same.inputs["receiver_danger"]
        assert slow.inputs["distance"] == same.inputs["distance"]


def test_the_reach_region_is_ours_whatever_the_opponents() -> None:
    from fuzzypass.timing import reach_candidates

    a, b = np.zeros((1, 2)), np.array([[4.0, 0.0]])
    for p in (SLOW, FAST):
        for x, y in zip(
            reach_candidates(a, b, p, 4, 16), reach_candidates(a, b, RealisticPhysics(), 4, 16), strict=True
        ):
            assert np.array_equal(x, y)


@pytest.mark.parametrize("preset", ["paper", "ssl-a", "ssl-b"])
def test_an_opponent_model_equal_to_ours_plans_bit_for_bit_as_none(preset: str) -> None:
    system = fuzzypass.load_system("paper")
    for base in (
        RealisticPhysics(),
        RealisticPhysics(robot=RobotModel(a_max=2.0, v_max=2.6), delay_opponent=0.1),
    ):
        twin = equal_but_set(base)
        for seed in range(6):
            scene = fuzzypass.random_scenario(seed, preset)
            for dynamic in (True, False):
                want = fuzzypass.plan(scene, system, physics=base, dynamic=dynamic).to_dict()
                got = fuzzypass.plan(scene, system, physics=twin, dynamic=dynamic).to_dict()
                assert json.dumps(got) == json.dumps(want)
        batch = random_scenes(3, 40, preset)
        a = batch.team_xy[:, 0]
        c = batch.team_xy[:, 1:]
        o = batch.opponent_xy
        for x, y in zip(
            time_dangers_many(a, c, o, twin, batch.speeds),
            time_dangers_many(a, c, o, base, batch.speeds),
            strict=True,
        ):
            assert np.array_equal(x, y)


# ---------------------------------------------------------------- the judge


def random_kicks(seed: int, scenes: int, physics: RealisticPhysics, preset: str = "paper") -> KickOutcomes:
    """Every scene's passes to each teammate's spot, 4 kicks each with the model's kick errors."""
    b = random_scenes(seed, scenes, preset)
    s, n = b.team_ids.shape
    passer = np.argmax(b.team_ids == b.possessor[:, None], axis=1)
    others = np.array([[j for j in range(n) if j != p] for p in passer])  # (S, n - 1)
    a = b.team_xy[np.arange(s), passer][:, None]  # (S, 1, 2)
    receivers = b.team_xy[np.arange(s)[:, None], others]  # (S, R, 2)
    errors = np.random.default_rng(seed).normal(0.0, math.radians(2.0), size=(s, n - 1, 4))
    mates = other_teammates(b.team_xy, passer, others)
    o = b.opponent_xy[:, None]
    return simulate_kicks(
        a, receivers, receivers, o, b.field, b.speeds, errors, physics=physics, teammates=mates
    )


def test_fast_opponents_intercept_more_than_slow_ones_on_200_random_scenes() -> None:
    slow, same, fast = (random_kicks(5, 200, p) for p in (SLOW, RealisticPhysics(), FAST))
    counts = [int(np.count_nonzero(k.outcome == INTERCEPTED)) for k in (slow, same, fast)]
    assert counts[0] < counts[1] < counts[2], counts
    assert counts == [705, 1041, 1347]  # of 3,200 kicks
    # a faster opponent covers at least the slower one's disk at every moment: it touches no later,
    # so every kick the slow ones intercept the fast ones intercept too
    assert not np.any((slow.outcome == INTERCEPTED) & (fast.outcome != INTERCEPTED))
    assert np.all(fast.opponent_times <= slow.opponent_times + 1e-6)
    # the receiver is ours: its times do not move
    assert np.array_equal(slow.receiver_time, fast.receiver_time)
    assert np.array_equal(slow.receiver_time, same.receiver_time)


@pytest.mark.parametrize("preset", ["paper", "ssl-a"])
def test_the_judge_with_an_opponent_model_equal_to_ours_is_bit_for_bit_none(preset: str) -> None:
    base = RealisticPhysics(delay_opponent=0.25)
    want, got = random_kicks(9, 60, base, preset), random_kicks(9, 60, equal_but_set(base), preset)
    for f in dataclasses.fields(KickOutcomes):
        x, y = getattr(got, f.name), getattr(want, f.name)
        assert x.dtype == y.dtype and np.array_equal(x, y, equal_nan=True), f.name


def test_an_opponent_meeting_the_ball_head_on_is_timed_with_the_opponents_closed_form() -> None:
    # the ball kicked at 4 m/s along +x, the opponent 3 m ahead on the line: they meet when
    # ball run + opponent run + touch = 3 m, the opponent's run after RobotModel.time_to's inverse
    p = SLOW
    t = realistic_reach_times(
        [[[3.0, 0.0]]], [[0.0, 0.0]], [[[1.0, 0.0]]], [[4.0]], [[10.0]], p, p.delay_opponent, p.opponent_robot
    )
    t_meet = float(t[0, 0, 0])
    run = 3.0 - p.touch - float(p.ball.distance(4.0, t_meet))
    assert t_meet == pytest.approx(closed_form_time(SLOWEST, run, p.delay_opponent), abs=1e-6)
    ours = realistic_reach_times(
        [[[3.0, 0.0]]], [[0.0, 0.0]], [[[1.0, 0.0]]], [[4.0]], [[10.0]], p, p.delay_opponent, p.robot
    )
    assert float(ours[0, 0, 0]) < t_meet  # ours would be there sooner
    # and the judge times that opponent so
    res = simulate_kicks(
        [0, 0], [6, 0], [6, 0], [[3.0, 0.0]], fuzzypass.Field(15, 10, 1.8), Speeds(), [0.0], physics=p
    )
    v0 = float(np.hypot(*res.velocity[0]))
    t_judge = float(res.opponent_times[0, 0])
    run = 3.0 - p.touch - float(p.ball.distance(v0, t_judge))
    assert t_judge == pytest.approx(float(SLOWEST.time_to(run, p.delay_opponent)), abs=1e-6)
    assert res.outcome.tolist() == [INTERCEPTED]


def test_simulate_pass_reports_the_opponents_limits_for_the_playback() -> None:
    scene = dataclasses.replace(CONTESTED, physics=SLOW)
    res = fuzzypass.simulate_pass(scene, 2, (4.0, 0.0), rng=1)
    d = res.to_dict()
    assert d["physics"]["opponent"] == {"a_max": 1.5, "v_max": 2.2}
    assert d["physics"]["robot"] == {"a_max": 3.0, "v_max": 2.0}
    plain = fuzzypass.simulate_pass(
        dataclasses.replace(CONTESTED, physics=RealisticPhysics()), 2, (4.0, 0.0), rng=1
    )
    assert "opponent" not in plain.to_dict()["physics"]


# ---------------------------------------------------------------- the scene file


def test_the_scene_files_opponent_object_round_trips() -> None:
    d = CONTESTED.to_dict()
    d["physics"] = {"model": "realistic", "opponent": {"v_max": 2.2, "a_max": 1.5}}
    scene = fuzzypass.Scenario.from_json(json.dumps(d))
    assert scene.physics == SLOW
    assert fuzzypass.Scenario.from_json(scene.to_json()) == scene
    assert scene.to_dict()["physics"]["opponent"] == {"a_max": 1.5, "v_max": 2.2}
    # a missing key takes robot's value: the file's, else the default
    p = physics_from_dict({"model": "realistic", "robot": {"a_max": 2.5}, "opponent": {"v_max": 2.8}})
    assert isinstance(p, RealisticPhysics) and p.opponent == RobotModel(a_max=2.5, v_max=2.8)
    p = physics_from_dict({"model": "realistic", "opponent": {"a_max": 3.5}})
    assert isinstance(p, RealisticPhysics) and p.opponent == RobotModel(a_max=3.5, v_max=2.0)
    # the same as ours (or empty): not written, so the file reads back as one without it
    for same in ({}, {"a_max": 3.0}, {"a_max": 3.0, "v_max": 2.0}):
        p = physics_from_dict({"model": "realistic", "opponent": same})
        assert p == RealisticPhysics() and "opponent" not in p.to_dict()
    # a file from before: byte for byte the same after a round trip
    old = {**CONTESTED.to_dict(), "physics": RealisticPhysics(robot=RobotModel(v_max=2.5)).to_dict()}
    text = json.dumps(old)
    assert fuzzypass.Scenario.from_json(text).to_json() == fuzzypass.Scenario.from_dict(old).to_json()
    assert "opponent" not in fuzzypass.Scenario.from_json(text).to_dict()["physics"]


@pytest.mark.parametrize(
    ("opponent", "message"),
    [
        ({"vmax": 2.2}, "physics.opponent.vmax: unknown key (allowed: a_max, v_max)"),
        ({"v_max": 0}, "physics.opponent.v_max: 0.0 must be positive"),
        ({"a_max": -1.5}, "physics.opponent.a_max: -1.5 must be positive"),
        ({"a_max": "fast"}, "physics.opponent.a_max: expected a number"),
        ({"v_max": float("inf")}, "physics.opponent.v_max: inf is not a finite number"),
        (2.2, "physics.opponent: expected an object, got 2.2"),
    ],
)
def test_a_bad_opponent_object_is_refused_by_its_path(opponent: object, message: str) -> None:
    with pytest.raises(ScenarioError) as e:
        physics_from_dict({"model": "realistic", "opponent": opponent})
    assert str(e.value).startswith(message), str(e.value)


def test_the_paper_physics_has_no_opponent_object() -> None:
    with pytest.raises(ScenarioError, match=r"^physics\.opponent: unknown key"):
        physics_from_dict({"model": "paper", "opponent": {"v_max": 2.2}})


# ---------------------------------------------------------------- the command line


def run(*argv: str, stdin: str = "") -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(stdin))
    return code, out.getvalue(), err.getvalue()


def test_plan_takes_the_opponents_limits_from_physics_params() -> None:
    scene = fuzzypass.random_scenario(21)
    args = ("plan", "-", "--json", "--physics", "realistic")
    opp = ("--physics-param", "opponent.v_max=2.2", "--physics-param", "opponent.a_max=1.5")
    code, out, err = run(*args, *opp, stdin=scene.to_json())
    assert code == 0, err
    assert json.loads(out) == json.loads(json.dumps(fuzzypass.plan(scene, physics=SLOW).to_dict()))
    # one left unset is ours, after this call's robot.* values
    code, out, err = run(
        *args,
        "--physics-param",
        "robot.a_max=2",
        "--physics-param",
        "opponent.v_max=2.8",
        stdin=scene.to_json(),
    )
    assert code == 0, err
    p = RealisticPhysics(robot=RobotModel(a_max=2.0), opponent=RobotModel(a_max=2.0, v_max=2.8))
    assert json.loads(out) == json.loads(json.dumps(fuzzypass.plan(scene, physics=p).to_dict()))
    # robot.* alone: ours, and the opponents with them (None: the same as ours), as before
    code, out, _ = run(*args, "--physics-param", "robot.v_max=3", stdin=scene.to_json())
    p = RealisticPhysics(robot=RobotModel(v_max=3.0))
    assert code == 0 and json.loads(out) == json.loads(json.dumps(fuzzypass.plan(scene, physics=p).to_dict()))
    # over a scene file's own opponents
    d = scene.to_dict()
    d["physics"] = {"model": "realistic", "opponent": {"v_max": 3.2, "a_max": 3.3}}
    code, out, err = run("plan", "-", "--json", "--physics-param", "opponent.v_max=2.2", stdin=json.dumps(d))
    p = RealisticPhysics(opponent=RobotModel(a_max=3.3, v_max=2.2))
    assert code == 0 and json.loads(out) == json.loads(json.dumps(fuzzypass.plan(scene, physics=p).to_dict()))


def test_evaluate_judges_with_the_opponents_limits() -> None:
    args = ("evaluate", "--scenarios", "20", "--kicks", "2", "--policies", "nearest", "--json", "--jobs", "1")
    code, out, err = run(*args, "--physics", "realistic", "--physics-param", "opponent.v_max=3.2")
    assert code == 0, err
    report = json.loads(out)
    assert report["settings"]["judge_parameters"]["opponent"] == {"a_max": 3.0, "v_max": 3.2}
    fast = RealisticPhysics(opponent=RobotModel(v_max=3.2))
    want = fuzzypass.evaluate_policies(20, 0, kicks=2, policies=["nearest"], physics=fast).to_dict()
    assert report == json.loads(json.dumps(want))


@pytest.mark.parametrize(
    ("param", "message"),
    [
        ("opponent.v_max=-2", "--physics-param opponent.v_max: -2.0 must be positive"),
        ("opponent.a_max=0", "--physics-param opponent.a_max: 0.0 must be positive"),
        ("opponent.vmax=2", "--physics-param opponent.vmax: unknown key (allowed: a_max, v_max)"),
        ("opponent.v_max=nan", "--physics-param opponent.v_max: nan is not a finite number"),
        ("opponent.v_max=fast", "--physics-param opponent.v_max: expected a number, got 'fast'"),
        ("opponent=2", "--physics-param opponent: expected an object, got 2.0"),
        ("opponents.v_max=2", "--physics-param opponents.v_max: unknown key (known: ball, robot, opponent,"),
    ],
)
def test_bad_opponent_params_exit_2_naming_the_key(param: str, message: str, tmp_path: Path) -> None:
    scene = fuzzypass.random_scenario(21).to_json()
    for command in (
        ("plan", "-", "--physics", "realistic"),
        ("evaluate", "--scenarios", "2", "--physics", "realistic"),
        (
            "tune",
            "--out",
            str(tmp_path / "t.fis"),
            "--scenarios",
            "2",
            "--generations",
            "1",
            "--physics",
            "realistic",
        ),
    ):
        code, out, err = run(*command, "--physics-param", param, stdin=scene)
        assert code == 2 and out == "", (command, err)
        assert err.count("\n") == 1 and message in err and "Traceback" not in err, (command, err)


def test_opponent_params_under_the_papers_physics_are_refused() -> None:
    code, out, err = run("plan", "-", "--physics-param", "opponent.v_max=2.2", stdin=CONTESTED.to_json())
    assert code == 2 and out == "" and "opponent.v_max: the paper's physics has no parameters" in err


# ---------------------------------------------------------------- the API


@pytest.fixture()
def client() -> Any:
    testclient = pytest.importorskip("fastapi.testclient", reason="the API tests need the web extra")
    from fuzzypass.web import create_app

    return testclient.TestClient(create_app())


def test_api_physics_reports_the_opponents_limits(client: Any) -> None:
    body = client.get("/api/physics").json()
    assert body["models"]["realistic"]["opponent"] == {"a_max": 3.0, "v_max": 2.0}
    rows = {p["path"]: p for p in body["parameters"]}
    assert (
        rows["opponent.a_max"]["label"] == "opponent acceleration"
        and rows["opponent.a_max"]["unit"] == "m/s²"
    )
    assert rows["opponent.v_max"]["label"] == "opponent top speed" and rows["opponent.v_max"]["unit"] == "m/s"
    paths = [p["path"] for p in body["parameters"]]
    assert paths.index("robot.v_max") + 1 == paths.index("opponent.a_max")  # beside ours
    # the defaults as the page sends them back are the default physics
    assert physics_from_dict(body["models"]["realistic"]) == RealisticPhysics()


def test_api_plan_and_simulate_take_the_opponent_object(client: Any) -> None:
    scene = fuzzypass.random_scenario(4, "ssl-a")
    physics = {"model": "realistic", "opponent": {"v_max": 2.2, "a_max": 1.5}}
    body = client.post("/api/plan", json={"scenario": scene.to_dict(), "physics": physics}).json()
    want = fuzzypass.plan(scene, physics=SLOW).to_dict()
    assert {k: body[k] for k in want} == json.loads(json.dumps(want))
    default = client.post("/api/plan", json={"scenario": scene.to_dict(), "physics": "realistic"}).json()
    assert default["options"] != body["options"]
    # in the scene's own physics too
    own = {**scene.to_dict(), "physics": physics}
    assert client.post("/api/plan", json={"scenario": own}).json()["options"] == body["options"]
    mate = int(scene.receivers[0][0])
    sim = client.post(
        "/api/simulate", json={"scenario": scene.to_dict(), "receiver": mate, "seed": 2, "physics": physics}
    )
    assert sim.status_code == 200, sim.text
    res = sim.json()
    want_sim = fuzzypass.simulate_pass(scene, mate, None, 2, physics=SLOW).to_dict()
    assert {k: res[k] for k in want_sim} == json.loads(json.dumps(want_sim))
    assert res["physics"]["opponent"] == {"a_max": 1.5, "v_max": 2.2}


@pytest.mark.parametrize("path", ["/api/plan", "/api/simulate"])
def test_api_a_bad_opponent_limit_is_422_naming_it(client: Any, path: str) -> None:
    scene = fuzzypass.random_scenario(4).to_dict()
    extra = {"receiver": int(fuzzypass.random_scenario(4).receivers[0][0])} if path == "/api/simulate" else {}
    for physics, field in (
        ({"model": "realistic", "opponent": {"v_max": -1}}, "physics.opponent.v_max"),
        ({"model": "realistic", "opponent": {"vmax": 2}}, "physics.opponent.vmax"),
    ):
        r = client.post(path, json={"scenario": scene, "physics": physics, **extra})
        assert r.status_code == 422 and r.json()["field"] == field, r.text


# ---------------------------------------------------------------- the page


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    import pagekit

    if not pagekit.CHROMIUM.exists():
        pytest.skip("the page test drives Debian's chromium at /usr/bin/chromium, which is missing")
    for name in ("fastapi", "uvicorn", "playwright.sync_api"):
        pytest.importorskip(name)
    yield from pagekit.launch_browser()


@pytest.fixture(scope="module")
def server(browser: Any) -> Iterator[Any]:
    import pagekit

    with pagekit.Server() as s:
        yield s


@pytest.fixture
def page(browser: Any, server: Any) -> Iterator[Any]:
    import pagekit

    p = pagekit.Page(browser, server)
    yield p
    p.context.close()


def test_the_page_edits_the_opponents_limits_beside_ours(page: Any, server: Any) -> None:
    from pagekit import wait_for

    layout = server.post("/api/random", {"seed": 5})["scenario"]
    # a scene without "opponent": the boxes show ours (what the server reads)
    pg = page.open({**layout, "physics": {"model": "realistic", "robot": {"v_max": 2.5}}})
    assert pg.input_value("#physics") == "realistic"
    pg.click("#physics-params summary")
    assert pg.get_by_label("opponent top speed", exact=True).input_value() == "2.5"
    assert pg.get_by_label("opponent acceleration", exact=True).input_value() == "3"
    assert "opponent" not in page.scene()["physics"]  # showing is not writing
    # typed: the scene keeps it, the plan is the server's plan with it
    box = pg.get_by_label("opponent top speed", exact=True)
    box.fill("2.2")
    box.dispatch_event("change")
    wait_for(pg, "window.fuzzypassPage.scene().physics.opponent !== undefined")
    page.wait_plan_current()
    physics = page.scene()["physics"]
    assert physics["opponent"] == {"v_max": 2.2} and physics["robot"] == {"v_max": 2.5}
    want = server.post("/api/plan", {"scenario": layout, "physics": physics})
    assert pg.evaluate("window.fuzzypassPage.plan()")["options"] == want["options"]
    before = server.post(
        "/api/plan", {"scenario": layout, "physics": {"model": "realistic", "robot": {"v_max": 2.5}}}
    )
    assert want["options"] != before["options"]  # the opponents' limit mattered
    # a bad value is said beside its box
    box.fill("-1")
    box.dispatch_event("change")
    error = "[data-testid='param-error-opponent.v_max']"
    wait_for(pg, f"document.querySelector(\"{error}\").textContent !== ''")
    assert pg.inner_text(error).startswith("physics.opponent.v_max: ")
    assert [e for e in page.errors if "status of 422" not in e] == []
