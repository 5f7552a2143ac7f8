"""Vectorised evaluation of fuzzy systems, in MATLAB, GNU Octave or fuzzylite conventions.

:func:`evaluate` maps a batch of input rows ``x`` of shape (N, n_inputs) to
outputs of shape (N, n_outputs); :func:`infer` also returns the mask of rows
where no rule fired; :func:`explain` gives everything a Rule Viewer draws for
one row. There is no Python loop over rows or output samples: all rows of a
chunk (bounded memory) go through the same array operations.

A system is compiled once per (system, compat mode, points) and cached. Where a
Mamdani system has the structure real systems have (max aggregation, min / max
norms: the shipped systems do), the compiled form includes a fast form
(:mod:`fuzzypass.fuzzy.kernels`) that evaluates chunks in a few whole-array
steps with the same bits as the general path here, which every other system uses.

The three compatibility modes differ as ``docs`` describe (output samples,
integration rule, what "nothing fired" gives, ...):

==============  ==========================  =================  ====================================
mode            output samples              centroid           nothing fired
==============  ==========================  =================  ====================================
``matlab``      101, endpoints included     plain sum          middle of range
``octave``      101, endpoints included     trapezoid rule     NaN for centroid and Sugeno; others
                (Octave 7's ``linspace``)                      defuzzify the all-zero set
``fuzzylite``   100 cell midpoints          midpoint rule      NaN (no rule with w >= 1e-6)
==============  ==========================  =================  ====================================

``compat="fuzzylite"`` also evaluates fuzzylite's own set kinds (``concavemf``,
``cosinemf``, ``spikemf``, ``discretemf``, ``semiellipsemf``) and its Tsukamoto
inference (system type ``tsukamoto``: each rule's output value is its term's
inverse at the rule's degree, :mod:`fuzzypass.fuzzy.tsukamoto`); the other
modes refuse them with a :class:`~fuzzypass.fuzzy.system.SystemError_`.

The ``octave`` and ``fuzzylite`` modes were checked against GNU Octave 7.3
with fuzzy-logic-toolkit 0.4.6 and the fuzzylite 6.0 CLI on the systems of
``tests/systems`` (``tests/test_interop.py``); :class:`Compat` lists what each
mode does and the comments where it is implemented say what was established.

Example:
    >>> import numpy as np
    >>> from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
    >>> x = Variable("x", (0.0, 10.0), (Term("low", "trimf", (-10.0, 0.0, 10.0)),
    ...                                  Term("high", "trimf", (0.0, 10.0, 20.0))))
    >>> y = Variable("y", (0.0, 10.0), (Term("small", "trimf", (-10.0, 0.0, 10.0)),
    ...                                 Term("big", "trimf", (0.0, 10.0, 20.0))))
    >>> s = FuzzySystem("demo", "mamdani", (x,), (y,), (Rule((1,), (1,)), Rule((2,), (2,))))
    >>> evaluate(s, np.array([[0.0], [5.0], [10.0]])).round(4)
    array([[3.3],
           [5. ],
           [6.7]])
"""

from __future__ import annotations

import math
import threading
import weakref
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.fuzzy.kernels import (
    CHUNK,
    FastPlan,
    aggregate,
    centroid,
    centroid_window,
    plan_for,
    sort_order,
    strengths,
    window,
)
from fuzzypass.fuzzy.membership import MEMBERSHIP_KINDS, MembershipFunction
from fuzzypass.fuzzy.norms import NORMS, binary_norm, identity, reduce_norm
from fuzzypass.fuzzy.system import (
    FUZZYLITE_HEDGES,
    FuzzySystem,
    SystemError_,
    compat_problem,
    hedge_code,
)
from fuzzypass.fuzzy.tsukamoto import inverse as tsukamoto_inverse
from fuzzypass.util import BoolArray, FloatArray, IndexArray

__all__ = [
    "COMPAT_MODES",
    "Compat",
    "Explanation",
    "Inference",
    "evaluate",
    "explain",
    "infer",
    "output_samples",
]

CompatName = Literal["matlab", "octave", "fuzzylite"]

# Elements of the largest temporary array of one chunk (2 MB of floats: measured
# fastest on large batches, 1.1 us/row against 3.1 us/row at 32 MB).
_CHUNK_ELEMENTS = 1 << 18


@dataclass(frozen=True)
class Compat:
    """What a tool does where tools disagree.

    Attributes:
        name: ``matlab``, ``octave`` or ``fuzzylite``.
        points: Default number of output samples.
        midpoints: Sample the centres of ``points`` equal cells instead of a
            ``linspace`` that includes both ends.
        trapezoid: Integrate with the trapezoid rule (else a plain sum).
        nothing_fired: ``"midrange"`` (MATLAB: the middle of the output
            range) or ``"nan"``. With ``"nan"`` an output no rule triggered
            is NaN for Sugeno systems (Octave's ``evalfis`` raises an error
            there) and, when ``tolerance`` is set, for every defuzzifier
            (fuzzylite); otherwise a Mamdani output is what the defuzzifier
            makes of the all-zero set (Octave: ``centroid`` NaN, ``mom`` the
            middle, ``som`` / ``lom`` the ends, ``bisector`` an index).
        hedges: Fractional rule indices are hedges: Octave's powers, or with
            ``not_on_degree`` fuzzylite's hedges (:data:`FUZZYLITE_HEDGES`).
        sugeno_merge: Merge Sugeno rules with the same output value with
            ``AggMethod`` before averaging (Octave).
        not_on_degree: A NOT or a hedge in a consequent changes the firing
            degree, not the set, and the change carries over to the outputs
            after it in the rule (fuzzylite 6.0, see :func:`_degree_chains`).
        abs_som_lom: ``som`` / ``lom`` pick by absolute value (MATLAB).
        octave_bisector: ``bisector`` returns Octave's sample index.
        plateau_mom: ``mom`` / ``som`` / ``lom`` scan the samples in order
            as fuzzylite does, with a running value and its tolerance: ``som``
            moves on a sample greater by 1e-6 or more, ``lom`` on every sample
            not smaller by 1e-6 or more, ``mom`` takes the middle of the last
            plateau that started (see :func:`_fuzzylite_mom`). On sets that
            peak below about 1e-5 the answer drifts along the slopes.
        symmetric_samples: Compute the ``linspace`` samples as Octave 7 does,
            ``lo + i * step`` for the first half and ``hi - (P - 1 - i) * step``
            for the second, so they are bit-identical to Octave's (``mom`` /
            ``som`` / ``lom`` compare maxima that are equal in exact
            arithmetic; a last-bit difference moves them).
        octave_mf: Membership functions as Octave computes them (the
            ``octave_function`` of each
            :data:`~fuzzypass.fuzzy.membership.MEMBERSHIP_KINDS` record:
            ``dsigmf`` is ``s1 - s2`` clipped to ``[0, 1]``, not ``|s1 - s2|``).
        tolerance: fuzzylite's comparison tolerance (1e-6; 0 = exact). A rule
            whose firing strength is below it is not triggered: it adds no
            term, so a NOT consequent does not turn its 0 into 1, and an
            output that no rule triggered has no value (fuzzylite triggers on
            ``w > 0`` beyond its tolerance). The drastic and Hamacher norms
            take values within it of 0 or 1 as 0 or 1.
    """

    name: str
    points: int
    midpoints: bool
    trapezoid: bool
    nothing_fired: Literal["midrange", "nan"]
    hedges: bool = False
    sugeno_merge: bool = False
    not_on_degree: bool = False
    abs_som_lom: bool = False
    octave_bisector: bool = False
    plateau_mom: bool = False
    symmetric_samples: bool = False
    octave_mf: bool = False
    tolerance: float = 0.0


