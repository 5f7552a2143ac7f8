"""One scene at a time (issue 29): the page's modes, in Debian's chromium.

The page is in exactly one mode (``data-mode`` on ``<body>``, a line in the header): ``sandbox``
(a scene of the user's own), ``replay`` and ``live`` (the field shows a game's frame: no editable
scene), or ``scene`` (a frame paused out of a game became the scene, its origin named). In every
mode and at every switch between them, no panel shows a scene other than the field's: each shows
the field's scene, or says it has none and is disabled (:func:`check_one_scene`).

The servers are real ``fuzzypass serve`` processes: ``serve --log FILE`` (a written 11 v 11 log;
the page opens in its replay) and ``serve --live`` fed over loopback UDP by
:class:`~loopback.LoopbackSender` (the page opens in the live game).
"""

from __future__ import annotations

import socket
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

import pagekit
from loopback import LoopbackSender
from pagekit import Page, ServerProcess, require_browser, wait_for

require_browser()

browser = pagekit.browser

#: What every panel shows, read from the DOM in one step (the field's robots, possessor and best
#: pass; each panel's robots, choosers, controls and notes).
READ = """() => {
  const ids = (sel) => [...document.querySelectorAll(sel)].map((e) => e.id).sort();
  const off = (id) => { const e = document.getElementById(id); return !e || e.matches(':disabled'); };
  const note = (tid) => { const e = document.querySelector(`[data-testid='${tid}']`); return e && !e.hidden ? e.textContent : ''; };
  const psRows = (t) => [...document.querySelectorAll(`#${t} tbody tr`)].map((tr) => ({
    id: Number(tr.querySelector('th').textContent),
    x: Number(tr.querySelector("input[data-axis='x']").value), y: Number(tr.querySelector("input[data-axis='y']").value) }));
  const best = document.querySelector('#field .pass-line.best');
  return {
    mode: document.body.dataset.mode || null,
    line: (document.getElementById('mode-line') || {}).textContent || '',
    fieldRobots: ids('#field .robot'),
    bestDrawn: best ? Number(best.dataset.receiver) : null,
    ps: { me: psRows('ps-me'), rival: psRows('ps-rival'), set: off('set'), note: note('ps-no-scene') },
    possessor: { value: document.getElementById('possessor').value, off: off('possessor'),
                 options: [...document.getElementById('possessor').options].map((o) => o.value) },
    destination: { value: document.getElementById('destination').value, off: off('destination') },
    players: document.getElementById('players').value,
    send: { best: off('send-best'), dest: off('send-dest'), calculate: off('calculate') },
    passNote: note('pass-no-scene'),
    timing: document.getElementById('timing').textContent,
    rvNote: note('rv-no-scene'),
    rvShown: !!document.getElementById('rv-rules').offsetParent,
    bestPlayer: document.getElementById('best-player').textContent,
    download: off('scene-download'),
  };
}"""


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def game_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A written 11 v 11 game (the referee starts it after its first seconds)."""
    from fuzzypass.world.sources.ssl_game import write_game_log

    log = tmp_path_factory.mktemp("modes") / "game.log"
    write_game_log(str(log), 20.0, players=11, cameras=2, hz=30, seed=3)
    return log


@pytest.fixture(scope="module")
def replay_server(game_log: Path) -> Iterator[ServerProcess]:
    """``fuzzypass serve --log game.log``."""
    s = ServerProcess("--log", str(game_log))
    s.start()
    try:
        yield s
    finally:
        s.stop()


@pytest.fixture(scope="module")
def live_server() -> Iterator[ServerProcess]:
    """``fuzzypass serve --live --team yellow`` on two loopback ports, fed a 6 v 6 game at 60 Hz."""
    vision, referee = free_udp_port(), free_udp_port()
    s = ServerProcess(
        "--live", "--team", "yellow", "--field", "ssl-a",
        "--vision", f"127.0.0.1:{vision}", "--referee", f"127.0.0.1:{referee}",
    )  # fmt: skip
    s.start()
    try:
        with LoopbackSender(vision, referee, seconds=600.0):
            yield s
    finally:
        s.stop()


@pytest.fixture
def replay_page(browser: Any, replay_server: ServerProcess) -> Iterator[Page]:
    p = Page(browser, replay_server)
    yield p
    p.context.close()


def read(page: Page) -> dict[str, Any]:
    return page.page.evaluate(READ)


def check_one_scene(page: Page, mode: str) -> dict[str, Any]:
    """No panel shows a scene other than the field's, in ``mode``; what the panels showed."""
    v = read(page)
    assert v["mode"] == mode, v
    assert v["line"].startswith("Mode: "), v["line"]
    if mode in ("replay", "live"):
        # no editable scene: every panel that works on one says so and is disabled
        assert v["ps"]["me"] == v["ps"]["rival"] == [] and v["ps"]["set"], v["ps"]
        assert v["ps"]["note"].startswith("No scene here"), v["ps"]
        assert v["possessor"]["off"] and v["destination"]["off"], v
        assert v["possessor"]["options"] == [""], v["possessor"]
        assert v["send"] == {"best": True, "dest": True, "calculate": True}, v["send"]
        assert v["passNote"].startswith("No scene here") and v["rvNote"].startswith("No scene here"), v
        assert not v["rvShown"] and v["download"], v
        assert v["timing"] == "", v["timing"]  # no plan of the page's own: no sandbox figure left
        # Random Positioning shows the game's field: its players per side
        count = max(
            sum(r.startswith("robot-me-") for r in v["fieldRobots"]),
            sum(r.startswith("robot-rival-") for r in v["fieldRobots"]),
        )
        assert v["players"] == str(count), (v["players"], count)
        return v
    # an editable scene: every panel shows the field's, and works
    scene = page.scene()
    want = sorted(
        [f"robot-me-{p['id']}" for p in scene["team"]]
        + [f"robot-rival-{p['id']}" for p in scene["opponents"]]
    )
    assert v["fieldRobots"] == want, (v["fieldRobots"], want)
    for side, key in (("team", "me"), ("opponents", "rival")):
        got = sorted((r["id"], round(r["x"], 3), round(r["y"], 3)) for r in v["ps"][key])
        assert got == sorted((p["id"], round(p["x"], 3), round(p["y"], 3)) for p in scene[side]), key
    assert v["possessor"]["value"] == str(scene["possessor"]) and not v["possessor"]["off"], v["possessor"]
    assert v["possessor"]["options"] == [str(p["id"]) for p in scene["team"]]
    assert v["players"] == str(max(len(scene["team"]), len(scene["opponents"]))), v["players"]
    assert not any(v["send"].values()) and not v["ps"]["set"] and not v["download"], v
    assert v["passNote"] == v["ps"]["note"] == v["rvNote"] == "", v
    return v


