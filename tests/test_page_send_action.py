"""The page's "send to best DEST" plays the plan's best action: a shot at goal, a chip in the air.

Debian's chromium through Playwright (``tests/pagekit.py``); skipped when those are missing.
"""

from __future__ import annotations

from typing import Any

import pagekit
from action_scenes import CHIP, OPEN_GOAL, scene_dict
from pagekit import Page, require_browser, wait_for

require_browser()

browser = pagekit.browser
server = pagekit.server
page = pagekit.page

OUTCOME = "document.querySelector('#outcome').dataset.outcome"


def send(pg: Any, which: str) -> str:
    """Click a send button and wait until the kick has been played; its outcome."""
    pg.evaluate("delete document.querySelector('#outcome').dataset.outcome")
    pg.click(which)
    wait_for(pg, f"!!{OUTCOME} && {OUTCOME} !== 'running'", timeout=20000)
    return str(pg.evaluate(OUTCOME))


def test_send_to_best_shoots_at_an_open_goal_and_scores(page: Page) -> None:
    pg = page.open(scene_dict(*OPEN_GOAL))
    pg.check("#shots")
    wait_for(pg, "document.querySelector(\"#pass-table tbody tr[data-action='shot']\") !== null")
    page.wait_plan_current()
    assert pg.evaluate("window.fuzzypassPage.plan().bestAction.action") == "shot"
    before = page.scene()
    assert send(pg, "#send-best") == "goal"
    text = pg.inner_text("#outcome")
    assert text.startswith("goal: the shot crossed the goal line at (6.00, ")
    sim = pg.evaluate("window.fuzzypassPage.simulation()")
    assert sim["action"] == "shot" and sim["receiver"] is None and sim["aim"] == [6.0, 0.0]
    page.idle()
    assert page.scene() == before  # a goal moves nobody: nothing to undo
    assert pg.is_disabled("#undo-pass")
    # send to DEST stays a flat pass
    assert send(pg, "#send-dest") in {"completed", "intercepted", "out", "stopped", "blocked", "illegal"}
    assert "action" not in pg.evaluate("window.fuzzypassPage.simulation()")
    assert not page.errors


def test_send_to_best_chips_over_the_opponent_and_draws_it_in_the_air(page: Page) -> None:
    s = scene_dict(*CHIP)
    s["physics"] = {"model": "realistic"}
    pg = page.open(s)
    pg.uncheck("#dynamic")  # the static plan chips (the dynamic one may pass round the opponent)
    page.wait_plan_current()
    pg.check("#chips")
    wait_for(pg, "document.querySelector(\"#pass-table tbody tr[data-action='chip']\") !== null")
    page.wait_plan_current()
    assert pg.evaluate("window.fuzzypassPage.plan().bestAction.action") == "chip"
    pg.evaluate("delete document.querySelector('#outcome').dataset.outcome")
    pg.click("#send-best")
    # in the air: a shadow on the ground and the ball drawn bigger, dashed while above the robots
    high = (
        "(() => { const b = document.querySelector('#ball');"
        " return !!b && Number(b.dataset.height) > 0.3 && b.hasAttribute('stroke-dasharray')"
        " && document.querySelector(\"[data-testid='ball-shadow']\") !== null; })()"
    )
    wait_for(pg, high, timeout=20000)
    wait_for(pg, f"!!{OUTCOME} && {OUTCOME} !== 'running'", timeout=20000)
    assert pg.evaluate(OUTCOME) == "completed"
    assert pg.inner_text("#outcome").startswith("chip completed: me 2 received the ball at ")
    sim = pg.evaluate("window.fuzzypassPage.simulation()")
    assert sim["action"] == "chip" and len(sim["path"]) > 10
    assert pg.locator("[data-testid='ball-shadow']").count() == 0  # back on the ground
    page.idle()
    assert page.scene()["possessor"] == 2
    pg.click("#undo-pass")  # undone as a pass is
    page.idle()
    assert page.scene()["possessor"] == 1
    assert not page.errors
