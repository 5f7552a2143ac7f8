"""Test settings: Hypothesis runs derandomized by default, so CI sees the same examples every run.

``pytest --hypothesis-profile=explore`` searches with fresh random examples, ten times as many.
"""

from __future__ import annotations

import sys
from pathlib import Path

from hypothesis import settings

# the browser tests share tests/pagekit.py (imported as ``pagekit``; pytest imports test files
# without putting their folder on the path)
sys.path.insert(0, str(Path(__file__).resolve().parent))

settings.register_profile("default", derandomize=True, deadline=None)
settings.register_profile("explore", max_examples=1000, deadline=None)
settings.load_profile("default")
