"""Chip passes (fuzzypass.chips, fuzzypass.physics.ChipModel): the flight, the plan's chips, their rules and CLI."""

from __future__ import annotations

import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

import fuzzypass
from action_scenes import CHIP, scene
from fuzzypass.chips import SPEEDS, chip_speed, rate_chips
from fuzzypass.cli import main
from fuzzypass.pass_rules import UNREACHABLE
from fuzzypass.physics import ChipModel, RealisticPhysics
from fuzzypass.world import ScenarioError, SceneBatch

ACC_ROLL = RealisticPhysics().ball.acc_roll


def acceptance() -> fuzzypass.Scenario:
    """The issue's scene: a receiver 4 m away, an opponent 0.6 m in front of the passer on the line."""
    return scene(*CHIP)


def step_flight(
    chip: ChipModel, v: float, times: np.ndarray, dt: float = 2e-5
) -> tuple[np.ndarray, np.ndarray]:
    """A small step simulation of the chip: gravity, damped bounces, then a roll (semi-implicit Euler)."""
    th = math.radians(chip.angle)
    s, z, vs, vz, bounces, rolling, t = 0.0, 0.0, v * math.cos(th), v * math.sin(th), 0, False, 0.0
    out_s, out_z, i = np.zeros(len(times)), np.zeros(len(times)), 0
    while i < len(times):
        while i < len(times) and times[i] <= t:
            out_s[i], out_z[i], i = s, z, i + 1
        if rolling:
            vs = max(vs + ACC_ROLL * dt, 0.0)
            s += vs * dt
        else:
            vz -= chip.g * dt
            s += vs * dt
            z += vz * dt
            if z <= 0.0:  # a bounce
                z, bounces = 0.0, bounces + 1
                vz = -vz * chip.z_damping
                vs *= chip.xy_damping_first if bounces == 1 else chip.xy_damping
                rolling = vz * vz < 2.0 * chip.g * chip.min_hop or bounces >= chip.max_hops
                vz = 0.0 if rolling else vz
        t += dt
    return out_s, out_z


@pytest.mark.parametrize("v", [2.0, 4.5, 5.5])
def test_flight_matches_a_step_simulation(v: float) -> None:
    chip = ChipModel()
    times = np.linspace(0.0, 12.0, 121)  # every chip has stopped by 12 s
    s, z = chip.position(v, times, ACC_ROLL)
    s_ref, z_ref = step_flight(chip, v, times)
    np.testing.assert_allclose(s, s_ref, atol=2e-3)
    np.testing.assert_allclose(z, z_ref, atol=2e-3)
    # at_distance is position's inverse over ground distance, while the ball moves
    moving = np.diff(s, prepend=-1.0) > 1e-2  # (near the stop the inverse is ill-conditioned)
    t_back, z_back, _ = chip.at_distance(v, s[moving], ACC_ROLL)
    np.testing.assert_allclose(t_back, times[moving], atol=1e-9)
    np.testing.assert_allclose(z_back, z[moving], atol=1e-9)
    assert float(chip.max_distance(v, ACC_ROLL)) == pytest.approx(s_ref[-1], abs=2e-3)


def test_the_first_landing_and_the_hops() -> None:
    chip = ChipModel()
    assert float(chip.first_landing(5.5)) == pytest.approx(5.5**2 / 9.81)
    h = chip.hops(5.5)
    heights = h.vz[h.active] ** 2 / (2 * 9.81)
    assert heights[0] == pytest.approx((5.5 * math.sin(math.pi / 4)) ** 2 / (2 * 9.81))
    np.testing.assert_allclose(heights[1:] / heights[:-1], 0.36)  # z damping 0.6, squared
    assert heights[-1] >= 0.01 > heights[-1] * 0.36  # the next one would be under 1 cm: a roll
    np.testing.assert_allclose(h.vxy[:3] / h.vxy[0], [1.0, 0.7, 0.63])