#: The three supported conventions.
COMPAT_MODES: dict[str, Compat] = {
    "matlab": Compat("matlab", 101, False, False, "midrange", abs_som_lom=True),
    "octave": Compat(
        "octave", 101, False, True, "nan", hedges=True, sugeno_merge=True, octave_bisector=True,
        symmetric_samples=True, octave_mf=True,
    ),
    "fuzzylite": Compat(
        "fuzzylite", 100, True, False, "nan", hedges=True, not_on_degree=True, plateau_mom=True,
        tolerance=1e-6,
    ),
}  # fmt: skip

# fuzzylite compares memberships with this tolerance (fl::fuzzylite::macheps): its
# Op::isEq(a, b) is |a - b| < 1e-6, and the CLI triggers a rule only if Op::isGt(w, 0),
# i.e. w >= 1e-6 (established against the fuzzylite 6.0 CLI: a rule firing 9.8e-7 adds
# nothing, one firing 1.0001e-6 does).
_FL_EPS = 1e-6


def _compat(compat: str | Compat) -> Compat:
    if isinstance(compat, Compat):
        return compat
    try:
        return COMPAT_MODES[compat]
    except KeyError:
        raise ValueError(
            f"unknown compat mode {compat!r} (expected one of {', '.join(COMPAT_MODES)})"
        ) from None


