"""Sugeno and Tsukamoto outputs: the weighted average (or sum) of the rules' output values.

:func:`sugeno` takes the firing strengths of a chunk of rows and gives each
output's crisp value and total weight, in the mode's conventions: Octave's hedge
powers and its merge of rules with the same value, fuzzylite's NOT and hedges on
the degree, and fuzzylite's Tsukamoto values (each rule's term inverted at its
degree, :mod:`fuzzypass.fuzzy.tsukamoto`).

Example:
    >>> import numpy as np
    >>> from fuzzypass.fuzzy.compiler import compiled
    >>> from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
    >>> x = Variable("x", (0.0, 1.0), (Term("low", "trimf", (-1.0, 0.0, 1.0)),
    ...                                 Term("high", "trimf", (0.0, 1.0, 2.0))))
    >>> y = Variable("y", (0.0, 10.0), (Term("a", "constant", (2.0,)), Term("b", "constant", (8.0,))))
    >>> rules = (Rule((1,), (1,)), Rule((2,), (2,)))
    >>> s = FuzzySystem("s", "sugeno", (x,), (y,), rules, defuzz_method="wtaver")
    >>> cp = compiled(s, "matlab", None)
    >>> value, total = sugeno(cp, cp.sugeno[0], np.array([[0.25]]), np.array([[0.75, 0.25]]))
    >>> value.tolist(), total.tolist()
    ([3.5], [1.0])
"""

from __future__ import annotations

import numpy as np

from fuzzypass.fuzzy.compiled_form import Compiled, SugenoOut
from fuzzypass.fuzzy.defuzz import HUGE, rowsum
from fuzzypass.fuzzy.general import consequent_degrees
from fuzzypass.fuzzy.membership import MEMBERSHIP_KINDS
from fuzzypass.fuzzy.norms import identity, reduce_norm
from fuzzypass.fuzzy.tsukamoto import inverse as tsukamoto_inverse
from fuzzypass.util import FloatArray

__all__ = ["sugeno"]


def sugeno(cp: Compiled, out: SugenoOut, x: FloatArray, w: FloatArray) -> tuple[FloatArray, FloatArray]:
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
        h = consequent_degrees(c, out.chains, h.T).T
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
    total = rowsum(h)
    fired = h != 0.0
    # Rows whose outputs are huge (1e308) are divided by a power of two first (exact), so the
    # weighted sum does not overflow where the average does not.
    peak = np.where(fired, np.abs(z), 0.0).max(axis=1, initial=0.0)
    huge = (peak > HUGE) & np.isfinite(peak)
    scale = np.where(huge, np.ldexp(1.0, np.frexp(peak)[1] - 1), 1.0) if huge.any() else None
    if scale is not None:
        z = z / scale[:, None]
    # A rule that did not fire adds nothing, even where its output is not finite (0 * inf).
    num = rowsum(np.where(fired, h * z, 0.0))
    if system.defuzz_method != "wtsum":
        with np.errstate(divide="ignore", invalid="ignore"):
            num = num / total
    return (num if scale is None else num * scale), total


def _tsukamoto_values(out: SugenoOut, h: FloatArray) -> FloatArray:
    """(n, R) fuzzylite's Tsukamoto output value of each rule: its term's inverse at its degree ``h``."""
    z = np.zeros_like(h)
    for k, (kind, params) in enumerate(zip(out.term_kinds, out.term_params, strict=True)):
        rules = np.flatnonzero(out.active & (out.idx == k))  # the loop is over terms, not rows
        if rules.size:
            z[:, rules] = tsukamoto_inverse(kind, params, h[:, rules], *out.range)
    return z


def _sugeno_values(kind: str, params: tuple[float, ...], x: FloatArray) -> FloatArray:
    """(n,) values of a Sugeno output set on input rows ``x`` (n, n_inputs)."""
    spec = MEMBERSHIP_KINDS[kind]
    # linear reads whole rows; constant ignores its points and needs one per row
    return spec.function(x if spec.on_rows else x[:, 0], params)
