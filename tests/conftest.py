"""Test settings: Hypothesis runs derandomized by default, so CI sees the same examples every run.

``pytest --hypothesis-profile=explore`` searches with fresh random examples, ten times as many.
"""

from __future__ import annotations

from hypothesis import settings

settings.register_profile("default", derandomize=True, deadline=None)
settings.register_profile("explore", max_examples=1000, deadline=None)
settings.load_profile("default")
