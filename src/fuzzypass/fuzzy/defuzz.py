"""Defuzzification of aggregated Mamdani curves, as each mode does it.

:func:`defuzz` turns aggregated curves (n, P) sampled at ``y`` (P,) into crisp
values (n,) with the system's ``DefuzzMethod``: centroid (a plain sum or
Octave's trapezoid rule), bisector (MATLAB's, Octave's sample index, fuzzylite's
merge of two areas), and the maxima (exact maxima, MATLAB's ``|y|`` choice, or
fuzzylite's sequential scans with its tolerance). Sums over samples run strictly
in sample order (:func:`rowsum`), so a row gives the same bits alone or in a
batch.

Example:
    >>> import numpy as np
    >>> import fuzzypass
    >>> from fuzzypass.fuzzy.compiler import compiled
    >>> cp = compiled(fuzzypass.load_system("paper"), "matlab", 5)
    >>> y = np.linspace(0.0, 20.0, 5)
    >>> defuzz(cp, y, np.array([[0.0, 1.0, 1.0, 0.0, 0.0]])).tolist()
    [7.5]
"""

from __future__ import annotations

import math

import numpy as np

from fuzzypass.fuzzy.compat import FL_EPS, Compat
from fuzzypass.fuzzy.compiled_form import Compiled
from fuzzypass.util import FloatArray, IndexArray

__all__ = ["HUGE", "bisector", "defuzz", "fuzzylite_mom", "fuzzylite_scan", "rowsum", "trapz"]

#: Output samples beyond this magnitude are scaled before defuzzifying (sums of them may overflow).
HUGE = 2.0**500


def defuzz(cp: Compiled, y: FloatArray, agg: FloatArray) -> FloatArray:
    """Crisp values (n,) of aggregated curves (n, P) sampled at ``y`` (P,).

    Over a huge range ([0, 1e308]) the samples are divided by a power of two
    first and the result multiplied back: both are exact, so the result is the
    same bits as without scaling wherever no sum overflows.
    """
    big = max(abs(float(y[0])), abs(float(y[-1])))
    octave_index = cp.compat.octave_bisector and cp.system.defuzz_method == "bisector"
    if big > HUGE and not octave_index and np.isfinite(big):
        scale = math.ldexp(1.0, math.frexp(big)[1] - 1)  # |y| / scale < 2
        return np.asarray(_defuzz_unscaled(cp, y / scale, agg) * scale, dtype=np.float64)
    return _defuzz_unscaled(cp, y, agg)


def _defuzz_unscaled(cp: Compiled, y: FloatArray, agg: FloatArray) -> FloatArray:
    method = cp.system.defuzz_method
    c = cp.compat
    with np.errstate(divide="ignore", invalid="ignore"):
        if method == "centroid":
            if c.trapezoid:
                return np.asarray(trapz(agg * y, y) / trapz(agg, y))
            return rowsum(agg * y) / rowsum(agg)
        if method == "bisector":
            return bisector(c, y, agg)
    if c.plateau_mom:
        # fuzzylite's sequential scans with its tolerance, step by step (established with its
        # CLI, including sets that peak below 1e-5 where the running value drifts along a slope).
        if method == "mom":
            return fuzzylite_mom(y, agg)
        return np.asarray(y[fuzzylite_scan(method, agg)], dtype=np.float64)
    peak = agg.max(axis=1, keepdims=True)
    # Octave (established): exact equality with the maximum; som / lom are the true
    # smallest / largest such sample, mom their mean, so an all-zero set gives the first
    # sample, the last, and the middle of the range. MATLAB picks som / lom by |y|.
    at_max = agg == peak
    if method == "mom":
        return rowsum(at_max * y) / rowsum(at_max.astype(float))
    if c.abs_som_lom:
        mag = np.where(at_max, np.abs(y), np.inf if method == "som" else -np.inf)
        pick = np.argmin(mag, axis=1) if method == "som" else np.argmax(mag, axis=1)
        return np.asarray(y[pick], dtype=np.float64)
    if method == "som":
        return np.asarray(y[np.argmax(at_max, axis=1)], dtype=np.float64)
    return np.asarray(y[agg.shape[1] - 1 - np.argmax(at_max[:, ::-1], axis=1)], dtype=np.float64)


