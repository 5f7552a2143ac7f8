"""The page's drag latency: from a mouse move to the table showing that move, timed inside the page.

A robot is dragged with mouse moves at 60 Hz (Playwright driving Debian's chromium, headless)
on an 11 v 11 and a 5 v 5 scene, against ``fuzzypass serve`` in its own process. The figure
is the page's own: from each move's event time stamp to the first rendered table of that
scene or a newer one (``window.fuzzypassPage.stats.dragLatencies``). Printed with its target
(issue 29: p90 at most 50 ms on 11 v 11, 30 ms on 5 v 5) and the ratio figure / target, and
where the time went (``stats.planPhases``: the wait for the request in flight, the round trip,
the rendering, each per answered plan).

Run alone (``python benchmarks/page_drag.py [--drags 3] [--moves 90]``) or from ``make bench``.
Skipped, with a line saying so, when chromium or Playwright is missing. Loopback only.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time
import urllib.error
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

#: Targets of issue 29 (ms, p90 of move -> table).
TARGETS = {"11 v 11": 50.0, "5 v 5": 30.0}
#: The scenes: /api/random bodies.
SCENES = {"11 v 11": {"seed": 3, "players": 11}, "5 v 5": {"seed": 3, "players": 5}}


def quantile(xs: list[float], q: float) -> float:
    """The ``q`` quantile of ``xs`` (nearest rank, as the page tests print it)."""
    s = sorted(xs)
    return s[int(q * (len(s) - 1))]


def grab_point(pg: Any, scene: dict[str, Any]) -> tuple[int, float, float]:
    """A teammate other than the possessor that is on top at its centre: (id, x px, y px)."""
    for p in scene["team"]:
        if p["id"] == scene["possessor"]:
            continue
        at = pg.evaluate(
            """id => { const g = document.getElementById('robot-me-' + id); const b = g.getBoundingClientRect();
                 const x = b.x + b.width / 2, y = b.y + b.height / 2;
                 const hit = document.elementFromPoint(x, y);
                 return hit && hit.closest('.robot, .robot-hit') ? [x, y] : null; }""",
            p["id"],
        )
        if at:
            return int(p["id"]), float(at[0]), float(at[1])
    raise RuntimeError("no teammate can be grabbed")


def drag_once(pg: Any, scene: dict[str, Any], moves: int, direction: int) -> None:
    """One drag of ``moves`` mouse moves, one every 1/60 s, then wait until the plan is current."""
    _rid, cx, cy = grab_point(pg, scene)
    pg.mouse.move(cx, cy)
    pg.mouse.down()
    t_next = time.perf_counter()
    for i in range(1, moves + 1):
        pg.mouse.move(cx + direction * 2.0 * i, cy + 0.4 * i)
        t_next += 1 / 60
        time.sleep(max(0.0, t_next - time.perf_counter()))
    from pagekit import wait_for  # the page's CSP forbids Playwright's own wait_for_function

    wait_for(pg, "window.fuzzypassPage.planCurrent()")
    pg.mouse.up()
    pg.evaluate("window.fuzzypassPage.idle()")


def measure(browser: Any, srv: Any, name: str, args: argparse.Namespace) -> dict[str, Any]:
    """Drag ``args.drags`` times on the scene ``name``: the latencies and the phases of the plans."""
    from pagekit import Page

    page = Page(browser, srv)
    scene = srv.post("/api/random", {**SCENES[name], "preset": args.preset})["scenario"]
    pg = page.open(scene)
    if args.physics != "paper":
        pg.select_option("#physics", args.physics)
    for overlay in filter(None, args.overlays.split(",")):
        pg.check(f"#overlay-{overlay}")
    page.wait_plan_current()
    pg.evaluate("window.fuzzypassPage.stats.dragLatencies.length = 0")
    pg.evaluate("(window.fuzzypassPage.stats.planPhases || []).length = 0")
    for k in range(args.drags):
        drag_once(pg, page.scene(), args.moves, 1 if k % 2 == 0 else -1)
    stats = pg.evaluate("window.fuzzypassPage.stats")
    page.context.close()
    if page.errors:
        raise RuntimeError(f"page errors: {page.errors[:3]}")
    return stats


def phase_line(stats: dict[str, Any]) -> str:
    """Where the time went, per answered plan: medians of each phase."""
    phases = stats.get("planPhases") or []
    if not phases:
        rt = stats.get("planRoundTrips") or []
        return (
            f"round trip to the table p50 {statistics.median(rt):.1f} ms (no phases recorded)" if rt else ""
        )
    cols = {k: [p[k] for p in phases if p.get(k) is not None] for k in phases[0]}
    return ", ".join(
        f"{k} p50 {statistics.median(v):.1f} p90 {quantile(v, 0.9):.1f}" for k, v in cols.items() if v
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--drags", type=int, default=3, help="drags per scene (default 3)")
    ap.add_argument("--moves", type=int, default=90, help="mouse moves per drag, at 60 Hz (default 90)")
    ap.add_argument("--preset", default="paper", help="the scenes' field preset (default paper)")
    ap.add_argument("--physics", default="paper", choices=["paper", "realistic"], help="the page's physics")
    ap.add_argument(
        "--overlays", default="", help="overlays to turn on as well as the pass lines: disks,heatmap,rivals"
    )
    args = ap.parse_args(argv)
    if not 1 <= args.drags <= 20 or not 10 <= args.moves <= 600:
        print("page_drag: --drags must be 1..20 and --moves 10..600", file=sys.stderr)
        return 2
    bad = set(filter(None, args.overlays.split(","))) - {"disks", "heatmap", "rivals"}
    if bad:
        print(f"page_drag: unknown overlays {sorted(bad)} (disks, heatmap, rivals)", file=sys.stderr)
        return 2
    from pagekit import CHROMIUM

    if not CHROMIUM.exists():
        print(f"page_drag: skipped, chromium is missing ({CHROMIUM}; apt-get install chromium)")
        return 0
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        print("page_drag: skipped, Playwright is missing (pip install playwright)")
        return 0
    from pagekit import ServerProcess, chromium

    print(
        f"page drag latency, mouse move -> table (page clock), {args.drags} drags of {args.moves} moves at 60 Hz;"
        f" preset {args.preset}, {args.physics} physics, overlays lines{',' + args.overlays if args.overlays else ''}"
    )
    print(f"  machine: {platform.machine()}, {_cores()} cores, load {_load()}, {platform.python_version()}")
    srv = ServerProcess()
    srv.start()
    try:
        try:
            srv.post("/api/random", {"seed": 1, "preset": args.preset})
        except urllib.error.HTTPError as e:
            print(
                f"page_drag: the server refused --preset {args.preset!r}: {e.read().decode()[:200]}",
                file=sys.stderr,
            )
            return 2
        with chromium() as browser:
            for name, target in TARGETS.items():
                stats = measure(browser, srv, name, args)
                lat = stats["dragLatencies"]
                p90 = quantile(lat, 0.9)
                print(
                    f"  {name}: n={len(lat)} p50 {statistics.median(lat):.1f} ms, p90 {p90:.1f} ms,"
                    f" max {max(lat):.1f} ms; target p90 <= {target:.0f} ms, ratio {p90 / target:.2f}"
                    f" ({'met' if p90 <= target else 'missed'}); plans {stats['plans']}"
                )
                print(f"    where the time went: {phase_line(stats)}")
    finally:
        srv.stop()
    return 0


def _cores() -> int:
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _load() -> str:
    import os

    return " ".join(f"{x:.2f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "?"


if __name__ == "__main__":
    sys.exit(main())
