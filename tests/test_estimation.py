"""The physics measured from the vision stream (fuzzypass.estimation) against synthetic logs of known physics.

Every log is written by ``world.sources.ssl_kicks.write_physics_log`` (about 20 kicks of 2-6 m/s, 2
chips, 1 mm of ball noise, 5% of ball detections dropped, two overlapping cameras, robots running at
their limits now and then, opponents reacting to our kicks) and read back through the log file.
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("google.protobuf")

from fuzzypass.estimation import KEYS, PhysicsEstimate, PhysicsEstimator, estimate_logs
from fuzzypass.estimation.ball import fit_segment
from fuzzypass.estimation.robots import robot_runs, robot_tracks, team_limits
from fuzzypass.estimation.segments import RobotPoints, ball_track, find_segments
from fuzzypass.estimation.stats import combine, t_quantile
from fuzzypass.physics import BallModel, RealisticPhysics, RobotModel
from fuzzypass.world.sources.ssl_decode import decode_vision
from fuzzypass.world.sources.ssl_kicks import T0, PhysicsLog, write_physics_log
from fuzzypass.world.sources.ssl_log import LogReader

#: Grid points spanning the league: (acc_slide, acc_roll, k_switch), ours (a_max, v_max), theirs, delay.
GRID = {
    "slow carpet, slow us": ((-2.8, -0.26, 0.64), (1.5, 2.2), (3.5, 3.2), 0.10),
    "fast carpet, fast us": ((-3.9, -0.40, 0.70), (3.5, 3.2), (1.5, 2.2), 0.30),
    "middle": ((-3.35, -0.33, 0.67), (2.5, 2.7), (2.5, 2.7), 0.20),
    "fast top, slow start": ((-2.8, -0.40, 0.70), (1.5, 3.2), (3.5, 2.2), 0.15),
    "slow top, quick start": ((-3.9, -0.26, 0.64), (3.5, 2.2), (1.5, 3.2), 0.25),
}
#: How close each estimate must be: (relative, absolute) - a key passes within either.
TOLERANCE = {
    "ball.acc_slide": (0.15, 0.0),
    "ball.acc_roll": (0.10, 0.0),
    "ball.k_switch": (0.0, 0.05),
    "robot.v_max": (0.10, 0.0),
    "robot.a_max": (0.20, 0.0),
    "opponent.v_max": (0.10, 0.0),
    "opponent.a_max": (0.20, 0.0),
}

_cache: dict[tuple[Any, ...], tuple[PhysicsLog, PhysicsEstimate]] = {}


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("kicks")


def _config(point: str) -> dict[str, Any]:
    ball, ours, theirs, delay = GRID[point]
    return {
        "ball": BallModel(*ball),
        "ours": RobotModel(*ours),
        "theirs": RobotModel(*theirs),
        "delay_opponent": delay,
    }


def measured(folder: Path, point: str, seed: int, **kw: Any) -> tuple[PhysicsLog, PhysicsEstimate]:
    """A grid point's log for ``seed`` (written once) and its estimate."""
    key = (point, seed, tuple(sorted(kw.items())))
    if key not in _cache:
        path = folder / f"{abs(hash(key))}.log"
        log = write_physics_log(str(path), **_config(point), seed=seed, **kw)
        _cache[key] = (log, estimate_logs([str(path)], team=log.our_color))
    return _cache[key]


def close(key: str, value: float, truth: float) -> bool:
    rel, ab = TOLERANCE[key]
    return abs(value - truth) <= max(rel * abs(truth), ab)


def covered(est: PhysicsEstimate, truth: dict[str, float]) -> dict[str, bool]:
    return {k: est.interval[k][0] <= truth[k] <= est.interval[k][1] for k in KEYS}


# -- accuracy and intervals -------------------------------------------------------------------------


@pytest.mark.parametrize("point", list(GRID))
def test_the_estimate_recovers_the_physics_across_the_leagues_range(folder: Path, point: str) -> None:
    for seed in (0, 1):
        log, est = measured(folder, point, seed)
        assert est.source == "measured"
        for key in TOLERANCE:
            assert close(key, est.params[key], log.params[key]), (point, seed, key, est.params[key])
            assert est.samples[key] >= 1, (point, seed, key)
        if est.samples["delay_opponent"]:  # else a note says why (too few reactions seen)
            assert abs(est.params["delay_opponent"] - log.params["delay_opponent"]) < 0.05
        assert est.samples["kicks"] >= 10 and est.samples["ball.k_switch"] >= 6


