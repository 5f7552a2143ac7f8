"""The simulation page in a real browser: Playwright driving Debian's chromium against the real server.

The server runs in-process (uvicorn in a thread) on a free loopback port (the 60 Hz latency
measurement starts ``fuzzypass serve`` in its own process). No browser is
downloaded: the module is skipped when ``/usr/bin/chromium`` is missing.

``python tests/test_page.py --screenshot docs/simulator.png`` saves the README screenshots
(a planned ssl-a scene with every overlay on, the rivals too, 1280x800, and the key opened,
``simulator-key.png``); it is not part of the test run.
"""

from __future__ import annotations

import json
import re
import statistics
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pagekit
from pagekit import Page, Server, ServerProcess, chromium, require_browser, wait_for

require_browser()

# the shared fixtures (tests/pagekit.py): chromium and the real app per module, a page per test
browser = pagekit.browser
server = pagekit.server
page = pagekit.page

BROKEN_FIS = """[System]
Name='broken'
Type='mamdani'
NumInputs=four
NumOutputs=1
"""


def seeded_scene(server: Server, seed: int = 11, preset: str = "paper") -> dict[str, Any]:
    return server.post("/api/random", {"seed": seed, "preset": preset})["scenario"]


def fmt(v: float | None, d: int = 2) -> str:
    """The page's number format (unicode minus, infinity for null)."""
    if v is None:
        return "∞"
    s = f"{v:.{d}f}"
    return ("0." + "0" * d if s.lstrip("-") == "0." + "0" * d else s).replace("-", "−")


def fmt_point(p: list[float], d: int = 2) -> str:
    return f"({fmt(p[0], d)}, {fmt(p[1], d)})"


def free_teammate(pg: Any, scene: dict[str, Any]) -> int:
    """A teammate other than the possessor whose robot is on top at its own centre (so it can be grabbed)."""
    for p in scene["team"]:
        if p["id"] == scene["possessor"]:
            continue
        on_top = pg.evaluate(
            """id => { const g = document.getElementById('robot-me-' + id); const b = g.getBoundingClientRect();
                 const hit = document.elementFromPoint(b.x + b.width / 2, b.y + b.height / 2);
                 return !!hit && hit.closest('.robot') === g; }""",
            p["id"],
        )
        if on_top:
            return int(p["id"])
    raise AssertionError("no teammate can be grabbed")


# ---------------------------------------------------------------- tests


def test_page_loads_without_errors(page: Page) -> None:
    pg = page.open()
    scene = page.scene()
    assert pg.locator("#field .robot[data-side='me']").count() == len(scene["team"])
    assert pg.locator("#field .robot[data-side='rival']").count() == len(scene["opponents"])
    assert pg.locator(f"#robot-me-{scene['possessor']}.possessor").count() == 1
    assert pg.locator("#ball").count() == 1
    assert pg.inner_text("#best-player").startswith("me ")
    assert pg.locator("#mf-plots figure").count() == 5
    assert pg.locator("#rules-list li").count() == 42
    assert pg.locator("#rv-rules tbody tr").count() == 42
    for label in ("Random Positioning", "Calculate", "send to DEST", "send to best DEST", "SET"):
        assert pg.get_by_role("button", name=label, exact=True).count() == 1
    assert page.errors == []


def test_random_positioning_and_calculate_match_the_api(page: Page, server: Server) -> None:
    pg = page.open()
    pg.select_option("#preset", "ssl-b")
    pg.select_option("#players", "4")
    pg.fill("#random-seed", "7")
    pg.click("#random-positioning")
    wait_for(pg, "window.fuzzypassPage.scene().field === 'ssl-b'")
    pg.click("#calculate")
    page.wait_plan_current()
    scene = page.scene()
    assert scene == server.post("/api/random", {"preset": "ssl-b", "players": 4, "seed": 7})["scenario"]
    assert pg.inner_text("#random-seed-used") == "seed 7"
    plan = server.post("/api/plan", {"scenario": scene})
    best = plan["best"]
    assert pg.inner_text("#best-player") == f"me {best['receiver']}"
    assert pg.inner_text("#best-point") == fmt_point(best["pass_point"])
    assert pg.inner_text("#best-grade") == f"{fmt(best['grade'])} (static {fmt(best['static_grade'])})"
    assert fmt_point(best["pass_point"]) in pg.inner_text("#best-move")
    rows = pg.locator("#pass-table tbody tr")
    assert rows.count() == len(plan["options"]) == len(scene["team"]) - 1
    for i, o in enumerate(plan["options"]):
        row = rows.nth(i)
        assert row.get_attribute("data-receiver") == str(o["receiver"])
        cells = row.locator("td").all_inner_texts()
        assert cells[0].strip() == fmt(o["grade"])
        assert cells[1] == fmt(o["static_grade"])
        assert cells[2] == fmt_point(o["pass_point"])
        assert cells[4:] == [
            fmt(o["inputs"][k]) for k in ("distance", "line_danger", "receiver_danger", "goal_distance")
        ]
    # the Destination row is marked; another Destination moves the mark and the Rule Viewer
    other = plan["options"][-1]
    pg.select_option("#destination", str(other["receiver"]))
    dest_row = pg.locator("#pass-table tbody tr.dest")
    assert dest_row.count() == 1
    assert dest_row.get_attribute("data-receiver") == str(other["receiver"])
    assert "DEST" in dest_row.inner_text()
    wait_for(
        pg,
        "r => document.querySelector('#rv-subject').textContent.includes('me ' + r)",
        arg=other["receiver"],
    )
    page.idle()
    explain = server.post(
        "/api/pass", {"scenario": scene, "receiver": other["receiver"], "pass_point": other["pass_point"]}
    )
    assert pg.inner_text("#rv-grade").startswith(f"pass_grade = {fmt(explain['explain']['outputs'][0])}")
    firing = [r for r in explain["explain"]["rules"] if r["firing"] > 0]
    assert pg.locator("#rv-rules tbody tr.fires").count() == len(firing)
    assert page.errors == []


def test_position_setting_and_sliders(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server)
    pg = page.open(scene0)
    rid = next(p["id"] for p in scene0["team"] if p["id"] != scene0["possessor"])
    before = page.table()
    # bad values are flagged beside their box and the scene stays as it was
    pg.fill(f"#me-{rid}-x", "abc")
    pg.fill("#rival-1-y", "99")
    pg.click("#set")
    assert pg.inner_text(f"#me-{rid}-x-error") == "not a number"
    assert "outside the field" in pg.inner_text("#rival-1-y-error")
    assert page.scene() == scene0
    # a good value moves the robot and the table follows
    pg.fill(f"#me-{rid}-x", "-6.5")
    pg.fill("#rival-1-y", str(scene0["opponents"][0]["y"]))
    pg.click("#set")
    assert pg.inner_text(f"#me-{rid}-x-error") == ""
    page.wait_plan_current()
    assert pg.get_attribute(f"#robot-me-{rid}", "data-x") == "-6.5"
    assert pg.get_attribute(f"#robot-me-{rid}", "transform").startswith("translate(-6.5 ")
    after_set = page.table()
    assert after_set != before
    # sliders: the scene follows each step of the slider
    pg.select_option("#slider-player", f"me-{rid}")
    y0 = float(pg.get_attribute(f"#robot-me-{rid}", "data-y"))
    pg.focus("#slider-y")
    ys = []
    for _ in range(6):
        pg.keyboard.press("ArrowUp" if y0 < 0 else "ArrowDown")
        ys.append(float(pg.get_attribute(f"#robot-me-{rid}", "data-y")))
    assert len(set(ys)) == 6
    assert abs(abs(ys[-1] - y0) - 0.3) < 0.051
    page.wait_plan_current()
    assert page.table() != after_set
    # keyboard on the field: the selected player moves 0.1 m per arrow key
    pg.focus(f"#robot-me-{rid}")
    x0 = page.scene()["team"][[p["id"] for p in scene0["team"]].index(rid)]["x"]
    pg.keyboard.press("ArrowRight")
    x1 = page.scene()["team"][[p["id"] for p in scene0["team"]].index(rid)]["x"]
    assert abs(x1 - x0 - 0.1) < 1e-6
    assert pg.get_attribute(f"#robot-me-{rid}", "tabindex") == "0"  # the one tab stop on the field
    pg.keyboard.press("n")
    assert pg.evaluate("document.activeElement.id") != f"robot-me-{rid}"
    assert pg.get_attribute(f"#robot-me-{rid}", "tabindex") == "-1"
    assert page.errors == []


def test_drag_updates_table_and_latency(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server, seed=3)
    pg = page.open(scene0)
    rid = free_teammate(pg, scene0)
    before = page.table()
    box = pg.locator(f"#robot-me-{rid} .body").bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    direction = 1 if cx < 640 else -1
    pg.mouse.move(cx, cy)
    pg.mouse.down()
    # one continuous drag: moves come faster than plans, requests coalesce
    t0 = time.perf_counter()
    pg.mouse.move(cx + direction * 150, cy + 40, steps=30)
    fast_python = time.perf_counter() - t0
    page.wait_plan_current()
    n_fast = len(pg.evaluate("window.fuzzypassPage.stats.dragLatencies"))
    # then moves one at a time, each waiting for its table (measured in the page and from here)
    python_ms = []
    for i in range(1, 11):
        v = pg.evaluate("window.fuzzypassPage.version()")
        t = time.perf_counter()
        pg.mouse.move(cx + direction * (150 + 8 * i), cy + 40)
        wait_for(pg, "v => window.fuzzypassPage.stats.renderedVersion > v", arg=v, polling="raf")
        python_ms.append((time.perf_counter() - t) * 1000)
    pg.mouse.up()
    page.idle()
    assert page.table() != before
    moved = next(p for p in page.scene()["team"] if p["id"] == rid)
    start = next(p for p in scene0["team"] if p["id"] == rid)
    assert abs(moved["x"] - start["x"]) > 1.0
    stats = pg.evaluate("window.fuzzypassPage.stats")
    lat = stats["dragLatencies"]
    paint = stats["dragPaintLatencies"]
    assert len(lat) >= 10 + n_fast >= 11

    def summary(xs: list[float]) -> str:
        xs = sorted(xs)
        return f"n={len(xs)} median {statistics.median(xs):.1f} ms, p90 {xs[int(0.9 * (len(xs) - 1))]:.1f} ms, max {xs[-1]:.1f} ms"

    print(
        "\ndrag latency, pointermove -> table rendered with that position or a newer one (page clock):"
        f"\n  continuous drag (30 steps in {fast_python * 1000:.0f} ms, requests coalesced): {summary(lat[:n_fast])}"
        f"\n  single moves: {summary(lat[n_fast:])}; to the next frame: {summary(paint[n_fast:])}"
        f"\n  single moves timed from Python (CDP round trip included): {summary(python_ms)}"
    )
    # every move answered in time: the slowest measured 0.36 s at best (0.9 s with the cores busy);
    # bound 5 s (a move never answered fails the wait for its table instead)
    assert max(lat) < 5000
    assert page.errors == []


