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
from fuzzypass.fuzzy import PASS_SYSTEMS, builtin_path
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
    assert client.get("/api/system").json()["available"] == list(PASS_SYSTEMS)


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


# -- the physics of a request: a name, null or the scene file's physics object (issue 11) ----------

REQUESTS = {
    "/api/plan": {},
    "/api/pass": {"receiver": 2},
    "/api/grade_map": {"nx": 6, "ny": 4},
    "/api/simulate": {"receiver": 2, "seed": 1},
}


def request_to(path: str, sc: dict[str, Any], physics: object) -> dict[str, Any]:
    mate = next(p["id"] for p in sc["team"] if p["id"] != sc["possessor"])
    extra = {k: (mate if k == "receiver" else v) for k, v in REQUESTS[path].items()}
    return {"scenario": sc, **extra, "physics": physics}


@pytest.mark.parametrize("path", list(REQUESTS))
@pytest.mark.parametrize(
    ("physics", "field", "answer"),
    [
        ({"model": "realistic", "ball": {"acc_slide": 1.0}}, "physics.ball.acc_slide", "must be negative"),
        ({"model": "realistic", "ball": {"acc_roll": 0}}, "physics.ball.acc_roll", "must be negative"),
        ({"model": "realistic", "robot": {"a_max": -3}}, "physics.robot.a_max", "must be positive"),
        ({"model": "realistic", "robot": {"v_max": 0}}, "physics.robot.v_max", "must be positive"),
        ({"model": "realistic", "ball": {"k_switch": 1.5}}, "physics.ball.k_switch", "must be in (0, 1]"),
        ({"model": "realistic", "ball": {"k_switch": 0}}, "physics.ball.k_switch", "must be in (0, 1]"),
        ({"model": "realistic", "v_receive": 7}, "physics.v_receive", "faster than the fastest kick"),
        (
            {"model": "realistic", "v_kick_max": 2, "v_receive": 2.5},
            "physics.v_receive",
            "faster than the fastest kick",
        ),
        ({"model": "realistic", "delay_opponent": -0.1}, "physics.delay_opponent", "must not be negative"),
        ({"model": "realistic", "delay_receiver": -1}, "physics.delay_receiver", "must not be negative"),
        ({"model": "realistic", "robot": {"vmax": 3}}, "physics.robot.vmax", "unknown key"),
        ({"model": "realistic", "spin": 1}, "physics.spin", "unknown key"),
        ({"model": "realistic", "robot": {"v_max": "fast"}}, "physics.robot.v_max", "expected a number"),
        ({"model": "warp"}, "physics.model", "unknown model"),
        ({"v_receive": 2}, "physics.model", "missing"),
        ("fast", "physics", "expected 'paper', 'realistic'"),
        (3, "physics", "a physics object or null"),
    ],
)
def test_a_bad_physics_parameter_is_422_naming_its_field(
    client: TestClient, path: str, physics: object, field: str, answer: str
) -> None:
    r = client.post(path, json=request_to(path, scene(), physics))
    assert r.status_code == 422, r.text
    assert r.json()["field"] == field, r.json()
    assert r.json()["detail"].startswith(f"{field}: ") and answer in r.json()["detail"], r.json()


@pytest.mark.parametrize("path", list(REQUESTS))
def test_a_nan_physics_parameter_is_422_naming_its_field(client: TestClient, path: str) -> None:
    body = request_to(path, scene(), {"model": "realistic", "robot": {"a_max": 1234.5}})
    text = json.dumps(body).replace("1234.5", "NaN")
    r = client.post(path, content=text, headers={"content-type": "application/json"})
    assert r.status_code == 422, r.text
    assert r.json()["field"] == "physics.robot.a_max" and "not a finite number" in r.json()["detail"]


SLOW_ROBOTS = {"model": "realistic", "robot": {"a_max": 1.0, "v_max": 1.2}, "delay_opponent": 0.4}


def slow_robots() -> fuzzypass.physics.RealisticPhysics:
    from fuzzypass.physics import physics_from_dict

    p = physics_from_dict(SLOW_ROBOTS)
    assert isinstance(p, fuzzypass.physics.RealisticPhysics)
    return p


def test_a_physics_object_plans_with_its_parameters(client: TestClient) -> None:
    sc = scene(9)
    s = fuzzypass.Scenario.from_dict(sc)
    body = client.post("/api/plan", json={"scenario": sc, "physics": SLOW_ROBOTS}).json()
    want = fuzzypass.plan(s, physics=slow_robots()).to_dict()
    assert {k: body[k] for k in want} == json.loads(json.dumps(want))
    default = client.post("/api/plan", json={"scenario": sc, "physics": "realistic"}).json()
    # the parameters matter: slower robots reach other points than the defaults' robots
    assert [o["pass_point"] for o in body["options"]] != [o["pass_point"] for o in default["options"]]
    rid = body["best"]["receiver"]
    one = client.post("/api/pass", json={"scenario": sc, "receiver": rid, "physics": SLOW_ROBOTS}).json()
    e = fuzzypass.evaluate_pass(s, rid, physics=slow_robots())
    assert one["grade"] == e.grade and one["kick_speed"] == pytest.approx(e.kick_speed)
    m = client.post("/api/grade_map", json={"scenario": sc, "nx": 8, "ny": 5, "physics": SLOW_ROBOTS}).json()
    assert m["grades"] == np.round(fuzzypass.grade_map(s, 8, 5, physics=slow_robots()).grades, 3).tolist()


