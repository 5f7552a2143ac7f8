"""The ball's straight two-phase model measured from kicks: ``acc_slide``, ``acc_roll`` and ``k_switch``.

Every kick is the ball decelerating on this carpet. From the ball's detections
(every camera's, each at its own capture time) and the robots' positions:

1. **The track and the segments** (:mod:`.segments`): the ball merged over
   cameras, each kick (a jump in speed next to a robot) and the free-rolling
   stretch after it, up to a touch, the field's edge, a stop or a hole, with the
   kick point where the ball lay still.
2. **The fit** (:func:`fit_segment`). The segment's points are projected on
   their principal direction; along it the distance from the kick point is, for a
   switch time ``tau_s`` after the first point, ``c0 + c1 tau + acc_slide f1 +
   acc_roll f2`` (``f1``, ``f2`` the two phases' integrals with continuous speed):
   linear for a given ``tau_s``, so every candidate ``tau_s`` of a grid is
   solved at once (batched normal equations), the best refined on a finer grid
   and a parabola. The kick time is where the fitted path reaches the kick point,
   the kick speed the fitted speed there, and ``k_switch`` the switch speed over
   it. A segment that ends before the switch measures ``acc_slide`` only; one
   whose points after a deflection stray (residuals beyond 6 robust sigmas, twice
   running) is cut there and fitted again.
3. **Pooling** (:func:`ball_parameters`). Segments that fit badly (residual RMS
   beyond 2.5 times the median segment's plus 0.5 mm), that the cameras saw
   disagree on, or whose parameters are impossible (a chip: its ground
   projection barely slows in the air, then bounces) are left out with their
   reason. Each parameter is the random-effects mean of the kicks that measure
   it (:func:`fuzzypass.estimation.stats.combine`), with its interval; ``k_switch``
   needs a kick from rest (its kick point).

Signs are the league's: decelerations are negative. Everything is vectorised
over samples; only the few segments are looped over.

Example:
    >>> from fuzzypass.physics import BallModel
    >>> true = BallModel(-3.2, -0.3, 0.66)
    >>> t = np.arange(1, 150) / 60.0                       # a kick at t = 0 from (0, 0) along x
    >>> s = true.distance(4.0, t - 0.004)
    >>> fit = fit_segment(t, np.stack([s, 0.5 * s], 1) / np.hypot(1, 0.5), np.zeros(2), True)
    >>> round(fit.acc_slide, 3), round(fit.acc_roll, 3), round(fit.k_switch, 3), round(fit.t0, 4)
    (-3.2, -0.3, 0.66, 0.004)
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from fuzzypass.estimation.stats import Combined, combine
from fuzzypass.util import FloatArray

__all__ = ["BALL_KEYS", "BallParameters", "KickFit", "ball_parameters", "fit_segment"]

BALL_KEYS = ("ball.acc_slide", "ball.acc_roll", "ball.k_switch")
"""The parameters measured here, by the keys of ``--physics-param``."""

#: Broad bounds of a real ball: a fit outside them is not a rolling ball (a chip, a touch).
_BOUNDS = {"acc_slide": (-15.0, -0.5), "acc_roll": (-3.0, -0.02), "k_switch": (0.3, 0.97)}


@dataclasses.dataclass(frozen=True)
class KickFit:
    """The two-phase model fitted to one kick's segment (:func:`fit_segment`); NaN where not measured.

    Attributes:
        t0: The kick time, s (NaN without a still kick point).
        v0: The kick speed, m/s (NaN likewise).
        acc_slide: Deceleration while sliding, m/s^2 (negative).
        acc_roll: Deceleration while rolling, m/s^2 (NaN when the segment ends sliding).
        k_switch: Switch speed over kick speed (NaN without both phases and a kick point).
        se: Standard errors of ``acc_slide``, ``acc_roll``, ``k_switch``.
        n: Points fitted.
        duration: Their time span, s.
        rms: The fit's residual RMS (2-D), m.
        phases: ``"both"``, ``"slide"`` (ends before the switch) or ``"roll"`` (starts after it).
        trimmed: Whether points after a deflection were cut off.
        t_first: The first point's time, s.
    """

    t0: float
    v0: float
    acc_slide: float
    acc_roll: float
    k_switch: float
    se: tuple[float, float, float]
    n: int
    duration: float
    rms: float
    phases: str
    trimmed: bool
    t_first: float


def _design(tau: FloatArray, ts: FloatArray) -> FloatArray:
    """The two-phase design matrices ``(G, n, 4)`` (``1, tau, f1, f2``) for switch times ``ts (G,)``."""
    g = ts[:, None]
    tt = tau[None, :]
    after = tt > g
    f1 = np.where(after, g * tt - 0.5 * g * g, 0.5 * tt * tt)
    d = tt - g
    f2 = np.where(after, 0.5 * d * d, 0.0)
    ones = np.ones_like(f1)
    out: FloatArray = np.stack([ones, np.broadcast_to(tt, f1.shape), f1, f2], axis=-1)
    return out


def _solve(x: FloatArray, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Batched least squares ``x (G, n, p) beta = s (n,)``: ``beta (G, p)``, SSE ``(G,)``, ``(x'x)^-1``."""
    xt = x.transpose(0, 2, 1)
    xtx = xt @ x
    xts = xt @ s
    scale = np.sqrt(np.maximum(np.diagonal(xtx, axis1=1, axis2=2), 1e-300))
    outer = scale[:, :, None] * scale[:, None, :]
    inv = np.linalg.inv(xtx / outer) / outer
    beta = (inv @ xts[:, :, None])[:, :, 0]
    r = s[None, :] - (x @ beta[:, :, None])[:, :, 0]
    return beta, np.sum(r * r, axis=1), inv