def test_drag_latency_60hz_11v11(browser: Any) -> None:
    """Pointer moves at 60 Hz on 11 v 11 against a server in its own process: printed, not asserted.

    The figure is pointer event -> table rendered with that position or a newer one (page clock),
    target p90 <= 50 ms. It depends on the machine; the test asserts only that every move is
    answered, the newest position wins, and nothing errs.
    """
    srv = ServerProcess()
    srv.start()
    try:
        page = Page(browser, srv)
        scene11 = srv.post("/api/random", {"seed": 3, "players": 11})["scenario"]
        pg = page.open(scene11)
        rid = free_teammate(pg, scene11)
        box = pg.locator(f"#robot-me-{rid} .body").bounding_box()
        cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        direction = 1 if cx < 640 else -1
        lat11: list[float] = []
        for rnd in range(3):
            n0 = len(pg.evaluate("window.fuzzypassPage.stats.dragLatencies"))
            d = direction if rnd % 2 == 0 else -direction
            box = pg.locator(f"#robot-me-{rid} .body").bounding_box()
            cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
            x0 = next(p for p in page.scene()["team"] if p["id"] == rid)["x"]
            pg.mouse.move(cx, cy)
            pg.mouse.down()
            t_next = time.perf_counter()
            for i in range(1, 61):
                pg.mouse.move(cx + d * 2.5 * i, cy + 0.5 * i)
                t_next += 1 / 60
                time.sleep(max(0.0, t_next - time.perf_counter()))
            page.wait_plan_current()
            pg.mouse.up()
            page.idle()
            got = pg.evaluate("window.fuzzypassPage.stats.dragLatencies")[n0:]
            assert len(got) >= 55  # every move answered by a plan of its scene or a newer one
            lat11 += got
            # the newest position won: the robot followed the pointer and the table is its scene's plan
            x1 = next(p for p in page.scene()["team"] if p["id"] == rid)["x"]
            assert (x1 - x0) * d > 1.0
            assert pg.evaluate("window.fuzzypassPage.planCurrent()")
        lat11.sort()
        print(
            f"\ndrag latency at 60 Hz, 11 v 11 (3 drags of 60 moves, server in its own process): "
            f"p50 {statistics.median(lat11):.1f} p90 {lat11[int(0.9 * (len(lat11) - 1))]:.1f} "
            f"max {lat11[-1]:.1f} ms (target p90 <= 50 ms)"
        )
        assert page.errors == []
        page.context.close()
    finally:
        srv.stop()


def test_send_to_best_dest(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server, seed=5)
    pg = page.open(scene0)
    plan = server.post("/api/plan", {"scenario": scene0})
    pg.click(".sim-options summary")
    pg.fill("#sim-seed", "42")
    pg.select_option("#anim-speed", "2")
    pg.click("#send-best")
    wait_for(
        pg,
        "['completed', 'intercepted', 'out'].includes(document.querySelector('#outcome').dataset.outcome)",
        timeout=20000,
    )
    text = pg.inner_text("#outcome")
    best = plan["best"]
    sim = server.post(
        "/api/simulate",
        {"scenario": scene0, "receiver": best["receiver"], "pass_point": best["pass_point"], "seed": 42},
    )
    expected = {
        "completed": "completed",
        "intercepted": f"intercepted by rival {sim['interceptor']}",
        "out": "out",
    }
    assert text.startswith(expected[sim["outcome"]])
    assert "seed 42" in text
    page.idle()
    scene1 = page.scene()
    if sim["outcome"] == "completed":
        assert scene1["possessor"] == best["receiver"]
        me = next(p for p in scene1["team"] if p["id"] == best["receiver"])
        assert abs(me["x"] - sim["point"][0]) < 2e-3 and abs(me["y"] - sim["point"][1]) < 2e-3
        assert pg.locator(f"#robot-me-{best['receiver']}.possessor").count() == 1
    else:
        assert scene1 == scene0
    # send to DEST: the Destination's pass
    pg.click("#send-dest")
    wait_for(pg, "document.querySelector('#outcome').dataset.outcome === 'running'")
    wait_for(
        pg,
        "['completed', 'intercepted', 'out'].includes(document.querySelector('#outcome').dataset.outcome)",
        timeout=20000,
    )
    assert "seed 42" in pg.inner_text("#outcome")
    assert page.errors == []


def test_broken_fis_upload_keeps_the_system(page: Page, server: Server) -> None:
    pg = page.open()
    shown = pg.inner_text("#system-source")
    assert shown.startswith("paper")
    pg.set_input_files(
        "#fis-upload", files=[{"name": "broken.fis", "mimeType": "text/plain", "buffer": BROKEN_FIS.encode()}]
    )
    wait_for(pg, "document.querySelector('#fis-error').textContent.length > 0")
    err = pg.inner_text("#fis-error")
    assert "broken.fis, line 4" in err
    assert pg.get_attribute("#fis-error", "data-line") == "4"
    assert pg.inner_text("#system-source") == shown
    assert pg.evaluate("fetch('/api/system').then(r => r.json()).then(s => s.source)") == "paper"
    # the browser logs the 400 itself; nothing else may be logged
    assert [e for e in page.errors if "status of 400" not in e] == []
    # a good file (the current one, downloaded) replaces the system for this session
    with pg.expect_download() as dl:
        pg.click("#fis-download")
    fis = Path(dl.value.path()).read_text()
    assert "[System]" in fis
    pg.set_input_files(
        "#fis-upload", files=[{"name": "copy.fis", "mimeType": "text/plain", "buffer": fis.encode()}]
    )
    wait_for(pg, "document.querySelector('#system-source').textContent.startsWith('uploaded: copy.fis')")
    assert pg.inner_text("#fis-error") == ""


def test_a_large_uploaded_system_says_how_many_rules_are_not_listed(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server))
    paper = (Path(__file__).parents[1] / "src" / "fuzzypass" / "data" / "pass.fis").read_text()
    head, _, rules = paper.partition("[Rules]\n")
    lines = [ln for ln in rules.splitlines() if ln.strip()]
    many = (lines * 50)[:2000]
    text = head.replace(f"NumRules={len(lines)}", "NumRules=2000") + "[Rules]\n" + "\n".join(many) + "\n"
    pg.set_input_files(
        "#fis-upload", files=[{"name": "many.fis", "mimeType": "text/plain", "buffer": text.encode()}]
    )
    wait_for(pg, "document.querySelector('#system-source').textContent.startsWith('uploaded: many.fis')")
    more = pg.locator("#fuzzy-system li[data-more]")
    assert more.get_attribute("data-more") == "1500"
    assert "1,500 more rules" in more.inner_text()
    page.idle()
    wait_for(pg, "document.querySelector('#rv-rules tr.more') !== null")
    assert pg.get_attribute("#rv-rules tr.more", "data-more") == "1500"
    assert page.errors == []


def test_overlays_toggle(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, seed=9))
    assert pg.get_attribute("#layer-passes", "visibility") == "visible"
    assert pg.locator("#layer-passes line.pass-line").count() == 4
    pg.uncheck("#overlay-lines")
    assert pg.get_attribute("#layer-passes", "visibility") == "hidden"
    pg.check("#overlay-lines")
    assert pg.get_attribute("#layer-passes", "visibility") == "visible"

    assert pg.get_attribute("#layer-disks", "visibility") == "hidden"
    pg.check("#overlay-disks")
    assert pg.get_attribute("#layer-disks", "visibility") == "visible"
    assert pg.locator("#layer-disks circle.disk").count() == 4
    assert pg.locator("#layer-disks circle.candidate").count() > 20
    pg.uncheck("#overlay-disks")
    assert pg.get_attribute("#layer-disks", "visibility") == "hidden"

    assert pg.get_attribute("#layer-heatmap", "visibility") == "hidden"
    pg.check("#overlay-heatmap")
    wait_for(pg, "document.querySelector('#layer-heatmap').getAttribute('visibility') === 'visible'")
    assert pg.get_attribute("#layer-heatmap", "href").startswith("data:image/png")
    assert pg.locator("#grade-legend .legend-bar").is_visible()
    pg.uncheck("#overlay-heatmap")
    assert pg.get_attribute("#layer-heatmap", "visibility") == "hidden"
    assert page.errors == []


def test_scene_download_upload_and_reload(page: Page, server: Server, tmp_path: Path) -> None:
    scene0 = seeded_scene(server, seed=21, preset="ssl-a")
    pg = page.open(scene0)
    assert page.scene() == scene0
    with pg.expect_download() as dl:
        pg.click("#scene-download")
    assert json.loads(Path(dl.value.path()).read_text()) == scene0
    # upload another scene; a broken one is refused and the scene stays
    scene1 = seeded_scene(server, seed=22)
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene1))
    pg.set_input_files("#scene-upload", str(path))
    wait_for(pg, "window.fuzzypassPage.scene().field === 'paper'")
    assert page.scene() == scene1
    bad = dict(scene1, possessor=99)
    pg.set_input_files(
        "#scene-upload",
        files=[{"name": "bad.json", "mimeType": "application/json", "buffer": json.dumps(bad).encode()}],
    )
    wait_for(pg, "document.querySelector('#scene-error').textContent.length > 0")
    assert "bad.json" in pg.inner_text("#scene-error")
    assert page.scene() == scene1
    # the scene survives a reload, with and without the address
    wait_for(pg, "location.hash === window.fuzzypassPage.link()")
    pg.reload()
    pg.wait_for_selector("body[data-ready='1']")
    assert page.scene() == scene1
    pg.goto(server.url + "/")
    pg.wait_for_selector("body[data-ready='1']")
    assert page.scene() == scene1
    assert [e for e in page.errors if "status of 422" not in e] == []


