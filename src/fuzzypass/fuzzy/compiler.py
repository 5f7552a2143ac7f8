"""Compiling a fuzzy system: everything that depends on the system only, done once and cached.

:func:`compiled` returns the :class:`~fuzzypass.fuzzy.compiled_form.Compiled` form of
a system for a compat mode and a number of output samples, from a cache keyed
by the system's identity (the most recently used; :data:`MAX_COMPILED`), building it with
:func:`compile_system` the first time: the system is validated, its input sets
grouped by kind, its rules' clauses laid out as index arrays, each output's
consequent curves sampled, and the fast form planned
(:func:`~fuzzypass.fuzzy.fast_planner.plan_for`) where it applies.

Example:
    >>> import fuzzypass
    >>> paper = fuzzypass.load_system("paper")
    >>> cp = compiled(paper, "octave", None)
    >>> cp is compiled(paper, "octave", None), cp.points, cp.fast.outputs[0].trapezoid
    (True, 101, True)
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import replace

import numpy as np

from fuzzypass.fuzzy.checks import hedge_code
from fuzzypass.fuzzy.compat import Compat, mf_function, output_samples, resolve_compat
from fuzzypass.fuzzy.compiled_form import Chain, Compiled, MamdaniOut, SugenoOut, TermGroup
from fuzzypass.fuzzy.fast_planner import plan_for
from fuzzypass.fuzzy.hedges import split_index
from fuzzypass.fuzzy.norms import NORMS
from fuzzypass.fuzzy.system import FuzzySystem, SystemError_, compat_problem
from fuzzypass.util import BoolArray, FloatArray, IndexArray

__all__ = ["MAX_COMPILED", "MAX_COMPILED_RULES", "compile_system", "compiled", "degree_chains", "set_curve"]


def compile_system(system: FuzzySystem, compat: Compat, points: int) -> Compiled:
    """The compiled form of ``system`` in the mode ``compat`` with ``points`` output samples.

    Raises:
        SystemError_: The system is inconsistent, or cannot be evaluated in the mode.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy.compat import COMPAT_MODES
        >>> cp = compile_system(fuzzypass.load_system("paper"), COMPAT_MODES["fuzzylite"], 100)
        >>> cp.mamdani[0].y.shape, cp.and_rules.size, cp.or_rules.size
        ((100,), 42, 0)
    """
    system.validate(allow_hedges=compat.hedges)
    problem = compat_problem(system, compat.name)  # fuzzylite's kinds, types and hedge codes
    if problem is not None:
        raise SystemError_(problem)
    groups, first_col, col = _term_groups(system, compat)
    ante_idx, ante_neg, ante_pow, ante_code = _antecedents(system, compat, first_col, col)
    conn = np.array([r.connection for r in system.rules], dtype=np.intp)
    mamdani, sugeno, per_row = _outputs(system, compat, points)
    cp = Compiled(
        system=system,
        compat=compat,
        points=points,
        groups=groups,
        n_cols=col + 3,
        ante_idx=ante_idx,
        ante_neg=ante_neg,
        ante_pow=ante_pow if np.any(ante_pow != 1.0) else None,
        and_rules=np.flatnonzero(conn == 1),
        or_rules=np.flatnonzero(conn == 2),
        weights=_weights(system, compat),
        mamdani=mamdani,
        sugeno=sugeno,
        per_row=per_row,
        ante_hedge=tuple((int(k), ante_code == k) for k in np.unique(ante_code[ante_code != 0])),
    )
    return replace(cp, fast=plan_for(cp))


def _term_groups(system: FuzzySystem, compat: Compat) -> tuple[tuple[TermGroup, ...], list[int], int]:
    """The input sets grouped by kind, the first membership column of each input, the column count.

    Membership columns: every input term, then identity columns 1, 0, NaN (at the
    returned count and after). Terms are grouped by kind and parameter count
    (discretemf sets differ in their number of points).
    """
    by_kind: dict[tuple[str, int], list[tuple[int, int, tuple[float, ...]]]] = {}
    col = 0
    first_col = []
    for i, var in enumerate(system.inputs):
        first_col.append(col)
        for t in var.terms:
            by_kind.setdefault((t.kind, len(t.params)), []).append((col, i, t.params))
            col += 1
    groups = []
    for (kind, _), items in by_kind.items():
        cols = np.array([c for c, _, _ in items], dtype=np.intp)
        inputs = np.array([i for _, i, _ in items], dtype=np.intp)
        pmat = np.array([p for _, _, p in items], dtype=float).reshape(len(items), -1)
        groups.append(
            TermGroup(mf_function(kind, compat), cols, inputs, tuple(col[:, None] for col in pmat.T))
        )
    return tuple(groups), first_col, col


def _antecedents(
    system: FuzzySystem, compat: Compat, first_col: list[int], col: int
) -> tuple[IndexArray, BoolArray, FloatArray, IndexArray]:
    """(R, n_in) arrays of the clauses: membership column, NOT, Octave's power, fuzzylite's hedge code.

    A don't-care clause reads the identity column of its rule's norm (``col``,
    ``col + 1``, ``col + 2`` hold 1, 0 and NaN).
    """
    one_col, zero_col, nan_col = col, col + 1, col + 2
    n_rules, n_in = len(system.rules), system.n_inputs
    ante_idx = np.zeros((n_rules, n_in), dtype=np.intp)
    ante_neg = np.zeros((n_rules, n_in), dtype=bool)
    ante_pow = np.ones((n_rules, n_in))
    ante_code = np.zeros((n_rules, n_in), dtype=np.intp)
    octave_drastic = compat.name == "octave"
    for r, rule in enumerate(system.rules):
        norm = NORMS[system.and_method if rule.connection == 1 else system.or_method]
        if octave_drastic and norm.octave_reduction is not None:
            pad = nan_col  # Octave's vector form: NaN is a missing operand
        else:
            pad = one_col if norm.identity == 1.0 else zero_col
        for i, idx in enumerate(rule.antecedent):
            whole, hedge, neg = split_index(idx)
            if whole == 0:
                ante_idx[r, i] = pad
                continue
            ante_idx[r, i] = first_col[i] + whole - 1
            ante_neg[r, i] = neg
            if hedge and compat.not_on_degree:
                ante_code[r, i] = hedge_code(idx)
            elif hedge:
                ante_pow[r, i] = hedge
    return ante_idx, ante_neg, ante_pow, ante_code


def _weights(system: FuzzySystem, compat: Compat) -> FloatArray:
    """(R,) the rules' weights, as the mode applies them."""
    rules = system.rules
    weights = np.array([r.weight for r in rules], dtype=float)
    if compat.tolerance > 0.0:
        # fuzzylite cannot load a rule without antecedent (its .fis importer makes it "if then ..."),
        # so it never fires: weight 0 is below its threshold (established with its CLI on the .fis
        # files it exports for chained engines, e.g. mamdani/SimpleDimmerInverse.fis).
        weights = np.where([all(i == 0 for i in r.antecedent) for r in rules], 0.0, weights)
    return weights


