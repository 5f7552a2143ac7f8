"""Interval type-2 fuzzy systems, as MATLAB's ``mamfistype2`` and ``sugfistype2`` describe them.

A :class:`Type2System` is a type-1 :class:`~fuzzypass.fuzzy.system.FuzzySystem`
of the *upper* membership functions (its variables, rules and operators) with,
for every set, a :class:`LowerMF`: MATLAB's ``LowerScale`` and ``LowerLag``,
from which the lower membership function follows (docs/type2.md):

* the lower MF is the upper MF reshaped: it is zero wherever the upper MF is
  at most the *lag*, and rises to the *scale* where the upper MF reaches 1:
  ``lower = scale * max(0, (upper - lag) / (1 - lag))``, with a shape's left
  and right lag on either side of its peak (``trimf``, ``trapmf``, ``pimf``,
  ``gauss2mf``; one lag for both sides otherwise). On the straight pieces of
  ``trimf`` and ``trapmf`` this is the set whose feet move in to where the
  upper MF equals the lag.

Evaluation is MATLAB's: each input's lower and upper degrees, each rule's
firing interval (its AND or OR over the lower degrees, and over the upper
ones, times its weight); a Mamdani output's lower and upper aggregated curves
(each rule's lower and upper output MF implicated by the ends of its firing
interval), a Sugeno output's rule values (type-1, as MATLAB keeps them) with
their firing intervals; then the type reduction of
:mod:`~fuzzypass.fuzzy.type_reduction` gives ``[y_l, y_r]`` and the crisp
output is their average. An output no rule fires takes the middle of its
range, as MATLAB's type-1 systems do.

Example:
    >>> from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
    >>> x = Variable("x", (0.0, 10.0), (Term("low", "trimf", (-10.0, 0.0, 10.0)),
    ...                                  Term("high", "trimf", (0.0, 10.0, 20.0))))
    >>> y = Variable("y", (0.0, 1.0), (Term("c0", "constant", (0.0,)), Term("c1", "constant", (1.0,))))
    >>> upper = FuzzySystem("demo", "sugeno", (x,), (y,), (Rule((1,), (1,)), Rule((2,), (2,))),
    ...                     and_method="prod", or_method="probor", imp_method="prod",
    ...                     agg_method="sum", defuzz_method="wtaver")
    >>> low = (LowerMF(0.5, (0.0,)), LowerMF(1.0, (0.0,)))
    >>> s = Type2System(upper, (low,), ())
    >>> r = evaluate_interval(s, np.array([[5.0]]))
    >>> print(r.y_l[0, 0], r.y_r[0, 0], r.y[0, 0])  # weights [0.25, 0.5] and [0.5, 0.5]
    0.5 0.6666666666666666 0.5833333333333333
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np

from fuzzypass.fuzzy.compat import output_samples
from fuzzypass.fuzzy.inference import SORT_BLOCK
from fuzzypass.fuzzy.membership import MEMBERSHIP_KINDS, evaluate_term
from fuzzypass.fuzzy.norms import binary_norm, identity, reduce_norm
from fuzzypass.fuzzy.system import FuzzySystem, Rule, SystemError_, Variable
from fuzzypass.fuzzy.type2_fast import LowerSpec, Type2Plan, evaluate_fast, lower_degrees, plan_type2
from fuzzypass.fuzzy.type_reduction import TYPE_REDUCTIONS, interval_ends, reduce_interval
from fuzzypass.util import FloatArray

__all__ = [
    "TYPE_REDUCTIONS",
    "LowerMF",
    "Type2Result",
    "Type2System",
    "clause_intervals",
    "evaluate",
    "evaluate_interval",
    "evaluate_threaded",
    "fast_plan",
    "firing_interval",
    "input_degrees",
    "lower_membership",
    "output_curves",
    "set_curves",
]

# Shapes with a left and a right side: the parameters where each side's peak ends.
_SIDES = {"trimf": (1, 1), "trapmf": (1, 2), "pimf": (1, 2), "gauss2mf": (1, 3)}
_CHUNK = 1 << 21  # rule x sample x row values computed at once


@dataclass(frozen=True)
class LowerMF:
    """How a set's lower membership function follows from its upper one (MATLAB's fismftype2).

    Attributes:
        scale: ``LowerScale``, the lower MF's height, in ``(0, 1]``.
        lag: ``LowerLag``, the upper MF's value where the lower MF starts to
            rise from zero, in ``[0, 1)``: one value, or the left and right side's.
    """

    scale: float = 1.0
    lag: tuple[float, ...] = (0.0, 0.0)

    def problem(self, kind: str) -> str | None:
        """What is wrong with these values for a set of ``kind`` (``None``: nothing)."""
        if not 0.0 < self.scale <= 1.0:
            return f"LowerScale {self.scale:g} is outside (0, 1]"
        if len(self.lag) not in (1, 2):
            return f"LowerLag takes 1 or 2 values, got {len(self.lag)}"
        for lag in self.lag:
            if not 0.0 <= lag < 1.0:
                return f"LowerLag {lag:g} is outside [0, 1)"
        if len(set(self.lag)) == 2 and kind not in _SIDES:
            return f"{kind} has no left and right side: give one LowerLag value (or two equal ones)"
        return None


def lower_membership(kind: str, params: tuple[float, ...], lower: LowerMF, x: FloatArray) -> FloatArray:
    """The lower membership degrees of ``x`` in a set ``kind(params)`` with ``lower``'s scale and lag.

    Example:
        >>> x = np.array([11.6, 29.0, 58.0, 68.0])
        >>> lower_membership("trimf", (0.0, 58.0, 78.0), LowerMF(0.8, (0.2, 0.2)), x).round(12).tolist()
        [0.0, 0.3, 0.8, 0.3]
    """
    upper = evaluate_term(kind, params, x)
    left, peak_left, right, peak_right = _sides(kind, params, lower)
    return lower_degrees(upper, x if left != right else None, lower.scale, left, right, peak_left, peak_right)


def _sides(kind: str, params: tuple[float, ...], lower: LowerMF) -> tuple[float, float, float, float]:
    """The left lag, where the peak starts, the right lag and where the peak ends."""
    left, right = lower.lag[0], lower.lag[-1]
    if left == right:
        return left, 0.0, right, 0.0
    peak_left, peak_right = (params[i] for i in _SIDES[kind])
    return left, peak_left, right, peak_right


def _spec(
    variables: tuple[Variable, ...], lowers: tuple[tuple[LowerMF, ...], ...]
) -> tuple[tuple[LowerSpec, ...], ...]:
    """Each set's lower MF as the fast form reads it."""
    out = []
    for v, lows in zip(variables, lowers, strict=True):
        sets = []
        for t, lw in zip(v.terms, lows, strict=True):
            left, peak_left, right, peak_right = _sides(t.kind, t.params, lw)
            sets.append((lw.scale, left, right, peak_left, peak_right))
        out.append(tuple(sets))
    return tuple(out)