def test_page_builds_from_the_model(page: Page, server: Server) -> None:
    """Table columns, presets, players and the kick error box come from /api/model: a model with
    a fifth input shows a fifth column (cells from the plan's ``inputs``) with no page change."""
    with urllib.request.urlopen(f"{server.url}/api/model", timeout=10) as r:
        model = json.load(r)
    model["inputs"].append(
        {
            "name": "keeper_distance",
            "label": "keeper distance",
            "short": "keep",
            "unit": "m",
            "universe": [0.0, 18.0],
            "description": "distance from the pass point to their keeper (m)",
        }
    )
    model["kick_sigma_deg"] = 3.5
    model["presets"]["tiny"] = {
        "length": 6.0,
        "width": 4.0,
        "goal_width": 0.8,
        "default_players": 3,
        "max_players": 4,
    }
    pg = page.page
    pg.route(
        "**/api/model",
        lambda route: route.fulfill(status=200, content_type="application/json", body=json.dumps(model)),
    )

    def plan_with_a_fifth_input(route: Any) -> None:
        response = route.fetch()
        body = response.json()
        for i, o in enumerate(body["options"]):
            o["inputs"]["keeper_distance"] = 1.25 + i
        route.fulfill(response=response, body=json.dumps(body))

    pg.route("**/api/plan", plan_with_a_fifth_input)
    page.open(seeded_scene(server, seed=11))
    heads = pg.locator("#pass-table thead th")
    assert heads.all_inner_texts()[5:] == [v["short"] for v in model["inputs"]]
    assert [heads.nth(5 + i).get_attribute("title") for i in range(5)] == [
        v["description"] for v in model["inputs"]
    ]
    rows = pg.locator("#pass-table tbody tr")
    assert rows.count() == 4
    for i in range(rows.count()):
        cells = rows.nth(i).locator("td").all_inner_texts()
        assert len(cells) == 4 + len(model["inputs"])
        assert cells[-1] == fmt(1.25 + i)
    assert pg.input_value("#kick-sigma") == "3.5"
    assert pg.locator("#preset option").evaluate_all("os => os.map(o => o.value)") == list(model["presets"])
    assert pg.locator("#preset option[value='tiny']").text_content() == "tiny 6 × 4"
    pg.select_option("#preset", "tiny")
    assert pg.locator("#players option").evaluate_all("os => os.map(o => o.value)") == ["2", "3", "4"]
    assert pg.input_value("#players") == "3"
    assert pg.inner_text("#grade-legend .legend-ticks").split() == ["0", "5", "10", "15", "20"]
    assert page.errors == []


def test_broken_scene_link_is_reported(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server, seed=21)
    page.open(scene0)
    pg = page.context.new_page()  # same storage: the stored scene is scene0
    pg.goto(f"{server.url}/#scene=%7B%22team%22%3A")
    pg.wait_for_selector("body[data-ready='1']")
    assert pg.evaluate("window.fuzzypassPage.scene()") == scene0
    status = pg.inner_text("#status")
    assert "scene link is broken" in status and "saved scene was used" in status


# ---------------------------------------------------------------- issue 9

SMALL_SCENE: dict[str, Any] = {
    "field": "paper",
    "possessor": 1,
    "team": [{"id": 1, "x": -3.0, "y": 0.5}, {"id": 2, "x": 1.25, "y": -2.0}, {"id": 3, "x": 4.0, "y": 3.0}],
    "opponents": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 2, "x": 5.5, "y": -1.0}],
    "speeds": {"ball": 5.0, "robot": 1.0},
}


def small_scene(server: Server) -> dict[str, Any]:
    scene = json.loads(json.dumps(SMALL_SCENE))
    scene["speeds"] = server.post("/api/random", {"seed": 1})["scenario"]["speeds"]
    return scene


def centre(pg: Any, key: str) -> tuple[float, float]:
    b = pg.locator(f"#robot-{key}").bounding_box()
    return b["x"] + b["width"] / 2, b["y"] + b["height"] / 2


def test_item1_overlapping_set_is_refused(page: Page, server: Server) -> None:
    scene0 = small_scene(server)
    pg = page.open(scene0)
    radius = pg.evaluate("fetch('/api/model').then(r => r.json()).then(m => m.robot_radius)")
    # dragging a robot onto another is refused with a message; the robot stays clear
    x0, y0 = centre(pg, "rival-2")
    x1, y1 = centre(pg, "me-3")
    pg.mouse.move(x0, y0)
    pg.mouse.down()
    for i in range(1, 11):
        pg.mouse.move(x0 + (x1 - x0) * i / 10, y0 + (y1 - y0) * i / 10)
    pg.mouse.up()
    page.idle()
    status = pg.inner_text("#status")
    assert "rival 2 not moved" in status and "overlap" in status
    s = page.scene()
    r2, me3 = s["opponents"][1], s["team"][2]
    assert ((r2["x"] - me3["x"]) ** 2 + (r2["y"] - me3["y"]) ** 2) ** 0.5 >= 2 * radius - 1e-9
    assert r2 != scene0["opponents"][1], "the drag moved it as far as it could"
    # a rival typed onto the possessor's spot is refused beside its box
    scene1 = page.scene()
    pg.fill("#rival-1-x", "-3")
    pg.fill("#rival-1-y", "0.5")
    pg.click("#set")
    msg = pg.inner_text("#rival-1-x-error")
    assert "rival 1" in msg and "me 1" in msg and "overlap" in msg
    assert pg.get_attribute("#rival-1-x", "aria-invalid") == "true"
    assert "unchanged" in pg.inner_text("#set-status")
    assert page.scene() == scene1
    # two radii apart is fine
    pg.fill("#rival-1-x", str(round(-3 + 2 * radius + 0.001, 3)))
    pg.click("#set")
    assert pg.inner_text("#rival-1-x-error") == ""
    page.wait_plan_current()
    assert page.scene()["opponents"][0]["y"] == 0.5
    assert page.errors == []


def dest_badges(pg: Any) -> dict[str, Any]:
    return pg.evaluate(
        """() => ({
            box: document.querySelector('#destination').value,
            table: [...document.querySelectorAll('#pass-table tbody tr')].filter(r => r.querySelector('.dest-badge:not([hidden])'))
                .map(r => r.dataset.receiver),
            field: [...document.querySelectorAll('#field .robot.dest')].map(g => g.id),
        })"""
    )


def test_item2_results_of_an_older_scene_are_marked(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, seed=5))
    assert pg.inner_text("#best-stale") == "" and pg.inner_text("#rv-stale") == ""
    pg.uncheck("#live")
    # Random Positioning with live off: the old scene's results leave or say they are out of date
    old_best = pg.inner_text("#best-player")
    pg.fill("#random-seed", "8")
    pg.click("#random-positioning")
    wait_for(pg, "window.fuzzypassPage.version() > 1")
    page.idle()
    assert "out of date — press Calculate" in pg.inner_text("#best-stale")
    assert pg.is_visible("#best-stale")
    assert pg.inner_text("#best-player") in ("—", old_best)
    assert pg.locator("#pass-table tbody tr").count() == 0 or "out of date" in pg.inner_text("#table-stale")
    assert "out of date — press Calculate" in pg.inner_text("#rv-stale") or pg.inner_text("#rv-grade") == ""
    b = dest_badges(pg)
    assert b["field"] == [f"robot-me-{b['box']}"]
    assert b["table"] in ([], [b["box"]])
    # Calculate: current again, the badges on the Destination
    pg.click("#calculate")
    page.wait_plan_current()
    assert pg.inner_text("#best-stale") == "" and pg.inner_text("#table-stale") == ""
    assert pg.inner_text("#rv-stale") == ""
    b = dest_badges(pg)
    assert b["table"] == [b["box"]] and b["field"] == [f"robot-me-{b['box']}"]
    # a move with live off: the plan and the Rule Viewer say they are out of date
    scene = page.scene()
    rid = free_teammate(pg, scene)
    pg.focus(f"#robot-me-{rid}")
    pg.keyboard.press("ArrowUp")
    assert "out of date — press Calculate" in pg.inner_text("#best-stale")
    assert "out of date — press Calculate" in pg.inner_text("#table-stale")
    assert "out of date" in pg.inner_text("#rv-stale")
    assert "stale" in (pg.get_attribute("#rule-viewer", "class") or "")
    # another Destination while out of date: the table's DEST badge follows the box
    other = next(p["id"] for p in scene["team"] if p["id"] not in (scene["possessor"], int(b["box"])))
    pg.select_option("#destination", str(other))
    page.idle()
    b = dest_badges(pg)
    assert b["box"] == str(other) and b["table"] == [str(other)] and b["field"] == [f"robot-me-{other}"]
    assert page.errors == []


def send_and_wait(pg: Any, which: str = "#send-dest") -> str:
    pg.evaluate("delete document.querySelector('#outcome').dataset.outcome")
    pg.click(which)
    wait_for(
        pg,
        "['completed', 'intercepted', 'out', 'stopped'].includes(document.querySelector('#outcome').dataset.outcome)",
        timeout=20000,
    )
    return str(pg.inner_text("#outcome"))


