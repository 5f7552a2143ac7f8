"""``--physics measured``: live and replay plan with the physics the stream shows, and say so."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

pytest.importorskip("google.protobuf")

from fuzzypass.cli import main
from fuzzypass.physics import BallModel, RobotModel
from fuzzypass.world.sources.ssl_kicks import write_physics_log

TRUTH = {"ball": BallModel(-3.4, -0.3, 0.66), "ours": RobotModel(2.5, 2.8), "theirs": RobotModel(2.0, 2.4)}


@pytest.fixture(scope="module")
def lines(tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    log = write_physics_log(
        str(tmp_path_factory.mktemp("measured") / "k.log"), **TRUTH, delay_opponent=0.15, seed=3, kicks=12
    )
    out, err = io.StringIO(), io.StringIO()
    assert (
        main(["replay", log.path, "--team", "yellow", "--physics", "measured"], stdout=out, stderr=err) == 0
    )
    return [json.loads(line) for line in out.getvalue().splitlines()]


def test_decision_lines_say_where_the_physics_comes_from(lines: list[dict]) -> None:
    first, last = lines[0]["physics"], lines[-1]["physics"]
    assert first["source"] == "default" and first["kicks"] == 0
    assert last["source"] == "measured" and last["kicks"] >= 10
    assert (
        set(last["params"]) == set(last["interval"]) >= {"ball.acc_roll", "opponent.v_max", "delay_opponent"}
    )
    kicks = [line["physics"]["kicks"] for line in lines]
    assert kicks == sorted(kicks)  # the kicks seen so far only grow
    assert sum(line["plan"] is not None for line in lines) > 100


def test_after_ten_kicks_the_parameters_are_within_the_tolerances(lines: list[dict]) -> None:
    later = [line["physics"]["params"] for line in lines if line["physics"]["kicks"] >= 10]
    assert later
    for p in later:
        assert p["ball.acc_roll"] == pytest.approx(-0.3, rel=0.10)
        assert p["ball.acc_slide"] == pytest.approx(-3.4, rel=0.15)
        assert p["ball.k_switch"] == pytest.approx(0.66, abs=0.05)
        assert p["robot.v_max"] == pytest.approx(2.8, rel=0.10)
        assert p["robot.a_max"] == pytest.approx(2.5, rel=0.20)
        assert p["opponent.v_max"] == pytest.approx(2.4, rel=0.10)
        assert p["opponent.a_max"] == pytest.approx(2.0, rel=0.20)


def test_other_physics_keep_their_decision_lines_and_measured_takes_no_parameters(tmp_path: Path) -> None:
    log = write_physics_log(str(tmp_path / "k.log"), **TRUTH, delay_opponent=0.15, seed=4, kicks=1, tail=0.2)
    out = io.StringIO()
    assert (
        main(
            ["replay", log.path, "--team", "yellow", "--physics", "realistic"],
            stdout=out,
            stderr=io.StringIO(),
        )
        == 0
    )
    assert all("physics" not in json.loads(line) for line in out.getvalue().splitlines())
    err = io.StringIO()
    argv = [
        "replay",
        log.path,
        "--team",
        "yellow",
        "--physics",
        "measured",
        "--physics-param",
        "robot.v_max=3",
    ]
    assert main(argv, stdout=io.StringIO(), stderr=err) == 2
    assert "stream gives the values" in err.getvalue()


def test_the_replay_summary_says_what_was_measured_in_each_log(tmp_path: Path) -> None:
    log = write_physics_log(str(tmp_path / "k.log"), **TRUTH, delay_opponent=0.15, seed=5, kicks=4)
    summary = tmp_path / "s.json"
    argv = ["replay", log.path, "--team", "yellow", "--physics", "measured", "--summary", str(summary)]
    argv += ["--out-dir", str(tmp_path / "out"), "--jobs", "1"]
    assert main(argv, stdout=io.StringIO(), stderr=io.StringIO()) == 0
    (entry,) = json.loads(summary.read_text())["logs"]
    physics = entry["teams"]["yellow"]["physics"]
    assert physics["source"] == "measured" and physics["kicks"] >= 3
    assert physics["params"]["ball.acc_roll"] == pytest.approx(-0.3, rel=0.10)
    err = io.StringIO()
    assert main([*argv, "--part-seconds", "10"], stdout=io.StringIO(), stderr=err) == 2
    assert "whole logs" in err.getvalue()


def test_planning_with_the_measured_physics_is_as_good_as_with_the_truth(tmp_path: Path) -> None:
    import dataclasses

    import fuzzypass
    from fuzzypass.estimation import estimate_logs
    from fuzzypass.evaluation import evaluate_policies
    from fuzzypass.physics import PhysicsRange, RealisticPhysics

    truth = {
        "ball": BallModel(-3.9, -0.40, 0.64),
        "ours": RobotModel(a_max=3.0, v_max=3.0),
        "theirs": RobotModel(a_max=3.5, v_max=3.2),
    }
    log = write_physics_log(str(tmp_path / "k.log"), **truth, delay_opponent=0.15, seed=11, preset="ssl-a")
    est = estimate_logs([log.path], team="yellow")
    true = dataclasses.replace(
        RealisticPhysics(),
        ball=truth["ball"],
        robot=truth["ours"],
        opponent=truth["theirs"],
        delay_opponent=0.15,
    )
    system = fuzzypass.load_system("tuned-realistic")

    def played(planned: object) -> tuple[float, float]:
        r = evaluate_policies(
            300, 2027, preset="ssl-a", system=system, policies=["fuzzy-dynamic"], calibration=False,
            physics=true, planned_with=planned,
        ).policies["fuzzy-dynamic"]  # fmt: skip
        return r.completion_rate, r.expected_gain

    (c_true, g_true), (c_est, g_est) = (
        played(true),
        played(PhysicsRange.from_params(est.params, est.interval)),
    )
    assert abs(c_est - c_true) <= 0.02 and abs(g_est - g_true) <= 0.1


def test_measured_games_plan_with_the_system_tuned_across_the_range_unless_told(tmp_path: Path) -> None:
    from fuzzypass.decisions import Decider
    from fuzzypass.fuzzy import load_system
    from fuzzypass.world.live import WorldModel

    assert Decider(WorldModel(team="blue"), physics="measured").system is load_system("tuned-range")
    assert Decider(WorldModel(team="blue"), physics="realistic").system is None  # the model's default
    log = write_physics_log(str(tmp_path / "k.log"), **TRUTH, delay_opponent=0.15, seed=5, kicks=3)
    runs = {}
    for fis in (None, "tuned-range", "paper"):
        out, err = io.StringIO(), io.StringIO()
        extra = [] if fis is None else ["--fis", fis]
        argv = ["replay", log.path, "--team", "yellow", "--physics", "measured", *extra]
        assert main(argv, stdout=out, stderr=err) == 0, err.getvalue()
        runs[fis] = [json.loads(line)["plan"] for line in out.getvalue().splitlines()]
    assert runs[None] == runs["tuned-range"]
    assert runs[None] != runs["paper"]


def test_replay_runs_on_the_logs_clock_so_a_slow_machine_changes_no_line(tmp_path: Path) -> None:
    import fuzzypass.cli.replay as replay

    log = write_physics_log(str(tmp_path / "k.log"), **TRUTH, delay_opponent=0.15, seed=7, kicks=2, tail=0.5)
    argv = ["replay", log.path, "--team", "yellow", "--physics", "measured"]

    def lines() -> list[dict]:
        out = io.StringIO()
        assert main(argv, stdout=out, stderr=io.StringIO()) == 0
        return [
            {k: v for k, v in json.loads(x).items() if k != "latency_ms"} for x in out.getvalue().splitlines()
        ]

    quick = lines()
    clock = iter(range(0, 10**15, 2 * 10**9))  # every reading of the clock 2 s after the last
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(replay.time, "time_ns", lambda: next(clock))
        slow = lines()
    assert len(quick) > 50 and slow == quick
