"""The game's rules and the rivals on the page, in a real browser (Debian's chromium, the real app).

An SSL Division A scene with a teammate standing in the defense area we attack: the page draws
both areas, its refused candidates as grey crosses (the rule in their hover text), says in the
Rule Viewer that a pass into the area is refused, and shows the rivals' choices beside the best
pass while the "rivals" box is on.

The README's picture of the planning view (an ssl-a scene with the rivals on) is saved by
``python tests/test_page.py --screenshot docs/simulator.png``.
"""

from __future__ import annotations

from typing import Any

import pagekit
from pagekit import Page, require_browser, wait_for

require_browser()

# the shared fixtures (tests/pagekit.py): chromium and the real app per module, a page per test
browser = pagekit.browser
server = pagekit.server
page = pagekit.page

#: Teammate 2 stands in the defense area we attack (x from 4.2 to 6, |y| up to 1.8 on ssl-a).
SCENE: dict[str, Any] = {
    "field": "ssl-a",
    "team": [
        {"id": 1, "x": -1.0, "y": 0.5},
        {"id": 2, "x": 5.0, "y": 0.8},
        {"id": 3, "x": 1.0, "y": -2.5},
        {"id": 4, "x": 2.5, "y": 3.0},
        {"id": 5, "x": -3.5, "y": -1.0},
    ],
    "opponents": [
        {"id": 1, "x": 2.0, "y": 0.0},
        {"id": 2, "x": 3.5, "y": -1.5},
        {"id": 3, "x": 0.5, "y": 2.5},
    ],
    "possessor": 1,
}

PLAN_WITH_PEERS = "!!(window.fuzzypassPage.plan() && window.fuzzypassPage.plan().peers)"


def test_both_defense_areas_are_drawn_at_the_presets_size(page: Page) -> None:
    pg = page.open(SCENE)
    preset = pg.evaluate("fetch('/api/model').then(r => r.json())")["presets"]["ssl-a"]
    areas = pg.eval_on_selector_all(
        "#layer-lines rect.defense-area",
        """rs => rs.map(r => ({side: r.dataset.area, x: +r.getAttribute('x'), y: +r.getAttribute('y'),
             width: +r.getAttribute('width'), height: +r.getAttribute('height'),
             fill: r.getAttribute('fill'), dash: getComputedStyle(r).strokeDasharray,
             title: r.querySelector('title').textContent}))""",
    )
    assert [a["side"] for a in areas] == ["own", "attack"]
    half, w, d = preset["length"] / 2, preset["defense_width"], preset["defense_depth"]
    assert (areas[0]["x"], areas[1]["x"]) == (-half, half - d)
    for a in areas:
        assert (a["y"], a["width"], a["height"]) == (-w / 2, d, w)
        assert a["fill"] == "url(#area-hatch)" and a["dash"] not in ("", "none"), "hatched, a dashed boundary"
        assert "only the goalkeeper" in a["title"]
    lines = pg.eval_on_selector_all(".pitch-line", "ls => ls.map(l => getComputedStyle(l).strokeDasharray)")
    assert set(lines) <= {"none", ""}, "the field lines stay solid: the areas are drawn unlike them"
    # a field without areas (the paper's) draws none
    pg.select_option("#preset", "paper")
    pg.click("#random-positioning")
    wait_for(pg, "window.fuzzypassPage.scene().field === 'paper'")
    assert pg.locator("#layer-lines .defense-area").count() == 0
    assert page.errors == []


def test_refused_candidates_are_grey_crosses_with_their_rule(page: Page) -> None:
    pg = page.open(SCENE)
    pg.check("#overlay-disks")
    page.wait_plan_current()
    plan = pg.evaluate("window.fuzzypassPage.plan()")
    model = pg.evaluate("fetch('/api/model').then(r => r.json())")
    words = [r["text"] for r in model["refusals"]]
    want = sorted((c[0], c[1], c[2]) for rec in plan["receivers"] for c in rec["refused"])
    assert want and {c for _, _, c in want} & {2, 3}, (
        "the scene has candidates in the area or runs through it"
    )
    drawn = pg.eval_on_selector_all(
        "#layer-disks .refused-candidate",
        """gs => gs.map(g => ({code: +g.dataset.refused, title: g.querySelector('title').textContent,
             stroke: getComputedStyle(g.querySelector('.refused-cross')).stroke,
             fill: getComputedStyle(g.querySelector('.refused-cross')).fill,
             tag: g.querySelector('.refused-cross').tagName}))""",
    )
    assert len(drawn) == len(want)
    assert sorted(d["code"] for d in drawn) == sorted(c for _, _, c in want)
    for d in drawn:
        assert d["title"] == f"refused: {words[d['code']]}"
        assert d["tag"] == "path" and d["stroke"] == "rgb(200, 200, 200)" and d["fill"] == "none"
    # the rated candidates stay dots in their grade's colour, as many as the plan rates
    rated = sum(len(rec["candidates"]) for rec in plan["receivers"])
    assert pg.locator("#layer-disks circle.candidate").count() == rated
    grey = pg.eval_on_selector_all(
        "#layer-disks circle.candidate",
        "cs => cs.filter(c => c.getAttribute('fill') === 'rgb(200,200,200)').length",
    )
    assert grey == 0
    # the hover text is reachable: the cross takes the pointer although its layer does not
    box = pg.locator("#layer-disks .refused-candidate .refused-hit").first.bounding_box()
    assert box is not None and box["width"] > 2
    assert page.errors == []


