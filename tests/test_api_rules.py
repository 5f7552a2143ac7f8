"""The game's rules and the rivals in the page's API: refused candidates, refusal words, the rivals' choices."""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

import fuzzypass
from fuzzypass.pass_rules import REFUSAL_KEYS, REFUSALS, UNREACHABLE
from fuzzypass.peers import thunderbots, tigers
from fuzzypass.web import create_app
from fuzzypass.world import SceneBatch


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app())


def ssl_a(seed: int) -> dict[str, Any]:
    return fuzzypass.random_scenario(seed, "ssl-a", 11).to_dict()


def test_the_model_says_each_refusal_in_words(client: TestClient) -> None:
    refusals = client.get("/api/model").json()["refusals"]
    assert [r["text"] for r in refusals] == list(REFUSALS)
    assert [r["key"] for r in refusals] == [REFUSAL_KEYS.get(c) for c in range(len(REFUSALS))]
    assert refusals[0]["key"] is None and refusals[UNREACHABLE]["key"] is None


@pytest.mark.parametrize("dynamic", [True, False])
def test_the_refused_candidates_are_the_plans_and_their_counts_the_options(
    client: TestClient, dynamic: bool
) -> None:
    total = 0
    for seed in range(4):
        sc = ssl_a(seed)
        body = client.post("/api/plan", json={"scenario": sc, "dynamic": dynamic}).json()
        p = fuzzypass.plan(fuzzypass.Scenario.from_dict(sc), dynamic=dynamic)
        assert p.refused is not None
        options = {o["receiver"]: o for o in body["options"]}
        for i, row in enumerate(body["receivers"]):
            assert row["receiver"] == int(p.receivers[i])
            codes = p.refused[i]
            keep = codes > UNREACHABLE
            want = [
                [*np.round(c, 4).tolist(), int(k)]
                for c, k in zip(p.candidates[i][keep], codes[keep], strict=True)
            ]
            assert row["refused"] == want
            counts = Counter(REFUSAL_KEYS[code] for _, _, code in row["refused"])
            assert counts == Counter(options[row["receiver"]]["refused"])
            total += len(row["refused"])
    assert total > 0, "no scene had a refused candidate: the test checks nothing"


def test_the_rivals_choose_valid_candidates_of_the_dynamic_plan(client: TestClient) -> None:
    for seed in range(5):
        sc = ssl_a(seed)
        scene = fuzzypass.Scenario.from_dict(sc)
        body = client.post("/api/plan", json={"scenario": sc, "peers": True}).json()
        p = fuzzypass.plan(scene)
        assert list(body["peers"]) == ["thunderbots", "tigers"]
        ids = p.receivers.tolist()
        for name, choose in (("thunderbots", thunderbots.choose), ("tigers", tigers.choose)):
            got = body["peers"][name]
            i = ids.index(got["receiver"])
            points = p.candidates[i][p.valid[i]]
            assert np.any(np.all(points == np.array(got["pass_point"]), axis=1)), (seed, name)
            r, point = choose(SceneBatch.one(scene), p.candidates[None], p.valid[None])
            assert got == {"receiver": ids[int(r[0])], "pass_point": point[0].tolist()}
        # a static plan: the rivals choose among the dynamic candidates all the same
        static = client.post("/api/plan", json={"scenario": sc, "peers": True, "dynamic": False}).json()
        assert static["peers"] == body["peers"]
        assert static["best"] == fuzzypass.plan(scene, dynamic=False).to_dict()["best"]


def test_the_rivals_follow_the_requests_physics(client: TestClient) -> None:
    sc = ssl_a(2)
    scene = fuzzypass.Scenario.from_dict(sc)
    body = client.post("/api/plan", json={"scenario": sc, "peers": True, "physics": "realistic"}).json()
    p = fuzzypass.plan(scene, physics="realistic")
    r, point = tigers.choose(SceneBatch.one(scene), p.candidates[None], p.valid[None])
    assert body["peers"]["tigers"] == {
        "receiver": int(p.receivers[int(r[0])]),
        "pass_point": point[0].tolist(),
    }


def test_a_plan_without_peers_asked_has_none_and_keeps_its_fields(client: TestClient) -> None:
    sc = ssl_a(1)
    body = client.post("/api/plan", json={"scenario": sc}).json()
    assert "peers" not in body
    with_peers = client.post("/api/plan", json={"scenario": sc, "peers": True}).json()
    assert {k: v for k, v in with_peers.items() if k != "peers"} == body
    assert client.post("/api/plan", json={"scenario": sc, "peers": "yes please"}).status_code == 422


def test_a_pass_into_a_defense_area_says_its_rule(client: TestClient) -> None:
    sc = {
        "field": "ssl-a",
        "team": [
            {"id": 1, "x": 0.0, "y": 0.0},
            {"id": 2, "x": 3.0, "y": 2.5},
            {"id": 3, "x": -2.0, "y": -3.0},
        ],
        "opponents": [{"id": 1, "x": 1.0, "y": -3.0}],
        "possessor": 1,
    }
    inside = client.post("/api/pass", json={"scenario": sc, "receiver": 2, "pass_point": [5.2, 0.5]}).json()
    assert inside["refused"] == "defense_area"
    assert client.get("/api/model").json()["refusals"][2] == {
        "key": "defense_area",
        "text": "in a defense area",
    }
    outside = client.post("/api/pass", json={"scenario": sc, "receiver": 2, "pass_point": [3.0, 2.5]}).json()
    assert outside["refused"] is None
    # beyond teammate 3 on the passer's line: the ball would stop at it
    behind = client.post("/api/pass", json={"scenario": sc, "receiver": 2, "pass_point": [-2.6, -3.9]}).json()
    assert behind["refused"] == "teammate"