def test_the_acceptance_scene_chips() -> None:
    s = acceptance()
    p = fuzzypass.plan(s, physics="realistic", chips=True, dynamic=False)
    best = p.best_action
    assert best.action == "chip" and best.receiver == 2
    assert 0.0 < best.kick_speed <= 5.5 and best.pass_point == (1.0, 0.0)
    flat = p.best
    assert best.grade > flat.grade
    assert best.inputs["line_danger"] < flat.inputs["line_danger"]
    d = p.to_dict()
    assert d["best"]["action"] == "chip" and d["best"]["kick_speed"] <= 5.5
    assert [o["action"] for o in d["options"]] == ["chip", "pass"]


def test_a_marked_receiver_chips_with_the_dynamic_analysis() -> None:
    """The receiver marked on both sides cannot run off the line: the chip is the best action."""
    s = scene([(-3.0, 0.0), (1.0, 0.0)], [(-2.4, 0.0), (1.0, 1.5), (1.0, -1.5)])
    p = fuzzypass.plan(s, physics="realistic", chips=True)
    assert p.best_action.action == "chip" and p.best_action.kick_speed <= 5.5


def test_the_paper_has_no_chip() -> None:
    for dynamic in (True, False):
        p = fuzzypass.plan(acceptance(), physics="paper", chips=True, dynamic=dynamic)
        assert p.chips and p.chip_options == ()
        assert p.best_action is p.best and p.to_dict()["best"]["action"] == "pass"


def test_chips_off_changes_nothing() -> None:
    scenes = [fuzzypass.random_scenario(seed, "ssl-a") for seed in range(6)]
    for s in scenes:
        for physics in ("paper", "realistic"):
            default = fuzzypass.plan(s, physics=physics)
            assert fuzzypass.plan(s, physics=physics, chips=False).to_dict() == default.to_dict()
            on = fuzzypass.plan(s, physics=physics, chips=True).to_dict()
            passes = [o for o in on["options"] if o.pop("action") == "pass"]
            assert passes == default.to_dict()["options"]  # the same passes, the chips beside them
    many = fuzzypass.plan_many(scenes, physics="realistic", chips=True, shots=True)
    assert [p.to_dict() for p in many] == [
        fuzzypass.plan(s, physics="realistic", chips=True, shots=True).to_dict() for s in scenes
    ]
    assert fuzzypass.decide(SceneBatch.of(scenes[:1]), physics="realistic").chips is None


def test_actions_are_by_grade() -> None:
    for seed in range(20):
        p = fuzzypass.plan(
            fuzzypass.random_scenario(seed, "ssl-a"), physics="realistic", chips=True, shots=True
        )
        grades = [o["grade"] if o["grade"] is not None else -math.inf for o in p.to_dict()["options"]]
        assert grades == sorted(grades, reverse=True)
        for c in p.chip_options:
            assert c.kick_speed <= 5.5 and c.receive_speed <= RealisticPhysics().v_receive


def test_a_teammate_under_the_flight_does_not_block() -> None:
    high = scene([(-3.0, 0.0), (1.0, 0.0), (-1.5, 0.0)], [(-2.4, 0.0)])  # 1.5 m: the ball is ~0.7 m up
    p = fuzzypass.plan(high, physics="realistic", chips=True, dynamic=False)
    assert p.option(2).refused == {"teammate": 1} and p.option(2).grade == -math.inf
    chip = next(c for c in p.chip_options if c.receiver == 2)
    assert chip.refused == {} and math.isfinite(chip.grade)
    assert p.best_action is chip
    low = scene([(-3.0, 0.0), (1.0, 0.0), (0.0, 0.0)], [(-2.4, 0.0)])  # 3 m: past the first landing
    q = fuzzypass.plan(low, physics="realistic", chips=True, dynamic=False)
    chip = next(c for c in q.chip_options if c.receiver == 2)
    assert chip.landing < 3.0 and chip.refused == {"teammate": 1} and chip.grade == -math.inf


