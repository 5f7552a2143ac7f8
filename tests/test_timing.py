"""The paper's inputs as times, the realistic reach region, and the planner under both physics."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import fuzzypass
from fuzzypass import Scenario, decide, evaluate_pass, grade_map, plan
from fuzzypass.geometry import candidate_points, pass_inputs_many
from fuzzypass.model import PAPER, ModelError
from fuzzypass.physics import PHYSICS, BallModel, PaperPhysics, RealisticPhysics, RobotModel
from fuzzypass.timing import (
    REACH_SCAN,
    REACH_STEPS,
    _clock,
    kick_of,
    reach_candidates,
    reach_edges,
    reaches,
    time_dangers_many,
)
from fuzzypass.world import SceneBatch, Speeds, random_scenes

REALISTIC = PHYSICS["realistic"]
assert isinstance(REALISTIC, RealisticPhysics)


def passes(seed: int, count: int = 60, preset: str = "paper") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Passers (S, 2), pass points (S, n, 66, 2) over every receiver's disk, opponents (S, m, 2)."""
    b = random_scenes(seed, count, preset)
    a = b.possessor_xy
    recv = b.receiver_xy()
    c = candidate_points(a[:, None, :], recv, b.speeds.k, 4, 16)
    return a, c, b.opponent_xy


def test_the_time_form_under_the_paper_physics_gives_todays_dangers() -> None:
    for seed, speeds in [(1, Speeds()), (2, Speeds(6.5, 2.0)), (3, Speeds(4.0, 3.0))]:
        a, c, o = passes(seed)
        # also: an opponent on a pass line, one on a pass point, a pass to the passer, an absent opponent
        o = o.copy()
        o[0, 0] = 0.5 * (a[0] + c[0, 0, 5])
        o[1, 0] = c[1, 0, 7]
        c = c.copy()
        c[2, 0, 3] = a[2]
        o[3, 1] = np.nan
        today = pass_inputs_many(a, c, o, (7.5, 0.0), speeds.k)
        line, recv = time_dangers_many(a, c, o, PaperPhysics(), speeds)
        for new, old in ((line, today[..., 1]), (recv, today[..., 2])):
            assert np.array_equal(np.isinf(new), np.isinf(old))
            assert np.isinf(old).any() or seed > 1
            fin = np.isfinite(old)
            np.testing.assert_allclose(new[fin], old[fin], rtol=1e-12, atol=1e-12)
            assert old[fin].max() > 3.0  # dangerous passes are in the sample