def draw_scene(page: Page) -> None:
    """Random Positioning, and wait until its scene is installed and planned."""
    v0 = page.page.evaluate("window.fuzzypassPage.version()")
    page.page.click("#random-positioning")
    wait_for(page.page, "v => window.fuzzypassPage.version() > v", arg=v0)
    page.wait_plan_current()


def jump(pg: Any, t: float) -> None:
    pg.fill("#replay-jump", repr(t))
    pg.click("#replay-go")
    wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 0.05", arg=t)


def first_frame_with(server: ServerProcess, scenario: bool) -> float:
    """The first time of the log (a quarter second apart) whose frame has a scene (or has none)."""
    for i in range(80):
        f = server.get(f"/api/replay/frame?t={i / 4}")
        if (f["scenario"] is not None) == scenario:
            return float(f["t"])
    raise AssertionError("no such frame in the log")


# ---------------------------------------------------------------- the problems


def test_problem_1_replay_shows_one_scene_and_serve_log_opens_in_it(
    replay_page: Page, replay_server: ServerProcess
) -> None:
    page = replay_page
    # a page with a 5 v 5 scene of its own: the log named on the command line (11 v 11) is on
    # the field at once, no button to press, and no panel keeps the 5 v 5 scene
    five = replay_server.post("/api/random", {"preset": "paper", "players": 5, "seed": 1})["scenario"]
    pg = page.open(five)  # the page is ready once the log's first frame is in
    assert page.games()["mode"] == "replay" and page.games()["frame"] is not None, page.games()
    assert pg.inner_text("#games-mode") == "Replay: game.log"
    assert replay_server.get("/api/games")["opens"] == "replay"
    t0 = page.games()["frame"]["t"]
    frame0 = replay_server.get(f"/api/replay/frame?t={t0!r}")
    mode = "replay" if frame0["scenario"] is None else "scene"
    check_one_scene(page, mode)
    # a frame with nothing to edit: "send to best" cannot claim to send, nothing is locked
    jump(pg, first_frame_with(replay_server, scenario=False))
    v = check_one_scene(page, "replay")
    assert pg.is_disabled("#send-best")
    pg.click("#send-best", force=True)  # a disabled button does nothing, whatever is pressed
    assert "sending" not in pg.inner_text("#outcome") + pg.inner_text("#status")
    assert not pg.evaluate("document.body.classList.contains('animating')")
    # Best Pass shows the frame's: here it has none, and says why
    shown = replay_server.get(f"/api/replay/frame?t={page.games()['frame']['t']!r}")
    assert v["bestPlayer"] == f"no decision: {shown['decision']['reason']}", v["bestPlayer"]
    # the moment a frame has a scene it is the scene, and every panel shows it
    jump(pg, first_frame_with(replay_server, scenario=True))
    page.wait_plan_current()
    v = check_one_scene(page, "scene")
    assert "scene from replay game.log at 0:" in v["line"], v["line"]
    assert "it is the scene now" in pg.inner_text("#games-message")
    assert pg.inner_text("#games-stats").startswith("me = yellow · ")  # the paused frame's status stays
    assert len(page.scene()["team"]) == 11
    assert page.errors == []