def _kick_time(c0: float, c1: float, a1: float) -> float:
    """The ``tau <= 0`` at which the sliding parabola ``c0 + c1 tau + a1 tau^2 / 2`` is 0 (NaN if none)."""
    if a1 == 0.0:
        return -c0 / c1 if c1 > 0 else math.nan
    disc = c1 * c1 - 2.0 * a1 * c0
    if disc < 0:
        return math.nan
    return (-c1 + math.sqrt(disc)) / a1


def _profile(tau: FloatArray, s: FloatArray, lo: float, hi: float, steps: int) -> tuple[float, float, float]:
    """The best switch time in ``[lo, hi]`` (grid, two finer grids, parabola): ``(tau_s, SSE, curvature)``."""
    grid = np.linspace(lo, hi, steps)
    _, sse, _ = _solve(_design(tau, grid), s)
    i = int(np.argmin(sse))
    step = grid[1] - grid[0] if steps > 1 else 0.0
    fine = grid
    for _ in range(2):  # two finer grids, each a tenth of the last one's step, around its best
        fine = np.linspace(max(grid[i] - step, lo), min(grid[i] + step, hi), 21)
        _, sse_f, _ = _solve(_design(tau, fine), s)
        i, grid, step = int(np.argmin(sse_f)), fine, fine[1] - fine[0]
    j = int(np.clip(i, 1, fine.size - 2))
    y0, y1, y2 = sse_f[j - 1], sse_f[j], sse_f[j + 1]
    h = fine[1] - fine[0]
    curv = (y0 - 2.0 * y1 + y2) / (h * h) / 2.0 if h > 0 else 0.0
    best = fine[j]
    if curv > 0:
        best = float(np.clip(fine[j] - (y2 - y0) / (4.0 * curv * h), fine[j - 1], fine[j + 1]))
    _, sse_b, _ = _solve(_design(tau, np.array([best])), s)
    return float(best), float(sse_b[0]), float(curv)


@dataclasses.dataclass(frozen=True)
class _Fitted:
    """One pass of the fit over a segment's points: both models and what the choice needs."""

    tau: FloatArray  # times after the first point, (n,)
    s: FloatArray  # distances along the path from the kick point, (n,)
    tau_s: float  # the best switch time
    curv: float  # the SSE's curvature there
    beta: FloatArray  # the two-phase fit (c0, c1, acc_slide, acc_roll)
    cov: FloatArray  # its covariance (4, 4)
    sigma2: float  # its residual variance along the path
    quad: FloatArray  # the one-phase fit (c0, c1, acc)
    quad_var: float  # the variance of its acc
    one_phase: bool  # whether one phase fits as well (the switch is not seen)
    resid: FloatArray  # the chosen model's 2-D residuals, (n,)