@pytest.mark.parametrize("point", ["slow carpet, slow us", "fast carpet, fast us"])
def test_the_intervals_hold_the_truth_in_at_least_9_of_10_logs(folder: Path, point: str) -> None:
    hits = dict.fromkeys(KEYS, 0)
    delays = 0
    for seed in range(10):
        log, est = measured(folder, point, seed)
        delays += est.samples["delay_opponent"] > 0
        for key, inside in covered(est, log.params).items():
            hits[key] += inside
            lo, hi = est.interval[key]
            assert lo <= est.params[key] <= hi
        for key in TOLERANCE:
            assert close(key, est.params[key], log.params[key]), (point, seed, key)
    assert all(n >= 9 for n in hits.values()), hits
    assert delays >= 8  # the opponents' delay measured in most logs


def test_the_intervals_narrow_as_kicks_come_in(folder: Path) -> None:
    log, _ = measured(folder, "middle", 0)
    est = PhysicsEstimator(team="yellow")
    widths, kicks = [], []
    early = log.kicks[3].t  # three kicks measured by then
    for rec in LogReader(log.path):
        frame, geometry = decode_vision(rec.payload)
        if geometry is not None:
            est.on_geometry(geometry)
        if frame is not None:
            if not widths and frame.t_capture > early:
                e = est.estimate()
                widths.append(e.interval["ball.acc_roll"][1] - e.interval["ball.acc_roll"][0])
                kicks.append(e.samples["ball.acc_roll"])
            est.on_vision(frame)
    e = est.estimate()
    widths.append(e.interval["ball.acc_roll"][1] - e.interval["ball.acc_roll"][0])
    kicks.append(e.samples["ball.acc_roll"])
    assert kicks[0] < kicks[1] and widths[1] < widths[0]


# -- priors ---------------------------------------------------------------------------------------


def test_before_any_kick_the_estimate_is_the_geometrys_ball_or_the_defaults(folder: Path) -> None:
    est = PhysicsEstimator(team="yellow").estimate()
    assert est.source == "default" and est.prior == "default"
    defaults = RealisticPhysics()
    assert est.params["ball.acc_roll"] == defaults.ball.acc_roll
    assert est.params["robot.v_max"] == defaults.robot.v_max == est.params["opponent.v_max"]
    assert est.params["delay_opponent"] == defaults.delay_opponent
    assert all(est.samples[k] == 0 for k in KEYS)
    assert any("no kick was seen" in n for n in est.notes)
    # a log's geometry packets carry a ball model (wrong on purpose): the prior until kicks come
    prior = BallModel(-3.0, -0.5, 0.6)
    path = folder / "prior.log"
    log = write_physics_log(str(path), **_config("middle"), seed=3, geometry_ball=prior, kicks=10, chips=0)
    live = PhysicsEstimator(team="yellow")
    first_kick = log.kicks[0].t
    before = None
    for rec in LogReader(str(path)):
        frame, geometry = decode_vision(rec.payload)
        if geometry is not None:
            live.on_geometry(geometry)
        if frame is not None:
            if before is None and frame.t_capture >= first_kick:
                before = live.estimate()
            live.on_vision(frame)
    # (robots may have been measured already: then the source is "measured")
    assert before is not None and before.source in ("geometry", "measured") and before.prior == "geometry"
    assert before.params["ball.acc_roll"] == -0.5 and before.params["ball.k_switch"] == 0.6
    assert before.samples["ball.acc_roll"] == 0
    after = live.estimate()
    assert after.source == "measured" and after.prior == "geometry"
    for key in ("ball.acc_slide", "ball.acc_roll", "ball.k_switch"):
        assert close(key, after.params[key], log.params[key]), key
        assert after.interval[key][0] <= log.params[key] <= after.interval[key][1], key


def test_a_measurement_is_blended_with_the_prior_by_its_precision() -> None:
    from fuzzypass.estimation.estimate import blend
    from fuzzypass.estimation.stats import Combined

    priors = PhysicsEstimator().priors()
    loose = Combined(-0.30, 0.06, (-0.42, -0.18), 1, 0, 0.0)  # as uncertain as the prior
    tight = Combined(-0.30, 0.0006, (-0.3012, -0.2988), 30, 0, 0.0)
    a = blend({"ball.acc_roll": loose}, priors, {}, [], geometry=False)
    b = blend({"ball.acc_roll": tight}, priors, {}, [], geometry=True)
    assert math.isclose(a.params["ball.acc_roll"], (priors["ball.acc_roll"] - 0.30) / 2)
    lo, hi = a.interval["ball.acc_roll"]
    assert math.isclose(hi - lo, 2 * 2.0 * 0.06 / math.sqrt(2), rel_tol=1e-6)  # its quantile, the blend's sd
    assert abs(b.params["ball.acc_roll"] + 0.30) < 1e-4 and b.samples["ball.acc_roll"] == 30
    assert (a.source, a.prior, b.prior) == ("measured", "default", "geometry")


