"""The earliest touch of a slowing ball under realistic physics: :func:`realistic_reach_times`.

The ball runs from the passer ``A`` along the unit vector ``u`` and has travelled ``s(t)``
(:meth:`~fuzzypass.physics.BallModel.distance`) at ``t``. A robot at ``R``, ``along = (R - A).u``
down the line and ``h`` off it, covers by ``t`` the disk of radius ``rho(t)`` (its
:meth:`~fuzzypass.physics.RobotModel.distance` from rest after its reaction delay, plus the touch
distance), so it touches the ball when ``|s(t) - along| <= w(t) = sqrt(rho^2 - h^2)``.

``s`` and ``w`` never decrease, so the first time ``t_a`` with ``s + w >= along`` is bracketed
between the time the reach disk first meets the line (closed form) and ``t_end`` (when the ball
leaves the field or stops), and found by Illinois steps and then bisection where needed (time error
at most ``max(ROOT_TOLERANCE, t_end / 2**BISECTION_STEPS)``, below 1e-6 s). Where the ball is then
within reach (``s - w <= along``: the robot meets it from in front or from the side, nearly every
kick) ``t_a`` is the answer.

Otherwise the robot chases a ball that has passed it: a robot with ``s(t_a) - w(t_end) > along``
never catches it (both only grow), nor in a step ``[t_k, t_k+1]`` with ``s(t_k) - w(t_k+1) > along``
(a coarse grid of :data:`CHASE_COARSE` steps rules such steps out); from the first step not ruled
out, the first ``t`` with ``s - w <= along`` is looked for on a grid of :data:`CHASE_STEPS` steps up
to ``t_end`` (denser near its start, where the reach disk has just met the line and grows fastest
across it) and refined (as ``t_a``) in the first step where it holds.

So this is a vectorised time grid only in the chase, and that is its only approximate part: a touch
is missed (or a later one found) only if the ball's lead ``s - w - along`` dips below 0 and rises
again within one grid step ``dt <= 2 (t_end - t_a) / CHASE_STEPS``, a graze at most
``(v0 + v_max) dt / 2`` deep; a touch found is exact to the root finder's error. Against a
brute-force time stepping at 1 ms (``tests/test_simulate_realistic.py``), outcomes agree on more than
99.5% of random kicks (measured: 11,999 of 12,000 on four seeds; times within the reference's step
where they agree).

The robots move as the given :class:`~fuzzypass.physics.RobotModel` does: the caller says whose
(ours for the receiver, :attr:`~fuzzypass.physics.RealisticPhysics.opponent_robot` for opponents).

Example:
    >>> from fuzzypass.physics import RealisticPhysics
    >>> p = RealisticPhysics()
    >>> t = realistic_reach_times([[[0.0, 2.0]]], [[0.0, 0.0]], [[[1.0, 0.0]]], [[3.0]], [[5.0]],
    ...                           p, 0.1, p.opponent_robot)
    >>> bool(np.isfinite(t).all())        # 2 m off the line: it gets there before the ball has gone by
    True
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.physics import RealisticPhysics, RobotModel
from fuzzypass.util import BoolArray, FloatArray, IndexArray

__all__ = [
    "BISECTION_STEPS",
    "CHASE_COARSE",
    "CHASE_POWER",
    "CHASE_STEPS",
    "ILLINOIS_STEPS",
    "ROOT_TOLERANCE",
    "realistic_reach_times",
]

#: Bisection steps of :func:`realistic_reach_times` where its Illinois steps left a wide bracket.
BISECTION_STEPS = 24
#: Illinois steps before bisection finds when a robot first reaches the ball's line ahead of it.
ILLINOIS_STEPS = 12
#: Bracket width (s) at which the Illinois steps stop needing a bisection.
ROOT_TOLERANCE = 1e-7
#: Coarse steps of the chase of :func:`realistic_reach_times` (they prove where no touch can be).
CHASE_COARSE = 8
#: Grid steps over the chase of :func:`realistic_reach_times` (see the error bound above).
CHASE_STEPS = 32
#: The chase grid is denser near its start (step j ends at (j / CHASE_STEPS) ** CHASE_POWER of the way).
CHASE_POWER = 2


class _Race:
    """The ball and one robot per element (flat or broadcast arrays), in closed form, for root finding.

    The robot touches the ball at ``t`` when ``s - w <= along <= s + w``; ``s`` is the
    ball's run, ``w`` the half-chord of the robot's reach disk on the ball's line
    (``-inf`` while the disk misses the line). :meth:`within` is the back half of
    the condition; the front half is found by :func:`_first_reach`.
    """

    def __init__(
        self,
        physics: RealisticPhysics,
        robot: RobotModel,
        delay: float,
        v0: FloatArray,
        along: FloatArray,
        h2: FloatArray,
    ) -> None:
        ball = physics.ball
        self.a1, self.a2 = ball.acc_slide, ball.acc_roll
        self.v0, self.along, self.h2 = v0, along, h2
        self.v1 = ball.k_switch * v0
        self.t1 = (self.v1 - v0) / self.a1
        self.d1 = (self.v1 * self.v1 - v0 * v0) / (2.0 * self.a1)
        self.t_stop = self.t1 - self.v1 / self.a2
        self.delay, self.touch = delay, physics.touch
        self.acc, self.v_max = robot.a_max, robot.v_max
        self.t_acc = robot.v_max / robot.a_max
        self.d_acc = 0.5 * robot.v_max * self.t_acc

    def sub(self, idx: tuple[IndexArray, ...]) -> _Race:
        """The elements at ``idx`` (flat)."""
        out = object.__new__(_Race)
        out.__dict__.update(self.__dict__)
        for name in ("v0", "along", "h2", "v1", "t1", "d1", "t_stop"):
            setattr(out, name, getattr(self, name)[idx])
        return out

    def sw(self, t: FloatArray, ndim: int = 0) -> tuple[FloatArray, FloatArray]:
        """``(s, w)`` at ``t`` (``ndim`` trailing axes added to the parameters)."""
        s, w2 = self.s_w2(t, ndim)
        w = np.where(w2 >= 0.0, np.sqrt(np.maximum(w2, 0.0)), -np.inf)
        return s, w

    def s_w2(self, t: FloatArray, ndim: int = 0) -> tuple[FloatArray, FloatArray]:
        """``(s, w**2)`` at ``t`` (``w**2 < 0`` while the reach disk misses the line)."""
        ex = (...,) + (None,) * ndim
        tt = np.minimum(t, self.t_stop[ex])
        tau = tt - self.t1[ex]
        s = np.where(
            tau <= 0.0,
            (self.v0[ex] + 0.5 * self.a1 * tt) * tt,
            self.d1[ex] + (self.v1[ex] + 0.5 * self.a2 * tau) * tau,
        )
        run = np.maximum(t - self.delay, 0.0)
        moved = np.where(
            run <= self.t_acc, 0.5 * self.acc * run * run, self.d_acc + self.v_max * (run - self.t_acc)
        )
        rho = moved + self.touch
        w2: FloatArray = rho * rho - self.h2[ex]
        return s, w2

    def within(self, t: FloatArray, ndim: int = 0) -> BoolArray:
        """``s - w <= along``: the ball is not past the reach disk's back on the line."""
        s, w = self.sw(t, ndim)
        out: BoolArray = s - w <= self.along[(...,) + (None,) * ndim]
        return out


