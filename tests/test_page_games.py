"""Watching games on the page (issue 13): the live view, the replay view and pause-to-edit, in Debian's chromium.

The page's requests (see ``static/js/games-view.js``): ``GET /api/games``; an EventSource on
``/api/live/stream``; ``GET /api/live/frame``; ``POST /api/replay/open`` (multipart, field
``file``); ``GET /api/replay/info``, ``/api/replay/frame?t=`` (``&step=-1|1``),
``/api/replay/strip`` (polled until ``done`` is 1) and ``/api/replay/moments?n=`` (``&format=jsonl``).

TEST-ONLY FAKE. The server's games routes are built elsewhere; until they are in this tree, the
app under test is the real ``create_app()`` with :class:`FakeGames` (below, a few canned routes
following the design contract) added. The tests read what they expect from the server over HTTP
(the frame at a time, the moments), never from the fake's internals, so switching to the real
server is: build the app in :func:`games_app` from ``create_app(live=..., log=...)`` fed by a test
sender and a written log, and delete ``FakeGames``.
"""

from __future__ import annotations

import asyncio
import importlib.util
import json
import socket
import subprocess
import sys
import threading
import time
import urllib.parse
import urllib.request
from collections.abc import AsyncIterator, Iterator
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest

CHROMIUM = Path("/usr/bin/chromium")
if not CHROMIUM.exists():
    pytest.skip(
        "the page tests drive Debian's chromium at /usr/bin/chromium, which is missing",
        allow_module_level=True,
    )

pytest.importorskip("fastapi", reason="the page tests need the web extra (pip install fuzzypass[web])")
uvicorn = pytest.importorskip(
    "uvicorn", reason="the page tests need the web extra (pip install fuzzypass[web])"
)
sync_api = pytest.importorskip(
    "playwright.sync_api", reason="the page tests need playwright (pip install playwright)"
)

from fastapi import APIRouter, FastAPI, Request  # noqa: E402
from fastapi.responses import JSONResponse, PlainTextResponse, StreamingResponse  # noqa: E402

from fuzzypass import FIELD_PRESETS, PAPER, Scenario, load_system, plan  # noqa: E402
from fuzzypass.web.app import create_app  # noqa: E402

