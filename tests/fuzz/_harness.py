"""Run one target of ``targets.py`` under atheris (``make fuzz``; needs the ``fuzz`` extra).

The ``fuzzypass`` modules are imported under atheris's instrumentation, so the
fuzzer is guided by coverage of the project's own code (not numpy's).
"""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

HERE = Path(__file__).resolve().parent


def load_targets() -> ModuleType:
    """``targets.py`` beside this file (``tests/`` is not a package)."""
    spec = importlib.util.spec_from_file_location("fuzzypass_fuzz_targets", HERE / "targets.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def run(name: str, argv: list[str]) -> None:
    """Fuzz target ``name`` with libFuzzer's arguments ``argv`` (e.g. ``-max_total_time=60 DIR``)."""
    import atheris

    with atheris.instrument_imports(include=["fuzzypass"]):
        import fuzzypass.fuzzy
        import fuzzypass.world  # noqa: F401

    target: Callable[[bytes], None] = load_targets().TARGETS[name]
    atheris.Setup(argv, target)
    atheris.Fuzz()