@dataclass(frozen=True)
class Type2System:
    """An interval type-2 Mamdani or Sugeno system.

    Attributes:
        upper: The system of the upper membership functions: variables, rules,
            operators (a Sugeno system's outputs are its type-1 outputs).
        input_lowers: For each input, a :class:`LowerMF` per set.
        output_lowers: For each output of a Mamdani system, a :class:`LowerMF`
            per set; ``()`` for a Sugeno system.
        type_reduction: MATLAB's ``TypeReductionMethod``, one of :data:`TYPE_REDUCTIONS`.
    """

    upper: FuzzySystem
    input_lowers: tuple[tuple[LowerMF, ...], ...]
    output_lowers: tuple[tuple[LowerMF, ...], ...]
    type_reduction: str = "karnikmendel"
    _valid: bool = field(default=False, init=False, compare=False, repr=False)  # validate() passed

    @property
    def name(self) -> str:
        """The system's name."""
        return self.upper.name

    @property
    def type(self) -> str:
        """``"mamdani"`` or ``"sugeno"``."""
        return self.upper.type

    @property
    def inputs(self) -> tuple[Variable, ...]:
        """The input variables (upper MFs)."""
        return self.upper.inputs

    @property
    def outputs(self) -> tuple[Variable, ...]:
        """The output variables."""
        return self.upper.outputs

    @property
    def rules(self) -> tuple[Rule, ...]:
        """The rule base."""
        return self.upper.rules

    @property
    def n_inputs(self) -> int:
        """Number of inputs."""
        return self.upper.n_inputs

    @property
    def n_outputs(self) -> int:
        """Number of outputs."""
        return self.upper.n_outputs

    def with_(self, **changes: object) -> Type2System:
        """A copy with some fields replaced."""
        return replace(self, **changes)  # type: ignore[arg-type]

    def validate(self) -> None:
        """Check the description is consistent.

        A system found consistent is not checked again (it is immutable; ``replace`` makes a
        new one, checked anew).

        Raises:
            SystemError_: Naming the first problem found.
        """
        if self._valid:
            return
        problem = self.problem()
        if problem is not None:
            raise SystemError_(problem)
        object.__setattr__(self, "_valid", True)

    def problem(self) -> str | None:
        """The first problem of the description in words (``None``: it is consistent)."""
        try:
            self.upper.validate()
        except SystemError_ as exc:
            return str(exc)
        s = self.upper
        if s.type not in ("mamdani", "sugeno"):
            return f"a type-2 system is 'mamdani' or 'sugeno', not {s.type!r}"
        if self.type_reduction not in TYPE_REDUCTIONS:
            return (
                f"unknown TypeReductionMethod {self.type_reduction!r} "
                f"(expected one of {', '.join(TYPE_REDUCTIONS)})"
            )
        if s.type == "sugeno" and s.defuzz_method != "wtaver":
            return f"a type-2 Sugeno system's DefuzzMethod is 'wtaver', not {s.defuzz_method!r}"
        if any(i != int(i) for r in s.rules for i in r.antecedent + r.consequent):
            return "a type-2 system's rules take whole set indices (no hedges)"
        want_out = s.outputs if s.type == "mamdani" else ()
        for role, variables, lowers in (
            ("input", s.inputs, self.input_lowers),
            ("output", want_out, self.output_lowers),
        ):
            if len(lowers) != len(variables):
                return f"{len(variables)} {role}s but lower MFs for {len(lowers)}"
            for v, low in zip(variables, lowers, strict=True):
                if len(low) != len(v.terms):
                    return f"{role} {v.name!r} has {len(v.terms)} sets but {len(low)} lower MFs"
                for t, lo in zip(v.terms, low, strict=True):
                    problem = lo.problem(t.kind)
                    if problem is not None:
                        return f"set {t.name!r} of {role} {v.name!r}: {problem}"
        return None