ARGS = [
    "--no-sandbox",
    "--headless=new",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
VIEWPORT = {"width": 1280, "height": 800}
LOG_MAGIC = b"SSL_LOG_FILE"


def wait_for(pg: Any, expression: str, arg: Any = None, timeout: float = 30000, polling: Any = "raf") -> Any:
    """``wait_for_function`` under the page's Content-Security-Policy (as in test_page.py: no eval)."""
    source = (
        "([arg, timeout, polling]) => new Promise((resolve, reject) => {"
        f" const test = () => {{ const r = ({expression}); return typeof r === 'function' ? r(arg) : r; }};"
        " const end = performance.now() + timeout;"
        " const step = () => {"
        "  let r; try { r = test(); } catch (e) { reject(e); return; }"
        "  if (r) resolve(true);"
        "  else if (performance.now() > end) reject(new Error('timed out after ' + timeout + ' ms'));"
        "  else if (polling === 'raf') requestAnimationFrame(step); else setTimeout(step, polling);"
        " };"
        " step(); })"
    )
    return pg.evaluate(source, [arg, timeout, polling])


# ---------------------------------------------------------------- TEST-ONLY FAKE of the games routes


class FakeGames:
    """Canned games routes after the issue-13 contract: a moving 5 v 5 scene, planned by the real planner.

    Live: 60 frames a second over server-sent events, cycling through a 4 s motion. Replay: a 20 s
    "log" at 60 Hz (referee HALT for the first second: no decision, no scenario), a grade strip that
    takes three polls to finish, and the moments (local maxima of the strip 3 s apart).
    """

    RATE = 60
    DURATION = 20.0
    LIVE_PERIOD = 4.0

    def __init__(self, seed: int = 5) -> None:
        from fuzzypass import random_scenario

        self.base = random_scenario(seed, "paper", 5).to_dict()
        self.system = load_system(PAPER.default_system)
        self.field = FIELD_PRESETS["paper"].field
        self.t0 = time.monotonic()
        self.strip_calls = 0
        self.opened: str | None = None
        self.frame_json = lru_cache(maxsize=4096)(self._frame_json)

    # -- the world
    def scene_at(self, t: float) -> dict[str, Any]:
        """The scene at time t: each teammate but the possessor runs its own loop (radius 1.2 m)."""
        s = json.loads(json.dumps(self.base))
        half_l, half_w = self.field.length / 2 - 0.3, self.field.width / 2 - 0.3
        for i, p in enumerate(s["team"]):
            if p["id"] == s["possessor"]:
                continue
            a = 2 * np.pi * t / self.LIVE_PERIOD + 1.7 * i
            p["x"] = float(np.clip(p["x"] + 1.2 * np.cos(a), -half_l, half_l))
            p["y"] = float(np.clip(p["y"] + 1.2 * np.sin(a), -half_w, half_w))
        return s

    def _frame_json(self, k: int, replay: bool) -> dict[str, Any]:
        t = k / self.RATE
        s = self.scene_at(t)
        halted = replay and t < 1.0
        command = "HALT" if halted else "FORCE_START"
        plan_json = None if halted else plan(Scenario.from_dict(s), self.system).to_dict()
        poss = next(p for p in s["team"] if p["id"] == s["possessor"])
        ball = [round(poss["x"] + 0.12, 4), round(poss["y"], 4)]
        side = lambda ps: [{"id": p["id"], "x": p["x"], "y": p["y"], "orientation": 0.0} for p in ps]  # noqa: E731
        return {
            "t": t,
            "frame": k,
            "world": {
                "team": side(s["team"]),
                "opponents": side(s["opponents"]),
                "ball": ball,
                "possessor": s["possessor"],
                "field": {
                    "length": self.field.length,
                    "width": self.field.width,
                    "goal_width": self.field.goal_width,
                },
                "command": command,
                "stage": "NORMAL_FIRST_HALF",
            },
            "decision": {
                "timestamp": 1.7e9 + t,
                "frame": k,
                "source": "vision:0",
                "possessor": s["possessor"],
                "reason": "the referee says HALT" if halted else None,
                "plan": plan_json,
                "ball": ball,
                "clipped": 0,
                "skipped": 0,
                "latency_ms": 1.5,
            },
            "stats": {"fps": 60.0, "latency_ms": 1.5, "skipped": 0, "dropped": {}},
            "scenario": None if halted else s,
        }

    def live_index(self) -> int:
        return int((time.monotonic() - self.t0) * self.RATE) % int(self.LIVE_PERIOD * self.RATE)

    def replay_index(self, t: float, step: int) -> int:
        last = int(self.DURATION * self.RATE)
        return int(min(last, max(0, round(t * self.RATE) + step)))

    @lru_cache(maxsize=1)  # noqa: B019 (one fake per module)
    def samples(self) -> list[dict[str, Any]]:
        out = []
        for t in np.arange(0.0, self.DURATION, 0.25):
            f = self.frame_json(self.replay_index(float(t), 0), True)
            best = f["decision"]["plan"]["best"] if f["decision"]["plan"] else None
            out.append(
                {
                    "t": float(t),
                    "grade": best["grade"] if best else None,
                    "possessor": f["world"]["possessor"],
                }
            )
        return out

    def moments(self, n: int) -> list[dict[str, Any]]:
        ss = self.samples()
        g = [s["grade"] if s["grade"] is not None else -np.inf for s in ss]
        peaks = [i for i in range(len(ss)) if g[i] > -np.inf and g[i] >= max(g[max(0, i - 1) : i + 2])]
        chosen: list[int] = []
        for i in sorted(peaks, key=lambda i: -g[i]):
            if all(abs(ss[i]["t"] - ss[j]["t"]) >= 3.0 for j in chosen):
                chosen.append(i)
        out = []
        for i in chosen[:n]:
            f = self.frame_json(self.replay_index(ss[i]["t"], 0), True)
            best = f["decision"]["plan"]["best"]
            out.append(
                {
                    "t": ss[i]["t"],
                    "possessor": f["world"]["possessor"],
                    "receiver": best["receiver"],
                    "grade": best["grade"],
                    "pass_point": best["pass_point"],
                }
            )
        return out

    def router(self) -> APIRouter:
        r = APIRouter()

        @r.get("/api/games")
        def games() -> dict[str, Any]:
            return {
                "live": True,
                "log": {
                    "name": "served.log",
                    "duration": self.DURATION,
                    "frames": int(self.DURATION * self.RATE) + 1,
                },
            }

        @r.get("/api/live/stream")
        async def stream(request: Request) -> StreamingResponse:
            async def events() -> AsyncIterator[str]:
                end = time.monotonic() + 120
                while time.monotonic() < end and not await request.is_disconnected():
                    yield f"data: {json.dumps(self.frame_json(self.live_index(), False))}\n\n"
                    await asyncio.sleep(1 / self.RATE)

            return StreamingResponse(
                events(), media_type="text/event-stream", headers={"Cache-Control": "no-store"}
            )

        @r.get("/api/live/frame")
        def live_frame() -> dict[str, Any]:
            return self.frame_json(self.live_index(), False)

        @r.post("/api/replay/open")
        async def open_log(request: Request) -> JSONResponse:
            body = await request.body()
            if not request.headers.get("content-type", "").startswith("multipart/form-data"):
                return JSONResponse({"detail": "file: send the log as multipart/form-data"}, status_code=400)
            if LOG_MAGIC not in body:
                return JSONResponse(
                    {"detail": "file: not a log file (wrong header at byte 0)"}, status_code=400
                )
            self.opened = "game.log"
            self.strip_calls = 0
            return JSONResponse({"name": "game.log", "duration": self.DURATION})

        @r.get("/api/replay/info")
        def info() -> dict[str, Any]:
            return {
                "name": self.opened or "served.log",
                "duration": self.DURATION,
                "t_start": 1.7e9,
                "frames": int(self.DURATION * self.RATE) + 1,
                "stages": [
                    {"t": 0.0, "stage": "NORMAL_FIRST_HALF_PRE"},
                    {"t": 1.0, "stage": "NORMAL_FIRST_HALF"},
                ],
                "commands": [{"t": 0.0, "command": "HALT"}, {"t": 1.0, "command": "FORCE_START"}],
                "possession": [{"t0": 1.0, "t1": 9.0, "ours": True}, {"t0": 11.0, "t1": 20.0, "ours": True}],
            }

        @r.get("/api/replay/frame")
        def frame(t: float, step: int = 0) -> Any:
            if not 0 <= t <= self.DURATION or step not in (-1, 0, 1):
                return JSONResponse({"detail": "t: outside the log"}, status_code=400)
            return self.frame_json(self.replay_index(t, step), True)

        @r.get("/api/replay/strip")
        def strip() -> dict[str, Any]:
            self.strip_calls += 1
            done = min(1.0, self.strip_calls / 3)
            ss = self.samples()
            return {"done": done, "samples": ss[: int(len(ss) * done)]}

        @r.get("/api/replay/moments")
        def moments(n: int = 10, format: str = "json") -> Any:
            ms = self.moments(n)
            if format == "jsonl":
                text = "".join(json.dumps(m) + "\n" for m in ms)
                return PlainTextResponse(
                    text,
                    media_type="application/x-ndjson",
                    headers={"Content-Disposition": 'attachment; filename="moments.jsonl"'},
                )
            return ms

        return r


def games_app(fake: FakeGames | None) -> FastAPI:
    """The app under test: the real app, plus the fake games routes (None: the real app alone)."""
    app = create_app()
    if fake is not None:
        # the fake's routes go first: they answer before the page's static files and before the
        # server's own games routes, if this tree has them
        n = len(app.router.routes)
        app.include_router(fake.router())
        app.router.routes[:] = app.router.routes[n:] + app.router.routes[:n]
    return app


# ---------------------------------------------------------------- server, browser, page


class Server:
    """An app on 127.0.0.1 in a background thread."""

    def __init__(self, app: FastAPI) -> None:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            self.port = s.getsockname()[1]
        self.url = f"http://127.0.0.1:{self.port}"
        config = uvicorn.Config(
            app, host="127.0.0.1", port=self.port, log_level="warning", timeout_graceful_shutdown=2
        )
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)

    def start(self) -> None:
        self.thread.start()
        deadline = time.monotonic() + 15
        while True:
            try:
                with urllib.request.urlopen(f"{self.url}/api/health", timeout=1) as r:
                    if json.load(r)["status"] == "ok":
                        return
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.05)

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)

    def get(self, path: str) -> Any:
        with urllib.request.urlopen(f"{self.url}{path}", timeout=10) as r:
            return json.load(r)


