"""The pass model: one home for the inputs and defaults, and a fifth input added without touching src/.

The five-input model below is what a user (or a later issue) writes to add an input:
a feature kernel, a model and a ``.fis``. Nothing in ``src/`` changes, and the
planner, ``fuzzypass plan --json`` and ``POST /api/plan`` all carry the fifth column.
"""

from __future__ import annotations

import dataclasses
import io
import json
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

import fuzzypass
from fuzzypass.cli import main
from fuzzypass.fuzzy import Rule, Term, Variable, dump
from fuzzypass.geometry import pass_inputs_many
from fuzzypass.model import GRADE_RAMP, PAPER, PASS_MODELS, ModelError, PassInput, get_model
from fuzzypass.web import create_app
from fuzzypass.world import Field, Speeds

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "docs" / "example-scene.json"


# -------------------------------------------------------------------- a fifth input


def forward_features(a: np.ndarray, c: np.ndarray, o: np.ndarray, field: Field, speeds: Speeds) -> np.ndarray:
    """The paper's four inputs plus a toy fifth: how far the pass goes forward, ``C.x - A.x``."""
    four = pass_inputs_many(a, c, o, field.goal, speeds.k)
    batch = (slice(None),) + (None,) * (c.ndim - 2)
    forward = c[..., 0] - a[(*batch, 0)]
    return np.concatenate([four, forward[..., None]], axis=-1)


FIVE = dataclasses.replace(
    PAPER,
    name="five",
    description="The paper's inputs and how far forward the pass goes.",
    inputs=(*PAPER.inputs, PassInput("forward", "forward", "fwd", "m", (-18.0, 18.0), "C.x - A.x (m)")),
    features=forward_features,
    scene_features=None,  # derived from the batch kernel
)


def five_input_system() -> fuzzypass.FuzzySystem:
    """The paper's system with a fifth input; one extra rule rates backward passes low."""
    paper = fuzzypass.load_system("paper")
    forward = Variable(
        "forward",
        (-18.0, 18.0),
        (Term("back", "trapmf", (-18.0, -18.0, -2.0, 0.0)), Term("ahead", "trapmf", (0.0, 2.0, 18.0, 18.0))),
    )
    rules = tuple(Rule((*r.antecedent, 0), r.consequent, r.weight, r.connection) for r in paper.rules)
    rules += (Rule((0, 0, 0, 0, 1), (1,), 1.0, 1),)  # IF forward IS back THEN the lowest grade
    return paper.with_(name="five", inputs=(*paper.inputs, forward), rules=rules)


def test_a_fifth_input_reaches_the_planner() -> None:
    scene = fuzzypass.Scenario.from_json(EXAMPLE.read_text(encoding="utf-8"))
    system = five_input_system()
    p = fuzzypass.plan(scene, system, model=FIVE)
    a = scene.possessor_xy
    for o in p.options:
        assert list(o.inputs) == [*PAPER.input_names, "forward"]
        assert o.inputs["forward"] == pytest.approx(o.pass_point[0] - a[0], abs=1e-12)
        four = {k: v for k, v in o.inputs.items() if k != "forward"}
        assert four == fuzzypass.evaluate_pass(scene, o.receiver, o.pass_point).inputs
    # The fifth input changes grades: backward passes lose against the paper's system.
    paper = fuzzypass.plan(scene)
    back = [o for o in p.options if o.inputs["forward"] < -2.0]
    assert back, "the example scene has a backward option"
    for o in back:
        assert o.grade < paper.option(o.receiver).grade


