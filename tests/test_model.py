"""The pass model: one home for the inputs and defaults, and a fifth input added as docs/layout.md says.

The recipe of ``docs/layout.md`` ("Adding an input to the pass model") is run as written: its
first block defines the five-input model ``OPEN_ANGLE`` here (the receiver's open angle to the
goal, under both physics), its second plans with it and ``tests/systems/pass_open_angle.fis``.
The planner, ``fuzzypass plan --json`` and ``POST /api/plan`` all carry the fifth column, and a
model that changes its inputs without a feature function for each physics is refused when built.
"""

from __future__ import annotations

import dataclasses
import io
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

import fuzzypass
from fuzzypass.cli import main
from fuzzypass.features import PAPER_GEOMETRY, FeatureFunction
from fuzzypass.geometry import goal_angle
from fuzzypass.model import GRADE_RAMP, PAPER, PASS_MODELS, ModelError, PassInput, get_model
from fuzzypass.web import create_app
from fuzzypass.world import Speeds

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "docs" / "example-scene.json"
FIVE_FIS = ROOT / "tests" / "systems" / "pass_open_angle.fis"


def recipe_blocks() -> list[str]:
    """The Python blocks of docs/layout.md's "Adding an input to the pass model", in order."""
    text = (ROOT / "docs" / "layout.md").read_text(encoding="utf-8")
    section = text.split("\n## Adding an input to the pass model\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, flags=re.DOTALL)


# The recipe's model, defined by the recipe itself (its kernel is a function of this module, so the
# model can travel to the server's worker processes as any module-level function does).
exec(compile(recipe_blocks()[0], "docs/layout.md (the five-input model)", "exec"), globals())
OPEN_ANGLE: fuzzypass.PassModel = globals()["OPEN_ANGLE"]


def five_input_system() -> fuzzypass.FuzzySystem:
    return fuzzypass.load_system(FIVE_FIS)


def example() -> fuzzypass.Scenario:
    return fuzzypass.Scenario.from_json(EXAMPLE.read_text(encoding="utf-8"))


# -------------------------------------------------------------------- a fifth input


def test_the_recipe_runs_as_written(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    space: dict[str, Any] = {"OPEN_ANGLE": OPEN_ANGLE}
    exec(compile(recipe_blocks()[1], "docs/layout.md (planning with it)", "exec"), space)
    assert space["plan"].physics.name == "realistic" and space["plan"].model is OPEN_ANGLE
    assert OPEN_ANGLE.input_names == (*PAPER.input_names, "open_angle")
    assert set(OPEN_ANGLE.features) == {"paper", "realistic"}


@pytest.mark.parametrize("physics", ["paper", "realistic"])
def test_a_fifth_input_reaches_the_planner_under_either_physics(physics: str) -> None:
    scene = example()
    p = fuzzypass.plan(scene, five_input_system(), model=OPEN_ANGLE, physics=physics)
    assert p.physics.name == physics
    for o in p.options:
        assert list(o.inputs) == [*PAPER.input_names, "open_angle"]
        want = np.degrees(goal_angle(o.pass_point, scene.field.goal, scene.field.goal_width))
        assert o.inputs["open_angle"] == pytest.approx(float(want), rel=1e-12)
        four = {k: v for k, v in o.inputs.items() if k != "open_angle"}
        paper = fuzzypass.evaluate_pass(scene, o.receiver, o.pass_point, physics=physics).inputs
        assert four == pytest.approx(paper, rel=1e-12, abs=1e-12)
        if physics == "realistic":
            assert o.kick_speed > 0 and o.to_dict()["kick_speed"] == pytest.approx(o.kick_speed)
    e = fuzzypass.evaluate_pass(
        scene, p.best.receiver, p.best.pass_point, five_input_system(), model=OPEN_ANGLE
    )
    assert set(e.inputs) == set(p.best.inputs)


@pytest.mark.parametrize("physics", ["paper", "realistic"])
def test_the_fifth_input_changes_grades_only_near_the_goal(physics: str) -> None:
    five, paper = five_input_system(), fuzzypass.load_system("paper")
    scenes = [fuzzypass.random_scenario(seed, "ssl-b", 6) for seed in range(12)]
    changed = 0
    for s in scenes:
        a = fuzzypass.plan(s, five, model=OPEN_ANGLE, physics=physics)
        b = fuzzypass.plan(s, paper, physics=physics)
        near = np.hypot(*(a.candidates - s.field.goal).transpose(2, 0, 1)) < 6.0  # goal_distance 'near'
        far = a.valid & ~near
        np.testing.assert_allclose(a.candidate_grades[far], b.candidate_grades[far], rtol=1e-9)
        with np.errstate(invalid="ignore"):  # -inf - -inf where nothing fired
            moved = np.abs(a.candidate_grades - b.candidate_grades) > 1e-6
        changed += int(np.sum(a.valid & near & moved))
    assert changed > 0


def test_replacing_the_inputs_alone_is_refused_when_the_model_is_built() -> None:
    extra = PassInput("forward", "forward", "fwd", "m", (-18.0, 18.0), "C.x - A.x (m)")
    with pytest.raises(ModelError, match=r"feature function for paper physics computes \(distance, "):
        dataclasses.replace(PAPER, name="five", inputs=(*PAPER.inputs, extra))


def test_a_model_says_what_it_does_with_every_physics() -> None:
    with pytest.raises(ModelError, match="says nothing of realistic physics"):
        dataclasses.replace(PAPER, features={"paper": PAPER_GEOMETRY})
    with pytest.raises(ModelError, match="no physics called 'fast'"):
        dataclasses.replace(PAPER, features={**PAPER.features, "fast": PAPER_GEOMETRY})
    with pytest.raises(ModelError, match="must map each physics name"):
        dataclasses.replace(PAPER, features=PAPER_GEOMETRY.many)  # type: ignore[arg-type]
    with pytest.raises(ModelError, match="expected a FeatureFunction or None for paper"):
        dataclasses.replace(PAPER, features={**PAPER.features, "paper": PAPER_GEOMETRY.many})  # type: ignore[dict-item]
    with pytest.raises(ModelError, match="supports no physics"):
        dataclasses.replace(PAPER, features={"paper": None, "realistic": None})
    paper_only = dataclasses.replace(PAPER, name="paper-only", features={**PAPER.features, "realistic": None})
    scene = fuzzypass.random_scenario(3)
    assert fuzzypass.plan(scene, model=paper_only).to_dict() == fuzzypass.plan(scene).to_dict()
    with pytest.raises(ModelError, match="'paper-only' has no feature function for realistic physics"):
        fuzzypass.plan(scene, model=paper_only, physics="realistic")
    # the model keeps its own copy of the table
    table = dict(PAPER.features)
    copy = dataclasses.replace(PAPER, features=table)
    table["realistic"] = None
    assert copy.features["realistic"] is not None


def test_a_fifth_input_reaches_the_cli_json(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(PASS_MODELS, "open-angle", OPEN_ANGLE)
    for extra in ([], ["--physics", "realistic"]):
        out, err = io.StringIO(), io.StringIO()
        argv = ["plan", "--json", "--model", "open-angle", "--fis", str(FIVE_FIS), *extra, str(EXAMPLE)]
        assert main(argv, stdout=out, stderr=err) == 0, err.getvalue()
        body = json.loads(out.getvalue())
        assert all("open_angle" in o["inputs"] for o in body["options"])
    out = io.StringIO()
    assert main(["plan", "--model", "open-angle", "--fis", str(FIVE_FIS), str(EXAMPLE)], stdout=out) == 0
    assert out.getvalue().splitlines()[1].split()[-6:] == ["dist", "line", "recv", "goal", "open", "refused"]
    # The paper's model refuses the five-input system, naming both counts.
    err = io.StringIO()
    assert main(["plan", "--fis", str(FIVE_FIS), str(EXAMPLE)], stdout=io.StringIO(), stderr=err) == 2
    assert "needs 4 inputs" in err.getvalue() and "has 5 inputs" in err.getvalue()


def test_a_fifth_input_reaches_the_api() -> None:
    with pytest.raises(ModelError, match="has 4 inputs"):
        create_app(OPEN_ANGLE)  # the paper's system does not fit
    client = TestClient(create_app(OPEN_ANGLE, five_input_system(), FIVE_FIS.name))
    model = client.get("/api/model").json()
    assert [i["name"] for i in model["inputs"]][-1] == "open_angle"
    text = FIVE_FIS.read_bytes()
    refused = client.post("/api/system/upload?name=five.fis", content=b"[System]\n")
    assert refused.status_code == 400
    assert client.post("/api/system/upload?name=five.fis", content=text).status_code == 200
    scene = json.loads(EXAMPLE.read_text(encoding="utf-8"))
    for physics in ("paper", "realistic"):
        body = client.post("/api/plan", json={"scenario": scene, "physics": physics}).json()
        assert all(list(o["inputs"])[-1] == "open_angle" for o in body["options"])
        want = fuzzypass.plan(
            fuzzypass.Scenario.from_dict(scene), five_input_system(), model=OPEN_ANGLE, physics=physics
        ).to_dict()
        assert {k: body[k] for k in want} == json.loads(json.dumps(want))
    # The paper's page refuses the five-input system with a 400 naming the counts.
    paper = TestClient(create_app())
    r = paper.post("/api/system/upload?name=five.fis", content=text)
    assert r.status_code == 400 and "has 5 inputs" in r.json()["detail"]


def test_choosing_a_shipped_system_that_does_not_fit_the_model_is_a_400() -> None:
    client = TestClient(create_app(OPEN_ANGLE, five_input_system(), FIVE_FIS.name))
    before = client.get("/api/system").json()
    r = client.post("/api/system/choose", json={"name": "paper"})
    assert r.status_code == 400
    assert r.json()["detail"].startswith("name: the 'paper' system does not fit the 'open-angle' model: ")
    assert "has 4 inputs" in r.json()["detail"]
    assert client.get("/api/system").json() == before  # the session keeps its system
    ok = TestClient(create_app()).post("/api/system/choose", json={"name": "tuned"})
    assert ok.status_code == 200 and ok.json()["source"] == "tuned"


# -------------------------------------------------------------------- the paper's model


def test_paper_model_facts() -> None:
    assert PAPER.input_names == ("distance", "line_danger", "receiver_danger", "goal_distance")
    assert [i.short for i in PAPER.inputs] == ["dist", "line", "recv", "goal"]
    assert PAPER.candidate_count() == 66 and PAPER.candidate_count(1, 4) == 6
    assert PAPER.speeds == Speeds(6.0, 2.0) and PAPER.kick_sigma_deg == 2.0
    assert PAPER.check(fuzzypass.load_system("paper")) == (0.0, 20.0)
    assert PAPER.check(fuzzypass.load_system("tuned")) == (0.0, 20.0)
    assert get_model("paper") is PAPER and get_model(None) is PAPER and get_model(OPEN_ANGLE) is OPEN_ANGLE
    assert {p: f.computes for p, f in PAPER.features.items() if f is not None} == {
        "paper": PAPER.input_names,
        "realistic": PAPER.input_names,
    }
    assert hash(PAPER) == hash(dataclasses.replace(PAPER)) and dataclasses.replace(PAPER) == PAPER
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
    broken = FeatureFunction(PAPER.input_names, lambda a, c, o, f, s, p: np.zeros(3))
    bad = dataclasses.replace(PAPER, name="bad", features={"paper": broken, "realistic": None})
    with pytest.raises(ModelError, match="returned shape"):
        fuzzypass.plan(fuzzypass.random_scenario(1), model=bad)


@pytest.mark.parametrize("physics", ["paper", "realistic"])
def test_one_scene_and_batch_features_agree(physics: str) -> None:
    scene = fuzzypass.random_scenario(9, "ssl-a")
    ph = fuzzypass.get_physics(physics)
    pts = np.random.default_rng(0).uniform(-4, 4, size=(50, 2))
    one = PAPER.features_one(scene.possessor_xy, pts, scene.opponent_xy, scene.field, scene.speeds, ph)
    batch_only = {p: FeatureFunction(f.computes, f.many) for p, f in PAPER.features.items() if f is not None}
    derived = dataclasses.replace(PAPER, features=batch_only)
    two = derived.features_one(scene.possessor_xy, pts, scene.opponent_xy, scene.field, scene.speeds, ph)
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
        "defense_width": 2.0,
        "defense_depth": 1.0,
        "default_players": 6,
        "max_players": 6,
    }
    client = TestClient(create_app())
    served = client.get("/api/model").json()
    # the page's one addition: why a candidate is not rated, by refusal code
    from fuzzypass.pass_rules import REFUSAL_KEYS, REFUSALS

    assert served.pop("refusals") == [{"key": REFUSAL_KEYS.get(c), "text": t} for c, t in enumerate(REFUSALS)]
    assert served == json.loads(json.dumps(body))


def test_serve_refuses_a_system_that_does_not_fit() -> None:
    out, err = io.StringIO(), io.StringIO()
    assert main(["serve", "--fis", str(FIVE_FIS), "--port", "1"], stdout=out, stderr=err) == 2
    assert "needs 4 inputs" in err.getvalue() and out.getvalue() == ""
