"""Interval type-2 systems: MATLAB's lower MFs, type reduction, the .fis form (docs/type2.md)."""

from __future__ import annotations

from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

from fuzzypass.fuzzy import fis, load_system
from fuzzypass.fuzzy.file_format import FisFormatError
from fuzzypass.fuzzy.system import FuzzySystem, Rule, SystemError_, Term, Variable
from fuzzypass.fuzzy.type2 import (
    LowerMF,
    Type2System,
    evaluate,
    evaluate_interval,
    fast_plan,
    firing_interval,
    lower_membership,
)
from fuzzypass.fuzzy.type2_fis import EXAMPLE, dump, dumps, load, load_any, loads, loads_any
from fuzzypass.fuzzy.type_reduction import TYPE_REDUCTIONS, interval_ends, reduce_interval

SUGENO = """[System]
Name='gate_sugeno'
Type='sugeno'
Version=3.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='prod'
OrMethod='probor'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'
TypeReductionMethod='eiasc'

[Input1]
Name='level'
Range=[0 100]
NumMFs=2
MF1='low':'trapmf',[-10 0 30 60],[0.9],[0.1 0.3]
MF2='high':'gaussmf',[15 80],[0.7],[0]

[Input2]
Name='rain'
Range=[0 1]
NumMFs=2
MF1='dry':'trimf',[-1 0 1],[1],[0.25 0.25]
MF2='wet':'trimf',[0 1 2],[0.8],[0.2 0.2]

[Output1]
Name='opening'
Range=[0 1]
NumMFs=3
MF1='shut':'constant',[0]
MF2='half':'constant',[0.5]
MF3='lin':'linear',[0.005 0.3 0.1]

[Rules]
1 1, 1 (1) : 1
2 0, 3 (0.8) : 1
-1 2, 2 (1) : 2
"""


