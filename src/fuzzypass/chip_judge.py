"""The judge of a chip pass: a ball that flies over robots, hops and rolls, taken or not.

A chip (:mod:`fuzzypass.chips`) is judged as a flat pass is under realistic physics
(:mod:`fuzzypass.simulate`): the ball leaves the passer ``A`` toward the chip's point with the
same Gaussian direction error, at the chip's own speed and the chip model's launch angle, and
its path is :class:`~fuzzypass.physics.ChipModel`'s closed form (hops at a constant ground
speed, then the roll at the ball model's rolling deceleration). Every robot that goes for the
ball (the receiver, every opponent) runs from rest after its reaction delay with its team's
limits, as for a flat pass, and a standing teammate stays where it is. Any of them can touch the
ball only where it is **low**: at most the robot height (0.15 m) above the ground and not in the
first rise, which is the kicker's. So the low parts are the way down of the first hop, the
start and end of each later hop (a whole hop when it rises less than the robot height) and the
roll: the intervals of time in which a robot may touch the ball, in closed form per chip.

**The earliest touch.** A robot ``along`` down the ball's ground line and ``h`` off it covers
by ``t`` the disk of radius ``rho(t)`` (its run plus the touch distance), and touches the ball
at a low ``t`` with ``s(t) - w(t) <= along <= s(t) + w(t)``, ``w = sqrt(rho^2 - h^2)``. The
ground distance ``s`` and ``w`` never decrease, so the front half holds from one time ``t_a``
on (found by :data:`BISECTION_STEPS` bisection steps over ``[0, t_end]``). If the first low
time ``L >= t_a`` (``t_a`` itself or the start of the next low interval) has the ball not past
the disk's back, ``L`` is the touch: exact to the bisection (nearly every robot ahead of the
ball or beside its path). Otherwise the robot chases a ball that has passed it (or meets it in
a later low part): the first low ``t`` with ``s - w <= along`` is looked for on a grid of
:data:`CHASE_STEPS` times from ``L`` to ``t_end`` (denser near ``L``, step ``j`` at
``(j / CHASE_STEPS)^2`` of the way) and every low interval's start, and refined by bisection
in the grid step where it first holds (an interval's start is found to the bisection too).
``t_end`` is when the ball's ground point leaves the field or the ball stops; a touch after it
does not count.

**Error bound.** The only approximate part is the chase: a touch is missed (or a later one
found) only if the ball's lead ``s - w - along`` dips below 0 and rises again within one grid
step ``dt <= 2 (t_end - L) / CHASE_STEPS`` of one low interval, a graze at most
``(v_ball + v_robot) dt / 2`` deep. Against a brute-force 1 ms time stepping of the same flight
(``tests/test_chips_judged.py``), outcomes agree on more than 99% of random chips (measured:
1,200 of 1,200 on four seeds of 300 kicks with teammates near the line; touch times within
the reference's 1 ms step).

Then, as for a flat pass: completed when the receiver touches first (a tie goes to the
receiver), intercepted when an opponent does, blocked when a standing teammate is met first
where the ball is low (a chip flies over one standing under its flight, and stops at one
where it comes down), out when the ground point leaves the field first, stopped when it comes
to rest untouched, and illegal when received within a robot radius of a defense area
(:mod:`fuzzypass.judge_rules`). Under the paper's physics there is no chip: refused.

Every scene, kick and robot at once: numpy over flat arrays, no Python loop over them.

Example:
    >>> from fuzzypass.world import FIELD_PRESETS
    >>> f = FIELD_PRESETS["ssl-a"].field
    >>> o = simulate_chips([[-3.0, 0.0]], [[1.0, 0.0]], [5.156], [[1.0, 0.0]], [[[-2.4, 0.0]]], f,
    ...                    [[0.0, 0.03]], physics="realistic")
    >>> [OUTCOME_NAMES[c] for c in o.outcome[0]]   # over the opponent 0.6 m in front of the passer
    ['completed', 'completed']
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzypass import judge_rules as rules
from fuzzypass.chips import CHIP
from fuzzypass.judge_rules import COMPLETED, INTERCEPTED, OUT, OUTCOME_NAMES, STOPPED
from fuzzypass.physics import ChipModel, Physics, RealisticPhysics, RobotModel, get_physics
from fuzzypass.simulate import KickOutcomes, exit_times
from fuzzypass.util import BoolArray, FloatArray
from fuzzypass.world import Field

__all__ = ["BISECTION_STEPS", "CHASE_STEPS", "OUTCOME_NAMES", "simulate_chips"]

#: Bisection steps of the front time and of a chase's refinement (``t_end / 2**40``: below 1e-11 s).
BISECTION_STEPS = 40
#: Grid steps of a chase (see the error bound in the module docstring).
CHASE_STEPS = 64


class _Flight:
    """The chips' flights as flat per-element tables: ground distance at a time and the low intervals.

    Args:
        v: (N,) each element's chip speed (an element is one robot and one kick of one chip).
        chip: The chip model.
        acc: The rolling deceleration, m/s^2 (negative).
    """

    def __init__(self, v: FloatArray, chip: ChipModel, acc: float) -> None:
        h = chip.hops(v)  # (N, H)
        self.t0, self.s0, self.vxy, self.active = h.t0, h.s0, h.vxy, h.active
        self.t_roll, self.s_roll, self.v_roll, self.acc = h.t_roll, h.s_roll, h.v_roll, acc
        self.t_stop = h.t_roll + h.v_roll / -acc
        g, top = chip.g, chip.height
        dur = 2.0 * h.vz / g
        high = h.vz * h.vz > 2.0 * g * top  # the hop rises above a robot
        with np.errstate(invalid="ignore"):
            low_for = np.where(
                high, (h.vz - np.sqrt(np.maximum(h.vz * h.vz - 2.0 * g * top, 0.0))) / g, dur / 2
            )
        first = np.arange(h.t0.shape[-1]) == 0
        up_start = np.where(h.active & ~first, h.t0, np.inf)  # hop 0's rise is the kicker's
        down_start = np.where(h.active, h.t0 + dur - low_for, np.inf)
        self.starts = np.concatenate([up_start, down_start, self.t_roll[:, None]], axis=1)  # (N, I)
        self.ends = np.concatenate(
            [np.where(h.active & ~first, h.t0 + low_for, np.inf), np.where(h.active, h.t0 + dur, np.inf),
             self.t_stop[:, None]], axis=1,
        )  # fmt: skip

    def ground(self, t: FloatArray) -> FloatArray:
        """(N, ...) the ground distance at ``t`` (N, ...).

        In a hop the ball runs at that hop's ground speed; an earlier hop's line extended is
        never behind it (the ground speed only falls), so the hop's own line is the smallest.
        """
        ex = (slice(None),) + (None,) * (t.ndim - 1)
        tt = t[..., None]
        t0, s0, vxy = self.t0[ex], self.s0[ex], self.vxy[ex]
        started = self.active[ex] & (t0 <= tt)
        s_hop = np.where(started, s0 + vxy * (tt - t0), np.inf).min(axis=-1)
        r = np.clip(t - self.t_roll[ex], 0.0, (self.v_roll / -self.acc)[ex])
        s_roll = self.s_roll[ex] + (self.v_roll[ex] + 0.5 * self.acc * r) * r
        out: FloatArray = np.where(t >= self.t_roll[ex], s_roll, s_hop)
        return out

    def low(self, t: FloatArray) -> BoolArray:
        """(N, ...) whether the ball is low at ``t`` (N, ...)."""
        ex = (slice(None),) + (None,) * (t.ndim - 1)
        tt = t[..., None]
        out: BoolArray = np.asarray(((self.starts[ex] <= tt) & (tt <= self.ends[ex])).any(axis=-1))
        return out

    def first_low(self, t: FloatArray) -> FloatArray:
        """(N,) the first low time at or after ``t`` (N,) (``inf``: none)."""
        inside = (self.starts <= t[:, None]) & (t[:, None] <= self.ends)
        later = np.where(self.starts > t[:, None], self.starts, np.inf).min(axis=1)
        out: FloatArray = np.where(inside.any(axis=1), t, later)
        return out

    def sub(self, idx: NDArray[np.intp]) -> _Flight:
        """The elements at ``idx``."""
        out = object.__new__(_Flight)
        out.__dict__.update({k: v[idx] if isinstance(v, np.ndarray) else v for k, v in self.__dict__.items()})
        return out


class _Robots:
    """The robots of the flat elements: where they stand about the ball's line and how far they reach.

    Args:
        along: (N,) distance down the ball's ground line.
        h2: (N,) squared distance off it.
        touch: The touch distance.
        robot: How they run (``None``: they stand).
        delay: Their reaction delay, s.
    """

    def __init__(
        self, along: FloatArray, h2: FloatArray, touch: float, robot: RobotModel | None, delay: float
    ):
        self.along, self.h2, self.touch, self.robot, self.delay = along, h2, touch, robot, delay

    def w(self, t: FloatArray) -> FloatArray:
        """(N, ...) half the chord of the reach disk on the line at ``t`` (``-inf``: it misses the line)."""
        ex = (slice(None),) + (None,) * (t.ndim - 1)
        rho = self.touch if self.robot is None else self.touch + self.robot.distance(t, self.delay)
        w2 = rho * rho - self.h2[ex]
        out: FloatArray = np.where(w2 >= 0.0, np.sqrt(np.maximum(w2, 0.0)), -np.inf)
        return out

    def sub(self, idx: NDArray[np.intp]) -> _Robots:
        """The elements at ``idx``."""
        return _Robots(self.along[idx], self.h2[idx], self.touch, self.robot, self.delay)


def _bisect(f: Callable[[FloatArray], BoolArray], lo: FloatArray, hi: FloatArray) -> FloatArray:
    """The first ``t`` in ``(lo, hi]`` where ``f`` holds (it holds at ``hi``), to ``(hi - lo) / 2**40``."""
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        ok = f(mid)
        hi, lo = np.where(ok, mid, hi), np.where(ok, lo, mid)
    return hi


def _touch_times(fl: _Flight, rb: _Robots, t_end: FloatArray) -> FloatArray:
    """(N,) each element's earliest touch of the low ball by ``t_end`` (``inf``: none; see the module)."""
    out = np.full(t_end.shape, np.inf)

    def front(sub_fl: _Flight, sub_rb: _Robots) -> Callable[[FloatArray], BoolArray]:
        return lambda t: sub_fl.ground(t) + sub_rb.w(t) >= sub_rb.along

    ok_end = front(fl, rb)(t_end)
    at_0 = front(fl, rb)(np.zeros_like(t_end))
    t_a = np.where(at_0, 0.0, np.inf)
    idx = np.flatnonzero(ok_end & ~at_0)
    if idx.size:
        t_a[idx] = _bisect(front(fl.sub(idx), rb.sub(idx)), np.zeros(idx.size), t_end[idx])
    go = np.flatnonzero(np.isfinite(t_a))
    if not go.size:
        return out
    f_go, r_go, end = fl.sub(go), rb.sub(go), t_end[go]
    first = f_go.first_low(t_a[go])
    first_ok = first <= end
    behind = r_go.along + r_go.w(np.where(first_ok, first, 0.0)) - f_go.ground(np.where(first_ok, first, 0.0))
    met = first_ok & (behind >= 0.0)
    out[go[met]] = first[met]
    # a chase is possible only if the ball at ``first`` is within the disk's back at t_end
    may = first_ok & ~met & (r_go.along + r_go.w(end) - f_go.ground(np.where(first_ok, first, 0.0)) >= 0.0)
    ch = np.flatnonzero(may)
    if ch.size:
        out[go[ch]] = _chase(f_go.sub(ch), r_go.sub(ch), first[ch], end[ch])
    return out


