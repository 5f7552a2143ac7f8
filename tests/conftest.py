"""Test settings: Hypothesis runs derandomized by default, so CI sees the same examples every run.

``pytest --hypothesis-profile=explore`` searches with fresh random examples, ten times as many.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import settings

# the browser tests share tests/pagekit.py (imported as ``pagekit``; pytest imports test files
# without putting their folder on the path)
_TESTS = Path(__file__).resolve().parent
sys.path.insert(0, str(_TESTS))

settings.register_profile("default", derandomize=True, deadline=None)
settings.register_profile("explore", max_examples=1000, deadline=None)
settings.load_profile("default")


@pytest.fixture(scope="session")
def ray_local() -> Iterator[Any]:
    """One local Ray instance with 2 CPUs for the whole session (skips without the ``cluster`` extra).

    The test modules (``tests/``) are sent to the workers by value, so a test can run its own
    functions as tasks.
    """
    ray = pytest.importorskip("ray")
    from ray import cloudpickle

    started = not ray.is_initialized()
    if started:
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        # A busy machine (both cores taken by other work) can starve the node's processes for
        # seconds: Ray's default health check declares a node dead after 5 missed checks of
        # 10 s each; here it takes 60 missed checks, so a slow node is waited for, not lost.
        # Ray gives a starting node 30 s to register (a constant of its own); a starved machine can
        # miss that, so the start is tried up to three times.
        for attempt in range(3):
            try:
                ray.init(
                    num_cpus=2,
                    include_dashboard=False,
                    log_to_driver=False,
                    _system_config={"health_check_timeout_ms": 30_000, "health_check_failure_threshold": 60},
                )
                break
            except Exception:
                ray.shutdown()
                if attempt == 2:
                    raise
    for name, module in list(sys.modules.items()):
        if name.startswith("test_") and getattr(module, "__file__", "").startswith(str(_TESTS)):
            cloudpickle.register_pickle_by_value(module)
    yield ray
    if started:
        ray.shutdown()


# What runs on which worker of ``pytest -n`` (addopts: two workers, ``--dist loadgroup``). Each test
# file is one unit, so that its module fixtures (a server, chromium, a tuned system) are built once.
# Tests that want the machine to themselves run one after another on one worker, in groups: the
# browser tests (chromium, frame rates, drag latency), everything on Ray (the session's local
# instance, or a head of its own) and Octave. The other worker meanwhile runs the rest.
_GROUP_BY_FIXTURE = {"browser": "browser", "ray_local": "ray", "octave_live": "octave"}
_GROUP_BY_FILE = {"test_cluster_token.py": "ray"}


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Give each test its ``xdist_group``: its own mark, the group of a fixture it takes or of its file, else its file."""
    for item in items:
        if item.get_closest_marker("xdist_group") is not None:  # a file's own mark wins
            continue
        names = getattr(item, "fixturenames", ())
        group = next((g for name, g in _GROUP_BY_FIXTURE.items() if name in names), None)
        group = group or _GROUP_BY_FILE.get(item.path.name) or item.nodeid.split("::", 1)[0]
        item.add_marker(pytest.mark.xdist_group(group))