@pytest.fixture(scope="module")
def server() -> Iterator[Server]:
    s = Server(games_app(FakeGames()))
    s.start()
    yield s
    s.stop()


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        yield b
        b.close()


class Page:
    """A page with its JavaScript errors and console errors collected."""

    def __init__(self, browser: Any, server: Server) -> None:
        self.server = server
        self.context = browser.new_context(viewport=VIEWPORT, accept_downloads=True)
        self.page = self.context.new_page()
        self.errors: list[str] = []
        self.page.on("pageerror", lambda e: self.errors.append(f"pageerror: {e}"))
        self.page.on(
            "console", lambda m: self.errors.append(f"console: {m.text}") if m.type == "error" else None
        )

    def open(self) -> Any:
        self.page.goto(f"{self.server.url}/")
        self.page.wait_for_selector("body[data-ready='1']")
        self.idle()
        return self.page

    def idle(self) -> None:
        self.page.evaluate("window.fuzzypassPage.idle()")

    def games(self) -> dict[str, Any]:
        return self.page.evaluate("window.fuzzypassPage.games()")

    def scene(self) -> dict[str, Any]:
        return self.page.evaluate("window.fuzzypassPage.scene()")

    def wait_plan_current(self) -> None:
        wait_for(self.page, "window.fuzzypassPage.planCurrent()")
        self.idle()


