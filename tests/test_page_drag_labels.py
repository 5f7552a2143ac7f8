"""The page's drag, grade labels and colours (issue 29, problems 7, 6 and 11), in Debian's chromium.

- Problem 7: a drag redraws only what changed (the dragged robot and the neighbours whose drawn
  size changed, the ball moved in place, a receiver's candidates only when its own changed), and
  at most one plan request is in flight, a newer move replacing the one queued (requests held
  and counted through Playwright's routing). The latency figure itself is a benchmark
  (``benchmarks/page_drag.py``), not a test.
- Problem 6: no two drawn grade labels intersect in crowded scenes (a crowded 5 v 5 under
  realistic physics, frames of an 11 v 11 replay, seeded random 11 v 11 scenes).
- Problem 11: the ball stays apart from the possessor ring and the pass lines' grade colours,
  and the timeline's "our ball" from "theirs", under simulated protanopia, deuteranopia and
  tritanopia (Machado, Oliveira and Fernandes 2009, severity 1) in CIE Lab: Delta E >= 20,
  with the colours read from the page.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pagekit
from pagekit import Page, Server, require_browser, wait_for

require_browser()

browser = pagekit.browser
server = pagekit.server
page = pagekit.page

#: Machado et al. (2009) simulation matrices at severity 1.0, on linear RGB.
CVD = {
    "protanopia": [
        [0.152286, 1.052583, -0.204868],
        [0.114503, 0.786281, 0.099216],
        [-0.003882, -0.048116, 1.051998],
    ],
    "deuteranopia": [
        [0.367322, 0.860646, -0.227968],
        [0.280085, 0.672501, 0.047413],
        [-0.011820, 0.042940, 0.968881],
    ],
    "tritanopia": [
        [1.255528, -0.076749, -0.178779],
        [-0.078411, 0.930809, 0.147602],
        [0.004733, 0.691367, 0.303900],
    ],
}
#: The least CIE Lab distance between two colours that must stay apart.
MIN_DELTA_E = 20.0

LABEL_BOXES = """() => [...document.querySelectorAll('#layer-passes text.grade-label')].map(t => {
    const b = t.getBBox(); return [b.x, b.y, b.x + b.width, b.y + b.height, t.textContent]; })"""


# ---------------------------------------------------------------- helpers


def overlapping(boxes: list[list[Any]]) -> list[tuple[str, str]]:
    """The pairs of label boxes ``[x0, y0, x1, y1, text]`` that intersect (by more than 1e-6)."""
    out = []
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            if min(a[2], b[2]) - max(a[0], b[0]) > 1e-6 and min(a[3], b[3]) - max(a[1], b[1]) > 1e-6:
                out.append((a[4], b[4]))
    return out


def labels_clear(pg: Any, where: str) -> list[list[Any]]:
    """The drawn grade labels' boxes, asserting that no two intersect."""
    boxes = pg.evaluate(LABEL_BOXES)
    assert not overlapping(boxes), f"{where}: labels overlap: {overlapping(boxes)}"
    return boxes


def grab(pg: Any, rid: int) -> tuple[float, float]:
    """The screen centre of teammate ``rid``'s body (the field scrolled into view)."""
    pg.locator("#field").scroll_into_view_if_needed()
    box = pg.locator(f"#robot-me-{rid} .body").bounding_box()
    return box["x"] + box["width"] / 2, box["y"] + box["height"] / 2


def lone_teammate(scene: dict[str, Any], away: float) -> int:
    """The teammate (not the possessor) farthest from every other robot, at least ``away`` m."""
    robots = [(p["x"], p["y"]) for side in ("team", "opponents") for p in scene[side]]
    best, gap = None, 0.0
    for p in scene["team"]:
        if p["id"] == scene["possessor"]:
            continue
        d = min(math.hypot(x - p["x"], y - p["y"]) for x, y in robots if (x, y) != (p["x"], p["y"]))
        if d > gap:
            best, gap = p["id"], d
    assert best is not None and gap > away, "no teammate stands alone"
    return int(best)


