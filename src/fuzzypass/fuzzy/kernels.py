"""The fast evaluation form of a Mamdani system: a few whole-array numpy steps per chunk of rows.

:func:`plan_for` looks at a system once (from the engine's compiled form) and,
when the system has the structure real systems have, returns a
:class:`FastPlan`: everything the evaluation needs laid out for the fewest and
cheapest array operations. The engine then runs each chunk of rows through
:func:`strengths` and :func:`aggregate` (and :func:`centroid` for the
centroid defuzzifier) instead of its general path; systems outside the covered
structure keep the general path.

Covered: Mamdani systems with ``AggMethod`` ``max``, ``ImpMethod`` ``min`` or
``prod``, ``AndMethod`` ``min`` (for AND rules) and ``OrMethod`` ``max`` (for OR
rules), input sets of any kind (``trimf`` and ``trapmf`` get their own kernel),
NOT antecedents, rule weights, NOT consequents (except in fuzzylite mode, where
NOT acts on the degree), every defuzzifier, every compat mode. Not covered
(general path): Sugeno and Tsukamoto systems, Octave hedges, other norms,
outputs that no rule concludes on, output ranges beyond 2**500, and in
fuzzylite mode rules without antecedent (which fuzzylite never fires).

Memory: per output the fast form caches its curves and samples broadcast to
:data:`CHUNK` columns (about 1.1 MB for the paper system in MATLAB mode), built
on first use and read-only after, so threads share them.

The results are the same bits as the general path in every mode
(``tests/test_engine_compiled.py`` checks it over the shipped, cross-check and
generated systems and edge inputs; no tolerance is used), because every step
does the same floating-point operations on the same values, and only operations
that are exact in any order are reordered:

* Memberships: a non-degenerate triangle ``[a b c]`` is evaluated as the
  trapezoid ``[a b b c]``, and ``min(clip(r1), clip(r2))`` as
  ``clip(min(r1, r2))`` (clip is monotone); the ratios ``(x - a) / (b - a)``
  and ``(d - x) / (d - c)`` are the ones of :mod:`~fuzzypass.fuzzy.membership`
  (a multiplication by a precomputed inverse would differ in the last bit).
* Firing: ``min`` (and ``max``) of a rule's antecedents is taken as a tree of
  pairwise minima, and a pair of antecedents that several rules share is
  computed once.
* Rules with the same consequent are folded by the maximum of their strengths
  (again a tree of pairwise maxima) before implication:
  ``max_r T(w_r, mu) = T(max_r w_r, mu)`` for the monotone ``min`` and ``prod``;
  fuzzylite's activation threshold commutes with the maximum too.
* Aggregation reads, per output sample, only the (at most K) rule groups whose
  consequent is positive there, in the engine's order; for the centroid in
  MATLAB and fuzzylite modes the samples where no consequent is positive are
  left out of both sums (they add zeros, which changes no sum).
* Sums over samples stay strictly in sample order: the reductions run over the
  outer axis of C-contiguous (P, n) arrays with n >= 2, so a row gives the same
  bits alone or in any batch.
* Big batches (one output, centroid): a row's aggregated curve is 0
  outside the samples of the groups it fires, typically a third of them. The
  engine sorts the rows by that window (:func:`sort_order`: a table lookup on
  which cells between set ends each input falls in) and each chunk of sorted rows
  aggregates and sums over the union of its rows' windows only
  (:func:`window`, :func:`centroid_window`; Octave's trapezoid rule takes the
  intervals that touch it too). The samples left out would add zeros; the sort
  only groups rows and never changes a result.

Signed zeros and NaN payloads are the only places where "the same bits" needs an
argument: the minimum of two equal zeros may take either's sign, but no output
depends on it (a zero strength adds a zero to sums that are positive or empty),
and NaN outputs are NaN whatever their payload.

Example:
    >>> import numpy as np
    >>> import fuzzypass
    >>> from fuzzypass.fuzzy.engine import _compiled
    >>> cp = _compiled(fuzzypass.load_system("paper"), "matlab", None)
    >>> plan = cp.fast
    >>> plan is not None, plan.n_rules, [o.n_groups for o in plan.outputs]
    (True, 42, [16])
    >>> m = strengths(plan, np.array([[11.0, 11.0], [3.0, 3.0], [2.0, 2.0], [3.0, 3.0]]))
    >>> agg, _ = aggregate(plan, plan.outputs[0], m)
    >>> round(float(centroid(plan.outputs[0], agg)[0][0]), 4)
    14.6374
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fuzzypass.fuzzy import membership
from fuzzypass.fuzzy.membership import MembershipFunction
from fuzzypass.util import FloatArray, IndexArray

if TYPE_CHECKING:
    from fuzzypass.fuzzy.engine import _Compiled

__all__ = [
    "CHUNK", "FastOutput", "FastPlan", "aggregate", "centroid", "centroid_window", "plan_for",
    "sort_order", "strengths", "window",
]  # fmt: skip

_HUGE = 2.0**500  # as the engine's: larger output samples are scaled there first

#: Rows per chunk: the (P, n) temporaries of a chunk stay in the L2 cache.
CHUNK = 512


@dataclass(frozen=True)
class _OtherTerms:
    """Input sets of one kind without a kernel of their own: the kind's function, called once."""

    function: MembershipFunction
    cols: slice  # rows of the work matrix
    inputs: IndexArray  # (T,) input column of each set
    params: tuple[FloatArray, ...]  # one (T, 1) array per parameter


