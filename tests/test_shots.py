"""The shot option (fuzzypass.shots): plan(..., shots=True), its JSON, its rules and its CLI."""

from __future__ import annotations

import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

import fuzzypass
from action_scenes import HL, KEEPER_AND_TEAMMATE, OPEN_GOAL, scene
from fuzzypass.cli import main
from fuzzypass.model import PAPER, PassInput
from fuzzypass.physics import BALL_RADIUS, ROBOT_RADIUS
from fuzzypass.shots import free_distance, open_aim
from fuzzypass.world import FIELD_PRESETS, SceneBatch

PHYSICS = ("paper", "realistic")


def open_goal() -> fuzzypass.Scenario:
    """The holder 2 m in front of an open goal; teammates and opponents far away."""
    return scene(*OPEN_GOAL)


def keeper_and_teammate() -> fuzzypass.Scenario:
    """The same holder, a goalkeeper in the middle of the goal, an open teammate in front of it."""
    return scene(*KEEPER_AND_TEAMMATE)


@pytest.mark.parametrize("physics", PHYSICS)
def test_open_goal_shoots(physics: str) -> None:
    p = fuzzypass.plan(open_goal(), shots=True, physics=physics)
    shot = p.shot
    assert shot is not None and shot.refused == {}
    assert p.best_action is shot
    assert shot.grade > p.best.grade  # better than the best pass, on the same scale
    assert shot.pass_point == pytest.approx((HL, 0.0))  # the whole mouth is open: its centre
    assert shot.length == pytest.approx(2.0)
    assert shot.inputs["line_danger"] == 0.0 and shot.inputs["receiver_danger"] == 0.0
    assert shot.inputs["goal_distance"] == 0.0
    assert shot.inputs["distance"] == free_distance(fuzzypass.load_system("paper"), PAPER) == 5.0
    expected_kick = 6.5 if physics == "realistic" else 6.0  # v_kick_max; the paper's ball speed
    assert shot.kick_speed == expected_kick
    d = p.to_dict()
    assert d["best"]["action"] == "shot" and d["best"]["receiver"] is None
    assert d["options"][0] == d["best"] and len(d["options"]) == 3
    assert [o["action"] for o in d["options"]] == ["shot", "pass", "pass"]


def test_keeper_in_the_middle() -> None:
    """Paper physics: the keeper is near either corner's line, so the open teammate's pass wins.

    Realistic physics: a 6.5 m/s kick over 2 m beats the keeper's reaction and run to the line, so
    the shot at the open corner grades above every pass.
    """
    paper = fuzzypass.plan(keeper_and_teammate(), shots=True)
    real = fuzzypass.plan(keeper_and_teammate(), shots=True, physics="realistic")
    for p in (paper, real):
        shot = p.shot
        assert shot is not None
        gap = math.degrees(math.asin((ROBOT_RADIUS + BALL_RADIUS) / 1.85))  # the keeper's shade
        seen = math.degrees(math.atan2(abs(shot.pass_point[1]), 2.0))
        assert seen > gap  # aimed past the keeper, at a corner
        assert abs(shot.pass_point[1]) < 0.9 - BALL_RADIUS
    assert paper.shot is not None and real.shot is not None
    assert paper.shot.inputs["line_danger"] > 3.0  # the crisp threshold: the keeper gets there
    assert paper.best_action is paper.best and paper.best.grade > paper.shot.grade
    assert paper.best.receiver == 2  # the open teammate in front of the goal
    assert real.shot.inputs["line_danger"] < 3.0
    assert real.best_action is real.shot


def test_open_aim_picks_the_widest_gap() -> None:
    fld = FIELD_PRESETS["ssl-a"].field
    a = np.array([[4.0, 0.0], [4.0, 0.0], [4.0, 0.0]])
    r = ROBOT_RADIUS + BALL_RADIUS
    o = np.array(
        [
            [[5.9, 0.3], [np.nan, np.nan]],  # keeper off centre: the wider side is y < 0
            [[5.0, 0.0], [7.0, 0.5]],  # one more behind the goal line: shades nothing
            [[np.nan, np.nan], [np.nan, np.nan]],  # nobody
        ]
    )
    aim, width = open_aim(a, o, fld, r)
    assert aim[0, 0] == HL and aim[0, 1] < 0.0
    lo = math.atan2(-(0.9 - BALL_RADIUS), 2.0)
    shade = math.atan2(0.3, 1.9) - math.asin(r / math.hypot(1.9, 0.3))
    assert width[0] == pytest.approx(shade - lo)
    assert width[1] == pytest.approx(-lo - math.asin(r / 1.0))  # the two gaps beside the one at 5 m
    assert aim[2].tolist() == [HL, 0.0] and width[2] == pytest.approx(-2 * lo)


@pytest.mark.parametrize("physics", PHYSICS)
def test_blocked_goal_has_no_shot(physics: str) -> None:
    wall = [(HL - 0.5, y) for y in np.linspace(-0.9, 0.9, 10)]  # 0.2 m apart: shades overlap
    p = fuzzypass.plan(scene([(HL - 2, 0.0), (-3.0, 2.0)], wall), shots=True, physics=physics)
    assert p.shot is None
    assert [o["action"] for o in p.to_dict()["options"]] == ["pass"]
    assert p.best_action is p.best


