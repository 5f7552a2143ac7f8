"""Every refusal clears what it makes stale (issue 29, problems 3, 8, 9, 10 and the second half of 13).

The page in Debian's chromium through Playwright against the real app in a thread
(``tests/pagekit.py``); skipped when those are missing. Each test is named after the problem it
checks: a refused physics value clears the field's pass lines and grades, Best Pass, the table and
the Rule Viewer and says what to fix, and the error line does not push the page down; every other
refused input (the kick options, the seeds, SET) is checked as it loses the focus and cleared when
mended; the focus comes back to the send button after a pass sent by keyboard; the paper's speed
boxes give way under realistic physics; an outcome line goes when the scene changes after it.
"""

from __future__ import annotations

from typing import Any

import pagekit
from pagekit import Page, Server, require_browser, wait_for

require_browser()

# the shared fixtures (tests/pagekit.py): chromium and the real app per module, a page per test
browser = pagekit.browser
server = pagekit.server
page = pagekit.page

TOP_SPEED = "robot top speed"
PARAM_ERROR = "[data-testid='param-error-robot.v_max']"


def seeded_scene(server: Server, seed: int, preset: str = "paper") -> dict[str, Any]:
    return dict(server.post("/api/random", {"seed": seed, "preset": preset})["scenario"])


def realistic(page: Page, server: Server, seed: int = 5) -> Any:
    """The page on a seeded scene under realistic physics, planned, its parameters open."""
    pg = page.open(seeded_scene(server, seed))
    pg.select_option("#physics", "realistic")
    page.wait_plan_current()
    pg.click("#physics-params summary")
    return pg


def text(pg: Any, selector: str) -> str:
    return str(pg.eval_on_selector(selector, "e => e.textContent"))


def field_marks(pg: Any) -> dict[str, int]:
    """How many pass lines and grade labels the field draws."""
    return {
        "lines": pg.locator("#layer-passes .pass-line").count(),
        "labels": pg.locator("#layer-passes text").count(),
    }


def top_of(pg: Any, selector: str) -> float:
    """An element's top on the page (not in the viewport: a scroll is no layout shift)."""
    return float(pg.eval_on_selector(selector, "e => e.getBoundingClientRect().top + window.scrollY"))


def finished(pg: Any) -> None:
    """Wait for the pass on the field to end (its outcome said)."""
    wait_for(
        pg,
        "['completed', 'intercepted', 'out', 'stopped', 'blocked', 'illegal']"
        ".includes(document.querySelector('#outcome').dataset.outcome)",
        timeout=30000,
    )


def test_problem_3_refused_physics_clears_stale_results(page: Page, server: Server) -> None:
    pg = realistic(page, server)
    before = field_marks(pg)
    assert before["lines"] > 0 and before["labels"] > 0
    assert text(pg, "#rv-grade") != ""
    field_top, app_top = top_of(pg, "#field"), top_of(pg, "#app")
    box = pg.get_by_label(TOP_SPEED, exact=True)
    box.fill("0")
    pg.keyboard.press("Tab")  # a change leaves the box: the server refuses the physics
    wait_for(pg, f"document.querySelector(\"{PARAM_ERROR}\").textContent !== ''")
    page.idle()
    pg.wait_for_timeout(400)  # nothing is left waiting: the notes hold after the page is idle
    # the field's pass lines and grades of the earlier physics are gone
    assert field_marks(pg) == {"lines": 0, "labels": 0}
    # Best Pass, the table and the Rule Viewer are empty and say what to fix, by the box's label
    for note in ("#best-stale", "#table-stale", "#rv-stale"):
        said = text(pg, note)
        assert TOP_SPEED in said and "fix" in said and "recalculating" not in said, (note, said)
    assert pg.locator("#pass-table tbody tr").count() == 0
    assert text(pg, "#rv-grade") == "" and text(pg, "#rv-subject") == ""
    assert pg.locator("#rv-inputs figure").count() == 0
    # the error line does not push the page down
    assert top_of(pg, "#field") == field_top and top_of(pg, "#app") == app_top
    assert "must be positive" in text(pg, "#status")
    # send says what to fix, not "Calculate first"
    pg.click("#send-best")
    wait_for(pg, "document.querySelector('#outcome').textContent !== ''")
    said = text(pg, "#outcome")
    assert "Calculate first" not in said and TOP_SPEED in said and "fix" in said
    assert pg.evaluate("window.fuzzypassPage.simulation()") is None  # nothing was sent
    # mended: every result is back and every note gone
    box.fill("2")
    pg.keyboard.press("Tab")
    page.wait_plan_current()
    wait_for(pg, "document.querySelector('#rv-grade').textContent !== ''")
    page.idle()
    assert field_marks(pg)["lines"] == before["lines"]
    for note in ("#best-stale", "#table-stale", "#rv-stale", PARAM_ERROR):
        assert text(pg, note) == "", note
    assert text(pg, "#outcome") == ""  # the refusal's line went with the refused scene
    assert [e for e in page.errors if "status of 422" not in e] == []


def test_problem_3_every_refused_input_is_checked_on_tab_and_cleared_when_fixed(
    page: Page, server: Server
) -> None:
    pg = page.open(seeded_scene(server, 5))
    # the scene seed
    pg.fill("#random-seed", "-3")
    pg.keyboard.press("Tab")
    assert "negative" in text(pg, "#random-seed-error")
    assert pg.get_attribute("#random-seed", "aria-invalid") == "true"
    pg.focus("#random-seed")
    pg.keyboard.press("Backspace")
    pg.keyboard.press("Backspace")
    pg.keyboard.type("3")  # mended while typing: the message goes at once
    assert text(pg, "#random-seed-error") == ""
    # a SET box
    pg.fill("#me-1-x", "abc")
    pg.keyboard.press("Tab")
    assert text(pg, "#me-1-x-error") != ""
    assert pg.get_attribute("#me-1-x", "aria-invalid") == "true"
    pg.fill("#me-1-x", "0.5")
    pg.keyboard.press("Tab")
    assert text(pg, "#me-1-x-error") == ""
    assert pg.get_attribute("#me-1-x", "aria-invalid") == "false"
    assert page.errors == []


