"""Interval type-2 systems through the page's API: upload, see, plan, explain and download.

The system is the paper's 42 rules with a lower MF on every set (a different scale and lag
per set, two-sided lags on the trapezoids), written in MATLAB's ``Version=3.0`` layout, so
nothing here depends on a shipped type-2 file.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

pytest.importorskip("fastapi")

from fastapi.testclient import TestClient

import fuzzypass
from fuzzypass.budget import Limits
from fuzzypass.fuzzy import load_pass_system, load_system
from fuzzypass.fuzzy.type2 import LowerMF, Type2System, evaluate_interval, firing_interval
from fuzzypass.fuzzy.type2_fis import dumps, loads
from fuzzypass.web.app import create_app
from fuzzypass.web.workers import pack_system, unpack_system

SCENE: dict[str, Any] = {
    "team": [{"id": 1, "x": -2.0, "y": 0.5}, {"id": 2, "x": 1.5, "y": -1.5}, {"id": 3, "x": 2.5, "y": 2.0}],
    "opponents": [{"id": 1, "x": 0.0, "y": 0.2}, {"id": 2, "x": 3.0, "y": -0.5}],
    "possessor": 1,
}


def type2_paper() -> Type2System:
    """The paper's system with a lower MF on every set (scale 0.7-0.95, lags 0.05-0.3)."""
    paper = load_system("paper")

    def lowers(variables: Any, seed: int) -> tuple[tuple[LowerMF, ...], ...]:
        rng = np.random.default_rng(seed)
        out = []
        for v in variables:
            sets = []
            for t in v.terms:
                scale = float(np.round(rng.uniform(0.7, 0.95), 2))
                lag = np.round(rng.uniform(0.05, 0.3, 2 if t.kind in ("trimf", "trapmf") else 1), 2)
                sets.append(LowerMF(scale, tuple(float(x) for x in lag)))
            out.append(tuple(sets))
        return tuple(out)

    return Type2System(paper, lowers(paper.inputs, 1), lowers(paper.outputs, 2), "ekm")


TEXT = dumps(type2_paper())


@pytest.fixture(scope="module")
def app() -> Any:
    return create_app()


@pytest.fixture
def client(app: Any) -> TestClient:
    c = TestClient(app)
    r = c.post("/api/system/upload?name=pass_t2.fis", content=TEXT.encode())
    assert r.status_code == 200, r.text
    return c


def test_upload_answers_a_type2_summary_and_the_system_keeps_it(client: TestClient) -> None:
    summary = client.post("/api/system/upload?name=again.fis", content=TEXT.encode()).json()
    assert summary["type2"] is True and summary["type_reduction"] == "ekm"
    assert summary["rules"] == 42 and summary["warnings"] == []
    assert summary["inputs"] == ["distance", "line_danger", "receiver_danger", "goal_distance"]
    assert client.get("/api/system").json()["source"] == "uploaded: again.fis"


def test_get_system_gives_every_set_its_lower_curve_under_the_upper_one(client: TestClient) -> None:
    body = client.get("/api/system").json()
    assert body["type2"] is True and body["type_reduction"] == "ekm" and body["type"] == "mamdani"
    t2 = type2_paper()
    variables = [*body["inputs"], *body["outputs"]]
    lowers = [*t2.input_lowers, *t2.output_lowers]
    assert len(variables) == 5
    for v, lows in zip(variables, lowers, strict=True):
        for term, low in zip(v["terms"], lows, strict=True):
            upper, lower = np.array(term["curve"]), np.array(term["lower"])
            assert lower.shape == upper.shape == (len(v["x"]),)
            assert np.all(lower <= upper + 1e-12), (v["name"], term["name"])
            assert lower.max() == pytest.approx(low.scale, abs=0.02), "the lower MF peaks at its scale"
            assert np.any(lower < upper - 0.05), "a footprint of uncertainty, not a line"


def test_a_type1_system_json_is_unchanged(app: Any) -> None:
    body = TestClient(app).get("/api/system").json()  # a new session: the paper's system
    assert "type2" not in body and "type_reduction" not in body
    assert all("lower" not in t for v in [*body["inputs"], *body["outputs"]] for t in v["terms"])
    assert body["type"] == "mamdani" and body["name"] == "pass"


def test_download_gives_back_the_uploaded_text_and_no_fll(client: TestClient) -> None:
    r = client.get("/api/system/download")
    assert r.status_code == 200 and r.text == TEXT
    assert 'filename="pass.fis"' in r.headers["content-disposition"]
    assert loads(r.text) == type2_paper()
    fll = client.get("/api/system/download?format=fll")
    assert fll.status_code == 400 and "type-2" in fll.json()["detail"]


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [
        ("[0.87],", "[1.87],", "LowerScale 1.87 is outside (0, 1]"),
        ("TypeReductionMethod='ekm'", "TypeReductionMethod='fast'", "unknown TypeReductionMethod 'fast'"),
    ],
)
def test_a_broken_type2_file_is_a_400_naming_its_line_and_the_system_stays(
    client: TestClient, old: str, new: str, says: str
) -> None:
    assert old in TEXT
    broken = TEXT.replace(old, new, 1)
    line = next(i for i, ln in enumerate(broken.splitlines(), 1) if new in ln)
    r = client.post("/api/system/upload?name=broken.fis", content=broken.encode())
    assert r.status_code == 400
    assert r.json()["line"] == line and f"broken.fis, line {line}: " in r.json()["detail"]
    assert says in r.json()["detail"]
    assert client.get("/api/system").json()["source"] == "uploaded: pass_t2.fis"


