"""fuzzylite's Function terms (fuzzypass.fuzzy.fll_formula) against the fuzzylite CLI.

One Takagi-Sugeno engine has an output per formula, so a single CLI run checks every operator,
precedence, function and number form fuzzypass reads; the refusals name the term, the line and
the character. The hand-computed checks run without the CLI.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzylite_cli import run_fuzzylite
from fuzzypass.fuzzy import fll
from fuzzypass.fuzzy.fll_formula import FUNCTIONS, FormulaError, parse
from fuzzypass.fuzzy.system import FuzzySystem

# Each formula once; with a and b the inputs, x the rule's degree, y0 the first output.
FORMULAS = [
    "a+1", "2^3^2", "~2^2", "2^~1", "a*2+3", "8%3*2", "8*3%5", "8/4*2", "2-3-4", "2+3*4",
    "2*2^3", "~2+3", "2-~3", "~~~2", "(a+1)*~2", "1E3", ".5", "inf", "nan", "0/0", "1/0",
    "7%3", "fmod(~7,3)", "~7%3", "3 % 0", "0^0", "10^400", "~8^(1/3)", "x", "x^2", "sqrt(x)",
    "sin(a)+cos(b)", "tan(a)", "asin(0.5)", "acos(2)", "atan(b)", "sinh(a)", "cosh(a)",
    "tanh(b)", "asinh(a)", "acosh(a)", "atanh(0.5)", "log(a)", "log10(a)", "log1p(a)",
    "exp(b)", "sqrt(a)", "abs(b)", "fabs(~a)", "floor(b)", "ceil(b)", "round(b)",
    "round(~2.5)", "round(~0.5)", "round(0.49999999999999994)", "round(a/4)", "pow(a,2)",
    "pow(2,3)^2", "atan2(~1,~1)", "atan2(a,b)", "fmod(5.5,~2)", "min(a,b)", "max(a,b)",
    "min(0/0,1)", "max(1,0/0)", "eq(a,b)", "eq(1,1.0000001)", "eq(1,1.00001)", "neq(a,2)",
    "gt(1.0000001,1)", "gt(a,b)", "ge(0.9999999,1)", "ge(a,b)", "lt(a,b)", "le(a,b)",
    "y0*2+a",
]  # fmt: skip


def _engine(formulas: list[str], defuzzifier: str = "WeightedAverage TakagiSugeno") -> str:
    outs = "".join(
        f"OutputVariable: y{k}\n  range: -1000 1000\n  aggregation: none\n"
        f"  defuzzifier: {defuzzifier}\n  default: nan\n  term: f Function {f}\n"
        for k, f in enumerate(formulas)
    )
    then = " and ".join(f"y{k} is f" for k in range(len(formulas)))
    return (
        "Engine: formulas\n"
        "InputVariable: a\n  range: -10 10\n  term: all Triangle -100 0 100\n"
        "InputVariable: b\n  range: -10 10\n  term: all Triangle -100 0 100\n"
        f"{outs}RuleBlock:\n  conjunction: Minimum\n  activation: General\n  rule: if a is all and b is all then {then}\n"
    )


def _against_cli(text: str, x: np.ndarray, tmp_path: Path) -> np.ndarray:
    engine = fll.read(text)
    net = engine.network
    assert net is not None
    path = tmp_path / "formulas.fll"
    path.write_text(text)
    ref = run_fuzzylite(path, FuzzySystem(net.name, "sugeno", net.inputs, net.outputs, ()), x, tmp_path)
    ours = engine.evaluate(x)
    assert np.array_equal(np.isnan(ours), np.isnan(ref)), np.argwhere(np.isnan(ours) != np.isnan(ref))
    assert np.array_equal(np.isinf(ours), np.isinf(ref))
    finite = np.isfinite(ref)
    scale = np.maximum(1.0, np.abs(np.where(finite, ref, 0.0)))
    with np.errstate(invalid="ignore"):  # inf - inf where both are inf
        err = np.abs(np.where(finite, ours - ref, 0.0)) / scale
    worst = np.unravel_index(np.argmax(err), err.shape)
    assert err.max() <= 1e-12, (
        f"{FORMULAS[worst[1]] if len(FORMULAS) == ref.shape[1] else worst}: {err.max()}"
    )
    return ours


def test_every_operator_and_function_as_the_cli_evaluates_it(tmp_path: Path) -> None:
    rng = np.random.default_rng(11)
    x = np.vstack([rng.uniform(-10, 10, (200, 2)), [[2.0, 2.0], [-3.0, 0.5], [0.0, 0.0], [2.5, -2.5]]])
    used = {n for f in FORMULAS for n in FUNCTIONS if f"{n}(" in f}
    assert used == set(FUNCTIONS)  # every function fuzzypass reads is checked
    ours = _against_cli(_engine(FORMULAS), x, tmp_path)
    k = FORMULAS.index  # a constant z comes back as (w z) / w, within a rounding of z
    for formula, value in [
        ("2^3^2", 512),
        ("~2^2", 4),
        ("round(~2.5)", -3),
        ("round(0.49999999999999994)", 1),
    ]:
        np.testing.assert_allclose(ours[:, k(formula)], value, rtol=1e-15)


def test_the_weighted_sum_hedges_linear_terms_and_the_degree_as_x(tmp_path: Path) -> None:
    text = (
        "Engine: mixed\n"
        "InputVariable: a\n  range: 0 1\n  term: low Triangle 0 0 1\n  term: high Triangle 0 1 1\n"
        "OutputVariable: y\n  range: -10 10\n  aggregation: none\n  defuzzifier: WeightedSum TakagiSugeno\n"
        "  term: f Function x*10 + a\n  term: g Linear 2 1\n  term: c Constant 3\n"
        "OutputVariable: z\n  range: -10 10\n  aggregation: none\n  defuzzifier: WeightedAverage\n"
        "  lock-previous: true\n  term: h Function y - x\n"
        "RuleBlock:\n  conjunction: Minimum\n"
        "  rule: if a is low then y is very f and z is h\n"
        "  rule: if a is high then y is somewhat g\n"
        "  rule: if a is very high then y is not c with 0.5\n"
    )
    x = np.vstack([np.random.default_rng(2).random((300, 1)), [[0.0], [1.0], [0.5]]])
    ours = _against_cli(text, x, tmp_path)
    # a = 0.25: rule 1 fires 0.75, hedged very: d = 0.5625, value d * (10 d + a); rules 2, 3 as read
    a, d1 = 0.25, 0.75**2
    want = d1 * (10 * d1 + a) + 0.25**0.5 * (2 * a + 1) + (1 - 0.25**2 * 0.5) * 3
    assert fll.read(text).evaluate([[a]])[0, 0] == pytest.approx(want, rel=1e-12)
    assert np.isfinite(ours).all()


def test_x_of_one_rule_and_rows_that_divide_by_zero_are_nan_like_the_cli(tmp_path: Path) -> None:
    text = Path("/usr/share/doc/fuzzylite/examples/takagi-sugeno/approximation.fll")
    if not text.exists():
        pytest.skip("the Debian package fuzzylite is not installed")
    x = np.array([[0.0], [0.5], [5.0], [10.0], [12.0], [0.0]])
    ours = _against_cli(text.read_text(), x, tmp_path)
    assert np.isnan(ours[0]).all()  # sin(0)/0 and nothing before to carry
    assert ours[1, 1] == pytest.approx(np.sin(0.5) / 0.5, rel=1e-15)
    assert ours[4, 0] == ours[3, 0]  # x = 12: no NEAR set fires, lock-previous keeps 10's value
    assert ours[4, 2] == pytest.approx(abs(ours[4, 0] - np.sin(12) / 12), rel=1e-12)
    shown = fll.read(text.read_text()).network.describe()  # type: ignore[union-attr]
    assert "  1. fx: Function sin(inputX)/inputX" in shown
    assert "  10. IF inputX IS any THEN trueFx IS fx, diffFx IS diff (weight 1)" in shown


@pytest.mark.parametrize(
    ("formula", "message"),
    [
        ("-a", "'-' at character 1 needs a value before it (fuzzylite negates with '~')"),
        ("a or b", "'or' at character 3 is not supported (only arithmetic)"),
        ("!a", "'!' at character 1 is not supported (only arithmetic)"),
        ("1.5e-2", "'1.5e-2' at character 1 is not a number fuzzylite reads"),
        ("expm1(a)", "unknown function 'expm1' at character 1"),
        ("sin(a,b)", "'sin' takes 1 argument(s), got 2 at character 1"),
        ("(a+b", "the '(' at character 1 is not closed"),
        ("a~", "'~' at character 2 is not expected after a complete formula"),
        ("a+", "the formula ends where a value is expected"),
        ("", "a Function term needs a formula"),
    ],
)
def test_formulas_fuzzypass_does_not_read_are_refused(formula: str, message: str) -> None:
    with pytest.raises(FormulaError, match=message.replace("(", r"\(").replace(")", r"\)")):
        parse(formula)
    with pytest.raises(fll.FisFormatError, match=rf"line 13: term 'f': {message[:20].replace('(', '.')}"):
        fll.read(_engine([formula or " "]))


def test_what_a_formula_may_read_and_where_function_terms_may_stand() -> None:
    text = _engine(["y1 + 1", "a"])
    with pytest.raises(
        fll.FisFormatError, match="line 13: term 'f': the formula reads 'y1', an output fuzzylite"
    ):
        fll.read(text)
    with pytest.raises(
        fll.FisFormatError, match="line 13: term 'f': the formula reads 'w', which is no variable"
    ):
        fll.read(_engine(["w"]))
    with pytest.raises(
        fll.FisFormatError, match="line 13: term 'f': Function terms are read in Takagi-Sugeno outputs only"
    ):
        fll.read(_engine(["a"], defuzzifier="Centroid 100"))
    with pytest.raises(
        fll.FisFormatError, match="line 4: term 'all': Function terms are not supported in inputs"
    ):
        fll.read(_engine(["a"]).replace("Triangle -100 0 100", "Function a", 1))
    with pytest.raises(fll.FisFormatError, match="a Function term: this engine is no single fuzzy system"):
        fll.loads(_engine(["a"]))
    assert parse("a" * 5 + "+1").names == {"aaaaa"}
    with pytest.raises(FormulaError, match="nests deeper than 100"):
        parse("(" * 300 + "1" + ")" * 300)
    with pytest.raises(FormulaError, match="nests deeper than 100"):
        parse("~" * 5000 + "1")
    with pytest.raises(FormulaError, match="nests deeper than 100"):
        parse("2^" * 3000 + "1")
