"""Type reduction of interval type-2 sets: the ends ``[y_l, y_r]`` of an interval weighted average.

Given points ``y`` (ascending along the last axis) with weights known only as
intervals ``[lower, upper]``, the weighted average ``sum(y w) / sum(w)`` over
every choice of ``lower <= w <= upper`` fills an interval. Its left end
``y_l`` takes the upper weights left of a switch point and the lower ones
right of it; its right end ``y_r`` the other way round. MATLAB's type-2
systems offer four algorithms for finding the switch points
(``TypeReductionMethod``), all of which end at the same interval:

* ``karnikmendel``: Karnik and Mendel's iteration, from the average of the
  two weights, moving the switch point to where the current average falls,
  until it stays;
* ``ekm``: the enhanced iteration, started at the switch points
  ``round(N / 2.4)`` (left) and ``round(N / 1.7)`` (right) instead;
* ``iasc`` and ``eiasc``: incremental searches over the switch point (from
  one end, or from both), which stop where the average stops improving.

Here every row of a batch is reduced at once. The two iterations run on all
rows together, with prefix sums giving each candidate average in one step,
until no row's switch point changes (at most ``N + 1`` rounds: the switch
point moves monotonically). The searches take the best switch point of each
row directly from the same prefix sums: the average as a function of the
switch point falls while the point is left of the average and rises after it,
so where an incremental search stops is its minimum (or maximum).

Example:
    >>> import numpy as np
    >>> y = np.array([[0.0, 1.0, 2.0, 3.0]])
    >>> upper = np.array([[0.5, 1.0, 1.0, 0.5]])
    >>> yl, yr = reduce_interval(y, upper / 2, upper, "karnikmendel")
    >>> print(yl[0] * 9, yr[0] * 9)  # 11/9 and 16/9
    11.0 16.0
"""

from __future__ import annotations

import numpy as np

from fuzzypass.util import FloatArray, IndexArray

__all__ = ["TYPE_REDUCTIONS", "interval_ends", "reduce_interval", "switch_averages"]

TYPE_REDUCTIONS: tuple[str, ...] = ("karnikmendel", "ekm", "iasc", "eiasc")
"""MATLAB's ``TypeReductionMethod`` names, in its documentation's order."""


def switch_averages(y: FloatArray, first: FloatArray, second: FloatArray) -> FloatArray:
    """(..., N + 1) the average with weights ``first`` on the ``k`` leftmost points, ``second`` on the rest.

    Column ``k`` (0 to N) is ``(sum_{i<k} y_i f_i + sum_{i>=k} y_i s_i) / (sum_{i<k} f_i + sum_{i>=k} s_i)``;
    a column whose weights are all zero is NaN.

    Args:
        y: (..., N) points.
        first: (..., N) weights of the leftmost points.
        second: (..., N) weights of the others.

    Example:
        >>> switch_averages(np.array([0.0, 2.0]), np.array([1.0, 1.0]), np.array([0.0, 1.0]))
        array([2., 1., 1.])
    """
    shape = (*y.shape[:-1], 1)
    zero = np.zeros(shape)
    f_num = np.concatenate([zero, np.cumsum(y * first, axis=-1)], axis=-1)
    f_den = np.concatenate([zero, np.cumsum(first, axis=-1)], axis=-1)
    s_num = np.concatenate([np.cumsum((y * second)[..., ::-1], axis=-1)[..., ::-1], zero], axis=-1)
    s_den = np.concatenate([np.cumsum(second[..., ::-1], axis=-1)[..., ::-1], zero], axis=-1)
    den = f_den + s_den
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0.0, (f_num + s_num) / np.where(den > 0.0, den, 1.0), np.nan)