def _chase(fl: _Flight, rb: _Robots, start: FloatArray, end: FloatArray) -> FloatArray:
    """(c,) the first low ``t`` in ``(start, end]`` with the ball not past the disk's back."""
    n = CHASE_STEPS
    even = start[:, None] + (end - start)[:, None] * (np.arange(1, n + 1) / n) ** 2  # (c, n)
    starts = np.where((fl.starts > start[:, None]) & (fl.starts <= end[:, None]), fl.starts, np.inf)
    grid = np.sort(np.concatenate([even, starts], axis=1), axis=1)
    safe = np.where(np.isfinite(grid), grid, start[:, None])
    hit = np.isfinite(grid) & fl.low(safe) & (rb.along[:, None] + rb.w(safe) - fl.ground(safe) >= 0.0)
    rows = np.arange(grid.shape[0])
    j = np.argmax(hit, axis=1)
    found = hit[rows, j]
    hi = safe[rows, j]
    lo = np.where(j > 0, safe[rows, np.maximum(j - 1, 0)], start)
    out = np.where(found, hi, np.inf)
    refine = np.flatnonzero(found)  # the step where it first holds: low and behind, false at lo
    if refine.size:
        f2, r2 = fl.sub(refine), rb.sub(refine)
        out[refine] = _bisect(
            lambda t: f2.low(t) & (r2.along + r2.w(t) - f2.ground(t) >= 0.0), lo[refine], hi[refine]
        )
    return out


