"""The engine against hand-derived values, and its batch and mode invariants."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzypass
from fuzzypass.fuzzy import inference
from fuzzypass.fuzzy.engine import evaluate, explain, infer
from fuzzypass.fuzzy.norms import NORMS
from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable

X = Variable(
    "x",
    (0.0, 10.0),
    (Term("low", "trimf", (0.0, 0.0, 10.0)), Term("high", "trimf", (0.0, 10.0, 10.0))),
)
Y = Variable(
    "y",
    (0.0, 10.0),
    (Term("small", "trimf", (0.0, 0.0, 10.0)), Term("big", "trimf", (0.0, 10.0, 10.0))),
)
TWO_RULES = (Rule((1,), (1,)), Rule((2,), (2,)))


def mamdani(**kw: object) -> FuzzySystem:
    base = FuzzySystem("t", "mamdani", (X,), (Y,), TWO_RULES)
    return base.with_(**kw)


def one(system: FuzzySystem, x: float, **kw: object) -> float:
    return float(evaluate(system, [[x]], **kw)[0, 0])  # type: ignore[arg-type]


# At x = 2: low = 0.8, high = 0.2. With 5 samples y = 0, 2.5, 5, 7.5, 10:
# min(0.8, small) = .8 .75 .5 .25 0 ; min(0.2, big) = 0 .2 .2 .2 .2 ; max = .8 .75 .5 .25 .2
def test_matlab_centroid_plain_sum() -> None:
    assert one(mamdani(), 2.0, points=5) == pytest.approx(8.25 / 2.5, abs=1e-12)


def test_octave_centroid_trapezoid() -> None:
    assert one(mamdani(), 2.0, points=5, compat="octave") == pytest.approx(18.125 / 5.0, abs=1e-12)


def test_fuzzylite_centroid_midpoints() -> None:
    # Midpoints 1.25 3.75 6.25 8.75: max(min(.8, small), min(.2, big)) = .8 .625 .375 .2
    assert one(mamdani(), 2.0, points=4, compat="fuzzylite") == pytest.approx(7.4375 / 2.0, abs=1e-12)


def test_prod_implication_sum_and_probor_aggregation() -> None:
    assert one(mamdani(imp_method="prod"), 2.0, points=5) == pytest.approx(7.0 / 2.2, abs=1e-12)
    assert one(mamdani(agg_method="sum"), 2.0, points=5) == pytest.approx(11.25 / 3.1, abs=1e-12)
    assert one(mamdani(agg_method="probor"), 2.0, points=5) == pytest.approx(10.0 / 2.8, abs=1e-12)


@pytest.mark.parametrize("compat", ["matlab", "octave", "fuzzylite"])
@pytest.mark.parametrize("imp", [n.name for n in NORMS.values() if n.kind == "t"])
def test_every_implication_aggregated_by_max(imp: str, compat: str) -> None:
    """The max-aggregation path (in place for numpy's min and prod) equals the max of the implied sets."""
    rules = (Rule((1,), (1,)), Rule((2,), (2,)), Rule((-1,), (2,), 0.5))
    s = mamdani(rules=rules, imp_method=imp)
    for x in (0.0, 2.0, 3.7, 10.0):
        e = explain(s, [x], compat=compat, points=21)
        np.testing.assert_array_equal(e.aggregated[0], e.implied[0].max(axis=0))


def test_rule_weight_multiplies_firing_strength() -> None:
    s = mamdani(rules=(Rule((1,), (1,), 0.5), Rule((2,), (2,))))
    # min(0.4, small) = .4 .4 .4 .25 0 ; with the other rule: .4 .4 .4 .25 .2
    assert one(s, 2.0, points=5) == pytest.approx(6.875 / 1.65, abs=1e-12)


def test_not_antecedent_and_or_rule() -> None:
    s_not = mamdani(rules=(Rule((1,), (1,)), Rule((-1,), (2,))))
    assert one(s_not, 2.0, points=5) == one(mamdani(), 2.0, points=5)
    two = Variable("z", (0.0, 10.0), X.terms)
    s_or = FuzzySystem("o", "mamdani", (X, two), (Y,), (Rule((1, 0), (1,)), Rule((2, 2), (2,), 1.0, 2)))
    # rule 2: max(high(2), high(9)) = 0.9
    agg = np.maximum(np.minimum(0.8, [1, 0.75, 0.5, 0.25, 0]), np.minimum(0.9, [0, 0.25, 0.5, 0.75, 1]))
    y = np.linspace(0, 10, 5)
    assert float(evaluate(s_or, [[2.0, 9.0]], points=5)[0, 0]) == pytest.approx(agg @ y / agg.sum())


def test_not_in_consequent() -> None:
    s = mamdani(rules=(Rule((1,), (-2,)),))  # low -> NOT big = small
    assert one(s, 2.0, points=5) == pytest.approx(one(mamdani(rules=(Rule((1,), (1,)),)), 2.0, points=5))
    # fuzzylite negates the firing degree instead: 1 - 0.8 = 0.2 on the set "big".
    fl = one(s, 2.0, points=4, compat="fuzzylite")
    agg = np.minimum(0.2, np.array([0.125, 0.375, 0.625, 0.875]))
    assert fl == pytest.approx(agg @ np.array([1.25, 3.75, 6.25, 8.75]) / agg.sum())


@pytest.mark.parametrize(
    ("method", "expected"), [("mom", 0.0), ("som", 0.0), ("lom", 0.0), ("bisector", 2.5)]
)
def test_other_defuzzifiers_matlab(method: str, expected: float) -> None:
    # the maximum .8 is only at y = 0; cumulative sums .8, 1.55 pass half of 2.5 at y = 2.5
    assert one(mamdani(defuzz_method=method), 2.0, points=5) == expected


def test_som_lom_by_absolute_value_in_matlab_only() -> None:
    out = Variable("y", (-10.0, 10.0), (Term("flat", "trapmf", (-10.0, -5.0, 5.0, 10.0)),))
    s = FuzzySystem("t", "mamdani", (X,), (out,), (Rule((0,), (1,)),), defuzz_method="som")
    # plateau at y = -5, 0, 5
    assert one(s, 2.0, points=5) == 0.0
    assert one(s.with_(defuzz_method="lom"), 2.0, points=5) == -5.0
    assert one(s, 2.0, points=5, compat="octave") == -5.0
    assert one(s.with_(defuzz_method="lom"), 2.0, points=5, compat="octave") == 5.0
    assert one(s.with_(defuzz_method="mom"), 2.0, points=5) == 0.0


def test_nothing_fired_per_mode() -> None:
    s = mamdani()
    r = infer(s, [[2.0], [20.0]])
    assert r.nothing_fired[:, 0].tolist() == [False, True]
    assert r.outputs[1, 0] == 5.0
    for compat in ("octave", "fuzzylite"):
        r = infer(s, [[2.0], [20.0]], compat=compat)
        assert np.isnan(r.outputs[1, 0]) and not np.isnan(r.outputs[0, 0])
        assert r.nothing_fired[:, 0].tolist() == [False, True]


def test_nan_input_gives_nan_output() -> None:
    r = infer(mamdani(), [[np.nan], [2.0]])
    assert np.isnan(r.outputs[0, 0]) and not r.nothing_fired[0, 0]
    assert np.isfinite(r.outputs[1, 0])


def sugeno(rules: tuple[Rule, ...], **kw: object) -> FuzzySystem:
    lin = Variable("x", (0.0, 1.0), (Term("lin", "trimf", (0.0, 1.0, 1.0)),))
    x2 = Variable("x2", (0.0, 1.0), lin.terms)
    out = Variable(
        "z",
        (0.0, 10.0),
        (
            Term("five", "constant", (5.0,)),
            Term("zero", "constant", (0.0,)),
            Term("line", "linear", (2.0, 0.0, 1.0)),
        ),
    )
    return FuzzySystem("s", "sugeno", (lin, x2), (out,), rules, defuzz_method="wtaver").with_(**kw)


def test_sugeno_weighted_average_and_sum() -> None:
    s = sugeno((Rule((1, 0), (1,)), Rule((0, 1), (3,), 0.5)))
    # w = 0.4 (z = 5), 0.5 * 0.6 = 0.3 (z = 2 * 0.4 + 1 = 1.8)
    assert float(evaluate(s, [[0.4, 0.6]])[0, 0]) == pytest.approx((2.0 + 0.54) / 0.7)
    assert float(evaluate(s.with_(defuzz_method="wtsum"), [[0.4, 0.6]])[0, 0]) == pytest.approx(2.54)


def test_octave_merges_sugeno_rules_with_the_same_output() -> None:
    s = sugeno((Rule((1, 0), (1,)), Rule((0, 1), (1,)), Rule((-1, 0), (2,))))
    x = [[0.4, 0.6]]  # w = 0.4 (z=5), 0.6 (z=5), 0.6 (z=0)
    assert float(evaluate(s, x)[0, 0]) == pytest.approx((2.0 + 3.0) / 1.6)
    assert float(evaluate(s, x, compat="octave")[0, 0]) == pytest.approx(3.0 / 1.2)


def test_octave_hedges() -> None:
    s = mamdani(rules=(Rule((1.2,), (1,)), Rule((2,), (2,))))  # "very low" = low squared
    s.validate(allow_hedges=True)
    plain = mamdani()
    # very low at x = 2 is 0.64, which is what plain low gives at x = 3.6
    got = float(evaluate(s, [[2.0]], compat="octave", points=11)[0, 0])
    ref_system = mamdani(rules=(Rule((1,), (1,), 0.8), Rule((2,), (2,))))
    assert got == pytest.approx(float(evaluate(ref_system, [[2.0]], compat="octave", points=11)[0, 0]))
    with pytest.raises(ValueError, match="fractional index"):
        evaluate(s, [[2.0]])
    assert plain != s


def test_several_outputs_and_a_zero_consequent() -> None:
    y2 = Variable(
        "y2", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.0, 1.0)), Term("b", "trimf", (0.0, 1.0, 1.0)))
    )
    s = FuzzySystem("m", "mamdani", (X,), (Y, y2), (Rule((1,), (1, 0)), Rule((2,), (2, 2))))
    out = evaluate(s, [[2.0], [9.0]], points=5)
    single = evaluate(mamdani(), [[2.0], [9.0]], points=5)
    np.testing.assert_allclose(out[:, 0], single[:, 0])
    # output 2 only has rule 2: min(high, b) -> b clipped at high, centroid of a ramp
    y = np.linspace(0, 1, 5)
    for row, h in ((0, 0.2), (1, 0.9)):
        agg = np.minimum(h, y)
        assert out[row, 1] == pytest.approx(agg @ y / agg.sum())


