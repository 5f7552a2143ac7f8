"""Watching games on the page (issue 13): the live view, the replay view and pause-to-edit, in Debian's chromium.

The page's requests (see ``static/js/games-view.js``): ``GET /api/games``; an EventSource on
``/api/live/stream``; ``GET /api/live/frame``; ``POST /api/replay/open`` (multipart, field
``file``); ``GET /api/replay/info``, ``/api/replay/frame?t=`` (``&step=-1|1``),
``/api/replay/strip`` (polled until ``done`` is 1) and ``/api/replay/moments?n=`` (``&format=jsonl``).

The app under test is the real one: ``create_app(live=LiveFeed(...), log=...)`` on 127.0.0.1, its
live feed fed over loopback UDP by :class:`LoopbackSender` (a moving 6 v 6 game at 60 Hz) and its
served log written by :func:`~fuzzypass.world.sources.ssl_game.write_game_log`. What a test expects
(the frame at a time, the moments, the server's words) it reads from the server over HTTP.
Speeds (frames/s, seek times, the replay rate) are printed; only loose bounds are asserted.
"""

from __future__ import annotations

import json
import re
import sys
import time
import urllib.error
import urllib.parse
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pagekit
from loopback import LoopbackSender
from pagekit import Page, ServerProcess, chromium, require_browser, wait_for
from pagekit import Server as _ThreadServer

require_browser()

from fuzzypass.judge_rules import OUTCOME_NAMES  # noqa: E402
from fuzzypass.web.app import create_app  # noqa: E402

# ---------------------------------------------------------------- server, browser, page

# the shared fixtures (tests/pagekit.py): chromium per module, a page per test (of the server below)
browser = pagekit.browser
page = pagekit.page


class Server(_ThreadServer):
    """An app on 127.0.0.1 in a background thread; its event streams get 2 s to close when it stops."""

    def __init__(self, app: Any) -> None:
        super().__init__(app, graceful=2)


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Two written games: the one the server is started with, and one the page uploads (36 s: STOP at 30)."""
    from fuzzypass.world.sources.ssl_game import write_game_log

    d = tmp_path_factory.mktemp("games")
    served, game = d / "served.log", d / "game.log"
    write_game_log(str(served), 20.0, players=5, cameras=2, hz=30, seed=1)
    write_game_log(str(game), 36.0, players=5, cameras=2, hz=30, seed=2)
    return {"served": served, "game": game}


def live_feed() -> tuple[Any, tuple[int, int]]:
    """The server's live feed on two free loopback ports (we play yellow, SSL division A): it and its ports."""
    from fuzzypass.decisions import Decider
    from fuzzypass.web.live_feed import LiveFeed
    from fuzzypass.world.live import WorldModel
    from fuzzypass.world.sources.udp import Address

    streams = {"vision": Address("127.0.0.1", 0), "referee": Address("127.0.0.1", 0)}
    feed = LiveFeed(streams, Decider(WorldModel(team="yellow", preset="ssl-a")))
    return feed, (feed.receiver.bound("vision").port, feed.receiver.bound("referee").port)


@pytest.fixture(scope="module")
def server(logs: dict[str, Path]) -> Iterator[Server]:
    """The real app: a live feed fed over loopback UDP by :class:`LoopbackSender`, and a served log."""
    feed, ports = live_feed()
    s = Server(create_app(live=feed, log=str(logs["served"])))
    s.start()
    try:
        with LoopbackSender(*ports, seconds=600.0):
            yield s
    finally:
        s.stop()


def robot_positions(pg: Any) -> dict[str, tuple[float, float]]:
    """Where each robot is drawn (its transform's translation, field metres with y down)."""
    return {
        k: (float(v[0]), float(v[1]))
        for k, v in pg.evaluate(
            """() => Object.fromEntries([...document.querySelectorAll('#field .robot')].map(g =>
                 [g.id, (g.getAttribute('transform') || '').match(/translate\\(([^ ]+) ([^)]+)\\)/).slice(1, 3)]))"""
        ).items()
    }


def best_drawn(pg: Any) -> int | None:
    r = pg.evaluate(
        "(() => { const l = document.querySelector('#field .pass-line.best'); return l ? Number(l.dataset.receiver) : null; })()"
    )
    return None if r is None else int(r)


