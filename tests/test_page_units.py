"""JavaScript unit tests of the page's modules, run in Debian's chromium through Playwright.

The real app runs in-process (uvicorn in a thread on a free loopback port), as in
``test_page.py``. A blank page on that origin imports each ``tests/js/*.test.js`` file, served
from this folder by Playwright's request routing under ``/__js_tests__/``; the test files import
the page's modules from ``/static/js/`` and register cases with ``tests/js/harness.js``.

Every case is its own pytest test (``test_js_case[<file>::<name>]``): the cases are found by
reading the files (``test("name", ...)`` with a plain string name), run once per file in a fresh
page, and looked up by name. ``test_every_js_case_is_collected`` fails when the browser ran a case
that the file reading missed (or the other way round), so none is skipped unseen.
"""

from __future__ import annotations

import json
import mimetypes
import re
import urllib.request
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

import pagekit
from pagekit import Server, require_browser

require_browser()

# the shared fixtures (tests/pagekit.py): chromium and the real app, once for the module
browser = pagekit.browser
server = pagekit.server

JS_DIR = Path(__file__).parent / "js"
PREFIX = "/__js_tests__/"
RUNNER = "<!doctype html><meta charset='utf-8'><title>fuzzypass JS unit tests</title><body></body>"
CASE = re.compile(r"""^\s*test\(\s*(["'])(.+?)\1\s*,""", re.MULTILINE)


def js_files() -> list[str]:
    return sorted(p.name for p in JS_DIR.glob("*.test.js"))


def declared_cases(name: str) -> list[str]:
    """The case names a test file declares, in order."""
    return [m.group(2) for m in CASE.finditer((JS_DIR / name).read_text("utf-8"))]


CASES = [(f, case) for f in js_files() for case in declared_cases(f)]


def serve_tests_folder(route: Any) -> None:
    """Answer ``/__js_tests__/...`` from ``tests/js`` (the runner page for the folder itself)."""
    path = urllib.request.url2pathname(route.request.url.split(PREFIX, 1)[1].split("?")[0])
    if path in ("", "runner.html"):
        route.fulfill(status=200, content_type="text/html; charset=utf-8", body=RUNNER)
        return
    file = (JS_DIR / path).resolve()
    if file.parent != JS_DIR.resolve() or not file.is_file():
        route.fulfill(status=404, content_type="text/plain", body=f"no {path} in tests/js")
        return
    kind = "text/javascript" if file.suffix == ".js" else mimetypes.guess_type(file.name)[0] or "text/plain"
    route.fulfill(status=200, content_type=f"{kind}; charset=utf-8", body=file.read_text("utf-8"))


RUN_FILE = """async file => {
  const harness = await import(PREFIX + 'harness.js');
  await import(PREFIX + file);
  return await harness.run();
}""".replace("PREFIX", json.dumps(PREFIX))


@pytest.fixture(scope="module")
def js_results(browser: Any, server: Server) -> Callable[[str], dict[str, Any]]:
    """``results(file)``: that file's cases run in a fresh page, by name (run once per file)."""
    done: dict[str, dict[str, Any]] = {}

    def results(file: str) -> dict[str, Any]:
        if file not in done:
            context = browser.new_context()
            context.route(f"{server.url}{PREFIX}**", serve_tests_folder)
            page = context.new_page()
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(f"pageerror: {e}"))
            page.on("console", lambda m: errors.append(f"console: {m.text}") if m.type == "error" else None)
            page.goto(f"{server.url}{PREFIX}runner.html")
            try:
                ran = page.evaluate(RUN_FILE, file)
            finally:
                context.close()
            done[file] = {
                "cases": {r["name"]: r for r in ran},
                "order": [r["name"] for r in ran],
                "errors": errors,
            }
        return done[file]

    return results


@pytest.mark.parametrize(("file", "name"), CASES, ids=[f"{f}::{n}" for f, n in CASES])
def test_js_case(js_results: Callable[[str], dict[str, Any]], file: str, name: str) -> None:
    ran = js_results(file)
    case = ran["cases"].get(name)
    assert case is not None, f"{file}: the case {name!r} was declared but did not run"
    if not case["ok"]:
        pytest.fail(f"{file} › {name}\n{case['error']}", pytrace=False)


@pytest.mark.parametrize("file", js_files())
def test_every_js_case_is_collected(js_results: Callable[[str], dict[str, Any]], file: str) -> None:
    ran = js_results(file)
    assert ran["order"] == declared_cases(file), "the cases that ran are not the ones read from the file"
    assert ran["errors"] == []


def test_there_are_js_tests() -> None:
    assert len(js_files()) >= 4 and len(CASES) >= 40
