"""Chips judged and counted: the chip's judge (over robots, into them, blocked where low) and evaluate --chips."""

from __future__ import annotations

import hashlib
import io
import json
import math

import numpy as np
import pytest

from fuzzypass.chip_judge import simulate_chips
from fuzzypass.chips import CHIP, chip_speed
from fuzzypass.cli import main
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.judge_rules import BLOCKED, COMPLETED, ILLEGAL, INTERCEPTED, OUT, STOPPED
from fuzzypass.physics import PHYSICS, RealisticPhysics, RobotModel
from fuzzypass.simulate import simulate_kicks
from fuzzypass.util import FloatArray
from fuzzypass.world import FIELD_PRESETS, Speeds

FIELD = FIELD_PRESETS["ssl-a"].field
REAL = RealisticPhysics()  # the realistic defaults: PHYSICS["realistic"]
NOBODY = np.zeros((1, 0, 2))
ERRORS = np.radians(np.linspace(-2.0, 2.0, 5))[None, :]


def _brute(
    a: FloatArray, c: FloatArray, v: float, b: FloatArray, opponents: FloatArray, mates: FloatArray, e: float,
    dt: float = 1e-3,
) -> tuple[int, float]:  # fmt: skip
    """One chip stepped at ``dt``: every robot's first touch where the ball is low, the outcome code."""
    head = math.atan2(c[1] - a[1], c[0] - a[0]) + e
    u = np.array([math.cos(head), math.sin(head)])
    h = CHIP.hops(v)
    t_stop = float(h.t_roll + h.v_roll / -REAL.ball.acc_roll)
    t = np.arange(0.0, t_stop + 2 * dt, dt)
    s, z = CHIP.position(v, t, REAL.ball.acc_roll)
    low = (z <= CHIP.height) & (t >= v * math.sin(math.radians(CHIP.angle)) / CHIP.g)
    pts = a + s[:, None] * u
    outside = (np.abs(pts[:, 0]) > FIELD.half_length) | (np.abs(pts[:, 1]) > FIELD.half_width)
    t_out = float(t[np.argmax(outside)]) if outside.any() else math.inf
    alive = t <= min(t_out, t_stop)

    def first(r: FloatArray, robot: RobotModel | None, delay: float) -> float:
        rho = REAL.touch + (0.0 * t if robot is None else robot.distance(t, delay))
        hit = low & alive & (np.hypot(pts[:, 0] - r[0], pts[:, 1] - r[1]) <= rho)
        return float(t[np.argmax(hit)]) if hit.any() else math.inf

    t_recv = first(b, REAL.robot, REAL.delay_receiver)
    t_opp = min((first(r, REAL.opponent_robot, REAL.delay_opponent) for r in opponents), default=np.inf)
    t_mate = min((first(r, None, 0.0) for r in mates), default=np.inf)
    if t_mate < t_recv and t_mate < t_opp:
        return BLOCKED, t_mate
    if t_opp < t_recv:
        return INTERCEPTED, t_opp
    if np.isfinite(t_recv):
        at = pts[round(t_recv / dt)][None]
        return (ILLEGAL if FIELD.in_defense_area(at, REAL.robot_radius)[0] else COMPLETED), t_recv
    return (OUT if t_out < t_stop else STOPPED), min(t_out, t_stop)