def _outputs(
    system: FuzzySystem, compat: Compat, points: int
) -> tuple[tuple[MamdaniOut, ...], tuple[SugenoOut, ...], int]:
    """The compiled outputs (Mamdani or Sugeno) and the elements of the largest temporary per row."""
    n_rules, n_in = len(system.rules), system.n_inputs
    mamdani: list[MamdaniOut] = []
    sugeno: list[SugenoOut] = []
    per_row = max(1, n_rules * n_in)
    for o in range(system.n_outputs):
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
    return tuple(mamdani), tuple(sugeno), per_row


def set_curve(system: FuzzySystem, o: int, idx: float, y: FloatArray, compat: Compat) -> FloatArray:
    """Membership curve (P,) over ``y`` (P,) of the consequent ``idx`` of output ``o``, NOT and hedge applied.

    In fuzzylite's mode a consequent's NOT and hedge act on the degree instead
    (:func:`degree_chains`), so the curve is the set's own.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy.compat import COMPAT_MODES
        >>> s = fuzzypass.load_system("paper")
        >>> set_curve(s, 0, -1, np.array([0.0, 10.0]), COMPAT_MODES["matlab"]).tolist()
        [0.0, 1.0]
    """
    whole, hedge, neg = split_index(idx)
    term = system.outputs[o].terms[whole - 1]
    curve = mf_function(term.kind, compat)(y, term.params)
    if hedge and not compat.not_on_degree:
        curve = curve**hedge
    if neg and not compat.not_on_degree:
        curve = 1.0 - curve
    return np.asarray(curve, dtype=float)


