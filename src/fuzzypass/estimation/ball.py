"""The ball's straight two-phase model measured from kicks: ``acc_slide``, ``acc_roll`` and ``k_switch``.

Every kick is the ball decelerating on this carpet. From the ball's detections
(every camera's, each at its own capture time) and the robots' positions:

1. **The track** (:func:`ball_track`). Detections of the same instant (the
   cameras' overlaps) are averaged; where the cameras disagree by more than
   ``disagree`` (3 cm) the instant is left out and remembered (a ball in the air
   is seen projected from each camera: a chip), and so is a lone detection far
   from both its neighbours that are near each other (a false ball).
2. **Kicks and free-rolling segments** (:func:`find_segments`). A kick is a
   jump in the ball's speed (from below ``v_rest`` to above ``v_kick``, and
   staying there) next to a robot (within touch distance and ``kick_reach``). The
   segment after it runs until the ball comes within touch distance (plus
   ``touch_margin``) of a robot (the kicker only once the ball is ``clear`` of
   it), leaves the field, slows below ``v_stop`` (the model's stop is a corner
   the fit should not see), disappears for ``gap`` s, jumps, or is kicked again.
   Before the kick the ball lay still (most kicks): its median position there is
   the kick point.
3. **The fit** (:func:`fit_segment`). The segment's points are projected on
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
4. **Pooling** (:func:`ball_parameters`). Segments that fit badly (residual RMS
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

import numpy as np

from fuzzypass.estimation.stats import Combined, combine
from fuzzypass.util import BoolArray, FloatArray, IntArray

__all__ = [
    "BALL_KEYS",
    "BallParameters",
    "BallTrack",
    "KickFit",
    "RobotPoints",
    "Segment",
    "ball_parameters",
    "ball_track",
    "find_segments",
    "fit_segment",
    "segments_air",
]

BALL_KEYS = ("ball.acc_slide", "ball.acc_roll", "ball.k_switch")
"""The parameters measured here, by the keys of ``--physics-param``."""

#: Broad bounds of a real ball: a fit outside them is not a rolling ball (a chip, a touch).
_BOUNDS = {"acc_slide": (-15.0, -0.5), "acc_roll": (-3.0, -0.02), "k_switch": (0.3, 0.97)}


@dataclasses.dataclass(frozen=True)
class BallTrack:
    """The ball over time, merged over cameras (:func:`ball_track`).

    Attributes:
        t: Times, ``(M,)`` s, increasing.
        xy: Positions, ``(M, 2)`` m.
        odd: Times of instants left out because the cameras disagreed, ``(K,)`` s (a ball in the air).
        spikes: Lone detections left out (far from both neighbours, which are near each other).
    """

    t: FloatArray
    xy: FloatArray
    odd: FloatArray
    spikes: int = 0


@dataclasses.dataclass(frozen=True)
class RobotPoints:
    """Every robot detection, sorted by time, for "which robot is near the ball then" questions.

    Attributes:
        t: Times, ``(R,)`` s, non-decreasing.
        key: Each detection's robot: ``colour * 2**32 + id`` (colour 0 yellow, 1 blue), ``(R,)``.
        xy: Positions, ``(R, 2)`` m.
    """

    t: FloatArray
    key: IntArray
    xy: FloatArray

    @classmethod
    def of(cls, t: FloatArray, key: IntArray, xy: FloatArray) -> RobotPoints:
        """The detections sorted by time (stable)."""
        order = np.argsort(t, kind="stable")
        return cls(t[order], key[order], xy[order])

    def nearest(
        self, times: FloatArray, points: FloatArray, exclude: IntArray | None = None, window: float = 0.012
    ) -> tuple[FloatArray, IntArray]:
        """The nearest robot to each point ``(m, 2)`` at its time ``(m,)``: distance and key, ``(m,)`` each.

        Robots detected within ``window`` s of the time count; ``exclude (m,)`` leaves one key
        out per point (``-1``: none). No robot: ``inf`` and ``-1``.
        """
        m = times.shape[0]
        dist = np.full(m, np.inf)
        key = np.full(m, -1, dtype=np.int64)
        if m == 0 or self.t.size == 0:
            return dist, key
        lo = np.searchsorted(self.t, times - window, side="left")
        hi = np.searchsorted(self.t, times + window, side="right")
        counts = hi - lo
        total = int(counts.sum())
        if total == 0:
            return dist, key
        owner = np.repeat(np.arange(m), counts)
        first = np.cumsum(counts) - counts
        pos = np.arange(total) - np.repeat(first, counts) + np.repeat(lo, counts)
        diff = self.xy[pos] - points[owner]
        d = np.sqrt(diff[:, 0] ** 2 + diff[:, 1] ** 2)
        k = self.key[pos]
        if exclude is not None:
            d = np.where(k == exclude[owner], np.inf, d)
        # each point's detections are contiguous: the least per point, and the first detection at it
        some = counts > 0
        starts = first[some]
        least = np.minimum.reduceat(d, starts)
        at_least = d == np.repeat(least, counts[some])
        which = -np.maximum.reduceat(np.where(at_least, -np.arange(total), -total), starts)
        who = np.flatnonzero(some)
        dist[who] = least
        key[who] = np.where(np.isfinite(least), k[np.minimum(which, total - 1)], -1)
        return dist, key


def ball_track(
    t: FloatArray, xy: FloatArray, *, same: float = 0.001, disagree: float = 0.03, spike: float = 0.25
) -> BallTrack:
    """The ball's track from detections ``t (n,)``, ``xy (n, 2)`` of every camera.

    Args:
        t: Capture times, s (any order).
        xy: Positions, m.
        same: Detections closer in time than this are one instant (cameras' overlaps), s.
        disagree: An instant whose detections lie farther than this from their mean is left out, m.
        spike: A lone detection this far from both neighbours (which are near each other) is left out, m.

    Example:
        >>> tr = ball_track(np.array([0.0, 0.0, 0.1, 0.2, 0.3]),
        ...                 np.array([[0.0, 0.0], [0.002, 0.0], [0.5, 0.5], [0.0, 0.0], [0.0, 0.0]]))
        >>> tr.t.tolist(), tr.xy[0].tolist(), tr.odd.tolist(), tr.spikes
        ([0.0, 0.2, 0.3], [0.001, 0.0], [], 1)
    """
    if t.size == 0:
        return BallTrack(np.zeros(0), np.zeros((0, 2)), np.zeros(0), 0)
    order = np.argsort(t, kind="stable")
    t, xy = t[order], xy[order]
    new = np.r_[True, np.diff(t) > same]
    starts = np.flatnonzero(new)
    group = np.cumsum(new) - 1
    counts = np.diff(np.r_[starts, t.size])
    mean = np.add.reduceat(xy, starts, axis=0) / counts[:, None]
    dev = np.linalg.norm(xy - mean[group], axis=1)
    agree = np.maximum.reduceat(dev, starts) <= disagree
    tt, pp = t[starts], mean
    odd = tt[~agree]
    tt, pp = tt[agree], pp[agree]
    spikes = 0
    if tt.size >= 3:
        d_prev = np.linalg.norm(pp[1:-1] - pp[:-2], axis=1)
        d_next = np.linalg.norm(pp[1:-1] - pp[2:], axis=1)
        d_skip = np.linalg.norm(pp[2:] - pp[:-2], axis=1)
        lone = np.r_[
            False, (d_prev > spike) & (d_next > spike) & (d_skip < 0.5 * np.minimum(d_prev, d_next)), False
        ]
        spikes = int(np.count_nonzero(lone))
        tt, pp = tt[~lone], pp[~lone]
    return BallTrack(tt, pp, odd, spikes)


@dataclasses.dataclass(frozen=True)
class Segment:
    """A free-rolling stretch of the track after a kick (:func:`find_segments`).

    Attributes:
        start: Its first sample (the first surely after the kick) in the track.
        stop: One past its last sample.
        kick: The track's last sample before the speed jump.
        rest: The kick point, ``(2,)`` m: the ball's median position before the kick.
        still: Whether the ball lay still before the kick (then the kick point is exact).
        kicker: The robot next to the ball at the kick (``colour * 2**32 + id``).
        end: Why it ends: ``"touch"``, ``"out"``, ``"stop"``, ``"gap"``, ``"jump"``, ``"kick"`` or ``"end"``.
    """

    start: int
    stop: int
    kick: int
    rest: FloatArray
    still: bool
    kicker: int
    end: str


def _speeds(t: FloatArray, xy: FloatArray, span: float, gap: float) -> FloatArray:
    """The speed after each sample: to the first sample at least ``span`` s later (NaN across a gap)."""
    j = np.minimum(np.searchsorted(t, t + span - 1e-9, side="left"), t.size - 1)
    dt = t[j] - t
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.linalg.norm(xy[j] - xy, axis=1) / dt
    out: FloatArray = np.where((dt > 0) & (dt <= gap), v, np.nan)
    return out


def find_segments(
    track: BallTrack,
    robots: RobotPoints,
    half: tuple[float, float],
    touch: float,
    *,
    v_rest: float = 0.5,
    v_kick: float = 1.0,
    v_stop: float = 0.2,
    v_jump: float = 10.0,
    kick_reach: float = 0.1,
    touch_margin: float = 0.03,
    clear: float = 0.3,
    gap: float = 0.1,
    span: float = 0.010,
) -> list[Segment]:
    """The kicks in ``track`` and the free-rolling segment after each (see the module docstring).

    Args:
        track: The ball's track.
        robots: The robots' detections.
        half: The field's half length and half width, m (the ball leaves past them).
        touch: Robot radius plus ball radius, m.
        v_rest: Below this the ball lies still before a kick, m/s.
        v_kick: Above this (and staying above) it was kicked, m/s.
        v_stop: A segment ends when the ball's median speed falls below this, m/s.
        v_jump: Faster than this is not the ball moving but a jump (the referee, a false ball), m/s.
        kick_reach: A kick needs a robot within ``touch`` plus this, m.
        touch_margin: A segment ends when a robot comes within ``touch`` plus this, m.
        clear: The kicker counts as touching only once the ball is this far from the kick point, m.
        gap: A segment ends at a hole in the track longer than this, s.
        span: Speeds are measured over at least this long, s.
    """
    t, xy = track.t, track.xy
    n = t.size
    if n < 8:
        return []
    v = _speeds(t, xy, span, gap)
    vv = np.nan_to_num(v, nan=0.0)
    # kick: the ball still before (median of the three speeds before), fast and staying fast after
    before = np.full(n, np.inf)
    if n > 4:
        stack = np.stack([v[0:-4], v[1:-3], v[2:-2]], 0)
        before[3:-1] = np.nanmedian(np.where(np.isnan(stack), np.inf, stack), axis=0)
    nxt = np.r_[vv[1:], 0.0]
    nxt2 = np.r_[vv[2:], 0.0, 0.0]
    cand = (before < v_rest) & (vv > v_kick) & (nxt > v_kick) & (nxt2 > v_kick) & (vv < v_jump)
    cand &= nxt - before > v_kick - v_rest
    first = np.flatnonzero(cand & ~np.r_[False, cand[:-1]])
    if first.size == 0:
        return []
    dist, key = robots.nearest(t[first], xy[first])
    kicks = first[dist <= touch + kick_reach]
    keys = key[dist <= touch + kick_reach]
    out = []
    for idx, (m, kicker) in enumerate(zip(kicks.tolist(), keys.tolist(), strict=True)):
        before_pts = xy[max(m - 5, 0) : m + 1]
        rest = np.median(before_pts, axis=0)
        still = (
            before_pts.shape[0] >= 4
            and int(np.count_nonzero(np.linalg.norm(before_pts - rest, axis=1) < 0.005)) >= 4
        )
        start = m + 1
        limit = int(kicks[idx + 1]) if idx + 1 < kicks.size else n
        stop, end = limit, "kick" if idx + 1 < kicks.size else "end"
        s_idx = np.arange(start, limit)
        if s_idx.size == 0:
            continue
        ts, ps = t[s_idx], xy[s_idx]
        reasons: list[tuple[int, str]] = []
        dt_next = np.r_[np.diff(ts), 0.0]
        holes = np.flatnonzero(dt_next > gap)
        if holes.size:
            reasons.append((int(holes[0]) + 1, "gap"))
        out_of = np.flatnonzero((np.abs(ps[:, 0]) > half[0]) | (np.abs(ps[:, 1]) > half[1]))
        if out_of.size:
            reasons.append((int(out_of[0]), "out"))
        vs = vv[s_idx]
        jumps = np.flatnonzero(vs > v_jump)
        if jumps.size:
            reasons.append((int(jumps[0]) + 1, "jump"))
        if vs.size >= 5:
            med = np.median(np.stack([vs[i : vs.size - 4 + i] for i in range(5)], 0), axis=0)
            slow = np.flatnonzero(med < v_stop)
            if slow.size:
                reasons.append((int(slow[0]), "stop"))
        gone = np.linalg.norm(ps - rest, axis=1) >= clear
        excl = np.where(gone, -1, kicker).astype(np.int64)
        d_robot, _ = robots.nearest(ts, ps, exclude=excl)
        touched = np.flatnonzero(d_robot < touch + touch_margin)
        if touched.size:
            reasons.append((int(touched[0]), "touch"))
        if reasons:
            cut, why = min(reasons)
            stop, end = start + cut, why
        out.append(Segment(start, stop, m, rest, still, int(kicker), end))
    return out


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
    """The best switch time in ``[lo, hi]``: a grid, a finer one, a parabola; ``(tau_s, SSE, curvature)``."""
    grid = np.linspace(lo, hi, steps)
    _, sse, _ = _solve(_design(tau, grid), s)
    i = int(np.argmin(sse))
    step = grid[1] - grid[0] if steps > 1 else 0.0
    fine = np.linspace(max(grid[i] - step, lo), min(grid[i] + step, hi), 21)
    _, sse_f, _ = _solve(_design(tau, fine), s)
    j = int(np.clip(np.argmin(sse_f), 1, fine.size - 2))
    y0, y1, y2 = sse_f[j - 1], sse_f[j], sse_f[j + 1]
    h = fine[1] - fine[0]
    curv = (y0 - 2.0 * y1 + y2) / (h * h) / 2.0 if h > 0 else 0.0
    best = fine[j]
    if curv > 0:
        best = float(np.clip(fine[j] - (y2 - y0) / (4.0 * curv * h), fine[j - 1], fine[j + 1]))
    _, sse_b, _ = _solve(_design(tau, np.array([best])), s)
    return float(best), float(sse_b[0]), float(curv)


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
    for _ in range(2):
        if t.size < 10 or t[-1] - t[0] < 0.15:
            return None
        centred = xy - xy.mean(axis=0)
        _, _, vt = np.linalg.svd(centred, full_matrices=False)
        u = vt[0] if float(vt[0] @ (xy[-1] - xy[0])) >= 0 else -vt[0]
        normal = np.array([-u[1], u[0]])
        s = (xy - rest) @ u
        perp = (xy - rest) @ normal
        perp = perp - np.median(perp)
        tau = t - t[0]
        n = tau.size
        lo, hi = tau[2], tau[-3]
        tau_s, sse, curv = _profile(tau, s, lo, hi, min(60, max(n // 2, 8)))
        x = _design(tau, np.array([tau_s]))
        beta, _, inv = _solve(x, s)
        # the model with one phase only (the segment ends sliding, or starts rolling)
        quad = np.stack([np.ones(n), tau, 0.5 * tau * tau], axis=-1)[None]
        b_q, sse_q, inv_q = _solve(quad, s)
        sigma2 = sse / max(n - 5, 1)
        one_phase = (sse_q[0] - sse) / max(sigma2, 1e-18) < 25.0 or tau_s <= tau[3] or tau_s >= tau[-4]
        model = (quad[0] @ b_q[0]) if one_phase else (x[0] @ beta[0])
        resid = np.hypot(s - model, perp)
        sig = max(1.4826 * float(np.median(np.abs(resid))), 1e-4)
        bad = resid > trim * sig
        run = np.flatnonzero(bad[:-1] & bad[1:])
        if run.size and run[0] >= 10 and not trimmed:
            t, xy = t[: run[0]], xy[: run[0]]
            trimmed = True
            continue
        break
    rms = float(np.sqrt(np.mean(resid * resid)))
    nan = math.nan
    if one_phase:
        c0, c1, a = (float(v) for v in b_q[0])
        se_a = math.sqrt(max(float(inv_q[0, 2, 2]) * sse_q[0] / max(n - 3, 1), 0.0))
        slide = a < -1.0  # sliding decelerates hard, rolling gently
        a_slide, a_roll = (a, nan) if slide else (nan, a)
        tk = _kick_time(c0, c1, a) if (still and slide) else nan
        v0 = c1 + a * tk if math.isfinite(tk) else nan
        se = (se_a, nan, nan) if slide else (nan, se_a, nan)
        phases = "slide" if slide else "roll"
        return KickFit(
            float(t[0] + tk),
            v0,
            a_slide,
            a_roll,
            nan,
            se,
            n,
            float(tau[-1]),
            rms,
            phases,
            trimmed,
            float(t[0]),
        )
    c0, c1, a1, a2 = (float(v) for v in beta[0])
    cov = inv[0] * sigma2
    # the switch time's own error (from the SSE's curvature there) adds to every parameter's
    var_tau = sigma2 / curv if curv > 0 else math.inf
    step = 1e-3
    b_pm, _, _ = _solve(_design(tau, np.array([tau_s - step, tau_s + step])), s)
    slope = (b_pm[1] - b_pm[0]) / (2.0 * step)
    se1 = math.sqrt(max(cov[2, 2], 0.0) + slope[2] ** 2 * var_tau)
    se2 = math.sqrt(max(cov[3, 3], 0.0) + slope[3] ** 2 * var_tau)
    k, se_k, tk, v0 = nan, nan, nan, nan
    if still:
        tk = _kick_time(c0, c1, a1)
        v0 = c1 + a1 * tk if math.isfinite(tk) else nan
        k = _switch_ratio(beta[0], tau_s)
        if math.isfinite(k):
            grad = np.zeros(4)
            for i in range(3):
                h = 1e-6 * max(abs(float(beta[0, i])), 1e-3)
                q = beta[0].copy()
                q[i] += h
                grad[i] = (_switch_ratio(q, tau_s) - k) / h
            dk = (_switch_ratio(b_pm[1], tau_s + step) - _switch_ratio(b_pm[0], tau_s - step)) / (2.0 * step)
            se_k = math.sqrt(max(float(grad @ cov @ grad), 0.0) + dk * dk * var_tau)
    return KickFit(
        float(t[0] + tk),
        float(v0),
        a1,
        a2,
        float(k),
        (se1, se2, se_k),
        n,
        float(tau[-1]),
        rms,
        "both",
        trimmed,
        float(t[0]),
    )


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


def segments_air(track: BallTrack, segments: list[Segment]) -> BoolArray:
    """Whether the cameras disagreed (left-out instants) between each segment's kick and its end."""
    out = np.zeros(len(segments), dtype=bool)
    for i, seg in enumerate(segments):
        hi = track.t[seg.stop - 1] if seg.stop > seg.start else track.t[seg.kick]
        out[i] = bool(np.any((track.odd > track.t[seg.kick]) & (track.odd <= hi + 0.05)))
    return out