def interval_ends(
    y: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    work: tuple[FloatArray, FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray]:
    """``(y_l, y_r)`` (n,) of columns of weights: the extremes over every switch point, from two prefix sums.

    The fast path's type reduction (samples down the first axis, rows across). With
    ``d = upper - lower`` and the all-lower sums ``L = sum(lower)``, ``Ly = sum(y lower)``,
    the average with upper weights on the ``k`` leftmost points is
    ``(Ly + sum_{i<k} y_i d_i) / (L + sum_{i<k} d_i)`` and with upper weights from point
    ``k`` on ``(Ly + sum_{i>=k} y_i d_i) / (L + sum_{i>=k} d_i)``: every sum adds
    non-negative weights, so no difference of large sums is taken. ``y_l`` is the
    smallest of the first, ``y_r`` the largest of the second; all four methods of
    :func:`reduce_interval` end at these (their iterations and searches stop at the
    extremes), NaN where every weight is 0. Points of zero weight in both bounds change
    nothing, so a caller may leave them out.

    Args:
        y: (N, 1) points, ascending.
        lower: (N, n) lower weight bounds, ``0 <= lower``.
        upper: (N, n) upper weight bounds, ``lower <= upper``.
        work: Scratch: the first a flat array of at least ``6 N n`` floats (``None``: new ones).

    Example:
        >>> y = np.array([[0.0], [1.0], [2.0], [3.0]])
        >>> upper = np.array([[0.5], [1.0], [1.0], [0.5]])
        >>> yl, yr = interval_ends(y, upper / 2, upper)
        >>> print(round(yl[0] * 9, 12), round(yr[0] * 9, 12))
        11.0 16.0
    """
    w, n = upper.shape
    # (N, 6, n): d and y d, both upside down (their prefix sums are the suffix sums), lower and
    # y lower, then running sums down the points; the all-lower sums are the last running sums
    # of the last two. Every sum runs in point order, one point after the other, so the points
    # of zero weight before a row's first weight or after its last change no bit: a row gets the
    # same ends in any window that holds its weights (a plan of one scene, of many and on
    # workers batch rows differently). One step per point, each over every row: far faster than
    # numpy's accumulate along the first axis or log2(N) doubling passes over the whole array.
    if work is None:
        work = (np.empty(6 * w * n), np.empty(0))
    sums = work[0][: 6 * w * n].reshape(w, 6, n)
    np.subtract(upper, lower, out=sums[:, 0])
    np.multiply(sums[:, 0], y, out=sums[:, 1])
    sums[:, 2:4] = sums[::-1, :2]
    sums[:, 4] = lower
    np.multiply(lower, y, out=sums[:, 5])
    for k in range(1, w):
        np.add(sums[k], sums[k - 1], out=sums[k])
    base = sums[-1, 4], sums[-1, 5]  # the all-lower sums
    with np.errstate(invalid="ignore", divide="ignore"):
        # (N, 2, n): upper weights left of k, right of k
        averages = (sums[:, 1:4:2] + base[1]) / (sums[:, 0:4:2] + base[0])
        every_lower = base[1] / base[0]  # the left end's k = 0, the right end's k = N
    y_l = np.fmin(np.fmin.reduce(averages[:, 0], axis=0), every_lower)
    y_r = np.fmax(np.fmax.reduce(averages[:, 1], axis=0), every_lower)
    return y_l, y_r


def _iterate(y: FloatArray, averages: FloatArray, start: IndexArray) -> FloatArray:
    """Karnik-Mendel's switch-point iteration on every row at once, from the switch points ``start``.

    A row settles when its switch point stays, or when the next one would weight nothing.
    """
    n = y.shape[-1]
    k = start
    c = np.take_along_axis(averages, k[:, None], axis=1)[:, 0]
    for _ in range(n + 2):  # the switch point moves one way: N + 1 rounds at most
        # the new switch point: the number of points at or left of the current average
        k_new = np.where(np.isnan(c), k, np.count_nonzero(y <= c[:, None], axis=1))
        c_new = np.take_along_axis(averages, k_new[:, None], axis=1)[:, 0]
        settled = (k_new == k) | np.isnan(c_new)
        c = np.where(np.isnan(c_new), c, c_new)
        if settled.all():
            break
        k = np.where(settled, k, k_new)
    return c


def reduce_interval(
    y: FloatArray, lower: FloatArray, upper: FloatArray, method: str = "karnikmendel"
) -> tuple[FloatArray, FloatArray]:
    """The interval ``[y_l, y_r]`` of weighted averages of each row.

    Args:
        y: (n, N) points, ascending along each row (a shared grid may be (N,)).
        lower: (n, N) lower weight bounds, ``0 <= lower``.
        upper: (n, N) upper weight bounds, ``lower <= upper``.
        method: One of :data:`TYPE_REDUCTIONS`.

    Returns:
        ``(y_l, y_r)``, each (n,); NaN for a row whose upper weights are all zero.

    Raises:
        ValueError: ``method`` is not one of :data:`TYPE_REDUCTIONS`.

    Example:
        >>> y = np.array([1.0, 2.0, 3.0])
        >>> yl, yr = reduce_interval(y, np.array([[0.0, 0.0, 0.0]]), np.array([[1.0, 1.0, 1.0]]), "eiasc")
        >>> yl.tolist(), yr.tolist()
        ([1.0], [3.0])
    """
    if method not in TYPE_REDUCTIONS:
        raise ValueError(f"unknown type reduction {method!r} (expected one of {', '.join(TYPE_REDUCTIONS)})")
    lower = np.asarray(lower, dtype=np.float64)
    upper = np.asarray(upper, dtype=np.float64)
    y = np.broadcast_to(np.asarray(y, dtype=np.float64), upper.shape)
    left = switch_averages(y, upper, lower)  # upper weights on the left: the smallest average
    right = switch_averages(y, lower, upper)  # upper weights on the right: the largest
    dead = np.asarray(~np.any(upper > 0.0, axis=-1), dtype=bool)
    if method in ("iasc", "eiasc"):
        with np.errstate(invalid="ignore"):
            yl = np.nanmin(np.where(dead[:, None], 0.0, left), axis=-1)
            yr = np.nanmax(np.where(dead[:, None], 0.0, right), axis=-1)
    else:
        n, points = upper.shape
        mid = np.sum(y * (lower + upper), axis=-1)
        den = np.sum(lower + upper, axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            mid = mid / np.where(den > 0.0, den, 1.0)
        if method == "karnikmendel":  # started from the average of the two weights
            start = np.clip(np.count_nonzero(y <= mid[:, None], axis=1), 0, points)
            start_l = start_r = start
        else:  # EKM's starting switch points
            start_l = np.full(n, min(points, max(0, round(points / 2.4))), dtype=np.intp)
            start_r = np.full(n, min(points, max(0, round(points / 1.7))), dtype=np.intp)
        yl = _iterate(y, left, start_l)
        yr = _iterate(y, right, start_r)
        # a start that weights nothing (EKM's, when the weights are all on one side), or every
        # point weighted at one place: the best switch point directly
        with np.errstate(invalid="ignore"):
            stuck = np.isnan(yl) | np.isnan(yr)
            if stuck.any():
                yl = np.where(np.isnan(yl), np.nanmin(np.where(dead[:, None], 0.0, left), axis=-1), yl)
                yr = np.where(np.isnan(yr), np.nanmax(np.where(dead[:, None], 0.0, right), axis=-1), yr)
    return np.where(dead, np.nan, yl), np.where(dead, np.nan, yr)
