"""Four small faults of the page, each checked in Debian's chromium (``tests/pagekit.py``).

1. A physics parameter the server refuses: Best Pass's "best player" line says no raw server
   detail (the note beside Best Pass says what to fix, by the parameter's label).
2. A server that does not answer (Playwright aborts the plan or the simulate request): the send
   buttons say so, not "Calculate first", and nothing is left waiting.
3. An intercepted pass's trails and red cross go with its outcome line when the scene changes.
4. In a replay the plan timing line keeps no figure of the sandbox's last plan.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import pagekit
from pagekit import Page, Server, require_browser, wait_for

require_browser()

# the shared fixtures (tests/pagekit.py): chromium and the real app per module, a page per test
browser = pagekit.browser
server = pagekit.server
page = pagekit.page

OUTCOME = "document.querySelector('#outcome')"
ENDED = ("completed", "intercepted", "out", "stopped", "blocked", "illegal")


def seeded(server: Server, seed: int) -> dict[str, Any]:
    """The server's seeded random scene on the paper's field."""
    return dict(server.post("/api/random", {"seed": seed, "preset": "paper"})["scenario"])


def text(pg: Any, selector: str) -> str:
    return str(pg.eval_on_selector(selector, "e => e.textContent"))


def trail_marks(pg: Any) -> dict[str, int]:
    """What the field's trails layer draws: the ball's trail, the runners' trails, the red cross."""
    return {
        "ball": pg.locator("#layer-trails .ball-trail").count(),
        "runs": pg.locator("#layer-trails .run-trail").count(),
        "cross": pg.locator("#layer-trails .trail-cross").count(),
    }


def wait_outcome_ended(pg: Any) -> None:
    wait_for(pg, f"{list(ENDED)!r}.includes({OUTCOME}.dataset.outcome)", timeout=30000)


# ---------------------------------------------------------------- 1: the raw refusal in Best Pass


def test_refused_physics_leaves_no_raw_server_detail_in_best_player(page: Page, server: Server) -> None:
    pg = page.open(seeded(server, 5))
    pg.select_option("#physics", "realistic")
    page.wait_plan_current()
    pg.click("#physics-params summary")
    pg.get_by_label("robot top speed", exact=True).fill("0")
    pg.keyboard.press("Tab")  # the change leaves the box: the server refuses the physics
    wait_for(pg, "document.querySelector(\"[data-testid='param-error-robot.v_max']\").textContent !== ''")
    page.idle()
    player = text(pg, "#best-player")
    assert "physics." not in player and "must be positive" not in player, player
    assert player == "—", player
    # the clear note beside Best Pass says what to fix, by the box's label
    note = text(pg, "#best-stale")
    assert "robot top speed" in note and "fix" in note and "physics.robot" not in note, note
    assert [e for e in page.errors if "status of 422" not in e] == []


# ---------------------------------------------------------------- 2: a server that does not answer


def moved_mover(pg: Any, page: Page, scene: dict[str, Any]) -> None:
    """Move a teammate who is neither the possessor nor the Destination one step (by keyboard)."""
    dest = int(pg.input_value("#destination"))
    mover = next(p["id"] for p in scene["team"] if p["id"] not in (scene["possessor"], dest))
    pg.focus(f"#robot-me-{mover}")
    pg.keyboard.press("ArrowUp")


def test_send_best_with_the_plan_unanswered_says_the_server_did_not_answer(
    page: Page, server: Server
) -> None:
    scene = seeded(server, 5)
    pg = page.open(scene)
    page.wait_plan_current()
    pg.route("**/api/plan", lambda route: route.abort())  # the plan request fails on the network
    moved_mover(pg, page, scene)  # the plan shown is no longer this scene's
    page.idle()
    assert not pg.evaluate("window.fuzzypassPage.planCurrent()")
    pg.evaluate(f"delete {OUTCOME}.dataset.outcome")
    pg.click("#send-best")
    wait_for(pg, f"{OUTCOME}.textContent !== ''", timeout=20000)
    page.idle()  # nothing is left waiting: the page goes idle
    said = text(pg, "#outcome")
    assert "Calculate first" not in said, said
    assert "not answering" in said and "nothing was sent" in said, said
    assert pg.get_attribute("#outcome", "data-outcome") == "offline"
    assert pg.evaluate("window.fuzzypassPage.simulation()") is None
    assert not pg.is_disabled("#send-best") and not pg.is_disabled("#send-dest")
    assert "not answering" in text(pg, "#status")
    # the server answers again: a send goes through
    pg.unroute("**/api/plan")
    pg.evaluate(f"delete {OUTCOME}.dataset.outcome")
    pg.click("#send-best")
    wait_outcome_ended(pg)
    assert pg.evaluate("window.fuzzypassPage.simulation()") is not None
    assert [e for e in page.errors if "ERR_FAILED" not in e] == []


def test_send_dest_with_the_simulation_unanswered_says_the_server_did_not_answer(
    page: Page, server: Server
) -> None:
    pg = page.open(seeded(server, 5))
    page.wait_plan_current()
    pg.route("**/api/simulate", lambda route: route.abort())
    for button in ("#send-dest", "#send-best"):
        pg.evaluate(f"{OUTCOME}.textContent = ''; delete {OUTCOME}.dataset.outcome")
        pg.click(button)
        wait_for(pg, f"{OUTCOME}.textContent !== ''", timeout=20000)
        page.idle()
        said = text(pg, "#outcome")
        assert "Calculate first" not in said and "not answering" in said, (button, said)
        assert "nothing was sent" in said, (button, said)
        assert pg.get_attribute("#outcome", "data-outcome") == "offline", button
        assert not pg.is_disabled(button), button
        assert pg.evaluate("window.fuzzypassPage.simulation()") is None
    assert [e for e in page.errors if "ERR_FAILED" not in e] == []