def test_a_set_without_its_lower_mf_is_a_400_naming_its_line(client: TestClient) -> None:
    lines = TEXT.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("MF2="))
    lines[k] = lines[k][: lines[k].index("],[") + 1]  # the upper parameters only
    r = client.post("/api/system/upload?name=half.fis", content="\n".join(lines).encode())
    assert r.status_code == 400 and r.json()["line"] == k + 1
    assert "needs its lower MF's scale and lag" in r.json()["detail"]


def test_pack_and_unpack_carry_a_type2_system_to_a_worker() -> None:
    t2 = type2_paper()
    back = unpack_system(pack_system(t2))
    assert isinstance(back, Type2System) and back == t2
    assert back.upper.rules == t2.upper.rules and back.type_reduction == "ekm"


def test_the_rule_viewer_of_a_type2_pass_shows_the_intervals(client: TestClient) -> None:
    body = client.post("/api/pass", json={"scenario": SCENE, "receiver": 2}).json()
    x = body["explain"]
    assert x["type2"] is True and x["type_reduction"] == "ekm"
    row = np.array(list(body["clipped"].values()))
    want = evaluate_interval(type2_paper(), row)
    (y_l, y_r), y = x["intervals"][0], x["outputs"][0]
    assert (y_l, y_r) == pytest.approx((want.y_l[0, 0], want.y_r[0, 0]), abs=1e-9)
    assert y_l <= y <= y_r and y == pytest.approx((y_l + y_r) / 2) and y == pytest.approx(body["grade"])
    lo, up = firing_interval(type2_paper(), row)
    got = {r["index"]: r["firing_interval"] for r in x["rules"]}
    assert len(got) == 42 and any(a < b for a, b in got.values()), "some rule fires on an interval"
    for index, (a, b) in got.items():
        assert (a, b) == pytest.approx((lo[index - 1, 0], up[index - 1, 0]), abs=1e-12)
    for lower, upper in zip(x["lower_degrees"], x["degrees"], strict=True):
        assert all(a <= b for a, b in zip(lower, upper, strict=True))
    assert all(a <= b + 1e-12 for a, b in zip(x["aggregated_lower"][0], x["aggregated"][0], strict=True))


def test_a_type2_plan_in_a_worker_equals_the_plan_in_process(client: TestClient) -> None:
    workers = create_app(limits=Limits(in_process=0, workers=1))  # everything goes to the worker
    with TestClient(workers) as there:
        assert there.post("/api/system/upload?name=pass_t2.fis", content=TEXT.encode()).status_code == 200
        for path, body in [
            ("/api/plan", {"scenario": SCENE}),
            ("/api/pass", {"scenario": SCENE, "receiver": 3}),
            ("/api/grade_map", {"scenario": SCENE, "nx": 6, "ny": 4}),
        ]:
            far, near = there.post(path, json=body), client.post(path, json=body)
            assert far.status_code == near.status_code == 200, (far.text, near.text)
            assert far.json() == near.json(), path
    plan = client.post("/api/plan", json={"scenario": SCENE}).json()
    library = fuzzypass.plan(fuzzypass.Scenario.from_dict(SCENE), type2_paper())
    assert plan["best"]["receiver"] == library.best.receiver
    assert plan["best"]["grade"] == pytest.approx(library.best.grade, abs=1e-12)
    assert plan["system"] == "uploaded: pass_t2.fis"


def test_a_type2_plan_costs_more_than_its_upper_system() -> None:
    from fuzzypass.web.type2_view import FAST_COST_FACTOR, cost_system

    t2 = type2_paper()
    costed, factor = cost_system(t2)
    assert costed is t2.upper and factor == FAST_COST_FACTOR
    assert cost_system(t2.upper) == (t2.upper, 1)


def test_choose_the_shipped_type2_system_and_download_it_back(app: Any) -> None:
    c = TestClient(app)
    assert "paper-type2" in c.get("/api/system").json()["available"]
    body = c.post("/api/system/choose", json={"name": "paper-type2"}).json()
    assert body["source"] == "paper-type2" and body["type2"] is True
    assert body["type_reduction"] == "karnikmendel" and body["warnings"] == []
    assert all("lower" in t for v in body["inputs"] for t in v["terms"])
    shipped = load_pass_system("paper-type2")
    text = c.get("/api/system/download").text
    assert loads(text) == shipped
    again = TestClient(app)
    assert again.post("/api/system/upload?name=back.fis", content=text.encode()).status_code == 200
    assert again.get("/api/system/download").text == text, "download, upload, download: the same text"
    plan = c.post("/api/plan", json={"scenario": SCENE}).json()
    library = fuzzypass.plan(fuzzypass.Scenario.from_dict(SCENE), shipped)
    assert plan["system"] == "paper-type2"
    assert plan["best"]["grade"] == pytest.approx(library.best.grade, abs=1e-12)
    assert c.get("/api/model").json()["grade"]["range"] == [0.0, 20.0]
