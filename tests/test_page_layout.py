"""The page's layouts at three screen sizes, measured in the browser (issue 29, problems 2, 4 and 12).

A phone (390x844), a small laptop (1024x768) and a desktop (1400x900), each with an 11 v 11
scene on an SSL Division A field planned under the realistic physics. What is measured: where
the field, its labels and the scene's actions are on screen (bounding boxes, computed font sizes
times the drawing's screen scale, scroll positions), that the field zooms and pans, that the
table of every teammate never hides columns without a sign, and that the header's link opens a
key which names every kind of mark the field draws.
"""

from __future__ import annotations

from typing import Any

import pytest

import pagekit
from pagekit import Page, Server, require_browser, wait_for

require_browser()

browser = pagekit.browser
server = pagekit.server
page = pagekit.page

PHONE = {"width": 390, "height": 844}
LAPTOP = {"width": 1024, "height": 768}
DESKTOP = {"width": 1400, "height": 900}
VIEWPORTS = {"phone": PHONE, "laptop": LAPTOP, "desktop": DESKTOP}

#: The scene: Division A, 11 a side (its defense areas, crowded robots).
SCENE = {"seed": 5, "preset": "ssl-a", "players": 11}


def planned(page: Page, server: Server, viewport: dict[str, int], scene: dict[str, Any] | None = None) -> Any:
    """The page at ``viewport`` with the 11 v 11 scene under realistic physics, Calculate pressed."""
    page.page.set_viewport_size(viewport)
    pg = page.open(scene or server.post("/api/random", SCENE)["scenario"])
    pg.select_option("#physics", "realistic")
    page.wait_plan_current()
    pg.click("#calculate")
    page.wait_plan_current()
    return pg


def box(pg: Any, selector: str) -> dict[str, float]:
    """The element's bounding box in the viewport, with the viewport's size."""
    return dict(
        pg.evaluate(
            """s => { const b = document.querySelector(s).getBoundingClientRect();
                 return {top: b.top, left: b.left, bottom: b.bottom, right: b.right, width: b.width, height: b.height,
                         vw: innerWidth, vh: innerHeight, scrollY: scrollY}; }""",
            selector,
        )
    )


def inside_viewport(b: dict[str, float]) -> bool:
    return b["top"] >= 0 and b["left"] >= 0 and b["bottom"] <= b["vh"] + 0.5 and b["right"] <= b["vw"] + 0.5


def uncovered(pg: Any, selector: str) -> bool:
    """Whether the element itself is what the screen shows at its centre (nothing drawn over it)."""
    return bool(
        pg.evaluate(
            """s => { const e = document.querySelector(s); const b = e.getBoundingClientRect();
                 const hit = document.elementFromPoint(b.left + b.width / 2, b.top + b.height / 2);
                 return !!hit && (hit === e || e.contains(hit)); }""",
            selector,
        )
    )


#: The on-screen size (px) of every label of the field: computed font size times the text's screen scale.
LABEL_SIZES = """() => {
  const px = t => parseFloat(getComputedStyle(t).fontSize) * t.getScreenCTM().a;
  const grades = [...document.querySelectorAll('#field .grade-label')].map(px);
  const numbers = [...document.querySelectorAll('#field .robot')]
    .filter(g => Number(g.dataset.scale) >= 0.999).map(g => px(g.querySelector('.num')));
  const crowded = [...document.querySelectorAll('#field .robot')].filter(g => Number(g.dataset.scale) < 0.999).length;
  return {grades, numbers, crowded};
}"""


def view_box(pg: Any) -> list[float]:
    return [float(v) for v in pg.evaluate("document.getElementById('field').getAttribute('viewBox')").split()]


# ---------------------------------------------------------------- problem 2: the phone


def test_problem_2_phone_field_fills_the_width_and_its_labels_are_11_px(page: Page, server: Server) -> None:
    pg = planned(page, server, PHONE)
    field = box(pg, "#field")
    assert field["left"] <= 1 and field["right"] >= PHONE["width"] - 1, field  # edge to edge
    assert pg.evaluate("document.documentElement.scrollWidth <= innerWidth")
    sizes = pg.evaluate(LABEL_SIZES)
    assert len(sizes["grades"]) >= 10 and len(sizes["numbers"]) >= 10, sizes
    assert min(sizes["grades"]) >= 11, sizes["grades"]
    assert min(sizes["numbers"]) >= 11, sizes["numbers"]
    # the phone's field starts zoomed in on the ball's side of the field, the ball in view
    assert float(pg.get_attribute("#field", "data-zoom")) > 1
    ball = box(pg, "#ball")
    assert field["left"] <= ball["left"] and ball["right"] <= field["right"], (ball, field)
    assert field["top"] <= ball["top"] and ball["bottom"] <= field["bottom"], (ball, field)
    assert page.errors == []