def crowded_5v5(server: Server) -> dict[str, Any]:
    """A 5 v 5 paper-field scene whose four receivers stand close together in a row (labels collide there)."""
    scene = server.post("/api/random", {"seed": 4, "players": 5})["scenario"]
    receivers = [p for p in scene["team"] if p["id"] != scene["possessor"]]
    for k, p in enumerate(receivers):
        p["x"], p["y"] = 1.5 + 0.55 * k, 1.0 + 0.3 * (k % 2)
    for k, p in enumerate(scene["opponents"]):
        p["x"], p["y"] = -3.0 + 1.6 * k, -3.0
    poss = next(p for p in scene["team"] if p["id"] == scene["possessor"])
    poss["x"], poss["y"] = -2.0, 0.5
    return scene


def lab(rgb: np.ndarray) -> np.ndarray:
    """CIE Lab (D65) of linear RGB rows, shape (n, 3) -> (n, 3)."""
    m = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
    xyz = rgb @ m.T / np.array([0.95047, 1.0, 1.08883])
    f = np.where(xyz > 216 / 24389, np.cbrt(xyz), (24389 / 27 * xyz + 16) / 116)
    return np.stack([116 * f[:, 1] - 16, 500 * (f[:, 0] - f[:, 1]), 200 * (f[:, 1] - f[:, 2])], axis=1)


def linear(colours: list[tuple[float, float, float]]) -> np.ndarray:
    """sRGB 0..255 triples -> linear RGB, shape (n, 3)."""
    c = np.asarray(colours, dtype=float) / 255
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def delta_e(a: tuple[float, float, float], b: tuple[float, float, float], deficiency: str | None) -> float:
    """CIE76 Delta E between two sRGB colours as seen with ``deficiency`` (None: normal vision)."""
    m = np.eye(3) if deficiency is None else np.array(CVD[deficiency])
    seen = np.clip(linear([a, b]) @ m.T, 0.0, 1.0)
    la, lb = lab(seen)
    return float(np.linalg.norm(la - lb))


def rgb_of(css: str) -> tuple[float, float, float]:
    """``rgb(r, g, b)`` or ``#rrggbb`` -> a triple."""
    css = css.strip()
    if css.startswith("#"):
        return tuple(int(css[i : i + 2], 16) for i in (1, 3, 5))  # type: ignore[return-value]
    inner = css[css.index("(") + 1 : css.index(")")].replace(",", " ").split()
    return tuple(float(v) for v in inner[:3])  # type: ignore[return-value]


# ---------------------------------------------------------------- problem 7: drag


OBSERVE = """() => {
  const touched = new Set();
  window.__drag = { touched, disksAdded: 0, ball: document.getElementById('ball') };
  window.__dragObs = new MutationObserver((records) => {
    for (const r of records) {
      const g = r.target.closest && r.target.closest('.robot');
      if (g && r.target.closest('#layer-robots')) touched.add(g.id);
      if (r.type === 'childList' && r.target.closest && r.target.closest('#layer-disks'))
        for (const n of r.addedNodes) if (n.dataset && n.dataset.disk !== undefined) window.__drag.disksAdded += 1;
    }
  });
  window.__dragObs.observe(document.getElementById('field'), { attributes: true, childList: true, subtree: true });
}"""


