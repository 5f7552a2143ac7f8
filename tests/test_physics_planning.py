"""Choosing the pass physics at the edges: ``fuzzypass plan --physics`` and the API's ``"physics"``."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

import fuzzypass
from fuzzypass.cli import main

SCENE = fuzzypass.random_scenario(21)


def run(*argv: str, stdin: str = "") -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(stdin))
    return code, out.getvalue(), err.getvalue()


def test_plan_physics_realistic_adds_the_kick_to_the_table_and_the_json() -> None:
    code, table, err = run("plan", "-", "--physics", "realistic", stdin=SCENE.to_json())
    assert code == 0 and err == ""
    assert "realistic physics" in table and "kick t_ball v_recv" in table
    expected = fuzzypass.plan(SCENE, physics="realistic")
    assert f"kick {expected.best.kick_speed:.2f} m/s" in table
    code, out, _ = run("plan", "-", "--physics", "realistic", "--json", stdin=SCENE.to_json())
    assert code == 0 and json.loads(out) == json.loads(json.dumps(expected.to_dict()))
    assert {"kick_speed", "ball_time", "receive_speed"} <= set(json.loads(out)["best"])


def test_plan_physics_paper_is_the_default_output() -> None:
    default = run("plan", "-", "--json", stdin=SCENE.to_json())
    paper = run("plan", "-", "--json", "--physics", "paper", stdin=SCENE.to_json())
    assert default == paper and "kick" not in paper[1]
    table = run("plan", "-", "--physics", "paper", stdin=SCENE.to_json())[1]
    assert "kick" not in table and table == run("plan", "-", stdin=SCENE.to_json())[1]


def test_plan_takes_the_scene_files_physics_unless_told(tmp_path: Path) -> None:
    d = SCENE.to_dict()
    d["physics"] = {"model": "realistic", "robot": {"v_max": 3.0}}
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(d))
    own = run("plan", str(f), "--json")[1]
    assert "kick_speed" in own and own == run("plan", str(f), "--json", "--physics", "realistic")[1]
    assert "kick_speed" not in run("plan", str(f), "--json", "--physics", "paper")[1]


def test_plan_refuses_an_unknown_physics_in_one_line() -> None:
    code, out, err = run("plan", "-", "--physics", "fast", stdin=SCENE.to_json())
    assert code == 2 and out == "" and err.count("\n") == 1 and "--physics" in err and "'fast'" in err


def test_plan_physics_plot_draws_the_reach_region(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    target = tmp_path / "plan.png"
    code, _, err = run("plan", "-", "--physics", "realistic", "--plot", str(target), stdin=SCENE.to_json())
    assert code == 0 and err == "" and target.stat().st_size > 1000


@pytest.fixture(scope="module")
def client():  # type: ignore[no-untyped-def]
    pytest.importorskip("fastapi")
    from fastapi.testclient import TestClient

    from fuzzypass.web.app import create_app

    return TestClient(create_app())


def test_api_plan_takes_the_physics(client) -> None:  # type: ignore[no-untyped-def]
    body = {"scenario": SCENE.to_dict(), "physics": "realistic"}
    r = client.post("/api/plan", json=body)
    assert r.status_code == 200
    got = r.json()
    expected = fuzzypass.plan(SCENE, physics="realistic")
    assert got["physics"] == "realistic" and got["best"] == json.loads(json.dumps(expected.best.to_dict()))
    assert all(len(row["region"]) == 16 for row in got["receivers"])
    paper = client.post("/api/plan", json={"scenario": SCENE.to_dict()}).json()
    assert "physics" not in paper and "kick_speed" not in paper["best"]
    assert paper == client.post("/api/plan", json={"scenario": SCENE.to_dict(), "physics": "paper"}).json()


def test_api_pass_and_grade_map_take_the_physics(client) -> None:  # type: ignore[no-untyped-def]
    r = int(SCENE.receivers[0][0])
    e = fuzzypass.evaluate_pass(SCENE, r, physics="realistic")
    got = client.post("/api/pass", json={"scenario": SCENE.to_dict(), "receiver": r, "physics": "realistic"})
    assert got.status_code == 200
    body = got.json()
    assert body["grade"] == pytest.approx(e.grade) and body["kick_speed"] == pytest.approx(e.kick_speed)
    assert body["receive_speed"] == pytest.approx(e.receive_speed) and body["physics"] == "realistic"
    assert (
        "kick_speed" not in client.post("/api/pass", json={"scenario": SCENE.to_dict(), "receiver": r}).json()
    )
    m = fuzzypass.grade_map(SCENE, 6, 4, physics="realistic")
    g = client.post(
        "/api/grade_map", json={"scenario": SCENE.to_dict(), "nx": 6, "ny": 4, "physics": "realistic"}
    )
    assert g.status_code == 200 and g.json()["grades"] == m.grades.round(3).tolist()
    assert (
        g.json()["grades"]
        != client.post("/api/grade_map", json={"scenario": SCENE.to_dict(), "nx": 6, "ny": 4}).json()[
            "grades"
        ]
    )


@pytest.mark.parametrize("route", ["/api/plan", "/api/pass", "/api/grade_map"])
def test_api_refuses_an_unknown_physics_with_a_422_naming_it(client, route: str) -> None:  # type: ignore[no-untyped-def]
    body = {"scenario": SCENE.to_dict(), "physics": "fast", "receiver": int(SCENE.receivers[0][0])}
    if route != "/api/pass":
        del body["receiver"]
    r = client.post(route, json=body)
    assert r.status_code == 422 and "physics" in r.text