def test_problem_2_phone_field_zooms_and_pans(page: Page, server: Server) -> None:
    pg = planned(page, server, PHONE)
    start = view_box(pg)
    pg.click("#zoom-fit")
    whole = view_box(pg)
    assert pg.get_attribute("#field", "data-zoom") == "1.000"
    assert whole[2] > start[2] * 1.4, (start, whole)  # the whole field's length: 12 m and the margins
    assert whole[2] >= 12 + 1.4 - 1e-6
    pg.click("#zoom-in")
    pg.click("#zoom-in")
    zoomed = view_box(pg)
    assert zoomed[2] < whole[2] / 2, (whole, zoomed)
    # a drag on the empty pitch (the top margin, no robot there) pans the zoomed field
    f = box(pg, "#field")
    x, y = f["left"] + f["width"] * 0.5, f["top"] + 8
    assert pg.evaluate("([x, y]) => !document.elementFromPoint(x, y).closest('.robot, .robot-hit')", [x, y])
    pg.mouse.move(x, y)
    pg.mouse.down()
    pg.mouse.move(x - 120, y + 30, steps=6)
    pg.mouse.up()
    panned = view_box(pg)
    assert panned[0] > zoomed[0] + 1, (zoomed, panned)  # dragged left: the window moved right
    assert panned[2] == pytest.approx(zoomed[2])
    # Ctrl + wheel (a touchpad's pinch) zooms out about the pointer
    pg.mouse.move(f["left"] + f["width"] / 2, f["top"] + f["height"] / 2)
    pg.keyboard.down("Control")
    pg.mouse.wheel(0, 120)
    pg.keyboard.up("Control")
    wait_for(
        pg,
        "([w]) => parseFloat(document.getElementById('field').getAttribute('viewBox').split(' ')[2]) > w + 0.5",
        [panned[2]],
    )
    # the robots' touch targets stay 36 px at every zoom
    hit = pg.evaluate(
        "Math.min(...[...document.querySelectorAll('#field .robot-hit')].map(c => c.getBoundingClientRect().width))"
    )
    assert hit >= 32
    assert page.errors == []


def test_problem_2_phone_actions_in_reach_while_the_field_is_in_view(page: Page, server: Server) -> None:
    pg = planned(page, server, PHONE)
    pg.evaluate("window.scrollTo(0, 0)")
    field = box(pg, "#field")
    assert inside_viewport(field), field
    for button in ("#calculate", "#send-dest", "#send-best"):
        b = box(pg, button)
        assert inside_viewport(b), (button, b)
        assert b["top"] >= field["bottom"] - 1  # under the field, not over it
        assert b["width"] >= 32 and b["height"] >= 32, (button, b)
        assert uncovered(pg, button), button
    # scrolled so that only the field's lower part shows, the actions are still on screen
    pg.evaluate(
        "window.scrollTo(0, document.getElementById('field').getBoundingClientRect().top + scrollY + 200)"
    )
    assert inside_viewport(box(pg, "#send-best"))
    pg.evaluate("window.scrollTo(0, 0)")
    # the pass plays in view: the page does not scroll and the ball stays on the field's box
    before = box(pg, "#field")["scrollY"]
    pg.evaluate("delete document.querySelector('#outcome').dataset.outcome")
    pg.click("#send-best")
    outside = pg.evaluate(
        """() => new Promise(resolve => {
             const field = document.getElementById('field'); let frames = 0, out = 0; const end = performance.now() + 8000;
             const step = () => {
               const ball = document.getElementById('ball'); const f = field.getBoundingClientRect();
               if (ball) { const b = ball.getBoundingClientRect(); frames++;
                 if (b.left < f.left || b.right > f.right || b.top < f.top || b.bottom > f.bottom || f.top < 0 || f.bottom > innerHeight) out++; }
               const o = document.querySelector('#outcome').dataset.outcome;
               if ((o && o !== 'running') || performance.now() > end) resolve({frames, out, o});
               else requestAnimationFrame(step); };
             step(); })"""
    )
    assert outside["frames"] >= 5 and outside["out"] == 0, outside
    assert box(pg, "#field")["scrollY"] == before
    assert page.errors == []


# ---------------------------------------------------------------- problem 4: 1024x768


def test_problem_4_best_pass_and_field_in_view_after_calculate_at_1024x768(
    page: Page, server: Server
) -> None:
    page.page.set_viewport_size(LAPTOP)
    pg = page.open(server.post("/api/random", SCENE)["scenario"])
    pg.select_option("#physics", "realistic")
    page.wait_plan_current()
    assert inside_viewport(box(pg, "#calculate"))  # Calculate is pressed without scrolling
    pg.click("#calculate")
    page.wait_plan_current()
    assert box(pg, "#field")["scrollY"] == 0
    for part in ("#field", "#best-pass", "#best-grade", "#pass-table tbody tr"):
        assert inside_viewport(box(pg, part)), part
    assert pg.inner_text("#best-grade").strip() not in ("", "—")
    assert page.errors == []


