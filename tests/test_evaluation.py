"""Policies, the evaluation and tuning."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest

import fuzzypass
from fuzzypass.cli import main
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.fuzzy import BUILTIN_SYSTEMS
from fuzzypass.policies import POLICIES, Situation
from fuzzypass.simulate import COMPLETED, simulate_kicks
from fuzzypass.tune import SearchSpace, tune
from fuzzypass.world import random_scenes


def test_oracle_completes_at_least_as_often_as_every_policy() -> None:
    for preset in ("paper", "ssl-b"):
        r = evaluate_policies(120, 7, preset=preset, kicks=10)
        oracle = r.policies["oracle"].completion_rate
        for name, stats in r.policies.items():
            assert oracle >= stats.completion_rate, name


def test_oracle_beats_every_policy_scene_by_scene() -> None:
    sit = Situation.draw(random_scenes(3, 60), fuzzypass.load_system("paper"), kicks=8, rng=4)
    rows = np.arange(60)

    def completed(name: str) -> np.ndarray:
        r, point = POLICIES[name](sit)
        out = simulate_kicks(
            sit.a,
            sit.receiver_xy[rows, r],
            point,
            sit.opponents,
            sit.scenes.field,
            sit.scenes.speeds,
            sit.errors,
            teammates=sit.teammates[rows, r],  # as the judge kicks it
        )
        return (out.outcome == COMPLETED).sum(axis=1)

    best = completed("oracle")
    for name in POLICIES:
        assert np.all(best >= completed(name)), name


def test_fuzzy_dynamic_policy_is_the_planner() -> None:
    batch = random_scenes(11, 20)
    sit = Situation.draw(batch, fuzzypass.load_system("paper"), kicks=2, rng=0)
    r, point = POLICIES["fuzzy-dynamic"](sit)
    ids = batch.receivers()[1]
    for i in range(20):
        p = fuzzypass.plan(batch.scenario(i))
        assert p.best.receiver == ids[i, r[i]]
        assert p.best.pass_point == pytest.approx(tuple(point[i]), abs=1e-12)


def test_simple_policies_by_hand() -> None:
    batch = random_scenes(2, 30)
    sit = Situation.draw(batch, fuzzypass.load_system("paper"), kicks=1, rng=0)
    d = np.hypot(*(sit.receiver_xy - sit.a[:, None, :]).transpose(2, 0, 1))
    r, point = POLICIES["nearest"](sit)
    np.testing.assert_array_equal(r, d.argmin(axis=1))
    np.testing.assert_array_equal(point, sit.receiver_xy[np.arange(30), r])
    g = np.hypot(*(sit.receiver_xy - sit.goal).transpose(2, 0, 1))
    np.testing.assert_array_equal(POLICIES["most-advanced"](sit)[0], g.argmin(axis=1))


def test_same_seed_same_report_and_json_shape() -> None:
    a = evaluate_policies(60, 5, kicks=5).to_dict()
    b = evaluate_policies(60, 5, kicks=5).to_dict()
    assert a == b
    c = evaluate_policies(60, 6, kicks=5).to_dict()
    assert a != c
    for stats in a["policies"].values():
        assert set(stats) >= {
            "completion_rate",
            "interception_rate",
            "out_rate",
            "blocked_rate",
            "illegal_rate",
            "ci95",
            "mean_progress",
            "expected_gain",
        }
        rates = ("completion_rate", "interception_rate", "out_rate", "blocked_rate", "illegal_rate")
        assert sum(stats[k] for k in rates) == pytest.approx(1.0)
        assert stats["ci95"][0] <= stats["completion_rate"] <= stats["ci95"][1]
    assert sum(b["count"] for b in a["calibration"]) > 0
    assert a["settings"]["seed"] == 5


def test_higher_grades_complete_more_often() -> None:
    r = evaluate_policies(300, 1, kicks=10, policies=["fuzzy-dynamic"])
    bins = [b for b in r.calibration if b.count > 200]
    assert bins[-1].completion > bins[0].completion + 0.5


def test_evaluate_cli_json_report_and_errors(tmp_path: Path) -> None:
    out = io.StringIO()
    assert (
        main(
            [
                "evaluate",
                "--scenarios",
                "30",
                "--seed",
                "2",
                "--kicks",
                "4",
                "--json",
                "--report",
                str(tmp_path / "r"),
            ],
            stdout=out,
        )
        == 0
    )
    data = json.loads(out.getvalue())
    assert data == evaluate_policies(30, 2, kicks=4).to_dict()
    assert {p.name for p in (tmp_path / "r").iterdir()} == {
        "report.md",
        "report.json",
        "policies.png",
        "calibration.png",
    }
    assert "| fuzzy-dynamic |" in (tmp_path / "r" / "report.md").read_text()
    err = io.StringIO()
    assert main(["evaluate", "--scenarios", "0"], stderr=err) == 2 and "--scenarios" in err.getvalue()
    err = io.StringIO()
    assert (
        main(["evaluate", "--policies", "nearest,psychic"], stderr=err) == 2 and "psychic" in err.getvalue()
    )
    err = io.StringIO()
    assert main(["evaluate", "--fis", str(tmp_path / "none.fis")], stderr=err) == 2


def test_search_space_keeps_sets_ordered_and_shoulders() -> None:
    base = fuzzypass.load_system("paper")
    space = SearchSpace(base, rules=True)
    rng = np.random.default_rng(0)
    for _ in range(50):
        s = space.decode(rng.normal(0, 3, space.size))
        s.validate()
        for var, var0 in zip(s.inputs, base.inputs, strict=True):
            for t, t0 in zip(var.terms, var0.terms, strict=True):
                assert list(t.params) == sorted(t.params)
                for p, p0 in zip(t.params, t0.params, strict=True):
                    if not var0.range[0] < p0 < var0.range[1]:
                        assert p == p0  # shoulders stay
        assert all(1 <= r.consequent[0] <= 21 for r in s.rules)


def test_tiny_tuning_run_improves_training_gain_and_resumes(tmp_path: Path) -> None:
    out = tmp_path / "tuned.fis"
    r = tune(out, scenes=60, seed=3, generations=2, popsize=6, workers=1)
    assert r.train_gain > r.start_gain
    assert fuzzypass.load_system(str(out)) == r.system
    assert (tmp_path / "tuned.fis.ckpt").exists()
    again = tune(out, scenes=60, seed=3, generations=1, popsize=6, workers=1, resume=True)
    assert again.generations == 3 and again.train_gain >= r.train_gain
    with pytest.raises(ValueError, match="other settings"):
        tune(out, scenes=61, seed=3, generations=1, workers=1, resume=True)


def test_a_resumed_tuning_run_goes_on_as_the_unbroken_run(tmp_path: Path) -> None:
    whole = tune(tmp_path / "whole.fis", scenes=60, seed=5, generations=2, popsize=4, jobs=1)
    tune(tmp_path / "part.fis", scenes=60, seed=5, generations=1, popsize=4, jobs=1)
    np.random.seed(123)  # noqa: NPY002 - something else moved numpy's global generator
    resumed = tune(tmp_path / "part.fis", scenes=60, seed=5, generations=1, popsize=4, jobs=1, resume=True)
    assert resumed.history == whole.history and resumed.system == whole.system


def test_ctrl_c_leaves_the_best_system_on_disk(tmp_path: Path) -> None:
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "t.fis"
    code = (
        "import signal; signal.signal(signal.SIGINT, signal.default_int_handler);"
        "from fuzzypass.cli import main;"
        f"raise SystemExit(main(['tune', '--scenarios', '80', '--generations', '500', '--out', {str(out)!r}, '--seed', '1']))"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stderr=subprocess.PIPE, text=True, start_new_session=True
    )
    deadline = time.monotonic() + 300  # the first generation's checkpoint: 4 s at best
    while not (tmp_path / "t.fis.ckpt").exists():
        assert proc.poll() is None and time.monotonic() < deadline, "no checkpoint was written"
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "best system so far" in err and "Traceback" not in err
    best = fuzzypass.load_system(str(out))
    best.validate()
    resumed = tune(out, scenes=80, seed=1, generations=1, workers=1, resume=True)
    assert resumed.generations >= 2


def test_policies_are_values_and_a_mapping_of_your_own_is_evaluated() -> None:
    from fuzzypass.policies import Policy, select_policies

    assert all(isinstance(p, Policy) and p.name == n for n, p in POLICIES.items())
    assert [n for n, p in POLICIES.items() if p.simulates_candidates] == ["oracle"]
    with pytest.raises(TypeError):
        POLICIES["mine"] = POLICIES["nearest"]  # type: ignore[index]

    def farthest(sit: Situation) -> tuple[np.ndarray, np.ndarray]:
        d = np.hypot(*(sit.receiver_xy - sit.a[:, None, :]).transpose(2, 0, 1))
        return sit.at_receiver(d.argmax(axis=1))

    mine = {"nearest": POLICIES["nearest"], "farthest": farthest}
    assert list(select_policies(mine)) == ["nearest", "farthest"]
    r = evaluate_policies(30, 2, kicks=3, policies=mine, calibration=False)
    assert list(r.policies) == ["nearest", "farthest"]
    ref = evaluate_policies(30, 2, kicks=3, policies=["nearest"], calibration=False)
    assert r.policies["nearest"] == ref.policies["nearest"]
    with pytest.raises(ValueError, match="unknown policy 'best'"):
        evaluate_policies(5, 0, policies=["best"])


def test_calibration_bins_follow_the_systems_grade_range() -> None:
    import dataclasses

    paper = fuzzypass.load_system("paper")
    out = paper.outputs[0]
    stretched = paper.with_(
        outputs=(
            dataclasses.replace(
                out,
                range=(0.0, 40.0),
                terms=tuple(dataclasses.replace(t, params=tuple(2 * p for p in t.params)) for t in out.terms),
            ),
        )
    )
    r = evaluate_policies(20, 1, kicks=2, system=stretched, policies=["fuzzy-dynamic"])
    assert r.grade_range == (0.0, 40.0)
    assert [b.low for b in r.calibration] == [4.0 * i for i in range(10)]
    assert r.calibration[-1].high == 40.0


def test_the_gain_interval_is_the_mean_over_scenes_plus_minus_its_standard_error() -> None:
    from fuzzypass.tallies import Tally

    t = Tally()
    outcome = np.array([[0, 0], [0, 1], [1, 1]], dtype=np.int8)  # per scene: gains 2, -0.5, -3
    progress = np.array([[2.0, 2.0], [2.0, 5.0], [1.0, 1.0]])
    t.add(outcome, progress, penalty=3.0)
    s = t.stats()
    per_scene = np.array([2.0, -0.5, -3.0])
    half = 1.96 * per_scene.std(ddof=1) / np.sqrt(3)
    assert s.expected_gain == pytest.approx(per_scene.mean())
    assert s.ci95_gain == pytest.approx((per_scene.mean() - half, per_scene.mean() + half))
    r = evaluate_policies(60, 3, policies=["nearest"], calibration=False).policies["nearest"]
    assert r.ci95_gain[0] < r.expected_gain < r.ci95_gain[1]
    assert r.to_dict()["ci95_gain"] == list(r.ci95_gain)


def test_tune_penalty_is_the_objectives_turnover_penalty(tmp_path: Path) -> None:
    def start_gain(penalty: str) -> float:
        out = io.StringIO()
        argv = ["tune", "--scenarios", "40", "--seed", "2", "--generations", "1", "--popsize", "4"]
        argv += [
            "--jobs",
            "1",
            "--holdout",
            "40",
            "--penalty",
            penalty,
            "--out",
            str(tmp_path / f"p{penalty}.fis"),
        ]
        assert main(argv, stdout=out, stderr=io.StringIO()) == 0
        line = next(t for t in out.getvalue().splitlines() if t.startswith("training:"))
        return float(line.split("gain ")[1].split(" ->")[0])

    default, harsh = start_gain("3"), start_gain("10")
    assert harsh < default  # every pass not completed now costs 10 m
    err = io.StringIO()
    assert (
        main(["tune", "--penalty", "nan", "--out", str(tmp_path / "x.fis")], stdout=io.StringIO(), stderr=err)
        == 2
    )


@pytest.mark.parametrize("name", list(BUILTIN_SYSTEMS))
def test_search_space_never_collapses_an_edge_octave_needs(name: str) -> None:
    from fuzzypass.fuzzy.system import octave_warnings
    from fuzzypass.search_space import MIN_EDGE

    base = fuzzypass.load_system(name)
    space = SearchSpace(base)
    assert space.decode(space.x0) == base
    rng = np.random.default_rng(1)
    # Large steps drive many breakpoints onto the universe's ends and onto each other.
    for scale in (1.0, 5.0, 50.0):
        for _ in range(40):
            s = space.decode(rng.normal(0, scale, space.size))
            assert octave_warnings(s) == []
            for var, var0 in zip(s.inputs, base.inputs, strict=True):
                lo, hi = var.range
                for t, t0 in zip(var.terms, var0.terms, strict=True):
                    assert list(t.params) == sorted(t.params)
                    inside = [p for p in t.params if lo < p < hi]
                    assert all(lo <= p <= hi for p in inside)
                    if t.kind == "trapmf":
                        a, b, c, d = t.params
                        assert b - a >= min(MIN_EDGE * (hi - lo), t0.params[1] - t0.params[0]) - 1e-12
                        assert d - c >= min(MIN_EDGE * (hi - lo), t0.params[3] - t0.params[2]) - 1e-12


def test_octave_warnings_name_the_collapsed_set() -> None:
    from fuzzypass.fuzzy.system import Term, Variable, octave_warnings

    paper = fuzzypass.load_system("paper")
    v = paper.inputs[0]
    tri = Term("spike", "trimf", (1.0, 1.0, 2.0))
    (w,) = octave_warnings(paper.with_(inputs=(Variable(v.name, v.range, (tri,)), *paper.inputs[1:])))
    assert "'spike'" in w and "trimf [1 1 2]" in w and "a < b < c" in w


def test_tuning_on_two_presets_scores_the_mean_of_their_gains(tmp_path: Path) -> None:
    from fuzzypass.tune import score

    paper = fuzzypass.load_system("paper")
    one = {p: score(paper, scenes=30, seed=4, kicks=2, preset=p, jobs=1) for p in ("ssl-a", "ssl-b")}
    both = score(paper, scenes=30, seed=4, kicks=2, preset=("ssl-a", "ssl-b"), jobs=1)
    assert both == pytest.approx((one["ssl-a"] + one["ssl-b"]) / 2, abs=1e-12)
    assert one["ssl-a"] != one["ssl-b"]
    out, err = io.StringIO(), io.StringIO()
    argv = ["tune", "--preset", "ssl-a,ssl-b", "--scenarios", "20", "--seed", "4", "--generations", "1"]
    argv += ["--popsize", "3", "--kicks", "2", "--jobs", "1", "--out", str(tmp_path / "ab.fis")]
    assert main(argv, stdout=out, stderr=err) == 0, err.getvalue()
    rows = [line.split(" |")[0] for line in out.getvalue().splitlines() if line.startswith("| ")][1:]
    assert rows == ["| start, ssl-a", "| start, ssl-b", "| tuned, ssl-a", "| tuned, ssl-b"]
    for bad, message in (("ssl-a,ssl-c", "'ssl-c'"), ("ssl-b,ssl-b", "named twice")):
        err = io.StringIO()
        argv = ["tune", "--preset", bad, "--out", str(tmp_path / "x.fis")]
        assert main(argv, stdout=io.StringIO(), stderr=err) == 2 and message in err.getvalue()
    assert not (tmp_path / "x.fis").exists()


def test_tuning_against_two_judges_scores_the_mean_of_their_gains(tmp_path: Path) -> None:
    import dataclasses

    from fuzzypass.physics import RealisticPhysics, RobotModel
    from fuzzypass.tune import holdout_comparison, score

    plan_with = RealisticPhysics()
    slow = dataclasses.replace(plan_with, opponent=RobotModel(v_max=2.2, a_max=1.5))
    fast = dataclasses.replace(plan_with, opponent=RobotModel(v_max=3.2, a_max=3.5), delay_opponent=0.15)
    system = fuzzypass.load_system("tuned-realistic")
    args = {"scenes": 30, "seed": 6, "kicks": 2, "preset": "ssl-b", "physics": plan_with, "jobs": 1}
    each = [score(system, **args, judges=[j]) for j in (slow, fast)]
    assert each[0] > each[1]  # faster opponents intercept more
    both = score(system, **args, judges=[slow, fast])
    assert both == pytest.approx(sum(each) / 2, abs=1e-12)
    rows = holdout_comparison({"s": system}, **args, judges=[slow, fast])
    assert list(rows) == ["s, judge 1", "s, judge 2"]
    assert rows["s, judge 1"].expected_gain > rows["s, judge 2"].expected_gain
    run = tune(tmp_path / "j.fis", **args, generations=1, popsize=3, base=system, judges=[slow, fast])
    assert run.start_gain == pytest.approx(both, abs=1e-12)


def test_cli_tune_against_judges_reports_a_row_per_judge_and_refuses_bad_ones(tmp_path: Path) -> None:
    out = io.StringIO()
    argv = ["tune", "--physics", "realistic", "--preset", "ssl-b", "--scenarios", "15", "--generations", "1"]
    argv += ["--popsize", "3", "--kicks", "2", "--jobs", "1", "--out", str(tmp_path / "j.fis")]
    argv += ["--judge", "opponent.v_max=2.2,opponent.a_max=1.5", "--judge", "delay_opponent=0.1"]
    assert main(argv, stdout=out, stderr=io.StringIO()) == 0
    text = out.getvalue()
    assert "judge 1: opponent.v_max=2.2 opponent.a_max=1.5" in text and "judge 2: delay_opponent=0.1" in text
    assert "| tuned, judge 2 |" in text
    for extra, message in (
        (["--judge", "opponent.v_max=2:3"], "not an interval"),
        (["--judge", "robot.speed=2"], "robot.speed"),
    ):
        err = io.StringIO()
        bad = ["tune", "--physics", "realistic", "--out", str(tmp_path / "x.fis"), *extra]
        assert main(bad, stdout=io.StringIO(), stderr=err) == 2 and message in err.getvalue()
    err = io.StringIO()
    bad = ["tune", "--out", str(tmp_path / "x.fis"), "--judge", "delay_opponent=0.1"]
    assert main(bad, stdout=io.StringIO(), stderr=err) == 2 and "realistic" in err.getvalue()
    assert not (tmp_path / "x.fis").exists()
