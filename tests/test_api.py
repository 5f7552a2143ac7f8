"""The simulator's JSON API against the library, and every bad request."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

import fuzzypass
from fuzzypass.fuzzy import builtin_path
from fuzzypass.web import MAX_BODY, create_app


@pytest.fixture()
def client() -> TestClient:
    return TestClient(create_app())


def scene(seed: int = 3, preset: str = "paper") -> dict[str, Any]:
    return fuzzypass.random_scenario(seed, preset).to_dict()


def test_random_scene_is_the_library_scene(client: TestClient) -> None:
    r = client.post("/api/random", json={"preset": "ssl-b", "players": 4, "seed": 12})
    assert r.status_code == 200
    assert r.json() == {"scenario": fuzzypass.random_scenario(12, "ssl-b", 4).to_dict(), "seed": 12}
    fresh = client.post("/api/random", json={}).json()
    assert fuzzypass.Scenario.from_dict(fresh["scenario"]) == fuzzypass.random_scenario(fresh["seed"])


def test_plan_matches_the_library(client: TestClient) -> None:
    for seed, preset in [(1, "paper"), (2, "ssl-a"), (3, "ssl-b")]:
        sc = scene(seed, preset)
        body = client.post("/api/plan", json={"scenario": sc}).json()
        want = fuzzypass.plan(fuzzypass.Scenario.from_dict(sc)).to_dict()
        assert {k: body[k] for k in want} == json.loads(json.dumps(want))
        assert len(body["receivers"]) == len(want["options"])
        static = client.post("/api/plan", json={"scenario": sc, "dynamic": False}).json()
        assert (
            static["best"]
            == fuzzypass.plan(fuzzypass.Scenario.from_dict(sc), dynamic=False).to_dict()["best"]
        )


def test_pass_and_rule_viewer_match_the_library(client: TestClient) -> None:
    sc = scene(4)
    s = fuzzypass.Scenario.from_dict(sc)
    rid = int(s.receivers[0][0])
    body = client.post("/api/pass", json={"scenario": sc, "receiver": rid, "pass_point": [1.0, 1.5]}).json()
    e = fuzzypass.evaluate_pass(s, rid, (1.0, 1.5))
    assert body["grade"] == e.grade and body["move"] == e.move
    ex = body["explain"]
    assert ex["outputs"][0] == pytest.approx(e.grade, abs=1e-12)
    assert len(ex["rules"]) == 42 and len(ex["degrees"]) == 4
    assert ex["rules"][0]["text"] == s_rule_text(0)


def s_rule_text(i: int) -> str:
    system = fuzzypass.load_system("paper")
    return system.rules[i].describe(system)


def test_grade_map_matches_the_library(client: TestClient) -> None:
    sc = scene(5)
    body = client.post("/api/grade_map", json={"scenario": sc, "nx": 12, "ny": 8}).json()
    m = fuzzypass.grade_map(fuzzypass.Scenario.from_dict(sc), 12, 8)
    assert body["grades"] == m.grades.round(3).tolist()
    assert body["x"] == pytest.approx(m.x.tolist())


def test_simulate_is_reproducible_with_its_seed(client: TestClient) -> None:
    sc = scene(6)
    s = fuzzypass.Scenario.from_dict(sc)
    p = fuzzypass.plan(s).best
    req = {"scenario": sc, "receiver": p.receiver, "pass_point": list(p.pass_point), "seed": 77}
    body = client.post("/api/simulate", json=req).json()
    want = fuzzypass.simulate.simulate_pass(s, p.receiver, p.pass_point, 77).to_dict()
    assert body.pop("speeds") == {"ball": 6.0, "robot": 2.0}
    assert body == json.loads(json.dumps(want))
    unseeded = client.post("/api/simulate", json={**req, "seed": None}).json()
    assert isinstance(unseeded["seed"], int)


def test_validate_scene_and_available_systems(client: TestClient) -> None:
    sc = scene(8)
    assert client.post("/api/scenario/validate", json={"scenario": sc}).json()["ok"] is True
    sc["opponents"][0]["y"] = float("1e9")
    r = client.post("/api/scenario/validate", json={"scenario": sc})
    assert r.status_code == 422 and "scenario.opponents[0].y" in r.json()["detail"]
    assert client.get("/api/system").json()["available"] == ["paper", "tuned", "tuned-realistic"]


def test_system_upload_is_per_session(client: TestClient) -> None:
    text = Path(builtin_path("paper")).read_text().replace("Name='pass'", "Name='mine'")
    r = client.post("/api/system/upload?name=mine.fis", content=text.encode())
    assert r.status_code == 200 and r.json()["name"] == "mine"
    assert r.json()["inputs"] == ["distance", "line_danger", "receiver_danger", "goal_distance"]
    assert r.json()["rules"] == 42 and len(r.content) < 1000  # a summary, not the system's echo
    assert client.get("/api/system").json()["source"] == "uploaded: mine.fis"
    assert "Name='mine'" in client.get("/api/system/download").text
    other = TestClient(client.app)  # another browser: no cookie
    assert other.get("/api/system").json()["name"] == "pass"
    assert client.post("/api/system/choose", json={"name": "paper"}).json()["source"] == "paper"


def test_broken_fis_keeps_the_current_system(client: TestClient) -> None:
    text = Path(builtin_path("paper")).read_text().replace("NumMFs=21", "NumMFs=22")
    r = client.post("/api/system/upload?name=broken.fis", content=text.encode())
    assert r.status_code == 400
    line = text.splitlines().index("NumMFs=22") + 1
    assert (
        r.json()["detail"].startswith(f"broken.fis, line {line}") or "broken.fis, line" in r.json()["detail"]
    )
    assert r.json()["line"] is not None
    assert client.get("/api/system").json()["name"] == "pass"
    three = "[System]\nName='x'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=0\n[Input1]\nName='a'\nRange=[0 1]\nNumMFs=1\nMF1='m':'trimf',[0 0.5 1]\n[Output1]\nName='b'\nRange=[0 1]\nNumMFs=1\nMF1='m':'trimf',[0 0.5 1]\n[Rules]\n"
    r = client.post("/api/system/upload?name=one.fis", content=three.encode())
    assert r.status_code == 400 and "4 inputs" in r.json()["detail"]


@pytest.mark.parametrize(
    ("path", "body", "field"),
    [
        ("/api/plan", {}, "scenario"),
        ("/api/plan", {"scenario": {"team": [], "opponents": [], "possessor": 1}}, "scenario.possessor"),
        ("/api/plan", {"scenario": {**scene(), "possessor": 99}}, "scenario.possessor"),
        ("/api/plan", {"scenario": {**scene(), "field": "rugby"}}, "scenario.field"),
        ("/api/plan", {"scenario": scene(), "radii": -1}, "radii"),
        ("/api/plan", {"scenario": scene(), "angles": "many"}, "angles"),
        ("/api/plan", {"scenario": scene(), "bogus": 1}, "bogus"),
        ("/api/pass", {"scenario": scene(), "receiver": 42}, "receiver"),
        ("/api/pass", {"scenario": scene(), "receiver": 2, "pass_point": [1]}, "pass_point"),
        ("/api/grade_map", {"scenario": scene(), "nx": 100000}, "nx"),
        ("/api/simulate", {"scenario": scene(), "receiver": 2, "seed": -5}, "seed"),
        ("/api/simulate", {"scenario": scene(), "receiver": 2, "kick_sigma_deg": 1e9}, "kick_sigma_deg"),
        ("/api/pass", {"scenario": scene(), "receiver": 2, "pass_point": [30.0, 0.0]}, "pass_point"),
        ("/api/pass", {"scenario": scene(), "receiver": 2, "pass_point": [1e308, 0.0]}, "pass_point"),
        ("/api/simulate", {"scenario": scene(), "receiver": True}, "receiver"),
        (
            "/api/plan",
            {"scenario": {**scene(), "field": {"length": 1e308, "width": 9, "goal_width": 1}}},
            "scenario.field.length",
        ),
        ("/api/plan", {"scenario": {**scene(), "speeds": {"ball": 1e9, "robot": 2}}}, "scenario.speeds.ball"),
        ("/api/random", {"preset": "moon"}, "preset"),
        ("/api/random", {"players": 40}, "players"),
        ("/api/system/choose", {"name": "best"}, "name"),
    ],
)
def test_bad_requests_name_the_field(client: TestClient, path: str, body: dict[str, Any], field: str) -> None:
    r = client.post(path, json=body)
    assert 400 <= r.status_code < 500, r.text
    assert field in r.json()["detail"]


def test_bad_scene_coordinate_names_the_robot(client: TestClient) -> None:
    sc = scene()
    sc["team"][1]["x"] = 40.0
    r = client.post("/api/plan", json={"scenario": sc})
    assert r.status_code == 422 and "scenario.team[1].x" in r.json()["detail"]


def test_malformed_json_and_huge_bodies(client: TestClient) -> None:
    r = client.post("/api/plan", content=b"{not json", headers={"content-type": "application/json"})
    assert r.status_code == 422
    r = client.post("/api/plan", content=b"x" * (MAX_BODY + 1), headers={"content-type": "application/json"})
    assert r.status_code == 413
    r = client.post("/api/system/upload", content=b"%" * (MAX_BODY + 10))
    assert r.status_code == 413
    assert client.get("/api/health").json() == {"status": "ok"}  # still serving


@pytest.mark.parametrize(
    ("value", "answer"),
    [
        (str(10**400), "an integer of about 401 digits is too large for a number"),
        ("-" + str(10**308 * 2), "too large for a number"),
        ("NaN", "nan is not a finite number"),
        ("1e400", "inf is not a finite number"),
        ("9" * 5000, None),  # past Python's int limit: the body is not read (400)
    ],
)
def test_item10_4_huge_json_numbers_in_a_scene_are_a_4xx_not_a_500(
    client: TestClient, value: str, answer: str | None
) -> None:
    sc = scene()
    sc["team"][1]["x"] = 1234.5  # a placeholder, replaced in the text
    text = json.dumps({"scenario": sc}).replace("1234.5", value)
    for path in ("/api/plan", "/api/scenario/validate"):
        r = client.post(path, content=text, headers={"content-type": "application/json"})
        if answer is None:
            assert r.status_code == 400, r.text
            continue
        assert r.status_code == 422, r.text
        assert r.json()["field"] == "scenario.team[1].x" and answer in r.json()["detail"]


def test_item10_4_deeply_nested_json_is_a_4xx_not_a_500(client: TestClient) -> None:
    for depth in (100, 100_000):
        sc = scene()
        sc["team"][1]["x"] = 1234.5
        text = json.dumps({"scenario": sc}).replace("1234.5", "[" * depth + "]" * depth)
        r = client.post("/api/plan", content=text, headers={"content-type": "application/json"})
        assert 400 <= r.status_code < 500, r.text
    assert client.get("/api/health").json() == {"status": "ok"}


def test_streamed_body_over_the_limit_is_refused(client: TestClient) -> None:
    def chunks():  # type: ignore[no-untyped-def]
        for _ in range(40):
            yield b"x" * 65536

    r = client.post("/api/system/upload", content=chunks())
    assert r.status_code == 413


def test_page_and_static_files_ship_with_the_package(client: TestClient) -> None:
    html = client.get("/").text
    assert '<script type="module" src="/static/js/main.js">' in html
    for ref in ("/static/js/main.js", "/static/style.css"):
        assert ref in html
        assert client.get(ref).status_code == 200
    # Every module the page imports, transitively, is served (shipped as package data).
    seen, todo = set(), ["main.js"]
    while todo:
        name = todo.pop()
        seen.add(name)
        r = client.get(f"/static/js/{name}")
        assert r.status_code == 200, name
        assert r.headers["content-type"].startswith(("text/javascript", "application/javascript")), name
        todo += [m for m in re.findall(r'from "\./([\w-]+\.js)"', r.text) if m not in seen]
    assert {"main.js", "api.js", "state.js", "field.js", "plan-table.js", "rule-viewer.js"} <= seen
    assert "http://" not in html.replace("http://127.0.0.1", "") and "https://" not in html
    docs = client.get("/docs")
    assert docs.status_code == 200 and "cdn." not in docs.text and "https://" not in docs.text
    for ref in ("/docs-assets/swagger-ui-bundle.js", "/docs-assets/swagger-ui.css", "/static/favicon.svg"):
        assert ref in docs.text and client.get(ref).status_code == 200
    assert client.get("/openapi.json").status_code == 200


def _paper_fis_with(old: str, new: str) -> bytes:
    text = Path(builtin_path("paper")).read_text(encoding="utf-8")
    assert old in text
    return text.replace(old, new, 1).encode("utf-8")


def test_item15_upload_with_the_wrong_inputs_names_the_file(client: TestClient) -> None:
    one_input = fuzzypass.dumps_fis(
        fuzzypass.load_system("paper").with_(inputs=fuzzypass.load_system("paper").inputs[:1], rules=())
    )
    r = client.post("/api/system/upload?name=mine.fis", content=one_input.encode())
    assert r.status_code == 400
    assert r.json()["detail"].startswith("mine.fis: a pass system needs 4 inputs")
    assert "has 1 inputs" in r.json()["detail"]


def test_item15_renamed_input_and_backwards_set_are_warned_about(client: TestClient) -> None:
    renamed = _paper_fis_with("Name='distance'", "Name='speed'")
    r = client.post("/api/system/upload?name=speed.fis", content=renamed)
    assert r.status_code == 200
    assert r.json()["warnings"] == [
        "input 1 is called 'speed', but the model feeds it distance (pass distance |AC| (m))"
    ]
    assert client.get("/api/system").json()["warnings"] == r.json()["warnings"]
    backwards = _paper_fis_with("MF3='far':'trapmf',[8 11 18 19]", "MF3='far':'trapmf',[9 2 1 0]")
    r = client.post("/api/system/upload?name=back.fis", content=backwards)
    assert r.status_code == 200
    assert any("[9 2 1 0] are not in order (a <= b <= c <= d)" in w for w in r.json()["warnings"])
    assert client.post("/api/system/choose", json={"name": "paper"}).json()["warnings"] == []


def test_item12_plan_says_how_long_the_server_computed(client: TestClient) -> None:
    r = client.post("/api/plan", json={"scenario": scene()})
    name, _, dur = r.headers["server-timing"].partition(";dur=")
    assert name == "plan" and 0.0 < float(dur) < 10_000.0
    r = client.post("/api/grade_map", json={"scenario": scene(), "nx": 10, "ny": 8})
    assert r.headers["server-timing"].startswith("grade_map;dur=")


def test_a_large_system_gets_bounded_answers_that_say_how_many_rules_there_are() -> None:
    from fuzzypass.web.schemas import MAX_RULES_SHOWN

    c = TestClient(create_app())
    paper = c.get("/api/system/download").text
    head, _, rules = paper.partition("[Rules]\n")
    lines = [ln for ln in rules.splitlines() if ln.strip()]
    many = (lines * (3 * MAX_RULES_SHOWN // len(lines) + 1))[: 3 * MAX_RULES_SHOWN]
    text = (
        head.replace(f"NumRules={len(lines)}", f"NumRules={len(many)}") + "[Rules]\n" + "\n".join(many) + "\n"
    )
    assert c.post("/api/system/upload?name=many.fis", content=text).status_code == 200
    s = c.get("/api/system").json()
    assert s["rules_total"] == len(many) and len(s["rules"]) == MAX_RULES_SHOWN
    scene = c.post("/api/random", json={"seed": 1}).json()["scenario"]
    mate = next(p["id"] for p in scene["team"] if p["id"] != scene["possessor"])
    e = c.post("/api/pass", json={"scenario": scene, "receiver": mate}).json()["explain"]
    assert e["rules_total"] == len(many) and len(e["rules"]) == MAX_RULES_SHOWN
    assert [r["index"] for r in e["rules"]] == sorted(r["index"] for r in e["rules"])
    # the rules that fire most: their strengths are the top of all the system's strengths
    from fuzzypass.fuzzy import explain, loads

    every = explain(loads(text), np.array(e["inputs"])).firing
    top = np.sort(np.asarray(every, dtype=float))[::-1][:MAX_RULES_SHOWN]
    assert np.allclose(sorted((r["firing"] for r in e["rules"]), reverse=True), top)
    assert top[0] > 0


@pytest.mark.parametrize(
    ("physics", "field", "answer"),
    [
        (
            {"model": "realistic", "ball": {"acc_roll": 0}},
            "scenario.physics.ball.acc_roll",
            "must be negative",
        ),
        (
            {"model": "realistic", "ball": {"k_switch": 0}},
            "scenario.physics.ball.k_switch",
            "must be in (0, 1]",
        ),
        ({"model": "realistic", "robot": {"v_max": -2}}, "scenario.physics.robot.v_max", "must be positive"),
        (
            {"model": "realistic", "v_receive": 7},
            "scenario.physics.v_receive",
            "faster than the fastest kick",
        ),
        (
            {"model": "realistic", "delay_receiver": -1},
            "scenario.physics.delay_receiver",
            "must not be negative",
        ),
        ({"model": "paper", "k_switch": 1}, "scenario.physics.k_switch", "unknown key"),
        ({"v_receive": 2}, "scenario.physics.model", "missing"),
    ],
)
def test_plan_422_names_the_bad_physics_field(
    client: TestClient, physics: dict[str, Any], field: str, answer: str
) -> None:
    for path in ("/api/plan", "/api/scenario/validate"):
        r = client.post(path, json={"scenario": {**scene(), "physics": physics}})
        assert r.status_code == 422, r.text
        assert r.json()["field"] == field and answer in r.json()["detail"]


def test_plan_of_a_scene_with_physics_nan_is_422_naming_the_field(client: TestClient) -> None:
    text = json.dumps({"scenario": {**scene(), "physics": {"model": "realistic", "v_kick_max": 1234.5}}})
    r = client.post(
        "/api/plan", content=text.replace("1234.5", "NaN"), headers={"content-type": "application/json"}
    )
    assert r.status_code == 422, r.text
    assert r.json()["field"] == "scenario.physics.v_kick_max" and "not a finite number" in r.json()["detail"]


def test_plan_accepts_a_scene_with_a_physics_object(client: TestClient) -> None:
    sc = {**scene(), "physics": {"model": "realistic", "delay_opponent": 0.1}}
    assert client.post("/api/plan", json={"scenario": sc}).status_code == 200
    assert client.post("/api/scenario/validate", json={"scenario": sc}).status_code == 200