def test_a_name_keeps_the_scenes_own_parameters_and_null_is_the_scenes_physics(client: TestClient) -> None:
    sc = {**scene(9), "physics": SLOW_ROBOTS}
    by_object = client.post("/api/plan", json={"scenario": scene(9), "physics": SLOW_ROBOTS}).json()[
        "options"
    ]
    for physics in ("realistic", None):
        assert (
            client.post("/api/plan", json={"scenario": sc, "physics": physics}).json()["options"] == by_object
        )
    req = {"scenario": sc, "receiver": by_object[0]["receiver"], "seed": 4}
    named = client.post("/api/simulate", json={**req, "physics": "realistic"}).json()
    assert named["physics"] == slow_robots().to_dict()
    paper = client.post("/api/plan", json={"scenario": sc, "physics": "paper"}).json()
    assert "physics" not in paper and paper["options"] != by_object


def test_the_budget_counts_a_physics_object_as_realistic() -> None:
    from fuzzypass.budget import grade_map_cost, pass_cost, plan_cost

    s = fuzzypass.random_scenario(3)
    system = fuzzypass.load_system("paper")
    for cost in (
        lambda p: plan_cost(s, system, True, None, None, None, p),
        lambda p: pass_cost(s, system, None, p),
        lambda p: grade_map_cost(s, 20, 10, system, None, p),
    ):
        assert cost(slow_robots()) == cost("realistic") > cost("paper")


def test_simulate_under_realistic_physics_carries_the_motion_the_page_plays(client: TestClient) -> None:
    sc = scene(6)
    s = fuzzypass.Scenario.from_dict(sc)
    best = fuzzypass.plan(s, physics=slow_robots()).best
    req = {"scenario": sc, "receiver": best.receiver, "pass_point": list(best.pass_point), "seed": 5}
    body = client.post("/api/simulate", json={**req, "physics": SLOW_ROBOTS}).json()
    want = fuzzypass.simulate.simulate_pass(s, best.receiver, best.pass_point, 5, physics=slow_robots())
    assert {k: body[k] for k in want.to_dict()} == json.loads(json.dumps(want.to_dict()))
    p = slow_robots()
    assert body["physics"] == p.to_dict()
    assert body["kick_speed"] == pytest.approx(np.hypot(*body["velocity"]))
    assert body["stop_time"] == pytest.approx(float(p.ball.stop_time(body["kick_speed"])))
    assert body["delays"] == {"team": p.delay_receiver, "opponents": p.delay_opponent}
    # the page's formula (distance along the kick's direction) puts the ball where the pass ended
    u = np.asarray(body["velocity"]) / body["kick_speed"]
    at_end = np.asarray(body["start"]) + u * float(p.ball.distance(body["kick_speed"], body["time"]))
    assert at_end == pytest.approx(body["point"], abs=1e-9)
    paper = client.post("/api/simulate", json=req).json()
    assert not {"physics", "kick_speed", "stop_time", "delays"} & set(paper)


def test_a_weak_kick_far_from_everyone_stops_and_says_when(client: TestClient) -> None:
    sc = {
        "team": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 2, "x": -6.0, "y": 4.0}],
        "opponents": [{"id": 1, "x": -6.0, "y": -4.0}],
        "possessor": 1,
    }
    weak = {"model": "realistic", "v_receive": 0.3}
    req = {"scenario": sc, "receiver": 2, "pass_point": [1.0, 0.0], "kick_sigma_deg": 0.0, "seed": 0}
    body = client.post("/api/simulate", json={**req, "physics": weak}).json()
    assert body["outcome"] == "stopped" and body["interceptor"] is None
    assert body["time"] == pytest.approx(body["stop_time"])
    reach = float(fuzzypass.physics.BallModel().reach(body["kick_speed"]))
    assert body["point"] == pytest.approx([reach, 0.0]) and 1.0 < reach < 1.5
    assert all(r["reach_time"] is None for r in body["runs"])
    # the same kick under the default receive speed gets there
    strong = client.post("/api/simulate", json={**req, "physics": "realistic"}).json()
    assert strong["outcome"] != "stopped"


def test_the_physics_route_gives_the_defaults_and_a_row_for_every_parameter(client: TestClient) -> None:
    body = client.get("/api/physics").json()
    physics = fuzzypass.physics.RealisticPhysics()
    # the scene file's object, and the opponents' limits (the same as ours): every box has a default
    realistic = {**physics.to_dict(), "opponent": physics.opponent_robot.to_dict()}
    assert body["models"] == {"paper": {"model": "paper"}, "realistic": json.loads(json.dumps(realistic))}
    flat = {f"{k}.{kk}" for k, v in realistic.items() if isinstance(v, dict) for kk in v}
    flat |= {k for k, v in realistic.items() if not isinstance(v, dict) and k != "model"}
    shown = [p["path"] for p in body["parameters"]]
    assert len(shown) == len(set(shown)) and set(shown) | set(body["not_shown"]) == flat
    assert all(p["label"] and p["hint"] and "unit" in p for p in body["parameters"])