class Type2Result(NamedTuple):
    """A type-2 evaluation: the crisp outputs and the type-reduced intervals, each (n, n_outputs)."""

    y: FloatArray
    y_l: FloatArray
    y_r: FloatArray


def _rows(system: Type2System, x: FloatArray) -> FloatArray:
    x = np.asarray(x, dtype=np.float64)
    if x.ndim == 1:
        x = x[None, :]
    if x.ndim != 2 or x.shape[1] != system.n_inputs:
        raise ValueError(f"expected rows of {system.n_inputs} inputs, got an array of shape {x.shape}")
    return x


def set_curves(v: Variable, lowers: tuple[LowerMF, ...], x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(n_terms, n) lower and upper degrees of variable ``v``'s sets at ``x`` (n,); lower never above upper.

    Example:
        >>> from fuzzypass.fuzzy.system import Term
        >>> v = Variable("v", (0.0, 100.0), (Term("lw", "trimf", (0.0, 58.0, 78.0)),))
        >>> lo, up = set_curves(v, (LowerMF(0.8, (0.2, 0.2)),), np.array([11.6, 58.0]))
        >>> lo.round(12).tolist(), up.round(12).tolist()
        ([[0.0, 0.8]], [[0.2, 1.0]])
    """
    up = np.stack([evaluate_term(t.kind, t.params, x) for t in v.terms])
    lo = np.stack([lower_membership(t.kind, t.params, lw, x) for t, lw in zip(v.terms, lowers, strict=True)])
    return np.minimum(lo, up), up


def input_degrees(system: Type2System, x: FloatArray) -> list[tuple[FloatArray, FloatArray]]:
    """Each input's ``(lower, upper)`` degrees of its sets, each (n_terms, n), for rows ``x`` (n, n_in)."""
    x = _rows(system, x)
    pairs = zip(system.inputs, system.input_lowers, strict=True)
    return [set_curves(v, lows, x[:, i]) for i, (v, lows) in enumerate(pairs)]


def clause_intervals(
    system: Type2System, degrees: list[tuple[FloatArray, FloatArray]], fill: float | None = None
) -> tuple[FloatArray, FloatArray]:
    """(R, n_inputs, n) lower and upper degree of every rule's clause, from :func:`input_degrees`.

    NOT swaps the ends. A clause a rule does not have holds ``fill``, or with ``None`` its
    connection's neutral element (1 for AND, 0 for OR), so the rule's norm folds over all.
    """
    s = system.upper
    ante = np.array([r.antecedent for r in s.rules], dtype=np.intp).reshape(len(s.rules), s.n_inputs)
    connection = np.array([r.connection for r in s.rules])
    if fill is None:
        missing = np.where(connection == 2, identity(s.or_method), identity(s.and_method))[:, None]
    else:
        missing = np.full((len(s.rules), 1), fill)
    n = degrees[0][0].shape[1] if degrees else 0
    lo = np.empty((len(s.rules), s.n_inputs, n))
    up = np.empty_like(lo)
    for i, (d_lo, d_up) in enumerate(degrees):  # a loop over inputs
        idx = np.abs(ante[:, i]) - 1
        neg = (ante[:, i] < 0)[:, None]
        care = (idx >= 0)[:, None]
        a_lo, a_up = d_lo[np.maximum(idx, 0)], d_up[np.maximum(idx, 0)]
        lo[:, i] = np.where(care, np.where(neg, 1.0 - a_up, a_lo), missing)  # NOT swaps the ends
        up[:, i] = np.where(care, np.where(neg, 1.0 - a_lo, a_up), missing)
    return lo, up


def firing_interval(system: Type2System, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Each rule's firing interval: ``(lower, upper)``, each (R, n), weights applied.

    Example:
        >>> from fuzzypass.fuzzy.type2_fis import EXAMPLE, loads
        >>> lo, up = firing_interval(loads(EXAMPLE), np.array([[29.0]]))
        >>> lo[:, 0].round(12).tolist(), up[:, 0].round(12).tolist()
        ([0.375, 0.0], [0.5, 0.0])
    """
    x = _rows(system, x)
    s = system.upper
    lo, up = clause_intervals(system, input_degrees(system, x))
    connection = np.array([r.connection for r in s.rules])
    weights = np.array([r.weight for r in s.rules])[:, None]
    f_lo = np.empty((len(s.rules), x.shape[0]))
    f_up = np.empty_like(f_lo)
    for kind, method in ((1, s.and_method), (2, s.or_method)):
        rules = connection == kind
        if rules.all():  # no copy of the clauses
            f_lo[:] = reduce_norm(method, lo, axis=1)
            f_up[:] = reduce_norm(method, up, axis=1)
        elif rules.any():
            f_lo[rules] = reduce_norm(method, lo[rules], axis=1)
            f_up[rules] = reduce_norm(method, up[rules], axis=1)
    return f_lo * weights, f_up * weights


def output_curves(system: Type2System, j: int, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(T, P) lower and upper curves of Mamdani output ``j``'s sets on the samples ``y`` (P,)."""
    return set_curves(system.outputs[j], system.output_lowers[j], y)


def _mamdani_output(
    system: Type2System, j: int, f_lo: FloatArray, f_up: FloatArray, points: int
) -> tuple[FloatArray, FloatArray]:
    """``(y_l, y_r)`` (n,) of Mamdani output ``j`` from the firing intervals (R, n)."""
    s = system.upper
    v = s.outputs[j]
    y = output_samples(v.range[0], v.range[1], points, "matlab")
    c_lo, c_up = output_curves(system, j, y)
    cons = np.array([r.consequent[j] for r in s.rules], dtype=np.intp)
    active = np.flatnonzero(cons != 0)
    n = f_lo.shape[1]
    if active.size == 0:
        return np.full(n, np.nan), np.full(n, np.nan)
    keys = cons[active]
    groups = np.unique(keys) if s.agg_method == "max" else keys
    if s.agg_method == "max":  # a t-norm grows with the firing degree: fold rules of one set first
        g_lo = np.stack([f_lo[active[keys == k]].max(axis=0) for k in groups])
        g_up = np.stack([f_up[active[keys == k]].max(axis=0) for k in groups])
    else:
        g_lo, g_up = f_lo[active], f_up[active]
    idx = np.abs(groups) - 1
    neg = (groups < 0)[:, None]
    curve_lo = np.where(neg, 1.0 - c_up[idx], c_lo[idx])  # (G, P)
    curve_up = np.where(neg, 1.0 - c_lo[idx], c_up[idx])
    y_l = np.empty(n)
    y_r = np.empty(n)
    step = max(1, _CHUNK // (len(groups) * points))
    for start in range(0, n, step):  # chunks of rows bound the memory, the work is per chunk
        sl = slice(start, start + step)
        agg = []
        for g, curve in ((g_lo, curve_lo), (g_up, curve_up)):
            vals = binary_norm(s.imp_method, g[:, sl, None], curve[:, None, :])  # (G, n, P)
            agg.append(reduce_norm(s.agg_method, vals, axis=0))
        y_l[sl], y_r[sl] = reduce_interval(y, np.minimum(agg[0], agg[1]), agg[1], system.type_reduction)
    return y_l, y_r


def _sugeno_output(
    system: Type2System, j: int, x: FloatArray, f_lo: FloatArray, f_up: FloatArray, *, fast: bool = False
) -> tuple[FloatArray, FloatArray]:
    """``(y_l, y_r)`` (n,) of Sugeno output ``j``: the rule values' interval weighted average.

    ``fast``: the extremes over every switch point (:func:`~.type_reduction.interval_ends`,
    where every method ends), with constant consequents sorted once for all rows; else the
    type reduction method's own iteration (:func:`~.type_reduction.reduce_interval`).
    """
    s = system.upper
    v = s.outputs[j]
    cons = np.array([r.consequent[j] for r in s.rules], dtype=np.intp)
    active = np.flatnonzero(cons != 0)
    n = x.shape[0]
    if active.size == 0:
        return np.full(n, np.nan), np.full(n, np.nan)
    terms = [v.terms[abs(int(cons[rule])) - 1] for rule in active]
    if fast and all(t.kind == "constant" for t in terms):  # one order of the rules for every row
        values = np.array([t.params[0] for t in terms])
        order = np.argsort(values, kind="stable")
        return interval_ends(values[order][:, None], f_lo[active[order]], f_up[active[order]])
    z = np.empty((n, active.size))
    for k, t in enumerate(terms):  # a loop over rules, not rows
        spec = MEMBERSHIP_KINDS[t.kind]
        z[:, k] = spec.function(x if spec.on_rows else x[:, 0], t.params)
    order = np.argsort(z, axis=1, kind="stable")
    zs = np.take_along_axis(z, order, axis=1)
    lo = np.take_along_axis(f_lo[active].T, order, axis=1)
    up = np.take_along_axis(f_up[active].T, order, axis=1)
    if fast:  # the rules' values ascend down each column
        return interval_ends(
            np.ascontiguousarray(zs.T), np.ascontiguousarray(lo.T), np.ascontiguousarray(up.T)
        )
    return reduce_interval(zs, lo, up, system.type_reduction)


#: Fast forms kept (the least recently used goes first); each holds its system.
MAX_FAST_PLANS = 16
_FAST_LOCK = threading.Lock()
_FAST: OrderedDict[tuple[int, int], tuple[Type2System, Type2Plan | None]] = OrderedDict()


def fast_plan(system: Type2System, points: int = 101) -> Type2Plan | None:
    """The fast form of a validated system (:mod:`~fuzzypass.fuzzy.type2_fast`), planned once; ``None``: none.

    Example:
        >>> from fuzzypass.fuzzy.type2_fis import EXAMPLE, loads
        >>> s = loads(EXAMPLE)
        >>> fast_plan(s) is fast_plan(s), fast_plan(s) is not None
        (True, True)
    """
    key = (id(system), points)
    with _FAST_LOCK:
        kept = _FAST.get(key)
        if kept is not None and kept[0] is system:
            _FAST.move_to_end(key)
            return kept[1]
    plan = None
    if system.type == "mamdani":
        s = system.upper
        plan = plan_type2(
            s, _spec(s.inputs, system.input_lowers), _spec(s.outputs, system.output_lowers), points
        )
    with _FAST_LOCK:
        _FAST[key] = (system, plan)
        _FAST.move_to_end(key)
        while len(_FAST) > MAX_FAST_PLANS:
            _FAST.popitem(last=False)
    return plan


def evaluate_interval(
    system: Type2System, x: FloatArray, *, points: int = 101, fast: bool = True
) -> Type2Result:
    """Evaluate a type-2 system on input rows: crisp outputs and their intervals ``[y_l, y_r]``.

    Args:
        system: The system (validated here).
        x: (n, n_inputs) input rows, or one row (n_inputs,).
        points: Samples of a Mamdani output's range (MATLAB's ``NumSamplePoints``, 101).
        fast: Through the fast form where the system has one (:func:`fast_plan`); ``False``:
            the general path, the definition step by step (equal to rounding).

    Returns:
        :class:`Type2Result`, each field (n, n_outputs). An output no rule
        fires is the middle of its range (``y_l = y_r``); a row with a NaN is NaN.

    Raises:
        SystemError_: The system is inconsistent.
        ValueError: ``x`` does not have ``n_inputs`` columns, or ``points < 2``.
    """
    system.validate()
    x = _rows(system, x)
    if points < 2:
        raise ValueError(f"points must be at least 2, got {points}")
    plan = fast_plan(system, points) if fast else None
    if plan is not None:
        y_l, y_r = evaluate_fast(plan, x)
        return Type2Result((y_l + y_r) / 2.0, y_l, y_r)
    f_lo, f_up = firing_interval(system, x)
    n = x.shape[0]
    y_l = np.empty((n, system.n_outputs))
    y_r = np.empty_like(y_l)
    for j, v in enumerate(system.outputs):
        if system.type == "mamdani":
            lo, hi = _mamdani_output(system, j, f_lo, f_up, points)
        else:
            lo, hi = _sugeno_output(system, j, x, f_lo, f_up, fast=fast)
        middle = (v.range[0] + v.range[1]) / 2.0
        y_l[:, j] = np.where(np.isnan(lo), middle, lo)
        y_r[:, j] = np.where(np.isnan(hi), middle, hi)
    bad = np.isnan(x).any(axis=1)
    y_l[bad] = np.nan
    y_r[bad] = np.nan
    return Type2Result((y_l + y_r) / 2.0, y_l, y_r)


def evaluate(system: Type2System, x: FloatArray, *, points: int = 101, fast: bool = True) -> FloatArray:
    """The crisp outputs (n, n_outputs) of a type-2 system: the average of each interval's ends.

    See :func:`evaluate_interval`, which also returns the intervals.
    """
    return evaluate_interval(system, x, points=points, fast=fast).y


def evaluate_threaded(system: Type2System, x: FloatArray, threads: int, *, points: int = 101) -> FloatArray:
    """:func:`evaluate` of rows ``x`` (n, n_inputs) on up to ``threads`` threads: the same bits.

    The rows are cut at multiples of the fast form's sort block
    (:data:`~fuzzypass.fuzzy.inference.SORT_BLOCK` rows), so every piece sorts and chunks its
    rows as the whole batch would; a batch of one block runs in this thread. The engine's time
    is in numpy loops, which run without the GIL.

    Example:
        >>> from fuzzypass.fuzzy.type2_fis import EXAMPLE, loads
        >>> s = loads(EXAMPLE)
        >>> x = np.linspace(0.0, 100.0, 2 * SORT_BLOCK + 5)[:, None]
        >>> bool(np.array_equal(evaluate_threaded(s, x, 2), evaluate(s, x)))
        True
    """
    from concurrent.futures import ThreadPoolExecutor

    x = _rows(system, x)
    blocks = -(-x.shape[0] // SORT_BLOCK)
    parts = min(threads, blocks)
    if parts <= 1:
        return evaluate(system, x, points=points)
    system.validate()
    fast_plan(system, points)  # planned once, before the threads share it
    bounds = (np.linspace(0, blocks, parts + 1).astype(int) * SORT_BLOCK).tolist()

    def one(i: int) -> FloatArray:
        return evaluate(system, x[bounds[i] : bounds[i + 1]], points=points)

    with ThreadPoolExecutor(parts) as pool:
        return np.concatenate(list(pool.map(one, range(parts))), axis=0)