def test_the_realistic_dangers_are_the_time_formula_with_the_physics_models_times() -> None:
    a, c, o = passes(9)
    for physics in (REALISTIC, RealisticPhysics(ball=BallModel(-5.0, -0.2, 0.3), v_kick_max=3.0)):
        line, recv = time_dangers_many(a, c, o, physics, Speeds())
        # the reference: the physics model's own methods, opponent by opponent axis (m, S, n, 66)
        ac = c - a[:, None, None, :]
        length = np.hypot(ac[..., 0], ac[..., 1])
        ao = o.transpose(1, 0, 2)[:, :, None, None, :] - a[None, :, None, None, :]
        dot = (ao * ac).sum(-1)
        am = dot / length
        h = np.abs(ao[..., 0] * ac[..., 1] - ao[..., 1] * ac[..., 0]) / length
        counts = (dot > 0) & (dot <= length**2)
        v0, ok = physics.kick_speed(length)
        ratio = 3 * physics.ball_time(am, v0) / physics.robot_time(h, physics.delay_opponent)
        expected_line = np.where(counts, ratio, 0.0).max(axis=0, initial=0.0)
        co = np.hypot(*(o.transpose(1, 0, 2)[:, :, None, None, :] - c[None]).transpose(4, 0, 1, 2, 3))
        t_opp = physics.robot_time(co, physics.delay_opponent).min(axis=0)
        expected_recv = 3 * physics.ball_time(length, v0) / t_opp
        assert not ok.all() or physics is REALISTIC
        np.testing.assert_allclose(line, expected_line, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(recv[ok], expected_recv[ok], rtol=1e-12, atol=1e-12)
        assert np.isinf(recv[~ok]).all()


def test_a_faster_opponent_never_lowers_a_danger() -> None:
    a, c, o = passes(4)
    slow = time_dangers_many(a, c, o, REALISTIC, Speeds())
    for robot in (RobotModel(a_max=4.0), RobotModel(v_max=2.5), RobotModel(6.0, 3.0)):
        fast = time_dangers_many(a, c, o, dataclasses.replace(REALISTIC, robot=robot), Speeds())
        for f, s in zip(fast, slow, strict=True):
            assert np.all(f >= s)
            assert np.any(f > s)
    # the paper's physics: a faster robot is a smaller k
    paper = time_dangers_many(a, c, o, PaperPhysics(), Speeds(6.0, 2.0))
    quicker = time_dangers_many(a, c, o, PaperPhysics(), Speeds(6.0, 2.5))
    assert all(np.all(q >= p) and np.any(q > p) for q, p in zip(quicker, paper, strict=True))


def test_a_larger_opponent_delay_never_raises_a_danger() -> None:
    a, c, o = passes(5)
    before = time_dangers_many(a, c, o, REALISTIC, Speeds())
    for delay in (0.3, 0.5, 1.0):
        later = time_dangers_many(a, c, o, dataclasses.replace(REALISTIC, delay_opponent=delay), Speeds())
        for lt, bf in zip(later, before, strict=True):
            assert np.all(lt <= bf)
            assert np.any(lt < bf)
        before = later


def test_a_pass_point_the_ball_cannot_reach_is_infinitely_dangerous() -> None:
    a = np.zeros((1, 2))
    c = np.array([[[27.0, 0.0], [26.0, 0.0]]])  # reach(6.5) is 26.2 m
    line, recv = time_dangers_many(a, c, np.array([[[40.0, 0.0]]]), REALISTIC, Speeds())
    assert np.isinf(recv[0, 0]) and np.isfinite(recv[0, 1]) and line.tolist() == [[0.0, 0.0]]


def test_the_reach_region_contains_the_receivers_own_position() -> None:
    for preset in ("paper", "ssl-a", "ssl-b"):
        b = random_scenes(6, 300, preset)
        a, recv = b.possessor_xy, b.receiver_xy()
        assert reaches(a[:, None, :], recv, recv, REALISTIC).all()
        edges = reach_edges(a[:, None, :], recv, REALISTIC, 16)
        assert (edges > 0.0).all()


def test_every_sampled_point_of_the_reach_region_is_in_time() -> None:
    b = random_scenes(7, 200)
    a, recv = b.possessor_xy, b.receiver_xy()
    cand, edge, ok = reach_candidates(a[:, None, :], recv, REALISTIC, 4, 16)
    assert cand.shape == (*recv.shape[:2], 66, 2) and edge.shape == (*recv.shape[:2], 16, 2)
    assert ok.mean() > 0.99  # the region is star-shaped from B: almost every sample counts
    # every candidate the planner keeps is in time, and on the field
    d = decide(b, physics="realistic")
    kept = d.candidates[d.valid]
    owner = np.broadcast_to(recv[:, :, None, :], d.candidates.shape)[d.valid]
    passer = np.broadcast_to(a[:, None, None, :], d.candidates.shape)[d.valid]
    assert reaches(passer, owner, kept, REALISTIC).all()
    assert b.field.contains(kept).all()


def test_the_reach_edge_is_in_time_and_a_bisection_bound_beyond_it_is_not() -> None:
    b = random_scenes(8, 100)
    a, recv = b.possessor_xy[:, None, :], b.receiver_xy()
    edges = reach_edges(a, recv, REALISTIC, 16)
    unit = np.stack([np.cos(2 * np.pi * np.arange(16) / 16), np.sin(2 * np.pi * np.arange(16) / 16)], -1)
    inside = recv[..., None, :] + edges[..., None] * unit
    assert reaches(a[..., None, :], recv[..., None, :], inside, REALISTIC).all()
    bound = 50.0 / REACH_SCAN ** (REACH_STEPS + 1)
    beyond = recv[..., None, :] + (edges[..., None] + bound) * unit
    assert not reaches(a[..., None, :], recv[..., None, :], beyond, REALISTIC).any()


def test_the_reach_edges_of_a_large_batch_are_the_small_batchs(monkeypatch: pytest.MonkeyPatch) -> None:
    import fuzzypass.timing as timing

    b = random_scenes(10, 400)
    a, recv = b.possessor_xy[:, None, :], b.receiver_xy()
    monkeypatch.setattr(timing, "_PROBE_ABOVE", 10**12)  # sections of 16 points at once
    sections = reach_edges(a, recv, REALISTIC, 16)
    monkeypatch.setattr(timing, "_PROBE_ABOVE", 0)  # bisection over each section's points
    probes = reach_edges(a, recv, REALISTIC, 16)
    assert np.array_equal(sections, probes) and (sections > 0).all()


def test_the_paper_physics_plans_as_before_and_writes_no_kick() -> None:
    for seed in range(5):
        s = fuzzypass.random_scenario(seed)
        old, new = plan(s), plan(s, physics="paper")
        assert json.dumps(old.to_dict()) == json.dumps(new.to_dict())
        assert "kick_speed" not in json.dumps(new.to_dict())
        assert np.array_equal(old.candidate_grades, new.candidate_grades)
        best = new.best
        dist = float(np.hypot(*(np.array(best.pass_point) - s.possessor_xy)))
        assert best.kick_speed == best.receive_speed == s.speeds.ball
        assert best.ball_time == pytest.approx(dist / s.speeds.ball, rel=1e-12)


def test_realistic_physics_plans_carry_the_kick() -> None:
    s = fuzzypass.random_scenario(11)
    p = plan(s, physics="realistic")
    body = p.to_dict()
    for o, row in zip(p.options, body["options"], strict=True):
        dist = float(np.hypot(*(np.array(o.pass_point) - s.possessor_xy)))
        v0, ok = REALISTIC.kick_speed(dist)
        assert ok and row["kick_speed"] == pytest.approx(float(v0))
        assert row["ball_time"] == pytest.approx(float(REALISTIC.ball_time(dist, v0)))
        assert row["receive_speed"] <= REALISTIC.v_receive + 1e-9
    assert p.regions is not None and p.regions.shape == (len(p.options), 16, 2)
    # the disk of a realistic plan: about the mean edge point, through the farthest one
    centre, radius = p.disks[:, None, :2], p.disks[:, 2]
    np.testing.assert_allclose(centre[:, 0], p.regions.mean(axis=1))
    np.testing.assert_allclose(np.hypot(*(p.regions - centre).transpose(2, 0, 1)).max(axis=1), radius)
    assert p.physics is REALISTIC


def test_none_means_the_scenes_own_physics() -> None:
    d = fuzzypass.random_scenario(12).to_dict()
    d["physics"] = {"model": "realistic", "delay_opponent": 0.4}
    s = Scenario.from_dict(d)
    own = plan(s)
    assert own.physics == s.physics and own.to_dict() == plan(s, physics=s.physics).to_dict()
    assert plan(s, physics="paper").to_dict() != own.to_dict()
    assert plan(s, physics="realistic").physics == s.physics  # a name keeps the scene's parameters
    assert plan(s, physics=REALISTIC).physics == REALISTIC
    r = own.best.receiver
    assert evaluate_pass(s, r).physics == "realistic"
    assert np.array_equal(grade_map(s, 6, 4).grades, grade_map(s, 6, 4, physics=s.physics).grades)
    batch = SceneBatch.of([s, s])
    assert np.array_equal(decide(batch).grade, decide(batch, physics=s.physics).grade)


def test_a_realistic_pass_evaluation_matches_the_plan() -> None:
    s = fuzzypass.random_scenario(13)
    p = plan(s, physics="realistic")
    for o in p.options:
        e = evaluate_pass(s, o.receiver, o.pass_point, physics="realistic")
        assert e.grade == pytest.approx(o.grade, abs=1e-12)
        assert e.reachable and e.kick_speed == pytest.approx(o.kick_speed)


def test_a_model_without_realistic_features_refuses_realistic_physics() -> None:
    bare = dataclasses.replace(PAPER, name="bare", features={**PAPER.features, "realistic": None})
    s = fuzzypass.random_scenario(14)
    plan(s, model=bare)  # the paper's physics works
    with pytest.raises(ModelError, match="no feature function for realistic physics"):
        plan(s, model=bare, physics="realistic")


def test_an_unknown_physics_name_is_refused_by_name() -> None:
    with pytest.raises(ValueError, match="unknown physics 'fast'"):
        plan(fuzzypass.random_scenario(15), physics="fast")


@pytest.mark.parametrize(
    "physics",
    [
        REALISTIC,
        RealisticPhysics(ball=BallModel(-2.0, -0.5, 1.0), v_receive=4.0),
        RealisticPhysics(ball=BallModel(-5.0, -0.2, 0.3), v_receive=1.0, v_kick_max=3.0),
    ],
)
def test_the_fused_search_clock_agrees_with_the_physics_model(physics: RealisticPhysics) -> None:
    d = np.linspace(0.0, 60.0, 30001)
    v0, ok = physics.kick_speed(d)
    reference = np.where(ok, physics.ball_time(d, v0), np.inf)
    fused = _clock(physics).ball_time(d)
    assert np.array_equal(np.isfinite(fused), np.isfinite(reference)) and not ok.all()
    np.testing.assert_allclose(fused[ok], reference[ok], rtol=1e-12, atol=1e-12)
    kick, t, v_recv, there = kick_of(physics, d, Speeds())
    assert np.array_equal(there, ok)
    np.testing.assert_allclose(kick, v0, rtol=1e-12)
    np.testing.assert_allclose(t[ok], reference[ok], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(v_recv, np.where(ok, physics.ball.speed_at(v0, d), 0.0), rtol=1e-9, atol=1e-9)
    rng = np.random.default_rng(0)
    a, b, p = rng.uniform(-9, 9, (3, 5000, 2))
    r = np.hypot(*(p - b).T)
    assert np.array_equal(_clock(physics).in_time(np.hypot(*(p - a).T), r), reaches(a, b, p, physics))