def test_item2_rule_viewer_is_marked_during_a_drag(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server, seed=3)
    pg = page.open(scene0)
    pg.check("#overlay-heatmap")
    page.idle()
    assert pg.inner_text("#rv-stale") == "" and pg.inner_text("#heatmap-stale") == ""
    rid = free_teammate(pg, scene0)
    cx, cy = centre(pg, f"me-{rid}")
    pg.mouse.move(cx, cy)
    pg.mouse.down()
    for i in range(1, 6):
        pg.mouse.move(cx - 10 * i, cy + 5 * i)
    page.idle()
    # the plan follows the drag; the Rule Viewer waits for its end, and says so
    assert "out of date" in pg.inner_text("#rv-stale")
    assert "stale" in (pg.get_attribute("#rule-viewer", "class") or "")
    pg.mouse.up()
    page.idle()
    assert pg.inner_text("#rv-stale") == ""
    assert "stale" not in (pg.get_attribute("#rule-viewer", "class") or "")
    assert pg.inner_text("#heatmap-stale") == ""
    assert page.errors == []


def test_item3_empty_kick_sigma_means_the_default(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server, seed=5)
    pg = page.open(scene0)
    sigma = pg.evaluate("fetch('/api/model').then(r => r.json()).then(m => m.kick_sigma_deg)")
    assert sigma > 0
    pg.click(".sim-options summary")
    pg.select_option("#anim-speed", "2")
    pg.fill("#sim-seed", "42")
    pg.fill("#kick-sigma", "")
    dest = int(pg.input_value("#destination"))
    plan = server.post("/api/plan", {"scenario": scene0})
    opt = next(o for o in plan["options"] if o["receiver"] == dest)
    text = send_and_wait(pg)
    sim = server.post(
        "/api/simulate",
        {"scenario": scene0, "receiver": dest, "pass_point": opt["pass_point"], "seed": 42},
    )
    assert f"kick error {fmt(sim['kick_error_deg'])}°" in text
    assert abs(sim["kick_error_deg"]) > 0.005
    assert f"(σ {fmt(sigma)}°, the default)" in text
    # a typed σ is said too; a bad one is refused beside its box
    page.idle()
    pg.fill("#kick-sigma", "abc")
    pg.click("#send-dest")
    assert "not a number" in pg.inner_text("#kick-sigma-error")
    assert "nothing was sent" in pg.inner_text("#outcome")
    pg.fill("#kick-sigma", "0")
    text = send_and_wait(pg)
    assert "(σ 0.00°)" in text and pg.inner_text("#kick-sigma-error") == ""
    assert page.errors == []


def test_item5_a_pass_keeps_the_runners_and_can_be_undone(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server, seed=1)
    pg = page.open(scene0)
    plan = server.post("/api/plan", {"scenario": scene0})
    best = plan["best"]
    sim = server.post(
        "/api/simulate",
        {
            "scenario": scene0,
            "receiver": best["receiver"],
            "pass_point": best["pass_point"],
            "seed": 1,
            "kick_sigma_deg": 0,
        },
    )
    assert sim["outcome"] == "completed"
    assert pg.is_disabled("#undo-pass")
    pg.click(".sim-options summary")
    pg.select_option("#anim-speed", "2")
    pg.fill("#sim-seed", "1")
    pg.fill("#kick-sigma", "0")
    send_and_wait(pg, "#send-best")
    page.idle()
    scene1 = page.scene()
    speed = scene0["speeds"]["robot"]
    for r in sim["runs"]:
        side = scene1[r["side"]]
        q = next(p for p in side if p["id"] == r["id"])
        dx, dy = r["target"][0] - r["start"][0], r["target"][1] - r["start"][1]
        d = (dx * dx + dy * dy) ** 0.5
        s = min(d, speed * sim["time"])
        want = [r["start"][0] + dx / d * s, r["start"][1] + dy / d * s] if d > 0 else r["start"]
        if r["side"] == "team" and r["id"] == best["receiver"]:
            want = sim["point"]
        assert abs(q["x"] - want[0]) < 2e-3 and abs(q["y"] - want[1]) < 2e-3, (r, q, want)
    moved_rivals = [p for p, p0 in zip(scene1["opponents"], scene0["opponents"], strict=True) if p != p0]
    assert moved_rivals, "the rivals stay where they ran to"
    assert scene1["possessor"] == best["receiver"]
    # the stored scene follows what is shown
    wait_for(pg, "location.hash === window.fuzzypassPage.link()")
    # Undo pass: the scene before the kick, once
    assert pg.is_enabled("#undo-pass")
    pg.click("#undo-pass")
    page.idle()
    assert page.scene() == scene0
    assert pg.is_disabled("#undo-pass")
    assert "undone" in pg.inner_text("#outcome")
    wait_for(pg, "location.hash === window.fuzzypassPage.link()")
    page.wait_plan_current()
    assert page.errors == []


def test_item6_upload_updates_seed_label_and_field_box(page: Page, server: Server) -> None:
    pg = page.open()
    pg.select_option("#preset", "ssl-b")
    pg.fill("#random-seed", "7")
    pg.click("#random-positioning")
    wait_for(pg, "window.fuzzypassPage.scene().field === 'ssl-b'")
    assert pg.inner_text("#random-seed-used") == "seed 7"
    scene1 = seeded_scene(server, seed=22, preset="paper")
    pg.set_input_files(
        "#scene-upload",
        files=[{"name": "a.json", "mimeType": "application/json", "buffer": json.dumps(scene1).encode()}],
    )
    wait_for(pg, "window.fuzzypassPage.scene().field === 'paper'")
    assert pg.inner_text("#random-seed-used") == "uploaded scene"
    assert pg.input_value("#preset") == "paper"
    # a custom field: the field box names it; Random Positioning asks for a preset
    custom = dict(small_scene(server), field={"length": 12, "width": 7, "goal_width": 1.2})
    pg.set_input_files(
        "#scene-upload",
        files=[{"name": "b.json", "mimeType": "application/json", "buffer": json.dumps(custom).encode()}],
    )
    wait_for(pg, "typeof window.fuzzypassPage.scene().field === 'object'")
    assert pg.input_value("#preset") == ""
    assert "12 × 7" in pg.locator("#preset option:checked").inner_text()
    assert pg.inner_text("#random-seed-used") == "uploaded scene"
    v = pg.evaluate("window.fuzzypassPage.version()")
    pg.click("#random-positioning")
    assert "choose a preset field" in pg.inner_text("#preset-error")
    assert pg.evaluate("window.fuzzypassPage.version()") == v
    pg.select_option("#preset", "paper")
    assert pg.inner_text("#preset-error") == ""
    pg.click("#random-positioning")
    wait_for(pg, "window.fuzzypassPage.scene().field === 'paper'")
    assert pg.locator("#preset option[data-scene-field]").count() == 0 or pg.input_value("#preset") == "paper"
    assert pg.inner_text("#random-seed-used").startswith("seed ")
    assert page.errors == []


def test_item13_seed_errors_beside_their_box(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, seed=5))
    v = pg.evaluate("window.fuzzypassPage.version()")
    cases = [
        ("-1", "must be 0 or more"),
        ("4.5", "must be a whole number"),
        ("abc", "must be a whole number"),
        ("12345678901234567890", "must be at most 9223372036854775807"),
    ]
    for text, words in cases:
        pg.fill("#random-seed", text)
        pg.click("#random-positioning")
        assert words in pg.inner_text("#random-seed-error"), text
        assert pg.get_attribute("#random-seed", "aria-invalid") == "true"
        assert pg.inner_text("#status") == ""
    assert "error" in (pg.get_attribute("#random-seed-error", "class") or "")
    assert pg.evaluate("window.fuzzypassPage.version()") == v
    pg.fill("#random-seed", "9223372036854775807")
    pg.click("#random-positioning")
    wait_for(pg, "v => window.fuzzypassPage.version() > v", arg=v)
    assert pg.inner_text("#random-seed-error") == ""
    assert pg.inner_text("#random-seed-used") == "seed 9223372036854775807"
    # the kick seed: beside its box, not in the outcome line
    pg.click(".sim-options summary")
    for text, words in cases:
        pg.fill("#sim-seed", text)
        pg.click("#send-dest")
        assert words in pg.inner_text("#sim-seed-error"), text
        assert pg.inner_text("#outcome") == ""
    color = pg.eval_on_selector("#sim-seed-error", "e => getComputedStyle(e).color")
    assert color == pg.eval_on_selector("#scene-error", "e => getComputedStyle(e).color")
    pg.fill("#sim-seed", "3")
    pg.select_option("#anim-speed", "2")
    assert "seed 3" in send_and_wait(pg)
    assert pg.inner_text("#sim-seed-error") == ""
    assert page.errors == []


def test_item14_server_down_and_empty_box(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server, seed=5)
    pg = page.open(scene0)
    rid = next(p["id"] for p in scene0["team"] if p["id"] != scene0["possessor"])
    # an empty box is called empty
    pg.fill(f"#me-{rid}-x", "")
    pg.click("#set")
    assert pg.inner_text(f"#me-{rid}-x-error") == "empty: type a number"
    pg.fill(f"#me-{rid}-x", str(next(p["x"] for p in scene0["team"] if p["id"] == rid)))
    pg.click("#set")
    page.idle()
    # the server stops answering: the status line says so, the results are out of date
    best = pg.inner_text("#best-player")
    pg.route("**/api/**", lambda route: route.abort())
    pg.focus(f"#robot-me-{rid}")
    pg.keyboard.press("ArrowUp")
    wait_for(pg, "document.querySelector('#status').textContent.includes('not answering')")
    page.idle()
    assert pg.inner_text("#status") == "the server is not answering (is fuzzypass serve running?)"
    assert "error" in (pg.get_attribute("#status", "class") or "")
    assert "Failed to fetch" not in pg.inner_text("#best-pass")
    assert pg.inner_text("#best-player") == best
    assert "out of date" in pg.inner_text("#best-stale")
    assert "out of date" in pg.inner_text("#table-stale")
    assert "out of date" in pg.inner_text("#rv-stale")
    assert not pg.evaluate("window.fuzzypassPage.planCurrent()")
    # back again: Calculate brings the results and clears the status
    pg.unroute("**/api/**")
    pg.click("#calculate")
    page.wait_plan_current()
    assert pg.inner_text("#status") == ""
    assert pg.inner_text("#best-stale") == ""
    assert [e for e in page.errors if "net::ERR_FAILED" not in e] == []


