"""Physics parameters on the command line: ``--physics-param`` on plan, evaluate and tune, and ``tune --physics``."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

import fuzzypass
from fuzzypass.cli import main
from fuzzypass.physics import BallModel, RealisticPhysics, RobotModel

SCENE = fuzzypass.random_scenario(21)


def run(*argv: str, stdin: str = "") -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(stdin))
    return code, out.getvalue(), err.getvalue()


def plan_json(*argv: str, stdin: str = SCENE.to_json()) -> dict:  # type: ignore[type-arg]
    code, out, err = run("plan", "-", "--json", *argv, stdin=stdin)
    assert code == 0, err
    return json.loads(out)  # type: ignore[no-any-return]


def test_plan_physics_params_plan_with_exactly_those_parameters() -> None:
    got = plan_json(
        "--physics",
        "realistic",
        "--physics-param",
        "robot.v_max=3",
        "--physics-param",
        "ball.acc_roll=-0.5",
        "--physics-param",
        "delay_opponent=0.1",
    )
    physics = RealisticPhysics(ball=BallModel(acc_roll=-0.5), robot=RobotModel(v_max=3.0), delay_opponent=0.1)
    expected = json.loads(json.dumps(fuzzypass.plan(SCENE, physics=physics).to_dict()))
    assert got == expected
    assert got != plan_json("--physics", "realistic")  # the parameters change the plan


def test_physics_params_override_the_scene_files_own_parameters_one_by_one() -> None:
    d = SCENE.to_dict()
    d["physics"] = {"model": "realistic", "robot": {"v_max": 3.0}, "v_receive": 2.0}
    got = plan_json("--physics-param", "robot.a_max=5", stdin=json.dumps(d))
    physics = RealisticPhysics(robot=RobotModel(a_max=5.0, v_max=3.0), v_receive=2.0)
    assert got == json.loads(json.dumps(fuzzypass.plan(SCENE, physics=physics).to_dict()))


@pytest.mark.parametrize(
    ("param", "message"),
    [
        ("robot.a_max=-1", "--physics-param robot.a_max: -1.0 must be positive"),
        ("ball.acc_slide=0", "--physics-param ball.acc_slide:"),
        ("ball.k_switch=1.5", "--physics-param ball.k_switch: 1.5 must be in (0, 1]"),
        ("ball.k_switch=0", "--physics-param ball.k_switch:"),
        ("v_receive=7", "--physics-param v_receive: 7.0 is faster than the fastest kick"),
        ("delay_receiver=-0.1", "--physics-param delay_receiver:"),
        ("robot.v_max=nan", "--physics-param robot.v_max: nan is not a finite number"),
        ("robot.vmax=3", "--physics-param robot.vmax: unknown key (allowed: a_max, v_max)"),
        ("wheel.size=3", "--physics-param wheel.size: unknown key (known: ball, robot,"),
        ("v_receive", "--physics-param 'v_receive': expected KEY=VALUE"),
        ("robot.v_max=fast", "--physics-param robot.v_max: expected a number, got 'fast'"),
    ],
)
def test_bad_physics_params_are_refused_by_name_with_status_2(param: str, message: str) -> None:
    for command in (
        ("plan", "-", "--physics", "realistic"),
        ("evaluate", "--scenarios", "2", "--physics", "realistic"),
    ):
        code, out, err = run(*command, "--physics-param", param, stdin=SCENE.to_json())
        assert code == 2 and out == "", (command, err)
        assert err.count("\n") == 1 and message in err and "Traceback" not in err, err


def test_physics_params_under_the_papers_physics_are_refused() -> None:
    for command in (("plan", "-"), ("plan", "-", "--physics", "paper"), ("evaluate", "--scenarios", "2")):
        code, out, err = run(*command, "--physics-param", "robot.v_max=3", stdin=SCENE.to_json())
        assert code == 2 and out == "" and "the paper's physics has no parameters" in err, err


def test_evaluate_physics_params_judge_with_those_parameters() -> None:
    args = ("evaluate", "--scenarios", "20", "--kicks", "2", "--policies", "nearest,fuzzy-dynamic", "--json")
    code, out, err = run(*args, "--physics", "realistic", "--physics-param", "robot.v_max=1")
    assert code == 0, err
    report = json.loads(out)
    assert report["settings"]["judge_parameters"]["robot"]["v_max"] == 1.0
    slow = fuzzypass.RealisticPhysics(robot=RobotModel(v_max=1.0))
    expected = fuzzypass.evaluate_policies(
        20, 0, kicks=2, policies=["nearest", "fuzzy-dynamic"], physics=slow
    ).to_dict()
    assert report == json.loads(json.dumps(expected))
    default = json.loads(run(*args, "--physics", "realistic")[1])
    assert default["policies"] != report["policies"]


def test_tune_physics_realistic_trains_and_holds_out_under_that_physics(tmp_path: Path) -> None:
    pytest.importorskip("cma")
    from fuzzypass.tune import HOLDOUT_SEED_OFFSET, score

    out = tmp_path / "t.fis"
    args = ("tune", "--out", str(out), "--scenarios", "6", "--generations", "1", "--popsize", "2")
    args += ("--workers", "1", "--kicks", "2", "--holdout", "5", "--seed", "3")
    code, text, err = run(*args, "--physics", "realistic", "--physics-param", "delay_opponent=0.3")
    assert code == 0, err
    assert text.startswith("physics: realistic\n")
    physics = RealisticPhysics(delay_opponent=0.3)
    start = score(fuzzypass.load_system("paper"), scenes=6, seed=3, kicks=2, physics=physics)
    assert f"gain {start:.4f} ->" in text
    assert start != score(fuzzypass.load_system("paper"), scenes=6, seed=3, kicks=2)
    held = fuzzypass.evaluate_policies(
        5, 3 + HOLDOUT_SEED_OFFSET, kicks=2, policies=["fuzzy-dynamic"], calibration=False, physics=physics
    ).policies["fuzzy-dynamic"]
    row = next(line for line in text.splitlines() if line.startswith("| start |"))
    assert row.endswith(f" {held.mean_progress:.3f} | {held.expected_gain:.3f} |")
    assert "| stopped |" in text and f" {100 * (held.stopped_rate or 0):.1f}% |" in row
    paper = run(*args)[1]
    assert not paper.startswith("physics:") and paper.startswith("training:")


def test_the_shipped_realistic_system_loads_by_name_and_plans() -> None:
    system = fuzzypass.load_system("tuned-realistic")
    assert system.name == "pass_tuned_realistic" and fuzzypass.PAPER.check(system) == (0.0, 20.0)
    assert system != fuzzypass.load_system("tuned")
    code, out, err = run(
        "plan", "-", "--fis", "tuned-realistic", "--physics", "realistic", "--json", stdin=SCENE.to_json()
    )
    assert code == 0, err
    expected = fuzzypass.plan(SCENE, system, physics="realistic").to_dict()
    assert json.loads(out) == json.loads(json.dumps(expected))


def test_the_realistic_system_with_realistic_planning_beats_the_papers_on_the_realistic_judge() -> None:
    # the shipped result of docs/evaluation/physics-comparison.md, on a smaller held-out sample
    from fuzzypass.tune import HOLDOUT_SEED_OFFSET

    seed = 2026 + HOLDOUT_SEED_OFFSET + 1  # not the documented sample either

    def gain(name: str, planned: str) -> float:
        r = fuzzypass.evaluate_policies(
            400,
            seed,
            system=fuzzypass.load_system(name),
            kicks=10,
            policies=["fuzzy-dynamic"],
            calibration=False,
            physics="realistic",
            planned_with=planned,
        )
        return r.policies["fuzzy-dynamic"].expected_gain

    ours = gain("tuned-realistic", "realistic")
    assert ours >= gain("paper", "paper") + 0.5
    assert ours > gain("tuned", "paper")
