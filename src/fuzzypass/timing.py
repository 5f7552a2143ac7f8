"""The paper's inputs as times, and the reach region under any physics (issue 11).

Under the paper's physics the line danger ``(AM / h) * 3 / k`` and the receiver
danger ``(|AC| / |CO|) * 3 / k`` are both ``3 * t_ball / t_opponent``: the
ball's time to the point (the foot ``M`` of the opponent on the pass line, or
the pass point ``C``) over the opponent's time to it. :func:`time_dangers_many`
computes them in that form for any :mod:`fuzzypass.physics` model, so the
fuzzy system, its universes and "3 is the crisp threshold" keep their meaning.
Under realistic physics the kick speed is the one chosen for ``|AC|``
(:meth:`~fuzzypass.physics.RealisticPhysics.kick_speed`), and ``t_ball(M)`` is
the time of that same kick to travel ``|AM|``; the opponents start at rest,
react after ``delay_opponent``, move as the opponents' robots do
(:attr:`~fuzzypass.physics.RealisticPhysics.opponent_robot`) and touch the ball at
``touch``. The receiver, in the reach region, moves as ours do (``robot``).

The reach region of a receiver ``B`` is the set of points it reaches no later
than the ball. Under the paper's physics it is the Apollonius disk
(:func:`fuzzypass.geometry.candidate_points` samples it); under realistic
physics :func:`reach_edges` finds its edge along rays from ``B`` by bisection,
and :func:`reach_candidates` samples inside it with the same ring and angle
counts.

Example:
    >>> from fuzzypass.physics import PHYSICS
    >>> a, b = np.zeros((1, 2)), np.array([[4.0, 0.0]])
    >>> edges = reach_edges(a, b, PHYSICS["realistic"], angles=4)   # towards +x, +y, -x, -y
    >>> edges.round(2).tolist()
    [[4.81, 2.32, 1.15, 2.32]]
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.geometry import PassBatch, ring_offsets
from fuzzypass.physics import PaperPhysics, Physics, RealisticPhysics
from fuzzypass.util import BoolArray, FloatArray, IndexArray
from fuzzypass.world import Speeds

__all__ = [
    "REACH_SCAN",
    "REACH_STEPS",
    "kick_of",
    "reach_candidates",
    "reach_edges",
    "reaches",
    "time_dangers_many",
]

#: Points per section in :func:`reach_edges`: each step splits the bracket into this many parts
#: (four bisection steps at once, in one numpy pass).
REACH_SCAN = 16

#: Above this many points per section (rays x REACH_SCAN), :func:`reach_edges` refines by
#: bisection over each section's points: fewer points for large batches, fewer numpy calls for
#: small ones. Both give the same edge wherever the time condition changes at most once inside
#: a bracket (the same points, the same arithmetic).
_PROBE_ABOVE = 1 << 15

#: Refining steps of :func:`reach_edges` after the first scan: the edge is found to within
#: ``hi / REACH_SCAN**(REACH_STEPS + 1)`` (``2**-24 hi``), ``hi`` the ray's length inside the
#: ball's reach (at most ``|AB| + reach(v_kick_max)``, about 45 m with the defaults on the
#: largest field: an error below 3e-6 m).
REACH_STEPS = 5


def _f(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=np.float64)


def kick_of(
    physics: Physics, d: ArrayLike, speeds: Speeds
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """The kick of a pass over ``d``: kick speed, ball time, receive speed, and whether the ball gets there.

    Under the paper's physics: the constant ball speed, ``d / v_ball``, the same
    speed, always there. Under realistic physics: the chosen kick speed
    (:meth:`~fuzzypass.physics.RealisticPhysics.kick_speed`), its travel time
    and its speed on arrival (``inf`` and 0 where even the fastest kick stops short).

    Args:
        physics: The physics model.
        d: Pass distances ``|AC|``, m, any shape.
        speeds: The scene's speeds (the paper's ball speed).

    Returns:
        ``(kick_speed, ball_time, receive_speed, ok)``, each the shape of ``d``.

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> [x.round(3).tolist() for x in kick_of(PHYSICS["paper"], [3.0], Speeds())[:3]]
        [[6.0], [0.5], [6.0]]
        >>> v0, t, v_r, ok = kick_of(PHYSICS["realistic"], [3.0, 30.0], Speeds())
        >>> v0.round(3).tolist(), t.round(3).tolist(), v_r.round(3).tolist(), ok.tolist()
        ([4.383, 6.5], [0.955, inf], [2.5, 0.0], [True, False])
    """
    da = _f(d)
    if isinstance(physics, PaperPhysics):
        v = np.full(da.shape, speeds.ball)
        return v, physics.ball_time(da, speeds.ball), v.copy(), np.ones(da.shape, dtype=bool)
    return _clock(physics).kick(da)


def time_dangers_many(
    a: ArrayLike, c: ArrayLike, o: ArrayLike, physics: Physics, speeds: Speeds
) -> tuple[FloatArray, FloatArray]:
    """Line and receiver danger in their time form ``3 * t_ball / t_opponent``, unclipped.

    Line danger: the largest ratio over the opponents whose foot ``M`` on the
    pass line lies inside the pass (``0 < t <= 1``), with ``t_ball`` the time
    to ``|AM|`` and ``t_opponent`` the time to cover ``h``; 0 when none counts.
    Receiver danger: ``t_ball`` to ``|AC|`` over the nearest opponent's time to
    cover ``|CO|``; 0 with no opponents. A zero opponent time gives ``inf`` (as
    a zero distance does in :mod:`fuzzypass.geometry`); so does a pass point the
    ball cannot reach. With :class:`~fuzzypass.physics.PaperPhysics` these are
    :func:`fuzzypass.geometry.pass_inputs_many`'s columns 1 and 2 (to rounding).

    Args:
        a: Passers, shape ``(S, 2)``.
        c: Pass points, shape ``(S, ..., 2)``.
        o: Opponents, shape ``(S, m, 2)``; NaN rows are absent.
        physics: The physics model.
        speeds: The scene's speeds (used by the paper's physics only).

    Returns:
        ``(line_danger, receiver_danger)``, each of shape ``(S, ...)``.

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> a, c, o = np.zeros((1, 2)), np.array([[[4.0, 0.0]]]), np.array([[[2.0, 0.5]]])
        >>> [float(x[0, 0]) for x in time_dangers_many(a, c, o, PHYSICS["paper"], Speeds())]
        [4.0, 1.9402850002906638]
        >>> [round(float(x[0, 0]), 3) for x in time_dangers_many(a, c, o, PHYSICS["realistic"], Speeds())]
        [2.247, 2.561]
        >>> from fuzzypass.physics import RealisticPhysics, RobotModel
        >>> slow = RealisticPhysics(opponent=RobotModel(a_max=1.5, v_max=2.2))     # slower to start
        >>> [round(float(x[0, 0]), 3) for x in time_dangers_many(a, c, o, slow, Speeds())]
        [1.732, 2.123]
    """
    p = PassBatch.many(a, c, o)
    dot, cross = p.dot_cross()  # (m, S, P): flattened to (m, N)
    shape = (dot.shape[0], p.l2.size)
    dot, cross, l2 = dot.reshape(shape), cross.reshape(shape), p.l2.reshape(-1)
    length = np.sqrt(l2)  # (N,)
    counts = (dot > 0.0) & (dot <= l2)
    oc = p.opponent_offsets()
    co = np.hypot(oc[0], oc[1]).reshape(shape)  # (m, N), NaN for absent opponents
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if isinstance(physics, PaperPhysics):
            am = dot / length
            h = np.abs(cross) / length
            tb_m = physics.ball_time(am, speeds.ball)
            tb_c = physics.ball_time(length, speeds.ball)
            to_h = physics.robot_time(h, speeds.robot)
            to_c = physics.robot_time(np.fmin.reduce(co, axis=0, initial=np.inf), speeds.robot)
            line_r = np.where(to_h > 0.0, 3.0 * tb_m / to_h, np.inf)
            line_r = np.where(counts, line_r, 0.0)
        else:
            # only the opponents that count (about half): gathered, timed, scattered back
            clock = _clock(physics)
            rows, cols = np.nonzero(counts)
            at = length[cols]
            tb_k = clock.kick_time(at, dot[rows, cols] / at, clock.kick_speed(length)[cols])
            to_k = clock.opponent_time(np.abs(cross[rows, cols]) / at)
            line_r = np.zeros(counts.shape)
            line_r[rows, cols] = np.where(to_k > 0.0, 3.0 * tb_k / to_k, np.inf)
            tb_c = clock.ball_time(length)
            to_c = clock.opponent_time(np.fmin.reduce(co, axis=0, initial=np.inf))
        recv = np.where(to_c > 0.0, 3.0 * tb_c / to_c, np.inf)
    recv = np.where(np.isinf(to_c), 0.0, recv)  # no opponent
    line: FloatArray = np.fmax.reduce(line_r, axis=0, initial=0.0)
    return line.reshape(p.batch), recv.reshape(p.batch)


def reaches(a: ArrayLike, b: ArrayLike, points: ArrayLike, physics: RealisticPhysics) -> BoolArray:
    """Whether the receiver at ``b`` touches the ball at each point no later than the ball gets there.

    The ball is kicked from ``a`` at the speed chosen for the point; a point the
    ball cannot reach is out.

    Args:
        a: Passers, shape ``(..., 2)``, broadcasting against ``points``.
        b: Receivers, shape ``(..., 2)``, broadcasting against ``points``.
        points: Points, shape ``(..., 2)``.
        physics: The realistic physics.

    Returns:
        Booleans, the broadcast shape without the last axis.

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> reaches([0, 0], [4, 0], [[4, 0], [8, 0], [10, 0]], PHYSICS["realistic"]).tolist()
        [True, True, False]
    """
    a_, b_, p_ = _f(a), _f(b), _f(points)
    d_ball = np.hypot(p_[..., 0] - a_[..., 0], p_[..., 1] - a_[..., 1])
    v0, ok = physics.kick_speed(d_ball)
    t_ball = physics.ball_time(d_ball, v0)
    t_recv = physics.receiver_time(np.hypot(p_[..., 0] - b_[..., 0], p_[..., 1] - b_[..., 1]))
    out: BoolArray = ok & (t_recv <= t_ball)
    return out


def reach_edges(
    a: ArrayLike, b: ArrayLike, physics: RealisticPhysics, angles: int, steps: int = REACH_STEPS
) -> FloatArray:
    """The edge of each receiver's reach region along ``angles`` rays from it, by bisection.

    Ray ``j`` leaves ``B`` at the angle ``2 pi j / angles``. Its search interval
    ``[0, hi]`` ends where the ray leaves the ball's reach (``|AP| =
    reach(v_kick_max)``, closed form, less 1e-12 of it so that rounding keeps
    ``hi`` inside). A scan of :data:`REACH_SCAN` evenly spaced points finds the
    first one out of time (the condition of :func:`reaches`, in a closed form
    fused for speed); if none is, the edge is ``hi``. Otherwise the bracket
    between it and the point before is cut the same way ``steps`` more times
    (a section into 16 is four bisection steps in one numpy pass), keeping the
    last point in time: the edge is at most ``hi / REACH_SCAN**(steps + 1)``
    short of the crossing and never past it. All rays of all receivers are
    searched at once.

    Along a ray the condition holds on one interval from ``B`` while the ball
    arrives at least as fast as a robot runs (``v_max``; past the receiver's
    touch distance its time then grows faster than the ball's): with the
    default physics over the first 20 m of the ball's path (the capped kick
    arrives at 2.09 m/s there). Near the end of its reach the ball crawls and a
    receiver running after it is in time again; the scan keeps the first
    interval (a gap narrower than ``hi / REACH_SCAN`` may be missed, and
    :func:`reach_candidates` drops any sample that is not in time).

    Args:
        a: Passers, shape ``(..., 2)``, broadcasting against ``b``.
        b: Receivers, shape ``(..., 2)``.
        physics: The realistic physics.
        angles: Number of rays ``n_a >= 0``.
        steps: Refining sections after the first scan (each worth four bisection steps; over
            many rays each is done as four probes of one point, see ``_PROBE_ABOVE``).

    Returns:
        Edge radii from ``B``, shape ``(..., angles)``, m (0 for a receiver beyond the ball's reach).

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> p = PHYSICS["realistic"]
        >>> e = float(reach_edges([0, 0], [[4, 0]], p, angles=1, steps=40)[0, 0])
        >>> inside, outside = reaches([0, 0], [4, 0], [[4 + e, 0], [4 + e + 1e-9, 0]], p)
        >>> bool(inside), bool(outside)
        (True, False)
    """
    ab2, proj, hi = _ray_spans(_f(a), _f(b), physics, int(angles))
    n = REACH_SCAN
    if n < 2 or n & (n - 1):
        raise ValueError(f"REACH_SCAN must be a power of 2, got {n}")
    clock = _clock(physics)
    grid = np.arange(1, n + 1, dtype=np.float64) / n
    # |AP|^2 = |AB|^2 + r (2 AB.u + r) for P = B + r u
    ab2_3, proj2_3 = ab2[..., None], 2.0 * proj[..., None]
    lo = np.zeros_like(hi)
    span = hi
    anywhere: BoolArray = np.ones(hi.shape, dtype=bool)
    probe = hi.size * n > _PROBE_ABOVE
    for step in range(int(steps) + 1):  # a fixed number of sections over every ray at once
        if step == 0 or not probe:
            r = lo[..., None] + span[..., None] * grid  # (..., n_a, n)
            out_of_time = clock.out_of_time_sq(ab2_3 + r * (proj2_3 + r), r)
            if step == 0:
                anywhere = np.asarray(out_of_time.any(axis=-1))  # else the whole ray to hi is in time
            else:
                out_of_time[..., -1] = True  # the bracket's end: out of time in the step before
            first = np.argmax(out_of_time, axis=-1)  # the first point out of time; the one before is in
        else:
            first = _first_out_by_bisection(clock, ab2, proj, lo, span, grid)
        lo = lo + span * (first / n)
        span = span / n
    out: FloatArray = np.where(anywhere, lo, hi)
    return out


def _ray_spans(
    a: FloatArray, b: FloatArray, physics: RealisticPhysics, angles: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``|AB|^2`` (..., 1), ``AB . u`` (..., n_a) and the length of each ray inside the ball's reach.

    The ray ``B + r u`` leaves the disk ``|AP| <= reach(v_kick_max)`` (less 1e-12 of it, so
    that rounding keeps the end inside) at ``r = sqrt(disc) - AB . u``; a ray that misses the
    disk (a receiver beyond the ball's reach) has length 0.
    """
    unit = ring_offsets(1, angles)  # (n_a, 2) unit vectors
    abx = (b[..., 0] - a[..., 0])[..., None]
    aby = (b[..., 1] - a[..., 1])[..., None]
    reach = float(physics.ball.reach(physics.v_kick_max)) * (1.0 - 1e-12)  # inside it after rounding
    proj = abx * unit[:, 0] + aby * unit[:, 1]  # (..., n_a)
    ab2 = abx * abx + aby * aby
    disc = proj * proj - ab2 + reach * reach
    hi: FloatArray = np.maximum(np.sqrt(np.maximum(disc, 0.0)) - proj, 0.0)
    hi[disc < 0.0] = 0.0  # the ray misses the ball's reach (a receiver beyond it)
    return ab2, proj, hi


def _first_out_by_bisection(
    clock: _Clock, ab2: FloatArray, proj: FloatArray, lo: FloatArray, span: FloatArray, grid: FloatArray
) -> IndexArray:
    """The index of the first of a section's points out of time, by bisection over them (many rays).

    The same point as scanning all ``n`` points at once and taking the first out of time (the
    same arithmetic), in ``log2(n)`` probes of one point per ray; the section's last point
    is out of time (it was in the step before).
    """
    n = grid.shape[0]
    proj2 = 2.0 * proj
    low = np.zeros(lo.shape, dtype=np.intp)
    high = np.full(lo.shape, n - 1, dtype=np.intp)  # the last point: out of time
    for _ in range(n.bit_length() - 1):
        mid = (low + high) // 2
        r1 = lo + span * grid[mid]
        out1 = clock.out_of_time_sq(ab2 + r1 * (proj2 + r1), r1)
        high = np.where(out1, mid, high)
        low = np.where(out1, low, mid + 1)
    return low


class _Clock:
    """The realistic time condition with the physics' constants folded in (the hot loop of the search).

    :meth:`in_time` is :func:`reaches` for a point at ``(px, py)`` from the passer and ``r`` from
    the receiver, written out: the chosen kick's travel time in closed form (uncapped, it arrives
    at exactly ``v_receive``, sliding up to ``d_sw`` and rolling beyond; capped past ``d_cap``),
    and the receiver's reaction, acceleration and cruise without branches. The receiver runs as
    our robots do (``robot``); :meth:`opponent_time` times an opponent (``opponent_robot``,
    ``delay_opponent``).
    """

    def __init__(self, p: RealisticPhysics) -> None:
        ball, robot = p.ball, p.robot
        self.a_s, self.a_r, self.k, self.vr = ball.acc_slide, ball.acc_roll, ball.k_switch, p.v_receive
        self.big_k = self.k**2 + (1.0 - self.k**2) * self.a_r / self.a_s
        self.alpha = (self.k - 1.0) / self.a_s - self.k / self.a_r  # rolling arrival: alpha v0 + vr / a_r
        self.d_sw = self.vr**2 * (1.0 / self.k**2 - 1.0) / (-2.0 * self.a_s)  # uncapped: arrives sliding
        self.vmax = p.v_kick_max
        self.v1 = self.k * self.vmax
        self.t1 = (self.v1 - self.vmax) / self.a_s
        self.d1 = (self.v1**2 - self.vmax**2) / (2.0 * self.a_s)
        self.reach = float(ball.reach(self.vmax))
        self.d_cap = float(
            (self.vmax**2 - self.vr**2) / (-2.0 * self.a_s)
            if self.vr >= self.v1
            else self.d1 + (self.v1**2 - self.vr**2) / (-2.0 * self.a_r)
        )  # the chosen kick is the cap beyond it
        # the inverse of the chosen kick's travel time (ball_distance_by)
        self.t_sw = self.vr * (1.0 / self.k - 1.0) / -self.a_s  # uncapped kicks arrive sliding until then
        sliding_cap = (self.vr - self.vmax) / self.a_s
        rolling_cap = self.t1 + (self.vr - self.v1) / self.a_r
        # when the capped kick arrives at v_receive: later arrivals are capped kicks
        self.t_cap = float(sliding_cap if self.vr >= self.v1 else rolling_cap)
        self.c_roll = self.vr / self.a_r
        beta = (self.k**2 - 1.0) / (2.0 * self.a_s) - self.k**2 / (2.0 * self.a_r)
        self.beta_alpha2 = beta / self.alpha**2
        self.gamma = self.vr**2 / (2.0 * self.a_r)
        self.t_stop = self.t1 - self.v1 / self.a_r
        self.reach2 = self.reach * self.reach
        self.delay, self.touch = p.delay_receiver, p.touch
        self.a_max, self.v_top = robot.a_max, robot.v_max
        self.d_acc = 0.5 * robot.v_max**2 / robot.a_max
        theirs = p.opponent_robot
        self.delay_opp = p.delay_opponent
        self.a_opp, self.v_opp = theirs.a_max, theirs.v_max
        self.d_acc_opp = 0.5 * theirs.v_max**2 / theirs.a_max

    def ball_time(self, d: FloatArray) -> FloatArray:
        """The travel time of the kick chosen for ``d`` (``inf`` beyond the ball's reach), s.

        Each phase decelerates uniformly, so its time is its change of speed over its
        deceleration; uncapped, the ball arrives at exactly ``v_receive``.
        """
        vr = self.vr
        # both roots' arguments are positive for d >= 0 (decelerations are negative)
        t_slide = (vr - np.sqrt(vr * vr - 2.0 * self.a_s * d)) / self.a_s
        t_roll = self.alpha * np.sqrt((vr * vr - 2.0 * self.a_r * d) / self.big_k) + vr / self.a_r
        t_ball: FloatArray = np.where(d <= self.d_sw, t_slide, t_roll)
        capped = d > self.d_cap
        if capped.any():
            dc = d[capped]
            sliding = dc <= self.d1
            v2 = np.where(
                sliding, self.vmax**2 + 2.0 * self.a_s * dc, self.v1**2 + 2.0 * self.a_r * (dc - self.d1)
            )
            v_end = np.sqrt(np.maximum(v2, 0.0))
            t_cap = np.where(sliding, (v_end - self.vmax) / self.a_s, self.t1 + (v_end - self.v1) / self.a_r)
            t_ball[capped] = np.where(dc > self.reach, np.inf, t_cap)
        return t_ball

    def kick_speed(self, length: FloatArray) -> FloatArray:
        """The kick speed chosen for ``length`` (:meth:`RealisticPhysics.kick_speed`), m/s."""
        vr2 = self.vr * self.vr
        v0 = np.where(  # both arguments positive for length >= 0
            length <= self.d_sw,
            np.sqrt(vr2 - 2.0 * self.a_s * length),
            np.sqrt((vr2 - 2.0 * self.a_r * length) / self.big_k),
        )
        out: FloatArray = np.minimum(v0, self.vmax)
        return out

    def kick(self, d: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
        """:func:`kick_of`: kick speed, ball time and receive speed for ``d``, and whether it gets there."""
        v0 = self.kick_speed(d)
        ok: BoolArray = d <= self.reach
        capped = d > self.d_cap
        v2 = np.where(
            d <= self.d1, self.vmax**2 + 2.0 * self.a_s * d, self.v1**2 + 2.0 * self.a_r * (d - self.d1)
        )
        v_recv = np.where(capped, np.sqrt(np.maximum(v2, 0.0)), self.vr)
        return v0, self.ball_time(d), np.where(ok, v_recv, 0.0), ok

    def kick_time(self, length: FloatArray, d: FloatArray, v0: FloatArray | None = None) -> FloatArray:
        """Time of the kick chosen for ``length`` to travel ``d`` (broadcast), s (past its reach: inf).

        ``v0``, when given, is that kick's speed (:meth:`kick_speed` of ``length``), computed once.
        """
        if v0 is None:
            v0 = self.kick_speed(length)
        v1 = self.k * v0
        t1 = (v1 - v0) / self.a_s
        d1 = (v1 * v1 - v0 * v0) / (2.0 * self.a_s)
        reach = d1 - v1 * v1 / (2.0 * self.a_r)
        sliding = d <= d1
        v2 = np.where(sliding, v0 * v0 + 2.0 * self.a_s * d, v1 * v1 + 2.0 * self.a_r * (d - d1))
        v_end = np.sqrt(np.maximum(v2, 0.0))
        t = np.where(sliding, (v_end - v0) / self.a_s, t1 + (v_end - v1) / self.a_r)
        out: FloatArray = np.where(d > reach, np.inf, t)
        return out

    def robot_time(self, d: FloatArray, delay: float) -> FloatArray:
        """Our robot's time to touch a ball ``d`` from its centre (:meth:`RealisticPhysics.robot_time`)."""
        return self._run_time(d, delay, self.a_max, self.v_top, self.d_acc)

    def opponent_time(self, d: FloatArray) -> FloatArray:
        """An opponent's time to touch a ball ``d`` from its centre (``RealisticPhysics.opponent_time``)."""
        return self._run_time(d, self.delay_opp, self.a_opp, self.v_opp, self.d_acc_opp)

    def _run_time(self, d: FloatArray, delay: float, a_max: float, v_top: float, d_acc: float) -> FloatArray:
        """Time to touch a ball ``d`` away: ``delay``, then ``a_max`` up to ``v_top`` (at ``d_acc``)."""
        run = np.maximum(d - self.touch, 0.0)
        t: FloatArray = delay + np.sqrt(2.0 * np.minimum(run, d_acc) / a_max)
        t += np.maximum(run - d_acc, 0.0) / v_top
        return t

    def ball_distance_by(self, t: FloatArray) -> FloatArray:
        """The farthest distance its chosen kick reaches within ``t``: the inverse of :meth:`ball_time`.

        The travel time of the chosen kick grows with the distance, so ``t_robot <= ball_time(d)``
        exactly when ``ball_distance_by(t_robot) <= d``. Uncapped kicks arrive at ``v_receive``:
        sliding all the way, ``d = vr t - a_s t^2 / 2``; rolling at the end, ``d = beta v0^2 + gamma``
        with ``v0 = (t - vr / a_r) / alpha``. Past the cap it is the capped kick's own distance by
        ``t``, which stops growing when that ball stops (at :attr:`reach`). Piecewise polynomial:
        no square root, which makes the search's inner loop cheaper.
        """
        p1 = t * (self.vr - 0.5 * self.a_s * t)
        u = t - self.c_roll
        p2 = self.beta_alpha2 * (u * u) + self.gamma
        tc = np.minimum(t, self.t_stop)
        w = tc - self.t1
        sliding = tc * (self.vmax + 0.5 * self.a_s * tc)
        pc = np.where(tc <= self.t1, sliding, self.d1 + w * (self.v1 + 0.5 * self.a_r * w))
        out: FloatArray = np.where(t <= self.t_cap, np.where(t <= self.t_sw, p1, p2), pc)
        return out

    def out_of_time_sq(self, d2: FloatArray, r: FloatArray) -> BoolArray:
        """``~in_time(sqrt(d2), r)`` through :meth:`ball_distance_by` (squared distances; rounding aside)."""
        reach = self.ball_distance_by(self.robot_time(r, self.delay))
        out: BoolArray = reach * reach > d2
        out |= d2 > self.reach2
        return out

    def in_time(self, d: FloatArray, r: FloatArray) -> BoolArray:
        """Whether a receiver ``r`` away touches the ball ``d`` from the passer in time."""
        ok: BoolArray = self.robot_time(r, self.delay) <= self.ball_time(d)
        ok &= d <= self.reach
        return ok


@functools.lru_cache(maxsize=8)
def _clock(physics: RealisticPhysics) -> _Clock:
    return _Clock(physics)


def reach_candidates(
    a: ArrayLike, b: ArrayLike, physics: RealisticPhysics, radii: int, angles: int
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Candidate pass points inside the realistic reach region, the region's edge, and which are in time.

    For each receiver: ``B`` itself, the mean of the edge points, then
    ``B + (i / n_r) e_j (cos a_j, sin a_j)`` for ``i = 1..n_r`` (outer loop)
    and the rays ``j`` of :func:`reach_edges` (inner loop): ``2 + n_r n_a``
    points, the count of :func:`fuzzypass.geometry.candidate_points`.

    Args:
        a: Passers, shape ``(..., 2)``, broadcasting against ``b``.
        b: Receivers, shape ``(..., 2)``.
        physics: The realistic physics.
        radii: Rings ``n_r >= 0``.
        angles: Rays ``n_a >= 0``.

    Returns:
        ``(candidates (..., 2 + n_r n_a, 2), edge points (..., n_a, 2), in_time (..., 2 + n_r n_a))``;
        ``in_time`` is :func:`reaches` of every candidate (``B`` always counts; in the fused form
        of :func:`reach_edges`, which agrees with it but for rounding on the edge).

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> cand, edge, ok = reach_candidates([0, 0], [[4, 0]], PHYSICS["realistic"], 4, 16)
        >>> cand.shape, edge.shape, bool(ok.all())
        ((1, 66, 2), (1, 16, 2), True)
    """
    if isinstance(radii, bool) or isinstance(angles, bool) or radii < 0 or angles < 0:
        raise ValueError(f"radii and angles must be non-negative integers, got {radii}, {angles}")
    a_, b_ = _f(a), _f(b)
    unit = ring_offsets(1, int(angles))
    r = reach_edges(a_, b_, physics, angles)  # (..., n_a)
    edge = b_[..., None, :] + r[..., None] * unit  # (..., n_a, 2)
    batch = np.broadcast_shapes(a_.shape[:-1], b_.shape[:-1])
    out = np.empty((*batch, 2 + radii * angles, 2))
    out[..., 0, :] = b_
    out[..., 1, :] = edge.mean(axis=-2) if angles else b_
    frac = np.arange(1, radii + 1, dtype=np.float64) / max(radii, 1)
    rings = b_[..., None, None, :] + (frac[:, None, None] * (r[..., None, :, None] * unit))
    out[..., 2:, :] = rings.reshape((*batch, radii * angles, 2))
    ap = out - a_[..., None, :]
    bp = out - b_[..., None, :]
    ok = ~_clock(physics).out_of_time_sq(
        ap[..., 0] * ap[..., 0] + ap[..., 1] * ap[..., 1], np.hypot(bp[..., 0], bp[..., 1])
    )
    ok[..., 0] = True
    return out, edge, ok