def rgb_of(css: str) -> tuple[float, float, float]:
    """An rgb()/rgba() or #rrggbb computed colour as 0..255 channels (alpha ignored)."""
    css = css.strip()
    if css.startswith("#"):
        return tuple(int(css[i : i + 2], 16) for i in (1, 3, 5))  # type: ignore[return-value]
    inner = css[css.index("(") + 1 : css.index(")")].replace(",", " ").split()
    return float(inner[0]), float(inner[1]), float(inner[2])


def luminance(css: str) -> float:
    """WCAG relative luminance."""

    def lin(c: float) -> float:
        c = c / 255
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = (lin(c) for c in rgb_of(css))
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(a: str, b: str) -> float:
    """WCAG contrast ratio of two colours."""
    la, lb = sorted((luminance(a), luminance(b)), reverse=True)
    return (la + 0.05) / (lb + 0.05)


def style_of(pg: Any, selector: str, prop: str) -> str:
    return str(pg.eval_on_selector(selector, f"e => getComputedStyle(e).{prop}"))


def test_item7_teams_differ_without_colour(page: Page, server: Server) -> None:
    scene = seeded_scene(server, seed=11)
    pg = page.open(scene)
    pitch = style_of(pg, "#layer-pitch .pitch", "fill")
    me = f"#robot-me-{scene['team'][0]['id']} .body"
    rival = f"#robot-rival-{scene['opponents'][0]['id']} .body"
    for sel in (me, rival):
        assert contrast(style_of(pg, sel, "fill"), pitch) >= 3, sel
    # not by colour only: the shapes differ (element and data-shape)
    me_shape = pg.eval_on_selector(me, "e => [e.tagName, e.dataset.shape]")
    rival_shape = pg.eval_on_selector(rival, "e => [e.tagName, e.dataset.shape]")
    assert me_shape == ["circle", "circle"]
    assert rival_shape == ["rect", "square"]
    assert pg.locator("#field .robot.rival rect.body").count() == len(scene["opponents"])
    assert pg.locator("#field .robot.me circle.body").count() == len(scene["team"])
    # the numbers read on their fills
    for sel in (me, rival):
        g = sel.replace(" .body", "")
        assert contrast(style_of(pg, f"{g} .num", "fill"), style_of(pg, sel, "fill")) >= 3
    assert page.errors == []


def test_item9_possessor_and_selection_rings_differ(page: Page, server: Server) -> None:
    scene = seeded_scene(server, seed=11)
    pg = page.open(scene)
    poss = f"#robot-me-{scene['possessor']}"
    assert pg.locator(f"{poss}.possessor.selected").count() == 1  # the possessor starts selected
    halo = style_of(pg, f"{poss} .halo", "stroke")
    ring = style_of(pg, f"{poss} .sel-ring", "stroke")
    pitch = style_of(pg, "#layer-pitch .pitch", "fill")
    assert contrast(halo, ring) >= 3
    assert contrast(ring, pitch) >= 3 and contrast(halo, pitch) >= 3
    # and in pattern: the selection is dashed, the possessor's ring solid
    assert style_of(pg, f"{poss} .sel-ring", "strokeDasharray") not in ("none", "")
    assert style_of(pg, f"{poss} .halo", "strokeDasharray") in ("none", "")
    # another player selected: its ring shows, the possessor keeps only its halo
    other = next(p["id"] for p in scene["team"] if p["id"] != scene["possessor"])
    pg.select_option("#slider-player", f"me-{other}")
    assert style_of(pg, f"#robot-me-{other} .sel-ring", "stroke") == ring
    assert style_of(pg, f"{poss} .sel-ring", "stroke") == "none"
    assert style_of(pg, f"{poss} .halo", "stroke") == halo
    assert page.errors == []


def test_item8_pass_lines_and_candidates_have_a_casing(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, seed=9))
    pg.check("#overlay-disks")
    pg.check("#overlay-heatmap")
    wait_for(pg, "document.querySelector('#layer-heatmap').getAttribute('visibility') === 'visible'")
    page.idle()
    pitch = style_of(pg, "#layer-pitch .pitch", "fill")
    n = pg.locator("#layer-passes line.pass-line").count()
    assert n == 4
    # each pass line: a dark and a light casing under it, both >= 3:1 against the pitch, and
    # >= 3:1 between each other (so any heatmap colour is far from one of them)
    dark = pg.locator("#layer-passes line.pass-casing.dark")
    light = pg.locator("#layer-passes line.pass-casing.light")
    assert dark.count() == light.count() == n
    d = style_of(pg, "#layer-passes line.pass-casing.dark", "stroke")
    li = style_of(pg, "#layer-passes line.pass-casing.light", "stroke")
    assert contrast(d, pitch) >= 3 and contrast(li, pitch) >= 3 and contrast(d, li) >= 3
    widths = pg.evaluate(
        """() => [...document.querySelectorAll('#layer-passes line.pass-line')].map(l => {
             const s = l.previousElementSibling, o = s.previousElementSibling;
             return [o.classList.contains('dark'), s.classList.contains('light'),
                     +o.getAttribute('stroke-width') > +s.getAttribute('stroke-width'),
                     +s.getAttribute('stroke-width') > +l.getAttribute('stroke-width')]; })"""
    )
    assert all(all(w) for w in widths), widths
    # every candidate dot: a dark casing disk and a light ring
    cands = pg.locator("#layer-disks circle.candidate").count()
    assert cands > 20
    assert pg.locator("#layer-disks circle.candidate-casing").count() == cands
    cd = style_of(pg, "#layer-disks circle.candidate-casing", "fill")
    cl = style_of(pg, "#layer-disks circle.candidate", "stroke")
    assert contrast(cd, pitch) >= 3 and contrast(cl, pitch) >= 3 and contrast(cd, cl) >= 3
    assert page.errors == []


def test_item12_timing_shows_server_time_and_round_trip(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, seed=5))
    with pg.expect_response("**/api/plan") as resp:
        pg.click("#calculate")
    header = resp.value.headers["server-timing"]
    page.wait_plan_current()
    text = pg.inner_text("#timing")
    m = re.fullmatch(r"plan (\d+(?:\.\d)?) ms on the server, (\d+) ms round trip", text)
    assert m, text
    dur = float(header.split("dur=")[1])
    assert pg.evaluate("window.fuzzypassPage.stats.planServerMs") == pytest.approx(dur)
    shown = f"{dur:.1f}" if dur < 10 else str(round(dur))
    assert m.group(1) == shown
    assert float(m.group(1)) <= int(m.group(2)) + 1
    assert page.errors == []


def test_item15_system_warnings_are_shown(page: Page, server: Server) -> None:
    from fuzzypass.fuzzy import builtin_path

    pg = page.open()
    assert not pg.locator("#system-warnings-box").is_visible()  # the paper's system: no warnings
    assert pg.locator("#system-warnings li").count() == 0
    text = Path(builtin_path("paper")).read_text()
    assert "Name='distance'" in text
    renamed = text.replace("Name='distance'", "Name='speed'", 1)
    pg.set_input_files(
        "#fis-upload", files=[{"name": "renamed.fis", "mimeType": "text/plain", "buffer": renamed.encode()}]
    )
    wait_for(pg, "document.querySelector('#system-source').textContent.startsWith('uploaded: renamed.fis')")
    warnings = pg.evaluate("fetch('/api/system').then(r => r.json()).then(s => s.warnings)")
    assert warnings, "the server warns about the renamed input"
    assert pg.locator("#system-warnings-box").is_visible()
    assert pg.locator("#system-warnings li").all_inner_texts() == warnings
    assert any("speed" in w for w in warnings)
    # an upload that does not fit: its detail (naming the file) is shown; the system and its warnings stay
    pg.set_input_files(
        "#fis-upload", files=[{"name": "broken.fis", "mimeType": "text/plain", "buffer": BROKEN_FIS.encode()}]
    )
    wait_for(pg, "document.querySelector('#fis-error').textContent.length > 0")
    assert pg.inner_text("#fis-error").startswith("broken.fis")
    assert pg.locator("#system-warnings li").all_inner_texts() == warnings
    # back to the paper's system: no warnings
    pg.select_option("#system-choice", "paper")
    wait_for(pg, "document.querySelector('#system-source').textContent.startsWith('paper')")
    assert not pg.locator("#system-warnings-box").is_visible()
    assert [e for e in page.errors if "status of 400" not in e] == []


def test_item10_key_names_every_marker(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, seed=11))
    model = pg.evaluate("fetch('/api/model').then(r => r.json())")
    # keyboard reachable: the summary takes the focus and Enter opens the key
    pg.focus("#key summary")
    assert pg.evaluate("document.activeElement.closest('#key') !== null")
    pg.keyboard.press("Enter")
    assert pg.evaluate("document.querySelector('#key').open")
    markers = pg.eval_on_selector_all("#key-markers li", "ls => ls.map(l => l.dataset.marker)")
    for m in (
        "teammate",
        "rival",
        "possessor",
        "selection",
        "pass-line",
        "best-pass",
        "receiver-run",
        "disk",
        "candidate",
        "trail",
    ):
        assert m in markers, m
    key = pg.inner_text("#key")
    for words in (
        "circles",
        "squares",
        "yellow ring",
        "dashed dark ring",
        "Apollonius",
        "candidate",
        "trails",
    ):
        assert words in key, words
    lo, hi = model["grade"]["range"]
    notes = pg.inner_text("#key-notes")
    assert f"from {lo:g} to {hi:g}" in notes and "higher is safer and more useful" in notes
    assert "Static grade" in notes and "Dynamic grade" in notes and "heatmap" in notes
    assert "above 3" in notes and "opponent can get there first" in notes
    assert f"{model['speeds']['ball']:g} m/s" in notes and f"{model['speeds']['robot']:g} m/s" in notes
    assert "smaller move" in notes and "lower id" in notes
    assert pg.get_attribute("#key a#key-docs", "href") == "/docs"
    assert page.errors == []


