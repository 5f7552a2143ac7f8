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

Example:
    >>> import fuzzypass
    >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 0, "y": 0},
    ...   {"id": 2, "x": 4, "y": 0}], "opponents": [{"id": 1, "x": 2, "y": 0.05}],
    ...   "possessor": 1}''')
    >>> simulate_pass(s, 2, (4, 0), rng=0).outcome   # an opponent on the line
    'intercepted'
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzypass.model import KICK_SIGMA_DEG, PassModel, get_model
from fuzzypass.util import FloatArray, IntArray, generator
from fuzzypass.world import BALL_RADIUS, ROBOT_RADIUS, Field, Scenario, Speeds

__all__ = [
    "CAPTURE_RADIUS",
    "COMPLETED",
    "INTERCEPTED",
    "KICK_SIGMA_DEG",
    "OUT",
    "KickOutcomes",
    "PassResult",
    "RobotRun",
    "exit_times",
    "reach_times",
    "simulate_kicks",
    "simulate_pass",
]

#: A robot controls the ball within robot radius + ball radius.
CAPTURE_RADIUS = ROBOT_RADIUS + BALL_RADIUS
#: Outcome codes of :class:`KickOutcomes`.
COMPLETED, INTERCEPTED, OUT = 0, 1, 2
OUTCOME_NAMES = ("completed", "intercepted", "out")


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
) -> KickOutcomes:
    """Simulate passes with given kick direction errors (vectorised over everything).

    Args:
        a: (..., 2) passers.
        receiver: (..., 2) receivers.
        target: (..., 2) pass points the kicks aim at.
        opponents: (..., m, 2) opponents (NaN rows: absent).
        field: The field.
        speeds: Ball and robot speeds.
        errors: (..., K) direction errors in radians (broadcasting against the batch).
        capture: Capture radius.

    Returns:
        The :class:`KickOutcomes`.

    Example:
        >>> f, sp = Field(15, 10, 1.8), Speeds()
        >>> o = simulate_kicks([0, 0], [4, 0], [4, 0], np.zeros((0, 2)), f, sp, [0.0, 0.1])
        >>> o.outcome.tolist(), o.point.round(2).tolist()
        ([0, 0], [[2.92, 0.0], [2.94, 0.3]])
    """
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

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly dict."""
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
        }


def simulate_pass(
    scenario: Scenario,
    receiver: int,
    pass_point: ArrayLike | None,
    rng: int | np.random.Generator,
    *,
    kick_sigma_deg: float | None = None,
    model: PassModel | str | None = None,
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

    Returns:
        The :class:`PassResult`, with each robot's run for an animation.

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
    res = simulate_kicks(a, bi, c, scenario.opponent_xy, scenario.field, scenario.speeds, err)
    v = res.velocity[0]
    outcome = OUTCOME_NAMES[int(res.outcome[0])]
    end = float(res.time[0])
    runs = [_run("team", int(receiver), bi, a, v, float(res.receiver_time[0]), end)]
    for j, (oid, oxy) in enumerate(zip(scenario.opponent_ids, scenario.opponent_xy, strict=True)):
        runs.append(_run("opponents", int(oid), oxy, a, v, float(res.opponent_times[0, j]), end))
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
    )


def _run(
    side: Literal["team", "opponents"],
    rid: int,
    xy: FloatArray,
    a: FloatArray,
    v: FloatArray,
    reach: float,
    end: float,
) -> RobotRun:
    # A robot heads for where it meets the ball; one that never can heads for the ball's last spot.
    t = reach if math.isfinite(reach) else end
    target = a + v * t
    return RobotRun(
        side=side,
        id=rid,
        start=(float(xy[0]), float(xy[1])),
        target=(float(target[0]), float(target[1])),
        reach_time=reach if math.isfinite(reach) else None,
    )
