"""fuzzylite's engines of rule blocks (fuzzypass.fuzzy.fll_network) against the fuzzylite CLI.

Each engine here isolates one thing fuzzylite 6 does that a single system cannot say: the
order in which chained rules see an output, blocks with their own norms on one output,
``lock-range`` on inputs and outputs, and ``lock-previous``, which makes a row's result
depend on the rows before it (the CLI keeps one engine for a whole table). The live checks
skip without the CLI; the hand-computed ones run everywhere.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzylite_cli import run_fuzzylite
from fuzzypass.fuzzy import fll
from fuzzypass.fuzzy.fll_network import FllEngine
from fuzzypass.fuzzy.system import FuzzySystem

TOLERANCE = 1e-9  # of each output's range

_X = """Engine: {name}
InputVariable: x
  range: 0.000 1.000
  lock-range: {lock_x}
  term: low Triangle 0.000 0.000 0.600
  term: high Triangle 0.400 1.000 1.000
"""
_Y = """OutputVariable: y
  range: 0.000 1.000
  lock-range: {lock_y}
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: {default}
  lock-previous: {previous}
  term: low Triangle 0.000 0.000 1.000
  term: high Triangle 0.300 1.000 1.000
"""
_Z = """OutputVariable: z
  range: 0.000 10.000
  aggregation: AlgebraicSum
  defuzzifier: Centroid 300
  term: small Triangle 0.000 2.000 5.000
  term: big Triangle 4.000 8.000 10.000
"""

LOCKED = (
    _X.format(name="locked", lock_x="true")
    + _Y.format(lock_y="true", default="3.0", previous="false")
    + """RuleBlock:
  implication: Minimum
  rule: if x is high then y is low
"""
)

PREVIOUS = (
    _X.format(name="previous", lock_x="false")
    + _Y.format(lock_y="false", default="0.9", previous="true")
    + """RuleBlock:
  implication: Minimum
  rule: if x is very high then y is low
"""
)

# The first rule on z reads y before any rule wrote it (never fires); the second block
# reads y as the first block left it; two blocks with their own norms write z.
CHAINED = (
    _X.format(name="chained", lock_x="false")
    + _Y.format(lock_y="false", default="nan", previous="false")
    + _Z
    + """RuleBlock: first
  conjunction: Minimum
  disjunction: AlgebraicSum
  implication: Minimum
  rule: if y is high then z is big
  rule: if x is low then y is high
  rule: if x is high then y is low with 0.8
  rule: if y is high or y is somewhat low then z is small
RuleBlock: second
  conjunction: AlgebraicProduct
  disjunction: Maximum
  implication: AlgebraicProduct
  rule: if y is not high and x is high then y is very high and z is big
  rule: if y is low or x is very low then z is not small