# -- what is left out -----------------------------------------------------------------------------


def test_chips_are_left_out(folder: Path) -> None:
    path = folder / "chips.log"
    log = write_physics_log(str(path), **_config("middle"), seed=11, kicks=8, chips=5)
    est = PhysicsEstimator(team="yellow")
    for rec in LogReader(str(path)):
        est.feed("vision", rec.payload)
    fits = est.kicks()
    chips = [k.t for k in log.kicks if k.chip]
    assert len(chips) == 5
    fitted = 0
    for t in chips:
        near = [reason for fit, reason in fits if abs(fit.t_first - t) < 0.1]
        assert all(reason for reason in near), (t, near)  # no fit of a chip is used
        fitted += bool(near)
    assert fitted >= 3
    flat = [k.t for k in log.kicks if not k.chip]
    used = [fit for fit, reason in fits if not reason]
    assert len(used) >= 6
    assert all(min(abs(f.t_first - t) for t in flat) < 0.1 for f in used)
    e = est.estimate()
    assert e.samples["kicks_left_out"] >= fitted
    assert any("left out" in n for n in e.notes)
    for key in ("ball.acc_slide", "ball.acc_roll", "ball.k_switch"):
        assert close(key, e.params[key], log.params[key]), key


def _estimates_around(
    path: str, at: float, after: float
) -> tuple[PhysicsEstimate, PhysicsEstimate, PhysicsEstimator]:
    est = PhysicsEstimator(team="yellow")
    before = later = None
    for rec in LogReader(path):
        frame, geometry = decode_vision(rec.payload)
        if geometry is not None:
            est.on_geometry(geometry)
        if frame is None:
            continue
        if before is None and frame.t_capture >= at:
            before = est.estimate()
        if later is None and frame.t_capture >= at + after:
            later = est.estimate()
        est.on_vision(frame)
    assert before is not None and later is not None
    return before, later, est


def _no_jump(before: PhysicsEstimate, after: PhysicsEstimate) -> None:
    for key in KEYS:
        b, a = before.params[key], after.params[key]
        assert abs(a - b) <= 0.03 * abs(b) + 0.005, (key, b, a)