def test_item11_speeds_are_editable_and_the_plan_follows(page: Page, server: Server) -> None:
    scene0 = seeded_scene(server, seed=11)
    pg = page.open(scene0)
    assert pg.input_value("#speed-ball") == f"{scene0['speeds']['ball']:g}"
    assert pg.input_value("#speed-robot") == f"{scene0['speeds']['robot']:g}"
    before = server.post("/api/plan", {"scenario": scene0})
    pg.fill("#speed-robot", "4")
    pg.press("#speed-robot", "Enter")
    wait_for(pg, "window.fuzzypassPage.scene().speeds.robot === 4")
    page.wait_plan_current()
    scene1 = page.scene()
    assert scene1["speeds"] == {"ball": scene0["speeds"]["ball"], "robot": 4}
    expected = server.post("/api/plan", {"scenario": scene1})
    assert expected["options"] != before["options"]
    plan = pg.evaluate("window.fuzzypassPage.plan()")
    assert [o["grade"] for o in plan["options"]] == [o["grade"] for o in expected["options"]]
    assert pg.inner_text("#speed-robot-error") == ""
    assert "4 m/s" in (pg.text_content("#key-notes") or "")
    # a ball no faster than the robots is refused beside the box; the scene keeps its speeds
    v = pg.evaluate("window.fuzzypassPage.version()")
    pg.fill("#speed-ball", "3")
    pg.press("#speed-ball", "Enter")
    assert "must be faster than the robots" in pg.inner_text("#speed-ball-error")
    assert pg.get_attribute("#speed-ball", "aria-invalid") == "true"
    assert pg.evaluate("window.fuzzypassPage.version()") == v
    assert page.scene()["speeds"] == scene1["speeds"]
    pg.fill("#speed-robot", "0")
    pg.press("#speed-robot", "Enter")
    assert "must be more than 0" in pg.inner_text("#speed-robot-error")
    assert pg.evaluate("window.fuzzypassPage.version()") == v
    # fixed: accepted, the errors go
    pg.fill("#speed-robot", "2")
    pg.fill("#speed-ball", "8")
    pg.press("#speed-ball", "Enter")
    wait_for(pg, "window.fuzzypassPage.scene().speeds.ball === 8")
    assert page.scene()["speeds"] == {"ball": 8, "robot": 2}
    assert pg.inner_text("#speed-ball-error") == "" and pg.inner_text("#speed-robot-error") == ""
    assert page.errors == []


# ---------------------------------------------------------------- the README screenshot


#: The README's scene: an SSL Division A field (its defense areas), 6 a side, with refused
#: candidates of each rule and the rivals choosing other receivers than fuzzypass's best.
SCREENSHOT_SCENE = {"seed": 33, "preset": "ssl-a", "players": 6}


def save_screenshot(path: Path) -> None:
    """A planned ssl-a scene with the heatmap, pass lines, disks and rivals on, at 1280x800; and its key (``<stem>-key``)."""
    s = Server()
    s.start()
    try:
        with chromium() as b:
            page = Page(b, s)
            pg = page.open(s.post("/api/random", SCREENSHOT_SCENE)["scenario"])
            for box in ("#overlay-lines", "#overlay-disks", "#overlay-heatmap", "#overlay-rivals"):
                pg.check(box)
            wait_for(pg, "document.querySelector('#layer-heatmap').getAttribute('visibility') === 'visible'")
            wait_for(pg, "!!(window.fuzzypassPage.plan() && window.fuzzypassPage.plan().peers)")
            page.idle()
            path.parent.mkdir(parents=True, exist_ok=True)
            pg.screenshot(path=str(path))
            # the key, opened: a picture of its own beside the page's
            pg.click("#key summary")
            pg.locator("#key-panel").scroll_into_view_if_needed()
            pg.locator("#key-panel").screenshot(path=str(path.with_name(path.stem + "-key" + path.suffix)))
            assert page.errors == [], page.errors
    finally:
        s.stop()


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--screenshot":
        save_screenshot(Path(sys.argv[2]))
    else:
        sys.exit("usage: python tests/test_page.py --screenshot docs/simulator.png")


def in_viewport(pg: Any, selector: str) -> bool:
    """Whether the element's bounding box lies inside the viewport."""
    return bool(
        pg.evaluate(
            """s => { const b = document.querySelector(s).getBoundingClientRect();
                 return b.top >= 0 && b.left >= 0 && b.bottom <= innerHeight && b.right <= innerWidth; }""",
            selector,
        )
    )


def test_item16_field_and_set_in_view_at_1400x900(page: Page, server: Server) -> None:
    page.page.set_viewport_size({"width": 1400, "height": 900})
    pg = page.open(seeded_scene(server))
    assert in_viewport(pg, "#field")
    assert in_viewport(pg, "#set")
    pg.click("#set")
    page.idle()
    assert in_viewport(pg, "#field")
    assert page.errors == []


def test_item17_field_and_labels_large_enough_at_1024x768(page: Page, server: Server) -> None:
    page.page.set_viewport_size({"width": 1024, "height": 768})
    pg = page.open(seeded_scene(server))
    assert pg.locator("#field").bounding_box()["width"] >= 600
    label_px = pg.evaluate(
        """() => { const t = document.querySelector('#field .robot .num');
             return parseFloat(getComputedStyle(t).fontSize) * document.getElementById('field').getScreenCTM().a; }"""
    )
    assert label_px >= 10
    for axis in ("x", "y"):
        lab = pg.locator(f"label[for=slider-{axis}]").bounding_box()
        sl = pg.locator(f"#slider-{axis}").bounding_box()
        assert abs((lab["y"] + lab["height"] / 2) - (sl["y"] + sl["height"] / 2)) < 8, axis
    assert page.errors == []


def test_item18_phone_has_no_horizontal_overflow(page: Page, server: Server) -> None:
    page.page.set_viewport_size({"width": 390, "height": 844})
    pg = page.open(seeded_scene(server))
    assert pg.evaluate("document.documentElement.scrollWidth <= innerWidth")
    pg.click("#calculate")
    page.wait_plan_current()
    assert pg.evaluate("document.documentElement.scrollWidth <= innerWidth")
    assert page.errors == []


def test_item18_phone_touch_targets_are_32_px(page: Page, server: Server) -> None:
    page.page.set_viewport_size({"width": 390, "height": 844})
    scene = seeded_scene(server)
    pg = page.open(scene)
    sizes = pg.evaluate(
        "() => [...document.querySelectorAll('#field .robot-hit')].map(c => c.getBoundingClientRect().width)"
    )
    assert len(sizes) == len(scene["team"]) + len(scene["opponents"])
    assert min(sizes) >= 32
    # a tap just outside the body but within the hit circle grabs the robot
    rid = free_teammate(pg, scene)
    body = pg.locator(f"#robot-me-{rid} .body").bounding_box()
    hit = pg.evaluate(
        """([x, y]) => { const e = document.elementFromPoint(x, y); const h = e && e.closest('.robot, .robot-hit'); return h ? (h.id || 'robot-' + h.dataset.side + '-' + h.dataset.id) : null; }""",
        [body["x"] + body["width"] / 2, body["y"] - 3],
    )
    assert hit is not None
    assert page.errors == []


def test_item19_grade_labels_inside_and_term_labels_apart(page: Page, server: Server) -> None:
    scene = seeded_scene(server)
    # a teammate at the corner: its grade label would leave the drawing
    mate = next(p for p in scene["team"] if p["id"] != scene["possessor"])
    mate["x"], mate["y"] = 4.4, 2.9
    pg = page.open(scene)
    pg.click("#calculate")
    page.wait_plan_current()
    inside = pg.evaluate(
        """() => { const svg = document.getElementById('field'); const vb = svg.viewBox.baseVal;
             return [...document.querySelectorAll('#field .grade-label')].map(t => { const b = t.getBBox();
               return b.x >= vb.x && b.y >= vb.y && b.x + b.width <= vb.x + vb.width && b.y + b.height <= vb.y + vb.height; }); }"""
    )
    assert inside and all(inside)
    overlaps = pg.evaluate(
        """() => { let n = 0; for (const plot of document.querySelectorAll('#mf-plots svg')) {
             const bs = [...plot.querySelectorAll('.mf-label')].map(t => t.getBoundingClientRect());
             for (let i = 0; i < bs.length; i++) for (let j = i + 1; j < bs.length; j++) {
               const a = bs[i], b = bs[j];
               if (a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom) n++; } }
             return n; }"""
    )
    assert overlaps == 0
    assert page.errors == []


def test_item18_phone_table_and_rule_viewer_do_not_scroll_sideways(page: Page, server: Server) -> None:
    page.page.set_viewport_size({"width": 390, "height": 844})
    pg = page.open(seeded_scene(server))
    pg.click("#calculate")
    page.wait_plan_current()
    page.idle()
    wide = pg.evaluate(
        """() => [...document.querySelectorAll('#table-panel *, #rule-viewer *')]
             .filter(e => e.scrollWidth > e.clientWidth + 1 && ['auto', 'scroll'].includes(getComputedStyle(e).overflowX))
             .map(e => e.id || e.className || e.tagName)"""
    )
    assert wide == []
    assert page.errors == []


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_item19_eleven_a_side_robots_stay_visible(page: Page, server: Server, seed: int) -> None:
    scene = server.post("/api/random", {"seed": seed, "players": 11})["scenario"]
    pg = page.open(scene)
    hidden = pg.evaluate(
        """() => [...document.querySelectorAll('#field .robot')].filter(g => {
             const b = g.querySelector('.body').getBoundingClientRect();
             const hit = document.elementFromPoint(b.x + b.width / 2, b.y + b.height / 2);
             return !hit || hit.closest('.robot') !== g; }).map(g => { const b = g.querySelector('.body').getBoundingClientRect(); const h = document.elementFromPoint(b.x + b.width / 2, b.y + b.height / 2); return g.id + ' under ' + (h ? h.getAttribute('class') + ' of ' + (h.closest('.robot') || {}).id : 'none'); })"""
    )
    assert hidden == []
    assert page.errors == []


