"""The ball's track and the free-rolling segments after kicks: what the two-phase fit is fed.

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

:class:`RobotPoints` answers "which robot is nearest the ball then" for many
points at once. Everything is vectorised over samples; only the few kicks are
looped over.

Example:
    >>> t = np.arange(0, 90) / 60.0
    >>> x = np.where(t < 0.5, 0.0, 3.0 * (t - 0.5) - 1.5 * (t - 0.5) ** 2)  # kicked at 0.5 s
    >>> track = ball_track(t, np.stack([x, 0 * x], 1))
    >>> kicker = RobotPoints.of(t, np.zeros(t.size, dtype=np.int64), np.tile([[-0.11, 0.0]], (t.size, 1)))
    >>> (seg,) = find_segments(track, kicker, (4.5, 3.0), 0.1115)   # field 9 x 6 m, touch at 0.1115 m
    >>> seg.end, seg.still, seg.kicker, [round(float(track.t[i]), 3) for i in (seg.start, seg.stop)]
    ('stop', True, 0, [0.517, 1.4])
"""

from __future__ import annotations

import dataclasses

import numpy as np

from fuzzypass.util import BoolArray, FloatArray, IntArray

__all__ = ["BallTrack", "RobotPoints", "Segment", "ball_track", "find_segments", "segments_air"]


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


@dataclasses.dataclass(frozen=True)
class _Rules:
    """The thresholds of :func:`find_segments` (see its arguments)."""

    half: tuple[float, float]
    touch: float
    v_stop: float
    v_jump: float
    touch_margin: float
    clear: float
    gap: float


def _kick_samples(v: FloatArray, v_rest: float, v_kick: float, v_jump: float) -> IntArray:
    """The samples just before a jump in speed: still before (the median of three), fast and staying fast."""
    n = v.size
    vv = np.nan_to_num(v, nan=0.0)
    before = np.full(n, np.inf)
    if n > 4:
        stack = np.stack([v[0:-4], v[1:-3], v[2:-2]], 0)
        before[3:-1] = np.nanmedian(np.where(np.isnan(stack), np.inf, stack), axis=0)
    nxt = np.r_[vv[1:], 0.0]
    nxt2 = np.r_[vv[2:], 0.0, 0.0]
    cand = (before < v_rest) & (vv > v_kick) & (nxt > v_kick) & (nxt2 > v_kick) & (vv < v_jump)
    cand &= nxt - before > v_kick - v_rest
    out: IntArray = np.flatnonzero(cand & ~np.r_[False, cand[:-1]]).astype(np.int64)
    return out


def _end(
    ts: FloatArray,
    ps: FloatArray,
    vs: FloatArray,
    rest: FloatArray,
    kicker: int,
    robots: RobotPoints,
    r: _Rules,
) -> tuple[int, str] | None:
    """Where a segment's points ``ts (k,)``, ``ps (k, 2)`` (speeds ``vs``) stop being free, and why."""
    reasons: list[tuple[int, str]] = []
    holes = np.flatnonzero(np.r_[np.diff(ts), 0.0] > r.gap)
    if holes.size:
        reasons.append((int(holes[0]) + 1, "gap"))
    out_of = np.flatnonzero((np.abs(ps[:, 0]) > r.half[0]) | (np.abs(ps[:, 1]) > r.half[1]))
    if out_of.size:
        reasons.append((int(out_of[0]), "out"))
    jumps = np.flatnonzero(vs > r.v_jump)
    if jumps.size:
        reasons.append((int(jumps[0]) + 1, "jump"))
    if vs.size >= 5:  # the median of five speeds around each point
        med = np.median(np.stack([vs[i : vs.size - 4 + i] for i in range(5)], 0), axis=0)
        slow = np.flatnonzero(med < r.v_stop)
        if slow.size:
            reasons.append((int(slow[0]) + 2, "stop"))
    gone = np.linalg.norm(ps - rest, axis=1) >= r.clear
    d_robot, _ = robots.nearest(ts, ps, exclude=np.where(gone, -1, kicker).astype(np.int64))
    touched = np.flatnonzero(d_robot < r.touch + r.touch_margin)
    if touched.size:
        reasons.append((int(touched[0]), "touch"))
    return min(reasons) if reasons else None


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
    first = _kick_samples(v, v_rest, v_kick, v_jump)
    if first.size == 0:
        return []
    dist, key = robots.nearest(t[first], xy[first])
    near = dist <= touch + kick_reach
    kicks, keys = first[near], key[near]
    rules = _Rules(half, touch, v_stop, v_jump, touch_margin, clear, gap)
    vv = np.nan_to_num(v, nan=0.0)
    out = []
    for idx, (m, kicker) in enumerate(zip(kicks.tolist(), keys.tolist(), strict=True)):
        before = xy[max(m - 5, 0) : m + 1]
        rest = np.median(before, axis=0)
        still = (
            before.shape[0] >= 4 and int(np.count_nonzero(np.linalg.norm(before - rest, axis=1) < 0.005)) >= 4
        )
        start = m + 1
        last = idx + 1 == kicks.size
        stop, end = (n, "end") if last else (int(kicks[idx + 1]), "kick")
        if stop <= start:
            continue
        cut = _end(t[start:stop], xy[start:stop], vv[start:stop], rest, int(kicker), robots, rules)
        if cut is not None:
            stop, end = start + cut[0], cut[1]
        out.append(Segment(start, stop, m, rest, still, int(kicker), end))
    return out


def segments_air(track: BallTrack, segments: list[Segment]) -> BoolArray:
    """Whether the cameras disagreed (left-out instants) between each segment's kick and its end."""
    out = np.zeros(len(segments), dtype=bool)
    for i, seg in enumerate(segments):
        hi = track.t[seg.stop - 1] if seg.stop > seg.start else track.t[seg.kick]
        out[i] = bool(np.any((track.odd > track.t[seg.kick]) & (track.odd <= hi + 0.05)))
    return out
