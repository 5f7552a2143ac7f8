"""What the browser tests share: Debian's chromium, servers on loopback, pages with their errors collected.

``tests/conftest.py`` puts this folder on ``sys.path``, so the page test files import it as
``pagekit`` (they also run as scripts from this folder, for the README screenshots). Nothing
here imports uvicorn or Playwright until it is used: the test files call :func:`require_browser`
first, which skips them when those are missing.

The fixtures are written once, here, and taken by each page test file as its own
(``browser = pagekit.browser``): :func:`browser` (chromium, one per module), :func:`server` (the
real app in a thread, one per module; a file with another app defines its own ``server``) and
:func:`page` (a fresh page of the module's ``server`` for each test).
"""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

#: The browser the tests drive (never a downloaded one).
CHROMIUM = Path("/usr/bin/chromium")

#: chromium's flags for headless runs on a machine without a display or network.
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


def require_browser() -> Any:
    """Skip the calling test module unless the page can be tested: Debian's chromium, the web extra, Playwright.

    Returns:
        ``playwright.sync_api``.
    """
    if not CHROMIUM.exists():
        pytest.skip(
            "the page tests drive Debian's chromium at /usr/bin/chromium, which is missing",
            allow_module_level=True,
        )
    for name in ("fastapi", "uvicorn"):
        pytest.importorskip(name, reason="the page tests need the web extra (pip install fuzzypass[web])")
    return pytest.importorskip(
        "playwright.sync_api", reason="the page tests need playwright (pip install playwright)"
    )


