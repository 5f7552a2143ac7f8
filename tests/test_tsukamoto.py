"""fuzzylite's Tsukamoto inference: reading, writing, refusals, and a system of edge cases against the CLI.

The live checks run the fuzzylite 6.0 CLI and skip without it. The Debian
examples ``tsukamoto/tsukamoto.fll`` (and ``original/``) are compared in
``tests/test_fll.py``, the ``.fis`` version in ``tests/test_interop.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzylite_cli import need_fuzzylite, run_fuzzylite
from fuzzypass.fuzzy import fis, fll, tsukamoto
from fuzzypass.fuzzy.engine import infer
from fuzzypass.fuzzy.fis import FisFormatError
from fuzzypass.fuzzy.system import SystemError_

# Every monotonic term, both directions, degrees of exactly 0 and 1 (triangle peaks and feet, a
# ramp's flat side), NOT consequents (degree 1 - w), rule weights, an AND of two inputs, and the
# weighted sum (the same engine with WeightedSum) beside the weighted average.
EDGES = """Engine: edges
InputVariable: a
  enabled: true
  range: 0.0 1.0
  lock-range: false
  term: low Triangle 0.0 0.0 0.6
  term: mid Triangle 0.2 0.5 0.8
  term: high Ramp 0.4 0.9
InputVariable: b
  enabled: true
  range: -1.0 1.0
  lock-range: false
  term: neg ZShape -1.0 0.25
  term: pos Sigmoid 0.0 8.0
OutputVariable: ramps
  enabled: true
  range: 0.0 10.0
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: up Ramp 1.0 9.0
  term: down Ramp 8.0 3.0
OutputVariable: sigmoids
  enabled: true
  range: -2.0 3.0
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Automatic
  default: nan
  lock-previous: false
  term: up Sigmoid 0.5 6.0
  term: down Sigmoid 1.5 -4.0
OutputVariable: splines
  enabled: true
  range: 0.0 1.0
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: up SShape 0.1 0.7
  term: down ZShape 0.2 0.9
OutputVariable: concaves
  enabled: true
  range: 0.0 1.0
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: up Concave 0.3 0.8
  term: down Concave 0.7 0.2
RuleBlock:
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: none
  activation: General
  rule: if a is low then ramps is up and sigmoids is up and splines is up and concaves is up
  rule: if a is mid and b is pos then ramps is down and sigmoids is down and splines is down and concaves is down
  rule: if a is high then ramps is not up and sigmoids is up and splines is down and concaves is down with 0.5
  rule: if b is neg then ramps is down and sigmoids is not down and splines is up and concaves is up with 0.75
"""

# Flat and degenerate terms: SShape / ZShape with start == end, a reversed SShape, a Concave whose
# inflection is its end (0 / 0: NaN), one beyond the range, Sigmoids of slope 0 (infinite values),
# 1000 and 1e-7 (values far outside the range: fuzzylite does not clip them).
FLAT = """Engine: flat
InputVariable: a
  enabled: true
  range: 0.0 1.0
  lock-range: false
  term: low Triangle 0.0 0.0 0.6
  term: mid Triangle 0.2 0.5 0.8
  term: high Triangle 0.4 1.0 1.0
OutputVariable: s
  enabled: true
  range: 0.0 1.0
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: flat SShape 0.5 0.5
  term: zflat ZShape 0.3 0.3
  term: back SShape 0.8 0.2
OutputVariable: c
  enabled: true
  range: 0.0 1.0
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: flat Concave 0.5 0.5
  term: far Concave 0.1 0.9
  term: out Concave 2.0 1.5
OutputVariable: g
  enabled: true
  range: -1.0 2.0
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: zero Sigmoid 0.5 0.0
  term: steep Sigmoid 0.5 1000.0
  term: tiny Sigmoid 0.5 1e-7