def test_a_fifth_input_reaches_the_cli_json(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    fis = tmp_path / "five.fis"
    dump(five_input_system(), fis)
    monkeypatch.setitem(PASS_MODELS, "five", FIVE)
    out, err = io.StringIO(), io.StringIO()
    assert (
        main(["plan", "--json", "--model", "five", "--fis", str(fis), str(EXAMPLE)], stdout=out, stderr=err)
        == 0
    )
    body = json.loads(out.getvalue())
    assert all("forward" in o["inputs"] for o in body["options"])
    out = io.StringIO()
    assert main(["plan", "--model", "five", "--fis", str(fis), str(EXAMPLE)], stdout=out) == 0
    assert out.getvalue().splitlines()[1].split()[-5:] == ["dist", "line", "recv", "goal", "fwd"]
    # The paper's model refuses the five-input system, naming both counts.
    err = io.StringIO()
    assert main(["plan", "--fis", str(fis), str(EXAMPLE)], stdout=io.StringIO(), stderr=err) == 2
    assert "needs 4 inputs" in err.getvalue() and "has 5 inputs" in err.getvalue()


def test_a_fifth_input_reaches_the_api(tmp_path: Path) -> None:
    fis = tmp_path / "five.fis"
    dump(five_input_system(), fis)
    with pytest.raises(ModelError, match="has 4 inputs"):
        create_app(FIVE)  # the paper's system does not fit
    client = TestClient(create_app(FIVE, five_input_system(), "five.fis"))
    model = client.get("/api/model").json()
    assert [i["name"] for i in model["inputs"]][-1] == "forward"
    refused = client.post("/api/system/upload?name=five.fis", content=fis.read_bytes()[:0] + b"[System]\n")
    assert refused.status_code == 400
    assert client.post("/api/system/upload?name=five.fis", content=fis.read_bytes()).status_code == 200
    scene = json.loads(EXAMPLE.read_text(encoding="utf-8"))
    body = client.post("/api/plan", json={"scenario": scene}).json()
    assert all(list(o["inputs"])[-1] == "forward" for o in body["options"])
    want = fuzzypass.plan(fuzzypass.Scenario.from_dict(scene), five_input_system(), model=FIVE).to_dict()
    assert {k: body[k] for k in want} == json.loads(json.dumps(want))
    # The paper's page refuses the five-input system with a 400 naming the counts.
    paper = TestClient(create_app())
    r = paper.post("/api/system/upload?name=five.fis", content=fis.read_bytes())
    assert r.status_code == 400 and "has 5 inputs" in r.json()["detail"]


# -------------------------------------------------------------------- the paper's model


def test_paper_model_facts() -> None:
    assert PAPER.input_names == ("distance", "line_danger", "receiver_danger", "goal_distance")
    assert [i.short for i in PAPER.inputs] == ["dist", "line", "recv", "goal"]
    assert PAPER.candidate_count() == 66 and PAPER.candidate_count(1, 4) == 6
    assert PAPER.speeds == Speeds(6.0, 2.0) and PAPER.kick_sigma_deg == 2.0
    assert PAPER.check(fuzzypass.load_system("paper")) == (0.0, 20.0)
    assert PAPER.check(fuzzypass.load_system("tuned")) == (0.0, 20.0)
    assert get_model("paper") is PAPER and get_model(None) is PAPER and get_model(FIVE) is FIVE
    with pytest.raises(ModelError, match="unknown pass model 'nope'"):
        get_model("nope")


def test_model_check_reads_the_grade_range_from_the_system() -> None:
    paper = fuzzypass.load_system("paper")
    out = paper.outputs[0]
    wide = paper.with_(outputs=(dataclasses.replace(out, range=(0.0, 40.0)),))
    assert PAPER.check(wide) == (0.0, 40.0)
    scene = fuzzypass.random_scenario(4)
    assert fuzzypass.plan(scene, wide).grade_range == (0.0, 40.0)
    second = dataclasses.replace(PAPER, grade_output=1)
    with pytest.raises(ModelError, match="2 outputs"):
        second.check(paper)


def test_feature_function_shape_is_checked() -> None:
    bad = dataclasses.replace(
        PAPER, name="bad", features=lambda a, c, o, f, s: np.zeros(3), scene_features=None
    )
    with pytest.raises(ModelError, match="returned shape"):
        fuzzypass.plan(fuzzypass.random_scenario(1), model=bad)


def test_one_scene_and_batch_features_agree() -> None:
    scene = fuzzypass.random_scenario(9, "ssl-a")
    pts = np.random.default_rng(0).uniform(-4, 4, size=(50, 2))
    one = PAPER.features_one(scene.possessor_xy, pts, scene.opponent_xy, scene.field, scene.speeds)
    derived = dataclasses.replace(PAPER, scene_features=None)
    two = derived.features_one(scene.possessor_xy, pts, scene.opponent_xy, scene.field, scene.speeds)
    np.testing.assert_array_equal(one, two)


def test_model_json_is_what_the_page_reads() -> None:
    body = PAPER.to_dict()
    assert [i["name"] for i in body["inputs"]] == list(PAPER.input_names)
    assert body["grade"] == {
        "label": "grade",
        "output": 0,
        "range": [0.0, 20.0],
        "ramp": [list(c) for c in GRADE_RAMP],
    }
    assert body["candidates"] == {"radii": 4, "angles": 16, "count": 66, "max_radii": 12, "max_angles": 64}
    assert body["speeds"] == {"ball": 6.0, "robot": 2.0}
    assert body["presets"]["ssl-b"] == {
        "length": 9.0,
        "width": 6.0,
        "goal_width": 1.0,
        "default_players": 6,
        "max_players": 6,
    }
    client = TestClient(create_app())
    assert client.get("/api/model").json() == json.loads(json.dumps(body))


def test_serve_refuses_a_system_that_does_not_fit(tmp_path: Path) -> None:
    fis = tmp_path / "five.fis"
    dump(five_input_system(), fis)
    out, err = io.StringIO(), io.StringIO()
    assert main(["serve", "--fis", str(fis), "--port", "1"], stdout=out, stderr=err) == 2
    assert "needs 4 inputs" in err.getvalue() and out.getvalue() == ""
