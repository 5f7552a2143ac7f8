"""Take the README's screenshots of the page at three screen sizes (``python scripts/page_screens.py``).

A realistic 11 v 11 scene on an SSL Division A field, planned under the realistic physics
(Calculate pressed), photographed at 1400x900 (a desktop), 1024x768 (a small laptop) and
390x844 (a phone) as ``docs/screens/page-<width>x<height>.png``. It drives Debian's chromium
through Playwright with the real app on loopback (``tests/pagekit.py``), so it needs what the
browser tests need. Each picture is checked to stay under 300 KB.

Run again after a change of the page's layout: the scene and its seed are fixed, so the
pictures change only where the page does. ``--out DIR`` writes them elsewhere.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import pagekit  # noqa: E402  (tests/pagekit.py, found through the line above)

#: The pictures' screen sizes: name -> viewport.
SIZES: dict[str, dict[str, int]] = {
    "page-1400x900": {"width": 1400, "height": 900},
    "page-1024x768": {"width": 1024, "height": 768},
    "page-390x844": {"width": 390, "height": 844},
}

#: The scene: Division A, 11 a side, a fixed seed.
SCENE = {"seed": 5, "preset": "ssl-a", "players": 11}

#: Largest picture kept (bytes).
MAX_BYTES = 300_000


def planned_page(browser: Any, server: pagekit.Server, viewport: dict[str, int]) -> pagekit.Page:
    """A page at ``viewport`` with the realistic 11 v 11 scene opened and Calculate pressed."""
    page = pagekit.Page(browser, server)
    page.page.set_viewport_size(viewport)
    pg = page.open(server.post("/api/random", SCENE)["scenario"])
    pg.select_option("#physics", "realistic")
    page.wait_plan_current()
    pg.click("#calculate")
    page.wait_plan_current()
    pg.evaluate("window.scrollTo(0, 0)")  # the top of the page: the header, the field and its actions
    page.idle()
    return page


def take(out: Path) -> list[Path]:
    """Save one picture per size in ``out``; returns their paths."""
    out.mkdir(parents=True, exist_ok=True)
    saved = []
    with pagekit.Server() as server, pagekit.chromium() as browser:
        for name, viewport in SIZES.items():
            page = planned_page(browser, server, viewport)
            path = out / f"{name}.png"
            page.page.screenshot(path=str(path))
            if page.errors:
                raise SystemExit(f"{name}: the page reported errors: {page.errors}")
            page.context.close()
            size = path.stat().st_size
            if size > MAX_BYTES:
                raise SystemExit(f"{path}: {size} bytes, over {MAX_BYTES}")
            print(f"{path} {viewport['width']}x{viewport['height']} {size // 1000} kB")
            saved.append(path)
    return saved


def main() -> None:
    """The command line: ``--out DIR`` (default ``docs/screens``)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "screens", help="folder of the pictures")
    take(ap.parse_args().out)


if __name__ == "__main__":
    main()