def _fit_once(t: FloatArray, xy: FloatArray, rest: FloatArray) -> _Fitted:
    """Project the points on their principal direction and fit both models along it."""
    _, _, vt = np.linalg.svd(xy - xy.mean(axis=0), full_matrices=False)
    u = vt[0] if float(vt[0] @ (xy[-1] - xy[0])) >= 0 else -vt[0]
    s = (xy - rest) @ u
    perp = (xy - rest) @ np.array([-u[1], u[0]])
    perp = perp - np.median(perp)
    tau = t - t[0]
    n = tau.size
    tau_s, sse, curv = _profile(tau, s, tau[2], tau[-3], min(60, max(n // 2, 8)))
    x = _design(tau, np.array([tau_s]))
    beta, _, inv = _solve(x, s)
    # the model with one phase only (the segment ends sliding, or starts rolling)
    quad = np.stack([np.ones(n), tau, 0.5 * tau * tau], axis=-1)[None]
    b_q, sse_q, inv_q = _solve(quad, s)
    sigma2 = sse / max(n - 5, 1)
    one_phase = bool((sse_q[0] - sse) / max(sigma2, 1e-18) < 25.0 or tau_s <= tau[3] or tau_s >= tau[-4])
    model = (quad[0] @ b_q[0]) if one_phase else (x[0] @ beta[0])
    quad_var = float(inv_q[0, 2, 2]) * float(sse_q[0]) / max(n - 3, 1)
    return _Fitted(tau, s, tau_s, curv, beta[0], inv[0] * sigma2, sigma2, b_q[0], quad_var, one_phase,
                   np.hypot(s - model, perp))  # fmt: skip


def fit_segment(
    t: FloatArray, xy: FloatArray, rest: FloatArray, still: bool, *, trim: float = 6.0
) -> KickFit | None:
    """Fit the straight two-phase model to one segment's points ``t (n,)``, ``xy (n, 2)``.

    Args:
        t: Times, s, increasing (all after the kick).
        xy: Positions, m.
        rest: The kick point, ``(2,)`` m.
        still: Whether the ball lay still there (then the kick time and speed and ``k_switch`` are measured).
        trim: Points straying beyond this many robust sigmas, twice running, end the segment there.

    Returns:
        The fit, or ``None`` for too few points (fewer than 10, or under 0.15 s).
    """
    trimmed = False
    while True:
        if t.size < 10 or t[-1] - t[0] < 0.15:
            return None
        f = _fit_once(t, xy, rest)
        sig = max(1.4826 * float(np.median(np.abs(f.resid))), 1e-4)
        bad = f.resid > trim * sig
        run = np.flatnonzero(bad[:-1] & bad[1:])
        if trimmed or not (run.size and run[0] >= 10):
            break
        t, xy, trimmed = t[: run[0]], xy[: run[0]], True
    rms = float(np.sqrt(np.mean(f.resid * f.resid)))
    nan = math.nan
    common: dict[str, Any] = {
        "n": t.size,
        "duration": float(f.tau[-1]),
        "rms": rms,
        "trimmed": trimmed,
        "t_first": float(t[0]),
    }
    if f.one_phase:
        c0, c1, a = (float(v) for v in f.quad)
        se_a = math.sqrt(max(f.quad_var, 0.0))
        slide = a < -1.0  # sliding decelerates hard, rolling gently
        tk = _kick_time(c0, c1, a) if (still and slide) else nan
        v0 = c1 + a * tk if math.isfinite(tk) else nan
        return KickFit(
            t0=float(t[0] + tk), v0=v0, acc_slide=a if slide else nan, acc_roll=nan if slide else a,
            k_switch=nan, se=(se_a, nan, nan) if slide else (nan, se_a, nan),
            phases="slide" if slide else "roll", **common,
        )  # fmt: skip
    return _two_phase(f, t, still, common)


def _two_phase(f: _Fitted, t: FloatArray, still: bool, common: dict[str, Any]) -> KickFit:
    """The two-phase result: errors with the switch time's own, and ``k_switch`` from the kick point."""
    c0, c1, a1, a2 = (float(v) for v in f.beta)
    cov, tau, s, tau_s = f.cov, f.tau, f.s, f.tau_s
    sigma2 = f.sigma2
    # the switch time's own error (from the SSE's curvature there) adds to every parameter's
    var_tau = sigma2 / f.curv if f.curv > 0 else math.inf
    step = 1e-3
    b_pm, _, _ = _solve(_design(tau, np.array([tau_s - step, tau_s + step])), s)
    slope = (b_pm[1] - b_pm[0]) / (2.0 * step)
    se1 = math.sqrt(max(cov[2, 2], 0.0) + slope[2] ** 2 * var_tau)
    se2 = math.sqrt(max(cov[3, 3], 0.0) + slope[3] ** 2 * var_tau)
    nan = math.nan
    k, se_k, tk, v0 = nan, nan, nan, nan
    if still:
        tk = _kick_time(c0, c1, a1)
        v0 = c1 + a1 * tk if math.isfinite(tk) else nan
        k = _switch_ratio(f.beta, tau_s)
        if math.isfinite(k):
            grad = np.zeros(4)
            for i in range(3):
                h = 1e-6 * max(abs(float(f.beta[i])), 1e-3)
                q = f.beta.copy()
                q[i] += h
                grad[i] = (_switch_ratio(q, tau_s) - k) / h
            dk = (_switch_ratio(b_pm[1], tau_s + step) - _switch_ratio(b_pm[0], tau_s - step)) / (2.0 * step)
            se_k = math.sqrt(max(float(grad @ cov @ grad), 0.0) + dk * dk * var_tau)
    return KickFit(
        t0=float(t[0] + tk), v0=float(v0), acc_slide=a1, acc_roll=a2, k_switch=float(k),
        se=(se1, se2, se_k), phases="both", **common,
    )  # fmt: skip


def _switch_ratio(beta: FloatArray, tau_s: float) -> float:
    """``k_switch`` of two-phase parameters ``(c0, c1, acc_slide, acc_roll)`` switching at ``tau_s``."""
    c0, c1, a1 = float(beta[0]), float(beta[1]), float(beta[2])
    tk = _kick_time(c0, c1, a1)
    v0 = c1 + a1 * tk
    return (c1 + a1 * tau_s) / v0 if math.isfinite(tk) and v0 > 0 else math.nan


@dataclasses.dataclass(frozen=True)
class BallParameters:
    """The ball's parameters pooled over kicks (:func:`ball_parameters`).

    Attributes:
        combined: Each measured parameter's :class:`~fuzzypass.estimation.stats.Combined`, by key
            (``ball.acc_slide``, ...); a key is missing when no kick measured it.
        kicks: Kicks whose segment was fitted.
        left_out: Why each fitted kick left out was left out, by reason.
        noise: The median segment's residual RMS, m (the vision noise seen).
        reasons: Each fit's reason for being left out, in order (``""``: used).
    """

    combined: dict[str, Combined]
    kicks: int
    left_out: dict[str, int]
    noise: float
    reasons: tuple[str, ...] = ()


def ball_parameters(fits: list[tuple[KickFit, bool]]) -> BallParameters:
    """Pool kicks' fits (each with whether the cameras disagreed in its segment: a ball in the air).

    Example:
        >>> f = KickFit(0.0, 4.0, -3.0, -0.3, 0.7, (0.01, 0.001, 0.002), 80, 1.5, 0.001, "both", False, 0.01)
        >>> p = ball_parameters([(f, False), (dataclasses.replace(f, acc_slide=-3.1), False), (f, True)])
        >>> round(p.combined["ball.acc_slide"].value, 2), p.left_out
        (-3.05, {'air': 1})
    """
    left: dict[str, int] = {}
    rms = np.array([f.rms for f, _ in fits])
    noise = float(np.median(rms)) if rms.size else math.nan
    limit = 2.5 * noise + 0.0005
    keep: list[KickFit] = []
    reasons: list[str] = []
    for f, air in fits:
        reason = ""
        if air:
            reason = "air"
        elif f.rms > limit:
            reason = "bad fit"
        else:
            for i, (name, (lo, hi)) in enumerate(_BOUNDS.items()):
                x, se = getattr(f, name), f.se[i]
                slack = 3.0 * se if math.isfinite(se) else 0.0
                if math.isfinite(x) and not lo - slack <= x <= hi + slack:
                    reason = "impossible " + name
            if math.isfinite(f.acc_slide) and math.isfinite(f.acc_roll) and f.acc_roll <= f.acc_slide:
                reason = "slows faster rolling than sliding"
        reasons.append(reason)
        if reason:
            left[reason] = left.get(reason, 0) + 1
        else:
            keep.append(f)
    combined: dict[str, Combined] = {}
    floors = (0.01, 0.002, 0.002)
    for i, (key, name) in enumerate(zip(BALL_KEYS, ("acc_slide", "acc_roll", "k_switch"), strict=True)):
        values = [getattr(f, name) for f in keep]
        errors = [f.se[i] for f in keep]
        c = combine(values, errors, floor=floors[i])
        if c is not None:
            combined[key] = c
    return BallParameters(combined, len(fits), left, noise, tuple(reasons))