def _robot_times(
    a: FloatArray, u: FloatArray, robots: FloatArray, v: FloatArray, t_end: FloatArray,
    phys: RealisticPhysics, chip: ChipModel, robot: RobotModel | None, delay: float,
) -> FloatArray:  # fmt: skip
    """(n, K, m) each robot's earliest touch of each kick (n chips from ``a`` (n, 2), ``u`` (n, K, 2))."""
    d = robots[:, None, :, :] - a[:, None, None, :]  # (n, 1, m, 2)
    along = (d * u[:, :, None, :]).sum(-1)  # (n, K, m)
    h2 = np.maximum((d * d).sum(-1) - along * along, 0.0)
    shape = along.shape
    out = np.full(shape, np.inf)
    present = np.flatnonzero(np.isfinite(along).reshape(-1))
    if present.size:
        vv = np.broadcast_to(v[:, None, None], shape).reshape(-1)[present]
        ends = np.broadcast_to(t_end[..., None], shape).reshape(-1)[present]
        fl = _Flight(vv, chip, phys.ball.acc_roll)
        rb = _Robots(along.reshape(-1)[present], h2.reshape(-1)[present], phys.touch, robot, delay)
        out.reshape(-1)[present] = _touch_times(fl, rb, ends)
    return out


def simulate_chips(
    a: ArrayLike,
    point: ArrayLike,
    speed: ArrayLike,
    receiver: ArrayLike,
    opponents: ArrayLike,
    field: Field,
    errors: ArrayLike,
    *,
    physics: Physics | str | None = "realistic",
    teammates: ArrayLike | None = None,
    chip: ChipModel = CHIP,
) -> KickOutcomes:
    """Kick chips at their points with direction errors and judge them (vectorised over everything).

    Args:
        a: (..., 2) passers.
        point: (..., 2) the chips' pass points (the kicks aim there).
        speed: (...) the chip speeds, m/s (the planner's :attr:`~fuzzypass.chips.ChipArrays.kick_speed`).
        receiver: (..., 2) receivers.
        opponents: (..., m, 2) opponents (NaN rows: absent).
        field: The field.
        errors: (..., K) direction errors, radians.
        physics: Realistic physics or its name (the ball's rolling deceleration, the robots).
        teammates: (..., t, 2) the passer's teammates who stand (neither the passer nor the
            receiver; NaN rows: absent). ``None``: none.
        chip: The chip model.

    Returns:
        :class:`~fuzzypass.simulate.KickOutcomes`; ``point`` is the ball's ground point at
        ``time``, ``velocity`` its ground velocity at the kick.

    Raises:
        ValueError: The paper's physics (it has no chip), or a speed that is not positive.

    Example:
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> f = FIELD_PRESETS["ssl-a"].field
        >>> o = simulate_chips([[0.0, 0.0]], [[3.0, 0.0]], [4.5], [[3.0, 0.0]], np.zeros((1, 0, 2)), f,
        ...                    [[0.0]], teammates=[[[1.0, 0.0], [2.06, 0.0]]])
        >>> OUTCOME_NAMES[int(o.outcome[0, 0])], int(o.blocker[0, 0])   # over one, into the other
        ('blocked', 1)
    """
    phys = get_physics(physics)
    if not isinstance(phys, RealisticPhysics):
        raise ValueError(f"chips need realistic physics: the {phys.name} physics has no chip")
    a_, c_ = np.asarray(a, dtype=float), np.asarray(point, dtype=float)
    v_, b_ = np.asarray(speed, dtype=float), np.asarray(receiver, dtype=float)
    o_, e = np.asarray(opponents, dtype=float), np.asarray(errors, dtype=float)
    t_ = None if teammates is None else np.asarray(teammates, dtype=float)
    if t_ is not None and t_.ndim < 2:
        t_ = t_.reshape(-1, 2)  # [] is no teammate
    shapes = [a_.shape[:-1], c_.shape[:-1], v_.shape, b_.shape[:-1], o_.shape[:-2], e.shape[:-1]]
    batch = np.broadcast_shapes(*shapes, *([] if t_ is None else [t_.shape[:-2]]))
    n = math.prod(batch)

    def flat(x: FloatArray, tail: int) -> FloatArray:
        return np.broadcast_to(x, (*batch, *x.shape[x.ndim - tail :])).reshape(n, *x.shape[x.ndim - tail :])

    a2, c2, b2, o2, e2 = flat(a_, 1), flat(c_, 1), flat(b_, 1), flat(o_, 2), flat(e, 1)
    v2 = np.broadcast_to(v_, batch).reshape(n)
    if not np.all(v2 > 0.0):
        raise ValueError("speed: every chip speed must be positive")
    t2 = None if t_ is None else flat(t_, 2)
    out = _judge(a2, c2, v2, b2, o2, t2, field, e2, phys, chip)
    shaped = [x.reshape(*batch, *x.shape[1:]) for x in out]
    return KickOutcomes(*shaped)  # type: ignore[arg-type]