@pytest.mark.parametrize("physics", PHYSICS)
def test_teammate_on_the_line_blocks_the_shot(physics: str) -> None:
    p = fuzzypass.plan(scene([(HL - 2, 0.0), (HL - 1, 0.0), (-3.0, 2.0)], []), shots=True, physics=physics)
    shot = p.shot
    assert shot is not None and shot.refused == {"teammate": 1}
    assert shot.grade == -math.inf and p.best_action is p.best
    d = p.to_dict()
    (only,) = [o for o in d["options"] if o["action"] == "shot"]
    assert only["grade"] is None and only["refused"] == {"teammate": 1}
    assert d["best"]["action"] == "pass" and d["best"]["receiver"] == 3
    # moved off the line, the same teammate no longer blocks
    free = fuzzypass.plan(scene([(HL - 2, 0.0), (HL - 1, 1.5), (-3.0, 2.0)], []), shots=True, physics=physics)
    assert free.shot is not None and free.shot.refused == {} and free.shot.grade > 15


@pytest.mark.parametrize("physics", PHYSICS)
def test_shots_off_changes_nothing(physics: str) -> None:
    scenes = [fuzzypass.random_scenario(seed, "ssl-a") for seed in range(6)]
    for s in scenes:
        default = fuzzypass.plan(s, physics=physics)
        off = fuzzypass.plan(s, physics=physics, shots=False)
        on = fuzzypass.plan(s, physics=physics, shots=True)
        assert off.to_dict() == default.to_dict()
        assert "action" not in json.dumps(default.to_dict())
        assert off.shot is None and not off.shots
        passes = [o for o in on.to_dict()["options"] if o["action"] == "pass"]
        for o in passes:
            del o["action"]
        assert passes == default.to_dict()["options"]  # the same passes, the shot beside them
    many = fuzzypass.plan_many(scenes, physics=physics, shots=True)
    assert [p.to_dict() for p in many] == [
        fuzzypass.plan(s, physics=physics, shots=True).to_dict() for s in scenes
    ]
    d = fuzzypass.decide(SceneBatch.of(scenes[:1]), physics=physics, shots=True)
    assert d.shots is not None and d.shots.grade.shape == (1,)
    assert fuzzypass.decide(SceneBatch.of(scenes[:1]), physics=physics).shots is None


def test_best_is_the_highest_grade() -> None:
    for seed in range(20):
        p = fuzzypass.plan(fuzzypass.random_scenario(seed, "ssl-a"), shots=True, physics="realistic")
        grades = [o["grade"] if o["grade"] is not None else -math.inf for o in p.to_dict()["options"]]
        assert grades == sorted(grades, reverse=True)
        assert p.to_dict()["best"] == p.to_dict()["options"][0]


def test_robust_physics_rates_the_corners() -> None:
    rng = fuzzypass.PhysicsRange.from_params(
        {}, {"opponent.v_max": [2.0, 4.0], "delay_opponent": [0.05, 0.3]}
    )
    s = keeper_and_teammate()
    fields = dataclasses.fields(fuzzypass.RealisticPhysics)
    nominal_physics = fuzzypass.RealisticPhysics(**{f.name: getattr(rng, f.name) for f in fields})
    nominal = fuzzypass.plan(s, shots=True, physics=nominal_physics)
    robust = fuzzypass.plan(s, shots=True, physics=rng)
    assert robust.shot is not None and nominal.shot is not None
    assert robust.shot.inputs["line_danger"] >= nominal.shot.inputs["line_danger"] - 1e-12
    assert robust.shot.grade <= nominal.shot.grade + 1e-12


def test_a_model_with_other_inputs_cannot_shoot() -> None:
    five = PAPER.with_input(
        PassInput("x", "x", "x", "", (0.0, 1.0), "a fifth input"),
        lambda a, c, o, field, speeds, physics: np.zeros(c.shape[:-1]),
        name="five",
        description="five inputs",
    )
    s = open_goal()
    with pytest.raises(ValueError, match="shots: model 'five' has inputs"):
        fuzzypass.plan(s, fuzzypass.load_system("tests/systems/pass_open_angle.fis"), model=five, shots=True)
    assert dataclasses.is_dataclass(fuzzypass.ShotOption)


def _run(args: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(args, stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def test_cli_shots(tmp_path: Path) -> None:
    path = tmp_path / "goal.json"
    path.write_text(json.dumps(open_goal().to_dict()))
    code, out, err = _run(["plan", str(path), "--shots", "--json", "--physics", "realistic"])
    assert code == 0, err
    d = json.loads(out)
    assert d["best"]["action"] == "shot" and d["best"]["kick_speed"] == 6.5
    code, out, _ = _run(["plan", str(path), "--shots"])
    assert code == 0 and "shot: at (6.00, 0.00)" in out and "best action: the shot" in out
    code, out, _ = _run(["plan", str(path), "--json"])
    assert code == 0 and '"action"' not in out