def table_columns(pg: Any) -> dict[str, Any]:
    """The table's columns shown, all of them, and whether its box scrolls sideways and says so."""
    return dict(
        pg.evaluate(
            """() => { const wrap = document.querySelector('#table-panel .table-wrap');
                 const ths = [...document.querySelectorAll('#pass-table thead th')];
                 const hint = document.querySelector('#table-panel .scroll-hint');
                 const toggle = document.querySelector('#table-panel .columns-toggle');
                 const shown = e => !!e && e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden';
                 return {all: ths.length, shown: ths.filter(shown).length, scrolls: wrap.scrollWidth > wrap.clientWidth + 1,
                         hint: shown(hint), toggle: shown(toggle), more: wrap.dataset.more || ''}; }"""
        )
    )


@pytest.mark.parametrize("size", ["laptop", "desktop"])
def test_problem_4_table_shows_its_columns_or_a_compact_form(page: Page, server: Server, size: str) -> None:
    pg = planned(page, server, VIEWPORTS[size])
    cols = table_columns(pg)
    assert cols["all"] == 9
    # never hidden without a sign: either every column fits, or a compact form fits and a button shows the rest
    assert not cols["scrolls"] or cols["hint"], cols
    if cols["shown"] < cols["all"]:
        assert cols["toggle"] and not cols["scrolls"] and cols["shown"] >= 4, cols
    if size == "desktop":
        return
    assert cols["shown"] < cols["all"], cols  # 1024 px: the compact form
    pg.click("#table-panel .columns-toggle")
    cols = table_columns(pg)
    assert cols["shown"] == 9 and cols["scrolls"] and cols["hint"] and "right" in cols["more"], cols
    # scrolled to its end: nothing more to its right, the note goes
    pg.evaluate(
        "(() => { const w = document.querySelector('#table-panel .table-wrap'); w.scrollLeft = w.scrollWidth; })()"
    )
    wait_for(pg, "!(document.querySelector('#table-panel .table-wrap').dataset.more || '').includes('right')")
    assert not table_columns(pg)["hint"]
    pg.click("#table-panel .columns-toggle")
    assert table_columns(pg)["shown"] < 9
    assert page.errors == []


# ---------------------------------------------------------------- problem 12: the key


@pytest.mark.parametrize("size", ["phone", "laptop", "desktop"])
def test_problem_12_header_links_to_the_key_which_says_crowded_robots_are_smaller(
    page: Page, server: Server, size: str
) -> None:
    pg = planned(page, server, VIEWPORTS[size])
    assert inside_viewport(box(pg, "#key-link"))
    hash_before = pg.evaluate("location.hash")
    assert not pg.evaluate("document.getElementById('key').open")
    pg.click("#key-link")
    assert pg.evaluate("document.getElementById('key').open")
    wait_for(
        pg,
        "(() => { const b = document.querySelector('#key summary').getBoundingClientRect(); return b.top >= 0 && b.bottom <= innerHeight; })()",
    )
    assert pg.evaluate("location.hash") == hash_before  # the scene's link stays in the address
    crowded = pg.inner_text("#key-markers li[data-marker='crowded']")
    assert "smaller" in crowded and "crowded" in crowded.lower()
    # the scene has crowded robots, drawn smaller than the others
    assert pg.evaluate(LABEL_SIZES)["crowded"] >= 1
    assert page.errors == []


#: What the field draws -> the key's entry for it.
DRAWN = {
    ".defense-area": "defense-area",
    ".refused-cross": "refused-candidate",
    ".rival-choice": "rivals",
    ".shot-line": "shot",
    ".chip-air": "chip",
    ".pass-line.best": "best-pass",
    ".robot[data-scale^='0.']": "crowded",
}


def test_problem_12_the_key_explains_every_new_output(page: Page, server: Server) -> None:
    page.page.set_viewport_size(DESKTOP)
    # a scene where shots, chips, refused candidates and the rivals are all drawn
    pg = planned(
        page,
        server,
        DESKTOP,
        server.post("/api/random", {"seed": 33, "preset": "ssl-a", "players": 6})["scenario"],
    )
    for check in ("#shots", "#chips", "#overlay-disks", "#overlay-rivals"):
        pg.check(check)
    page.wait_plan_current()
    wait_for(pg, "!!(window.fuzzypassPage.plan() && window.fuzzypassPage.plan().peers)")
    markers = set(pg.eval_on_selector_all("#key-markers li", "ls => ls.map(l => l.dataset.marker)"))
    drawn = {sel: pg.locator(f"#field {sel}").count() for sel in DRAWN if sel != ".robot[data-scale^='0.']"}
    for sel, marker in DRAWN.items():
        assert marker in markers, (sel, marker)
    for sel in (".defense-area", ".shot-line", ".rival-choice", ".refused-cross"):
        assert drawn[sel] >= 1, (sel, drawn)
    notes = set(pg.eval_on_selector_all("#key-notes li", "ls => ls.map(l => l.dataset.topic)"))
    assert {"measured-physics", "zoom"} <= notes
    held = pg.text_content("#key-markers li[data-marker='held']") or ""
    assert "held" in held and "grades" in held
    measured = pg.text_content("#key-notes li[data-topic='measured-physics']") or ""
    assert "measured" in measured and "learned" in measured
    assert page.errors == []