def realistic_reach_times(
    robots: ArrayLike,
    a: ArrayLike,
    u: ArrayLike,
    v0: ArrayLike,
    t_end: ArrayLike,
    physics: RealisticPhysics,
    delay: float,
    robot: RobotModel,
) -> FloatArray:
    """Earliest time each robot touches a two-phase ball, up to ``t_end`` (``inf``: not by then).

    The ball runs from ``a`` along the unit vector ``u`` after a kick at ``v0``; by ``t`` a robot covers
    the disk of its :meth:`~fuzzypass.physics.RobotModel.distance` from rest after ``delay``, plus the
    touch distance, and touches the ball once the ball is inside it. How the earliest touch is found
    (root finding on the reach disk's front, a grid only in a chase) and its error bound: see
    :mod:`fuzzypass.realistic_reach`.

    Args:
        robots: (..., m, 2) robot positions (NaN rows: absent, never reach).
        a: (..., 2) where the ball starts.
        u: (..., K, 2) unit directions of the ball.
        v0: (..., K) kick speeds.
        t_end: (..., K) when the ball leaves the field or stops (no touch after it).
        physics: The ball and the touch distance.
        delay: The robots' reaction delay, s.
        robot: How the robots move (:attr:`~fuzzypass.physics.RealisticPhysics.robot` for ours,
            :attr:`~fuzzypass.physics.RealisticPhysics.opponent_robot` for the opponents).

    Returns:
        (..., K, m) times.

    Example:
        >>> from fuzzypass.physics import RealisticPhysics
        >>> p = RealisticPhysics(delay_receiver=0.0)
        >>> t = realistic_reach_times([[[3.0, 0.0], [-1.0, 0.0]]], [[0.0, 0.0]], [[[1.0, 0.0]]],
        ...                           [[4.0]], [[10.0]], p, 0.0, p.robot)
        >>> t.round(4).tolist()               # ahead on the line; behind the passer: when the ball slows
        [[[0.7123, 5.3977]]]
        >>> ta = t[0, 0, 0]                   # they meet: ball run + robot run + touch = 3 m
        >>> round(float(p.ball.distance(4.0, ta) + p.robot.distance(ta, 0.0) + p.touch), 9)
        3.0
        >>> from fuzzypass.physics import RobotModel
        >>> slow = RobotModel(a_max=1.5, v_max=2.2)   # a slower robot meets the ball later
        >>> bool(realistic_reach_times([[[3.0, 0.0]]], [[0.0, 0.0]], [[[1.0, 0.0]]], [[4.0]], [[10.0]],
        ...                            p, 0.0, slow)[0, 0, 0] > ta)
        True
    """
    r = np.asarray(robots, dtype=float)
    a_ = np.asarray(a, dtype=float)
    u_ = np.asarray(u, dtype=float)
    dx = (r[..., 0] - a_[..., 0, None])[..., None, :]  # (..., 1, m)
    dy = (r[..., 1] - a_[..., 1, None])[..., None, :]
    ux = u_[..., 0, None]  # (..., K, 1)
    uy = u_[..., 1, None]
    along = dx * ux + dy * uy  # (..., K, m)
    h2 = np.maximum(dx * dx + dy * dy - along * along, 0.0)
    v = np.broadcast_to(np.asarray(v0, dtype=float)[..., None], along.shape)
    end = np.broadcast_to(np.asarray(t_end, dtype=float)[..., None], along.shape)
    race = _Race(physics, robot, delay, v, along, h2)
    # at the kick the ball has not moved and a robot covers its touch distance only
    w2_0 = physics.touch * physics.touch - h2
    ahead_0 = (w2_0 >= 0.0) & (np.sqrt(np.maximum(w2_0, 0.0)) >= along)
    s_end, w_end = race.sw(end)
    ahead_end = s_end + w_end >= along
    t_a = np.where(ahead_0, 0.0, np.where(ahead_end, np.nan, np.inf))
    search = np.nonzero(np.isnan(t_a))
    if search[0].size:
        t_a[search] = _first_reach(race.sub(search), end[search])
    found = np.isfinite(t_a)
    t_safe = np.where(found, t_a, 0.0)
    s_a, w_a = race.sw(t_safe)
    caught = found & (s_a - w_a <= along)
    t = np.where(caught, t_a, np.inf)
    # a chase can succeed only if the ball's run at t_a is within the reach disk's back at t_end
    chase = np.nonzero(found & ~caught & (s_a - w_end <= along))
    if chase[0].size:
        t[chase] = _chase(race.sub(chase), t_a[chase], end[chase])
    return t


