"""Planning the fast form of a Mamdani system: :func:`plan_for`, once per compiled system.

It looks at the engine's compiled form (:class:`~fuzzypass.fuzzy.compiled_form.Compiled`)
and, when the system has the structure real systems have, lays out a
:class:`~fuzzypass.fuzzy.kernels.FastPlan`: the rows of the work matrix (input
sets, the constants 1 and 0, negated degrees, the trees of pairwise minima and
maxima giving rule and group strengths, weighted strengths), and per output the
groups positive at each kept sample. What is covered, and why the kernels that
run the plan give the general path's bits, is in :mod:`fuzzypass.fuzzy.kernels`.

Example:
    >>> import fuzzypass
    >>> from fuzzypass.fuzzy.compiler import compiled
    >>> plan = plan_for(compiled(fuzzypass.load_system("paper"), "matlab", None))
    >>> plan.n_rules, plan.trap_inputs.size, len(plan.levels), plan.sortable
    (42, 12, 2, True)
"""

from __future__ import annotations

import numpy as np

from fuzzypass.fuzzy import membership
from fuzzypass.fuzzy.compat import mf_function
from fuzzypass.fuzzy.compiled_form import Compiled, MamdaniOut
from fuzzypass.fuzzy.defuzz import HUGE
from fuzzypass.fuzzy.kernels import FastOutput, FastPlan, Level, OtherTerms
from fuzzypass.fuzzy.membership import MembershipFunction
from fuzzypass.util import FloatArray

__all__ = ["plan_for"]

