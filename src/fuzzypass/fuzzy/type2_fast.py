"""The fast evaluation of interval type-2 Mamdani systems: the type-1 fast form run on both curves at once.

An interval type-2 Mamdani system (:mod:`fuzzypass.fuzzy.type2`) is evaluated
by the compiled fast form of its *upper* system
(:mod:`fuzzypass.fuzzy.kernels`), with every chunk of ``n`` rows given a work
matrix of ``2 n`` columns: the upper degrees in the first ``n`` of each row, the
lower ones in the next ``n``. The lower degree of each input set follows from its
upper degree in closed form (:func:`lower_degrees`: ``scale * max(0, (u - lag) /
(1 - lag))``), a NOT takes ``1 - upper`` as its lower end and ``1 - lower`` as its
upper end, and then the same trees of pairwise minima and maxima give both ends of
every rule's firing interval, and of every group's (rules with one consequent), in
one pass. Each sample reads only the groups whose upper curve is positive there
(a lower curve is positive only where its upper one is), so the upper and the lower
aggregated curves come from one product (or minimum) and the maxima over at most K
groups; rows are sorted into chunks whose curves are positive in a narrow window
of samples, as the type-1 fast form does, and only that window is type reduced
(:func:`~fuzzypass.fuzzy.type_reduction.interval_ends`, from prefix sums; samples
where both curves are 0 weight nothing).

Covered: what the type-1 fast form covers (``AggMethod`` ``max``, ``ImpMethod``
``min`` or ``prod``, ``AndMethod`` ``min``, ``OrMethod`` ``max``, any input set
kinds, NOT antecedents, rule weights), without NOT consequents (the upper curve of
``NOT A`` is ``1 - lower(A)``, which is positive where the type-1 plan's curves
are not). Elsewhere :func:`plan_type2` returns ``None`` and the general path of
:mod:`~fuzzypass.fuzzy.type2` is used. The results equal the general path's to
rounding (``tests/test_type2.py`` checks 1e-12): the operations are the same but
for the sums of the type reduction, which add in another order.

Example:
    >>> import fuzzypass
    >>> paper = fuzzypass.load_system("paper")
    >>> def spec(v):
    ...     return tuple((0.9, 0.1, 0.1, 0.0, 0.0) for _ in v.terms)
    >>> tp = plan_type2(paper, tuple(map(spec, paper.inputs)), tuple(map(spec, paper.outputs)), 101)
    >>> y_l, y_r = evaluate_fast(tp, np.array([[11.0, 3.0, 2.0, 3.0]]))
    >>> bool(y_l[0, 0] < y_r[0, 0]), tp.plan.n_rules
    (True, 42)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzypass.fuzzy.compat import COMPAT_MODES, mf_function
from fuzzypass.fuzzy.compiler import compile_system
from fuzzypass.fuzzy.inference import SORT_BLOCK, SORT_MIN
from fuzzypass.fuzzy.kernels import FastOutput, FastPlan, memberships, rule_strengths, sort_order, window
from fuzzypass.fuzzy.system import FuzzySystem
from fuzzypass.fuzzy.type_reduction import interval_ends
from fuzzypass.util import FloatArray, IndexArray

__all__ = ["CHUNK", "LowerSpec", "Type2Output", "Type2Plan", "evaluate_fast", "lower_degrees", "plan_type2"]

#: Rows per chunk (the work matrix has twice as many columns).
CHUNK = 256

#: A set's lower MF as the fast form reads it: ``(scale, left lag, right lag, left peak end,
#: right peak end)``; the peak ends matter only where the two lags differ.
LowerSpec = tuple[float, float, float, float, float]


def lower_degrees(
    upper: FloatArray,
    x: FloatArray | None,
    scale: FloatArray | float,
    left: FloatArray | float,
    right: FloatArray | float,
    peak_left: FloatArray | float,
    peak_right: FloatArray | float,
) -> FloatArray:
    """Lower degrees from upper degrees ``upper`` at points ``x`` (all broadcast together).

    ``scale * max(0, (upper - lag) / (1 - lag))``, the lag the left one left of the
    peak (``x < peak_left``), the right one right of it, 0 on it; where the two lags
    are equal (or ``x`` is ``None``: every set's are) the lag is the left one everywhere.

    Example:
        >>> u = np.array([0.2, 0.5, 1.0, 0.5])
        >>> lower_degrees(u, None, 0.8, 0.2, 0.2, 58.0, 58.0).round(12).tolist()
        [0.0, 0.3, 0.8, 0.3]
    """
    lag: FloatArray | float = left
    if x is not None:
        sided = np.where(x > peak_right, right, np.where(x < peak_left, left, 0.0))
        lag = np.where(np.not_equal(left, right), sided, left)
    with np.errstate(invalid="ignore"):
        return np.asarray(scale * np.maximum(0.0, (upper - lag) / (1.0 - lag)), dtype=np.float64)


@dataclass(frozen=True)
class Type2Output:
    """One output's fast form: the type-1 plan's, and its curves for both ends.

    Attributes:
        out: The upper system's :class:`~fuzzypass.fuzzy.kernels.FastOutput`.
        curves: (K, P', 2, CHUNK) at each kept sample, the K groups' upper (``[:, :, 0]``)
            and lower (``[:, :, 1]``) curves, broadcast along the last axis (read-only).
        y: (P', 1) kept samples.
        middle: The middle of the output's range (where nothing fires).
    """

    out: FastOutput
    curves: FloatArray
    y: FloatArray
    middle: float


@dataclass(frozen=True)
class Type2Plan:
    """The fast form of a type-2 Mamdani system.

    Attributes:
        plan: The upper system's fast form (as a centroid system: its defuzzifier is unused).
        spec: (M, 5) each membership row's :data:`LowerSpec`, as columns ``[:, i:i + 1]``.
        inputs: (M,) input column of each membership row.
        sided: Some set has two different lags.
        outputs: One :class:`Type2Output` per output.
    """

    plan: FastPlan
    spec: FloatArray
    inputs: IndexArray
    sided: bool
    outputs: tuple[Type2Output, ...]


def plan_type2(
    upper: FuzzySystem,
    input_specs: tuple[tuple[LowerSpec, ...], ...],
    output_specs: tuple[tuple[LowerSpec, ...], ...],
    points: int,
) -> Type2Plan | None:
    """The fast form of a type-2 Mamdani system, or ``None`` where the general path is needed.

    Args:
        upper: The system of the upper MFs (validated as a type-2 system).
        input_specs: Per input, each set's :data:`LowerSpec`.
        output_specs: Per output, each set's :data:`LowerSpec`.
        points: Output samples.
    """
    if upper.type != "mamdani" or any(c < 0 for r in upper.rules for c in r.consequent):
        return None
    cp = compile_system(upper.with_(defuzz_method="centroid"), COMPAT_MODES["matlab"], points)
    plan = cp.fast
    if plan is None:
        return None
    owners = _row_sets(upper, plan)
    spec = np.zeros((plan.one_row, 5))
    inputs = np.zeros(plan.one_row, dtype=np.intp)
    for row in range(plan.one_row):
        i, js = owners.get(row, (0, []))
        if len({input_specs[i][j] for j in js}) != 1:
            return None  # no set of its own, or equal sets with different lower MFs
        spec[row] = input_specs[i][js[0]]
        inputs[row] = i
    outputs = []
    for o, (out, mo) in enumerate(zip(plan.outputs, cp.mamdani, strict=True)):
        var = upper.outputs[o]
        y = mo.y
        ups = np.stack([mf_function(t.kind, cp.compat)(y, t.params) for t in var.terms])
        s = np.array(output_specs[o], dtype=float).reshape(len(var.terms), 5)
        cols = [s[:, k : k + 1] for k in range(5)]
        lows = np.minimum(lower_degrees(ups, np.broadcast_to(y, ups.shape), *cols), ups)
        set_of = np.array([abs(int(upper.rules[g[0]].consequent[o])) - 1 for g in mo.members], dtype=np.intp)
        curves = np.empty((len(out.idx), out.samples.size, 2, CHUNK))
        for k, (idx, curve) in enumerate(zip(out.idx, out.curve, strict=True)):
            low = np.where(curve[:, 0] > 0.0, lows[set_of[idx], out.samples], 0.0)
            curves[k, :, 0] = curve
            curves[k, :, 1] = low[:, None]
        curves.flags.writeable = False
        outputs.append(Type2Output(out, curves, out.y, (var.range[0] + var.range[1]) / 2.0))
    sided = bool(np.any(spec[:, 1] != spec[:, 2]))
    return Type2Plan(plan, spec, inputs, sided, tuple(outputs))


@dataclass(frozen=True)
class _Scratch:
    """One evaluation's scratch arrays (flat), reused by its chunks: no fresh pages per chunk."""

    matrix: FloatArray
    stack: FloatArray
    sums: tuple[FloatArray, FloatArray]

    @classmethod
    def of(cls, tp: Type2Plan, n: int) -> _Scratch:
        """Room for chunks of up to ``n`` rows."""
        p = max(o.out.samples.size for o in tp.outputs)
        k = max(len(o.out.idx) for o in tp.outputs)
        return cls(
            np.empty(tp.plan.n_rows * 2 * n),
            np.empty(k * p * 2 * n),
            (np.empty(6 * p * n), np.empty(0)),
        )


def _row_sets(upper: FuzzySystem, plan: FastPlan) -> dict[int, tuple[int, list[int]]]:
    """Each membership row's input and the sets (0-based) it can be, read back from the plan's parameters.

    Trapezoid-kernel rows hold ``(a, b - a, d, d - c)`` (a triangle ``[a b c]`` as ``[a b b c]``);
    the other rows their kind's function and parameters. Equal sets match the same rows.
    """
    owners: dict[int, tuple[int, list[int]]] = {}
    a, ba, d, dc = plan.trap
    for r, i in enumerate(plan.trap_inputs.tolist()):
        key = (a[r, 0], ba[r, 0], d[r, 0], dc[r, 0])
        sets = []
        for j, t in enumerate(upper.inputs[i].terms):
            p = tuple(float(v) for v in t.params)
            q = (p[0], p[1], p[1], p[2]) if t.kind == "trimf" and len(p) == 3 else p
            if (
                t.kind in ("trimf", "trapmf")
                and len(q) == 4
                and (q[0], q[1] - q[0], q[3], q[3] - q[2]) == key
            ):
                sets.append(j)
        owners[r] = (i, sets)
    matlab = COMPAT_MODES["matlab"]
    for g in plan.others:
        for r, i in enumerate(g.inputs.tolist()):
            params = tuple(float(col[r, 0]) for col in g.params)
            terms = upper.inputs[i].terms
            sets = [
                j
                for j, t in enumerate(terms)
                if mf_function(t.kind, matlab) is g.function and tuple(float(v) for v in t.params) == params
            ]
            owners[g.cols.start + r] = (i, sets)
    return owners


def _work_matrix(tp: Type2Plan, xt: FloatArray, scratch: _Scratch) -> FloatArray:
    """(n_rows, 2 n) the work matrix of input columns ``xt`` (n_inputs, n): upper, then lower columns."""
    plan = tp.plan
    n = xt.shape[1]
    m = scratch.matrix[: plan.n_rows * 2 * n].reshape(plan.n_rows, 2 * n)
    both = m.reshape(plan.n_rows, 2, n)
    up, lo = both[:, 0], both[:, 1]
    memberships(plan, xt, up)
    rows = plan.one_row
    x = xt.take(tp.inputs, axis=0) if tp.sided else None
    s = tp.spec
    lo[:rows] = lower_degrees(up[:rows], x, s[:, 0:1], s[:, 1:2], s[:, 2:3], s[:, 3:4], s[:, 4:5])
    np.minimum(lo[:rows], up[:rows], out=lo[:rows])
    if plan.uses_constants:
        m[plan.one_row] = 1.0
        m[plan.zero_row] = 0.0
    if plan.neg_src.size:  # NOT swaps the ends: lower 1 - upper, upper 1 - lower
        k, start = plan.neg_src.size, plan.neg_start
        np.subtract(1.0, lo.take(plan.neg_src, axis=0), out=up[start : start + k])
        np.subtract(1.0, up.take(plan.neg_src, axis=0), out=lo[start : start + k])
    rule_strengths(plan, m)
    return m


def _aggregate(t_out: Type2Output, m: FloatArray, lo: int, hi: int, scratch: _Scratch) -> FloatArray:
    """(W, 2, n) the upper and lower aggregated curves at kept samples ``lo:hi``."""
    out = t_out.out
    n = m.shape[1] // 2
    p = out.samples.size
    k = out.idx_all.size // p
    flat = scratch.stack[: k * (hi - lo) * 2 * n].reshape(k, hi - lo, 2 * n)
    m.take(out.row_idx_all.reshape(k, p)[:, lo:hi], axis=0, out=flat)
    stack = flat.reshape(k, hi - lo, 2, n)
    out.imp(stack, t_out.curves[:, lo:hi, :, :n], out=stack)
    agg: FloatArray = stack[0]
    for j in range(1, k):
        np.maximum(agg, stack[j], out=agg)
    return agg


def _chunk(tp: Type2Plan, x: FloatArray, scratch: _Scratch) -> tuple[FloatArray, FloatArray]:
    """``(y_l, y_r)`` (n, n_outputs) of at most :data:`CHUNK` rows ``x`` (n, n_inputs)."""
    xt = np.ascontiguousarray(x.T)
    n = xt.shape[1]
    y_l = np.empty((n, len(tp.outputs)))
    y_r = np.empty_like(y_l)
    with np.errstate(all="ignore"):
        m = _work_matrix(tp, xt, scratch)
        for o, t_out in enumerate(tp.outputs):
            lo, hi = window(tp.plan, t_out.out, m[:, :n])  # lower curves are 0 where upper ones are
            agg = _aggregate(t_out, m, lo, hi, scratch)
            # lower strengths and curves are at most the upper ones, so are the aggregated curves
            left, right = interval_ends(t_out.y[lo:hi], agg[:, 1], agg[:, 0], scratch.sums)
            y_l[:, o] = np.where(np.isnan(left), t_out.middle, left)
            y_r[:, o] = np.where(np.isnan(right), t_out.middle, right)
        bad = np.isnan(xt).any(axis=0)
    y_l[bad] = np.nan
    y_r[bad] = np.nan
    return y_l, y_r


def evaluate_fast(tp: Type2Plan, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(y_l, y_r)`` (n, n_outputs) of input rows ``x`` (n, n_inputs) by the fast form.

    Big batches of one-output systems are sorted by window first (in blocks of
    :data:`~fuzzypass.fuzzy.inference.SORT_BLOCK` rows); sorting only groups rows.
    """
    n = x.shape[0]
    y_l = np.empty((n, len(tp.outputs)))
    y_r = np.empty_like(y_l)
    scratch = _Scratch.of(tp, min(n, CHUNK))
    for b0 in range(0, n, SORT_BLOCK):
        block = x[b0 : b0 + SORT_BLOCK]
        nb = block.shape[0]
        order = None
        if tp.plan.sortable and nb >= SORT_MIN:
            order = sort_order(tp.plan, np.ascontiguousarray(block.T))
        rows = block if order is None else block[order]
        chunk = -(-nb // -(-nb // CHUNK))  # equal chunks of at most CHUNK rows
        for s in range(0, nb, chunk):
            sel = np.arange(s, min(s + chunk, nb)) if order is None else order[s : s + chunk]
            y_l[sel + b0], y_r[sel + b0] = _chunk(tp, rows[s : s + chunk], scratch)
    return y_l, y_r