def _first_reach(race: _Race, end: FloatArray) -> FloatArray:
    """First ``t`` in ``(0, end]`` with ``s + w >= along`` (flat arrays, it holds at ``end``).

    ``s + w - along`` is continuous and never decreases from the time ``t_h``
    the reach disk first meets the line (closed form), so the root is
    bracketed in ``[t_h, end]``: Illinois steps (regula falsi that halves a
    stale end), then bisection where the bracket is still wider than
    :data:`ROOT_TOLERANCE`. The answer is the bracket's upper end: a time at
    which the condition holds.
    """
    h = np.sqrt(race.h2)
    gap = np.maximum(h - race.touch, 0.0)
    accel = np.sqrt(2.0 * np.minimum(gap, race.d_acc) / race.acc)
    t_h = race.delay + np.where(gap <= race.d_acc, accel, race.t_acc + (gap - race.d_acc) / race.v_max)
    a = np.minimum(np.where(h <= race.touch, 0.0, t_h), end)

    return _root(race, _ahead, a, end.copy())


def _ahead(race: _Race, t: FloatArray) -> FloatArray:
    """``s + w - along`` once the reach disk meets the line (continuous, never decreasing)."""
    s, w2 = race.s_w2(t)
    out: FloatArray = s + np.sqrt(np.maximum(w2, 0.0)) - race.along
    return out


def _behind(race: _Race, t: FloatArray) -> FloatArray:
    """``along + w - s``: ``>= 0`` while the ball is not past the back of the reach disk."""
    s, w2 = race.s_w2(t)
    out: FloatArray = race.along + np.sqrt(np.maximum(w2, 0.0)) - s
    return out