def test_the_chip_speed() -> None:
    ph = RealisticPhysics()
    v = chip_speed(np.array([0.05, 2.0, 4.0, 8.0, 30.0]), ph)
    assert np.isnan(v[-1]) and v[0] < 1.0  # too far; a dink over 5 cm
    assert np.all(v[1:4] <= 5.5)
    chip = ChipModel()
    _, z, speed = chip.at_distance(v[1:4], np.array([2.0, 4.0, 8.0]), ph.ball.acc_roll)
    assert np.all(z <= chip.height) and np.all(speed <= ph.v_receive)


def grid_speed(d: np.ndarray, ph: RealisticPhysics, chip: ChipModel) -> np.ndarray:
    """The chip speed by its definition: fly every grid speed to every distance, keep the fastest taken."""
    grid = chip.v_max * np.arange(1, SPEEDS + 1) / SPEEDS
    _, _, speed = chip.at_distance(grid, d[:, None], ph.ball.acc_roll)
    ok = chip.low(grid, d[:, None], ph.ball.acc_roll) & (speed <= ph.v_receive)
    best = np.where(ok, grid, -1.0).max(axis=1)
    return np.where(best > 0.0, best, np.nan)


@pytest.mark.parametrize(
    ("chip", "v_receive"),
    [
        (ChipModel(), 2.5),
        (ChipModel(angle=30.0, v_max=6.0, z_damping=0.8, max_hops=12), 4.0),
        (ChipModel(height=0.05, xy_damping_first=1.0, xy_damping=1.0, max_hops=2), 1.0),
    ],
)
def test_the_chip_speed_is_the_grid_search(chip: ChipModel, v_receive: float) -> None:
    # chip_speed reads the speed off pieces of ground distance worked out once; it must be the
    # fastest grid speed that flies low enough and slow enough there, at every distance,
    # including where one speed's piece starts or ends (a bounce, the robots' height)
    ph = RealisticPhysics(v_receive=v_receive)
    grid = chip.v_max * np.arange(1, SPEEDS + 1) / SPEEDS
    h = chip.hops(grid)
    ends = np.concatenate([h.s0[h.active], h.s_roll, chip.max_distance(grid, ph.ball.acc_roll)])
    d = np.concatenate(
        [np.linspace(0.0, 14.0, 4001), ends, np.nextafter(ends, 0.0), np.nextafter(ends, 99.0)]
    )
    np.testing.assert_array_equal(chip_speed(d, ph, chip), grid_speed(d, ph, chip))


def test_the_hop_first_layout_flies_the_same() -> None:
    chip = ChipModel()
    h = chip.hops(np.array([[2.0], [4.5], [5.5]]))
    s = np.linspace(0.0, 9.0, 50)[None, :]
    last = chip.at_distance(0, s, ACC_ROLL, h)
    first = chip.at_distance(0, s, ACC_ROLL, h.hop_first(), hop_axis=0)
    for x, y in zip(last, first, strict=True):
        np.testing.assert_array_equal(x, y)
    with pytest.raises(ValueError, match="hop_axis"):
        chip.at_distance(4.0, s, ACC_ROLL, h, hop_axis=1)