def _judge(
    a: FloatArray, c: FloatArray, v: FloatArray, b: FloatArray, o: FloatArray, mates: FloatArray | None,
    field: Field, e: FloatArray, phys: RealisticPhysics, chip: ChipModel,
) -> tuple[NDArray[np.int8], NDArray[np.int64], NDArray[np.int64], FloatArray, FloatArray, FloatArray,
           FloatArray, FloatArray]:  # fmt: skip
    """:func:`simulate_chips` on flat arrays: ``n`` chips of ``K`` kicks; the fields of ``KickOutcomes``."""
    heading = np.arctan2(c[:, 1] - a[:, 1], c[:, 0] - a[:, 0])[:, None] + e  # (n, K)
    u = np.stack([np.cos(heading), np.sin(heading)], axis=-1)  # (n, K, 2)
    s_out = exit_times(a, u, field)  # unit speed: the ground distance to the field's edge
    vk = np.broadcast_to(v[:, None], heading.shape).reshape(-1)
    fl = _Flight(vk, chip, phys.ball.acc_roll)
    s_stop = fl.s_roll + fl.v_roll * fl.v_roll / (-2.0 * fl.acc)
    goes_out = (s_out.reshape(-1) < s_stop).reshape(heading.shape)
    t_out, _, _ = chip.at_distance(vk, np.minimum(s_out.reshape(-1), s_stop), phys.ball.acc_roll)
    t_end = np.where(goes_out.reshape(-1), t_out, fl.t_stop).reshape(heading.shape)
    t_recv = _robot_times(a, u, b[:, None, :], v, t_end, phys, chip, phys.robot, phys.delay_receiver)[..., 0]
    t_opp = _robot_times(a, u, o, v, t_end, phys, chip, phys.opponent_robot, phys.delay_opponent)
    who, first = rules.first_robot(t_opp)
    intercepted = np.isfinite(first) & (first < t_recv)
    completed = ~intercepted & np.isfinite(t_recv)
    ended = np.where(goes_out, OUT, STOPPED)
    outcome = np.where(intercepted, INTERCEPTED, np.where(completed, COMPLETED, ended)).astype(np.int8)
    time = np.where(intercepted, first, np.where(completed, t_recv, t_end))
    interceptor = np.where(intercepted, who, -1).astype(np.int64)
    block = None
    if mates is not None:
        t_mate = _robot_times(a, u, mates, v, t_end, phys, chip, None, 0.0)
        block = rules.first_robot(t_mate)
    outcome, time, interceptor, blocker = rules.apply_rules(
        outcome, time, interceptor, block, first, t_recv, np.inf
    )
    s = fl.ground(np.where(np.isfinite(time), time, 0.0).reshape(-1)).reshape(heading.shape)
    point = a[:, None, :] + u * s[..., None]
    ground_speed = v * math.cos(math.radians(chip.angle))
    velocity = u * ground_speed[:, None, None]
    return (
        rules.illegal_receptions(outcome, point, field, phys.robot_radius),
        interceptor,
        blocker,
        time,
        point,
        t_recv,
        t_opp,
        velocity,
    )