def test_problem_7_drag_redraws_only_what_changed(page: Page, server: Server) -> None:
    scene = server.post("/api/random", {"seed": 3, "players": 11})["scenario"]
    pg = page.open(scene)
    pg.check("#overlay-disks")
    page.wait_plan_current()
    rid = lone_teammate(scene, 1.2)
    other = next(p["id"] for p in scene["team"] if p["id"] not in (rid, scene["possessor"]))
    pg.click(f"#pass-table tbody tr[data-receiver='{other}']")  # the Destination stays put during the drag
    page.idle()
    plans0 = pg.evaluate("window.fuzzypassPage.stats.plans")
    cx, cy = grab(pg, rid)
    pg.mouse.move(cx, cy)
    pg.mouse.down()
    pg.evaluate(OBSERVE)
    for i in range(1, 21):
        pg.mouse.move(cx + 1.5 * i, cy + 0.5 * i)
        pg.wait_for_timeout(16)
    page.wait_plan_current()
    pg.mouse.up()
    page.idle()
    got = pg.evaluate(
        "() => { window.__dragObs.disconnect(); const d = window.__drag;"
        " return { touched: [...d.touched], disksAdded: d.disksAdded,"
        " sameBall: d.ball === document.getElementById('ball') }; }"
    )
    plans = pg.evaluate("window.fuzzypassPage.stats.plans") - plans0
    robots = len(scene["team"]) + len(scene["opponents"])
    receivers = len(scene["team"]) - 1
    assert plans >= 2, "the drag was planned"
    # the dragged robot stands alone: only it is redrawn, not the 21 others
    assert got["touched"] == [f"robot-me-{rid}"], f"{len(got['touched'])} of {robots} robots redrawn"
    assert got["sameBall"], "the ball is moved in place, not drawn anew"
    # the other receivers' candidates did not change: only the dragged receiver's disk is redrawn
    assert 1 <= got["disksAdded"] <= plans, (
        f"{got['disksAdded']} disks drawn for {plans} plans of {receivers} receivers"
    )
    assert page.errors == []


def test_problem_7_one_plan_in_flight_the_newest_move_replaces_the_queued_one(
    page: Page, server: Server
) -> None:
    scene = server.post("/api/random", {"seed": 3, "players": 11})["scenario"]
    pg = page.open(scene)
    rid = lone_teammate(scene, 1.2)
    held: list[Any] = []
    hold = [True]
    pg.route("**/api/plan", lambda route: held.append(route) if hold[0] else route.continue_())
    cx, cy = grab(pg, rid)
    pg.mouse.move(cx, cy)
    pg.mouse.down()
    pg.mouse.move(cx + 2, cy)
    wait_for(pg, "() => true")  # let the first request leave
    pg.wait_for_timeout(100)
    assert len(held) == 1, "the first move asks for its plan"
    for i in range(2, 31):
        pg.mouse.move(cx + 2 * i, cy)
    pg.wait_for_timeout(200)
    assert len(held) == 1, "29 moves while a plan is in flight send nothing more"
    held.pop().continue_()
    wait_for(pg, "() => true")
    for _ in range(50):
        if held:
            break
        pg.wait_for_timeout(20)
    assert len(held) == 1, "the queued moves leave as one request once the first is answered"
    sent = held[0].request.post_data_json["scenario"]
    newest = page.scene()
    assert next(p for p in sent["team"] if p["id"] == rid) == next(
        p for p in newest["team"] if p["id"] == rid
    )
    hold[0] = False
    held.pop().continue_()
    pg.mouse.up()
    page.wait_plan_current()
    assert page.errors == []


# ---------------------------------------------------------------- problem 6: labels


def test_problem_6_grade_labels_never_overlap_in_crowded_scenes(page: Page, server: Server) -> None:
    pg = page.open(crowded_5v5(server))
    pg.select_option("#physics", "realistic")
    page.wait_plan_current()
    boxes = labels_clear(pg, "crowded 5 v 5, realistic")
    best = pg.evaluate("window.fuzzypassPage.plan().best.receiver")
    assert pg.locator(f"#layer-passes text.grade-label[data-receiver='{best}']").count() == 1, (
        "the best's label"
    )
    # a label that finds no room is folded: its grade stays in the pass's hover text
    folded = pg.locator("#layer-passes g[data-folded='1'] title").all_inner_texts()
    assert len(boxes) + len(folded) == 4
    for seed in (1, 2, 3, 5, 8):
        scene = server.post("/api/random", {"seed": seed, "players": 11})["scenario"]
        pg.goto("about:blank")  # a new document: a change of the link's hash alone would not reload
        page.open(scene)
        page.wait_plan_current()
        labels_clear(pg, f"random 11 v 11, seed {seed}")
    assert page.errors == []