def test_one_evaluation_gives_the_chips_and_shot_of_their_own() -> None:
    # the planner grades the shot's and the chips' rows in one evaluation; each must be what
    # rate_shots and rate_chips give on their own
    from fuzzypass.model import PAPER
    from fuzzypass.shots import rate_shots

    for seed in range(5):
        s = fuzzypass.random_scenario(seed, "ssl-a")
        batch = SceneBatch.one(s)
        d = fuzzypass.decide(batch, physics="realistic", shots=True, chips=True)
        st = PAPER.settings(physics="realistic")
        a, (_, b) = s.possessor_xy[None], s.receivers
        alone = rate_shots(a, s.opponent_xy[None], b[None], s.field, s.speeds, PAPER, st)
        assert d.shots is not None and d.chips is not None
        for name in ("grade", "inputs", "aim", "refused"):
            np.testing.assert_array_equal(getattr(d.shots, name), getattr(alone, name))
        own = np.arange(b.shape[0])
        chips = rate_chips(a, d.chips.point, b[None], s.opponent_xy[None], s.field,
                           np.zeros(own.shape, np.int8)[None], PAPER, st, own=own)  # fmt: skip
        keep = d.chips.refused[0] != UNREACHABLE  # (the flat pass's codes there can refuse a chip)
        assert keep.any()
        for name in ("grade", "inputs", "kick_speed", "refused"):
            np.testing.assert_array_equal(getattr(chips, name)[0][keep], getattr(d.chips, name)[0][keep])


def test_a_physics_range_rates_the_corners() -> None:
    rng = fuzzypass.PhysicsRange.from_params(
        {}, {"opponent.v_max": [2.0, 4.0], "delay_opponent": [0.05, 0.3]}
    )
    fields = dataclasses.fields(fuzzypass.RealisticPhysics)
    nominal_physics = fuzzypass.RealisticPhysics(**{f.name: getattr(rng, f.name) for f in fields})
    s = acceptance()
    nominal = fuzzypass.plan(s, chips=True, physics=nominal_physics, dynamic=False).chip_options[0]
    robust = fuzzypass.plan(s, chips=True, physics=rng, dynamic=False).chip_options[0]
    assert robust.grade <= nominal.grade + 1e-12
    assert robust.inputs["line_danger"] >= nominal.inputs["line_danger"] - 1e-12


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"angle": 0}, "angle"),
        ({"angle": 90}, "angle"),
        ({"v_max": -1}, "v_max"),
        ({"z_damping": 1.5}, "z_damping"),
        ({"xy_damping_first": 0}, "xy_damping_first"),
        ({"max_hops": 0}, "max_hops"),
        ({"height": "high"}, "height"),
    ],
)
def test_bad_chip_models(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(ScenarioError, match=f"^{field}: "):
        ChipModel(**kwargs)


def _run(args: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(args, stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def test_cli_chips(tmp_path: Path) -> None:
    path = tmp_path / "chip.json"
    path.write_text(json.dumps(acceptance().to_dict()))
    code, out, err = _run(["plan", str(path), "--chips", "--json", "--physics", "realistic", "--static"])
    assert code == 0, err
    d = json.loads(out)
    assert d["best"]["action"] == "chip" and d["best"]["kick_speed"] <= 5.5 and d["best"]["angle"] == 45.0
    code, out, _ = _run(["plan", str(path), "--chips", "--physics", "realistic", "--static"])
    assert code == 0 and "chip to 2 at (1.00, 0.00)" in out and "best action: the chip to 2" in out
    code, out, _ = _run(["plan", str(path), "--chips"])
    assert code == 0 and "chips: none (the paper's physics has none)" in out
    code, out, _ = _run(["plan", str(path), "--json", "--physics", "realistic"])
    assert code == 0 and '"action"' not in out
    code, _, err = _run(["plan", str(path), "--chips=yes"])
    assert code == 2 and "--chips" in err


def test_a_model_with_other_inputs_cannot_chip() -> None:
    from fuzzypass.model import PAPER, PassInput

    five = PAPER.with_input(
        PassInput("x", "x", "x", "", (0.0, 1.0), "a fifth input"),
        lambda a, c, o, field, speeds, physics: np.zeros(c.shape[:-1]),
        name="five",
        description="five inputs",
    )
    system = fuzzypass.load_system("tests/systems/pass_open_angle.fis")
    with pytest.raises(ValueError, match="chips: model 'five' has inputs"):
        fuzzypass.plan(acceptance(), system, model=five, physics="realistic", chips=True)