def exhaustive(y: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> tuple[float, float]:
    """The interval weighted average of one row, by trying every switch point (the definition)."""
    left, right = [], []
    for k in range(len(y) + 1):
        w_l = np.r_[upper[:k], lower[k:]]
        w_r = np.r_[lower[:k], upper[k:]]
        if w_l.sum() > 0:
            left.append(float((y * w_l).sum() / w_l.sum()))
        if w_r.sum() > 0:
            right.append(float((y * w_r).sum() / w_r.sum()))
    return min(left), max(right)


@pytest.mark.parametrize("method", TYPE_REDUCTIONS)
def test_hand_computed_karnik_mendel_case(method: str) -> None:
    # y = 0 1 2 3, upper 1/2 1 1 1/2, lower half of it: the left end takes the upper weights
    # on the two leftmost points, (0*.5 + 1*1 + 2*.5 + 3*.25) / (.5 + 1 + .5 + .25) = 11/9;
    # the right end mirrors it, 3 - 11/9 = 16/9
    y = np.array([[0.0, 1.0, 2.0, 3.0]])
    upper = np.array([[0.5, 1.0, 1.0, 0.5]])
    yl, yr = reduce_interval(y, upper / 2, upper, method)
    assert abs(yl[0] - 11 / 9) < 1e-12
    assert abs(yr[0] - 16 / 9) < 1e-12


@pytest.mark.parametrize("method", TYPE_REDUCTIONS)
def test_every_method_finds_the_exhaustive_interval_row_by_row(method: str) -> None:
    rng = np.random.default_rng(7)
    y = np.sort(rng.uniform(-5, 5, (300, 25)), axis=1)
    upper = rng.uniform(0, 1, (300, 25)) * (rng.uniform(0, 1, (300, 25)) > 0.3)
    lower = upper * rng.uniform(0, 1, (300, 25))
    yl, yr = reduce_interval(y, lower, upper, method)
    for row in range(0, 300, 13):
        want = exhaustive(y[row], lower[row], upper[row])
        assert abs(yl[row] - want[0]) < 1e-12
        assert abs(yr[row] - want[1]) < 1e-12
    # a batch gives each row what it gives alone (the iteration runs until no row changes)
    alone = reduce_interval(y[5:6], lower[5:6], upper[5:6], method)
    assert (alone[0][0], alone[1][0]) == (yl[5], yr[5])


def test_nothing_weighted_is_nan() -> None:
    yl, yr = reduce_interval(np.array([1.0, 2.0]), np.zeros((1, 2)), np.zeros((1, 2)))
    assert np.isnan(yl[0]) and np.isnan(yr[0])
    with pytest.raises(ValueError, match="unknown type reduction 'centroid'"):
        reduce_interval(np.array([1.0]), np.zeros((1, 1)), np.ones((1, 1)), "centroid")


def test_lower_mf_from_scale_and_lag_on_hand_computed_points() -> None:
    # trimf [0 58 78] with lag 0.2: zero where the upper MF is at most 0.2 (x <= 11.6 and
    # x >= 74), (u - 0.2) / 0.8 between, the scale at the peak
    x = np.array([0.0, 11.6, 29.0, 58.0, 68.0, 74.0, 78.0])
    got = lower_membership("trimf", (0.0, 58.0, 78.0), LowerMF(1.0, (0.2, 0.2)), x)
    assert np.allclose(got, [0, 0, 0.375, 1, 0.375, 0, 0], atol=1e-12, rtol=0)
    scaled = lower_membership("trimf", (0.0, 58.0, 78.0), LowerMF(0.8, (0.2, 0.2)), x)
    assert np.allclose(scaled, 0.8 * got, atol=1e-12, rtol=0)
    # a left and a right lag: the right side (u = 0.5 at 68) starts rising only at u = 0.5
    sides = lower_membership("trimf", (0.0, 58.0, 78.0), LowerMF(1.0, (0.2, 0.5)), x)
    assert np.allclose(sides, [0, 0, 0.375, 1, 0, 0, 0], atol=1e-12, rtol=0)
    # trapmf keeps its shoulders at the scale; lag 0 is the scaled upper MF
    flat = lower_membership(
        "trapmf", (0.0, 10.0, 20.0, 30.0), LowerMF(0.6, (0.5, 0.0)), np.array([5.0, 15.0, 25.0])
    )
    assert np.allclose(flat, [0.0, 0.6, 0.3], atol=1e-12, rtol=0)
    assert LowerMF(1.0, (0.1, 0.3)).problem("gaussmf") is not None
    assert LowerMF(0.0, (0.1,)).problem("trimf") == "LowerScale 0 is outside (0, 1]"


@pytest.mark.parametrize("method", TYPE_REDUCTIONS)
def test_mamdani_evaluation_agrees_with_the_definition_row_by_row(method: str) -> None:
    s = loads(EXAMPLE).with_(type_reduction=method)
    x = np.array([[0.0], [10.0], [29.0], [63.0], [70.0], [90.0], [np.nan]])
    r = evaluate_interval(s, x)
    f_lo, f_up = firing_interval(s, x)
    y = np.linspace(0.0, 1.0, 101)
    closed = np.maximum(0.0, 1.0 - np.abs(y) / 0.5)
    opened = np.maximum(0.0, 1.0 - np.abs(y - 1.0) / 0.5)
    closed_lo = closed  # scale 1, lag 0
    opened_lo = 0.9 * np.maximum(0.0, (opened - 0.2) / 0.8)
    for row in range(1, 6):
        up = np.maximum(np.minimum(f_up[0, row], closed), np.minimum(f_up[1, row], opened))
        lo = np.maximum(np.minimum(f_lo[0, row], closed_lo), np.minimum(f_lo[1, row], opened_lo))
        want = exhaustive(y, lo, up)
        assert abs(r.y_l[row, 0] - want[0]) < 1e-12
        assert abs(r.y_r[row, 0] - want[1]) < 1e-12
        assert r.y[row, 0] == (r.y_l[row, 0] + r.y_r[row, 0]) / 2
    assert r.y[0, 0] == 0.5 and r.y_l[0, 0] == r.y_r[0, 0] == 0.5  # nothing fires: the middle
    assert np.isnan(r.y[6, 0])
    assert np.array_equal(evaluate(s, x[:6]), r.y[:6])


def test_firing_interval_by_hand_and_not_swaps_the_ends() -> None:
    s = loads(SUGENO)
    lo, up = firing_interval(s, np.array([[45.0, 0.5]]))
    # level 45 in trapmf [-10 0 30 60]: upper 0.5; lower 0.9 * (0.5 - 0.3) / 0.7 (right lag)
    low_lo, low_up = 0.9 * 0.2 / 0.7, 0.5
    dry_lo, dry_up = (0.5 - 0.25) / 0.75, 0.5
    wet_lo, wet_up = 0.8 * (0.5 - 0.2) / 0.8, 0.5
    assert abs(lo[0, 0] - low_lo * dry_lo) < 1e-12 and abs(up[0, 0] - low_up * dry_up) < 1e-12
    # rule 3: NOT low OR wet, probor: NOT's lower end is 1 - upper, its upper end 1 - lower

    def probor(a: float, b: float) -> float:
        return a + b - a * b

    assert abs(lo[2, 0] - probor(1 - low_up, wet_lo)) < 1e-12
    assert abs(up[2, 0] - probor(1 - low_lo, wet_up)) < 1e-12


def test_sugeno_outputs_stay_type1_and_reduce_as_an_interval_weighted_average() -> None:
    s = loads(SUGENO)
    assert s.output_lowers == () and s.type_reduction == "eiasc"
    x = np.array([[45.0, 0.5], [90.0, 0.9]])
    r = evaluate_interval(s, x)
    lo, up = firing_interval(s, x)
    for row in range(2):
        z = np.array([0.0, 0.005 * x[row, 0] + 0.3 * x[row, 1] + 0.1, 0.5])
        order = np.argsort(z)
        want = exhaustive(z[order], lo[:, row][order], up[:, row][order])
        assert abs(r.y_l[row, 0] - want[0]) < 1e-12 and abs(r.y_r[row, 0] - want[1]) < 1e-12


def test_the_files_write_back_unchanged(tmp_path: Path) -> None:
    for text in (EXAMPLE, SUGENO):
        s = loads(text)
        assert dumps(s) == text
        assert loads(dumps(s)) == s
        dump(s, tmp_path / "t2.fis")
        assert (tmp_path / "t2.fis").read_text() == text
        assert load(tmp_path / "t2.fis") == s
    assert isinstance(load_any(tmp_path / "t2.fis"), Type2System)
    type1 = fis.dumps(loads(EXAMPLE).upper)
    assert isinstance(loads_any(type1), FuzzySystem)


@pytest.mark.parametrize(
    ("old", "new", "message", "line"),
    [
        ("[0 58 78],[1],[0.2 0.2]", "[0 58 78]", "needs its lower MF's scale and lag", 19),
        ("TypeReductionMethod='karnikmendel'", "TypeReductionMethod='nt'", "unknown TypeReductionMethod", 13),
        ("[0.8],[0.1 0.1]", "[0.8 1],[0.1 0.1]", "expected 1 number for the LowerScale", 20),
        ("[1],[0.2 0.2]", "[1],[0.2 0.2 0.2]", "LowerLag takes 1 or 2 values", 19),
    ],
)
def test_bad_type2_files_name_their_line(old: str, new: str, message: str, line: int) -> None:
    with pytest.raises(FisFormatError, match=message) as info:
        loads(EXAMPLE.replace(old, new, 1), source="gate.fis")
    assert info.value.line == line


def test_sugeno_outputs_with_lower_mfs_and_type1_readers_are_refused() -> None:
    with pytest.raises(FisFormatError, match="outputs are type-1") as info:
        loads(SUGENO.replace("'constant',[0]", "'constant',[0],[1],[0]"))
    assert info.value.line == SUGENO.splitlines().index("MF1='shut':'constant',[0]") + 1
    with pytest.raises(FisFormatError, match=r"read it with fuzzypass\.fuzzy\.type2_fis\.load"):
        fis.loads(EXAMPLE)
    with pytest.raises(FisFormatError, match="compat 'octave' is refused"):
        loads_any(EXAMPLE, compat="octave")


def test_validate_names_the_set() -> None:
    s = loads(EXAMPLE)
    bad = (*s.input_lowers[0][:1], LowerMF(1.0, (1.5,)))
    with pytest.raises(SystemError_, match=r"set 'hi' of input 'level': LowerLag 1\.5"):
        s.with_(input_lowers=(bad,)).validate()
    with pytest.raises(SystemError_, match="unknown TypeReductionMethod"):
        s.with_(type_reduction="centroid").validate()


def test_batch_of_many_rows_is_each_row_alone() -> None:
    s = loads(SUGENO)
    rng = np.random.default_rng(3)
    x = np.c_[rng.uniform(0, 100, 2000), rng.uniform(0, 1, 2000)]
    y = evaluate(s, x)
    for row in (0, 999, 1999):
        assert evaluate(s, x[row]) == y[row]
    m = loads(EXAMPLE)
    xm = rng.uniform(0, 100, (3000, 1))
    ym = evaluate(m, xm)
    assert all(evaluate(m, xm[row]) == ym[row] for row in (0, 1500, 2999))
    assert all(a <= b for a, b in pairwise(sorted(ym[:, 0]))) and ym.shape == (3000, 1)


def paper_type2(lows: dict[str, LowerMF] | None = None, **changes: object) -> Type2System:
    """The paper's rules as a type-2 system: every set scale 0.9, lag 0.1 unless ``lows`` names it."""
    upper = load_system("paper").with_(**changes)
    lows = lows or {}

    def sets(v: Variable) -> tuple[LowerMF, ...]:
        return tuple(lows.get(t.name, LowerMF(0.9, (0.1, 0.1))) for t in v.terms)

    return Type2System(upper, tuple(map(sets, upper.inputs)), tuple(map(sets, upper.outputs)))


def rows_for(system: Type2System, n: int, seed: int) -> np.ndarray:
    """Seeded rows over (and a little beyond) each input's range, with a NaN row and one nothing fires in."""
    rng = np.random.default_rng(seed)
    x = np.column_stack([rng.uniform(v.range[0] - 1, v.range[1] + 1, n) for v in system.inputs])
    x[0] = np.nan
    x[1] = [v.range[1] + 50.0 for v in system.inputs]  # beyond every set: no rule fires
    return x


@pytest.mark.parametrize("method", TYPE_REDUCTIONS)
def test_fast_path_equals_the_general_path(method: str) -> None:
    s = paper_type2().with_(type_reduction=method)
    assert fast_plan(s) is not None
    x = rows_for(s, 3000, 11)  # sorted into windows (more than SORT_MIN rows)
    fast = evaluate_interval(s, x)
    general = evaluate_interval(s, x, fast=False)
    for a, b in zip(fast, general, strict=True):
        assert np.array_equal(np.isnan(a), np.isnan(b))
        assert np.nanmax(np.abs(a - b)) < 1e-12
    assert np.isnan(fast.y[0, 0]) and fast.y_l[1, 0] == fast.y_r[1, 0] == 10.0  # the middle of [0, 20]
    assert np.all(fast.y_l[2:] < fast.y_r[2:])  # every set has a footprint: a real interval
    small = evaluate_interval(s, x[:40])  # one chunk, not sorted
    assert np.nanmax(np.abs(small.y - general.y[:40])) < 1e-12


def test_fast_path_with_two_lags_not_weights_and_prod_equals_the_general_path() -> None:
    lows = {
        "medium": LowerMF(0.7, (0.2, 0.5)),  # trapmf and trimf sides of their own
        "high": LowerMF(1.0, (0.0, 0.3)),
        "g5": LowerMF(0.6, (0.4, 0.1)),
        "g6": LowerMF(0.5, (0.0, 0.0)),
    }
    base = load_system("paper")
    rules = list(base.rules)
    rules[0] = Rule((-1, 3, 0, 1), rules[0].consequent, 0.6)  # NOT swaps the firing ends
    rules[1] = Rule((2, 0, -3, 1), rules[1].consequent, 0.8, connection=2)
    s = paper_type2(lows, rules=tuple(rules), imp_method="prod")
    assert fast_plan(s) is not None
    x = rows_for(s, 2500, 5)
    fast = evaluate_interval(s, x)
    general = evaluate_interval(s, x, fast=False)
    assert np.nanmax(np.abs(fast.y_l - general.y_l)) < 1e-12
    assert np.nanmax(np.abs(fast.y_r - general.y_r)) < 1e-12


def test_systems_outside_the_fast_form_take_the_general_path() -> None:
    base = load_system("paper")
    negated = (Rule(base.rules[0].antecedent, (-5,)), *base.rules[1:])
    for s in (paper_type2(rules=negated), paper_type2(agg_method="sum"), loads(SUGENO)):
        assert fast_plan(s) is None
    s = paper_type2(rules=negated)
    x = rows_for(s, 50, 2)
    assert np.array_equal(evaluate(s, x), evaluate(s, x, fast=False), equal_nan=True)


def test_interval_ends_is_the_exhaustive_interval_column_by_column() -> None:
    rng = np.random.default_rng(9)
    y = np.sort(rng.uniform(-5, 5, 37))[:, None]
    upper = rng.uniform(0, 1, (37, 200)) * (rng.uniform(0, 1, (37, 200)) > 0.4)
    lower = upper * rng.uniform(0, 1, (37, 200)) * (rng.uniform(0, 1, (37, 200)) > 0.3)
    upper[:, 0] = lower[:, 0] = 0.0  # nothing weighted: NaN
    yl, yr = interval_ends(y, lower, upper)
    assert np.isnan(yl[0]) and np.isnan(yr[0])
    for col in range(1, 200, 7):
        want = exhaustive(y[:, 0], lower[:, col], upper[:, col])
        assert abs(yl[col] - want[0]) < 1e-12 and abs(yr[col] - want[1]) < 1e-12


@pytest.mark.parametrize("kind", ["constant", "linear"])
@pytest.mark.parametrize("method", TYPE_REDUCTIONS)
def test_sugeno_fast_reduction_equals_each_methods_iteration(kind: str, method: str) -> None:
    paper = load_system("paper")
    out = paper.outputs[0]
    rng = np.random.default_rng(5)
    if kind == "constant":  # sorted once for every row
        terms = tuple(Term(t.name, "constant", (float(t.params[1]),)) for t in out.terms)
    else:  # each row its own order of the rules' values
        terms = tuple(Term(t.name, "linear", tuple(rng.normal(size=5).round(3))) for t in out.terms)
    sugeno = paper.with_(
        type="sugeno", outputs=(Variable(out.name, out.range, terms),), defuzz_method="wtaver",
        imp_method="prod", agg_method="sum",
    )  # fmt: skip
    low = LowerMF(0.9, (0.1, 0.1))
    s = Type2System(sugeno, tuple(tuple(low for _ in v.terms) for v in sugeno.inputs), (), method)
    x = rows_for(s, 2000, 7)
    fast, general = evaluate_interval(s, x), evaluate_interval(s, x, fast=False)
    for a, b in zip(fast, general, strict=True):
        assert np.array_equal(np.isnan(a), np.isnan(b))
        assert np.nanmax(np.abs(a - b)) < 1e-12
    assert fast.y_l[1, 0] == fast.y_r[1, 0] == 10.0 and np.all(fast.y_l[2:] <= fast.y_r[2:])
