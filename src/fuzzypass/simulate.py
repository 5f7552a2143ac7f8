"""Pass outcomes: does the ball arrive? The outcome model of ``pass-model.md``.

The ball leaves the passer ``A`` toward the pass point with a Gaussian
direction error (sigma 2 degrees by default) and runs at constant speed
``Vb``. Every robot runs at ``Vp`` from where it stands; a robot at ``R``
reaches the ball at the earliest ``t >= 0`` with ``|R - P(t)| <= Vp t + r``
(``P(t)`` the ball, ``r`` robot radius + ball radius). That is a quadratic in
``t``, solved in closed form for every robot, pass and kick at once. If an
opponent reaches the ball before the receiver does and before it leaves the
field, the pass is intercepted; else, if the receiver reaches it on the
field, it is completed; else it went out.

Under :class:`~fuzzypass.physics.RealisticPhysics` (``physics="realistic"``)
the passer kicks at :meth:`~fuzzypass.physics.RealisticPhysics.kick_speed`
for the pass point's distance, the ball slides, rolls and stops along its
line, and each robot (from rest, after its reaction delay) touches it at the
earliest ``t`` with ``|R - P(t)| <= rho(t)``, ``rho`` the robot's distance
covered by ``t`` plus the touch distance: see :func:`realistic_reach_times`
for the method and its error bound. A ball that comes to rest on the field
before anyone touches it is :data:`STOPPED`.

Example:
    >>> import fuzzypass
    >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 0, "y": 0},
    ...   {"id": 2, "x": 4, "y": 0}], "opponents": [{"id": 1, "x": 2, "y": 0.05}],
    ...   "possessor": 1}''')
    >>> simulate_pass(s, 2, (4, 0), rng=0).outcome   # an opponent on the line
    'intercepted'
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzypass.model import KICK_SIGMA_DEG, PassModel, get_model
from fuzzypass.physics import PaperPhysics, Physics, RealisticPhysics, get_physics, resolve_physics
from fuzzypass.util import BoolArray, FloatArray, IndexArray, IntArray, generator
from fuzzypass.world import BALL_RADIUS, ROBOT_RADIUS, Field, Scenario, Speeds

__all__ = [
    "CAPTURE_RADIUS",
    "COMPLETED",
    "INTERCEPTED",
    "KICK_SIGMA_DEG",
    "OUT",
    "STOPPED",
    "KickOutcomes",
    "PassResult",
    "RobotRun",
    "exit_times",
    "reach_times",
    "realistic_reach_times",
    "simulate_kicks",
    "simulate_pass",
]

#: A robot controls the ball within robot radius + ball radius.
CAPTURE_RADIUS = ROBOT_RADIUS + BALL_RADIUS
#: Outcome codes of :class:`KickOutcomes` (:data:`STOPPED` only under realistic physics:
#: the ball came to rest on the field before any robot touched it).
COMPLETED, INTERCEPTED, OUT, STOPPED = 0, 1, 2, 3
OUTCOME_NAMES = ("completed", "intercepted", "out", "stopped")
#: Bisection steps of :func:`realistic_reach_times` where its Illinois steps left a wide bracket.
BISECTION_STEPS = 24
#: Illinois steps before bisection finds when a robot first reaches the ball's line ahead of it.
ILLINOIS_STEPS = 12
#: Bracket width (s) at which the Illinois steps stop needing a bisection.
ROOT_TOLERANCE = 1e-7
#: Robot-kicks per block of a realistic simulation (blocks that stay in the cache run fastest).
REALISTIC_BLOCK = 1 << 15
#: Coarse steps of the chase of :func:`realistic_reach_times` (they prove where no touch can be).
CHASE_COARSE = 8
#: Grid steps over the chase of :func:`realistic_reach_times` (see its error bound).
CHASE_STEPS = 32
#: The chase grid is denser near its start (step j ends at (j / CHASE_STEPS) ** CHASE_POWER of the way).
CHASE_POWER = 2


def reach_times(
    robots: ArrayLike,
    a: ArrayLike,
    v: ArrayLike,
    robot_speed: float,
    capture: float = CAPTURE_RADIUS,
) -> FloatArray:
    """Earliest time each robot reaches a ball moving from ``a`` with velocity ``v``.

    Solves ``|R - A - v t| <= Vp t + r`` for the smallest ``t >= 0``:
    ``(|v|^2 - Vp^2) t^2 - 2 (D.v + Vp r) t + (|D|^2 - r^2) <= 0`` with
    ``D = R - A``. The ball must be faster than the robot. ``inf`` where the
    robot never gets there; NaN robots (padding) never do.

    Args:
        robots: (..., m, 2) robot positions.
        a: (..., 2) where the ball starts.
        v: (..., K, 2) ball velocities (K kicks).
        robot_speed: ``Vp``.
        capture: ``r``.

    Returns:
        (..., K, m) times.

    Example:
        >>> reach_times([[[3.0, 1.0]]], [[0.0, 0.0]], [[[1.0, 0.0]]], 0.5, 0.0).round(6)
        array([[[2.367007]]])
    """
    r = np.asarray(robots, dtype=float)
    a_ = np.asarray(a, dtype=float)
    v_ = np.asarray(v, dtype=float)
    dx = (r[..., 0] - a_[..., 0, None])[..., None, :]  # (..., 1, m)
    dy = (r[..., 1] - a_[..., 1, None])[..., None, :]
    vx = v_[..., 0, None]  # (..., K, 1)
    vy = v_[..., 1, None]
    quad = vx * vx + vy * vy - robot_speed * robot_speed  # > 0: ball faster
    half_b = dx * vx + dy * vy + robot_speed * capture  # (..., K, m)
    c = dx * dx + dy * dy - capture * capture  # (..., 1, m)
    disc = half_b * half_b - quad * c
    with np.errstate(invalid="ignore", divide="ignore"):
        root = np.sqrt(np.maximum(disc, 0.0))
        # The smaller root, written without cancellation: c / (b + sqrt(b^2 - ac)).
        t = c / (half_b + root)
    ok = (disc >= 0.0) & (half_b > 0.0)
    t = np.where(ok, t, np.inf)
    t = np.where(c <= 0.0, 0.0, t)  # already within reach
    return np.asarray(np.where(np.isnan(c), np.inf, t), dtype=float)


def exit_times(a: ArrayLike, v: ArrayLike, field: Field) -> FloatArray:
    """When a ball from ``a`` (..., 2) with velocity ``v`` (..., K, 2) leaves the field: (..., K).

    Example:
        >>> exit_times([[0.0, 0.0]], [[[2.0, 0.0], [0.0, -1.0]]], Field(10, 6, 1))
        array([[2.5, 3. ]])
    """
    a_ = np.asarray(a, dtype=float)[..., None, :]
    v_ = np.asarray(v, dtype=float)
    half = np.array([field.half_length, field.half_width])
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(v_ > 0, (half - a_) / v_, np.where(v_ < 0, (-half - a_) / v_, np.inf))
    return np.asarray(np.maximum(t.min(axis=-1), 0.0), dtype=float)


class _Race:
    """The ball and one robot per element (flat or broadcast arrays), in closed form, for root finding.

    The robot touches the ball at ``t`` when ``s - w <= along <= s + w``
    (:meth:`within` and :meth:`reached`); ``s`` is the ball's run, ``w`` the
    half-chord of the robot's reach disk on the ball's line (``-inf`` while the
    disk misses the line).
    """

    def __init__(
        self, physics: RealisticPhysics, delay: float, v0: FloatArray, along: FloatArray, h2: FloatArray
    ) -> None:
        ball, robot = physics.ball, physics.robot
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

    def reached(self, t: FloatArray) -> BoolArray:
        """``s + w >= along``: the ball has come within the reach disk's front on the line (only grows)."""
        s, w = self.sw(t)
        out: BoolArray = s + w >= self.along
        return out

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
) -> FloatArray:
    """Earliest time each robot touches a two-phase ball, up to ``t_end`` (``inf``: not by then).

    The ball runs from ``a`` along the unit vector ``u`` and has travelled
    ``s(t)`` (:meth:`~fuzzypass.physics.BallModel.distance`) at ``t``. A robot
    at ``R``, ``along = (R - A).u`` down the line and ``h`` off it, covers by
    ``t`` the disk of radius ``rho(t)`` (its :meth:`~fuzzypass.physics.RobotModel.distance`
    from rest after ``delay``, plus the touch distance), so it touches the ball
    when ``|s(t) - along| <= w(t) = sqrt(rho^2 - h^2)``. ``s`` and ``w`` never
    decrease, so the first time ``t_a`` with ``s + w >= along`` is bracketed
    between the time the reach disk first meets the line (closed form) and
    ``t_end``, and found by Illinois steps and then bisection where needed
    (time error at most ``max(ROOT_TOLERANCE, t_end / 2**BISECTION_STEPS)``,
    below 1e-6 s).
    Where the ball is then within reach (``s - w <= along``: the robot meets
    it from in front or from the side, nearly every kick) ``t_a`` is the
    answer. Otherwise the robot chases a ball that has passed it: a robot with
    ``s(t_a) - w(t_end) > along`` never catches it (both only grow), nor in a
    step ``[t_k, t_k+1]`` with ``s(t_k) - w(t_k+1) > along`` (a coarse grid of
    :data:`CHASE_COARSE` steps rules such steps out); from the first step not
    ruled out, the first ``t`` with ``s - w <= along`` is looked for on a grid
    of :data:`CHASE_STEPS` steps up to ``t_end`` (denser near its start, where
    the reach disk has just met the line and grows fastest across it) and
    refined (as ``t_a``) in the first step where it holds. So this is a vectorised time grid only in
    the chase, and that is its only approximate part: a touch is missed (or
    a later one found) only if the ball's lead ``s - w - along`` dips below 0
    and rises again within one grid step ``dt <= 2 (t_end - t_a) / CHASE_STEPS``,
    a graze at most ``(v0 + v_max) dt / 2`` deep; a touch found is exact to
    the root finder's error. Against a brute-force time stepping at 1 ms
    (``tests/test_simulate_realistic.py``), outcomes agree on more than 99.5%
    of random kicks (measured: 11,999 of 12,000 on four seeds; times within
    the reference's step where they agree).

    Args:
        robots: (..., m, 2) robot positions (NaN rows: absent, never reach).
        a: (..., 2) where the ball starts.
        u: (..., K, 2) unit directions of the ball.
        v0: (..., K) kick speeds.
        t_end: (..., K) when the ball leaves the field or stops (no touch after it).
        physics: The ball, the robots and the touch distance.
        delay: The robots' reaction delay, s.

    Returns:
        (..., K, m) times.

    Example:
        >>> from fuzzypass.physics import RealisticPhysics
        >>> p = RealisticPhysics(delay_receiver=0.0)
        >>> t = realistic_reach_times([[[3.0, 0.0], [-1.0, 0.0]]], [[0.0, 0.0]], [[[1.0, 0.0]]],
        ...                           [[4.0]], [[10.0]], p, 0.0)
        >>> t.round(4).tolist()               # ahead on the line; behind the passer: when the ball slows
        [[[0.7123, 5.3977]]]
        >>> ta = t[0, 0, 0]                   # they meet: ball run + robot run + touch = 3 m
        >>> round(float(p.ball.distance(4.0, ta) + p.robot.distance(ta, 0.0) + p.touch), 9)
        3.0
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
    race = _Race(physics, delay, v, along, h2)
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


@dataclass(frozen=True)
class KickOutcomes:
    """Outcomes of K kicks of each of a batch of passes.

    Attributes:
        outcome: (..., K) :data:`COMPLETED`, :data:`INTERCEPTED` or :data:`OUT`.
        interceptor: (..., K) index of the intercepting opponent (-1 if none).
        time: (..., K) when the pass ended: reception, interception or exit.
        point: (..., K, 2) where the ball was then.
        receiver_time: (..., K) when the receiver would reach the ball (inf: never).
        opponent_times: (..., K, m) when each opponent would reach it.
        velocity: (..., K, 2) the ball's velocity.
    """

    outcome: NDArray[np.int8]
    interceptor: IntArray
    time: FloatArray
    point: FloatArray
    receiver_time: FloatArray
    opponent_times: FloatArray
    velocity: FloatArray


def simulate_kicks(
    a: ArrayLike,
    receiver: ArrayLike,
    target: ArrayLike,
    opponents: ArrayLike,
    field: Field,
    speeds: Speeds,
    errors: ArrayLike,
    capture: float = CAPTURE_RADIUS,
    *,
    physics: Physics | str | None = None,
) -> KickOutcomes:
    """Simulate passes with given kick direction errors (vectorised over everything).

    Under the paper's physics (``physics=None``) the ball runs at
    ``speeds.ball`` and robots at ``speeds.robot``. Under realistic physics
    the kick speed is the physics' choice for the distance to ``target``
    (the passer aims there), robots react after their delays (the receiver's,
    the opponents') and touch at the physics' touch distance (``speeds`` and
    ``capture`` are then unused), and a ball that stops on the field untouched
    is :data:`STOPPED`.

    Args:
        a: (..., 2) passers.
        receiver: (..., 2) receivers.
        target: (..., 2) pass points the kicks aim at.
        opponents: (..., m, 2) opponents (NaN rows: absent).
        field: The field.
        speeds: Ball and robot speeds.
        errors: (..., K) direction errors in radians (broadcasting against the batch).
        capture: Capture radius.
        physics: The pass physics (the paper's when ``None``), or its name.

    Returns:
        The :class:`KickOutcomes` (``velocity`` is the ball's velocity at the kick).

    Example:
        >>> f, sp = Field(15, 10, 1.8), Speeds()
        >>> o = simulate_kicks([0, 0], [4, 0], [4, 0], np.zeros((0, 2)), f, sp, [0.0, 0.1])
        >>> o.outcome.tolist(), o.point.round(2).tolist()
        ([0, 0], [[2.92, 0.0], [2.94, 0.3]])
        >>> o = simulate_kicks([0, 0], [4, 0], [4, 0], np.zeros((0, 2)), f, sp, [0, 0.1], physics="realistic")
        >>> o.outcome.tolist(), o.point.round(2).tolist(), o.velocity.round(2).tolist()
        ([0, 0], [[2.92, 0.0], [2.94, 0.29]], [[4.56, 0.0], [4.54, 0.46]])
    """
    phys = get_physics(physics)
    a_ = np.asarray(a, dtype=float)
    b_ = np.asarray(receiver, dtype=float)
    c_ = np.asarray(target, dtype=float)
    o_ = np.asarray(opponents, dtype=float)
    e = np.asarray(errors, dtype=float)
    batch = np.broadcast_shapes(a_.shape[:-1], b_.shape[:-1], c_.shape[:-1], o_.shape[:-2], e.shape[:-1])
    a_ = np.broadcast_to(a_, (*batch, 2))
    b_ = np.broadcast_to(b_, (*batch, 2))
    c_ = np.broadcast_to(c_, (*batch, 2))
    o_ = np.broadcast_to(o_, (*batch, *o_.shape[-2:]))
    e = np.broadcast_to(e, (*batch, e.shape[-1]))
    heading = np.arctan2(c_[..., 1] - a_[..., 1], c_[..., 0] - a_[..., 0])[..., None] + e  # (..., K)
    if isinstance(phys, RealisticPhysics):
        return _realistic_kicks(a_, b_, c_, o_, field, heading, phys)
    v = speeds.ball * np.stack([np.cos(heading), np.sin(heading)], axis=-1)  # (..., K, 2)
    t_recv = reach_times(b_[..., None, :], a_, v, speeds.robot, capture)[..., 0]  # (..., K)
    t_opp = reach_times(o_, a_, v, speeds.robot, capture)  # (..., K, m)
    t_out = exit_times(a_, v, field)
    if t_opp.shape[-1]:
        who = np.argmin(t_opp, axis=-1)
        first = np.take_along_axis(t_opp, who[..., None], axis=-1)[..., 0]
    else:
        who = np.full(t_recv.shape, -1)
        first = np.full(t_recv.shape, np.inf)
    intercepted = (first < t_recv) & (first <= t_out)
    completed = ~intercepted & (t_recv <= t_out)
    outcome = np.where(intercepted, INTERCEPTED, np.where(completed, COMPLETED, OUT)).astype(np.int8)
    time = np.where(intercepted, first, np.where(completed, t_recv, t_out))
    point = a_[..., None, :] + v * time[..., None]
    return KickOutcomes(
        outcome=outcome,
        interceptor=np.where(intercepted, who, -1).astype(np.int64),
        time=time,
        point=point,
        receiver_time=t_recv,
        opponent_times=t_opp,
        velocity=v,
    )


def _realistic_kicks(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    o: FloatArray,
    field: Field,
    heading: FloatArray,
    phys: RealisticPhysics,
) -> KickOutcomes:
    """:func:`simulate_kicks` under realistic physics (broadcast arrays, ``heading`` (..., K)).

    The passes go in blocks of about :data:`REALISTIC_BLOCK` robot-kicks: the
    root finding makes many passes over its arrays, and blocks that stay in
    the processor's cache run about twice as fast as one large batch.
    """
    batch, k, m = heading.shape[:-1], heading.shape[-1], o.shape[-2]
    n = math.prod(batch)
    rows = max(1, REALISTIC_BLOCK // max(1, k * (m + 1)))
    if n <= rows:
        return _realistic_block(a, b, c, o, field, heading, phys)
    a2, b2, c2, o2, h2 = (
        a.reshape(n, 2),
        b.reshape(n, 2),
        c.reshape(n, 2),
        o.reshape(n, m, 2),
        heading.reshape(n, k),
    )
    parts = [
        _realistic_block(
            a2[i : i + rows],
            b2[i : i + rows],
            c2[i : i + rows],
            o2[i : i + rows],
            field,
            h2[i : i + rows],
            phys,
        )
        for i in range(0, n, rows)
    ]

    def join(name: str) -> Any:
        whole = np.concatenate([getattr(p, name) for p in parts])
        return whole.reshape(*batch, *whole.shape[1:])

    return KickOutcomes(*(join(f.name) for f in dataclasses.fields(KickOutcomes)))


def _realistic_block(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    o: FloatArray,
    field: Field,
    heading: FloatArray,
    phys: RealisticPhysics,
) -> KickOutcomes:
    """One block of :func:`_realistic_kicks`."""
    u = np.stack([np.cos(heading), np.sin(heading)], axis=-1)  # (..., K, 2)
    v0, _ = phys.kick_speed(np.hypot(c[..., 0] - a[..., 0], c[..., 1] - a[..., 1]))
    v0k = np.broadcast_to(v0[..., None], heading.shape)
    s_out = exit_times(a, u, field)  # unit speed: the distance to the field's edge
    reach = phys.ball.reach(v0k)
    goes_out = s_out <= reach
    t_end = phys.ball.time_to(v0k, np.minimum(s_out, reach))
    t_recv = realistic_reach_times(b[..., None, :], a, u, v0k, t_end, phys, phys.delay_receiver)[..., 0]
    t_opp = realistic_reach_times(o, a, u, v0k, t_end, phys, phys.delay_opponent)
    if t_opp.shape[-1]:
        who = np.argmin(t_opp, axis=-1)
        first = np.take_along_axis(t_opp, who[..., None], axis=-1)[..., 0]
    else:
        who = np.full(t_recv.shape, -1)
        first = np.full(t_recv.shape, np.inf)
    intercepted = np.isfinite(first) & (first < t_recv)
    completed = ~intercepted & np.isfinite(t_recv)
    ended = np.where(goes_out, OUT, STOPPED)
    outcome = np.where(intercepted, INTERCEPTED, np.where(completed, COMPLETED, ended)).astype(np.int8)
    time = np.where(intercepted, first, np.where(completed, t_recv, t_end))
    point = a[..., None, :] + u * phys.ball.distance(v0k, time)[..., None]
    return KickOutcomes(
        outcome=outcome,
        interceptor=np.where(intercepted, who, -1).astype(np.int64),
        time=time,
        point=point,
        receiver_time=t_recv,
        opponent_times=t_opp,
        velocity=u * v0k[..., None],
    )


@dataclass(frozen=True)
class RobotRun:
    """How a robot moves during a pass (for the animation).

    Attributes:
        side: ``"team"`` or ``"opponents"``.
        id: The robot's id.
        start: ``(x, y)`` where it stands.
        target: ``(x, y)`` where it runs (its earliest reach point on the ball's path).
        reach_time: When it gets within capture distance (``None``: never).
    """

    side: Literal["team", "opponents"]
    id: int
    start: tuple[float, float]
    target: tuple[float, float]
    reach_time: float | None


@dataclass(frozen=True)
class PassResult:
    """One simulated pass.

    Attributes:
        outcome: ``"completed"``, ``"intercepted"`` or ``"out"``.
        receiver: The intended receiver's id.
        interceptor: The intercepting opponent's id, or ``None``.
        time: When the pass ended (s).
        point: ``(x, y)`` of the ball then (the receive point when completed).
        kick_error_deg: The direction error of this kick, degrees.
        start: ``(x, y)`` where the ball started.
        velocity: ``(vx, vy)`` of the ball.
        runs: Every robot that runs: the receiver and all opponents.
        seed: The seed used, when one was given.
        physics: The physics of the kick (``None``: the paper's, the ball at
            constant velocity). Under realistic physics the ball slows down
            along ``velocity``: its run after ``t`` s is
            ``physics.ball.distance(|velocity|, t)``.
    """

    outcome: str
    receiver: int
    interceptor: int | None
    time: float
    point: tuple[float, float]
    kick_error_deg: float
    start: tuple[float, float]
    velocity: tuple[float, float]
    runs: tuple[RobotRun, ...]
    seed: int | None
    physics: RealisticPhysics | None = None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly dict (with ``"physics"``, the scene file's object, under realistic physics)."""
        extra = {} if self.physics is None else {"physics": self.physics.to_dict()}
        return {
            "outcome": self.outcome,
            "receiver": self.receiver,
            "interceptor": self.interceptor,
            "time": self.time,
            "point": list(self.point),
            "kick_error_deg": self.kick_error_deg,
            "start": list(self.start),
            "velocity": list(self.velocity),
            "runs": [
                {
                    "side": r.side,
                    "id": r.id,
                    "start": list(r.start),
                    "target": list(r.target),
                    "reach_time": r.reach_time,
                }
                for r in self.runs
            ],
            "seed": self.seed,
            **extra,
        }


def simulate_pass(
    scenario: Scenario,
    receiver: int,
    pass_point: ArrayLike | None,
    rng: int | np.random.Generator,
    *,
    kick_sigma_deg: float | None = None,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
) -> PassResult:
    """Kick one pass and see what happens.

    Args:
        scenario: The scene.
        receiver: The teammate the pass is for.
        pass_point: Where the pass is aimed (the receiver's spot when ``None``).
        rng: A seed or a numpy Generator (the kick error is drawn from it).
        kick_sigma_deg: Standard deviation of the direction error (the model's
            default when ``None``).
        model: The pass model (:data:`~fuzzypass.model.PAPER` when ``None``).
        physics: The pass physics or its name, as in :func:`fuzzypass.plan`
            (:func:`~fuzzypass.physics.resolve_physics`): ``None`` is the scene's own
            (:attr:`~fuzzypass.world.Scenario.physics`) if it names one, else the paper's; a
            name keeps the scene's parameters when the scene names that model.

    Returns:
        The :class:`PassResult`, with each robot's run for an animation
        (``outcome`` may be ``"stopped"`` under realistic physics).

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 0, "y": 0},
        ...   {"id": 2, "x": 4, "y": 0}], "opponents": [], "possessor": 1}''')
        >>> r = simulate_pass(s, 2, (4, 0), rng=0, physics="realistic")
        >>> r.outcome, round(r.time, 3), [round(v, 2) for v in r.velocity], r.to_dict()["physics"]["model"]
        ('completed', 0.868, [4.56, 0.0], 'realistic')

    Raises:
        ValueError: ``receiver`` is not a teammate of the possessor.
    """
    ids, b = scenario.receivers
    hit = np.flatnonzero(ids == receiver)
    if hit.size == 0:
        raise ValueError(f"receiver: {receiver} is not a teammate of the possessor")
    bi = b[hit[0]]
    sigma = get_model(model).kick_sigma_deg if kick_sigma_deg is None else kick_sigma_deg
    c = bi if pass_point is None else np.asarray(pass_point, dtype=float).reshape(2)
    if not np.all(np.isfinite(c)) or not math.isfinite(sigma) or sigma < 0:
        raise ValueError("pass_point and kick_sigma_deg must be finite (sigma >= 0)")
    sigma = float(sigma) + 0.0  # -0.0 is 0 (numpy would refuse it as a negative scale)
    seed = int(rng) if isinstance(rng, int | np.integer) and not isinstance(rng, bool) else None
    gen = generator(rng)
    err = gen.normal(0.0, math.radians(sigma), size=1)
    a = scenario.possessor_xy
    phys = resolve_physics(physics, scenario.physics)
    res = simulate_kicks(a, bi, c, scenario.opponent_xy, scenario.field, scenario.speeds, err, physics=phys)
    v = res.velocity[0]
    outcome = OUTCOME_NAMES[int(res.outcome[0])]
    end = float(res.time[0])
    runs = [_run("team", int(receiver), bi, a, v, float(res.receiver_time[0]), end, phys)]
    for j, (oid, oxy) in enumerate(zip(scenario.opponent_ids, scenario.opponent_xy, strict=True)):
        runs.append(_run("opponents", int(oid), oxy, a, v, float(res.opponent_times[0, j]), end, phys))
    who = int(res.interceptor[0])
    return PassResult(
        outcome=outcome,
        receiver=int(receiver),
        interceptor=int(scenario.opponent_ids[who]) if who >= 0 else None,
        time=end,
        point=(float(res.point[0, 0]), float(res.point[0, 1])),
        kick_error_deg=float(math.degrees(err[0])),
        start=(float(a[0]), float(a[1])),
        velocity=(float(v[0]), float(v[1])),
        runs=tuple(runs),
        seed=seed,
        physics=phys if isinstance(phys, RealisticPhysics) else None,
    )


def _run(
    side: Literal["team", "opponents"],
    rid: int,
    xy: FloatArray,
    a: FloatArray,
    v: FloatArray,
    reach: float,
    end: float,
    physics: Physics,
) -> RobotRun:
    # A robot heads for where it meets the ball; one that never can heads for the ball's last spot.
    t = reach if math.isfinite(reach) else end
    if isinstance(physics, PaperPhysics):
        target = a + v * t
    else:
        speed = math.hypot(float(v[0]), float(v[1]))
        target = a + v / speed * float(physics.ball.distance(speed, t))
    return RobotRun(
        side=side,
        id=rid,
        start=(float(xy[0]), float(xy[1])),
        target=(float(target[0]), float(target[1])),
        reach_time=reach if math.isfinite(reach) else None,
    )