def test_the_rule_viewer_says_a_pass_into_the_area_is_refused(page: Page) -> None:
    pg = page.open(SCENE)
    pg.uncheck("#dynamic")  # static: teammate 2's pass is to where it stands, in the area
    page.wait_plan_current()
    pg.select_option("#destination", "2")
    wait_for(pg, "document.querySelector('#rule-viewer').dataset.refused === 'defense_area'")
    page.idle()
    note = pg.locator("#rv-refused")
    assert note.is_visible()
    assert note.inner_text().startswith("Refused by the rules: in a defense area.")
    row = pg.inner_text("#pass-table tbody tr[data-receiver='2']")
    assert "refused" in row and "∞" not in row.split("(")[0], row
    pg.select_option("#destination", "3")
    wait_for(pg, "document.querySelector('#rule-viewer').dataset.refused === undefined")
    page.idle()
    assert not note.is_visible()
    assert page.errors == []


def test_the_rivals_choices_are_drawn_beside_the_best_pass_when_asked(page: Page) -> None:
    pg = page.open(SCENE)
    assert not pg.is_checked("#overlay-rivals"), "off by default"
    assert "peers" not in pg.evaluate("window.fuzzypassPage.plan()"), "not asked for: not computed"
    assert pg.locator("#layer-rivals > *").count() == 0 and not pg.locator("#rivals-legend").is_visible()
    pg.check("#overlay-rivals")
    wait_for(pg, PLAN_WITH_PEERS)
    page.idle()
    peers = pg.evaluate("window.fuzzypassPage.plan().peers")
    drawn = pg.eval_on_selector_all(
        "#layer-rivals .rival-choice",
        """gs => gs.map(g => ({name: g.dataset.rival, receiver: +g.dataset.receiver,
             x2: +g.querySelector('line.rival-line:not(.casing)').getAttribute('x2'),
             y2: +g.querySelector('line.rival-line:not(.casing)').getAttribute('y2'),
             dash: g.querySelector('line.rival-line:not(.casing)').getAttribute('stroke-dasharray'),
             label: g.querySelector('.rival-label').textContent,
             stroke: getComputedStyle(g.querySelector('path.rival-marker:not(.casing)')).stroke,
             fill: getComputedStyle(g.querySelector('path.rival-marker:not(.casing)')).fill}))""",
    )
    assert [d["name"] for d in drawn] == ["thunderbots", "tigers"]
    assert [d["label"] for d in drawn] == ["T", "TM"]
    for d in drawn:
        p = peers[d["name"]]
        assert d["receiver"] == p["receiver"]
        assert abs(d["x2"] - p["pass_point"][0]) < 1e-9 and abs(d["y2"] + p["pass_point"][1]) < 1e-9
        assert d["dash"] and d["fill"] == "none", "a dashed line to a hollow marker"
    assert drawn[0]["stroke"] != drawn[1]["stroke"], "each rival its own colour"
    assert pg.locator("#rivals-legend").is_visible()
    best = pg.inner_text("#best-rivals")
    assert best.startswith(f"T me {peers['thunderbots']['receiver']} at") and " · TM me " in best
    # off again takes them away (the plan stays)
    pg.uncheck("#overlay-rivals")
    assert pg.locator("#layer-rivals > *").count() == 0
    assert not pg.locator("#rivals-legend").is_visible() and not pg.locator("#best-rivals").is_visible()
    assert page.errors == []


def test_the_rivals_fit_a_phone(page: Page) -> None:
    page.page.set_viewport_size({"width": 390, "height": 844})
    pg = page.open(SCENE)
    pg.check("#overlay-rivals")
    wait_for(pg, PLAN_WITH_PEERS)
    page.idle()
    assert pg.evaluate("document.documentElement.scrollWidth <= innerWidth")
    legend = pg.locator("#rivals-legend").bounding_box()
    field = pg.locator("#field-panel").bounding_box()
    assert legend is not None and field is not None
    assert legend["x"] >= field["x"] and legend["x"] + legend["width"] <= field["x"] + field["width"] + 1
    assert pg.locator("#best-rivals").is_visible()
    assert page.errors == []


def test_the_rivals_box_survives_a_reload(page: Page) -> None:
    pg = page.open(SCENE)
    pg.check("#overlay-rivals")
    wait_for(pg, PLAN_WITH_PEERS)
    page.idle()
    pg.wait_for_timeout(200)  # the scene is saved 50 ms after the box changes
    pg.reload()
    pg.wait_for_selector("body[data-ready='1']")
    page.idle()
    assert pg.is_checked("#overlay-rivals")
    wait_for(pg, PLAN_WITH_PEERS)
    assert pg.locator("#layer-rivals .rival-choice").count() == 2
    assert page.errors == []