def degree_chains(system: FuzzySystem, compat: Compat, o: int) -> tuple[Chain, ...]:
    """What fuzzylite does to each rule's degree before it reaches output ``o``.

    fuzzylite 6.0 applies a consequent's hedges and NOT to the rule's activation
    degree in place, so they carry over to the outputs after it in the same rule
    (``1, -1 1`` gives ``y1`` 1 - w and ``y2`` 1 - w too; ``1, -1 -1`` gives ``y2``
    1 - (1 - w); ``1, 1.3 -1`` gives ``y2`` 1 - extremely(w)). Established with its
    CLI. Rules with no steps are left out; nothing in other modes.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy.compat import COMPAT_MODES
        >>> from fuzzypass.fuzzy.system import Rule
        >>> s = fuzzypass.load_system("paper")
        >>> one = s.with_(rules=(Rule((1, 0, 0, 0), (-1.3,)),))  # not extremely: hedge, then NOT
        >>> degree_chains(one, COMPAT_MODES["fuzzylite"], 0)
        ((array([0]), ((30, True),)),)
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


def _compile_mamdani_output(system: FuzzySystem, compat: Compat, points: int, o: int) -> MamdaniOut:
    lo, hi = system.outputs[o].range
    y = output_samples(lo, hi, points, compat)
    cons = [rule.consequent[o] for rule in system.rules]
    active = np.array([c != 0 for c in cons], dtype=bool)
    chains = degree_chains(system, compat, o)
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
            curves[g] = set_curve(system, o, key, y, compat)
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
        return MamdaniOut(
            y, True, members, chains, sparse_idx.astype(np.intp), sparse_curve,
            np.zeros((0, points)), active,
        )  # fmt: skip
    rule_curves = np.zeros((n_rules, points))
    for r, c in enumerate(cons):
        if c != 0:
            rule_curves[r] = set_curve(system, o, c, y, compat)
    return MamdaniOut(
        y, False, np.zeros((0, 1), np.intp), chains, np.zeros((points, 0), np.intp),
        np.zeros((points, 0)), rule_curves, active,
    )  # fmt: skip


def _compile_sugeno_output(system: FuzzySystem, compat: Compat, o: int) -> SugenoOut:
    var = system.outputs[o]
    idx, active, neg, hedge = [], [], [], []
    for rule in system.rules:
        whole, h, n = split_index(rule.consequent[o])
        idx.append(max(whole - 1, 0))
        active.append(whole != 0)
        neg.append(n)
        hedge.append(h)
    return SugenoOut(
        tuple(t.kind for t in var.terms),
        tuple(t.params for t in var.terms),
        np.array(idx, dtype=np.intp),
        np.array(active, dtype=bool),
        np.array(neg, dtype=bool),
        np.array(hedge, dtype=float),
        degree_chains(system, compat, o),
        var.range,
    )


#: Compiled forms kept (the least recently used goes first). A compiled form holds its system,
#: so the cache holds at most this many systems alive: a server that compiles every uploaded
#: system does not keep them all.
MAX_COMPILED = 64
#: Rules of all the cached forms' systems together, beyond which the least recently used go
#: (the latest form stays whatever its size). Every rule is an object the garbage collector
#: walks on each full collection: 130,000 of them (64 uploads of 2,000 rules) made the server's
#: full collections take 60-100 ms, during which it answered nothing.
MAX_COMPILED_RULES = 20_000


class _Cache:
    """Compiled systems keyed by identity, the most recently used.

    At most :data:`MAX_COMPILED` of them and :data:`MAX_COMPILED_RULES` rules in all.

    An entry holds its system (through :attr:`Compiled.system`), so an identity in the cache
    cannot be reused by another system while the entry lives.
    """

    def __init__(self, size: int = MAX_COMPILED, rules: int = MAX_COMPILED_RULES) -> None:
        self._lock = threading.Lock()
        self._size = size
        self._max_rules = rules
        self._rules = 0
        self._items: OrderedDict[tuple[int, str, int], Compiled] = OrderedDict()

    def get(self, system: FuzzySystem, compat: Compat, points: int) -> Compiled:
        key = (id(system), compat.name, points)
        with self._lock:
            item = self._items.get(key)
            if item is not None and item.system is system and item.compat is compat:
                self._items.move_to_end(key)
                return item
        built = compile_system(system, compat, points)
        with self._lock:
            old = self._items.pop(key, None)
            if old is not None:
                self._rules -= len(old.system.rules)
            self._items[key] = built
            self._rules += len(system.rules)
            while len(self._items) > 1 and (len(self._items) > self._size or self._rules > self._max_rules):
                _, dropped = self._items.popitem(last=False)
                self._rules -= len(dropped.system.rules)
        return built


_CACHE = _Cache()


def compiled(system: FuzzySystem, compat: str | Compat, points: int | None) -> Compiled:
    """The compiled form of ``system`` in a mode (by name or record), from the cache or built now.

    Args:
        system: The system.
        compat: The mode.
        points: Output samples; the mode's default when ``None``.

    Raises:
        ValueError: An unknown mode, or fewer than 2 points.
        SystemError_: The system cannot be evaluated in the mode.

    Example:
        >>> import fuzzypass
        >>> compiled(fuzzypass.load_system("paper"), "fuzzylite", None).points
        100
    """
    c = resolve_compat(compat)
    p = c.points if points is None else int(points)
    if p < 2:
        raise ValueError(f"points must be at least 2, got {p}")
    return _CACHE.get(system, c, p)