def test_paper_system_rule_viewer_example() -> None:
    s = fuzzypass.load_system("paper")
    assert round(float(evaluate(s, [[11, 3, 2, 3]])[0, 0]), 4) == 14.6374
    e = explain(s, [11, 3, 2, 3])
    assert e.outputs[0] == evaluate(s, [[11, 3, 2, 3]])[0, 0]
    assert np.flatnonzero(e.firing).tolist() == [2, 11]  # rules 3 and 12 of Table I
    np.testing.assert_allclose(e.firing[[2, 11]], [2 / 3, 1 / 3])
    np.testing.assert_allclose(e.aggregated[0], e.implied[0].max(axis=0))
    y = e.samples[0]
    assert e.outputs[0] == pytest.approx(e.aggregated[0] @ y / e.aggregated[0].sum())
    assert np.isnan(e.antecedents).sum() == 12  # the six rules with two "any" clauses


@pytest.mark.parametrize("compat", ["matlab", "octave", "fuzzylite"])
def test_batch_equals_row_by_row(compat: str) -> None:
    s = fuzzypass.load_system("paper")
    x = np.random.default_rng(1).uniform([-1, -1, -1, -1], [19, 7, 7, 19], size=(200, 4))
    batch = evaluate(s, x, compat=compat)
    rows = np.array([evaluate(s, row[None, :], compat=compat)[0] for row in x])
    np.testing.assert_array_equal(batch, rows)