# ---------------------------------------------------------------- 3: an intercepted pass's marks


@pytest.fixture(scope="module")
def intercepted(server: Server) -> tuple[dict[str, Any], int]:
    """A seeded scene and a receiver whose planned pass, kicked with seed 1, is intercepted."""
    for seed in range(1, 30):
        scene = seeded(server, seed)
        for option in server.post("/api/plan", {"scenario": scene})["options"]:
            ask = {
                "scenario": scene,
                "receiver": option["receiver"],
                "pass_point": option["pass_point"],
                "seed": 1,
            }
            if server.post("/api/simulate", ask)["outcome"] == "intercepted":
                return scene, int(option["receiver"])
    raise AssertionError("no intercepted pass in 29 scenes")


def play_intercepted(page: Page, scene: dict[str, Any], receiver: int) -> Any:
    """The page with the intercepted pass played: its outcome said, its trails drawn."""
    pg = page.open(scene)
    pg.select_option("#destination", str(receiver))
    page.wait_plan_current()
    pg.click(".sim-options summary")
    pg.fill("#sim-seed", "1")
    pg.select_option("#anim-speed", "2")
    pg.click("#send-dest")
    wait_outcome_ended(pg)
    page.idle()
    assert pg.get_attribute("#outcome", "data-outcome") == "intercepted"
    marks = trail_marks(pg)
    assert marks["ball"] == 1 and marks["cross"] == 1, marks
    return pg


@pytest.mark.parametrize("how", ["keyboard", "drag", "slider"])
def test_a_scene_change_after_an_intercepted_pass_clears_its_trails_and_cross(
    page: Page, intercepted: tuple[dict[str, Any], int], how: str
) -> None:
    scene, receiver = intercepted
    pg = play_intercepted(page, scene, receiver)
    mover = next(p["id"] for p in scene["team"] if p["id"] not in (scene["possessor"], receiver))
    if how == "keyboard":
        pg.focus(f"#robot-me-{mover}")
        pg.keyboard.press("ArrowUp")
    elif how == "drag":
        box = pg.locator(f"#robot-me-{mover}").bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        pg.mouse.move(x, y)
        pg.mouse.down()
        pg.mouse.move(x + 30, y + 20, steps=4)
        pg.mouse.up()
    else:
        pg.click(f"#robot-me-{mover}")  # selected: the sliders move it
        x = next(p["x"] for p in scene["team"] if p["id"] == mover)
        pg.locator("#slider-x").fill(str(round(x + 0.3, 3)))
    page.idle()
    wait_for(pg, f"{OUTCOME}.textContent === ''", timeout=5000)
    pg.evaluate("new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))")
    moved = next(p for p in page.scene()["team"] if p["id"] == mover)
    was = next(p for p in scene["team"] if p["id"] == mover)
    assert (moved["x"], moved["y"]) != (was["x"], was["y"]), how
    assert trail_marks(pg) == {"ball": 0, "runs": 0, "cross": 0}
    assert page.errors == []


# ---------------------------------------------------------------- 4: the timing line in a replay


@pytest.fixture(scope="module")
def game_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A written 5 v 5 game of 12 s."""
    from fuzzypass.world.sources.ssl_game import write_game_log

    log = tmp_path_factory.mktemp("warts") / "game.log"
    write_game_log(str(log), 12.0, players=5, cameras=2, hz=30, seed=2)
    return log


def test_replay_keeps_no_timing_figure_of_the_sandbox(page: Page, server: Server, game_log: Path) -> None:
    pg = page.open(seeded(server, 5))
    page.wait_plan_current()
    assert "ms" in text(pg, "#timing")  # the sandbox's plan timed
    pg.get_by_label("Open log").set_input_files(str(game_log))
    wait_for(
        pg,
        "n => { const g = window.fuzzypassPage.games(); return g.mode === 'replay' && g.frame !== null"
        " && document.getElementById('games-mode').textContent === 'Replay: ' + n; }",
        arg=game_log.name,
    )
    page.idle()
    modes = set()
    for t in ("0.5", "6", "11"):
        pg.fill("#replay-jump", t)
        pg.click("#replay-go")
        wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 0.05", arg=float(t))
        page.idle()
        mode = pg.evaluate("document.body.dataset.mode")
        modes.add(mode)
        if mode == "replay":
            assert text(pg, "#timing") == "", t
        else:  # a frame with a scene became the scene: the timing speaks of its own plan
            page.wait_plan_current()
            assert "ms" in text(pg, "#timing"), t
    assert "scene" in modes, modes
    # from a scene of the replay back to playing it: no figure of that scene's plan stays
    pg.fill("#replay-jump", "6")
    pg.click("#replay-go")
    wait_for(pg, "document.body.dataset.mode === 'scene'")
    page.wait_plan_current()
    assert "ms" in text(pg, "#timing")
    pg.click("#replay-play")
    wait_for(pg, "document.body.dataset.mode === 'replay'")
    assert text(pg, "#timing") == ""
    wait_for(pg, "window.fuzzypassPage.games().frame.t > 7")  # frames go by: none writes a figure
    assert pg.evaluate("document.body.dataset.mode") == "replay"
    assert text(pg, "#timing") == ""
    pg.click("#replay-play")
    assert page.errors == []