def test_item22_tab_order_visits_each_panel_once(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server))
    pg.click("#calculate")
    page.wait_plan_current()
    pg.evaluate("document.activeElement && document.activeElement.blur()")
    pg.focus("body")
    panels: list[str] = []
    for _ in range(200):
        pg.keyboard.press("Tab")
        card = pg.evaluate(
            "(() => { const e = document.activeElement; const c = e && e.closest('section[id]'); return c ? c.id : ''; })()"
        )
        if not card:
            continue
        if panels and card == panels[0] and len(panels) > 1:
            break  # wrapped round
        if not panels or panels[-1] != card:
            panels.append(card)
    # each panel's controls are one run of Tab presses: the focus never comes back to a panel it left
    assert len(panels) == len(set(panels)), panels
    assert {"field-panel", "position-setting", "best-pass"} <= set(panels) or "field-panel" in panels
    assert page.errors == []


def test_item20_one_decimals_rule_and_short_links(page: Page, server: Server) -> None:
    scene = server.post("/api/random", {"seed": 4, "players": 5})["scenario"]
    pg = page.open(scene)
    pg.click("#calculate")
    page.wait_plan_current()
    two = re.compile(r"^−?\d+\.\d\d$")
    for t in pg.evaluate("[...document.querySelectorAll('#field .grade-label')].map(t => t.textContent)"):
        assert two.match(t), t
    for t in pg.locator("#pass-table tbody td.point").all_inner_texts():
        assert re.fullmatch(r"\(−?\d+\.\d\d, −?\d+\.\d\d\)", t), t
    wait_for(pg, "location.hash.startsWith('#scene=')")
    link = pg.evaluate("location.hash")
    assert len(link) < 400, len(link)
    assert not re.search(r"\d\.\d{4}", urllib.parse.unquote(link))
    assert page.errors == []


def test_item21_seeds_and_sliders_have_distinct_names(page: Page, server: Server) -> None:
    scene = seeded_scene(server)
    pg = page.open(scene)
    assert pg.get_by_label("scene seed", exact=True).get_attribute("id") == "random-seed"
    assert pg.get_by_label("kick seed", exact=True).get_attribute("id") == "sim-seed"
    rid = next(p["id"] for p in scene["team"] if p["id"] != scene["possessor"])
    pg.select_option("#slider-player", f"me-{rid}")
    assert pg.get_by_label(f"x of me {rid}", exact=True).get_attribute("id") == "slider-x"
    assert pg.get_by_label(f"y of me {rid}", exact=True).get_attribute("id") == "slider-y"
    assert page.errors == []


def wcag_contrast(a: str, b: str) -> float:
    """The WCAG 2 contrast ratio of two CSS rgb()/rgba() colours (alpha ignored)."""

    def lum(c: str) -> float:
        r, g, b_ = (int(v) / 255 for v in re.findall(r"[\d.]+", c)[:3])
        lin = [v / 12.92 if v <= 0.03928 else ((v + 0.055) / 1.055) ** 2.4 for v in (r, g, b_)]
        return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]

    hi, lo = sorted((lum(a), lum(b)), reverse=True)
    return (hi + 0.05) / (lo + 0.05)


def test_item22_table_rows_reachable_by_keyboard(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server))
    pg.click("#calculate")
    page.wait_plan_current()
    rows = pg.locator("#pass-table tbody tr")
    target = next(
        rows.nth(i).get_attribute("data-receiver")
        for i in range(rows.count())
        if rows.nth(i).get_attribute("data-receiver") != pg.input_value("#destination")
    )
    # Tab from the control before the table reaches its rows
    pg.focus("#send-best")
    for _ in range(60):
        pg.keyboard.press("Tab")
        if pg.evaluate("document.activeElement.closest('#pass-table tbody tr') !== null"):
            break
    else:
        raise AssertionError("Tab never reached a table row")
    pg.focus(f"#pass-table tbody tr[data-receiver='{target}']")
    pg.keyboard.press("Enter")
    assert pg.input_value("#destination") == target
    # no positive tabindex anywhere
    assert pg.evaluate("[...document.querySelectorAll('[tabindex]')].filter(e => e.tabIndex > 0).length") == 0
    # rules that do not fire: >= 4.5:1 against their background
    fg, bg = pg.evaluate(
        """() => { const tr = document.querySelector('#rv-rules tbody tr:not(.fires)');
             let e = tr, bg = 'rgba(0, 0, 0, 0)';
             while (e && (bg === 'rgba(0, 0, 0, 0)' || bg === 'transparent')) { bg = getComputedStyle(e).backgroundColor; e = e.parentElement; }
             return [getComputedStyle(tr.querySelector('td')).color, bg]; }"""
    )
    assert wcag_contrast(fg, bg) >= 4.5, (fg, bg)
    assert page.errors == []


# ---------------------------------------------------------------- hardening (issue 10)


CSP_LOG = (
    "window.cspViolations = [];"
    "document.addEventListener('securitypolicyviolation',"
    " e => window.cspViolations.push(e.violatedDirective + ' ' + e.blockedURI));"
)


def test_page_runs_under_its_content_security_policy(page: Page, server: Server) -> None:
    page.page.add_init_script(CSP_LOG)
    pg = page.open(seeded_scene(server))
    pg.click("#calculate")
    page.wait_plan_current()
    pg.check("#overlay-heatmap")  # a canvas's PNG as a data: URL
    wait_for(pg, "document.querySelector('#layer-heatmap').getAttribute('visibility') === 'visible'")
    with pg.expect_download():
        pg.click("#scene-download")  # a blob: URL
    assert pg.evaluate("window.cspViolations") == []
    assert page.errors == []


def test_docs_run_under_their_content_security_policy(page: Page, server: Server) -> None:
    page.page.add_init_script(CSP_LOG)
    page.page.goto(f"{server.url}/docs")
    page.page.wait_for_selector("#swagger-ui .swagger-ui")  # rendered by the inline start-up script
    page.page.wait_for_load_state("networkidle")
    assert page.page.evaluate("window.cspViolations") == []
    # the API is listed (the packaged Swagger UI cannot read OpenAPI 3.1: it gets the 3.0 form)
    page.page.wait_for_selector("#swagger-ui .opblock-summary-path", timeout=10_000)
    paths = page.page.locator("#swagger-ui .opblock-summary-path").all_inner_texts()
    assert "/api/plan" in [p.strip().replace("\u200b", "") for p in paths]
    assert "Unable to render" not in page.page.inner_text("#swagger-ui")
    # and the limits are stated there
    assert "units" in page.page.inner_text("#swagger-ui .info")
    assert page.errors == []


def test_real_server_refuses_a_foreign_host_and_signs_its_cookie(server: Server) -> None:
    req = urllib.request.Request(f"{server.url}/api/health", headers={"Host": "evil.example"})
    with pytest.raises(urllib.error.HTTPError) as err:
        urllib.request.urlopen(req, timeout=5)
    err.value.close()
    assert err.value.code == 400
    with urllib.request.urlopen(f"{server.url}/api/health", timeout=5) as r:
        cookie = r.headers["set-cookie"]
        assert r.headers["x-frame-options"] == "DENY"
    assert cookie.startswith(f"fuzzypass_session_{server.port}=")
    assert "HttpOnly" in cookie and "SameSite=Strict" in cookie


def test_the_physics_chooser_plans_realistically_and_shows_the_kick(page: Page, server: Server) -> None:
    scene = seeded_scene(server, 5)
    pg = page.open(scene)
    pg.click("#calculate")
    page.wait_plan_current()
    assert pg.locator("#best-kick").is_hidden() and pg.locator("#layer-disks polygon").count() == 0
    pg.select_option("#physics", "realistic")
    wait_for(pg, "!document.querySelector('#best-kick').hidden")
    page.wait_plan_current()
    best = server.post("/api/plan", {"scenario": page.scene(), "physics": "realistic"})["best"]
    assert pg.inner_text("#best-player") == f"me {best['receiver']}"
    assert pg.inner_text("#best-grade") == f"{fmt(best['grade'])} (static {fmt(best['static_grade'])})"
    assert pg.inner_text("#best-kick") == (
        f"{fmt(best['kick_speed'])} m/s, ball {fmt(best['ball_time'])} s, "
        f"arrives at {fmt(best['receive_speed'])} m/s"
    )
    pg.check("#overlay-disks")  # the reach regions are drawn as polygons, the paper's disks as circles
    wait_for(pg, "document.querySelectorAll('#layer-disks polygon').length > 0")
    assert pg.locator("#layer-disks polygon").count() == len(page.scene()["team"]) - 1
    pg.select_option("#physics", "paper")
    wait_for(pg, "document.querySelector('#best-kick').hidden")
    assert page.errors == []


# ---------------------------------------------------------------- the physics parameters (issue 11)


def choose_realistic(page: Page) -> Any:
    pg = page.page
    pg.select_option("#physics", "realistic")
    page.wait_plan_current()
    return pg