def _root(
    race: _Race, f: Callable[[_Race, FloatArray], FloatArray], a: FloatArray, b: FloatArray
) -> FloatArray:
    """A root of ``f`` bracketed in ``[a, b]`` with ``f(b) >= 0`` (``a`` itself where ``f(a) >= 0``).

    Illinois steps (regula falsi that halves a stale end's value), then
    bisection where the bracket is still wider than :data:`ROOT_TOLERANCE`;
    the answer is the bracket's upper end, where ``f >= 0``.
    """
    fa, fb = f(race, a), f(race, b)
    at_a = fa >= 0.0
    out = np.where(at_a, a, b)
    # Only the brackets still wider than the tolerance take further steps: each stops at its
    # own first narrow bracket (so its answer does not depend on the others in the batch), and
    # the rest are gathered, so converged ones cost nothing.
    act = np.flatnonzero(~at_a & (b - a > ROOT_TOLERANCE))
    race, a, b, fa, fb = race.sub((act,)), a[act], b[act], fa[act], fb[act]
    side = np.zeros(a.shape, dtype=np.int8)
    for _ in range(ILLINOIS_STEPS):
        if not act.size:
            break
        denom = fb - fa
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(denom > 0.0, b - fb * (b - a) / denom, 0.5 * (a + b))
        c = np.minimum(np.maximum(c, a), b)
        fc = f(race, c)
        pos = fc >= 0.0
        b, fb_new = np.where(pos, c, b), np.where(pos, fc, fb)
        a, fa_new = np.where(pos, a, c), np.where(pos, fa, fc)
        fa = np.where(pos & (side > 0), 0.5 * fa_new, fa_new)  # kept a twice: halve f(a)
        fb = np.where(~pos & (side < 0), 0.5 * fb_new, fb_new)  # kept b twice: halve f(b)
        side = np.where(pos, 1, -1).astype(np.int8)
        wide = b - a > ROOT_TOLERANCE
        n_wide = int(np.count_nonzero(wide))
        if n_wide < act.size:
            done = ~wide
            out[act[done]] = b[done]
            keep = np.flatnonzero(wide)
            act, race = act[keep], race.sub((keep,))
            a, b, fa, fb, side = a[keep], b[keep], fa[keep], fb[keep], side[keep]
    out[act] = b
    wide_idx = np.flatnonzero(b - a > ROOT_TOLERANCE)
    if wide_idx.size:
        sub = race.sub((wide_idx,))
        lo, hi = a[wide_idx], b[wide_idx]
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            ok = f(sub, mid) >= 0.0
            hi = np.where(ok, mid, hi)
            lo = np.where(ok, lo, mid)
        out[act[wide_idx]] = hi
    return np.asarray(out, dtype=float)


def _chase(race: _Race, t_a: FloatArray, end: FloatArray) -> FloatArray:
    """First ``t`` in ``(t_a, end]`` with ``s - w <= along`` (flat arrays).

    A coarse grid of :data:`CHASE_COARSE` steps first: ``s`` and ``w`` only grow,
    so ``s(t_k) - w(t_k+1) > along`` proves no touch in ``[t_k, t_k+1]``; robots
    with no step left never touch, the others are searched on a grid of
    :data:`CHASE_STEPS` steps from the first step left, then refined by :func:`_root`.
    """
    nc = CHASE_COARSE
    coarse = t_a[:, None] + (end - t_a)[:, None] * (np.arange(nc + 1) / nc)  # (c, nc + 1)
    s_c, w_c = race.sw(coarse, 1)
    may = s_c[:, :-1] - w_c[:, 1:] <= race.along[:, None]  # a touch may lie in step k
    out = np.full(t_a.shape, np.inf)
    left = np.nonzero(may.any(axis=1))[0]
    if not left.size:
        return out
    race = race.sub((left,))
    start = coarse[left, np.argmax(may[left], axis=1)]
    stop = end[left]
    n = CHASE_STEPS
    grid = start[:, None] + (stop - start)[:, None] * (np.arange(1, n + 1) / n) ** CHASE_POWER  # (c, n)
    hit = race.within(grid, 1)
    anyhit = hit.any(axis=1)
    j = np.argmax(hit, axis=1)
    rows = np.arange(grid.shape[0])
    hi = grid[rows, j]
    lo = np.where(j > 0, grid[rows, np.maximum(j - 1, 0)], start)
    out[left] = np.where(anyhit, _root(race, _behind, lo, hi), np.inf)
    return out