#: Where each input set's degree is: (input, 0-based set) -> work-matrix row.
_RowOf = dict[tuple[int, int], int]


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
) -> tuple[list[Level], list[int], int]:
    """Levels of pairwise ``op`` reducing each list of rows to one row; shared pairs once.

    Returns the levels, the row of each list's result and the next free row.
    """
    levels: list[Level] = []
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
                Level(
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


def plan_for(cp: Compiled) -> FastPlan | None:
    """The fast form of the engine's compiled system, or ``None`` where the general path is needed.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy.compiler import compiled
        >>> plan_for(compiled(fuzzypass.load_system("paper"), "octave", None)).outputs[0].trapezoid
        True
        >>> plan_for(compiled(fuzzypass.load_system("paper").with_(agg_method="sum"), "matlab", None))
    """
    if not _covered(cp):
        return None
    system = cp.system
    rules = system.rules
    # Work-matrix rows: trapezoid-kernel sets, other sets by kind, 1, 0, negated degrees, tree.
    row_of, trap_inputs, trap_params, others, row = _input_rows(cp)
    one_row, zero_row, neg_start = row, row + 1, row + 2
    rule_row, neg_rows, levels, row = _rule_rows(cp, row_of, one_row, zero_row, neg_start)
    # Weighted rules get rows of their own (two rules may share a strength row, not a weight).
    weighted = [r for r, rule in enumerate(rules) if rule.weight != 1.0]
    weight_src = np.array([rule_row[r] for r in weighted], dtype=np.intp)
    weight_start = row
    for r in weighted:
        rule_row[r], row = row, row + 1
    outputs = []
    group_levels: list[Level] = []
    for out in cp.mamdani:
        fast_out, levels_g, row = _output(cp, out, rule_row, zero_row, row)
        group_levels.extend(levels_g)
        outputs.append(fast_out)
    used = np.concatenate(
        [np.zeros(0, np.intp), weight_src]
        + [a for lv in (*levels, *group_levels) for a in (lv.left, lv.right)]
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
        levels=tuple(levels),
        weight_src=weight_src,
        weights=np.array([rules[r].weight for r in weighted], dtype=float)[:, None],
        weight_start=weight_start,
        group_levels=tuple(group_levels),
        tolerance=cp.compat.tolerance,
        outputs=tuple(outputs),
        centroid=system.defuzz_method == "centroid",
        breaks=_breaks(system.n_inputs, trap_inputs, trap_params),
        sortable=system.defuzz_method == "centroid" and len(outputs) == 1,
    )


def _covered(cp: Compiled) -> bool:
    """The system has the structure the fast form covers (see :mod:`fuzzypass.fuzzy.kernels`)."""
    system = cp.system
    c = cp.compat
    rules = system.rules
    if system.type != "mamdani" or system.agg_method != "max" or not rules:
        return False
    if system.imp_method not in ("min", "prod") or cp.ante_pow is not None or cp.ante_hedge:
        return False
    if (cp.and_rules.size and system.and_method != "min") or (cp.or_rules.size and system.or_method != "max"):
        return False
    for out in cp.mamdani:
        if out.chains or not out.grouped or out.members.shape[0] == 0:
            return False
        big = max(abs(float(out.y[0])), abs(float(out.y[-1])))
        if not big <= HUGE:
            return False
    if any(t.kind in ("constant", "linear") for v in system.inputs for t in v.terms):
        return False
    # fuzzylite: rules without antecedent never fire (the engine's weights say so)
    return not (c.tolerance > 0.0 and any(all(i == 0 for i in r.antecedent) for r in rules))


def _input_rows(cp: Compiled) -> tuple[_RowOf, list[int], list[tuple[float, ...]], list[OtherTerms], int]:
    """The rows of the input sets: trapezoid-kernel sets first, then the others by kind.

    Returns the row of each set, the input and ``(a, b, c, d)`` of each
    trapezoid-kernel set, the other sets' groups, and the next free row.
    """
    row_of: _RowOf = {}
    trap_inputs: list[int] = []
    trap_params: list[tuple[float, ...]] = []
    other: dict[tuple[str, int], list[tuple[int, int, tuple[float, ...]]]] = {}  # by kind and count
    for i, var in enumerate(cp.system.inputs):
        for j, term in enumerate(var.terms):
            fn = mf_function(term.kind, cp.compat)
            tp = _trapezoid(term.kind, fn, tuple(float(v) for v in term.params))
            if tp is not None:
                row_of[(i, j)] = len(trap_inputs)
                trap_inputs.append(i)
                trap_params.append(tp)
            else:
                other.setdefault((term.kind, len(term.params)), []).append((i, j, term.params))
    row = len(trap_inputs)
    others: list[OtherTerms] = []
    for (kind, _), items in other.items():
        start = row
        for i, j, _ in items:
            row_of[(i, j)] = row
            row += 1
        pmat = np.array([p for _, _, p in items], dtype=float).reshape(len(items), -1)
        others.append(
            OtherTerms(
                mf_function(kind, cp.compat),
                slice(start, row),
                np.array([i for i, _, _ in items], dtype=np.intp),
                tuple(col[:, None].copy() for col in pmat.T),
            )
        )
    return row_of, trap_inputs, trap_params, others, row


def _rule_rows(
    cp: Compiled, row_of: _RowOf, one_row: int, zero_row: int, neg_start: int
) -> tuple[list[int], dict[int, int], list[Level], int]:
    """The rows of the negated degrees (from ``neg_start``) and the trees of the rule strengths.

    Returns the strength row of each rule, the negated rows (degree row -> its
    ``1 - degree`` row), the levels of pairwise minima (AND rules) then maxima (OR
    rules), and the next free row.
    """
    neg_rows: dict[int, int] = {}
    and_lists: list[list[int]] = []
    or_lists: list[list[int]] = []
    kind_of_rule: list[bool] = []  # True: AND
    for r, rule in enumerate(cp.system.rules):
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
    return rule_row, neg_rows, [*levels_and, *levels_or], row


def _output(
    cp: Compiled, out: MamdaniOut, rule_row: list[int], zero_row: int, row: int
) -> tuple[FastOutput, list[Level], int]:
    """The fast form of one output, the levels of pairwise maxima giving its group strengths, the next row.

    The kept samples are all of them, except for the centroid of MATLAB and
    fuzzylite modes, which leaves out those where no consequent is positive.
    """
    system = cp.system
    groups = [[rule_row[r] for r in dict.fromkeys(m.tolist())] for m in out.members]
    levels_g, group_rows, row = _tree(groups, np.maximum, zero_row, row)
    p = out.y.size
    keep_all = not (system.defuzz_method == "centroid" and not cp.compat.trapezoid)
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
    fast_out = FastOutput(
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
        trapezoid=cp.compat.trapezoid,
        h=np.diff(out.y)[:, None].copy(),
        first=first,
        stop=stop,
    )
    return fast_out, levels_g, row


def _breaks(
    n_inputs: int, trap_inputs: list[int], trap_params: list[tuple[float, ...]]
) -> tuple[FloatArray, ...]:
    """Per input, the sorted ends ``a`` and ``d`` of its trapezoid-kernel sets."""
    return tuple(
        np.unique(
            [v for (i, tp) in zip(trap_inputs, trap_params, strict=True) if i == k for v in (tp[0], tp[3])]
        )
        for k in range(n_inputs)
    )