def test_problem_8_kick_options_checked_on_tab(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, 5))
    pg.click(".sim-options summary")
    pg.fill("#kick-sigma", "abc")
    pg.keyboard.press("Tab")  # no send: the box is checked as it loses the focus
    assert "not a number" in text(pg, "#kick-sigma-error")
    assert pg.get_attribute("#kick-sigma", "aria-invalid") == "true"
    pg.fill("#sim-seed", "-4")
    pg.keyboard.press("Tab")
    assert "negative" in text(pg, "#sim-seed-error")
    # a send with both wrong says so and sends nothing
    pg.click("#send-dest")
    wait_for(pg, "document.querySelector('#outcome').textContent.includes('nothing was sent')")
    assert pg.evaluate("window.fuzzypassPage.simulation()") is None
    # mended: each message goes (on Tab, or while typing), then the line's "nothing was sent"
    pg.fill("#kick-sigma", "1.5")
    assert text(pg, "#kick-sigma-error") == ""
    pg.keyboard.press("Tab")
    assert "nothing was sent" in text(pg, "#outcome")  # the seed is still wrong
    pg.fill("#sim-seed", "4")
    pg.keyboard.press("Tab")
    assert text(pg, "#sim-seed-error") == "" and text(pg, "#outcome") == ""
    assert pg.get_attribute("#sim-seed", "aria-invalid") == "false"
    assert page.errors == []


def test_problem_9_focus_returns_to_send_after_keyboard_send(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, 5))
    pg.click(".sim-options summary")
    pg.select_option("#anim-speed", "2")
    for button in ("#send-dest", "#send-best"):
        pg.evaluate("delete document.querySelector('#outcome').dataset.outcome")
        pg.focus(button)
        pg.keyboard.press("Enter")
        finished(pg)
        page.idle()
        wait_for(pg, f"document.activeElement === document.querySelector('{button}')", timeout=5000)
        assert pg.evaluate("document.activeElement.disabled") is False
    assert page.errors == []


def test_problem_10_realistic_physics_hides_the_papers_speeds(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, 5))
    pg.click("#key summary")
    assert pg.is_visible("#speed-ball") and pg.is_visible("#speed-robot")
    assert "the ball travels at 6 m/s" in text(pg, "#key-notes [data-topic='speeds']")
    pg.select_option("#physics", "realistic")
    page.wait_plan_current()
    assert not pg.is_visible("#speed-ball") and not pg.is_visible("#speed-robot")
    note = text(pg, "[data-testid='speeds-note']")
    assert (
        pg.is_visible("[data-testid='speeds-note']")
        and "do not apply" in note
        and "robot top speed 2" in note
    )
    key = text(pg, "#key-notes [data-topic='speeds']")
    assert "travels at 6" not in key and "kick speed is chosen" in key and "6.5 m/s" in key
    # the key follows the physics parameters
    box = pg.get_by_label("robot top speed", exact=True)
    pg.click("#physics-params summary")
    box.fill("1.5")
    pg.keyboard.press("Tab")
    page.wait_plan_current()
    assert "up to 1.5 m/s" in text(pg, "#key-notes [data-topic='speeds']")
    assert "robot top speed 1.5" in text(pg, "[data-testid='speeds-note']")
    pg.select_option("#physics", "paper")
    page.wait_plan_current()
    assert pg.is_visible("#speed-ball") and not pg.is_visible("[data-testid='speeds-note']")
    assert "the ball travels at 6 m/s" in text(pg, "#key-notes [data-topic='speeds']")
    assert page.errors == []


def intercepted_pass(server: Server) -> tuple[dict[str, Any], int]:
    """A seeded scene and a receiver whose planned pass, kicked with seed 1, is intercepted."""
    for seed in range(1, 30):
        scene = seeded_scene(server, seed)
        plan = server.post("/api/plan", {"scenario": scene})
        for o in plan["options"]:
            ask = {"scenario": scene, "receiver": o["receiver"], "pass_point": o["pass_point"], "seed": 1}
            if server.post("/api/simulate", ask)["outcome"] == "intercepted":
                return scene, int(o["receiver"])
    raise AssertionError("no intercepted pass in 29 scenes")


def test_problem_13_outcome_line_cleared_when_the_scene_changes(page: Page, server: Server) -> None:
    scene, receiver = intercepted_pass(server)
    pg = page.open(scene)
    pg.select_option("#destination", str(receiver))
    page.wait_plan_current()
    pg.click(".sim-options summary")
    pg.fill("#sim-seed", "1")
    pg.select_option("#anim-speed", "2")
    pg.click("#send-dest")
    finished(pg)
    page.idle()
    assert pg.get_attribute("#outcome", "data-outcome") == "intercepted"
    assert text(pg, "#outcome").startswith("intercepted by rival")
    # a later change of the scene: the red line of the earlier one goes
    mover = next(p["id"] for p in scene["team"] if p["id"] not in (scene["possessor"], receiver))
    pg.focus(f"#robot-me-{mover}")
    pg.keyboard.press("ArrowUp")
    page.idle()
    assert text(pg, "#outcome") == ""
    assert pg.get_attribute("#outcome", "data-outcome") is None
    assert page.errors == []