def test_chunks_do_not_change_results(monkeypatch: pytest.MonkeyPatch) -> None:
    s = fuzzypass.load_system("paper")
    x = np.random.default_rng(2).uniform(0, [18, 6, 6, 18], size=(5000, 4))
    whole = evaluate(s, x)
    monkeypatch.setattr(inference, "CHUNK_ELEMENTS", 1000)
    np.testing.assert_array_equal(evaluate(s, x), whole)


def test_shapes_and_errors() -> None:
    s = fuzzypass.load_system("paper")
    assert evaluate(s, np.zeros((0, 4))).shape == (0, 1)
    assert evaluate(s, [11, 3, 2, 3]).shape == (1, 1)
    with pytest.raises(ValueError, match=r"shape \(N, 4\)"):
        evaluate(s, np.zeros((3, 2)))
    with pytest.raises(ValueError, match="unknown compat mode 'excel'"):
        evaluate(s, [[1, 1, 1, 1]], compat="excel")
    with pytest.raises(ValueError, match="points must be at least 2"):
        evaluate(s, [[1, 1, 1, 1]], points=1)


# ---------------------------------------------------------------------------
# Random systems never raise; outputs stay in range or are what the mode says.

KINDS = {"trimf": 3, "trapmf": 4, "gaussmf": 2, "gauss2mf": 4, "gbellmf": 3, "sigmf": 2,
         "dsigmf": 4, "psigmf": 4, "smf": 2, "zmf": 2, "pimf": 4}  # fmt: skip


