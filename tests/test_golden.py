"""Golden outputs: the CLI and the API give byte-identical answers on fixed scenes and seeds.

The files in ``tests/data/golden`` were written by ``scripts/golden.py`` before the pass
model, the world package and the page were reorganised; a refactor must not change them.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("golden_cases", ROOT / "scripts" / "golden.py")
assert _spec is not None and _spec.loader is not None
golden = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(golden)


@pytest.mark.parametrize("name", sorted(golden.CASES))
def test_cli_output_is_unchanged(name: str) -> None:
    status, text = golden.run(name)
    assert status == 0
    assert text == (golden.GOLDEN / name).read_text(encoding="utf-8")


@pytest.mark.parametrize("name", sorted(golden.API_CASES))
def test_api_answer_is_unchanged(name: str) -> None:
    pytest.importorskip("fastapi")
    assert golden.run_api(name) == (golden.GOLDEN / name).read_text(encoding="utf-8")
