"""``POST /api/simulate`` with ``"action"``: one shot or one chip kicked for the page (``fuzzypass.action_sim``)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

from action_scenes import CHIP, HL, KEEPER_AND_TEAMMATE, OPEN_GOAL, scene, scene_dict
from fuzzypass.action_sim import simulate_shot
from fuzzypass.chip_judge import simulate_chips
from fuzzypass.chips import chip_speed
from fuzzypass.judge_rules import OUTCOME_NAMES
from fuzzypass.physics import RealisticPhysics
from fuzzypass.shot_judge import simulate_shots
from fuzzypass.web.app import create_app


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app())


def shoot(client: TestClient, sc: dict[str, Any], **extra: Any) -> dict[str, Any]:
    r = client.post(
        "/api/simulate", json={"scenario": sc, "action": "shot", "pass_point": [HL, 0.0], **extra}
    )
    assert r.status_code == 200, r.text
    body: dict[str, Any] = r.json()
    return body


@pytest.mark.parametrize("physics", ["paper", "realistic"])
@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_a_shot_on_an_open_goal_is_a_goal(client: TestClient, physics: str, seed: int) -> None:
    body = shoot(client, scene_dict(*OPEN_GOAL), seed=seed, physics=physics)
    assert body["outcome"] == "goal" and body["action"] == "shot"
    assert body["receiver"] is None and body["interceptor"] is None
    assert body["aim"] == [HL, 0.0]
    assert body["point"][0] == pytest.approx(HL)  # the goal line, inside the mouth
    assert abs(body["point"][1]) < 0.9
    assert body["kick_speed"] == (6.5 if physics == "realistic" else 6.0)
    assert 2.0 / body["kick_speed"] <= body["time"] < 0.4  # 2 m to the line (or a little more, aimed off)
    assert {r["side"] for r in body["runs"]} == {"opponents"}


def test_a_shot_is_seed_deterministic_and_is_the_batch_judges(client: TestClient) -> None:
    sc = scene_dict(*KEEPER_AND_TEAMMATE)
    one = shoot(client, sc, seed=11, physics="realistic")
    assert shoot(client, sc, seed=11, physics="realistic") == one
    mine = simulate_shot(scene(*KEEPER_AND_TEAMMATE), (HL, 0.0), 11, physics="realistic")
    assert mine.to_dict()["outcome"] == one["outcome"]
    # the same kick through the batch judge: the same outcome and end
    s = scene(*KEEPER_AND_TEAMMATE)
    err = [math.radians(mine.kick_error_deg)]
    batch = simulate_shots(s.possessor_xy, [HL, 0.0], s.opponent_xy, s.field, s.speeds, err, physics="realistic",
                           teammates=s.team_xy[1:])  # fmt: skip
    assert batch.time[0] == pytest.approx(one["time"])


def test_a_keeper_on_the_line_saves_the_shot(client: TestClient) -> None:
    body = shoot(client, scene_dict(*KEEPER_AND_TEAMMATE), seed=0, kick_sigma_deg=0.0)
    assert body["outcome"] == "intercepted" and body["interceptor"] == 1
    keeper = next(r for r in body["runs"] if r["id"] == 1)
    assert keeper["reach_time"] == pytest.approx(body["time"])


def test_a_pass_is_answered_as_before(client: TestClient) -> None:
    sc = scene_dict(*OPEN_GOAL)
    plain = client.post("/api/simulate", json={"scenario": sc, "receiver": 2, "seed": 4}).json()
    named = client.post(
        "/api/simulate", json={"scenario": sc, "receiver": 2, "seed": 4, "action": "pass"}
    ).json()
    assert plain == named
    assert "action" not in plain and "path" not in plain and "aim" not in plain


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ({"action": "shot", "receiver": 2}, "receiver"),
        ({"action": "pass"}, "receiver"),
        ({"action": "lob", "receiver": 2}, "action"),
        ({"action": 1, "receiver": 2}, "action"),
        ({"action": "shot", "kick_speed": 3.0}, "kick_speed"),
        ({"receiver": 2, "kick_speed": 3.0}, "kick_speed"),
        ({"action": "shot", "pass_point": [HL]}, "pass_point"),
        ({"action": "chip", "receiver": 2}, "action"),  # the paper's physics: no chip
        ({"action": "chip", "receiver": 2, "physics": "realistic", "kick_speed": 5.6}, "kick_speed"),
        ({"action": "chip", "receiver": 2, "physics": "realistic", "kick_speed": 0.0}, "kick_speed"),
        ({"action": "chip", "receiver": 2, "physics": "realistic", "kick_speed": "fast"}, "kick_speed"),
    ],
)
def test_a_bad_request_is_a_422_naming_the_field(
    client: TestClient, extra: dict[str, Any], field: str
) -> None:
    r = client.post("/api/simulate", json={"scenario": scene_dict(*OPEN_GOAL), **extra})
    assert r.status_code == 422, r.text
    assert r.json()["detail"].split(":")[0].split(".")[0] == field
    assert r.json()["field"].split(".")[0] == field


def test_a_chip_under_the_papers_physics_says_it_has_none(client: TestClient) -> None:
    r = client.post(
        "/api/simulate", json={"scenario": scene_dict(*OPEN_GOAL), "action": "chip", "receiver": 2}
    )
    assert "paper's physics has no chip" in r.json()["detail"]


# ---------------------------------------------------------------- chips


def chip_request(seed: int, **extra: Any) -> dict[str, Any]:
    ask = {
        "scenario": scene_dict(*CHIP),
        "receiver": 2,
        "pass_point": [1.0, 0.0],
        "seed": seed,
        "physics": "realistic",
    }
    return {**ask, **extra}


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_a_chip_over_a_standing_opponent_completes_where_the_flat_pass_is_intercepted(
    client: TestClient, seed: int
) -> None:
    flat = client.post("/api/simulate", json=chip_request(seed)).json()
    assert flat["outcome"] == "intercepted" and flat["interceptor"] == 1
    r = client.post("/api/simulate", json=chip_request(seed, action="chip"))
    assert r.status_code == 200, r.text
    chip = r.json()
    assert chip["outcome"] == "completed" and chip["action"] == "chip" and chip["receiver"] == 2
    assert chip["kick_error_deg"] == pytest.approx(flat["kick_error_deg"])  # the same draw of the seed
    assert client.post("/api/simulate", json=chip_request(seed, action="chip")).json() == chip
    # the planner's chip speed when none is given; the playback's motion is the chip's own
    assert chip["kick_speed"] == pytest.approx(chip_speed(np.array([4.0]), RealisticPhysics())[0])
    assert chip["stop_time"] > chip["time"] and chip["delays"] == {"team": 0.05, "opponents": 0.2}
    path = np.array(chip["path"])
    assert path.shape[1] == 4 and path[0].tolist() == [0.0, -3.0, 0.0, 0.0]
    assert np.all(np.diff(path[:, 0]) > 0) and path[-1, 0] == pytest.approx(chip["time"])
    assert path[-1, 1:3] == pytest.approx(chip["point"], abs=1e-9)  # the flight ends where the judge says
    over = path[np.argmin(np.abs(path[:, 1] + 2.4)), 3]
    assert over > chip["low_height"] == 0.15  # over the opponent 0.6 m in front
    assert {(r["side"], r["id"]) for r in chip["runs"]} == {("team", 2), ("opponents", 1)}


def test_a_chip_at_a_given_speed_is_the_chip_judges(client: TestClient) -> None:
    chip = client.post("/api/simulate", json=chip_request(5, action="chip", kick_speed=3.0)).json()
    s = scene(*CHIP)
    err = [math.radians(chip["kick_error_deg"])]
    batch = simulate_chips(s.possessor_xy, [1.0, 0.0], 3.0, [1.0, 0.0], s.opponent_xy, s.field, err)
    assert chip["outcome"] == OUTCOME_NAMES[int(batch.outcome[0])]
    assert chip["time"] == pytest.approx(float(batch.time[0]))
    assert chip["kick_speed"] == 3.0


def test_a_chip_to_no_teammate_is_a_422(client: TestClient) -> None:
    r = client.post("/api/simulate", json=chip_request(0, action="chip", receiver=9))
    assert r.status_code == 422 and r.json()["detail"].startswith("receiver: 9")