RuleBlock:
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: none
  activation: General
  rule: if a is low then s is flat and c is flat and g is zero
  rule: if a is mid then s is zflat and c is far and g is steep
  rule: if a is high then s is back and c is out and g is tiny
  rule: if a is not mid then s is not back and c is not far and g is not steep with 0.5
"""


def test_reads_tsukamoto_from_fll() -> None:
    engine = fll.read(EDGES)
    s = engine.system
    assert (s.type, s.defuzz_method, engine.resolution) == ("tsukamoto", "wtaver", None)
    assert fll.loads(EDGES.replace("WeightedAverage", "WeightedSum")).defuzz_method == "wtsum"
    assert s.outputs[0].terms[1].params == tsukamoto.ramp_trapezoid(8.0, 3.0)
    assert [t.kind for t in s.outputs[3].terms] == ["concavemf", "concavemf"]
    assert fll.loads(fll.dumps(s)) == s


def test_edge_cases_against_the_cli(tmp_path: Path) -> None:
    need_fuzzylite()
    path = tmp_path / "edges.fll"
    path.write_text(EDGES)
    for name, body in (("average", EDGES), ("sum", EDGES.replace("WeightedAverage", "WeightedSum"))):
        path.write_text(body)
        system = fll.loads(body)
        rng = np.random.default_rng(15)
        x = np.c_[rng.random(1000), rng.uniform(-1.0, 1.0, 1000)]
        grid = np.array([0.0, 0.2, 0.4, 0.5, 0.6, 0.8, 0.9, 1.0])
        x = np.r_[x, np.c_[grid, np.full(grid.size, -1.0)], np.c_[grid, np.zeros(grid.size)]]
        ref = run_fuzzylite(path, system, x, tmp_path)
        ours = infer(system, x, compat="fuzzylite").outputs
        span = np.array([hi - lo for lo, hi in (v.range for v in system.outputs)])
        assert np.array_equal(np.isnan(ours), np.isnan(ref)), name
        err = np.abs(np.nan_to_num(ours - ref)) / span
        assert err.max() <= 1e-9, f"{name}: {err.max():.3g} at {x[np.argmax(err.max(axis=1))]}"
        assert np.isnan(ref).sum() < len(x) // 2  # most rows trigger a rule


def test_flat_terms_against_the_cli(tmp_path: Path) -> None:
    need_fuzzylite()
    path = tmp_path / "flat.fll"
    path.write_text(FLAT)
    system = fll.loads(FLAT)
    x = np.r_[np.random.default_rng(16).random(1000), np.linspace(0.0, 1.0, 21)][:, None]
    ref = run_fuzzylite(path, system, x, tmp_path)
    ours = infer(system, x, compat="fuzzylite").outputs
    for o, v in enumerate(system.outputs):  # inf and NaN where fuzzylite has them
        span = v.range[1] - v.range[0]
        np.testing.assert_allclose(ours[:, o], ref[:, o], rtol=1e-12, atol=1e-9 * span, err_msg=v.name)
    assert np.isinf(ref[:, 2]).any() and np.isnan(ref[:, 1]).any() and np.isfinite(ref).mean() > 0.5


def test_inverses_at_the_ends() -> None:
    w = np.array([0.0, 1e-7, 0.5, 1.0 - 1e-7, 1.0])
    up = tsukamoto.inverse("sigmf", (6.0, 0.5), w, -2.0, 3.0)
    down = tsukamoto.inverse("sigmf", (-4.0, 1.5), w, -2.0, 3.0)
    assert (up[0], up[1], up[2], up[-2], up[-1]) == (-2.0, -2.0, 0.5, 3.0, 3.0)  # within 1e-6: the range
    assert (down[0], down[2], down[-1]) == (3.0, 1.5, -2.0)
    ramp = tsukamoto.inverse("trapmf", tsukamoto.ramp_trapezoid(8.0, 3.0), w, 0.0, 10.0)
    np.testing.assert_allclose(ramp[[0, 2, 4]], [8.0, 5.5, 3.0], rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="has no Tsukamoto inverse"):
        tsukamoto.inverse("trimf", (0.0, 0.5, 1.0), w, 0.0, 1.0)


def test_tsukamoto_is_fuzzylite_only() -> None:
    system = fll.loads(EDGES)
    for compat in ("matlab", "octave"):
        with pytest.raises(SystemError_, match="Type 'tsukamoto' is fuzzylite's Tsukamoto inference"):
            infer(system, [[0.5, 0.0]], compat=compat)
    text = fis.dumps(system)
    assert "Type='tsukamoto'" in text and "MF2='down':'rampmf',[8 3]" in text
    with pytest.raises(FisFormatError, match=r"line 3: Type 'tsukamoto' is fuzzylite's .*compat='fuzzylite'"):
        fis.loads(text)
    assert fis.loads(text, compat="fuzzylite") == system.with_(version="2.0")  # .fis round trip
    assert fll.loads(fll.dumps(fis.loads(text, compat="fuzzylite"))) == system  # .fis -> FLL


def test_written_fis_evaluates_as_the_fll_in_the_cli(tmp_path: Path) -> None:
    need_fuzzylite()
    system = fll.loads(EDGES)
    path = tmp_path / "edges.fis"
    fis.dump(system, path)
    x = np.c_[np.linspace(0.0, 1.0, 101), np.linspace(-1.0, 1.0, 101)]
    ref = run_fuzzylite(path, system, x, tmp_path)
    ours = infer(system, x, compat="fuzzylite").outputs
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-9 * 10, equal_nan=True)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("term: up SShape 0.1 0.7", "term: up Triangle 0.1 0.4 0.7", "over term 'up' is not supported"),
        (
            "WeightedAverage Automatic",
            "WeightedAverage TakagiSugeno",
            "Takagi-Sugeno takes Constant and Linear",
        ),
        ("WeightedAverage Automatic", "Centroid 100", "hybrid engines (mamdani and tsukamoto outputs"),
    ],
)
def test_refusals_name_the_line(old: str, new: str, message: str) -> None:
    text = EDGES.replace(old, new)
    assert text != EDGES
    with pytest.raises(FisFormatError, match=r"line \d+: .*" + message.replace("(", r"\(")):
        fll.loads(text)


def test_fis_reader_checks_tsukamoto_outputs() -> None:
    text = fis.dumps(fll.loads(EDGES)).replace("'rampmf',[8 3]", "'trimf',[3 5 8]")
    with pytest.raises(FisFormatError, match=r"line \d+: a tsukamoto output takes monotonic sets .*'trimf'"):
        fis.loads(text, compat="fuzzylite")


def test_cli_evaluates_tsukamoto_in_fuzzylite_mode_only(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from fuzzypass.cli import main

    path, rows = tmp_path / "edges.fll", tmp_path / "rows.txt"
    path.write_text(EDGES)
    rows.write_text("0.0 -1.0\n0.5 0.0\n")
    assert main(["fis", "eval", str(path), str(rows), "--compat", "fuzzylite"]) == 0
    out = np.array([[float(v) for v in ln.split()] for ln in capsys.readouterr().out.splitlines()])
    np.testing.assert_array_equal(
        out, infer(fll.loads(EDGES), [[0.0, -1.0], [0.5, 0.0]], compat="fuzzylite").outputs
    )
    assert main(["fis", "eval", str(path), str(rows)]) == 0  # a .fll file: fuzzylite's mode by default
    again = np.array([[float(v) for v in ln.split()] for ln in capsys.readouterr().out.splitlines()])
    np.testing.assert_array_equal(again, out)
    assert main(["fis", "eval", str(path), str(rows), "--compat", "matlab"]) == 2
    err = capsys.readouterr().err
    assert (
        "edges.fll: Type 'tsukamoto' is fuzzylite's Tsukamoto inference: it is only read and evaluated" in err
    )
