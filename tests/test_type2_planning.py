"""Planning with interval type-2 pass systems: the planner, the model's dispatch, evaluation and the CLI."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest

import fuzzypass
from fuzzypass.analysis import input_ranges
from fuzzypass.cli import main
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.fuzzy import (
    PASS_SYSTEMS,
    TYPE2_SYSTEMS,
    FisFormatError,
    builtin_path,
    load_pass_system,
    load_system,
)
from fuzzypass.fuzzy.inference import SORT_BLOCK
from fuzzypass.fuzzy.type2 import LowerMF, Type2System, evaluate
from fuzzypass.model import PAPER, ModelError
from fuzzypass.planner import decide
from fuzzypass.world import SceneBatch

SCENES = [fuzzypass.random_scenario(i) for i in range(12)]


@pytest.fixture(scope="module")
def t2() -> Type2System:
    system = load_pass_system("paper-type2")
    assert isinstance(system, Type2System)
    return system


def with_lowers(upper: fuzzypass.FuzzySystem, scale: float, lag: float) -> Type2System:
    low = LowerMF(scale, (lag, lag))
    return Type2System(
        upper,
        tuple(tuple(low for _ in v.terms) for v in upper.inputs),
        tuple(tuple(low for _ in v.terms) for v in upper.outputs),
    )


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


# --------------------------------------------------------------------------- the shipped system


def test_the_shipped_type2_system_is_the_papers_with_a_footprint(t2: Type2System) -> None:
    paper = load_system("paper")
    assert Path(builtin_path("paper-type2")).name == TYPE2_SYSTEMS["paper-type2"] == "pass_type2.fis"
    assert set(PASS_SYSTEMS) >= {"paper", "paper-type2"}
    assert t2.upper.inputs == paper.inputs and t2.upper.outputs == paper.outputs
    assert t2.upper.rules == paper.rules and t2.type_reduction == "karnikmendel"
    lowers = [lw for group in (*t2.input_lowers, *t2.output_lowers) for lw in group]
    assert len(lowers) == 12 + 21 and set(lowers) == {LowerMF(1.0, (0.2, 0.2))}
    assert PAPER.check(t2) == (0.0, 20.0) and PAPER.warnings(t2) == []
    assert load_pass_system("paper-type2") is t2  # read once, then shared
    with pytest.raises(FisFormatError, match="load_pass_system"):
        load_system("paper-type2")


# --------------------------------------------------------------------------- the planner


@pytest.mark.parametrize("physics", ["paper", "realistic"])
def test_the_plan_is_the_best_of_type2_evaluate_over_its_own_candidates(
    t2: Type2System, physics: str
) -> None:
    for scene in SCENES:
        d = decide(SceneBatch.one(scene), t2, physics=physics)
        valid = d.valid[0]
        rows = np.clip(d.inputs[0][valid], input_ranges(t2)[:, 0], input_ranges(t2)[:, 1])
        want = np.full(valid.shape, -np.inf)
        want[valid] = evaluate(t2, rows)[:, 0]  # recomputed from the plan's own inputs
        np.testing.assert_allclose(d.grades[0][valid], want[valid], rtol=0, atol=1e-9)
        best = fuzzypass.plan(scene, t2, physics=physics).best
        per_receiver = want.max(axis=1)
        assert best.grade == pytest.approx(per_receiver.max(), abs=1e-9)
        top = np.flatnonzero(per_receiver >= per_receiver.max() - 1e-9)
        assert best.receiver in d.receivers[0][top].tolist()


def test_lower_sets_equal_to_the_upper_plan_as_the_type1_system() -> None:
    paper = load_system("paper")
    same = with_lowers(paper, 1.0, 0.0)  # no footprint: KM's interval is the type-1 centroid
    for scene in SCENES:
        one, two = fuzzypass.plan(scene, paper), fuzzypass.plan(scene, same)
        assert two.best.receiver == one.best.receiver
        for o in one.options:  # the same 101 samples of the output: equal but for rounding
            assert two.option(o.receiver).grade == pytest.approx(o.grade, abs=1e-9)


def test_every_entry_point_takes_a_type2_system(t2: Type2System) -> None:
    scene = SCENES[3]
    plans = fuzzypass.plan_many(SCENES[:4], t2)
    assert [p.to_dict() for p in plans] == [fuzzypass.plan(s, t2).to_dict() for s in SCENES[:4]]
    receiver = int(scene.receivers[0][0])
    e = fuzzypass.evaluate_pass(scene, receiver, system=t2)
    assert e.grade == fuzzypass.plan(scene, t2).option(receiver).static_grade
    m = fuzzypass.grade_map(scene, nx=12, ny=8, system=t2)
    assert m.grades.shape == (8, 12) and np.all((m.grades >= 0) & (m.grades <= 20))
    p = fuzzypass.plan(scene, t2, physics="realistic", shots=True, chips=True)
    assert p.best_action is not None and p.to_dict()["best"]["action"] in ("pass", "shot", "chip")
    assert fuzzypass.plan(scene, t2).to_dict().keys() == fuzzypass.plan(scene).to_dict().keys()


def test_a_type2_system_is_refused_in_other_conventions(t2: Type2System) -> None:
    with pytest.raises(ModelError, match="compat 'octave' is refused"):
        fuzzypass.plan(SCENES[0], t2, compat="octave")
    with pytest.raises(ModelError, match="compat 'fuzzylite' is refused"):
        fuzzypass.grade_map(SCENES[0], nx=4, ny=4, system=t2, compat="fuzzylite")
    with pytest.raises(ValueError, match="MATLAB's conventions only"):
        PAPER.grades(t2, np.array([[5.0, 1, 1, 5]]), "octave")


def test_big_batches_on_threads_have_the_same_bits(t2: Type2System) -> None:
    rng = np.random.default_rng(3)
    x = rng.uniform([0, 0, 0, 0], [18, 6, 6, 18], size=(2 * SORT_BLOCK + 1234, 4))
    one = PAPER.grades(t2, x, jobs=1)
    assert np.array_equal(PAPER.grades(t2, x, jobs=2), one)
    assert np.array_equal(one, evaluate(t2, x)[:, 0])
    # every row the same bits alone, in pieces of any size, and in the whole batch
    pieces = np.concatenate([PAPER.grades(t2, x[i : i + 37], jobs=1) for i in range(0, len(x), 37)])
    assert np.array_equal(pieces, one)
    assert np.array_equal([PAPER.grades(t2, x[i : i + 1], jobs=1)[0] for i in range(0, 400, 7)], one[:400:7])


# --------------------------------------------------------------------------- evaluation


def test_evaluation_plays_the_type2_system_on_workers_with_the_same_figures(t2: Type2System) -> None:
    policies = ["fuzzy-dynamic", "nearest"]
    one = evaluate_policies(24, 5, kicks=2, policies=policies, system=t2, jobs=1).to_dict()
    two = evaluate_policies(24, 5, kicks=2, policies=policies, system=t2, jobs=2).to_dict()
    assert one["policies"] == two["policies"] and one["calibration"] == two["calibration"]
    paper = evaluate_policies(
        24, 5, kicks=2, policies=policies, system=load_system("paper"), jobs=1
    ).to_dict()
    assert one["policies"]["nearest"] == paper["policies"]["nearest"]  # the same scenes and kicks


# --------------------------------------------------------------------------- the command line

SCENE = (
    '{"team": [{"id": 1, "x": -4, "y": 0.5}, {"id": 2, "x": 1, "y": 2}, {"id": 3, "x": -1, "y": -3}],'
    ' "opponents": [{"id": 1, "x": 3, "y": -1}], "possessor": 1}'
)


def test_cli_plan_with_the_shipped_type2_file(tmp_path: Path, t2: Type2System) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text(SCENE)
    code, out, err = run("plan", str(scene), "--json", "--fis", builtin_path("paper-type2"))
    assert code == 0, err
    got = json.loads(out)
    want = fuzzypass.plan(fuzzypass.Scenario.from_json(SCENE), t2).to_dict()
    assert got == json.loads(json.dumps(want))
    type1 = json.loads(run("plan", str(scene), "--json")[1])
    assert got.keys() == type1.keys() and got["best"].keys() == type1["best"].keys()
    code, out, err = run("plan", str(scene), "--fis", "paper-type2")
    assert code == 0 and "best pass: to" in out, err


def test_cli_refuses_a_broken_type2_file_naming_it_and_the_line(tmp_path: Path) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text(SCENE)
    text = Path(builtin_path("paper-type2")).read_text()
    broken = tmp_path / "broken.fis"
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("MF2='medium'"))
    lines[at] = lines[at].replace("[1],[0.2 0.2]", "[1],[1.5 0.2]")
    broken.write_text("\n".join(lines) + "\n")
    for argv in (("plan", str(scene)), ("evaluate", "--scenarios", "2", "--kicks", "1")):
        code, _, err = run(*argv, "--fis", str(broken))
        assert code == 2 and "Traceback" not in err
        assert f"broken.fis, line {at + 1}" in err and "LowerLag 1.5 is outside [0, 1)" in err
    code, _, err = run("tune", "--fis", str(broken), "--out", str(tmp_path / "x.fis"))
    assert code == 2 and f"broken.fis, line {at + 1}" in err and not (tmp_path / "x.fis").exists()


def test_tuning_a_type2_system_searches_its_upper_sets_and_keeps_each_lower_mf(
    tmp_path: Path, t2: Type2System
) -> None:
    from fuzzypass.search_space import SearchSpace

    space = SearchSpace(t2)
    assert space.size == SearchSpace(t2.upper).size and space.decode(space.x0) == t2
    moved = space.decode(np.random.default_rng(1).normal(size=space.size))
    assert isinstance(moved, Type2System)
    assert moved.input_lowers == t2.input_lowers and moved.output_lowers == t2.output_lowers
    assert moved.upper != t2.upper and moved.upper.rules == t2.upper.rules
    moved.validate()  # every lower MF still fits its (moved) upper set
    out = tmp_path / "tuned.fis"
    argv = ("--fis", "paper-type2", "--out", str(out), "--scenarios", "8", "--generations", "1")
    code, out_text, err = run(
        "tune", *argv, "--popsize", "3", "--kicks", "2", "--jobs", "1", "--holdout", "8"
    )
    assert code == 0 and f"written: {out}" in out_text, err
    assert "| start |" in out_text and "| tuned |" in out_text  # the held-out comparison ran type-2
    tuned = fuzzypass.load_pass_system(str(out))  # MATLAB's Version=3.0 form, read back as type-2
    assert isinstance(tuned, Type2System) and tuned.input_lowers == t2.input_lowers
    assert PAPER.check(tuned) == (0.0, 20.0)


def test_cli_evaluate_type2_on_one_and_two_workers_is_identical() -> None:
    argv = ("evaluate", "--scenarios", "30", "--kicks", "2", "--seed", "4", "--fis", "paper-type2", "--json")
    code, one, err = run(*argv, "--jobs", "1")
    assert code == 0, err
    code, two, err = run(*argv, "--jobs", "2")
    assert code == 0, err
    one_, two_ = json.loads(one), json.loads(two)
    assert one_["policies"] == two_["policies"] and one_["calibration"] == two_["calibration"]
    assert "fuzzy-dynamic" in one_["policies"]


def test_replay_and_the_pages_server_take_a_type2_system(tmp_path: Path, t2: Type2System) -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web.app import create_app
    from fuzzypass.world.sources.ssl_game import write_game_log

    log = tmp_path / "game.log"
    write_game_log(str(log), 2.0, players=4, cameras=1, seed=3)
    code, out, err = run("replay", str(log), "--team", "yellow", "--fis", "paper-type2")
    lines = [json.loads(line) for line in out.splitlines()]
    assert code == 0 and lines, err
    planned = [line for line in lines if line["plan"] is not None]
    assert planned and all(
        0.0 <= line["plan"]["best"]["grade"] <= 20.0 for line in planned if line["plan"]["best"]
    )
    text = Path(builtin_path("paper-type2")).read_text().replace("[1],[0.2 0.2]", "[1],[1.5 0.2]", 1)
    broken = tmp_path / "broken.fis"
    broken.write_text(text)
    code, _, err = run("replay", str(log), "--team", "yellow", "--fis", str(broken))
    assert code == 2 and "broken.fis, line" in err and "Traceback" not in err
    # serve --fis FILE hands the system to the app: the page shows it as type-2
    body = TestClient(create_app(system=t2)).get("/api/system").json()
    assert body["type2"] is True and body["type_reduction"] == "karnikmendel"