"""
)


def _system(engine: FllEngine) -> FuzzySystem:
    """A system with the engine's variables (the CLI helper's columns)."""
    net = engine.network
    assert net is not None
    return FuzzySystem(net.name, "mamdani", net.inputs, net.outputs, ())


def _against_cli(text: str, x: np.ndarray, tmp_path: Path) -> np.ndarray:
    engine = fll.read(text)
    path = tmp_path / "engine.fll"
    path.write_text(text)
    ref = run_fuzzylite(path, _system(engine), x, tmp_path)
    ours = engine.evaluate(x)
    assert np.array_equal(np.isnan(ours), np.isnan(ref))
    span = np.array([hi - lo for lo, hi in (v.range for v in _system(engine).outputs)])
    err = np.where(np.isnan(ref), 0.0, np.abs(np.nan_to_num(ours - ref))) / span
    assert err.max() <= TOLERANCE, f"error {err.max():.3g} of the range"
    return ours


def test_lock_previous_carries_from_row_to_row(tmp_path: Path) -> None:
    x = np.array([[0.1], [0.8], [0.2], [0.95], [0.0], [0.3], [0.7]])
    ours = _against_cli(PREVIOUS, x, tmp_path)
    # No rule fires at x <= 0.4: the first row takes the default, the others the row before's value.
    assert ours[0, 0] == 0.9
    assert ours[2, 0] == ours[1, 0] and ours[4, 0] == ours[5, 0] == ours[3, 0] != ours[1, 0]
    engine = fll.read(PREVIOUS)
    assert engine.sequential and engine.network is not None
    # In pieces, each carrying the last values on, as fis eval does: the same bits.
    first, last = engine.network.evaluate(x[:3])
    second, _ = engine.network.evaluate(x[3:], last)
    np.testing.assert_array_equal(np.vstack([first, second]), ours)
    assert engine.network.evaluate(x[2:3])[0][0, 0] == 0.9  # alone, nothing to carry


def test_lock_previous_against_the_cli_on_many_rows(tmp_path: Path) -> None:
    x = np.random.default_rng(3).random((2000, 1)) * 1.2 - 0.1
    _against_cli(PREVIOUS, x, tmp_path)


def test_lock_range_clips_inputs_and_outputs(tmp_path: Path) -> None:
    x = np.array([[1.0], [1.25], [0.2], [-3.0], [0.75], [0.999]])
    ours = _against_cli(LOCKED, x, tmp_path)
    assert ours[1, 0] == ours[0, 0]  # x = 1.25 is read as 1
    assert ours[2, 0] == ours[3, 0] == 1.0  # the default 3 clipped to the range
    unlocked = fll.read(LOCKED.replace("lock-range: true", "lock-range: false")).evaluate(x)
    assert unlocked[1, 0] != ours[1, 0] and unlocked[2, 0] == 3.0


def test_chained_rules_and_blocks_with_their_own_norms(tmp_path: Path) -> None:
    x = np.random.default_rng(5).random((1000, 1)) * 1.1 - 0.05
    ours = _against_cli(CHAINED, x, tmp_path)
    inside = (x[:, 0] > 0) & (x[:, 0] < 1)
    assert np.isfinite(ours[inside]).all() and np.isnan(ours[x[:, 0] < 0]).all()
    # Without the first block's last rule and the second block, z sees only its first rule,
    # which read y before any rule wrote it: z never fires.
    cut = CHAINED.split("  rule: if y is high or")[0]
    alone = fll.read(cut).evaluate(x)
    assert np.isnan(alone[:, 1]).all() and np.isfinite(alone[:, 0]).any()


def test_fis_eval_runs_an_engine_in_row_order(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from fuzzypass.cli import fis_commands, main

    path = tmp_path / "previous.fll"
    path.write_text(PREVIOUS)
    x = np.random.default_rng(9).random((400, 1))
    rows = tmp_path / "rows.txt"
    rows.write_text("".join(f"{float(v)!r}\n" for v in x[:, 0]))
    monkeypatch.setattr(fis_commands, "EVAL_CHUNK_CHARS", 256)  # many pieces, the carry across them
    assert main(["fis", "eval", str(path), str(rows), "--jobs", "2"]) == 0
    out = np.array([float(v) for v in capsys.readouterr().out.split()])
    np.testing.assert_array_equal(out, fll.read(PREVIOUS).evaluate(x)[:, 0])
    assert main(["fis", "eval", str(path), str(rows), "--compat", "matlab"]) == 2
    assert "evaluated as fuzzylite does (--compat fuzzylite)" in capsys.readouterr().err
    assert main(["fis", "show", str(path)]) == 0  # an engine of rule blocks in words
    out = capsys.readouterr().out
    assert out.startswith("Engine 'previous': 1 rule block, 1 outputs, in fuzzylite's order")
    assert "Output 1: y in [0, 1]: mamdani, centroid 100, aggregation max, default 0.9, lock-previous" in out
    assert "  1. IF x IS very high THEN y IS low (weight 1)" in out
    assert main(["fis", "explain", str(path), "0.95"]) == 0  # the row alone: its rule fires
    out = capsys.readouterr().out
    assert "Block 1 '' (AND=min OR=max implication=min): rules that fired, in order (1 of 1):" in out
    assert "IF x IS very high THEN y IS low (weight 1)" in out
    assert f"  y = {float(fll.read(PREVIOUS).evaluate([[0.95]])[0, 0])!r}" in out
    assert main(["fis", "explain", str(path), "0.2"]) == 0  # nothing fires: the default, nothing carried
    out = capsys.readouterr().out
    assert "(0 of 1)" in out and "  y = 0.9" in out
    assert main(["fis", "explain", str(path), "0.2", "--compat", "matlab"]) == 2
    assert "evaluated as fuzzylite does" in capsys.readouterr().err
    locked = tmp_path / "locked.fll"
    locked.write_text(LOCKED)
    assert main(["fis", "explain", str(locked), "1.25"]) == 0
    assert "1.25   low=0.0000  high=1.0000 (read as 1: lock-range)" in capsys.readouterr().out


def test_what_an_engine_of_blocks_still_refuses() -> None:
    mixed = CHAINED.replace("then y is very high and z is big", "then z is big and y is very high")
    with pytest.raises(fll.FisFormatError, match="line 34: the consequent's 'not' or hedge reaches output"):
        fll.read(mixed)
    with pytest.raises(fll.FisFormatError, match="line 26: unknown variable 'w'"):
        fll.read(CHAINED.replace("if y is high then z is big", "if w is high then z is big"))
    with pytest.raises(fll.FisFormatError, match="line 16: Mamdani output 'z' needs an aggregation"):
        fll.read(CHAINED.replace("aggregation: AlgebraicSum", "aggregation: none"))
