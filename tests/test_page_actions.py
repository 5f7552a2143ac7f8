"""The scene page's shots and chips: ``POST /api/plan`` with ``shots``/``chips`` and the page's drawing.

The API cases use FastAPI's test client; the page cases run the real app in a thread and Debian's
chromium through Playwright (``tests/pagekit.py``), skipped when those are missing.
"""

from __future__ import annotations

import json
from typing import Any

import pytest
from fastapi.testclient import TestClient

import fuzzypass
import pagekit
from action_scenes import CHIP, HL, OPEN_GOAL, scene_dict
from fuzzypass.web.app import create_app
from pagekit import Page, wait_for


def open_goal() -> dict[str, Any]:
    """The holder 2 m in front of an open goal; teammates and opponents far away (tests/test_shots.py)."""
    return scene_dict(*OPEN_GOAL)


def acceptance() -> dict[str, Any]:
    """The chips' acceptance scene (tests/test_chips.py): an opponent 0.6 m in front on the line to the receiver."""
    return scene_dict(*CHIP)


@pytest.fixture()
def client() -> TestClient:
    return TestClient(create_app())


def test_shots_give_a_shot_before_an_open_goal(client: TestClient) -> None:
    r = client.post("/api/plan", json={"scenario": open_goal(), "shots": True})
    assert r.status_code == 200, r.text
    body = r.json()
    shots = [o for o in body["options"] if o["action"] == "shot"]
    assert len(shots) == 1
    shot = shots[0]
    assert shot["receiver"] is None and shot["pass_point"] == pytest.approx([HL, 0.0])
    assert shot["length"] == pytest.approx(2.0) and shot["open_angle"] > 0
    assert body["best"]["action"] == "shot"
    expect = fuzzypass.plan(fuzzypass.Scenario.from_json(json.dumps(open_goal())), shots=True).to_dict()
    assert body["best"]["grade"] == pytest.approx(expect["best"]["grade"])


def test_shots_and_chips_go_with_the_rivals_choices(client: TestClient) -> None:
    ask = {"scenario": open_goal(), "shots": True, "chips": True, "physics": "realistic", "peers": True}
    r = client.post("/api/plan", json=ask)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["best"]["action"] == "shot" and "peers" in body


def test_without_shots_the_plan_is_unchanged(client: TestClient) -> None:
    body = client.post("/api/plan", json={"scenario": open_goal()}).json()
    assert all("action" not in o for o in body["options"])
    assert body["best"]["receiver"] is not None


def test_chips_under_realistic_physics_chip_the_acceptance_scene(client: TestClient) -> None:
    ask = {"scenario": acceptance(), "chips": True, "physics": "realistic", "dynamic": False}
    r = client.post("/api/plan", json=ask)
    assert r.status_code == 200, r.text
    body = r.json()
    assert [o["action"] for o in body["options"]] == ["chip", "pass"]
    best = body["best"]
    assert best["action"] == "chip" and best["receiver"] == 2
    assert 0 < best["kick_speed"] <= 5.5 and best["angle"] == pytest.approx(45.0)
    assert 0 < best["landing"] <= 4.0


def test_chips_under_the_papers_physics_add_nothing(client: TestClient) -> None:
    ask = {"scenario": acceptance(), "chips": True, "physics": "paper", "dynamic": False}
    body = client.post("/api/plan", json=ask).json()
    assert [o["action"] for o in body["options"]] == ["pass"]


@pytest.mark.parametrize("field", ["shots", "chips"])
@pytest.mark.parametrize("value", ["yes", 1, "true", None, [True]])
def test_a_non_boolean_is_a_422_naming_the_field(client: TestClient, field: str, value: Any) -> None:
    r = client.post("/api/plan", json={"scenario": open_goal(), field: value})
    assert r.status_code == 422
    assert field in r.text


# ---------------------------------------------------------------- the page (Playwright)


def _page_fixtures() -> None:
    pagekit.require_browser()


@pytest.fixture(scope="module")
def browser() -> Any:
    _page_fixtures()
    yield from pagekit.launch_browser()


@pytest.fixture(scope="module")
def server() -> Any:
    _page_fixtures()
    with pagekit.Server() as s:
        yield s


@pytest.fixture
def page(browser: Any, server: Any) -> Any:
    p = Page(browser, server)
    yield p
    p.context.close()


def test_ticking_shots_shows_and_draws_the_shot(page: Page) -> None:
    pg = page.open(open_goal())
    assert not page.errors
    assert pg.locator("#pass-table tbody tr[data-action='shot']").count() == 0
    assert pg.locator("[data-testid='shot-aim']").count() == 0
    pg.check("#shots")
    wait_for(pg, "document.querySelector(\"#pass-table tbody tr[data-action='shot']\") !== null")
    page.wait_plan_current()
    row = pg.locator("#pass-table tbody tr[data-action='shot']")
    assert row.count() == 1
    assert "shot" in row.inner_text() and "goal" in row.inner_text()
    assert "best" in row.get_attribute("class")  # the best action
    aim = pg.locator("#field [data-action='shot'] [data-testid='shot-aim']")
    assert aim.count() == 1
    line = pg.locator("#field line.shot-line")
    assert float(line.get_attribute("x2")) == pytest.approx(HL)
    assert float(line.get_attribute("y2")) == pytest.approx(0.0, abs=1e-9)
    assert pg.locator("#field line.shot-open").count() == 1
    assert "shot on goal" in pg.inner_text("#best-pass")
    pg.uncheck("#shots")
    wait_for(pg, "document.querySelector(\"[data-testid='shot-aim']\") === null")
    assert not page.errors


def test_ticking_chips_draws_the_chip_dashed_to_its_landing(page: Page) -> None:
    s = acceptance()
    s["physics"] = {"model": "realistic"}
    pg = page.open(s)
    pg.uncheck("#dynamic")
    page.wait_plan_current()
    pg.check("#chips")
    wait_for(pg, "document.querySelector(\"#pass-table tbody tr[data-action='chip']\") !== null")
    page.wait_plan_current()
    row = pg.locator("#pass-table tbody tr[data-action='chip']")
    assert row.count() == 1 and "chip" in row.inner_text()
    air = pg.locator("#field g[data-action='chip'] line.chip-air")
    assert air.count() == 1 and air.get_attribute("stroke-dasharray")
    assert pg.locator("#field g[data-action='chip'] line.chip-ground").count() == 1
    assert pg.locator("[data-testid='chip-landing']").count() == 1
    assert not page.errors