@pytest.fixture
def page(browser: Any, server: Server) -> Iterator[Page]:
    p = Page(browser, server)
    yield p
    p.context.close()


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


def test_the_games_bar_offers_what_the_server_has(page: Page) -> None:
    pg = page.open()
    pg.wait_for_selector("#games-live:not([hidden])")
    assert pg.inner_text("#games-served") == "watch served.log"
    assert pg.get_by_label("Open log").count() == 1
    assert pg.is_hidden("#games-view")
    assert page.errors == []


def test_live_frames_move_the_robots_and_change_the_best_pass(page: Page) -> None:
    pg = start_live(page)
    first = robot_positions(pg)
    bests: set[int] = set()
    n0 = page.games()["drawn"]
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 4.5:  # a whole motion cycle of the sender
        b = best_drawn(pg)
        if b is not None:
            bests.add(b)
        pg.wait_for_timeout(50)
    seconds = time.perf_counter() - t0
    drawn = page.games()["drawn"] - n0
    fps = drawn / seconds
    print(
        f"\nlive view: {drawn} frames drawn in {seconds:.2f} s = {fps:.1f} frames/s in the browser (the sender sends 60/s)"
    )
    moved = robot_positions(pg)
    assert moved.keys() == first.keys() and len(first) == 10
    assert sum(1 for k in first if np.hypot(moved[k][0] - first[k][0], moved[k][1] - first[k][1]) > 0.05) >= 3
    assert len(bests) >= 2, bests
    assert fps >= 10  # frames keep coming (the figure is printed; speed is not asserted here)
    status = pg.inner_text("#games-stats")
    assert "frames/s drawn" in status and "latency 1.5 ms" in status
    assert "referee FORCE_START" in status and "stage NORMAL_FIRST_HALF" in status
    assert "best pass to me" in status
    # the plan panels show the game's plan, and the field cannot be dragged while live
    assert pg.inner_text("#best-player").startswith("me ")
    assert pg.locator("#pass-table tbody tr").count() == 4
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
    assert scene is not None and len(scene["team"]) == 5
    # the paused frame is one of the sender's frames: the page's plan of it is the server's
    frame = page.games()["frame"]
    assert frame is not None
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
        "['completed', 'intercepted', 'out', 'stopped'].includes(document.querySelector('#outcome').dataset.outcome)",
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