def test_problem_6_grade_labels_never_overlap_in_an_11v11_replay(page: Page, tmp_path: Path) -> None:
    from fuzzypass.world.sources.ssl_game import write_game_log

    log = tmp_path / "eleven.log"
    write_game_log(str(log), 12.0, players=11, cameras=2, hz=30, seed=2)  # receivers close at 5.5-10 s
    pg = page.open()
    pg.get_by_label("Open log").set_input_files(str(log))
    wait_for(
        pg, "window.fuzzypassPage.games().mode === 'replay' && window.fuzzypassPage.games().frame !== null"
    )
    drawn = 0
    for t in ("0:01.0", "0:05.5", "0:06.5", "0:07.5", "0:08.5", "0:09.5"):
        pg.fill("#replay-jump", t)
        pg.click("#replay-go")
        secs = float(t.split(":")[1])
        wait_for(pg, f"Math.abs(window.fuzzypassPage.games().frame.t - {secs}) < 0.1")
        page.idle()
        drawn += len(labels_clear(pg, f"replay at {t}"))
    assert drawn > 0, "the replay's frames drew grade labels"
    assert page.errors == []


# ---------------------------------------------------------------- problem 11: colours

COLOURS = """async () => {
  const ball = getComputedStyle(document.getElementById('ball')).fill;
  const ring = getComputedStyle(document.querySelector('#field .robot.possessor .halo')).stroke;
  const best = document.querySelector('#layer-passes .pass-line.best');
  const model = await (await fetch('/api/model')).json();
  const tl = await import('/static/js/games-timeline.js').catch(() => ({}));
  const key = (c) => { const e = document.querySelector(c); return e ? getComputedStyle(e).color : null; };
  return { ball, ring, best: best ? best.getAttribute('stroke') : null, ramp: model.grade.ramp,
           ours: tl.OURS || null, theirs: tl.THEIRS || null, oursKey: key('.ours-key'), theirsKey: key('.theirs-key') };
}"""


def test_problem_11_ball_ring_pass_lines_and_timeline_stay_apart_under_colour_blindness(page: Page) -> None:
    pg = page.open()
    page.wait_plan_current()
    c = pg.evaluate(COLOURS)
    ball, ring = rgb_of(c["ball"]), rgb_of(c["ring"])
    assert c["best"] is not None, "the best pass is drawn"
    ramp = [tuple(float(v) for v in s) for s in c["ramp"]]
    # every grade colour a pass line can take: the ramp's stops and 9 points between each two
    lines = [
        tuple(float(a + (b - a) * f) for a, b in zip(p, q, strict=True))
        for p, q in itertools.pairwise(ramp)
        for f in np.linspace(0, 1, 10)
    ]
    pairs: dict[str, tuple[Any, Any]] = {
        "ball / possessor ring": (ball, ring),
        "ball / best-pass line": (ball, rgb_of(c["best"])),
        "our ball / theirs (its key)": (rgb_of(c["oursKey"]), rgb_of(c["theirsKey"])),
    }
    pairs.update({f"ball / grade colour {i}": (ball, g) for i, g in enumerate(lines)})
    if c["ours"] and c["theirs"]:  # the timeline's own rectangles (games-timeline.js)
        pairs["our ball / theirs (timeline)"] = (rgb_of(c["ours"]), rgb_of(c["theirs"]))
    too_close = [
        f"{name} under {d}: {delta_e(a, b, d):.1f}"
        for name, (a, b) in pairs.items()
        for d in CVD
        if delta_e(a, b, d) < MIN_DELTA_E
    ]
    assert not too_close, too_close
    assert c["ours"] and c["theirs"], "games-timeline.js exports the timeline's colours (OURS, THEIRS)"
    assert page.errors == []


@pytest.mark.parametrize("deficiency", sorted(CVD))
def test_the_simulation_keeps_white_and_maps_pure_colours_as_published(deficiency: str) -> None:
    # the matrices' rows sum to 1 (white stays white), and the known confusions hold: a red and a
    # green of the same lightness collapse for a protan and a deutan, a blue and a teal for a tritan
    m = np.array(CVD[deficiency])
    assert np.allclose(m.sum(axis=1), 1.0, atol=1e-3)
    assert delta_e((255, 255, 255), (255, 255, 255), deficiency) == 0.0
    pair = ((40, 90, 200), (40, 170, 170)) if deficiency == "tritanopia" else ((200, 60, 40), (90, 120, 40))
    assert delta_e(*pair, deficiency) < 0.4 * delta_e(*pair, None)
