"""The general evaluation path: memberships, firing strengths, consequent degrees, Mamdani aggregation.

Every system, in every mode and with every norm, can go this way (the fast form
of :mod:`fuzzypass.fuzzy.kernels` is an exact shortcut for the common
structure). Internally the row axis is last: (..., n) arrays keep every
operation on contiguous runs of n values, which is what makes a few hundred
rows fast.

Example:
    >>> import numpy as np
    >>> import fuzzypass
    >>> from fuzzypass.fuzzy.compiler import compiled
    >>> cp = compiled(fuzzypass.load_system("paper"), "matlab", None)
    >>> _, w = firing(cp, memberships(cp, np.array([[11.0, 3.0, 2.0, 3.0]])))
    >>> np.flatnonzero(w[:, 0]).tolist(), aggregate_mamdani(cp, cp.mamdani[0], w).shape
    ([2, 11], (1, 101))
"""

from __future__ import annotations

import numpy as np

from fuzzypass.fuzzy.compat import Compat
from fuzzypass.fuzzy.compiled_form import Chain, Compiled, MamdaniOut
from fuzzypass.fuzzy.hedges import fuzzylite_hedge
from fuzzypass.fuzzy.norms import NORMS, binary_norm, reduce_norm
from fuzzypass.util import FloatArray

__all__ = ["aggregate_mamdani", "consequent_degrees", "firing", "memberships"]


def memberships(cp: Compiled, x: FloatArray) -> FloatArray:
    """(n_cols, n) degrees of every input term, then the identity rows 1, 0, NaN."""
    xt = x.T
    m = np.empty((cp.n_cols, x.shape[0]))
    for g in cp.groups:
        m[g.cols] = g.function(xt[g.inputs], g.params)
    m[-3] = 1.0
    m[-2] = 0.0
    m[-1] = np.nan
    return m


def firing(cp: Compiled, m: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Antecedent degrees (R, n_in, n) and firing strengths (R, n), weights applied."""
    a = m[cp.ante_idx]
    if cp.ante_pow is not None:
        a = a ** cp.ante_pow[:, :, None]
    for code, mask in cp.ante_hedge:
        a = np.where(mask[:, :, None], fuzzylite_hedge(code, a), a)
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


def consequent_degrees(c: Compat, chains: tuple[Chain, ...], w: FloatArray) -> FloatArray:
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
                d = fuzzylite_hedge(code, d)
            if neg:
                d = 1.0 - d
        w[rules] = d
    if trig is not None:
        w = np.where(trig, w, 0.0)
    return w


def aggregate_mamdani(cp: Compiled, out: MamdaniOut, w: FloatArray) -> FloatArray:
    """Aggregated output curves (n, P) from firing strengths (R, n)."""
    system = cp.system
    w = consequent_degrees(cp.compat, out.chains, w)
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