@pytest.mark.parametrize("event", ["teleport", "vanish", "repeat"])
def test_odd_data_makes_no_estimate_jump(folder: Path, event: str) -> None:
    base, _ = measured(folder, "middle", 4)
    # the event strikes mid-play: while a kick rolls (teleport, repeat) or a robot runs (vanish)
    at = base.kicks[len(base.kicks) // 2].t - T0 + 0.25
    path = folder / f"{event}.log"
    log = write_physics_log(str(path), **_config("middle"), seed=4, **{event: at})
    before, after, est = _estimates_around(str(path), log.events[event], 2.0)
    _no_jump(before, after)
    full = est.estimate()
    for key in TOLERANCE:
        assert close(key, full.params[key], log.params[key]), (event, key)
    if event == "repeat":
        assert est.counters["repeats"] >= 50 and est.counters["stale"] >= 50
        assert any("repeating" in n for n in full.notes)
    if event == "teleport":  # the ball put elsewhere is neither a kick nor a segment's end that fits
        assert full.samples["kicks"] <= len(log.kicks)


def test_robots_that_never_hurry_keep_the_defaults_and_say_so(folder: Path) -> None:
    log, est = measured(folder, "middle", 5, hurry=False, kicks=10, chips=0)
    defaults = RealisticPhysics().robot
    for prefix in ("robot", "opponent"):
        assert est.params[f"{prefix}.v_max"] == defaults.v_max and est.samples[f"{prefix}.v_max"] == 0
        assert est.params[f"{prefix}.a_max"] == defaults.a_max
    assert any("no robot of yellow hurried" in n for n in est.notes)
    assert any("no robot of blue hurried" in n for n in est.notes)
    assert close("ball.acc_roll", est.params["ball.acc_roll"], log.params["ball.acc_roll"])


def test_the_delay_needs_reactions_to_our_kicks(folder: Path) -> None:
    log, _ = measured(folder, "middle", 0)
    theirs = estimate_logs([log.path], team="blue")  # yellow, now the opponents, never reacts
    assert theirs.params["delay_opponent"] == RealisticPhysics().delay_opponent
    assert theirs.samples["delay_opponent"] == 0
    assert any(n.startswith("delay_opponent:") for n in theirs.notes)
    # and the colours swap robot.* and opponent.*
    _, ours = measured(folder, "middle", 0)
    assert math.isclose(theirs.params["robot.v_max"], ours.params["opponent.v_max"], rel_tol=1e-9)


# -- the estimate's forms -------------------------------------------------------------------------


def test_the_estimate_builds_realistic_physics_with_the_opponents_limits(folder: Path) -> None:
    log, est = measured(folder, "slow carpet, slow us", 0)
    physics = est.physics()
    assert isinstance(physics, RealisticPhysics)
    assert math.isclose(physics.ball.acc_roll, est.params["ball.acc_roll"])
    assert math.isclose(physics.robot.v_max, est.params["robot.v_max"])
    assert physics.opponent is not None and math.isclose(physics.opponent.v_max, est.params["opponent.v_max"])
    assert math.isclose(physics.delay_opponent, est.params["delay_opponent"])
    base = RealisticPhysics(v_receive=2.0)
    assert est.physics(base).v_receive == 2.0
    scene = est.scene_physics()
    assert RealisticPhysics.from_dict(scene).opponent == RobotModel(
        a_max=round(est.params["opponent.a_max"], 5), v_max=round(est.params["opponent.v_max"], 5)
    )
    d = est.to_dict()
    assert set(d) == {"params", "interval", "samples", "notes", "source", "physics"}
    assert list(d["params"]) == list(KEYS) and set(d["interval"]) == set(KEYS)
    assert all(isinstance(v, int) for v in d["samples"].values())
    assert log.params.keys() == set(KEYS)


def test_several_logs_pool_their_kicks(folder: Path) -> None:
    a, ea = measured(folder, "middle", 0)
    b, eb = measured(folder, "middle", 1)
    both = estimate_logs([a.path, b.path])
    assert both.samples["kicks"] == ea.samples["kicks"] + eb.samples["kicks"]
    for key in TOLERANCE:
        assert close(key, both.params[key], a.params[key])


def test_the_newest_data_counts_unless_asked_not_to(folder: Path) -> None:
    a, ea = measured(folder, "middle", 0)
    est = PhysicsEstimator()
    for rec in LogReader(a.path):
        est.feed("vision", rec.payload)
    older, newest = est.estimate(newest=False), est.estimate()
    assert 0 < older.samples["kicks"] < newest.samples["kicks"] == ea.samples["kicks"]
    est.end_log()  # the end of the log: everything is analysed
    assert est.estimate(newest=False).samples["kicks"] == ea.samples["kicks"]


def test_a_restart_of_the_cameras_is_a_new_log(folder: Path) -> None:
    a, ea = measured(folder, "middle", 0)
    est = PhysicsEstimator()
    for _ in range(2):  # the same log twice: its capture times go back
        for rec in LogReader(a.path):
            est.feed("vision", rec.payload)
    assert est.counters["restarts"] == 1
    assert est.estimate().samples["kicks"] == 2 * ea.samples["kicks"]


# -- the parts ------------------------------------------------------------------------------------


def test_a_noise_free_kick_is_fitted_exactly() -> None:
    for ball, v0, t0 in (
        (BallModel(-2.8, -0.26, 0.64), 2.0, 0.011),
        (BallModel(-3.9, -0.4, 0.7), 6.0, 0.002),
    ):
        t = np.arange(1, 1 + int(60 * min(2.5, float(ball.stop_time(v0)) - 0.5))) / 60.0
        s = ball.distance(v0, t - t0)
        u = np.array([0.6, -0.8])
        fit = fit_segment(t, 1.0 + s[:, None] * u, np.ones(2), True)
        assert fit is not None and fit.phases == "both"
        assert math.isclose(fit.acc_slide, ball.acc_slide, rel_tol=1e-5)
        assert math.isclose(fit.acc_roll, ball.acc_roll, rel_tol=1e-5)
        assert math.isclose(fit.k_switch, ball.k_switch, rel_tol=1e-5)
        assert math.isclose(fit.t0, t0, abs_tol=1e-5) and math.isclose(fit.v0, v0, rel_tol=1e-5)
    # cut short while sliding: only acc_slide
    ball = BallModel(-3.0, -0.3, 0.65)
    t = np.arange(1, 15) / 60.0
    fit = fit_segment(t, np.stack([ball.distance(5.0, t), 0 * t], 1), np.zeros(2), True)
    assert fit is not None and fit.phases == "slide" and math.isclose(fit.acc_slide, -3.0, rel_tol=1e-6)
    assert math.isnan(fit.acc_roll) and math.isnan(fit.k_switch)


def test_a_segment_ends_where_a_robot_touches_the_ball() -> None:
    ball = BallModel()
    t = np.arange(0, 120) / 60.0
    s = ball.distance(3.0, t - 0.5)  # still for 0.5 s, then kicked along x from (0, 0)
    track = ball_track(t, np.stack([s, 0 * s], 1))
    stand = 2.0  # a robot stands on the path
    robots = RobotPoints.of(
        np.r_[t, t], np.r_[np.zeros(t.size, np.int64), np.ones(t.size, np.int64)],
        np.r_[np.tile([[-0.1115, 0.0]], (t.size, 1)), np.tile([[stand, 0.0]], (t.size, 1))],
    )  # fmt: skip
    (seg,) = find_segments(track, robots, (4.5, 3.0), 0.1115)
    assert seg.end == "touch" and seg.kicker == 0 and seg.still
    assert track.xy[seg.stop - 1, 0] < stand - 0.1115 - 0.03 <= track.xy[seg.stop, 0]
    # without the robot, the ball leaves the field at x = 1.5
    robots = RobotPoints.of(t, np.zeros(t.size, np.int64), np.tile([[-0.1115, 0.0]], (t.size, 1)))
    (seg,) = find_segments(track, robots, (1.5, 3.0), 0.1115)
    assert seg.end == "out" and track.xy[seg.stop - 1, 0] <= 1.5 < track.xy[seg.stop, 0]


def test_a_robot_run_gives_its_top_speed_and_acceleration() -> None:
    h = 1 / 60
    t = np.arange(0, 6, h)
    tau = np.clip(t - 0.5, 0, None)
    x = np.where(tau < 1.0, 1.25 * tau**2, 1.25 + 2.5 * (tau - 1.0))  # 2.5 m/s^2 to 2.5 m/s
    rng = np.random.default_rng(1)
    xy = np.stack([x, 0 * x], 1) + rng.normal(0, 0.0013, (t.size, 2))
    tr = robot_tracks(RobotPoints.of(t, np.full(t.size, 7, np.int64), xy))
    assert 0.0008 < tr.noise < 0.002
    lim = team_limits(robot_runs(tr), 0)
    assert lim.v_max is not None and lim.a_max is not None and lim.robots == 1
    assert lim.v_max.interval[0] <= 2.5 <= lim.v_max.interval[1]
    assert abs(lim.a_max.value - 2.5) < 0.1


def test_pooling_and_the_t_quantile() -> None:
    assert [round(t_quantile(0.975, n), 3) for n in (1, 2, 4, 9, 120)] == [12.706, 4.303, 2.776, 2.262, 1.980]
    assert t_quantile(0.025, 5) == -t_quantile(0.975, 5)
    one = combine([1.0], [0.1])
    assert one is not None and one.n == 1 and math.isclose(one.interval[1] - 1.0, 0.196, rel_tol=1e-3)
    assert combine([math.nan], [0.1]) is None
    # a real spread between measurements widens the interval beyond their own errors
    spread = combine([1.0, 1.2, 0.8, 1.1, 0.9], [0.001] * 5)
    assert spread is not None and spread.left_out == 0 and spread.interval[1] - spread.interval[0] > 0.2


# -- cost -----------------------------------------------------------------------------------------


def test_the_generator_is_deterministic_and_quick(tmp_path: Path) -> None:
    kw = _config("middle") | {"seed": 9, "kicks": 12, "chips": 1}
    began = time.perf_counter()
    a = write_physics_log(str(tmp_path / "a.log"), **kw)
    took = time.perf_counter() - began
    b = write_physics_log(str(tmp_path / "b.log"), **kw)
    assert (tmp_path / "a.log").read_bytes() == (tmp_path / "b.log").read_bytes()
    assert dataclasses.replace(a, path="") == dataclasses.replace(b, path="")
    assert a.seconds > 30 and took < 10.0 * max(a.seconds / 60.0, 1.0)  # about 0.6 s a minute measured


def test_a_frame_costs_little(tmp_path: Path) -> None:
    path = tmp_path / "a.log"
    write_physics_log(str(path), **_config("middle"), seed=2, kicks=6, chips=0, preset="ssl-a", cameras=4)
    frames = [f for f, _ in (decode_vision(r.payload) for r in LogReader(str(path))) if f is not None]
    est = PhysicsEstimator()
    began = time.perf_counter()
    for f in frames:
        est.on_vision(f)
    per_world_frame = (time.perf_counter() - began) / len(frames) * 4
    assert per_world_frame < 1e-3  # about 30 us measured for an 11 v 11 frame on 4 cameras