@st.composite
def terms(draw: st.DrawFn, lo: float, hi: float) -> Term:
    kind = draw(st.sampled_from(sorted(KINDS)))
    pts = sorted(draw(st.lists(st.floats(lo - 2, hi + 2), min_size=4, max_size=4)))
    width = draw(st.floats(0.1, hi - lo))
    slope = draw(st.floats(-5, 5).filter(lambda v: abs(v) > 0.05))
    params = {
        "trimf": pts[:3], "trapmf": pts, "pimf": pts, "smf": pts[:2], "zmf": pts[:2],
        "gaussmf": [width, pts[1]], "gauss2mf": [width, pts[1], width, pts[2]],
        "gbellmf": [width, 2.0, pts[1]], "sigmf": [slope, pts[1]],
        "dsigmf": [abs(slope), pts[1], abs(slope), pts[2]], "psigmf": [abs(slope), pts[1], -abs(slope), pts[2]],
    }[kind]  # fmt: skip
    return Term(f"t{draw(st.integers(0, 99))}", kind, tuple(float(p) for p in params))


@st.composite
def systems(draw: st.DrawFn) -> FuzzySystem:
    n_in = draw(st.integers(1, 3))
    n_out = draw(st.integers(1, 2))
    variables = []
    for i in range(n_in + n_out):
        lo = draw(st.floats(-10, 10))
        hi = lo + draw(st.floats(0.5, 20))
        ts = tuple(draw(st.lists(terms(lo, hi), min_size=1, max_size=4)))
        variables.append(Variable(f"v{i}", (lo, hi), ts))
    ins, outs = variables[:n_in], variables[n_in:]
    rule = st.builds(
        Rule,
        st.tuples(*[st.integers(-len(v.terms), len(v.terms)) for v in ins]),
        st.tuples(*[st.integers(-len(v.terms), len(v.terms)) for v in outs]),
        st.sampled_from([1.0, 0.5, 0.25]),
        st.sampled_from([1, 2]),
    )
    rules = tuple(draw(st.lists(rule, min_size=1, max_size=8)))
    return FuzzySystem(
        "r", "mamdani", tuple(ins), tuple(outs), rules,
        and_method=draw(st.sampled_from(["min", "prod"])),
        or_method=draw(st.sampled_from(["max", "probor"])),
        imp_method=draw(st.sampled_from(["min", "prod"])),
        agg_method=draw(st.sampled_from(["max", "sum", "probor"])),
        defuzz_method=draw(st.sampled_from(["centroid", "bisector", "mom", "som", "lom"])),
    )  # fmt: skip


@settings(max_examples=150, deadline=None)
@given(
    system=systems(),
    seed=st.integers(0, 2**32 - 1),
    compat=st.sampled_from(["matlab", "octave", "fuzzylite"]),
)
def test_random_systems_stay_in_range(system: FuzzySystem, seed: int, compat: str) -> None:
    rng = np.random.default_rng(seed)
    lo = np.array([v.range[0] for v in system.inputs])
    hi = np.array([v.range[1] for v in system.inputs])
    x = rng.uniform(lo - 1, hi + 1, size=(30, system.n_inputs))
    r = infer(system, x, compat=compat)
    assert r.outputs.shape == (30, system.n_outputs)
    for o, var in enumerate(system.outputs):
        y, none = r.outputs[:, o], r.nothing_fired[:, o]
        mid = (var.range[0] + var.range[1]) / 2
        if compat == "matlab":
            assert np.all(y[none] == mid)
        elif system.defuzz_method == "centroid" or (
            compat == "fuzzylite" and system.defuzz_method == "bisector"
        ):
            assert np.all(np.isnan(y[none]))
        if compat == "octave" and system.defuzz_method == "bisector":
            fired = y[~none]  # Octave's bisector answers a sample index
            assert np.all((fired >= 1) & (fired <= 101))
            continue
        fired = y[~none]
        assert np.all(np.isfinite(fired))
        assert np.all((fired >= var.range[0] - 1e-9) & (fired <= var.range[1] + 1e-9))