@pytest.mark.parametrize("seed", [1, 2])
def test_the_judge_agrees_with_a_1ms_step_simulation(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n, k = 60, 3
    a = np.column_stack([rng.uniform(-5, 5, n), rng.uniform(-4, 4, n)])
    ang, dist = rng.uniform(-np.pi, np.pi, n), rng.uniform(0.5, 7.0, n)
    c = np.clip(a + np.column_stack([np.cos(ang), np.sin(ang)]) * dist[:, None], [-5.9, -4.4], [5.9, 4.4])
    v = rng.uniform(1.0, 5.5, n)
    b = c + rng.normal(0.0, 0.5, (n, 2))
    o = np.stack([rng.uniform(-6, 6, (n, 4)), rng.uniform(-4.5, 4.5, (n, 4))], axis=-1)
    # teammates near the line, some under the flight and some where it comes down
    along = rng.uniform(0.1, 1.0, (n, 2))[..., None] * (c - a)[:, None, :]
    mates = a[:, None, :] + along + rng.normal(0.0, 0.08, (n, 2, 2))
    e = rng.normal(0.0, math.radians(2.0), (n, k))
    fast = simulate_chips(a, c, v, b, o, FIELD, e, teammates=mates)
    agree, times = 0, []
    for i in range(n):
        for j in range(k):
            code, t = _brute(a[i], c[i], v[i], b[i], o[i], mates[i], e[i, j])
            agree += code == fast.outcome[i, j]
            if code == fast.outcome[i, j] and code in (COMPLETED, INTERCEPTED, BLOCKED):
                times.append(abs(t - fast.time[i, j]))
    assert agree >= 0.99 * n * k
    assert len(times) > n and max(times) <= 1.1e-3  # within the reference's step
    assert {COMPLETED, INTERCEPTED, BLOCKED} <= set(fast.outcome.ravel().tolist())


def test_the_default_physics_is_the_realistic_one() -> None:
    assert PHYSICS["realistic"] == REAL


def test_a_chip_over_a_standing_opponent_completes_where_the_flat_pass_is_intercepted() -> None:
    a, b, o = [[-3.0, 0.0]], [[1.0, 0.0]], [[[-2.4, 0.0]]]
    flat = simulate_kicks(a, b, b, o, FIELD, Speeds(), ERRORS, physics="realistic")
    assert (flat.outcome == INTERCEPTED).all()
    v = chip_speed(np.array([4.0]), REAL)
    chip = simulate_chips(a, b, v, b, o, FIELD, ERRORS)
    assert (chip.outcome == COMPLETED).all() and (chip.interceptor == -1).all()
    assert (chip.point[..., 0] > 0.0).all() and (chip.point[..., 0] < 1.0).all()  # the receiver meets it
    with pytest.raises(ValueError, match="paper physics has no chip"):
        simulate_chips(a, b, v, b, o, FIELD, ERRORS, physics="paper")


def test_a_chip_into_a_robot_where_it_lands_is_intercepted() -> None:
    v = 4.5
    landing = float(CHIP.first_landing(v))
    a, c = [[-3.0, 0.0]], [[1.0, 0.0]]
    o = simulate_chips(a, c, [v], c, [[[-3.0 + landing, 0.0]]], FIELD, ERRORS)
    assert (o.outcome == INTERCEPTED).all() and (o.interceptor == 0).all()
    assert (o.point[..., 0] < -3.0 + landing).all()  # on its way down, before the ground
    over = simulate_chips(a, c, [v], c, [[[-3.0 + landing / 2, 0.0]]], FIELD, ERRORS)
    assert (over.outcome == COMPLETED).all()  # the same robot under the apex: it flies over


def test_a_teammate_under_the_flight_does_not_block_and_one_at_the_landing_does() -> None:
    v = 4.5
    landing = float(CHIP.first_landing(v))
    a, c = [[0.0, 0.0]], [[3.0, 0.0]]
    under = simulate_chips(a, c, [v], c, NOBODY, FIELD, ERRORS, teammates=[[[landing / 2, 0.0]]])
    assert (under.outcome == COMPLETED).all()
    down = simulate_chips(a, c, [v], c, NOBODY, FIELD, ERRORS, teammates=[[[landing, 0.0]]])
    assert (down.outcome == BLOCKED).all() and (down.blocker == 0).all()
    flat = simulate_kicks(a, c, c, NOBODY, FIELD, Speeds(), ERRORS, physics="realistic",
                          teammates=[[[landing / 2, 0.0]]])  # fmt: skip
    assert (flat.outcome == BLOCKED).all()


def test_vectorised_over_scenes_and_kicks() -> None:
    rng = np.random.default_rng(4)
    a = np.column_stack([rng.uniform(-5, 0, 30), rng.uniform(-3, 3, 30)])
    c = a + np.array([3.0, 0.5])
    v = rng.uniform(2.0, 5.5, 30)
    o = rng.uniform(-5, 5, (30, 3, 2))
    e = rng.normal(0, 0.04, (30, 4))
    whole = simulate_chips(a, c, v, c, o, FIELD, e)
    for i in (0, 11, 29):
        one = simulate_chips(a[i], c[i], v[i], c[i], o[i], FIELD, e[i])
        assert one.outcome.tolist() == whole.outcome[i].tolist()
        assert np.array_equal(one.time, whole.time[i])


NAMES = ["fuzzy-dynamic", "fuzzy-static", "nearest"]
#: sha256 of the JSON of realistic runs without and with shots, made before chips were judged.
BEFORE_CHIPS = "9307bddfc3ba320a645b965a576657d9641eb9f1134219ccf1315d1662457b5a"


def test_without_chips_the_report_is_as_before_bit_for_bit() -> None:
    names = [*NAMES, "oracle"]
    runs = [
        evaluate_policies(
            60, 7, kicks=4, physics="realistic", policies=names, shots=shots, chips=False
        ).to_dict()
        for shots in (False, True)
    ]
    assert hashlib.sha256(json.dumps(runs, sort_keys=True).encode()).hexdigest() == BEFORE_CHIPS
    assert "chips" not in runs[0]["settings"] and "chips" not in runs[1]["policies"]["fuzzy-dynamic"]


def test_evaluate_counts_chips() -> None:
    r = evaluate_policies(300, 2, kicks=4, physics="realistic", policies=NAMES, chips=True, calibration=False)
    assert r.settings["chips"] is True
    stat = r.policies["fuzzy-static"]
    assert stat.chips is not None and stat.chip_share is not None and stat.chip_completion_rate is not None
    assert 0 < stat.chips < stat.passes and stat.chips % 4 == 0
    assert stat.chip_share == stat.chips / stat.passes and 0.5 < stat.chip_completion_rate <= 1.0
    rates = (
        stat.completion_rate + stat.interception_rate + stat.out_rate + stat.blocked_rate + stat.illegal_rate
    )
    assert rates + (stat.stopped_rate or 0.0) == pytest.approx(1.0)
    assert r.policies["nearest"].chips == 0
    d = r.to_dict()["policies"]["fuzzy-static"]
    assert d["chips"] == stat.chips and d["chip_share"] == pytest.approx(stat.chip_share)
    plain = evaluate_policies(300, 2, kicks=4, physics="realistic", policies=["nearest"], calibration=False)
    assert plain.policies["nearest"].expected_gain == r.policies["nearest"].expected_gain
    both = evaluate_policies(300, 2, kicks=4, physics="realistic", policies=NAMES[:1], chips=True, shots=True,
                             calibration=False).policies["fuzzy-dynamic"]  # fmt: skip
    assert both.shots is not None and both.chips is not None and both.shots + both.chips < both.passes


def test_chips_need_realistic_physics() -> None:
    with pytest.raises(ValueError, match="the paper's physics has no chip"):
        evaluate_policies(20, 1, kicks=2, policies=NAMES, chips=True)
    with pytest.raises(ValueError, match="planned_with is paper"):
        evaluate_policies(
            20, 1, kicks=2, policies=NAMES, chips=True, physics="realistic", planned_with="paper"
        )


def test_seeds_and_workers_give_the_same_report() -> None:
    kw = {"kicks": 3, "policies": NAMES[:2], "chips": True, "calibration": False, "physics": "realistic"}
    one = evaluate_policies(320, 4, jobs=1, **kw).to_dict()  # type: ignore[arg-type]
    assert one == evaluate_policies(320, 4, jobs=1, **kw).to_dict()  # type: ignore[arg-type]
    assert one == evaluate_policies(320, 4, jobs=2, **kw).to_dict()  # type: ignore[arg-type]
    assert one != evaluate_policies(320, 5, jobs=1, **kw).to_dict()  # type: ignore[arg-type]


def test_cli_evaluate_chips() -> None:
    out, err = io.StringIO(), io.StringIO()
    args = ["evaluate", "--scenarios", "80", "--kicks", "3", "--policies", "fuzzy-static,nearest", "--chips"]
    assert main([*args, "--physics", "realistic", "--json"], stdout=out, stderr=err) == 0
    got = json.loads(out.getvalue())
    assert got["settings"]["chips"] is True and got["policies"]["fuzzy-static"]["chips"] > 0
    out = io.StringIO()
    assert main([*args, "--physics", "realistic", "--shots"], stdout=out, stderr=err) == 0
    assert (
        "| shots | goals | shot share | goal rate | chips | chip share | chip completion |" in out.getvalue()
    )
    for physics in ("paper", "both"):
        err = io.StringIO()
        assert main([*args, "--physics", physics], stdout=io.StringIO(), stderr=err) == 2
        assert (
            "--chips" in err.getvalue() and "no chip" in err.getvalue() and "Traceback" not in err.getvalue()
        )
