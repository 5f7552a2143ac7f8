"""The page's "send to best DEST" plays the plan's best action: a shot at goal, a chip in the air.

Debian's chromium through Playwright (``tests/pagekit.py``); skipped when those are missing.
"""

from __future__ import annotations

from typing import Any

import pagekit
from action_scenes import OPEN_GOAL, scene_dict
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