def free_port() -> int:
    """A free TCP port on 127.0.0.1."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_for(pg: Any, expression: str, arg: Any = None, timeout: float = 30000, polling: Any = "raf") -> Any:
    """``wait_for_function`` under the page's Content-Security-Policy.

    Playwright's own ``wait_for_function`` builds the predicate with ``new Function``, which
    the page's CSP (no ``unsafe-eval``) forbids; here the expression is part of the evaluated
    source itself, and polled with ``requestAnimationFrame`` (or every ``polling`` ms). The
    expression may be a function of ``arg``.
    """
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


def wait_healthy(url: str, seconds: float, alive: Callable[[], bool] = lambda: True) -> None:
    """Wait until ``url`` answers ``/api/health`` (re-raise the last error after ``seconds``, or once not ``alive``)."""
    deadline = time.monotonic() + seconds
    while True:
        try:
            with urllib.request.urlopen(f"{url}/api/health", timeout=1) as r:
                if json.load(r)["status"] == "ok":
                    return
        except OSError:
            if time.monotonic() > deadline or not alive():
                raise
            time.sleep(0.05)


class Server:
    """An app (the real one by default) on 127.0.0.1 in a background thread; also a context manager.

    Args:
        app: The ASGI app (``fuzzypass.web.app.create_app()`` when ``None``).
        graceful: Seconds the server waits for open connections (an event stream) when stopped.
    """

    def __init__(self, app: Any = None, graceful: float | None = None) -> None:
        import uvicorn

        if app is None:
            from fuzzypass.web.app import create_app

            app = create_app()
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        config = uvicorn.Config(app, host="127.0.0.1", port=self.port, log_level="warning")
        if graceful is not None:
            config.timeout_graceful_shutdown = graceful  # type: ignore[assignment]
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)

    def start(self) -> None:
        self.thread.start()
        wait_healthy(self.url, 60)  # up in 0.1 s, 2.7 s for the first (its imports), on a busy machine

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)

    def __enter__(self) -> Server:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def get(self, path: str) -> Any:
        """GET JSON from the server."""
        with urllib.request.urlopen(f"{self.url}{path}", timeout=10) as r:
            return json.load(r)

    def post(self, path: str, body: dict[str, Any]) -> Any:
        """POST JSON to the API (a fresh session: the paper's system)."""
        req = urllib.request.Request(
            f"{self.url}{path}", data=json.dumps(body).encode(), headers={"Content-Type": "application/json"}
        )
        with urllib.request.urlopen(req, timeout=10) as r:
            return json.load(r)


class ServerProcess(Server):
    """``fuzzypass serve ARGS`` in its own process on a free loopback port (as a team runs it).

    Used where timing matters: a server thread in the test's process would share the
    interpreter lock with the test that drives the browser.
    """

    def __init__(self, *args: str, seconds: float = 120.0) -> None:  # up in 5-7 s on a busy machine
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.args = args
        self.seconds = seconds
        self.proc: subprocess.Popen[bytes] | None = None

    def start(self) -> None:
        cmd = [
            sys.executable,
            "-c",
            "from fuzzypass.cli import main; main()",
            "serve",
            "--port",
            str(self.port),
        ]
        self.proc = subprocess.Popen([*cmd, *self.args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        proc = self.proc
        try:
            wait_healthy(self.url, self.seconds, alive=lambda: proc.poll() is None)
        except OSError:
            self.stop()
            raise

    def stop(self) -> None:
        if self.proc is not None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


@contextmanager
def chromium() -> Iterator[Any]:
    """Debian's chromium through Playwright, closed at the end of the ``with`` block."""
    from playwright import sync_api

    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            yield b
        finally:
            b.close()


def launch_browser() -> Iterator[Any]:
    """Debian's chromium through Playwright, closed when the generator ends (a fixture body)."""
    with chromium() as b:
        yield b


class Page:
    """A page of a server with its JavaScript errors and console errors collected."""

    def __init__(self, browser: Any, server: Server) -> None:
        self.server = server
        self.context = browser.new_context(viewport=VIEWPORT, accept_downloads=True)
        self.page = self.context.new_page()
        self.errors: list[str] = []
        self.page.on("pageerror", lambda e: self.errors.append(f"pageerror: {e}"))
        self.page.on(
            "console", lambda m: self.errors.append(f"console: {m.text}") if m.type == "error" else None
        )

    def open(self, scene: dict[str, Any] | None = None) -> Any:
        """Open the page (with ``scene`` in its link, if given) and wait until it is idle."""
        hash_ = "" if scene is None else "#scene=" + urllib.request.quote(json.dumps(scene))
        self.page.goto(f"{self.server.url}/{hash_}")
        self.page.wait_for_selector("body[data-ready='1']")
        self.idle()
        return self.page

    def idle(self) -> None:
        self.page.evaluate("window.fuzzypassPage.idle()")

    def scene(self) -> dict[str, Any]:
        return self.page.evaluate("window.fuzzypassPage.scene()")

    def games(self) -> dict[str, Any]:
        return self.page.evaluate("window.fuzzypassPage.games()")

    def replay_clock(self) -> tuple[float, float]:
        """(replay time, the page's own clock) in seconds, read in one step inside the page.

        A playback rate measured between two such readings leaves out the time a
        reading takes to reach the test, which a loaded machine stretches.
        """
        t, now = self.page.evaluate("[window.fuzzypassPage.games().t, performance.now() / 1000]")
        return float(t), float(now)

    def table(self) -> str:
        return self.page.inner_text("#pass-table tbody")

    def wait_plan_current(self) -> None:
        wait_for(self.page, "window.fuzzypassPage.planCurrent()")
        self.idle()


# ---------------------------------------------------------------- the page tests' fixtures


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """Debian's chromium, one per test module."""
    yield from launch_browser()


@pytest.fixture(scope="module")
def server() -> Iterator[Server]:
    """The real app (``create_app()``) on 127.0.0.1 in a thread, one per test module."""
    with Server() as s:
        yield s


@pytest.fixture
def page(browser: Any, server: Server) -> Iterator[Page]:
    """A fresh page (its own browser context) of the module's ``server``, closed after the test."""
    p = Page(browser, server)
    yield p
    p.context.close()