def open_replay(page: Page) -> Any:
    """The page in the replay of the served log, its first frame in (the button pressed if need be)."""
    pg = page.open()
    if page.games()["mode"] != "replay":
        pg.click("#games-served")
    wait_for(
        pg, "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null"
    )
    return pg


def test_problem_5_replay_says_which_colour_me_is(replay_page: Page, replay_server: ServerProcess) -> None:
    pg = open_replay(replay_page)
    # the field's legend and the status line say the same
    assert pg.inner_text("header .sub").startswith("Our team (me = yellow)")
    assert "rival = blue" in pg.inner_text("header .sub")
    assert replay_server.get("/api/games")["team"]["replay"] == "yellow"  # `serve --log` without --team
    wait_for(pg, "document.getElementById('games-stats').textContent !== ''")
    assert pg.inner_text("#games-stats").startswith("me = yellow · "), pg.inner_text("#games-stats")
    # a sandbox scene of one's own has no colour
    pg.click("#random-positioning")
    wait_for(pg, "document.body.dataset.mode === 'sandbox'")
    assert pg.inner_text("header .sub").startswith("Our team (me)")
    assert replay_page.errors == []


def test_problem_13_a_moment_responds_on_its_whole_row(
    replay_page: Page, replay_server: ServerProcess
) -> None:
    pg = open_replay(replay_page)
    wait_for(pg, "window.fuzzypassPage.games().moments > 1", timeout=120000)
    moments = replay_server.get("/api/replay/moments?n=10")
    # a click at the row's far right, past its words
    row = pg.locator("#moments-list li").nth(1)
    box = row.bounding_box()
    row.click(position={"x": box["width"] - 4, "y": box["height"] / 2})
    wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 0.05", arg=moments[1]["t"])
    # by keyboard: the first row's button, Arrow Down to the third, Enter
    pg.locator("#moments-list li button").first.focus()
    pg.keyboard.press("ArrowDown")
    pg.keyboard.press("ArrowDown")
    assert pg.evaluate("document.activeElement.dataset.index") == "2"
    pg.keyboard.press("Enter")
    wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 0.05", arg=moments[2]["t"])
    assert replay_page.errors == []


