"""An interval type-2 system on the page, in a real browser (Debian's chromium, the real app).

An upload of the paper's rules with a lower MF on every set: the system panel names the kind
of system and draws each set's footprint of uncertainty (a filled polygon between the upper
curve and the lower one, which lies under it), and the Rule Viewer shows every rule's firing
interval and the output's ``[y_l, y_r]`` beside the crisp grade; on a phone, the shipped
``paper-type2`` chosen from the system chooser fits the width.
"""

from __future__ import annotations

from typing import Any

import pagekit
from pagekit import Page, require_browser, wait_for

require_browser()

from fuzzypass.fuzzy import load_system  # noqa: E402
from fuzzypass.fuzzy.type2 import LowerMF, Type2System  # noqa: E402
from fuzzypass.fuzzy.type2_fis import dumps  # noqa: E402

# the shared fixtures (tests/pagekit.py): chromium and the real app per module, a page per test
browser = pagekit.browser
server = pagekit.server
page = pagekit.page

PHONE = {"width": 390, "height": 844}


def type2_text() -> str:
    """The paper's system, every set with lower scale 0.8 and lag 0.2, as a Version=3.0 .fis."""
    paper = load_system("paper")
    low = LowerMF(0.8, (0.2, 0.2))

    def lowers(variables: Any) -> tuple[tuple[LowerMF, ...], ...]:
        return tuple(tuple(low for _ in v.terms) for v in variables)

    return dumps(Type2System(paper, lowers(paper.inputs), lowers(paper.outputs)))


def upload_type2(page: Page) -> Any:
    """Open the page, upload the type-2 system and wait until the Rule Viewer shows its intervals."""
    pg = page.open()
    pg.set_input_files(
        "#fis-upload",
        files=[{"name": "pass_t2.fis", "mimeType": "text/plain", "buffer": type2_text().encode()}],
    )
    wait_for(pg, "document.querySelector('#system-source').dataset.type2 === '1'")
    wait_for(pg, "document.querySelector('#rule-viewer').dataset.interval !== undefined")
    page.idle()
    return pg


#: Per footprint polygon of the system panel: the y of its upper and lower curve at each point.
CURVES = """() => [...document.querySelectorAll('#mf-plots polygon.fou')].map(p => {
  const svg = p.ownerSVGElement, term = p.dataset.term;
  const ys = (q) => q.getAttribute('points').trim().split(/\\s+/).map(s => +s.split(',')[1]);
  return {term,
          upper: ys(svg.querySelector(`polyline[data-term="${term}"][data-curve="upper"]`)),
          lower: ys(svg.querySelector(`polyline[data-term="${term}"][data-curve="lower"]`))};
})"""


def test_type2_sets_are_drawn_as_footprints_and_the_rule_viewer_shows_intervals(page: Page) -> None:
    pg = upload_type2(page)
    assert "interval type-2 mamdani, karnikmendel type reduction" in pg.inner_text("#system-source")
    assert pg.is_hidden("#fll-download"), "a type-2 system has no .fll form"
    system = pg.evaluate("fetch('/api/system').then(r => r.json())")
    sets = sum(len(v["terms"]) for v in [*system["inputs"], *system["outputs"]])
    curves = pg.evaluate(CURVES)
    assert len(curves) == sets == 33  # 4 inputs of 3 sets, an output of 21
    for c in curves:  # SVG y grows downward: the lower MF is at or below the upper one everywhere
        assert len(c["upper"]) == len(c["lower"]) == 121
        assert all(lo >= up - 1e-6 for lo, up in zip(c["lower"], c["upper"], strict=True)), c["term"]
        assert any(lo > up + 1 for lo, up in zip(c["lower"], c["upper"], strict=True)), c["term"]
    # the Rule Viewer: the inputs' footprints, every rule's firing interval, the output's interval
    inputs = sum(len(v["terms"]) for v in system["inputs"])
    assert pg.locator("#rv-inputs polygon.fou").count() == inputs
    assert pg.inner_text("#rv-rules thead").split("\t")[-2].strip() == "firing [lower, upper]"
    cells = pg.eval_on_selector_all(
        "#rv-rules td.firing", "ts => ts.map(t => [+t.dataset.lower, +t.dataset.upper])"
    )
    assert len(cells) == 42 and all(0 <= lo <= up <= 1 for lo, up in cells)
    assert any(lo < up for lo, up in cells), "a rule that fires does so on an interval"
    y_l, y_r = map(float, pg.get_attribute("#rule-viewer", "data-interval").split())
    grade = float(pg.get_attribute("#rule-viewer", "data-grade"))
    assert y_l < grade < y_r
    assert f"[{y_l:.2f}, {y_r:.2f}]".replace("-", "−") in pg.inner_text("#rv-grade")
    assert pg.locator("#rv-output polygon.aggregated-lower").count() == 1
    assert pg.locator("#rv-output line.interval-line").count() == 2
    assert page.errors == []


def test_the_shipped_type2_system_chosen_on_a_phone_fits_its_width(page: Page) -> None:
    page.page.set_viewport_size(PHONE)
    pg = page.open()
    pg.select_option("#system-choice", "paper-type2")
    wait_for(pg, "document.querySelector('#system-source').dataset.source === 'paper-type2'")
    wait_for(pg, "document.querySelector('#rule-viewer').dataset.interval !== undefined")
    page.idle()
    assert pg.get_attribute("#system-source", "data-type2") == "1"
    assert pg.locator("#rv-rules td.firing[data-lower]").count() == 42
    assert pg.evaluate("document.documentElement.scrollWidth <= innerWidth")
    width = pg.evaluate("document.querySelector('#rule-viewer').getBoundingClientRect().width")
    assert width <= PHONE["width"]
    assert pg.locator("#mf-plots polygon.fou").count() == 33
    assert page.errors == []
