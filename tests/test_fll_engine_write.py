"""Engines of rule blocks written back as FLL (fuzzypass.fuzzy.fll_engine_write).

Every Debian example, written and read again, evaluates to the same bits and writes the same
text a second time; the fuzzylite CLI gives the written engines' outputs too. The live checks
skip without the Debian package.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzylite_cli import need_fuzzylite, run_fuzzylite
from fuzzypass.fuzzy import fll
from fuzzypass.fuzzy.fll_engine_write import dump_engine, dumps_engine
from fuzzypass.fuzzy.system import FuzzySystem

EXAMPLES = Path("/usr/share/doc/fuzzylite/examples")
EXAMPLE_FILES = sorted(EXAMPLES.glob("**/*.fll"))


def _rows(engine: fll.FllEngine, n: int, seed: int) -> np.ndarray:
    """Seeded rows over each input's range and a little below it (where nothing may fire)."""
    net, system = engine.network, engine.system
    inputs = net.inputs if net is not None else system.inputs  # type: ignore[union-attr]
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(lo - 0.1 * (hi - lo), hi, n) for lo, hi in (v.range for v in inputs)])


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: str(p.relative_to(EXAMPLES)))
def test_every_example_written_back_evaluates_to_the_same_bits(path: Path, tmp_path: Path) -> None:
    engine = fll.read(path.read_text())
    text = dumps_engine(engine)
    again = fll.read(text)
    x = _rows(engine, 400, 1)
    np.testing.assert_array_equal(again.evaluate(x), engine.evaluate(x))
    assert dumps_engine(again) == text
    dump_engine(again, tmp_path / "written.fll")
    assert (tmp_path / "written.fll").read_text() == text


def test_the_cli_evaluates_the_written_engines_as_fuzzypass_does(tmp_path: Path) -> None:
    need_fuzzylite()
    if not EXAMPLE_FILES:
        pytest.skip("the Debian package fuzzylite is not installed")
    written = 0
    for path in EXAMPLE_FILES:
        engine = fll.read(path.read_text())
        net = engine.network
        if net is None:  # the single systems are the writer of fll.dumps, checked in test_fll.py
            continue
        out = tmp_path / path.name
        out.write_text(dumps_engine(engine))
        x = _rows(engine, 300, 2)
        ref = run_fuzzylite(out, FuzzySystem(net.name, "mamdani", net.inputs, net.outputs, ()), x, tmp_path)
        ours = engine.evaluate(x)
        assert np.array_equal(np.isnan(ours), np.isnan(ref)), path
        span = np.array([hi - lo for lo, hi in (v.range for v in net.outputs)])
        assert (np.abs(np.nan_to_num(ours - ref)) / span).max() <= 1e-9, path
        written += 1
    assert written >= 9  # the chained, multi-block, locked and Function-term examples


def test_a_single_system_is_written_as_fll_dumps_writes_it() -> None:
    text = (EXAMPLES / "mamdani" / "SimpleDimmer.fll").read_text() if EXAMPLES.is_dir() else None
    if text is None:
        pytest.skip("the Debian package fuzzylite is not installed")
    engine = fll.read(text)
    assert engine.system is not None and dumps_engine(engine) == fll.dumps(engine.system, resolution=200)
    with pytest.raises(fll.FisFormatError, match="needs a system or a network"):
        dumps_engine(fll.FllEngine(None, None))