def _scaled_copy(system: FuzzySystem, k: float) -> FuzzySystem:
    """The system with its output range and output sets multiplied by ``k``."""
    out = system.outputs[0]
    terms = tuple(Term(t.name, t.kind, tuple(p * k for p in t.params)) for t in out.terms)
    scaled = Variable(out.name, (out.range[0] * k, out.range[1] * k), terms)
    return dataclasses.replace(system, outputs=(scaled,))


@pytest.mark.parametrize("compat", ["matlab", "octave", "fuzzylite"])
@pytest.mark.parametrize("defuzz", ["centroid", "mom", "som", "lom", "bisector"])
def test_item10_7_defuzzifying_over_a_huge_range_does_not_overflow(compat: str, defuzz: str) -> None:
    base = mamdani(defuzz_method=defuzz)
    x = np.array([[0.0], [2.5], [5.0], [10.0]])
    k = 1e307  # the range becomes [0, 1e308]
    want = evaluate(base, x, compat=compat)
    got = evaluate(_scaled_copy(base, k), x, compat=compat)
    if compat == "octave" and defuzz == "bisector":
        np.testing.assert_array_equal(got, want)  # Octave's bisector returns a sample index
    else:
        assert np.isfinite(got).all()
        np.testing.assert_allclose(got, want * k, rtol=1e-12)


def test_item10_7_scaling_leaves_normal_ranges_bit_for_bit() -> None:
    # Scaling is by a power of two, so a system over [0, 10 * 2**600] gives 2**600 times the bits.
    for defuzz in ("centroid", "mom", "bisector"):
        base = mamdani(defuzz_method=defuzz)
        x = np.linspace(0.0, 10.0, 41)[:, None]
        got = evaluate(_scaled_copy(base, 2.0**600), x)
        np.testing.assert_array_equal(got, evaluate(base, x) * 2.0**600)


@pytest.mark.parametrize("compat", ["matlab", "octave", "fuzzylite"])
def test_item10_7_a_sugeno_rule_that_does_not_fire_adds_nothing_even_if_its_output_overflows(
    compat: str,
) -> None:
    x = Variable(
        "x",
        (0.0, 1e300),
        (Term("low", "trimf", (0.0, 0.0, 1.0)), Term("high", "trapmf", (0.5, 1.0, 1e300, 1e300))),
    )
    y = Variable("y", (0.0, 10.0), (Term("steep", "linear", (1e10, 0.0)), Term("five", "constant", (5.0,))))
    s = FuzzySystem("overflow", "sugeno", (x,), (y,), TWO_RULES, defuzz_method="wtaver")
    # At 1e299 only "high -> five" fires; "low -> steep" has weight 0 and output 1e309 = inf.
    np.testing.assert_array_equal(evaluate(s, [[1e299], [0.25]], compat=compat), [[5.0], [2.5e9]])


@pytest.mark.parametrize("compat", ["matlab", "octave", "fuzzylite"])
@pytest.mark.parametrize("defuzz", ["wtaver", "wtsum"])
def test_item10_7_sugeno_outputs_near_the_float_limit_do_not_overflow(compat: str, defuzz: str) -> None:
    x = Variable("x", (0.0, 1.0), (Term("any", "trapmf", (-1.0, 0.0, 1.0, 2.0)),) * 2)
    y = Variable("y", (0.0, 1e308), (Term("a", "constant", (1.5e308,)), Term("b", "constant", (0.5e308,))))
    s = FuzzySystem("huge", "sugeno", (x,), (y,), (Rule((1,), (1,)), Rule((2,), (2,))), defuzz_method=defuzz)
    got = evaluate(s, [[0.5], [0.25]], compat=compat)
    want = 1e308 if defuzz == "wtaver" else np.inf  # (1.5 + 0.5) / 2; a sum of 2e308 is beyond a float
    np.testing.assert_allclose(got, [[want], [want]], rtol=1e-15)