def test_the_physics_parameters_panel_is_labelled_prefilled_and_kept_in_the_scene(
    page: Page, server: Server
) -> None:
    with urllib.request.urlopen(f"{server.url}/api/physics", timeout=10) as r:
        info = json.load(r)
    pg = page.open(seeded_scene(server, 5))
    assert pg.locator("#physics-params").is_hidden()  # the paper's physics has no parameters
    choose_realistic(page)
    assert pg.locator("#physics-params").is_visible()
    pg.click("#physics-params summary")
    defaults = info["models"]["realistic"]
    for p in info["parameters"]:
        box = pg.get_by_label(p["label"], exact=True)
        assert box.count() == 1, p["label"]
        assert box.get_attribute("type") == "number"
        head, _, tail = p["path"].rpartition(".")
        want = defaults[head][tail] if head else defaults[tail]
        assert float(box.input_value()) == want, p["path"]
        row = pg.locator(f"#phys-{p['path'].replace('.', '-')}-hint")
        assert row.inner_text() == p["hint"] and p["hint"]
        assert p["unit"] == "" or p["unit"] in pg.inner_text("#physics-params-list")
    assert page.scene()["physics"] == defaults  # the scene file's "physics" object
    # a change re-plans with the parameter, is kept in the scene and survives a reload
    pg.get_by_label("robot top speed", exact=True).fill("1.4")
    pg.get_by_label("robot top speed", exact=True).dispatch_event("change")
    page.wait_plan_current()
    scene = page.scene()
    assert scene["physics"]["robot"]["v_max"] == 1.4
    layout = {k: v for k, v in scene.items() if k != "physics"}
    want_plan = server.post("/api/plan", {"scenario": layout, "physics": scene["physics"]})
    assert window_plan(pg)["options"] == want_plan["options"]
    default_plan = server.post("/api/plan", {"scenario": layout, "physics": "realistic"})
    assert want_plan["options"] != default_plan["options"]  # the parameter mattered
    pg.reload()
    pg.wait_for_selector("body[data-ready='1']")
    page.idle()
    assert pg.input_value("#physics") == "realistic"
    assert pg.get_by_label("robot top speed", exact=True).input_value() == "1.4"
    assert page.scene()["physics"]["robot"]["v_max"] == 1.4
    assert page.errors == []


def window_plan(pg: Any) -> Any:
    return pg.evaluate("window.fuzzypassPage.plan()")


def test_an_invalid_physics_parameter_is_said_beside_its_box_and_the_plan_is_not_current(
    page: Page, server: Server
) -> None:
    pg = page.open(seeded_scene(server, 5))
    choose_realistic(page)
    pg.click("#physics-params summary")
    box = pg.get_by_label("robot top speed", exact=True)
    box.fill("-1")
    box.dispatch_event("change")
    error = pg.locator("[data-testid='param-error-robot.v_max']")
    wait_for(pg, "document.querySelector(\"[data-testid='param-error-robot.v_max']\").textContent !== ''")
    page.idle()
    assert error.inner_text().startswith("physics.robot.v_max: ") and "positive" in error.inner_text()
    assert box.get_attribute("aria-invalid") == "true"
    assert not pg.evaluate("window.fuzzypassPage.planCurrent()")
    assert pg.inner_text("#best-player") == "—"  # no old plan shown as if current
    assert "robot top speed is refused" in pg.inner_text("#best-stale")  # what to fix, by its label
    assert "physics.robot.v_max" in pg.inner_text("#status")
    # mended: the message goes and the plan is the scene's again
    box.fill("2.5")
    box.dispatch_event("change")
    page.wait_plan_current()
    wait_for(pg, "document.querySelector(\"[data-testid='param-error-robot.v_max']\").textContent === ''")
    assert box.get_attribute("aria-invalid") == "false"
    assert page.scene()["physics"]["robot"]["v_max"] == 2.5
    assert [e for e in page.errors if "status of 422" not in e] == []


def test_a_realistic_pass_slows_down_on_the_page(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, 5))
    choose_realistic(page)
    pg.click(".sim-options summary")
    pg.fill("#sim-seed", "3")
    pg.select_option("#anim-speed", "2")
    text = send_and_wait(pg)
    res = pg.evaluate("window.fuzzypassPage.simulation()")
    assert res["physics"]["model"] == "realistic" and text.startswith(res["outcome"])
    # the page's own playback of that answer, at five times of the flight
    ts = [res["time"] * f for f in (0.0, 0.2, 0.5, 0.8, 1.0)]
    frames = pg.evaluate(
        """async ([res, ts]) => {
             const sim = await import('/static/js/simulation.js');
             const runs = sim.runsOf(res);
             return ts.map((t) => { const a = sim.animationAt(res, runs, t, 2);
               return {ball: a.ball, robots: Object.fromEntries(a.positions)}; });
           }""",
        [res, ts],
    )
    ball = [f["ball"] for f in frames]
    first = float(np.hypot(*np.subtract(ball[1], ball[0])))
    last = float(np.hypot(*np.subtract(ball[4], ball[3])))
    assert last < 0.8 * first, (first, last)  # the ball slows down (a constant speed: equal)
    assert ball[4] == pytest.approx(res["point"], abs=1e-9)  # and ends where the server says
    # the receiver waits its reaction delay, then accelerates (not at full speed at once)
    key = f"me-{res['receiver']}"
    delay, v_max = res["delays"]["team"], res["physics"]["robot"]["v_max"]
    start = res["runs"][0]["start"]
    target = res["runs"][0]["target"]
    at = pg.evaluate(
        """async ([res, ts, key]) => {
             const sim = await import('/static/js/simulation.js');
             const runs = sim.runsOf(res);
             return ts.map((t) => sim.animationAt(res, runs, t, 2).positions.get(key));
           }""",
        [res, [delay * 0.9, delay + 0.2], key],
    )
    assert at[0] == pytest.approx(start)
    moved = float(np.hypot(*np.subtract(at[1], start)))
    assert 0 < moved < 0.5 * v_max * (delay + 0.2) or moved == pytest.approx(
        np.hypot(*np.subtract(target, start))
    )
    # the ball on the field was played from the same answer: its trail ends where the pass ended
    x2 = float(pg.get_attribute("#layer-trails line.ball-trail", "x2") or "nan")
    assert x2 == pytest.approx(res["point"][0], abs=1e-6)
    assert page.errors == []


def test_an_uploaded_scene_brings_its_physics_and_a_random_one_keeps_the_chosen(
    page: Page, server: Server, tmp_path: Path
) -> None:
    pg = page.open(seeded_scene(server, 5))
    own = {"model": "realistic", "robot": {"a_max": 1.5, "v_max": 2.5}, "delay_opponent": 0.3}
    scene1 = {**seeded_scene(server, 6), "physics": own}
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene1))
    pg.set_input_files("#scene-upload", str(path))
    wait_for(pg, "window.fuzzypassPage.scene().physics !== undefined")
    page.wait_plan_current()
    assert pg.input_value("#physics") == "realistic" and pg.locator("#physics-params").is_visible()
    pg.click("#physics-params summary")
    assert pg.get_by_label("robot acceleration", exact=True).input_value() == "1.5"
    assert pg.get_by_label("opponents react after", exact=True).input_value() == "0.3"
    assert pg.get_by_label("fastest kick", exact=True).input_value() == "6.5"  # not in the file: the default
    layout = {k: v for k, v in scene1.items() if k != "physics"}
    assert (
        window_plan(pg)["options"]
        == server.post("/api/plan", {"scenario": layout, "physics": own})["options"]
    )
    with pg.expect_download() as dl:
        pg.click("#scene-download")
    assert json.loads(Path(dl.value.path()).read_text())["physics"] == own
    # Random Positioning draws a new layout and keeps the physics chosen
    before = pg.evaluate("window.fuzzypassPage.version()")
    pg.click("#random-positioning")
    wait_for(pg, "(v) => window.fuzzypassPage.version() > v", before)
    page.idle()
    assert page.scene()["physics"] == own and pg.input_value("#physics") == "realistic"
    # the paper's physics: the scene names none (as a file without "physics")
    pg.select_option("#physics", "paper")
    page.wait_plan_current()
    assert "physics" not in page.scene() and pg.locator("#physics-params").is_hidden()
    assert page.errors == []


def test_a_saved_scene_with_a_refused_parameter_keeps_its_layout(page: Page, server: Server) -> None:
    pg = page.open(seeded_scene(server, 5))
    choose_realistic(page)
    pg.click("#physics-params summary")
    box = pg.get_by_label("roll from", exact=True)
    box.fill("1.5")
    box.dispatch_event("change")
    wait_for(pg, "document.querySelector(\"[data-testid='param-error-ball.k_switch']\").textContent !== ''")
    assert "physics.ball.k_switch" in pg.inner_text("[data-testid='param-error-ball.k_switch']")
    layout = {k: v for k, v in page.scene().items() if k != "physics"}
    pg.evaluate("window.dispatchEvent(new Event('pagehide'))")
    pg.goto(server.url + "/")
    pg.wait_for_selector("body[data-ready='1']")
    page.idle()
    assert page.scene() == layout
    assert "saved physics parameters were not valid" in pg.inner_text("#status")
    assert "physics.ball.k_switch" in pg.inner_text("#status")
    assert pg.input_value("#physics") == "paper"
    assert [e for e in page.errors if "status of 422" not in e] == []


def test_a_ball_that_stops_untouched_is_said_on_the_page(page: Page, server: Server) -> None:
    scene = {
        "team": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 2, "x": -6.0, "y": 4.0}],
        "opponents": [{"id": 1, "x": -6.0, "y": -4.0}],
        "possessor": 1,
        "physics": {"model": "realistic", "v_receive": 0.3},
    }
    pg = page.open(scene)
    assert pg.input_value("#physics") == "realistic"

    def aim_short(route: Any) -> None:  # the page's request, aimed 1 m ahead without a kick error
        body = json.loads(route.request.post_data)
        assert body["physics"] == scene["physics"]
        body.update(pass_point=[1.0, 0.0], kick_sigma_deg=0.0, seed=0)
        route.continue_(post_data=json.dumps(body))

    pg.route("**/api/simulate", aim_short)
    text = send_and_wait(pg)
    res = pg.evaluate("window.fuzzypassPage.simulation()")
    assert res["outcome"] == "stopped" and pg.get_attribute("#outcome", "data-outcome") == "stopped"
    assert text.startswith(
        f"stopped: the ball came to rest at {fmt_point(res['point'])} after {fmt(res['time'])} s, "
        "before anyone reached it"
    )
    assert float(pg.get_attribute("#layer-trails line.ball-trail", "x2") or "nan") == pytest.approx(
        res["point"][0]
    )
    page.idle()
    assert {k: v for k, v in page.scene().items() if k != "speeds"} == scene  # nobody got the ball
    assert page.errors == []