def open_log(page: Page, tmp_path: Path) -> Any:
    pg = page.open()
    log = tmp_path / "game.log"
    log.write_bytes(LOG_MAGIC + bytes(range(256)) * 40)
    pg.set_input_files("#log-upload", str(log))
    wait_for(
        pg, "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null"
    )
    return pg


SHOWN_T = (
    "window.fuzzypassPage.games().frame.t"  # the time of the frame shown (loaded), not the one asked for
)


def frame_from_server(server: Server, t: float, step: int = 0) -> dict[str, Any]:
    q = urllib.parse.urlencode({"t": f"{t:.4f}", **({"step": step} if step else {})})
    return server.get(f"/api/replay/frame?{q}")


def test_replay_open_seek_step_play_and_click_a_moment(page: Page, server: Server, tmp_path: Path) -> None:
    pg = open_log(page, tmp_path)
    assert pg.inner_text("#games-mode") == "Replay: game.log"
    # t = 0 is under HALT: no scenario, said so, and the frame is drawn as it is
    msg = pg.inner_text("#games-message")
    assert "nothing to edit" in msg and "the referee says HALT" in msg, msg
    assert "no decision: the referee says HALT" in pg.inner_text("#games-stats")
    # the grade strip fills in, then the moments come
    wait_for(pg, "window.fuzzypassPage.games().stripDone === 1 && window.fuzzypassPage.games().moments > 0")
    assert "samples" in pg.inner_text("#strip-status")
    expected_moments = server.get("/api/replay/moments?n=10")
    assert pg.locator("#moments-list button").count() == len(expected_moments)
    # jump to a time: the frame there becomes the scene
    pg.fill("#replay-jump", "0:05.5")
    pg.click("#replay-go")
    wait_for(pg, "Math.abs(window.fuzzypassPage.games().frame.t - 5.5) < 1e-6")
    page.idle()
    assert same_robots(page.scene(), frame_from_server(server, 5.5)["scenario"])
    assert pg.inner_text("#replay-clock") == "0:05.5 / 0:20.0"
    # step forward and back: the next and previous frames
    pg.click("#replay-forward")
    nxt = frame_from_server(server, 5.5, 1)
    wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 1e-9", arg=nxt["t"])
    page.idle()
    assert nxt["t"] > 5.5 and same_robots(page.scene(), nxt["scenario"])
    pg.click("#replay-back")
    wait_for(pg, "Math.abs(window.fuzzypassPage.games().frame.t - 5.5) < 1e-9")
    # a wrong time is said beside its box, and nothing moves
    pg.fill("#replay-jump", "1:99")
    pg.click("#replay-go")
    assert "below 60" in pg.inner_text("#replay-jump-error")
    assert abs(page.games()["t"] - 5.5) < 1e-9
    # a click on the grade strip goes to that time
    box = pg.locator("#replay-strip").bounding_box()
    pg.mouse.click(box["x"] + box["width"] * 0.75, box["y"] + box["height"] / 2)
    wait_for(pg, "Math.abs(window.fuzzypassPage.games().frame.t - 15) < 0.2")
    # play at 4x: the replay's time runs four times the wall clock
    pg.select_option("#replay-speed", "4")
    pg.fill("#replay-jump", "2")
    pg.click("#replay-go")
    wait_for(pg, "Math.abs(window.fuzzypassPage.games().frame.t - 2) < 1e-6")
    pg.click("#replay-play")
    wait_for(pg, "window.fuzzypassPage.games().playing && window.fuzzypassPage.games().drawn > 0")
    g0, w0 = page.games()["t"], time.perf_counter()
    pg.wait_for_timeout(1500)
    g1, w1 = page.games()["t"], time.perf_counter()
    rate = (g1 - g0) / (w1 - w0)
    print(f"\nreplay at 4x: {g1 - g0:.2f} s of game in {w1 - w0:.2f} s = {rate:.2f}x")
    assert 2.0 < rate < 6.0  # about 4 (printed); wide, so that a loaded machine does not fail it
    assert pg.evaluate("document.body.classList.contains('watching')")
    pg.click("#replay-play")  # pause: the shown frame becomes the scene
    wait_for(pg, "!window.fuzzypassPage.games().playing && !document.body.classList.contains('watching')")
    page.wait_plan_current()
    t_paused = page.games()["t"]
    assert same_robots(page.scene(), frame_from_server(server, t_paused)["scenario"])
    # a moment: a click goes there
    m = expected_moments[1]
    pg.click("#moments-list li:nth-child(2) button")
    wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 1e-6", arg=m["t"])
    page.wait_plan_current()
    assert same_robots(page.scene(), frame_from_server(server, m["t"])["scenario"])
    assert pg.inner_text("#best-player") == f"me {m['receiver']}"
    # the moments as JSON lines
    with pg.expect_download() as dl:
        pg.click("#moments-export")
    lines = Path(dl.value.path()).read_text().splitlines()
    assert [json.loads(x) for x in lines] == server.get("/api/replay/moments?n=10")
    assert page.errors == []