def fuzzylite_scan(method: str, agg: FloatArray) -> IndexArray:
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
        >>> fuzzylite_scan("som", agg).tolist(), fuzzylite_scan("lom", agg).tolist()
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
            np.greater_equal(d, FL_EPS, out=move)
        else:
            np.greater(d, -FL_EPS, out=move)
        np.copyto(pick, i, where=move)
        np.copyto(ymax, v, where=move)
    return pick


def fuzzylite_mom(y: FloatArray, agg: FloatArray) -> FloatArray:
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
        >>> fuzzylite_mom(y, agg).tolist()  # row 2: 0..2 is one "plateau", 3 starts another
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
        np.greater_equal(d, FL_EPS, out=up)
        np.greater(d, -FL_EPS, out=extend)  # up or equal: the plateau goes on (if open)
        np.logical_and(extend, open_, out=open_)
        np.logical_or(open_, up, out=open_)
        np.copyto(lo, i, where=up)
        np.copyto(hi, i, where=open_)
        np.copyto(ymax, v, where=up)
    return np.asarray((y[lo] + y[hi]) / 2.0, dtype=np.float64)


def rowsum(f: FloatArray) -> FloatArray:
    """Sum along the last axis of (n, P), strictly in sample order.

    Reducing the outer axis of a C-contiguous (P, n) array with n >= 2 adds
    whole rows in order, so a row gives the same bits alone or in a batch
    (``@`` and a reduction along a contiguous axis regroup the additions).
    """
    t = np.ascontiguousarray(f.T)
    if t.shape[1] == 1:
        return np.asarray(np.repeat(t, 2, axis=1).sum(axis=0)[:1])
    return np.asarray(t.sum(axis=0))


def trapz(f: FloatArray, y: FloatArray) -> FloatArray:
    """Trapezoid rule along the last axis of ``f`` (n, P) over samples ``y`` (P,)."""
    return rowsum((f[:, 1:] + f[:, :-1]) / 2.0 * np.diff(y))


def bisector(c: Compat, y: FloatArray, agg: FloatArray) -> FloatArray:
    """The ``bisector`` (n,) of each row of ``agg`` (n, P) sampled at ``y`` (P,), as ``c`` computes it.

    MATLAB: the first sample where the running sum reaches half the total.
    Octave: its sample index (1-based, as a float). fuzzylite: its merge of the
    left and right areas with its tolerance, weighing the two frontier points.

    Example:
        >>> from fuzzypass.fuzzy.compat import COMPAT_MODES
        >>> agg = np.array([[0.0, 1.0, 1.0, 1.0, 0.0]])
        >>> y = np.linspace(0.0, 4.0, 5)
        >>> [bisector(COMPAT_MODES[mode], y, agg).tolist() for mode in ("matlab", "octave")]
        [[2.0], [3.0]]
    """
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
        half = trapz(agg, y) / 2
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
        less = ((left_cum[:, :, None] - right_cum[:, None, :]) >= FL_EPS).sum(axis=2)  # (n, p+1)
        rank = np.arange(p + 1) + less
        k = (rank[:, :p] < p).sum(axis=1)
        left_area = left_cum[np.arange(n), k]
        right_area = right_cum[np.arange(n), p - k]
        x_left = np.where(k > 0, y[np.maximum(k - 1, 0)], y[0] - (y[1] - y[0]) / 2)
        x_right = np.where(k < p, y[np.minimum(k, p - 1)], y[-1] + (y[1] - y[0]) / 2)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.asarray((left_area * x_right + right_area * x_left) / (left_area + right_area))
    total = rowsum(agg)[:, None]
    k = np.argmax(np.cumsum(agg, axis=1) >= total / 2, axis=1)
    return np.asarray(y[k], dtype=np.float64)