@dataclass(frozen=True)
class _Level:
    """One level of pairwise minima (or maxima): rows ``start:start + len(left)`` of the work matrix."""

    op: np.ufunc
    left: IndexArray
    right: IndexArray
    start: int


@dataclass(frozen=True)
class FastOutput:
    """What one Mamdani output needs, in the cheapest layout.

    Attributes:
        n_groups: G, rule groups (rules with the same consequent).
        rows: (G,) work-matrix row of each group's strength.
        idx_all: (K P',) the K arrays of ``idx`` one after the other.
        row_idx_all: (K P',) ``rows[idx_all]``: their work-matrix rows.
        imp: ``np.minimum`` or ``np.multiply`` (``ImpMethod``).
        idx: K arrays (P',) of the groups positive at each kept sample (pads: group 0).
        curve: K arrays (P', 1) of their consequent curves there (pads: 0).
        y: (P', 1) kept samples.
        samples: (P',) indices of the kept samples among the P.
        all_samples: The kept samples are all P (needed by other than the centroid
            of MATLAB and fuzzylite modes).
        trapezoid: Centroid by the trapezoid rule (Octave) instead of a plain sum.
        h: (P' - 1, 1) sample spacing (trapezoid rule).
        first: (G,) first kept sample where each group's consequent is positive (P' if none).
        stop: (G,) one past the last such sample (0 if none).
    """

    n_groups: int
    rows: IndexArray
    idx_all: IndexArray
    row_idx_all: IndexArray
    imp: np.ufunc
    idx: tuple[IndexArray, ...]
    curve: tuple[FloatArray, ...]
    y: FloatArray
    samples: IndexArray
    all_samples: bool
    trapezoid: bool
    h: FloatArray
    first: IndexArray
    stop: IndexArray
    # (K curves, y, h) broadcast to (P', CHUNK): elementwise ops against whole arrays run about
    # twice as fast as against (P', 1) columns. Read-only once built, so threads can share it.
    _wide: list[tuple[FloatArray, FloatArray, FloatArray]] = field(
        default_factory=list, compare=False, repr=False
    )

    def wide(self, n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The K curves stacked (K P', n), the samples (P', n) and the spacings (P' - 1, n).

        Views of cached (., CHUNK) arrays when n <= CHUNK.
        """
        if n > CHUNK:
            stacked = np.concatenate(self.curve)
            return (
                np.broadcast_to(stacked, (stacked.shape[0], n)),
                np.broadcast_to(self.y, (self.y.shape[0], n)),
                np.broadcast_to(self.h, (self.h.shape[0], n)),
            )
        if not self._wide:
            stacked = np.concatenate(self.curve)
            curves = np.ascontiguousarray(np.broadcast_to(stacked, (stacked.shape[0], CHUNK)))
            y = np.ascontiguousarray(np.broadcast_to(self.y, (self.y.shape[0], CHUNK)))
            h = np.ascontiguousarray(
                np.broadcast_to(self.h, (self.h.shape[0], CHUNK if self.trapezoid else 1))
            )
            for arr in (curves, y, h):
                arr.flags.writeable = False
            self._wide.append((curves, y, h))
        curves, y, h = self._wide[0]
        return curves[:, :n], y[:, :n], h[:, :n]


@dataclass(frozen=True)
class FastPlan:
    """The fast form of a system: memberships, firing tree and per-output aggregation.

    Attributes:
        n_inputs: Input columns.
        n_rules: Rules.
        n_rows: Rows of the (n_rows, n) work matrix: membership degrees, the
            constants 1 and 0, negated degrees, pairwise minima, rule strengths.
        trap_inputs: (T,) input column of each trapezoid-kernel set.
        trap: ``a``, ``b - a``, ``d``, ``d - c``, each (T, 1).
        others: Sets of other kinds.
        one_row: Row holding 1.0 (identity of min).
        zero_row: Row holding 0.0 (identity of max).
        uses_constants: Some operation reads ``one_row`` or ``zero_row``.
        neg_src: (M,) rows whose ``1 - degree`` fills rows ``neg_start:neg_start + M``.
        neg_start: First negated row.
        levels: Pairwise levels giving the rule strengths, in order.
        weight_src: (W,) rows of weighted rules' strengths, whose products with
            ``weights`` fill rows ``weight_start:weight_start + W``.
        weights: (W, 1) their weights.
        weight_start: First weighted row.
        group_levels: Pairwise maxima giving the group strengths of every output.
        tolerance: fuzzylite's activation threshold (0: none).
        outputs: One :class:`FastOutput` per output.
        centroid: The defuzzifier is the centroid.
        breaks: Per input, the sorted ends ``a`` and ``d`` of its trapezoid-kernel
            sets: between two of them the same sets are positive.
        sortable: One output and the centroid: big batches can be sorted into
            windows (:func:`sort_order`).
    """

    n_inputs: int
    n_rules: int
    n_rows: int
    trap_inputs: IndexArray
    trap: tuple[FloatArray, FloatArray, FloatArray, FloatArray]
    others: tuple[_OtherTerms, ...]
    one_row: int
    zero_row: int
    uses_constants: bool
    neg_src: IndexArray
    neg_start: int
    levels: tuple[_Level, ...]
    weight_src: IndexArray
    weights: FloatArray
    weight_start: int
    group_levels: tuple[_Level, ...]
    tolerance: float
    outputs: tuple[FastOutput, ...]
    centroid: bool
    breaks: tuple[FloatArray, ...]
    sortable: bool
    _keys: list[NDArray[np.int16] | None] = field(default_factory=list, compare=False, repr=False)


def _trapezoid(kind: str, function: MembershipFunction, p: tuple[float, ...]) -> tuple[float, ...] | None:
    """``(a, b, c, d)`` when the trapezoid kernel computes the set exactly, else ``None``."""
    if not all(np.isfinite(p)):
        return None
    if kind == "trimf" and function is membership.trimf and p[0] < p[1] < p[2]:
        return (p[0], p[1], p[1], p[2])
    if kind == "trapmf" and function is membership.trapmf and p[0] < p[1] <= p[2] < p[3]:
        return (p[0], p[1], p[2], p[3])
    return None


def _tree(
    lists: list[list[int]], op: np.ufunc, pad: int, next_row: int
) -> tuple[list[_Level], list[int], int]:
    """Levels of pairwise ``op`` reducing each list of rows to one row; shared pairs once.

    Returns the levels, the row of each list's result and the next free row.
    """
    levels: list[_Level] = []
    cur = [list(ls) if ls else [pad] for ls in lists]
    while True:
        pairs: dict[tuple[int, int], int] = {}
        nxt: list[list[int]] = []
        final = all(len(ls) <= 2 for ls in cur)
        for ls in cur:
            if final and len(ls) == 2:
                key = (min(ls[0], ls[1]), max(ls[0], ls[1]))
                nxt.append([pairs.setdefault(key, next_row + len(pairs))])
                continue
            if len(ls) == 1:
                nxt.append(ls)
                continue
            row = []
            for i in range(0, len(ls) - 1, 2):
                key = (min(ls[i], ls[i + 1]), max(ls[i], ls[i + 1]))
                row.append(pairs.setdefault(key, next_row + len(pairs)))
            if len(ls) % 2:
                row.append(ls[-1])
            nxt.append(row)
        if pairs:
            keys = list(pairs)  # dicts keep insertion order: row next_row + i is keys[i]
            levels.append(
                _Level(
                    op,
                    np.array([k[0] for k in keys], dtype=np.intp),
                    np.array([k[1] for k in keys], dtype=np.intp),
                    next_row,
                )
            )
            next_row += len(pairs)
        cur = nxt
        if final:
            return levels, [ls[0] for ls in cur], next_row


def plan_for(cp: _Compiled) -> FastPlan | None:
    """The fast form of the engine's compiled system, or ``None`` where the general path is needed.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy.engine import _compiled
        >>> plan_for(_compiled(fuzzypass.load_system("paper"), "octave", None)).outputs[0].trapezoid
        True
    """
    system = cp.system
    c = cp.compat
    rules = system.rules
    if system.type != "mamdani" or system.agg_method != "max" or not rules:
        return None
    if system.imp_method not in ("min", "prod") or cp.ante_pow is not None or cp.ante_hedge:
        return None
    if (cp.and_rules.size and system.and_method != "min") or (cp.or_rules.size and system.or_method != "max"):
        return None
    for out in cp.mamdani:
        if out.chains or not out.grouped or out.members.shape[0] == 0:
            return None
        big = max(abs(float(out.y[0])), abs(float(out.y[-1])))
        if not big <= _HUGE:
            return None
    if any(t.kind in ("constant", "linear") for v in system.inputs for t in v.terms):
        return None
    if c.tolerance > 0.0 and any(all(i == 0 for i in r.antecedent) for r in rules):
        return None  # fuzzylite: rules without antecedent never fire (the engine's weights say so)

    # Work-matrix rows: trapezoid-kernel sets, other sets by kind, 1, 0, negated degrees, tree.
    row_of: dict[tuple[int, int], int] = {}
    trap_inputs: list[int] = []
    trap_params: list[tuple[float, ...]] = []
    other: dict[tuple[str, int], list[tuple[int, int, tuple[float, ...]]]] = {}  # by kind and count
    for i, var in enumerate(system.inputs):
        for j, term in enumerate(var.terms):
            fn = _mf_of(cp, term.kind)
            tp = _trapezoid(term.kind, fn, tuple(float(v) for v in term.params))
            if tp is not None:
                row_of[(i, j)] = len(trap_inputs)
                trap_inputs.append(i)
                trap_params.append(tp)
            else:
                other.setdefault((term.kind, len(term.params)), []).append((i, j, term.params))
    row = len(trap_inputs)
    others: list[_OtherTerms] = []
    for (kind, _), items in other.items():
        start = row
        for i, j, _ in items:
            row_of[(i, j)] = row
            row += 1
        pmat = np.array([p for _, _, p in items], dtype=float).reshape(len(items), -1)
        others.append(
            _OtherTerms(
                _mf_of(cp, kind),
                slice(start, row),
                np.array([i for i, _, _ in items], dtype=np.intp),
                tuple(col[:, None].copy() for col in pmat.T),
            )
        )
    one_row, zero_row = row, row + 1
    row += 2
    neg_rows: dict[int, int] = {}
    neg_start = row
    and_lists: list[list[int]] = []
    or_lists: list[list[int]] = []
    kind_of_rule: list[bool] = []  # True: AND
    for r, rule in enumerate(rules):
        ls = []
        for i, idx in enumerate(rule.antecedent):
            if idx == 0:
                continue
            base = row_of[(i, int(abs(idx)) - 1)]
            if cp.ante_neg[r, i]:
                base = neg_rows.setdefault(base, neg_start + len(neg_rows))
            ls.append(base)
        is_and = rule.connection == 1
        kind_of_rule.append(is_and)
        (and_lists if is_and else or_lists).append(ls)
    row = neg_start + len(neg_rows)
    levels_and, res_and, row = _tree(and_lists, np.minimum, one_row, row)
    levels_or, res_or, row = _tree(or_lists, np.maximum, zero_row, row)
    it_and, it_or = iter(res_and), iter(res_or)
    rule_row = [next(it_and) if is_and else next(it_or) for is_and in kind_of_rule]

    # Weighted rules get rows of their own (two rules may share a strength row, not a weight).
    weighted = [r for r, rule in enumerate(rules) if rule.weight != 1.0]
    weight_src = np.array([rule_row[r] for r in weighted], dtype=np.intp)
    weight_start = row
    for r in weighted:
        rule_row[r], row = row, row + 1
    outputs = []
    group_levels: list[_Level] = []
    for out in cp.mamdani:
        groups = [[rule_row[r] for r in dict.fromkeys(m.tolist())] for m in out.members]
        levels_g, group_rows, row = _tree(groups, np.maximum, zero_row, row)
        group_levels.extend(levels_g)
        p = out.y.size
        keep_all = not (system.defuzz_method == "centroid" and not c.trapezoid)
        covered = (out.sparse_curve > 0.0).any(axis=1)
        samples = np.arange(p) if keep_all else np.flatnonzero(covered)
        if samples.size == 0:
            samples = np.arange(1)
        k = out.sparse_idx.shape[1]
        first = np.full(len(groups), samples.size, dtype=np.intp)
        stop = np.zeros(len(groups), dtype=np.intp)
        for j in range(k):
            pos = np.flatnonzero(out.sparse_curve[samples, j] > 0.0)
            np.minimum.at(first, out.sparse_idx[samples, j][pos], pos)
            np.maximum.at(stop, out.sparse_idx[samples, j][pos], pos + 1)
        outputs.append(
            FastOutput(
                n_groups=len(groups),
                rows=np.array(group_rows, dtype=np.intp),
                idx_all=out.sparse_idx[samples].T.ravel().copy(),
                row_idx_all=np.array(group_rows, dtype=np.intp)[out.sparse_idx[samples].T.ravel()],
                imp=np.minimum if system.imp_method == "min" else np.multiply,
                idx=tuple(out.sparse_idx[samples, j].copy() for j in range(k)),
                curve=tuple(out.sparse_curve[samples, j][:, None].copy() for j in range(k)),
                y=out.y[samples][:, None].copy(),
                samples=samples,
                all_samples=samples.size == p,
                trapezoid=c.trapezoid,
                h=np.diff(out.y)[:, None].copy(),
                first=first,
                stop=stop,
            )
        )
    used = np.concatenate(
        [np.zeros(0, np.intp), weight_src]
        + [a for lv in (*levels_and, *levels_or, *group_levels) for a in (lv.left, lv.right)]
        + [o.rows for o in outputs]
    )
    tpar = np.array(trap_params, dtype=float).reshape(-1, 4)
    return FastPlan(
        n_inputs=system.n_inputs,
        n_rules=len(rules),
        n_rows=row,
        trap_inputs=np.array(trap_inputs, dtype=np.intp),
        trap=(
            tpar[:, :1].copy(),
            tpar[:, 1:2] - tpar[:, :1],
            tpar[:, 3:4].copy(),
            tpar[:, 3:4] - tpar[:, 2:3],
        ),
        others=tuple(others),
        one_row=one_row,
        zero_row=zero_row,
        uses_constants=bool(np.isin([one_row, zero_row], used).any()),
        neg_src=np.array(list(neg_rows), dtype=np.intp),
        neg_start=neg_start,
        levels=(*levels_and, *levels_or),
        weight_src=weight_src,
        weights=np.array([rules[r].weight for r in weighted], dtype=float)[:, None],
        weight_start=weight_start,
        group_levels=tuple(group_levels),
        tolerance=c.tolerance,
        outputs=tuple(outputs),
        centroid=system.defuzz_method == "centroid",
        breaks=tuple(
            np.unique(
                [
                    v
                    for (i, tp) in zip(trap_inputs, trap_params, strict=True)
                    if i == k
                    for v in (tp[0], tp[3])
                ]
            )
            for k in range(system.n_inputs)
        ),
        sortable=system.defuzz_method == "centroid" and len(outputs) == 1,
    )


def _mf_of(cp: _Compiled, kind: str) -> MembershipFunction:
    spec = membership.MEMBERSHIP_KINDS[kind]
    return spec.octave_function if cp.compat.octave_mf else spec.function


def strengths(plan: FastPlan, xt: FloatArray) -> FloatArray:
    """The (n_rows, n) work matrix of input columns ``xt`` (n_inputs, n): degrees up to group strengths."""
    n = xt.shape[1]
    m = np.empty((plan.n_rows, n))
    t = plan.trap_inputs.size
    if t:
        a, ba, d, dc = plan.trap
        xs = xt.take(plan.trap_inputs, axis=0)
        rise = np.subtract(xs, a)
        np.divide(rise, ba, out=rise)
        np.subtract(d, xs, out=xs)
        np.divide(xs, dc, out=xs)
        np.minimum(rise, xs, out=rise)
        rise.clip(0.0, 1.0, out=m[:t])  # the method: np.clip without its wrapper
    for g in plan.others:
        m[g.cols] = g.function(xt[g.inputs], g.params)
    if plan.uses_constants:
        m[plan.one_row] = 1.0
        m[plan.zero_row] = 0.0
    if plan.neg_src.size:
        np.subtract(
            1.0, m.take(plan.neg_src, axis=0), out=m[plan.neg_start : plan.neg_start + plan.neg_src.size]
        )
    for lv in plan.levels:
        lv.op(m.take(lv.left, axis=0), m.take(lv.right, axis=0), out=m[lv.start : lv.start + lv.left.size])
    if plan.weight_src.size:
        ws = plan.weight_start
        np.multiply(m.take(plan.weight_src, axis=0), plan.weights, out=m[ws : ws + plan.weight_src.size])
    for lv in plan.group_levels:
        lv.op(m.take(lv.left, axis=0), m.take(lv.right, axis=0), out=m[lv.start : lv.start + lv.left.size])
    return m


def aggregate(plan: FastPlan, out: FastOutput, m: FloatArray) -> tuple[FloatArray, FloatArray | None]:
    """(P', n) aggregated curves at the kept samples (C-contiguous) from the work matrix ``m``.

    Also returns, in fuzzylite mode, the (G, n) group strengths after its
    activation threshold (0 below it), else ``None``.
    """
    curves = out.wide(m.shape[1])[0]
    if plan.tolerance > 0.0:
        wg = m.take(out.rows, axis=0)
        wg = np.where(wg >= plan.tolerance, wg, 0.0)
        stack = wg.take(out.idx_all, axis=0)
    else:
        wg = None
        stack = m.take(out.row_idx_all, axis=0)
    # All K slots at once: (K P', n), then the maximum over the slots in slot order.
    out.imp(stack, curves, out=stack)
    p = out.samples.size
    agg = stack[:p]
    for k in range(1, stack.shape[0] // p):
        np.maximum(agg, stack[k * p : (k + 1) * p], out=agg)
    return agg, wg


_MAX_CELLS = 1 << 15  # cell combinations of a sort table (one int16 key each)


def _cells(plan: FastPlan, xt: FloatArray) -> NDArray[np.int16]:
    """(n,) index of the combination of input cells (between consecutive breaks) of each row."""
    combo = np.zeros(xt.shape[1], dtype=np.int16)
    stride = 1
    for i, br in enumerate(plan.breaks):
        cell = np.zeros(xt.shape[1], dtype=np.int16)
        for b in br:
            cell += xt[i] >= b
        if stride > 1:
            cell *= stride
        combo += cell
        stride *= br.size + 1
    return combo


def _sort_keys(plan: FastPlan) -> NDArray[np.int16] | None:
    """Per cell combination, the key ``lo * (P' + 1) + hi`` of its rows' window; ``None``: too many."""
    if plan._keys:
        return plan._keys[0]
    sizes = [br.size + 1 for br in plan.breaks]
    out = plan.outputs[0]
    p = out.samples.size
    keys: NDArray[np.int16] | None = None
    if math.prod(sizes) <= _MAX_CELLS and (p + 1) ** 2 < 2**15:
        # One point inside each cell (the sets positive there are the cell's), all combinations.
        points = []
        for br in plan.breaks:
            ends = np.concatenate(
                [[br[0] - 1.0] if br.size else [0.0], br, [br[-1] + 1.0] if br.size else []]
            )
            points.append((ends[:-1] + ends[1:]) / 2.0 if br.size else np.zeros(1))
        grid = np.stack(np.meshgrid(*points[::-1], indexing="ij")[::-1]).reshape(len(points), -1)
        wg = np.empty((out.n_groups, grid.shape[1]))
        with np.errstate(all="ignore"):
            for s in range(0, grid.shape[1], CHUNK):  # bounded memory
                part = np.ascontiguousarray(grid[:, s : s + CHUNK])
                wg[:, s : s + CHUNK] = strengths(plan, part).take(out.rows, axis=0)
        fired = wg >= max(plan.tolerance, np.finfo(float).tiny)
        lo = np.where(fired, out.first[:, None], p).min(axis=0, initial=p)
        hi = np.where(fired, out.stop[:, None], 0).max(axis=0, initial=0)
        keys = (lo * (p + 1) + hi).astype(np.int16)
    plan._keys.append(keys)
    return keys


def sort_order(plan: FastPlan, xt: FloatArray) -> IndexArray | None:
    """An order of the rows (columns of ``xt``) that puts rows with the same window side by side.

    Only a grouping: results never depend on it (:func:`window` takes each chunk's true
    window). ``None`` where the system has too many cell combinations.
    """
    keys = _sort_keys(plan)
    if keys is None:
        return None
    return np.argsort(keys.take(_cells(plan, xt)), kind="stable")


def window(plan: FastPlan, out: FastOutput, m: FloatArray) -> tuple[int, int]:
    """Kept samples ``[lo, hi)`` outside which every aggregated curve of the chunk ``m`` is 0."""
    wg = m.take(out.rows, axis=0)
    # fuzzylite: strengths under its threshold (and NaN) count as 0; else NaN spreads and counts.
    fired = wg >= plan.tolerance if plan.tolerance > 0.0 else ~(wg <= 0.0)
    act = fired.any(axis=1)
    lo = int(out.first[act].min(initial=out.samples.size))
    hi = int(out.stop[act].max(initial=0))
    return (lo, hi) if lo < hi else (0, 1)


def centroid_window(
    plan: FastPlan, out: FastOutput, m: FloatArray, lo: int, hi: int
) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    """:func:`aggregate` and :func:`centroid` over kept samples ``lo:hi`` only.

    Exact when every aggregated curve of the chunk is 0 outside them: the samples left
    out would add zeros.
    """
    n = m.shape[1]
    curves, y, h = out.wide(n)
    p = out.samples.size
    k = out.idx_all.size // p
    if out.trapezoid:  # the intervals on either side of the window too (one end non-zero)
        lo, hi = max(lo - 1, 0), min(hi + 1, p)
    rows = out.row_idx_all.reshape(k, p)[:, lo:hi]
    if plan.tolerance > 0.0:
        wg = m.take(out.rows, axis=0)
        wg = np.where(wg >= plan.tolerance, wg, 0.0)
        stack = wg.take(out.idx_all.reshape(k, p)[:, lo:hi], axis=0)
    else:
        wg = None
        stack = m.take(rows, axis=0)  # (K, W, n)
    out.imp(stack, curves.reshape(k, p, -1)[:, lo:hi], out=stack)
    agg = stack[0]
    for j in range(1, k):
        np.maximum(agg, stack[j], out=agg)
    f = agg * y[lo:hi]
    total = np.add.reduce(agg, axis=0)
    if out.trapezoid:  # as centroid()
        num = f[1:] + f[:-1]
        num *= 0.5
        num *= h[lo : hi - 1]
        den = agg[1:] + agg[:-1]
        den *= 0.5
        den *= h[lo : hi - 1]
        value: FloatArray = np.add.reduce(num, axis=0) / np.add.reduce(den, axis=0)
    else:
        value = np.add.reduce(f, axis=0) / total
    return value, total, wg


def centroid(out: FastOutput, agg: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Centroids (n,) of aggregated curves ``agg`` (P', n), and the curves' sums (n,) (0: empty set).

    The sums run strictly in sample order (see the module docstring).
    """
    _, y, h = out.wide(agg.shape[1])
    f = agg * y
    if out.trapezoid:
        # The engine's ((f[1:] + f[:-1]) / 2) * h; halving by * 0.5 is the same bits as / 2.
        num = f[1:] + f[:-1]
        num *= 0.5
        num *= h
        den = agg[1:] + agg[:-1]
        den *= 0.5
        den *= h
        top = np.add.reduce(num, axis=0)
        bottom = np.add.reduce(den, axis=0)
        total = np.add.reduce(agg, axis=0)
    else:
        top = np.add.reduce(f, axis=0)
        bottom = total = np.add.reduce(agg, axis=0)
    value: FloatArray = top / bottom
    return value, total