def test_replay_seek_time_is_measured(page: Page, tmp_path: Path) -> None:
    pg = open_log(page, tmp_path)
    times = []
    for t in (3.0, 17.25, 9.5, 1.5, 19.0):
        pg.fill("#replay-jump", str(t))
        pg.click("#replay-go")
        wait_for(pg, "t => Math.abs(window.fuzzypassPage.games().frame.t - t) < 1e-6", arg=t)
        times.append(float(pg.evaluate("Number(document.getElementById('games-view').dataset.seekMs)")))
    print(
        f"\nreplay seek, request to frame answered (browser clock; FAKE server): median {sorted(times)[2]:.1f} ms, max {max(times):.1f} ms"
    )
    assert page.errors == []


def test_a_file_that_is_not_a_log_is_refused_with_the_servers_words(page: Page, tmp_path: Path) -> None:
    pg = page.open()
    bad = tmp_path / "notes.txt"
    bad.write_text("hello")
    pg.set_input_files("#log-upload", str(bad))
    wait_for(pg, "document.getElementById('games-message').dataset.kind === 'error'")
    assert (
        pg.inner_text("#games-message")
        == "notes.txt was not opened: file: not a log file (wrong header at byte 0)"
    )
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
    page: Page, tmp_path: Path
) -> None:
    page.page.set_viewport_size({"width": 390, "height": 844})
    pg = open_log(page, tmp_path)
    wait_for(pg, "window.fuzzypassPage.games().moments > 0")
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
    wait_for(pg, "Math.abs(window.fuzzypassPage.games().frame.t - 12) < 1e-6")
    assert page.errors == []


def save_screenshot(path: Path) -> None:
    """Replay mode at 1280x900: the timeline, the grade strip and the moments list, at the best moment.

    TEST-ONLY FAKE as the server until the real games routes are in (then: the real app with a written log).
    """
    s = Server(games_app(FakeGames()))
    s.start()
    try:
        with sync_api.sync_playwright() as p:
            b = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
            page = Page(b, s)
            page.page.set_viewport_size({"width": 1280, "height": 900})
            pg = page.page
            pg.goto(f"{s.url}/")
            pg.wait_for_selector("body[data-ready='1']")
            pg.click("#games-served")
            wait_for(pg, "window.fuzzypassPage.games().moments > 0")
            pg.click("#moments-list li:first-child button")
            wait_for(pg, "!!window.fuzzypassPage.scene() && window.fuzzypassPage.planCurrent()")
            page.idle()
            path.parent.mkdir(parents=True, exist_ok=True)
            pg.screenshot(path=str(path))
            b.close()
            assert page.errors == [], page.errors
    finally:
        s.stop()


if __name__ == "__main__":
    import sys

    if len(sys.argv) == 3 and sys.argv[1] == "--screenshot":
        save_screenshot(Path(sys.argv[2]))
    else:
        sys.exit("usage: python tests/test_page_games.py --screenshot docs/replay.png")


# ---------------------------------------------------------------- the real server (once its games routes are in)

REAL = importlib.util.find_spec("fuzzypass.games") is not None
real_only = pytest.mark.skipif(
    not REAL, reason="the server's games routes (fuzzypass.games) are not in this tree"
)