# ---------------------------------------------------------------- every mode and every switch


def test_every_mode_and_switch_shows_one_scene(replay_page: Page, replay_server: ServerProcess) -> None:
    page = replay_page
    pg = page.open()
    wait_for(
        pg, "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null"
    )
    # replay -> sandbox (Stop watching keeps the editable scene; a draw is a sandbox scene)
    pg.click("#games-close")
    wait_for(pg, "window.fuzzypassPage.games().mode === null")
    draw_scene(page)
    check_one_scene(page, "sandbox")
    # sandbox -> replay (a frame with nothing to edit) -> pause into a scene -> sandbox
    pg.click("#games-served")
    wait_for(
        pg, "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null"
    )
    jump(pg, first_frame_with(replay_server, scenario=False))
    check_one_scene(page, "replay")
    jump(pg, first_frame_with(replay_server, scenario=True))
    page.wait_plan_current()
    check_one_scene(page, "scene")
    # playing is the replay again; pausing makes its frame the scene
    pg.click("#replay-play")
    wait_for(pg, "window.fuzzypassPage.games().playing && document.body.dataset.mode === 'replay'")
    check_one_scene(page, "replay")
    pg.click("#replay-play")
    wait_for(
        pg,
        "!window.fuzzypassPage.games().playing"
        " && /it is the scene now|nothing to edit/.test(document.getElementById('games-message').textContent)",
    )
    mode = page.page.evaluate("document.body.dataset.mode")
    if mode == "scene":
        page.wait_plan_current()
    check_one_scene(page, mode)
    # a drawn scene is the sandbox (the replay stops, its view stays open, the frame's status goes)
    draw_scene(page)
    check_one_scene(page, "sandbox")
    assert pg.inner_text("#games-stats") == ""
    assert "you changed the scene" in pg.inner_text("#games-message")
    # an uploaded-by-link scene is the sandbox too, and a reload opens the replay again
    pg.reload()
    pg.wait_for_selector("body[data-ready='1']")
    wait_for(
        pg, "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null"
    )
    assert pg.evaluate("document.body.dataset.mode") in ("replay", "scene")
    assert page.errors == []


def test_live_opens_in_its_mode_and_pause_makes_a_scene(browser: Any, live_server: ServerProcess) -> None:
    page = Page(browser, live_server)
    try:
        pg = page.page
        pg.goto(live_server.url + "/")
        pg.wait_for_selector("body[data-ready='1']")
        assert live_server.get("/api/games")["opens"] == "live"
        wait_for(
            pg, "window.fuzzypassPage.games().live && window.fuzzypassPage.games().drawn > 10", timeout=20000
        )
        v = check_one_scene(page, "live")
        assert v["bestPlayer"].startswith("me "), v["bestPlayer"]  # Best Pass shows the frame's plan
        assert pg.inner_text("#games-stats").startswith("me = yellow · ")
        # pause into a scene: every panel shows the paused frame
        pg.click("#live-pause")
        wait_for(pg, "document.body.dataset.mode === 'scene'", timeout=15000)
        page.wait_plan_current()
        v = check_one_scene(page, "scene")
        assert "scene from the live game (frame " in v["line"], v["line"]
        # resume: live again, nothing of the paused scene left in the panels
        pg.click("#live-pause")
        wait_for(pg, "document.body.dataset.mode === 'live'", timeout=15000)
        check_one_scene(page, "live")
        # a drawn scene: the sandbox (the game pauses)
        draw_scene(page)
        check_one_scene(page, "sandbox")
        assert page.errors == []
    finally:
        page.context.close()
