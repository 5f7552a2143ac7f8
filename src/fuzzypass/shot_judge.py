"""The judge of a shot: a kick at the goal mouth, scored or not.

A shot (:mod:`fuzzypass.shots`) is judged as a pass is (:mod:`fuzzypass.simulate`), with no
receiver: the ball leaves the shooter ``A`` toward the shot's aim with the same Gaussian
direction error, at the shot's kick speed (the judge's ``v_kick_max`` under realistic physics,
the paper's constant ball speed under the paper's), and every opponent (the goalkeeper too)
goes for it with the same reach-time machinery as an interception: the closed-form reach
times of :func:`~fuzzypass.simulate.reach_times` under the paper's physics, the two-phase
ball and reacting robots of :func:`~fuzzypass.realistic_reach.realistic_reach_times` under
realistic physics. Then:

- :data:`GOAL` when the ball crosses the goal line between the posts (its centre within the
  mouth less a ball radius at each post: it touches neither) before any opponent touches it;
- :data:`~fuzzypass.judge_rules.INTERCEPTED` when an opponent touches it first (a tie goes to
  the opponent, as it does against the field's edge for a pass);
- :data:`~fuzzypass.judge_rules.BLOCKED` when a standing teammate (everyone but the shooter)
  is met first (:func:`~fuzzypass.judge_rules.standing_blocker`);
- :data:`~fuzzypass.judge_rules.OUT` when it leaves the field wide of the posts (or over a
  side line), :data:`~fuzzypass.judge_rules.STOPPED` (realistic physics) when it stops short.

Every scene, kick and opponent at once: numpy, no Python loop.

Example:
    >>> from fuzzypass.world import FIELD_PRESETS, Speeds
    >>> f = FIELD_PRESETS["ssl-a"].field
    >>> o = simulate_shots([[4.0, 0.0]], [[6.0, 0.0]], np.zeros((1, 0, 2)), f, Speeds(), [[0.0, 0.5]])
    >>> [OUTCOME_NAMES[c] for c in o.outcome[0]]   # at the open goal; 29 degrees off: wide
    ['goal', 'out']
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzypass import judge_rules as rules
from fuzzypass.judge_rules import GOAL, INTERCEPTED, OUT, OUTCOME_NAMES, STOPPED
from fuzzypass.physics import Physics, RealisticPhysics, get_physics
from fuzzypass.realistic_reach import realistic_reach_times
from fuzzypass.simulate import CAPTURE_RADIUS, KickOutcomes, exit_times, reach_times
from fuzzypass.util import FloatArray
from fuzzypass.world import BALL_RADIUS, Field, Speeds

__all__ = ["GOAL", "OUTCOME_NAMES", "shot_speed", "simulate_shots"]


def shot_speed(physics: Physics, speeds: Speeds) -> float:
    """The shot's kick speed: ``v_kick_max`` under realistic physics, the paper's ball speed otherwise.

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> shot_speed(PHYSICS["realistic"], Speeds()), shot_speed(PHYSICS["paper"], Speeds(ball=3.0))
        (6.5, 3.0)
    """
    return physics.v_kick_max if isinstance(physics, RealisticPhysics) else float(speeds.ball)


def _in_mouth(a: FloatArray, u: FloatArray, field: Field) -> NDArray[np.bool_]:
    """(..., K) whether each ball's line crosses the goal line between the posts (less a ball radius)."""
    dx = field.half_length - a[..., None, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        y = a[..., None, 1] + u[..., 1] * dx / u[..., 0]
    ok: NDArray[np.bool_] = (
        (u[..., 0] > 0.0) & (dx > 0.0) & (np.abs(y) <= field.goal_width / 2.0 - BALL_RADIUS)
    )
    return ok


_Ball = tuple[
    NDArray[np.bool_],
    FloatArray,
    FloatArray,
    float,
    Callable[[FloatArray], FloatArray],
    Callable[[FloatArray], FloatArray],
]


def _ball(
    phys: Physics,
    a: FloatArray,
    u: FloatArray,
    o: FloatArray,
    v0: float,
    s_out: FloatArray,
    speeds: Speeds,
    capture: float,
) -> _Ball:
    """The shot's ball under ``phys`` (:data:`_Ball`); ``s_out`` (..., K) the distance to the field's edge."""
    if isinstance(phys, RealisticPhysics):
        v0k = np.full(u.shape[:-1], v0)
        reach = phys.ball.reach(v0k)
        s_end = np.minimum(s_out, reach)
        t_end = phys.ball.time_to(v0k, s_end)
        t_opp = realistic_reach_times(o, a, u, v0k, t_end, phys, phys.delay_opponent, phys.opponent_robot)

        def time_at(s: FloatArray) -> FloatArray:  # a meeting before the ball leaves or stops counts
            return np.where(s <= s_end, phys.ball.time_to(v0k, np.minimum(s, s_end)), np.inf)

        def run(t: FloatArray) -> FloatArray:
            return np.asarray(phys.ball.distance(v0k, t), dtype=float)

        return s_out > reach, t_end, t_opp, phys.touch, time_at, run
    t_opp = reach_times(o, a, v0 * u, speeds.robot, capture)
    return np.zeros(u.shape[:-1], dtype=bool), s_out / v0, t_opp, capture, lambda s: s / v0, lambda t: v0 * t


def simulate_shots(
    a: ArrayLike,
    aim: ArrayLike,
    opponents: ArrayLike,
    field: Field,
    speeds: Speeds,
    errors: ArrayLike,
    capture: float = CAPTURE_RADIUS,
    *,
    physics: Physics | str | None = None,
    teammates: ArrayLike | None = None,
) -> KickOutcomes:
    """Kick shots at their aims with direction errors and judge them (vectorised over everything).

    Args:
        a: (..., 2) shooters.
        aim: (..., 2) aim points (on the goal line).
        opponents: (..., m, 2) opponents, the goalkeeper among them (NaN rows: absent).
        field: The field (its goal line and mouth).
        speeds: Ball and robot speeds (the paper's physics).
        errors: (..., K) direction errors, radians.
        capture: Capture radius (the paper's physics).
        physics: The judge's physics (the paper's when ``None``), or its name.
        teammates: (..., t, 2) the shooter's teammates, who stand (``None``: none).

    Returns:
        :class:`~fuzzypass.simulate.KickOutcomes` with :data:`GOAL` among the outcomes;
        ``receiver_time`` is ``inf`` (nobody receives a shot), ``time`` and ``point`` are the
        goal line's crossing, the touch, the block, the exit or the stop.

    Example:
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> f = FIELD_PRESETS["ssl-a"].field
        >>> o = simulate_shots([[4.0, 0.0]], [[6.0, 0.0]], [[[5.9, 0.0]]], f, Speeds(), [[0.0]],
        ...                    physics="realistic")
        >>> OUTCOME_NAMES[int(o.outcome[0, 0])], o.interceptor.tolist()   # the keeper on the line
        ('intercepted', [[0]])
    """
    phys = get_physics(physics)
    a_ = np.asarray(a, dtype=float)
    c_ = np.asarray(aim, dtype=float)
    o_ = np.asarray(opponents, dtype=float)
    e = np.asarray(errors, dtype=float)
    t_ = None if teammates is None else np.asarray(teammates, dtype=float)
    if t_ is not None and t_.ndim < 2:
        t_ = t_.reshape(-1, 2)  # [] is no teammate
    shapes = [a_.shape[:-1], c_.shape[:-1], o_.shape[:-2], e.shape[:-1]]
    batch = np.broadcast_shapes(*shapes, *([] if t_ is None else [t_.shape[:-2]]))
    a_, c_ = np.broadcast_to(a_, (*batch, 2)), np.broadcast_to(c_, (*batch, 2))
    o_, e = np.broadcast_to(o_, (*batch, *o_.shape[-2:])), np.broadcast_to(e, (*batch, e.shape[-1]))
    t_ = None if t_ is None else np.broadcast_to(t_, (*batch, *t_.shape[-2:]))
    heading = np.arctan2(c_[..., 1] - a_[..., 1], c_[..., 0] - a_[..., 0])[..., None] + e  # (..., K)
    u = np.stack([np.cos(heading), np.sin(heading)], axis=-1)  # (..., K, 2)
    v0 = shot_speed(phys, speeds)
    ball = _ball(phys, a_, u, o_, v0, exit_times(a_, u, field), speeds, capture)
    stops, t_end, t_opp, touch, time_at, run = ball
    who, first = rules.first_robot(t_opp)
    intercepted = first <= t_end
    scored = _in_mouth(a_, u, field) & ~stops
    ended = np.where(stops, STOPPED, np.where(scored, GOAL, OUT))
    outcome = np.where(intercepted, INTERCEPTED, ended).astype(np.int8)
    time = np.where(intercepted, first, t_end)
    interceptor = np.where(intercepted, who, -1).astype(np.int64)
    never = np.full(heading.shape, np.inf)
    block = None if t_ is None else rules.standing_blocker(a_, u, t_, touch, time_at)
    outcome, time, interceptor, blocker = rules.apply_rules(
        outcome, time, interceptor, block, first, never, t_end
    )
    return KickOutcomes(
        outcome=outcome,
        interceptor=interceptor,
        blocker=blocker,
        time=time,
        point=a_[..., None, :] + u * run(np.where(np.isfinite(time), time, 0.0))[..., None],
        receiver_time=never,
        opponent_times=t_opp,
        velocity=u * v0,
    )