class LoopbackSender:
    """A moving 6 v 6 game sent to loopback at 60 Hz from a thread: two scenes in turn, a second each."""

    def __init__(self, vision: int, referee: int, seconds: float = 60.0) -> None:
        import dataclasses

        from fuzzypass import random_scenario
        from fuzzypass.world.sources.ssl_synthetic import referee_packet, vision_packets

        self.replace, self.vision_packets, self.referee_packet = (
            dataclasses.replace,
            vision_packets,
            referee_packet,
        )
        self.ports = (vision, referee)
        self.scenes = [random_scenario(seed, "ssl-a", 6) for seed in (3, 4)]
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.stop = threading.Event()
        self.seconds = seconds
        self.thread = threading.Thread(target=self.run, daemon=True)

    def run(self) -> None:
        began = time.monotonic()
        i = 0
        while not self.stop.is_set() and time.monotonic() - began < self.seconds:
            scene = self.scenes[(i // 60) % 2]
            moved = self.replace(scene, team_xy=scene.team_xy + np.array([0.003 * (i % 60), 0.0]))
            now = time.time()
            if i % 6 == 0:
                self.sock.sendto(
                    self.referee_packet("FORCE_START", timestamp=now), ("127.0.0.1", self.ports[1])
                )
            for p in self.vision_packets(moved, cameras=2, frame_number=i, t_capture=now):
                self.sock.sendto(p, ("127.0.0.1", self.ports[0]))
            i += 1
            time.sleep(max(0.0, began + i / 60 - time.monotonic()))

    def __enter__(self) -> LoopbackSender:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop.set()
        self.thread.join(timeout=5)
        self.sock.close()


@real_only
def test_real_live_server_fed_over_loopback_udp(browser: Any) -> None:
    from fuzzypass.decisions import Decider
    from fuzzypass.web.live_feed import LiveFeed
    from fuzzypass.world.live import WorldModel
    from fuzzypass.world.sources.udp import Address

    streams = {"vision": Address("127.0.0.1", 0), "referee": Address("127.0.0.1", 0)}
    feed = LiveFeed(streams, Decider(WorldModel(team="yellow", preset="ssl-a")))
    ports = feed.receiver.bound("vision").port, feed.receiver.bound("referee").port
    s = Server(create_app(live=feed))  # type: ignore[call-arg]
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
            assert fps >= 10  # frames keep coming (the figure is printed; speed is not asserted here)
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


@real_only
def test_real_replay_of_a_written_log(browser: Any, tmp_path: Path) -> None:
    from fuzzypass.world.sources.ssl_game import write_game_log

    served = tmp_path / "served.log"
    write_game_log(str(served), 30.0, players=6, cameras=2, hz=30)
    small = tmp_path / "small.log"
    write_game_log(str(small), 12.0, players=4, cameras=2, hz=30)
    s = Server(create_app(log=str(served)))  # type: ignore[call-arg]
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
        g0, w0 = page.games()["t"], time.perf_counter()
        pg.wait_for_timeout(1200)
        rate = (page.games()["t"] - g0) / (time.perf_counter() - w0)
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


class ServeProcess:
    """``fuzzypass serve ARGS`` in its own process on a free loopback port (as a team runs it)."""

    def __init__(self, *args: str) -> None:
        with socket.socket() as so:
            so.bind(("127.0.0.1", 0))
            self.port = so.getsockname()[1]
        self.url = f"http://127.0.0.1:{self.port}"
        cmd = [
            sys.executable,
            "-c",
            "from fuzzypass.cli import main; main()",
            "serve",
            "--port",
            str(self.port),
        ]
        self.proc = subprocess.Popen([*cmd, *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 60
        while True:
            try:
                with urllib.request.urlopen(f"{self.url}/api/health", timeout=1) as r:
                    if json.load(r)["status"] == "ok":
                        return
            except OSError:
                if time.monotonic() > deadline or self.proc.poll() is not None:
                    self.stop()
                    raise
                time.sleep(0.1)

    def stop(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


@real_only
def test_real_seek_time_on_a_ten_minute_11v11_60hz_log(browser: Any, tmp_path: Path) -> None:
    """The seek, from the browser's request to its answer, while the server computes the grade strip."""
    from fuzzypass.world.sources.ssl_game import write_game_log

    path = tmp_path / "ten.log"
    write_game_log(str(path), 600.0)
    s = ServeProcess("--log", str(path))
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
