"""Pooling many noisy measurements of one parameter: a robust random-effects mean with its interval.

Every parameter the estimation measures is measured many times (once per kick,
per run of a robot, per reaction), each with its own standard error.
:func:`combine` pools them: measurements far from the median (beyond
``outlier`` robust scales) are left out, the rest are averaged with the
DerSimonian-Laird random-effects weights (so a real spread between kicks,
beyond what their own errors explain, widens the interval instead of being
ignored), and the interval is the Hartung-Knapp one: the weighted spread of the
measurements about the mean, with Student's t quantile for ``n - 1`` degrees
of freedom, and never narrower than the weights alone say. One measurement gives
its own error with the normal quantile. :func:`t_quantile` is Student's t
quantile without scipy.

Example:
    >>> c = combine([0.30, 0.31, 0.29, 0.30, 0.95], [0.01, 0.01, 0.01, 0.01, 0.01])
    >>> round(c.value, 3), c.n, c.left_out, [round(x, 3) for x in c.interval]
    (0.3, 4, 1, [0.284, 0.316])
    >>> round(t_quantile(0.975, 9), 3), round(t_quantile(0.975, 1), 3)
    (2.262, 12.706)
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["LEVEL", "Combined", "combine", "normal_quantile", "t_quantile"]

LEVEL = 0.95
"""The level of every interval."""


def normal_quantile(p: float) -> float:
    """The standard normal quantile of ``p`` in (0, 1) (Acklam's rational approximation, |error| < 1.2e-9).

    Example:
        >>> round(normal_quantile(0.975), 6), normal_quantile(0.5)
        (1.959964, 0.0)
    """
    if not 0.0 < p < 1.0:
        raise ValueError(f"p: {p} is not in (0, 1)")
    a = (-3.969683028665376e01, 2.209460984245205e02, -2.759285104469687e02, 1.383577518672690e02,
         -3.066479806614716e01, 2.506628277459239e00)  # fmt: skip
    b = (-5.447609879822406e01, 1.615858368580409e02, -1.556989798598866e02, 6.680131188771972e01,
         -1.328068155288572e01)  # fmt: skip
    c = (-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e00, -2.549732539343734e00,
         4.374664141464968e00, 2.938163982698783e00)  # fmt: skip
    d = (7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e00, 3.754408661907416e00)
    if p == 0.5:
        return 0.0
    low = 0.02425
    if p < low or p > 1.0 - low:
        q = math.sqrt(-2.0 * math.log(p if p < low else 1.0 - p))
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / (
            (((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0
        )
        return x if p < low else -x
    q = p - 0.5
    r = q * q
    return (
        (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5])
        * q
        / (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0)
    )


def _t_within(t: float, df: int) -> float:
    """``P(|T| < t)`` for Student's t with ``df`` degrees of freedom, ``t >= 0`` (the finite series)."""
    theta = math.atan(t / math.sqrt(df))
    c2, sin, cos = math.cos(theta) ** 2, math.sin(theta), math.cos(theta)
    if df % 2 == 1:
        term, total = 1.0, 1.0 if df > 1 else 0.0
        for j in range(1, (df - 1) // 2):
            term *= c2 * (2 * j) / (2 * j + 1)
            total += term
        return 2.0 / math.pi * (theta + (sin * cos * total if df > 1 else 0.0))
    term, total = 1.0, 1.0
    for j in range(1, df // 2):
        term *= c2 * (2 * j - 1) / (2 * j)
        total += term
    return sin * total


def t_quantile(p: float, df: int) -> float:
    """Student's t quantile of ``p`` in (0, 1) for ``df >= 1`` degrees of freedom.

    Up to 200 degrees of freedom the exact distribution (its finite series) is
    inverted by bisection; beyond, the Cornish-Fisher expansion of the normal
    quantile in ``1 / df`` (error below 1e-9 there).

    Example:
        >>> [round(t_quantile(0.975, n), 3) for n in (1, 2, 3, 5, 30, 1000)]
        [12.706, 4.303, 3.182, 2.571, 2.042, 1.962]
    """
    if df < 1:
        raise ValueError(f"df: {df} must be >= 1")
    if not 0.0 < p < 1.0:
        raise ValueError(f"p: {p} is not in (0, 1)")
    if p < 0.5:
        return -t_quantile(1.0 - p, df)
    if df > 200:
        z = normal_quantile(p)
        n = float(df)
        z2 = z * z
        g1 = (z2 + 1.0) * z / 4.0
        g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0
        g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0
        return z + g1 / n + g2 / n**2 + g3 / n**3
    want = 2.0 * p - 1.0
    lo, hi = 0.0, 1.0
    while _t_within(hi, df) < want:
        hi *= 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if _t_within(mid, df) < want:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12 * max(hi, 1.0):
            break
    return 0.5 * (lo + hi)


@dataclasses.dataclass(frozen=True)
class Combined:
    """Many measurements of one parameter, pooled (:func:`combine`).

    Attributes:
        value: The pooled value.
        se: Its standard error.
        interval: ``(low, high)`` at :data:`LEVEL`.
        n: Measurements used.
        left_out: Measurements left out as outliers.
        spread: The random-effects spread between measurements (``tau``), same unit as ``value``.
    """

    value: float
    se: float
    interval: tuple[float, float]
    n: int
    left_out: int
    spread: float


def combine(
    values: ArrayLike, se: ArrayLike, *, floor: float = 0.0, outlier: float = 5.0, level: float = LEVEL
) -> Combined | None:
    """Pool measurements ``values (n,)`` with standard errors ``se (n,)``; ``None`` when none is finite.

    Args:
        values: The measurements.
        se: Their standard errors (``>= 0``; NaN or inf leave a measurement out).
        floor: Added to every error in quadrature (a least error per measurement, same unit).
        outlier: Measurements farther than this many robust scales from the median are left out
            (with 4 or more): the scale is 1.4826 MAD and the measurement's own error in quadrature.
        level: The interval's level.

    Returns:
        The pooled value, its error and interval (:class:`Combined`).
    """
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    s = np.asarray(se, dtype=np.float64).reshape(-1)
    ok = np.isfinite(v) & np.isfinite(s)
    v, s = v[ok], np.sqrt(s[ok] ** 2 + floor * floor)
    if v.size == 0:
        return None
    s = np.maximum(s, 1e-12 * np.maximum(np.abs(v), 1.0))
    left_out = 0
    if v.size >= 4:
        med = float(np.median(v))
        scale = 1.4826 * float(np.median(np.abs(v - med)))
        keep = np.abs(v - med) <= outlier * np.sqrt(scale * scale + s * s)
        left_out = int(v.size - np.count_nonzero(keep))
        v, s = v[keep], s[keep]
    n = int(v.size)
    w = 1.0 / (s * s)
    mean_fixed = float(np.sum(w * v) / np.sum(w))
    tau2 = 0.0
    if n >= 2:
        q = float(np.sum(w * (v - mean_fixed) ** 2))
        denom = float(np.sum(w) - np.sum(w * w) / np.sum(w))
        tau2 = max(0.0, (q - (n - 1)) / denom) if denom > 0 else 0.0
    ws = 1.0 / (s * s + tau2)
    mean = float(np.sum(ws * v) / np.sum(ws))
    var = 1.0 / float(np.sum(ws))
    if n >= 2:
        hk = float(np.sum(ws * (v - mean) ** 2)) / ((n - 1) * float(np.sum(ws)))
        var = max(var, hk)
        q_level = t_quantile(0.5 + level / 2.0, n - 1)
    else:
        q_level = normal_quantile(0.5 + level / 2.0)
    se_mean = math.sqrt(var)
    half = q_level * se_mean
    return Combined(mean, se_mean, (mean - half, mean + half), n, left_out, math.sqrt(tau2))