def same_robots(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Two scenes with the same robots at the same places (to a millimetre)."""
    for side in ("team", "opponents"):
        pa = sorted((p["id"], round(p["x"], 3), round(p["y"], 3)) for p in a[side])
        pb = sorted((p["id"], round(p["x"], 3), round(p["y"], 3)) for p in b[side])
        if pa != pb:
            return False
    return True


def start_live(page: Page) -> Any:
    pg = page.open()
    pg.wait_for_selector("#games-live:not([hidden])")
    pg.click("#games-live")
    wait_for(pg, "window.fuzzypassPage.games().drawn > 10", timeout=15000)
    return pg


# ---------------------------------------------------------------- live


def test_the_games_bar_offers_what_the_server_has(page: Page, server: Server) -> None:
    pg = page.open()
    pg.wait_for_selector("#games-live:not([hidden])")
    games = server.get("/api/games")
    assert games["live"] and games["log"]["name"] == "served.log"
    assert pg.inner_text("#games-served") == "watch served.log"
    assert pg.get_by_label("Open log").count() == 1
    assert pg.is_hidden("#games-view")
    assert page.errors == []


def test_live_frames_move_the_robots_and_change_the_best_pass(page: Page, server: Server) -> None:
    pg = start_live(page)
    first = robot_positions(pg)
    farthest = dict.fromkeys(first, 0.0)  # how far each robot got from where it was first drawn
    bests: set[int] = set()
    n0 = page.games()["drawn"]
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 3.0:  # the sender's two scenes, a second each, and their motion
        b = best_drawn(pg)
        if b is not None:
            bests.add(b)
        now = robot_positions(pg)
        for k in first.keys() & now.keys():
            farthest[k] = max(farthest[k], float(np.hypot(now[k][0] - first[k][0], now[k][1] - first[k][1])))
        pg.wait_for_timeout(50)
    seconds = time.perf_counter() - t0
    drawn = page.games()["drawn"] - n0
    fps = drawn / seconds
    print(
        f"\nlive view: {drawn} frames drawn in {seconds:.2f} s = {fps:.1f} frames/s in the browser (the sender sends 60/s)"
    )
    # every robot the server sees is drawn (the sender's 6 v 6), and they move
    world = server.get("/api/live/frame")["world"]
    assert len(first) == len(world["team"]) + len(world["opponents"]) == 12
    assert robot_positions(pg).keys() == first.keys()
    assert sum(1 for d in farthest.values() if d > 0.05) >= 3, farthest
    assert len(bests) >= 2, bests
    # frames keep coming (the figure is printed; speed is not asserted here): 41 frames/s at best,
    # 9.6 with the cores busy; a view that stopped drawing has none
    assert fps >= 3
    status = pg.inner_text("#games-stats")
    assert "frames/s drawn" in status and re.search(r"latency [0-9.]+ ms", status), status
    assert "referee FORCE_START" in status and re.search(r"(best|held) pass to me", status), status
    # the plan panels show the game's plan: a row for each teammate but the one on the ball
    assert pg.inner_text("#best-player").startswith("me ")
    assert pg.locator("#pass-table tbody tr").count() == len(world["team"]) - 1
    assert page.errors == []


def test_live_pause_makes_the_frame_the_scene_drag_changes_the_table_resume(
    page: Page, server: Server
) -> None:
    pg = start_live(page)
    pg.click("#live-pause")
    wait_for(
        pg,
        "(() => { const g = window.fuzzypassPage.games(); return !g.live && !document.body.classList.contains('watching'); })()",
    )
    assert "it is the scene now" in pg.inner_text("#games-message")
    page.wait_plan_current()
    scene = page.scene()
    # the paused frame is one of the sender's frames (6 v 6), and it is the scene now
    frame = page.games()["frame"]
    assert frame is not None and frame["frame"] is not None
    assert len(scene["team"]) == len(scene["opponents"]) == 6
    assert pg.inner_text("#pass-table tbody") != ""
    before = pg.inner_text("#pass-table tbody")
    rid = next(p["id"] for p in scene["team"] if p["id"] != scene["possessor"])
    box = pg.locator(f"#robot-me-{rid} .body").bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    pg.mouse.move(cx, cy)
    pg.mouse.down()
    pg.mouse.move(cx + (120 if cx < 600 else -120), cy + 30, steps=10)
    pg.mouse.up()
    page.wait_plan_current()
    assert pg.inner_text("#pass-table tbody") != before
    moved = next(p for p in page.scene()["team"] if p["id"] == rid)
    start = next(p for p in scene["team"] if p["id"] == rid)
    assert np.hypot(moved["x"] - start["x"], moved["y"] - start["y"]) > 0.5
    # the other panels work on it too: the Rule Viewer explains the Destination, a pass is sent
    wait_for(pg, "document.querySelectorAll('#rv-rules tbody tr').length > 0")
    pg.evaluate("delete document.querySelector('#outcome').dataset.outcome")
    pg.click("#send-best")
    wait_for(
        pg,
        f"{list(OUTCOME_NAMES)!r}.includes(document.querySelector('#outcome').dataset.outcome)",
        timeout=20000,
    )
    # Resume: live frames again, drawn over the edited scene
    n = page.games()["drawn"]
    pg.click("#live-pause")
    wait_for(pg, "n => window.fuzzypassPage.games().drawn > n + 20", arg=n, timeout=15000)
    assert page.games()["live"]
    assert pg.evaluate("document.body.classList.contains('watching')")
    assert page.errors == []


def test_an_edit_while_live_pauses_the_game_and_keeps_the_edit(page: Page) -> None:
    pg = start_live(page)
    pg.click("#random-positioning")
    wait_for(pg, "!window.fuzzypassPage.games().live")
    assert "you changed the scene" in pg.inner_text("#games-message")
    page.wait_plan_current()
    assert pg.locator("#field .robot").count() == len(page.scene()["team"]) + len(page.scene()["opponents"])
    assert page.errors == []


# ---------------------------------------------------------------- replay


def open_log(page: Page, log: Path) -> Any:
    """Open the page and upload ``log`` through its "Open log" box; the page once its first frame is in."""
    pg = page.open()
    pg.get_by_label("Open log").set_input_files(str(log))
    wait_for(
        pg,
        "n => { const g = window.fuzzypassPage.games(); return g.mode === 'replay' && g.frame !== null"
        " && document.getElementById('games-mode').textContent === 'Replay: ' + n; }",
        arg=log.name,
    )
    return pg


def frame_from_server(server: Server, t: float, step: int = 0) -> dict[str, Any]:
    """The replay's frame at ``t`` (the last one at or before it), as the server answers it."""
    q = urllib.parse.urlencode({"t": repr(float(t)), **({"step": step} if step else {})})
    return server.get(f"/api/replay/frame?{q}")


def clock(s: float) -> str:
    """A time as the page writes it (``m:ss.s``)."""
    tenths = int(np.floor(max(0.0, s) * 10 + 0.5))
    return f"{tenths // 600}:{(tenths % 600) / 10:04.1f}"


def shown_t(page: Page) -> float:
    """The time of the frame the page shows (loaded), not the one asked for."""
    return float(page.games()["frame"]["t"])


def wait_shown(pg: Any, t: float, tol: float = 1e-6, timeout: float = 30000) -> None:
    """Wait until the frame the page shows is the one at ``t`` (to ``tol`` s)."""
    wait_for(pg, f"t => Math.abs(window.fuzzypassPage.games().frame.t - t) < {tol}", arg=t, timeout=timeout)


def test_replay_open_seek_step_play_and_click_a_moment(
    page: Page, server: Server, logs: dict[str, Path]
) -> None:
    pg = open_log(page, logs["game"])
    info = server.get("/api/replay/info")
    assert info["name"] == "game.log"
    # the grade strip fills in, then the moments come (the strip is computed on the server)
    wait_for(
        pg,
        "window.fuzzypassPage.games().stripDone === 1 && window.fuzzypassPage.games().moments > 0",
        timeout=90000,
    )
    assert "samples" in pg.inner_text("#strip-status")
    expected_moments = server.get("/api/replay/moments?n=10")
    assert pg.locator("#moments-list button").count() == len(expected_moments) > 1
    # jump to a time: the frame there becomes the scene
    at = frame_from_server(server, 5.5)
    assert at["scenario"] is not None
    pg.fill("#replay-jump", "0:05.5")
    pg.click("#replay-go")
    wait_shown(pg, at["t"])
    page.idle()
    assert same_robots(page.scene(), at["scenario"])
    assert pg.inner_text("#replay-clock") == f"0:05.5 / {clock(info['duration'])}"
    # step forward and back: the next and previous frames
    nxt = frame_from_server(server, at["t"], 1)
    pg.click("#replay-forward")
    wait_shown(pg, nxt["t"])
    page.idle()
    assert nxt["t"] > at["t"] and same_robots(page.scene(), nxt["scenario"])
    pg.click("#replay-back")  # an earlier frame (which one exactly: the xfail test below)
    wait_for(pg, "t => window.fuzzypassPage.games().frame.t < t - 1e-3", arg=nxt["t"])
    page.idle()
    back = frame_from_server(server, shown_t(page))
    assert back["t"] == shown_t(page) and same_robots(page.scene(), back["scenario"])
    at = back
    # a wrong time is said beside its box, and nothing moves
    t_before = page.games()["t"]
    pg.fill("#replay-jump", "1:99")
    pg.click("#replay-go")
    assert "below 60" in pg.inner_text("#replay-jump-error")
    assert page.games()["t"] == t_before and shown_t(page) == at["t"]
    # the referee stops the game at 30 s: nothing to edit there, and the page says why
    stop = frame_from_server(server, 31.0)
    assert stop["world"]["command"] == "STOP" and stop["scenario"] is None
    pg.fill("#replay-jump", "31")
    pg.click("#replay-go")
    wait_shown(pg, stop["t"])
    msg = pg.inner_text("#games-message")
    assert "nothing to edit" in msg and stop["decision"]["reason"] in msg, msg
    assert f"no decision: {stop['decision']['reason']}" in pg.inner_text("#games-stats")
    # a click on the grade strip goes to that time
    box = pg.locator("#replay-strip").bounding_box()
    pg.mouse.click(box["x"] + box["width"] * 0.5, box["y"] + box["height"] / 2)
    wait_for(pg, "d => Math.abs(window.fuzzypassPage.games().frame.t - d / 2) < 0.3", arg=info["duration"])
    # play at 4x: the replay's time runs four times the wall clock
    pg.select_option("#replay-speed", "4")
    pg.fill("#replay-jump", "2")
    pg.click("#replay-go")
    wait_shown(pg, frame_from_server(server, 2.0)["t"])
    pg.click("#replay-play")
    wait_for(pg, "window.fuzzypassPage.games().playing && window.fuzzypassPage.games().drawn > 0")
    g0, w0 = page.replay_clock()
    pg.wait_for_timeout(1500)
    g1, w1 = page.replay_clock()
    rate = (g1 - g0) / (w1 - w0)
    print(f"\nreplay at 4x: {g1 - g0:.2f} s of game in {w1 - w0:.2f} s = {rate:.2f}x")
    assert 2.0 < rate < 6.0  # about 4 (printed); wide, so that a loaded machine does not fail it
    assert pg.evaluate("document.body.classList.contains('watching')")
    pg.click("#replay-play")  # pause: the shown frame becomes the scene
    wait_for(pg, "!window.fuzzypassPage.games().playing && !document.body.classList.contains('watching')")
    paused = frame_from_server(server, shown_t(page))
    assert paused["t"] == shown_t(page)
    if paused["scenario"] is not None:
        page.wait_plan_current()
        assert same_robots(page.scene(), paused["scenario"])
    else:
        assert "nothing to edit" in pg.inner_text("#games-message")
    # a moment: a click goes there, and the page's best pass there is the moment's
    m = expected_moments[1]
    there = frame_from_server(server, m["t"])
    pg.click("#moments-list li:nth-child(2) button")
    wait_shown(pg, there["t"])
    page.wait_plan_current()
    assert same_robots(page.scene(), there["scenario"])
    assert pg.inner_text("#best-player") == f"me {m['receiver']}"
    # the moments as JSON lines
    with pg.expect_download() as dl:
        pg.click("#moments-export")
    lines = Path(dl.value.path()).read_text().splitlines()
    assert [json.loads(x) for x in lines] == server.get("/api/replay/moments?n=10")
    assert page.errors == []


def test_replay_back_from_a_stepped_frame_is_the_frame_before_it(
    page: Page, server: Server, logs: dict[str, Path]
) -> None:
    pg = open_log(page, logs["game"])
    frames = [frame_from_server(server, 5.5)]
    pg.fill("#replay-jump", "5.5")
    pg.click("#replay-go")
    wait_shown(pg, frames[0]["t"], timeout=5000)
    for _ in range(4):  # four frames forward, each the next one (whatever its time's rounding)
        frames.append(frame_from_server(server, frames[-1]["t"], 1))
        pg.click("#replay-forward")
        wait_shown(pg, frames[-1]["t"], timeout=5000)
    for want in reversed(frames[:-1]):  # and back, each the previous one
        pg.click("#replay-back")
        wait_shown(pg, want["t"], timeout=3000)


def test_replay_seek_time_is_measured(page: Page, server: Server, logs: dict[str, Path]) -> None:
    pg = open_log(page, logs["game"])
    times = []
    for t in (3.0, 27.25, 9.5, 1.5, 35.0):
        pg.fill("#replay-jump", str(t))
        pg.click("#replay-go")
        wait_shown(pg, frame_from_server(server, t)["t"])
        times.append(float(pg.evaluate("Number(document.getElementById('games-view').dataset.seekMs)")))
    print(
        f"\nreplay seek on a 36 s 5 v 5 log, request to frame answered (browser clock): "
        f"median {sorted(times)[2]:.1f} ms, max {max(times):.1f} ms"
    )
    assert page.errors == []


def test_a_file_that_is_not_a_log_is_refused_with_the_servers_words(
    page: Page, server: Server, tmp_path: Path
) -> None:
    # what the server says of it (a refused upload leaves the open log as it was)
    req = urllib.request.Request(f"{server.url}/api/replay/open?name=notes.txt", data=b"hello", method="POST")
    with pytest.raises(urllib.error.HTTPError) as refused:
        urllib.request.urlopen(req, timeout=10)
    assert refused.value.code == 400
    words = json.load(refused.value)["detail"]
    assert words.startswith("notes.txt: byte 0: ")
    pg = page.open()
    bad = tmp_path / "notes.txt"
    bad.write_text("hello")
    pg.get_by_label("Open log").set_input_files(str(bad))
    wait_for(pg, "document.getElementById('games-message').dataset.kind === 'error'")
    assert pg.inner_text("#games-message") == f"notes.txt was not opened: {words}"
    assert pg.is_hidden("#games-view")
    # the browser logs the 400 itself; nothing else may be logged
    assert [e for e in page.errors if "status of 400" not in e] == []


def test_the_served_log_opens_and_stop_watching_brings_the_scene_back(page: Page) -> None:
    pg = page.open()
    scene = page.scene()
    pg.wait_for_selector("#games-served:not([hidden])")
    pg.click("#games-served")
    wait_for(
        pg, "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null"
    )
    # the log open on the server (one per server: the served one, or the last uploaded)
    assert pg.inner_text("#games-mode") == f"Replay: {page.server.get('/api/replay/info')['name']}"
    pg.click("#games-close")
    wait_for(pg, "window.fuzzypassPage.games().mode === null")
    assert pg.is_hidden("#games-view")
    assert same_robots(page.scene(), scene)
    assert pg.locator("#field .robot").count() == len(scene["team"]) + len(scene["opponents"])
    assert page.errors == []


def test_replay_on_a_phone_has_no_horizontal_scroll_and_keyboard_reaches_the_controls(
    page: Page, server: Server, logs: dict[str, Path]
) -> None:
    page.page.set_viewport_size({"width": 390, "height": 844})
    pg = open_log(page, logs["game"])
    wait_for(pg, "window.fuzzypassPage.games().moments > 0", timeout=90000)
    assert pg.evaluate("document.documentElement.scrollWidth <= innerWidth")
    # every replay control has a name and is reached by Tab
    for sel in (
        "#replay-time",
        "#replay-back",
        "#replay-play",
        "#replay-forward",
        "#replay-speed",
        "#replay-jump",
        "#replay-go",
    ):
        assert pg.evaluate(
            "s => { const e = document.querySelector(s); return !!(e.labels && e.labels.length) || !!e.getAttribute('aria-label') || !!e.textContent.trim(); }",
            sel,
        ), sel
    pg.focus("#replay-back")
    reached = []
    for _ in range(8):
        pg.keyboard.press("Tab")
        reached.append(pg.evaluate("document.activeElement.id"))
    assert reached[:4] == ["replay-play", "replay-forward", "replay-speed", "replay-jump"]
    # Enter in the time box jumps
    pg.fill("#replay-jump", "12")
    pg.press("#replay-jump", "Enter")
    wait_shown(pg, frame_from_server(server, 12.0)["t"])
    assert page.errors == []


def save_screenshot(path: Path) -> None:
    """Replay mode at 1280x1000 on a written 60 s 11 v 11 log: the strip computed, paused at the best moment."""
    import tempfile

    from fuzzypass.world.sources.ssl_game import write_game_log

    with tempfile.TemporaryDirectory() as d:
        log = Path(d) / "game.log"
        write_game_log(str(log), 60.0, players=11)
        s = Server(create_app(log=str(log)))
        s.start()
        try:
            with chromium() as b:
                page = Page(b, s)
                page.page.set_viewport_size({"width": 1280, "height": 1000})
                pg = page.page
                pg.goto(f"{s.url}/")
                pg.wait_for_selector("body[data-ready='1']")
                pg.click("#games-served")
                deadline = time.monotonic() + 300
                while s.get("/api/replay/strip")["done"] < 1:
                    if time.monotonic() > deadline:
                        raise TimeoutError("the grade strip was not done in 300 s")
                    time.sleep(0.5)
                wait_for(
                    pg,
                    "window.fuzzypassPage.games().stripDone === 1 && window.fuzzypassPage.games().moments > 0",
                    timeout=60000,
                )
                best = s.get("/api/replay/moments?n=10")[0]
                there = frame_from_server(s, best["t"])
                pg.click("#moments-list li:first-child button")
                wait_shown(pg, there["t"])
                page.wait_plan_current()
                pg.evaluate("document.activeElement && document.activeElement.blur()")
                # the field at the top of the picture, the timeline, the strip and the moments below it
                pg.evaluate("document.getElementById('field').scrollIntoView({block: 'start'})")
                page.idle()
                path.parent.mkdir(parents=True, exist_ok=True)
                pg.screenshot(path=str(path))
                assert page.errors == [], page.errors
                print(
                    f"{path}: {log.name} at {clock(best['t'])}, best pass {best['possessor']} -> {best['receiver']}"
                )
        finally:
            s.stop()


if __name__ == "__main__":
    import sys

    if len(sys.argv) == 3 and sys.argv[1] == "--screenshot":
        save_screenshot(Path(sys.argv[2]))
    else:
        sys.exit("usage: python tests/test_page_games.py --screenshot docs/replay.png")


def test_real_live_server_fed_over_loopback_udp(browser: Any) -> None:
    from fuzzypass.decisions import Decider
    from fuzzypass.web.live_feed import LiveFeed
    from fuzzypass.world.live import WorldModel
    from fuzzypass.world.sources.udp import Address

    streams = {"vision": Address("127.0.0.1", 0), "referee": Address("127.0.0.1", 0)}
    feed = LiveFeed(streams, Decider(WorldModel(team="yellow", preset="ssl-a")))
    ports = feed.receiver.bound("vision").port, feed.receiver.bound("referee").port
    s = Server(create_app(live=feed))
    s.start()
    try:
        with LoopbackSender(*ports):
            page = Page(browser, s)
            pg = start_live(page)
            bests: set[int] = set()
            n0, t0 = page.games()["drawn"], time.perf_counter()
            while time.perf_counter() - t0 < 3.0:
                b = best_drawn(pg)
                if b is not None:
                    bests.add(b)
                pg.wait_for_timeout(50)
            fps = (page.games()["drawn"] - n0) / (time.perf_counter() - t0)
            print(f"\nreal live server over loopback UDP: {fps:.1f} frames/s drawn in the browser")
            assert fps >= 3  # frames keep coming: 52 frames/s at best, 10.4 with the cores busy
            assert len(bests) >= 2, bests
            assert "referee FORCE_START" in pg.inner_text("#games-stats")
            pg.click("#live-pause")
            wait_for(
                pg, "!window.fuzzypassPage.games().live && !document.body.classList.contains('watching')"
            )
            page.wait_plan_current()
            before = pg.inner_text("#pass-table tbody")
            scene = page.scene()
            rid = next(p["id"] for p in scene["team"] if p["id"] != scene["possessor"])
            box = pg.locator(f"#robot-me-{rid} .body").bounding_box()
            cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
            pg.mouse.move(cx, cy)
            pg.mouse.down()
            pg.mouse.move(cx + (120 if cx < 600 else -120), cy + 30, steps=10)
            pg.mouse.up()
            page.wait_plan_current()
            assert pg.inner_text("#pass-table tbody") != before
            n = page.games()["drawn"]
            pg.click("#live-pause")
            wait_for(pg, "n => window.fuzzypassPage.games().drawn > n + 20", arg=n, timeout=15000)
            assert page.errors == []
            page.context.close()
    finally:
        s.stop()


def test_real_replay_of_a_written_log(browser: Any, tmp_path: Path) -> None:
    from fuzzypass.world.sources.ssl_game import write_game_log

    served = tmp_path / "served.log"
    write_game_log(str(served), 30.0, players=6, cameras=2, hz=30)
    small = tmp_path / "small.log"
    write_game_log(str(small), 12.0, players=4, cameras=2, hz=30)
    s = Server(create_app(log=str(served)))
    s.start()
    try:
        page = Page(browser, s)
        pg = page.open()
        pg.wait_for_selector("#games-served:not([hidden])")
        pg.set_input_files("#log-upload", str(small))
        wait_for(
            pg,
            "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null",
        )
        assert pg.inner_text("#games-mode") == "Replay: small.log"
        wait_for(
            pg,
            "window.fuzzypassPage.games().stripDone === 1 && window.fuzzypassPage.games().moments > 0",
            timeout=60000,
        )
        pg.fill("#replay-jump", "6")
        pg.click("#replay-go")
        wait_for(pg, "Math.abs(window.fuzzypassPage.games().frame.t - 6) < 0.05")
        t = page.games()["frame"]["t"]
        nxt = s.get(f"/api/replay/frame?t={t:.6f}&step=1")["t"]
        pg.click("#replay-forward")
        wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 1e-6", arg=nxt)
        pg.select_option("#replay-speed", "4")
        pg.fill("#replay-jump", "1")
        pg.click("#replay-go")
        wait_for(pg, "Math.abs(window.fuzzypassPage.games().frame.t - 1) < 0.05")
        pg.click("#replay-play")
        wait_for(pg, "window.fuzzypassPage.games().playing")
        g0, w0 = page.replay_clock()
        pg.wait_for_timeout(1200)
        g1, w1 = page.replay_clock()
        rate = (g1 - g0) / (w1 - w0)
        print(f"\nreal replay at 4x: {rate:.2f}x")
        assert 2.0 < rate < 6.0  # about 4 (printed)
        pg.click("#replay-play")
        wait_for(pg, "!window.fuzzypassPage.games().playing")
        m = s.get("/api/replay/moments?n=10")[0]
        pg.click("#moments-list li:first-child button")
        wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 0.05", arg=m["t"])
        assert page.errors == []
        page.context.close()
    finally:
        s.stop()


def test_real_seek_time_on_a_ten_minute_11v11_60hz_log(browser: Any, tmp_path: Path) -> None:
    """The seek, from the browser's request to its answer, while the server computes the grade strip."""
    from fuzzypass.world.sources.ssl_game import write_game_log

    path = tmp_path / "ten.log"
    write_game_log(str(path), 600.0)
    s = ServerProcess("--log", str(path))  # up in 10 s on a busy machine (the log indexed)
    s.start()
    try:
        page = Page(browser, s)  # type: ignore[arg-type]
        pg = page.open()
        pg.wait_for_selector("#games-served:not([hidden])")
        pg.click("#games-served")
        wait_for(
            pg,
            "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null",
        )
        times = []
        for t in (312.5, 17.25, 599.0, 140.0, 455.75, 60.0, 233.3):
            pg.fill("#replay-jump", str(t))
            pg.click("#replay-go")
            wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 0.05", arg=t)
            times.append(float(pg.evaluate("Number(document.getElementById('games-view').dataset.seekMs)")))
        times.sort()
        print(
            f"\nseek on a 10-minute 11 v 11 60 Hz log, request to frame (browser clock): "
            f"median {times[len(times) // 2]:.1f} ms, max {times[-1]:.1f} ms"
        )
        assert page.errors == []
        page.context.close()
    finally:
        s.stop()


def test_real_replay_with_measured_physics_shows_it_as_live_does(browser: Any, tmp_path: Path) -> None:
    """``serve --log LOG --physics measured``: the replay view's status line says the frame's measured physics."""
    from fuzzypass.physics import BallModel, RobotModel
    from fuzzypass.world.sources.ssl_kicks import write_physics_log

    log = write_physics_log(
        str(tmp_path / "kicks.log"), ball=BallModel(-3.4, -0.3, 0.66), ours=RobotModel(2.5, 2.8),
        theirs=RobotModel(2.0, 2.4), delay_opponent=0.15, seed=3, kicks=8,
    )  # fmt: skip
    s = ServerProcess("--log", log.path, "--team", "yellow", "--physics", "measured")
    s.start()
    try:
        deadline = time.monotonic() + 120
        while (state := s.get("/api/replay/info")["physics"])["done"] < 1.0:  # the pass over the log
            assert time.monotonic() < deadline, state
            time.sleep(0.2)
        print(
            f"\nthe measured physics' pass over the log: {state['seconds']:.1f} s, {state['estimates']} estimates"
        )
        page = Page(browser, s)  # type: ignore[arg-type]
        pg = page.open()
        pg.wait_for_selector("#games-served:not([hidden])")
        pg.click("#games-served")
        wait_for(
            pg,
            "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null",
        )
        for t in (40.0, 0.5):
            want = frame_from_server(s, t)  # type: ignore[arg-type]
            p = want["decision"]["physics"]
            pg.fill("#replay-jump", str(t))
            pg.click("#replay-go")
            wait_shown(pg, want["t"])
            stats = pg.inner_text("#games-stats")
            kicks = f"{p['kicks']} kick{'' if p['kicks'] == 1 else 's'}"
            words = f"physics {p['source']}, {kicks}: rolling {abs(p['params']['ball.acc_roll']):.2f} m/s²"
            assert words in stats, stats
            assert "learning" not in p and (p["source"] == "measured" if t > 1.0 else p["kicks"] == 0)
            assert ("nothing measured yet" in stats) == (p["kicks"] == 0 and p["source"] != "measured")
        assert page.errors == []
        page.context.close()
    finally:
        s.stop()


def test_replay_steps_and_play_show_the_held_choice(browser: Any, tmp_path: Path) -> None:
    """Stepping on from the log's start, the status says the pass held though another grades higher;
    playing, the field draws the held choice as the pass to make."""
    from fuzzypass.games import DeciderSpec
    from test_hysteresis import write_smooth_game

    smooth = tmp_path / "smooth.log"
    write_smooth_game(smooth, 12.0)
    s = Server(create_app(log=str(smooth), replay_decider=DeciderSpec(team="yellow")))
    s.start()
    try:
        page = Page(browser, s)
        pg = page.open()
        pg.wait_for_selector("#games-served:not([hidden])")
        pg.click("#games-served")
        wait_for(
            pg,
            "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null",
        )
        pg.fill("#replay-jump", "0")
        pg.click("#replay-go")
        wait_for(pg, "window.fuzzypassPage.games().frame.t < 0.05")
        assert page.games()["frame"]["hold"]["fresh"] is True  # a seek: no history
        status = ""
        for _ in range(60):  # frame by frame until a pass is held though another grades higher
            t = shown_t(page)
            pg.click("#replay-forward")
            wait_for(pg, "t => window.fuzzypassPage.games().frame.t > t", arg=t, timeout=5000)
            choice = page.games()["frame"]["choice"]
            status = pg.inner_text("#games-stats")
            if choice and choice["kept"]:
                break
        assert choice and choice["kept"], "no kept choice in the first second"
        assert (
            f"held pass to me {choice['receiver']} ({choice['grade']:.2f}), though me {choice['best_receiver']} "
            f"grades {choice['best_grade']:.2f} · choice held since 0:00.0"
        ) in status, status
        pg.select_option("#replay-speed", "0.25")
        pg.click("#replay-play")
        wait_for(pg, "window.fuzzypassPage.games().playing && window.fuzzypassPage.games().drawn > 0")
        seen = []
        for _ in range(40):
            seen.append(
                pg.evaluate(
                    "(() => { const f = window.fuzzypassPage.games().frame; const c = f.choice;"
                    " const l = document.querySelector('#field .pass-line.best');"
                    " const box = document.getElementById('best-player').textContent;"
                    " return [c && c.receiver, c && c.kept, l ? Number(l.dataset.receiver) : null, box,"
                    " f.hold.fresh]; })()"
                )
            )
            pg.wait_for_timeout(50)
        pg.click("#replay-play")
        drawn = [x for x in seen if x[0] is not None and x[2] is not None]
        # playing walks on from the frame stepped to: the choice has history from the first frame on
        assert drawn and all(x[4] is False for x in seen)
        agree = sum(x[0] == x[2] for x in drawn)
        assert agree >= 0.8 * len(drawn), seen  # the drawn best is the held choice (the table lags a frame)
        kept = [x for x in drawn if x[1]]
        assert not kept or any("held: me" in x[3] for x in kept), kept
        assert page.errors == []
        page.context.close()
    finally:
        s.stop()