def output_samples(lo: float, hi: float, points: int, compat: str | Compat = "matlab") -> FloatArray:
    """The points where a mode samples an output universe.

    Example:
        >>> output_samples(0.0, 1.0, 5)
        array([0.  , 0.25, 0.5 , 0.75, 1.  ])
        >>> output_samples(0.0, 1.0, 4, "fuzzylite")
        array([0.125, 0.375, 0.625, 0.875])
    """
    c = _compat(compat)
    if points < 2:
        raise ValueError(f"points must be at least 2, got {points}")
    if c.midpoints:
        return np.asarray(lo + (np.arange(points) + 0.5) * ((hi - lo) / points), dtype=np.float64)
    if c.symmetric_samples:
        # Octave 7.3's linspace, checked bit for bit against it (numpy's differs in the
        # last bit of about a quarter of the samples of the second half).
        i = np.arange(points)
        step = (hi - lo) / (points - 1)
        return np.where(i < points // 2, lo + i * step, hi - (points - 1 - i) * step)
    return np.linspace(lo, hi, points)


def _mf_function(kind: str, c: Compat) -> MembershipFunction:
    spec = MEMBERSHIP_KINDS[kind]
    return spec.octave_function if c.octave_mf else spec.function


def _sugeno_values(kind: str, params: tuple[float, ...], x: FloatArray) -> FloatArray:
    """(n,) values of a Sugeno output set on input rows ``x`` (n, n_inputs)."""
    spec = MEMBERSHIP_KINDS[kind]
    # linear reads whole rows; constant ignores its points and needs one per row
    return spec.function(x if spec.on_rows else x[:, 0], params)


def _fl_is_low(x: FloatArray) -> BoolArray:
    """Where ``x`` is low by fuzzylite's ``Op::isLE(x, 0.5)``: below 0.5 or within 1e-6 of it."""
    return np.asarray(x < 0.5 + _FL_EPS, dtype=bool)


def _fuzzylite_hedge(code: int, x: FloatArray) -> FloatArray:
    """The fuzzylite hedge with ``.fis`` code ``code`` (:data:`FUZZYLITE_HEDGES`) applied to ``x``.

    Established with its CLI (a hedged clause into a ``WeightedSum`` output): the
    S-shaped ones switch branch at 0.5 with fuzzylite's 1e-6 tolerance.

    Example:
        >>> _fuzzylite_hedge(30, np.array([0.1, 0.5, 0.75]))  # extremely
        array([0.02 , 0.5  , 0.875])
    """
    with np.errstate(invalid="ignore"):
        if code == 1:  # seldom
            return np.where(_fl_is_low(x), np.sqrt(0.5 * x), 1.0 - np.sqrt(0.5 * (1.0 - x)))
        if code == 5:  # somewhat
            return np.sqrt(x)
        if code == 20:  # very
            return x * x
        if code == 30:  # extremely
            return np.where(_fl_is_low(x), 2.0 * x * x, 1.0 - 2.0 * (1.0 - x) * (1.0 - x))
        if code == 40:  # very very
            v = x * x
            return v * v
    raise ValueError(f"no fuzzylite hedge with code {code} (expected one of {sorted(FUZZYLITE_HEDGES)})")


def _split_index(idx: float) -> tuple[int, float, bool]:
    """(1-based set index or 0, hedge power or 0, NOT) of a rule index, as Octave reads it.

    Octave's hedge power is round(100 * fraction) / 10 (2.3 -> 3, 1.05 -> 0.5); a set
    is raised to it before NOT, a Sugeno height to its inverse (established with
    tests/systems/hedges_*.fis and the toolkit's investment_portfolio.fis).
    """
    neg = idx < 0
    a = abs(idx)
    whole = int(a)
    hedge = round(100 * (a - whole)) / 10 if whole else 0.0
    return whole, hedge, neg


# ---------------------------------------------------------------------------
# Compilation: everything that depends on the system only, done once.


@dataclass(frozen=True)
class _TermGroup:
    function: MembershipFunction  # of the terms' kind, in the compat mode
    cols: IndexArray  # columns of the membership matrix
    inputs: IndexArray  # input column of each term
    params: tuple[FloatArray, ...]  # one (T, 1) array per parameter


#: (rules, steps): the rules whose degree, on its way to an output, goes through the
#: same steps, each a fuzzylite hedge code (0: none) and then a NOT (True) or not.
_Chain = tuple[IndexArray, tuple[tuple[int, bool], ...]]


@dataclass(frozen=True)
class _MamdaniOut:
    y: FloatArray  # (P,) samples
    grouped: bool
    # grouped (max aggregation): rules with the same consequent merged
    members: IndexArray  # (G, L) rules of each group, padded by repeating a member
    chains: tuple[_Chain, ...]  # fuzzylite: what reaches the degree, see _degree_chains
    sparse_idx: IndexArray  # (P, K) groups positive at each point (pads have curve 0)
    sparse_curve: FloatArray  # (P, K)
    # dense (other aggregations): one curve per rule
    rule_curves: FloatArray  # (R, P), zero rows where the consequent is 0
    active: BoolArray  # (R,) consequent != 0


@dataclass(frozen=True)
class _SugenoOut:
    term_kinds: tuple[str, ...]
    term_params: tuple[tuple[float, ...], ...]
    idx: IndexArray  # (R,) 0-based term index (0 where inactive)
    active: BoolArray  # (R,)
    neg: BoolArray  # (R,)
    hedge: FloatArray  # (R,) 0 = none
    chains: tuple[_Chain, ...]  # fuzzylite: what reaches the degree, see _degree_chains
    range: tuple[float, float]  # the output's range (fuzzylite's Tsukamoto clips Sigmoids to it)


@dataclass(frozen=True)
class _Compiled:
    system: FuzzySystem
    compat: Compat
    points: int
    groups: tuple[_TermGroup, ...]
    n_cols: int
    ante_idx: IndexArray  # (R, n_in) columns; don't care -> identity column
    ante_neg: BoolArray
    ante_pow: FloatArray | None  # (R, n_in) Octave's hedge powers
    and_rules: IndexArray
    or_rules: IndexArray
    weights: FloatArray
    mamdani: tuple[_MamdaniOut, ...]
    sugeno: tuple[_SugenoOut, ...]
    per_row: int  # elements of the largest temporary per row
    fast: FastPlan | None = None  # the fast form (fuzzypass.fuzzy.kernels), where it applies
    ante_hedge: tuple[tuple[int, BoolArray], ...] = ()  # fuzzylite: (code, (R, n_in) mask)


def _compile(system: FuzzySystem, compat: Compat, points: int) -> _Compiled:
    system.validate(allow_hedges=compat.hedges)
    problem = compat_problem(system, compat.name)  # fuzzylite's kinds, types and hedge codes
    if problem is not None:
        raise SystemError_(problem)
    n_in = system.n_inputs
    rules = system.rules
    n_rules = len(rules)
    # Membership columns: every input term, then identity columns 1, 0, NaN. Terms are grouped
    # by kind and parameter count (discretemf sets differ in their number of points).
    by_kind: dict[tuple[str, int], list[tuple[int, int, tuple[float, ...]]]] = {}
    col = 0
    first_col = []
    for i, var in enumerate(system.inputs):
        first_col.append(col)
        for t in var.terms:
            by_kind.setdefault((t.kind, len(t.params)), []).append((col, i, t.params))
            col += 1
    one_col, zero_col, nan_col = col, col + 1, col + 2
    groups = []
    for (kind, _), items in by_kind.items():
        cols = np.array([c for c, _, _ in items], dtype=np.intp)
        inputs = np.array([i for _, i, _ in items], dtype=np.intp)
        pmat = np.array([p for _, _, p in items], dtype=float).reshape(len(items), -1)
        groups.append(
            _TermGroup(_mf_function(kind, compat), cols, inputs, tuple(col[:, None] for col in pmat.T))
        )
    ante_idx = np.zeros((n_rules, n_in), dtype=np.intp)
    ante_neg = np.zeros((n_rules, n_in), dtype=bool)
    ante_pow = np.ones((n_rules, n_in))
    ante_code = np.zeros((n_rules, n_in), dtype=np.intp)
    octave_drastic = compat.name == "octave"
    for r, rule in enumerate(rules):
        norm = NORMS[system.and_method if rule.connection == 1 else system.or_method]
        if octave_drastic and norm.octave_reduction is not None:
            pad = nan_col  # Octave's vector form: NaN is a missing operand
        else:
            pad = one_col if norm.identity == 1.0 else zero_col
        for i, idx in enumerate(rule.antecedent):
            whole, hedge, neg = _split_index(idx)
            if whole == 0:
                ante_idx[r, i] = pad
                continue
            ante_idx[r, i] = first_col[i] + whole - 1
            ante_neg[r, i] = neg
            if hedge and compat.not_on_degree:
                ante_code[r, i] = hedge_code(idx)
            elif hedge:
                ante_pow[r, i] = hedge
    conn = np.array([r.connection for r in rules], dtype=np.intp)
    weights = np.array([r.weight for r in rules], dtype=float)
    if compat.tolerance > 0.0:
        # fuzzylite cannot load a rule without antecedent (its .fis importer makes it "if then ..."),
        # so it never fires: weight 0 is below its threshold (established with its CLI on the .fis
        # files it exports for chained engines, e.g. mamdani/SimpleDimmerInverse.fis).
        weights = np.where([all(i == 0 for i in r.antecedent) for r in rules], 0.0, weights)
    mamdani: list[_MamdaniOut] = []
    sugeno: list[_SugenoOut] = []
    per_row = max(1, n_rules * n_in)
    for o, var in enumerate(system.outputs):
        if system.type == "mamdani":
            out = _compile_mamdani_output(system, compat, points, o)
            mamdani.append(out)
            if out.grouped:
                per_row = max(per_row, out.sparse_idx.size, n_rules)
            else:
                per_row = max(per_row, n_rules * points)
            if system.defuzz_method == "bisector" and compat.midpoints:
                per_row = max(per_row, (points + 1) ** 2)  # fuzzylite's bisector merge
        else:
            s_out = _compile_sugeno_output(system, compat, o)
            sugeno.append(s_out)
            per_row = max(per_row, n_rules * n_rules if compat.sugeno_merge else n_rules)
        del var
    compiled = _Compiled(
        system=system,
        compat=compat,
        points=points,
        groups=tuple(groups),
        n_cols=col + 3,
        ante_idx=ante_idx,
        ante_neg=ante_neg,
        ante_pow=ante_pow if np.any(ante_pow != 1.0) else None,
        and_rules=np.flatnonzero(conn == 1),
        or_rules=np.flatnonzero(conn == 2),
        weights=weights,
        mamdani=tuple(mamdani),
        sugeno=tuple(sugeno),
        per_row=per_row,
        ante_hedge=tuple((int(k), ante_code == k) for k in np.unique(ante_code[ante_code != 0])),
    )
    return replace(compiled, fast=plan_for(compiled))


def _set_curve(system: FuzzySystem, o: int, idx: float, y: FloatArray, compat: Compat) -> FloatArray:
    """Membership curve over ``y`` of the consequent ``idx`` of output ``o`` (NOT and hedge applied)."""
    whole, hedge, neg = _split_index(idx)
    term = system.outputs[o].terms[whole - 1]
    curve = _mf_function(term.kind, compat)(y, term.params)
    if hedge and not compat.not_on_degree:
        curve = curve**hedge
    if neg and not compat.not_on_degree:
        curve = 1.0 - curve
    return np.asarray(curve, dtype=float)


def _degree_chains(system: FuzzySystem, compat: Compat, o: int) -> tuple[_Chain, ...]:
    """What fuzzylite does to each rule's degree before it reaches output ``o``.

    fuzzylite 6.0 applies a consequent's hedges and NOT to the rule's activation
    degree in place, so they carry over to the outputs after it in the same rule
    (``1, -1 1`` gives ``y1`` 1 - w and ``y2`` 1 - w too; ``1, -1 -1`` gives ``y2``
    1 - (1 - w); ``1, 1.3 -1`` gives ``y2`` 1 - extremely(w)). Established with its
    CLI. Rules with no steps are left out; nothing in other modes.
    """
    if not compat.not_on_degree:
        return ()
    by_steps: dict[tuple[tuple[int, bool], ...], list[int]] = {}
    for r, rule in enumerate(system.rules):
        if rule.consequent[o] == 0:
            continue
        steps = tuple((hedge_code(c), c < 0) for c in rule.consequent[: o + 1] if c != 0)
        steps = tuple(step for step in steps if step != (0, False))
        if steps:
            by_steps.setdefault(steps, []).append(r)
    return tuple((np.array(rules, dtype=np.intp), steps) for steps, rules in by_steps.items())


def _compile_mamdani_output(system: FuzzySystem, compat: Compat, points: int, o: int) -> _MamdaniOut:
    lo, hi = system.outputs[o].range
    y = output_samples(lo, hi, points, compat)
    cons = [rule.consequent[o] for rule in system.rules]
    active = np.array([c != 0 for c in cons], dtype=bool)
    chains = _degree_chains(system, compat, o)
    n_rules = len(cons)
    grouped = system.agg_method == "max"
    if grouped:
        # Rules sharing a consequent curve merge exactly: max_r T(w_r, mu) = T(max_r w_r, mu).
        keys: dict[float, int] = {}
        group_of = np.full(n_rules, -1, dtype=np.intp)
        for r, c in enumerate(cons):
            if c == 0:
                continue
            key = float(int(abs(c))) if compat.not_on_degree else c
            group_of[r] = keys.setdefault(key, len(keys))
        n_groups = len(keys)
        curves = np.zeros((n_groups + 1, points))
        for key, g in keys.items():
            curves[g] = _set_curve(system, o, key, y, compat)
        lists = [np.flatnonzero(group_of == g) for g in range(n_groups)]
        width = max((len(m) for m in lists), default=1)
        # Max is idempotent, so a group is padded by repeating its first rule.
        members = np.array([np.r_[m, np.full(width - len(m), m[0])] for m in lists], dtype=np.intp).reshape(
            n_groups, width
        )
        nz = curves[:n_groups] > 0.0  # (G, P)
        k = max(1, int(nz.sum(axis=0).max(initial=0)))
        # For each sample, the groups whose curve is positive there, padded with the
        # zero group G; pads then point at group 0 with curve value 0 (T(w, 0) = 0).
        rank = np.where(nz, np.arange(n_groups)[:, None], n_groups)
        sparse_idx = np.sort(rank, axis=0)[:k].T.copy() if n_groups else np.full((points, 1), n_groups)
        sparse_curve = curves[sparse_idx, np.arange(points)[:, None]]
        sparse_idx[sparse_idx == n_groups] = 0
        return _MamdaniOut(
            y, True, members, chains, sparse_idx.astype(np.intp), sparse_curve,
            np.zeros((0, points)), active,
        )  # fmt: skip
    rule_curves = np.zeros((n_rules, points))
    for r, c in enumerate(cons):
        if c != 0:
            rule_curves[r] = _set_curve(system, o, c, y, compat)
    return _MamdaniOut(
        y, False, np.zeros((0, 1), np.intp), chains, np.zeros((points, 0), np.intp),
        np.zeros((points, 0)), rule_curves, active,
    )  # fmt: skip


def _compile_sugeno_output(system: FuzzySystem, compat: Compat, o: int) -> _SugenoOut:
    var = system.outputs[o]
    idx, active, neg, hedge = [], [], [], []
    for rule in system.rules:
        whole, h, n = _split_index(rule.consequent[o])
        idx.append(max(whole - 1, 0))
        active.append(whole != 0)
        neg.append(n)
        hedge.append(h)
    return _SugenoOut(
        tuple(t.kind for t in var.terms),
        tuple(t.params for t in var.terms),
        np.array(idx, dtype=np.intp),
        np.array(active, dtype=bool),
        np.array(neg, dtype=bool),
        np.array(hedge, dtype=float),
        _degree_chains(system, compat, o),
        var.range,
    )


class _Cache:
    """Compiled systems keyed by identity; entries die with their system."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._items: dict[tuple[int, str, int], tuple[weakref.ref[FuzzySystem], _Compiled]] = {}

    def get(self, system: FuzzySystem, compat: Compat, points: int) -> _Compiled:
        key = (id(system), compat.name, points)
        item = self._items.get(key)
        if item is not None and item[0]() is system and item[1].compat is compat:
            return item[1]
        compiled = _compile(system, compat, points)
        with self._lock:
            if len(self._items) > 256:
                self._items = {k: v for k, v in self._items.items() if v[0]() is not None}
            self._items[key] = (weakref.ref(system), compiled)
        return compiled


_CACHE = _Cache()


def _compiled(system: FuzzySystem, compat: str | Compat, points: int | None) -> _Compiled:
    c = _compat(compat)
    p = c.points if points is None else int(points)
    if p < 2:
        raise ValueError(f"points must be at least 2, got {p}")
    return _CACHE.get(system, c, p)


# ---------------------------------------------------------------------------
# Evaluation.


# Internally the row axis is last: (..., n) arrays keep every operation on
# contiguous runs of n values, which is what makes a few hundred rows fast.


def _memberships(cp: _Compiled, x: FloatArray) -> FloatArray:
    """(n_cols, n) degrees of every input term, then the identity rows 1, 0, NaN."""
    xt = x.T
    m = np.empty((cp.n_cols, x.shape[0]))
    for g in cp.groups:
        m[g.cols] = g.function(xt[g.inputs], g.params)
    m[-3] = 1.0
    m[-2] = 0.0
    m[-1] = np.nan
    return m


def _firing(cp: _Compiled, m: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Antecedent degrees (R, n_in, n) and firing strengths (R, n), weights applied."""
    a = m[cp.ante_idx]
    if cp.ante_pow is not None:
        a = a ** cp.ante_pow[:, :, None]
    for code, mask in cp.ante_hedge:
        a = np.where(mask[:, :, None], _fuzzylite_hedge(code, a), a)
    if cp.ante_neg.any():
        a = np.where(cp.ante_neg[:, :, None], 1.0 - a, a)
    system = cp.system
    octave = cp.compat.name == "octave"
    tol = cp.compat.tolerance
    if cp.or_rules.size == 0:
        w = reduce_norm(system.and_method, a, axis=1, octave_drastic=octave, tolerance=tol)
    else:
        w = np.empty((a.shape[0], a.shape[2]))
        w[cp.and_rules] = reduce_norm(
            system.and_method, a[cp.and_rules], axis=1, octave_drastic=octave, tolerance=tol
        )
        w[cp.or_rules] = reduce_norm(
            system.or_method, a[cp.or_rules], axis=1, octave_drastic=octave, tolerance=tol
        )
    return a, w * cp.weights[:, None]


def _consequent_degrees(c: Compat, chains: tuple[_Chain, ...], w: FloatArray) -> FloatArray:
    """The degrees (R, n) that an output's consequents receive from firing strengths (R, n)."""
    # fuzzylite (established with its CLI): "then y is not B" hedges the rule's activation
    # degree, 1 - w, but only for a triggered rule (w >= 1e-6); an untriggered rule adds no
    # term at all, so its NOT never turns 0 into 1.
    if not chains and c.tolerance <= 0.0:
        return w
    trig = w >= c.tolerance if c.tolerance > 0.0 else None
    if chains:
        w = w.copy()
    for rules, steps in chains:  # one per distinct chain of steps, not per rule
        d = w[rules]
        for code, neg in steps:
            if code:
                d = _fuzzylite_hedge(code, d)
            if neg:
                d = 1.0 - d
        w[rules] = d
    if trig is not None:
        w = np.where(trig, w, 0.0)
    return w


def _aggregate_mamdani(cp: _Compiled, out: _MamdaniOut, w: FloatArray) -> FloatArray:
    """Aggregated output curves (n, P) from firing strengths (R, n)."""
    system = cp.system
    w = _consequent_degrees(cp.compat, out.chains, w)
    if out.grouped:
        if out.members.shape[0] == 0:
            return np.zeros((w.shape[1], out.y.size))
        wg = w[out.members].max(axis=1)  # (G, n)
        vals = wg[out.sparse_idx]  # (P, K, n), fresh: safe to work in place
        curve = out.sparse_curve[:, :, None]
        imp = NORMS[system.imp_method]
        if isinstance(imp.pairwise, np.ufunc) and imp.tolerant is None:  # min, prod: in place
            imp.pairwise(vals, curve, out=vals)
        else:
            vals = binary_norm(system.imp_method, vals, curve, tolerance=cp.compat.tolerance)
        return np.asarray(np.max(vals, axis=1).T, dtype=np.float64)
    wa = np.where(out.active[:, None], w, 0.0)
    tol = cp.compat.tolerance
    vals = binary_norm(system.imp_method, wa[:, None, :], out.rule_curves[:, :, None], tolerance=tol)
    octave = cp.compat.name == "octave"
    return reduce_norm(system.agg_method, vals, axis=0, octave_drastic=octave, tolerance=tol).T


_HUGE = 2.0**500
"""Output samples beyond this magnitude are scaled before defuzzifying (sums of them may overflow)."""


def _defuzz(cp: _Compiled, y: FloatArray, agg: FloatArray) -> FloatArray:
    """Crisp values (n,) of aggregated curves (n, P) sampled at ``y`` (P,).

    Over a huge range ([0, 1e308]) the samples are divided by a power of two
    first and the result multiplied back: both are exact, so the result is the
    same bits as without scaling wherever no sum overflows.
    """
    big = max(abs(float(y[0])), abs(float(y[-1])))
    octave_index = cp.compat.octave_bisector and cp.system.defuzz_method == "bisector"
    if big > _HUGE and not octave_index and np.isfinite(big):
        scale = math.ldexp(1.0, math.frexp(big)[1] - 1)  # |y| / scale < 2
        return np.asarray(_defuzz_unscaled(cp, y / scale, agg) * scale, dtype=np.float64)
    return _defuzz_unscaled(cp, y, agg)


def _defuzz_unscaled(cp: _Compiled, y: FloatArray, agg: FloatArray) -> FloatArray:
    method = cp.system.defuzz_method
    c = cp.compat
    with np.errstate(divide="ignore", invalid="ignore"):
        if method == "centroid":
            if c.trapezoid:
                return np.asarray(_trapz(agg * y, y) / _trapz(agg, y))
            return _rowsum(agg * y) / _rowsum(agg)
        if method == "bisector":
            return _bisector(c, y, agg)
    if c.plateau_mom:
        # fuzzylite's sequential scans with its tolerance, step by step (established with its
        # CLI, including sets that peak below 1e-5 where the running value drifts along a slope).
        if method == "mom":
            return _fuzzylite_mom(y, agg)
        return np.asarray(y[_fuzzylite_scan(method, agg)], dtype=np.float64)
    peak = agg.max(axis=1, keepdims=True)
    # Octave (established): exact equality with the maximum; som / lom are the true
    # smallest / largest such sample, mom their mean, so an all-zero set gives the first
    # sample, the last, and the middle of the range. MATLAB picks som / lom by |y|.
    at_max = agg == peak
    if method == "mom":
        return _rowsum(at_max * y) / _rowsum(at_max.astype(float))
    if c.abs_som_lom:
        mag = np.where(at_max, np.abs(y), np.inf if method == "som" else -np.inf)
        pick = np.argmin(mag, axis=1) if method == "som" else np.argmax(mag, axis=1)
        return np.asarray(y[pick], dtype=np.float64)
    if method == "som":
        return np.asarray(y[np.argmax(at_max, axis=1)], dtype=np.float64)
    return np.asarray(y[agg.shape[1] - 1 - np.argmax(at_max[:, ::-1], axis=1)], dtype=np.float64)


def _fuzzylite_scan(method: str, agg: FloatArray) -> IndexArray:
    """The sample fuzzylite's ``som`` / ``lom`` picks in each row of ``agg`` (n, P), as indices (n,).

    fuzzylite 6.0 scans the samples in order with a running value ``ymax``
    (starting at -1) and its tolerance (``a`` equals ``b`` if ``|a - b| < 1e-6``):
    ``som`` moves to a sample that is greater and not equal, and so does
    ``ymax``; ``lom`` moves to every sample that is greater or equal, and
    ``ymax`` follows it, so it can creep down a slope of less than 1e-6 per
    sample. On a set that peaks below about 1e-5 neither is the sample of the
    true maximum. The loop is over the samples; each step works on all rows.

    Example:
        >>> agg = np.array([[0.0, 0.5, 0.5 - 1e-7, 0.2], [0.0, 4e-7, 8e-7, 1.2e-6]])
        >>> _fuzzylite_scan("som", agg).tolist(), _fuzzylite_scan("lom", agg).tolist()
        ([1, 3], [2, 3])
    """
    # Memberships are finite, so "v > ymax and not equal" is v - ymax >= 1e-6 and "v > ymax
    # or equal" is v - ymax > -1e-6: one subtraction and one comparison a step.
    cols = np.ascontiguousarray(agg.T)  # (P, n): each step reads one contiguous row
    n = agg.shape[0]
    ymax = np.full(n, -1.0)
    pick = np.zeros(n, dtype=np.intp)
    d = np.empty(n)
    move = np.empty(n, dtype=bool)
    som = method == "som"
    for i in range(cols.shape[0]):
        v = cols[i]
        np.subtract(v, ymax, out=d)
        if som:
            np.greater_equal(d, _FL_EPS, out=move)
        else:
            np.greater(d, -_FL_EPS, out=move)
        np.copyto(pick, i, where=move)
        np.copyto(ymax, v, where=move)
    return pick


def _fuzzylite_mom(y: FloatArray, agg: FloatArray) -> FloatArray:
    """The ``mom`` of fuzzylite for each row of ``agg`` (n, P) sampled at ``y`` (P,): values (n,).

    fuzzylite 6.0 scans the samples in order: a sample greater than ``ymax``
    and not equal to it (tolerance 1e-6) starts a new plateau there and becomes
    ``ymax``; a sample equal to ``ymax`` extends the current plateau (``ymax``
    stays); a smaller one ends it. The answer is the middle of the last plateau
    started. On a set that peaks below about 1e-5, a slope of less than 1e-6
    per sample counts as a plateau, so the answer can sit far from the peak;
    comparing with the true maximum would miss that. The loop is over the
    samples; each step works on all rows.

    Example:
        >>> y = np.array([0.0, 1.0, 2.0, 3.0])
        >>> agg = np.array([[0.0, 0.5, 0.5, 0.2], [4e-7, 8e-7, 1.2e-6, 1.6e-6]])
        >>> _fuzzylite_mom(y, agg).tolist()  # row 2: 0..2 is one "plateau", 3 starts another
        [1.5, 3.0]
    """
    cols = np.ascontiguousarray(agg.T)  # (P, n)
    n = agg.shape[0]
    ymax = np.full(n, -1.0)
    lo = np.zeros(n, dtype=np.intp)
    hi = np.zeros(n, dtype=np.intp)
    open_ = np.zeros(n, dtype=bool)  # the current plateau has not ended yet
    d = np.empty(n)
    up = np.empty(n, dtype=bool)
    extend = np.empty(n, dtype=bool)
    for i in range(cols.shape[0]):
        v = cols[i]
        np.subtract(v, ymax, out=d)  # memberships are finite: up, equal or down by d alone
        np.greater_equal(d, _FL_EPS, out=up)
        np.greater(d, -_FL_EPS, out=extend)  # up or equal: the plateau goes on (if open)
        np.logical_and(extend, open_, out=open_)
        np.logical_or(open_, up, out=open_)
        np.copyto(lo, i, where=up)
        np.copyto(hi, i, where=open_)
        np.copyto(ymax, v, where=up)
    return np.asarray((y[lo] + y[hi]) / 2.0, dtype=np.float64)


def _rowsum(f: FloatArray) -> FloatArray:
    """Sum along the last axis of (n, P), strictly in sample order.

    Reducing the outer axis of a C-contiguous (P, n) array with n >= 2 adds
    whole rows in order, so a row gives the same bits alone or in a batch
    (``@`` and a reduction along a contiguous axis regroup the additions).
    """
    t = np.ascontiguousarray(f.T)
    if t.shape[1] == 1:
        return np.asarray(np.repeat(t, 2, axis=1).sum(axis=0)[:1])
    return np.asarray(t.sum(axis=0))


def _trapz(f: FloatArray, y: FloatArray) -> FloatArray:
    """Trapezoid rule along the last axis of ``f`` (n, P) over samples ``y`` (P,)."""
    return _rowsum((f[:, 1:] + f[:, :-1]) / 2.0 * np.diff(y))


def _bisector(c: Compat, y: FloatArray, agg: FloatArray) -> FloatArray:
    n, p = agg.shape
    if c.octave_bisector:
        # Octave 0.4.6 bisects on the trapezoid area of the first `mid` samples and
        # returns the 1-based sample index itself (a bug reproduced on purpose; this
        # matches its evalfis exactly on tests/systems/bisector_sum.fis).
        h = np.diff(y)
        cum = np.concatenate(
            [np.zeros((n, 1)), np.cumsum(h * (agg[:, :-1] + agg[:, 1:]) / 2, axis=1)], axis=1
        )
        left_area = cum + np.concatenate([h, [0.0]]) * agg / 2  # area of samples 1..mid, mid 1-based
        half = _trapz(agg, y) / 2
        lower = np.ones(n, dtype=np.intp)
        upper = np.full(n, p, dtype=np.intp)
        mid = lower.copy()
        rows = np.arange(n)
        for _ in range(p - 1):  # Octave's fixed iteration count; converges in ~log2(p)
            mid = np.floor((lower + upper) / 2 + 0.5).astype(np.intp)
            err = left_area[rows, mid - 1] - half
            new_upper = np.where(err > 0, mid, upper)
            new_lower = np.where(err > 0, lower, mid)
            if np.array_equal(new_upper, upper) and np.array_equal(new_lower, lower):
                break
            lower, upper = new_lower, new_upper
        return mid.astype(float)
    if c.midpoints:
        # fuzzylite: grow the left and right areas one cell at a time, the left one while
        # leftArea <= rightArea within its tolerance (Op::isLE: left - right < 1e-6), then
        # weigh the two frontier points. Equivalent to a merge of the two cumulative sums;
        # the left side takes the first `k` cells.
        left_cum = np.concatenate([np.zeros((n, 1)), np.cumsum(agg, axis=1)], axis=1)  # (n, p+1)
        right_cum = np.concatenate([np.zeros((n, 1)), np.cumsum(agg[:, ::-1], axis=1)], axis=1)
        # Left step i+1 is taken in a state (i, j) with left_cum[i] - right_cum[j] < eps; as
        # both sums grow, it comes after exactly the right steps j with
        # left_cum[i] - right_cum[j] >= eps, at rank i + #{those j}. The left count k is the
        # number of left steps with rank < p.
        less = ((left_cum[:, :, None] - right_cum[:, None, :]) >= _FL_EPS).sum(axis=2)  # (n, p+1)
        rank = np.arange(p + 1) + less
        k = (rank[:, :p] < p).sum(axis=1)
        left_area = left_cum[np.arange(n), k]
        right_area = right_cum[np.arange(n), p - k]
        x_left = np.where(k > 0, y[np.maximum(k - 1, 0)], y[0] - (y[1] - y[0]) / 2)
        x_right = np.where(k < p, y[np.minimum(k, p - 1)], y[-1] + (y[1] - y[0]) / 2)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.asarray((left_area * x_right + right_area * x_left) / (left_area + right_area))
    total = _rowsum(agg)[:, None]
    k = np.argmax(np.cumsum(agg, axis=1) >= total / 2, axis=1)
    return np.asarray(y[k], dtype=np.float64)


def _sugeno(cp: _Compiled, out: _SugenoOut, x: FloatArray, w: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Crisp Sugeno outputs (n,) and the total weight (n,) (0 = nothing fired)."""
    system = cp.system
    c = cp.compat
    tsukamoto = system.type == "tsukamoto"
    if not tsukamoto:
        z_terms = np.stack(
            [_sugeno_values(k, p, x) for k, p in zip(out.term_kinds, out.term_params, strict=True)], axis=1
        )
        z = z_terms[:, out.idx]
    h = w
    if c.hedges and not c.not_on_degree and np.any(out.hedge):
        with np.errstate(divide="ignore"):
            h = np.where(out.hedge > 0, h ** (1.0 / np.where(out.hedge > 0, out.hedge, 1.0)), h)
    if c.not_on_degree:
        # fuzzylite: as for Mamdani outputs (NOT on the degree, carried over to the outputs
        # after it, untriggered rules left out).
        h = _consequent_degrees(c, out.chains, h.T).T
    elif out.neg.any():
        h = np.where(out.neg, 1.0 - h, h)
        if c.sugeno_merge:
            # Octave: a NOT consequent gives a rule that fired (w != 0) the height 1 - w
            # (established by running it); rules that did not fire are skipped.
            h = np.where(w != 0.0, h, 0.0)
    h = np.where(out.active, h, 0.0)
    if tsukamoto:
        z = _tsukamoto_values(out, h)
    if c.sugeno_merge:
        z = np.where(h == 0.0, 0.0, z)
        same = z[:, :, None] == z[:, None, :]  # (n, R, R)
        r = z.shape[1]
        earlier = np.tril(np.ones((r, r), dtype=bool), k=-1)
        rep = ~np.any(same & earlier, axis=2)
        # Octave sorts the (value, height) pairs and merges neighbours with equal values
        # pairwise, agg(agg(h1, h2), h3): a binary fold, also for the drastic norms
        # (established: a lone rule keeps its height under drastic_sum, it is not 1).
        agg = system.agg_method
        members = np.where(same, h[:, None, :], identity(agg))
        merged = reduce_norm(agg, members, axis=2)
        h = np.where(rep, merged, 0.0)
    total = _rowsum(h)
    fired = h != 0.0
    # Rows whose outputs are huge (1e308) are divided by a power of two first (exact), so the
    # weighted sum does not overflow where the average does not.
    peak = np.where(fired, np.abs(z), 0.0).max(axis=1, initial=0.0)
    huge = (peak > _HUGE) & np.isfinite(peak)
    scale = np.where(huge, np.ldexp(1.0, np.frexp(peak)[1] - 1), 1.0) if huge.any() else None
    if scale is not None:
        z = z / scale[:, None]
    # A rule that did not fire adds nothing, even where its output is not finite (0 * inf).
    num = _rowsum(np.where(fired, h * z, 0.0))
    if system.defuzz_method != "wtsum":
        with np.errstate(divide="ignore", invalid="ignore"):
            num = num / total
    return (num if scale is None else num * scale), total


def _tsukamoto_values(out: _SugenoOut, h: FloatArray) -> FloatArray:
    """(n, R) fuzzylite's Tsukamoto output value of each rule: its term's inverse at its degree ``h``."""
    z = np.zeros_like(h)
    for k, (kind, params) in enumerate(zip(out.term_kinds, out.term_params, strict=True)):
        rules = np.flatnonzero(out.active & (out.idx == k))  # the loop is over terms, not rows
        if rules.size:
            z[:, rules] = tsukamoto_inverse(kind, params, h[:, rules], *out.range)
    return z


@dataclass(frozen=True)
class Inference:
    """Result of :func:`infer`.

    Attributes:
        outputs: (N, n_outputs) crisp outputs.
        nothing_fired: (N, n_outputs) True where no rule contributed to the
            output (the aggregated set is empty, or the Sugeno weights sum to 0).
    """

    outputs: FloatArray
    nothing_fired: BoolArray


def _as_rows(system: FuzzySystem, x: ArrayLike) -> FloatArray:
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :] if system.n_inputs > 1 or arr.size == 0 else arr[:, None]
    if arr.ndim != 2 or arr.shape[1] != system.n_inputs:
        raise ValueError(
            f"inputs must have shape (N, {system.n_inputs}) for system {system.name!r}, got {np.shape(x)}"
        )
    return arr


def _infer_chunk(cp: _Compiled, x: FloatArray) -> tuple[FloatArray, BoolArray]:
    # Degenerate user parameters may overflow or divide by zero; the results
    # (inf, NaN) are handled explicitly, so floating-point warnings are noise.
    with np.errstate(all="ignore"):
        return _infer_chunk_raw(cp, x)


def _infer_chunk_raw(cp: _Compiled, x: FloatArray) -> tuple[FloatArray, BoolArray]:
    system = cp.system
    m = _memberships(cp, x)
    _, w = _firing(cp, m)
    n = x.shape[0]
    y_out = np.empty((n, system.n_outputs))
    none = np.empty((n, system.n_outputs), dtype=bool)
    for o, var in enumerate(system.outputs):
        c = cp.compat
        if system.type == "mamdani":
            out = cp.mamdani[o]
            agg = _aggregate_mamdani(cp, out, w)
            value = _defuzz(cp, out.y, agg)
            empty = ~(agg.sum(axis=1) > 0.0)
            active = out.active
        else:
            s_out = cp.sugeno[o]
            value, total = _sugeno(cp, s_out, x, w.T)
            empty = ~(np.abs(total) > 0.0)
            active = s_out.active
            if c.nothing_fired == "nan" and c.tolerance == 0.0:
                # Octave's evalfis stops with an error ("out of bound; value 1 out of bound
                # 0") when no Sugeno rule is left (all heights 0): we give NaN there.
                value = np.where(empty, np.nan, value)
        if c.nothing_fired == "midrange":
            value = np.where(empty, (var.range[0] + var.range[1]) / 2.0, value)
        elif c.tolerance > 0.0:
            # fuzzylite: an output no rule triggered is NaN whatever the defuzzifier. If a rule
            # triggered with degree 0 (NOT of w = 1), the defuzzifier sees the all-zero set:
            # centroid, bisector and wtaver give NaN (0 / 0), wtsum 0, mom the middle of the
            # range, som / lom its first / last sample (all established with its CLI).
            fired = ((w >= c.tolerance) & active[:, None]).any(axis=0)
            value = np.where(fired, value, np.nan)
            empty |= ~fired
        y_out[:, o] = value
        none[:, o] = empty
    bad = np.isnan(x).any(axis=1)
    if bad.any():
        y_out[bad] = np.nan
        none[bad] = False
    return y_out, none


def _infer_chunk_fast(
    cp: _Compiled, plan: FastPlan, x: FloatArray, windowed: bool = False
) -> tuple[FloatArray, BoolArray]:
    """:func:`_infer_chunk_raw` through the fast form: the same bits (``fuzzypass.fuzzy.kernels``).

    ``windowed`` (sortable plans): aggregate only over the samples where some row's curve
    is not 0, which pays when the rows were sorted by their windows (:func:`_infer_sorted`).
    """
    system = cp.system
    c = cp.compat
    n = x.shape[0]
    # The sums over samples add whole rows in order only with at least 2 columns.
    xt = np.ascontiguousarray(x.T) if n >= 2 else np.repeat(x.T, 2, axis=1)
    values: list[FloatArray] = []
    empties: list[BoolArray] = []
    with np.errstate(all="ignore"):
        m = strengths(plan, xt)
        for o, out in enumerate(plan.outputs):
            if windowed:
                value, total, wg = centroid_window(plan, out, m, *window(plan, out, m))
                empty = total > 0.0
            elif plan.centroid:
                agg, wg = aggregate(plan, out, m)
                value, total = centroid(out, agg)
                empty = total > 0.0
            else:
                agg, wg = aggregate(plan, out, m)
                value = _defuzz(cp, cp.mamdani[o].y, agg.T)
                empty = agg.T.sum(axis=1) > 0.0
            np.logical_not(empty, out=empty)
            if c.nothing_fired == "midrange":
                lo, hi = system.outputs[o].range
                np.copyto(value, (lo + hi) / 2.0, where=empty)
            elif wg is not None:
                fired = (wg > 0.0).any(axis=0)  # strengths under the threshold are 0 already
                np.copyto(value, np.nan, where=~fired)
                empty |= ~fired
            values.append(value)
            empties.append(empty)
        some_nan = np.isnan(np.add.reduce(xt, axis=None))  # a NaN somewhere, or inf - inf
    y_out = values[0][:, None] if len(values) == 1 else np.stack(values, axis=1)
    none = empties[0][:, None] if len(empties) == 1 else np.stack(empties, axis=1)
    if some_nan:
        bad = np.isnan(xt).any(axis=0)
        y_out[bad] = np.nan
        none[bad] = False
    return y_out[:n], none[:n]


# Batches from this size on are sorted (in blocks of _SORT_BLOCK rows) so that each chunk of
# _SORT_CHUNK rows has its aggregated curves in a narrow window of samples (measured: sorting
# pays from about 2000 rows of the paper system on).
_SORT_MIN = 2048
_SORT_CHUNK = CHUNK
_SORT_BLOCK = 1 << 16


def _infer_sorted(cp: _Compiled, plan: FastPlan, x: FloatArray) -> tuple[FloatArray, BoolArray] | None:
    """A big batch through the fast form with rows grouped by window; ``None``: not possible here.

    Sorting only groups rows: each chunk aggregates over the samples where one of its rows
    has a non-zero curve, and the others would add zeros, so every row gets the bits it gets
    alone.
    """
    n = x.shape[0]
    y = np.empty((n, 1))
    none = np.empty((n, 1), dtype=bool)
    for b0 in range(0, n, _SORT_BLOCK):
        block = x[b0 : b0 + _SORT_BLOCK]
        order = sort_order(plan, np.ascontiguousarray(block.T))
        if order is None:
            return None
        sorted_rows = block[order]
        nb = block.shape[0]
        chunk = -(-nb // -(-nb // _SORT_CHUNK))
        for s in range(0, nb, chunk):
            sel = order[s : s + chunk] + b0
            y[sel], none[sel] = _infer_chunk_fast(cp, plan, sorted_rows[s : s + chunk], windowed=True)
    return y, none


def infer(
    system: FuzzySystem,
    x: ArrayLike,
    *,
    compat: str | Compat = "matlab",
    points: int | None = None,
) -> Inference:
    """Evaluate a batch and report where no rule fired.

    Args:
        system: The fuzzy system.
        x: (N, n_inputs) input rows (a 1-D array is one row, or one column
            for a single-input system). Values outside the input ranges are
            evaluated as given, as every tool does. A row with a NaN gives NaN.
        compat: ``"matlab"`` (default), ``"octave"`` or ``"fuzzylite"``.
        points: Output samples (Mamdani); the mode's default when ``None``.

    Returns:
        The outputs and the nothing-fired mask, both (N, n_outputs).

    Example:
        >>> import numpy as np
        >>> from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
        >>> v = Variable("v", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.0, 0.5)),))
        >>> s = FuzzySystem("s", "mamdani", (v,), (v,), (Rule((1,), (1,)),))
        >>> r = infer(s, np.array([[0.0], [0.9]]), compat="octave")
        >>> r.nothing_fired[:, 0], np.isnan(r.outputs[1, 0])
        (array([False,  True]), np.True_)
    """
    rows = _as_rows(system, x)
    cp = _compiled(system, compat, points)
    n = rows.shape[0]
    plan = cp.fast
    if plan is not None and plan.sortable and n >= _SORT_MIN:
        done = _infer_sorted(cp, plan, rows)
        if done is not None:
            return Inference(*done)
    if plan is not None:
        chunk = -(-n // -(-n // CHUNK)) if n else 1  # equal chunks of at most CHUNK rows
        if n <= chunk:
            return Inference(*_infer_chunk_fast(cp, plan, rows))
    else:
        chunk = max(16, _CHUNK_ELEMENTS // cp.per_row)
        if n <= chunk:
            return Inference(*_infer_chunk(cp, rows))
    y = np.empty((n, system.n_outputs))
    none = np.empty((n, system.n_outputs), dtype=bool)
    for start in range(0, n, chunk):  # bounded memory: one chunk of rows at a time
        part = rows[start : start + chunk]
        y_part, none_part = _infer_chunk(cp, part) if plan is None else _infer_chunk_fast(cp, plan, part)
        y[start : start + chunk], none[start : start + chunk] = y_part, none_part
    return Inference(y, none)


def evaluate(
    system: FuzzySystem,
    x: ArrayLike,
    *,
    compat: str | Compat = "matlab",
    points: int | None = None,
) -> FloatArray:
    """Crisp outputs (N, n_outputs) of a batch of input rows (N, n_inputs).

    See :func:`infer` for the arguments; this drops the nothing-fired mask.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.load_system("paper")
        >>> float(evaluate(s, [[11, 3, 2, 3]])[0, 0]).__round__(4)
        14.6374
    """
    return infer(system, x, compat=compat, points=points).outputs


# ---------------------------------------------------------------------------
# Explanation (the Rule Viewer).


@dataclass(frozen=True)
class Explanation:
    """Everything a Rule Viewer draws for one input row.

    Attributes:
        inputs: (n_inputs,) the row.
        degrees: Per input, (n_terms,) membership degree of every set.
        antecedents: (R, n_inputs) degree of each rule's clause (NaN = don't care).
        firing: (R,) firing strength of every rule (weights applied).
        samples: Per output, (P,) output samples (Mamdani; empty for Sugeno).
        implied: Per output, (R, P) each rule's implied output curve.
        aggregated: Per output, (P,) the aggregated curve.
        outputs: (n_outputs,) crisp outputs.
        nothing_fired: (n_outputs,) no rule contributed.
    """

    inputs: FloatArray
    degrees: tuple[FloatArray, ...]
    antecedents: FloatArray
    firing: FloatArray
    samples: tuple[FloatArray, ...]
    implied: tuple[FloatArray, ...]
    aggregated: tuple[FloatArray, ...]
    outputs: FloatArray
    nothing_fired: BoolArray


def explain(
    system: FuzzySystem,
    row: ArrayLike,
    *,
    compat: str | Compat = "matlab",
    points: int | None = None,
) -> Explanation:
    """Membership degrees, rule strengths, implied and aggregated curves of one row.

    Args:
        system: The fuzzy system.
        row: (n_inputs,) one input row.
        compat: Compatibility mode.
        points: Output samples.

    Returns:
        The :class:`Explanation`; its ``outputs`` equal :func:`evaluate` on the row.

    Example:
        >>> import fuzzypass
        >>> e = explain(fuzzypass.load_system("paper"), [11, 3, 2, 3])
        >>> int((e.firing > 0).sum()), round(float(e.outputs[0]), 4)
        (2, 14.6374)
    """
    x = _as_rows(system, np.asarray(row, dtype=float).reshape(1, -1))
    cp = _compiled(system, compat, points)
    with np.errstate(all="ignore"):
        m = _memberships(cp, x)
        a, w = _firing(cp, m)
    degrees = []
    col = 0
    for var in system.inputs:
        degrees.append(m[col : col + len(var.terms), 0].copy())
        col += len(var.terms)
    dont_care = np.array([[idx == 0 for idx in r.antecedent] for r in system.rules], dtype=bool)
    ante = np.where(dont_care, np.nan, a[:, :, 0]) if system.rules else np.zeros((0, system.n_inputs))
    res = infer(system, x, compat=cp.compat, points=cp.points)
    samples, implied, aggregated = [], [], []
    if system.type == "mamdani":
        for o in range(system.n_outputs):
            out = cp.mamdani[o]
            wo = _consequent_degrees(cp.compat, out.chains, w)[:, 0]
            curves = np.zeros((len(system.rules), out.y.size))
            for r, rule in enumerate(system.rules):
                if rule.consequent[o] != 0:
                    curves[r] = _set_curve(system, o, rule.consequent[o], out.y, cp.compat)
            imp = binary_norm(system.imp_method, wo[:, None], curves, tolerance=cp.compat.tolerance)
            imp = np.where(out.active[:, None], imp, 0.0)
            samples.append(out.y.copy())
            implied.append(imp)
            aggregated.append(_aggregate_mamdani(cp, out, w)[0])
    else:
        for _ in system.outputs:
            samples.append(np.zeros(0))
            implied.append(np.zeros((len(system.rules), 0)))
            aggregated.append(np.zeros(0))
    return Explanation(
        inputs=x[0].copy(),
        degrees=tuple(degrees),
        antecedents=ante,
        firing=w[:, 0].copy(),
        samples=tuple(samples),
        implied=tuple(implied),
        aggregated=tuple(aggregated),
        outputs=res.outputs[0],
        nothing_fired=res.nothing_fired[0],
    )
