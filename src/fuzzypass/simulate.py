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
line, and each robot (from rest, after its reaction delay, with its team's limits:
``robot`` for the receiver, ``opponent_robot`` for the opponents) touches it at the
earliest ``t`` with ``|R - P(t)| <= rho(t)``, ``rho`` the robot's distance
covered by ``t`` plus the touch distance: see :mod:`fuzzypass.realistic_reach`
for the method and its error bound. A ball that comes to rest on the field
before anyone touches it is :data:`STOPPED`.

Under either physics the rules of the game then judge (:mod:`fuzzypass.judge_rules`):
a standing teammate the ball meets first makes the pass :data:`BLOCKED`, and a
reception within a robot radius of a defense area makes it :data:`ILLEGAL`.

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
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzypass import judge_rules as rules
from fuzzypass.judge_rules import BLOCKED, COMPLETED, ILLEGAL, INTERCEPTED, OUT, OUTCOME_NAMES, STOPPED
from fuzzypass.model import KICK_SIGMA_DEG, PassModel, get_model
from fuzzypass.physics import PaperPhysics, Physics, RealisticPhysics, get_physics, resolve_physics
from fuzzypass.realistic_reach import realistic_reach_times
from fuzzypass.util import FloatArray, IntArray, generator
from fuzzypass.world import BALL_RADIUS, ROBOT_RADIUS, Field, Scenario, Speeds

__all__ = [
    "BLOCKED",
    "CAPTURE_RADIUS",
    "COMPLETED",
    "ILLEGAL",
    "INTERCEPTED",
    "KICK_SIGMA_DEG",
    "OUT",
    "OUTCOME_NAMES",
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
#: Robot-kicks per block of a realistic simulation (blocks that stay in the cache run fastest).
REALISTIC_BLOCK = 1 << 15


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
        outcome: (..., K) :data:`COMPLETED`, :data:`INTERCEPTED`, :data:`OUT`, :data:`STOPPED`,
            :data:`BLOCKED` or :data:`ILLEGAL` (:mod:`fuzzypass.judge_rules`).
        interceptor: (..., K) index of the intercepting opponent (-1 if none).
        blocker: (..., K) index into the teammates of the one that blocked the ball (-1 if none).
        time: (..., K) when the pass ended: reception (legal or not), interception, block, exit or stop.
        point: (..., K, 2) where the ball was then.
        receiver_time: (..., K) when the receiver would reach the ball (inf: never).
        opponent_times: (..., K, m) when each opponent would reach it.
        velocity: (..., K, 2) the ball's velocity.
    """

    outcome: NDArray[np.int8]
    interceptor: IntArray
    blocker: IntArray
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
    teammates: ArrayLike | None = None,
) -> KickOutcomes:
    """Simulate passes with given kick direction errors (vectorised over everything).

    Under the paper's physics (``physics=None``) the ball runs at
    ``speeds.ball`` and robots at ``speeds.robot``. Under realistic physics
    the kick speed is the physics' choice for the distance to ``target``
    (the passer aims there), robots react after their delays (the receiver's,
    the opponents'), run as their team's robots do (the receiver as ``robot``, the
    opponents as ``opponent_robot``) and touch at the physics' touch distance (``speeds`` and
    ``capture`` are then unused), and a ball that stops on the field untouched
    is :data:`STOPPED`. Under both, the rules of :mod:`fuzzypass.judge_rules`:
    a standing teammate met first blocks the ball, and a reception within a
    robot radius of a defense area is :data:`ILLEGAL`.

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
        teammates: (..., t, 2) the passer's teammates who stand still: neither the passer nor
            the receiver (NaN rows: absent). ``None``: none, and nothing is blocked.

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
        >>> o = simulate_kicks([0, 0], [4, 0], [4, 0], np.zeros((0, 2)), f, sp, [0, 0.1], teammates=[[2, 0]])
        >>> o.outcome.tolist(), o.blocker.tolist(), o.point.round(3).tolist()
        ([4, 0], [0, -1], [[1.889, 0.0], [2.943, 0.295]])
    """
    phys = get_physics(physics)
    a_, b_, c_, o_, e, t_ = _broadcast(a, receiver, target, opponents, errors, teammates)
    heading = np.arctan2(c_[..., 1] - a_[..., 1], c_[..., 0] - a_[..., 0])[..., None] + e  # (..., K)
    if isinstance(phys, RealisticPhysics):
        return _realistic_kicks(a_, b_, c_, o_, t_, field, heading, phys)
    return _paper_kicks(a_, b_, o_, t_, field, speeds, heading, capture)


def _broadcast(
    a: ArrayLike,
    receiver: ArrayLike,
    target: ArrayLike,
    opponents: ArrayLike,
    errors: ArrayLike,
    teammates: ArrayLike | None,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray | None]:
    """The arguments of :func:`simulate_kicks` as float arrays broadcast to one batch shape ``(...)``.

    Returns ``a`` (..., 2), ``receiver`` (..., 2), ``target`` (..., 2), ``opponents`` (..., m, 2),
    ``errors`` (..., K) and ``teammates`` (..., t, 2) (``None`` stays ``None``).
    """
    a_ = np.asarray(a, dtype=float)
    b_ = np.asarray(receiver, dtype=float)
    c_ = np.asarray(target, dtype=float)
    o_ = np.asarray(opponents, dtype=float)
    e = np.asarray(errors, dtype=float)
    t_ = None if teammates is None else np.asarray(teammates, dtype=float)
    if t_ is not None and t_.ndim < 2:
        t_ = t_.reshape(-1, 2)  # [] is no teammate
    shapes = [a_.shape[:-1], b_.shape[:-1], c_.shape[:-1], o_.shape[:-2], e.shape[:-1]]
    batch = np.broadcast_shapes(*shapes, *([] if t_ is None else [t_.shape[:-2]]))
    return (
        np.broadcast_to(a_, (*batch, 2)),
        np.broadcast_to(b_, (*batch, 2)),
        np.broadcast_to(c_, (*batch, 2)),
        np.broadcast_to(o_, (*batch, *o_.shape[-2:])),
        np.broadcast_to(e, (*batch, e.shape[-1])),
        None if t_ is None else np.broadcast_to(t_, (*batch, *t_.shape[-2:])),
    )


def _paper_kicks(
    a: FloatArray,
    b: FloatArray,
    o: FloatArray,
    mates: FloatArray | None,
    field: Field,
    speeds: Speeds,
    heading: FloatArray,
    capture: float,
) -> KickOutcomes:
    """:func:`simulate_kicks` under the paper's physics (broadcast arrays, ``heading`` (..., K)).

    The ball runs at ``speeds.ball`` and the robots at ``speeds.robot``: every time in closed form.
    """
    u = np.stack([np.cos(heading), np.sin(heading)], axis=-1)  # (..., K, 2)
    v = speeds.ball * u
    t_recv = reach_times(b[..., None, :], a, v, speeds.robot, capture)[..., 0]  # (..., K)
    t_opp = reach_times(o, a, v, speeds.robot, capture)  # (..., K, m)
    t_out = exit_times(a, v, field)
    who, first = rules.first_robot(t_opp)
    intercepted = (first < t_recv) & (first <= t_out)
    completed = ~intercepted & (t_recv <= t_out)
    outcome = np.where(intercepted, INTERCEPTED, np.where(completed, COMPLETED, OUT)).astype(np.int8)
    time = np.where(intercepted, first, np.where(completed, t_recv, t_out))
    block = None if mates is None else rules.standing_blocker(a, u, mates, capture, lambda s: s / speeds.ball)
    interceptor = np.where(intercepted, who, -1).astype(np.int64)
    outcome, time, interceptor, blocker = rules.apply_rules(
        outcome, time, interceptor, block, first, t_recv, t_out
    )
    point = a[..., None, :] + v * time[..., None]
    return KickOutcomes(
        outcome=rules.illegal_receptions(outcome, point, field, ROBOT_RADIUS),
        interceptor=interceptor,
        blocker=blocker,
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
    mates: FloatArray | None,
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
        return _realistic_block(a, b, c, o, mates, field, heading, phys)
    a2, b2, c2, o2, h2 = (x.reshape(n, *x.shape[len(batch) :]) for x in (a, b, c, o, heading))
    t2 = None if mates is None else mates.reshape(n, *mates.shape[-2:])
    parts = [
        _realistic_block(
            a2[i : i + rows],
            b2[i : i + rows],
            c2[i : i + rows],
            o2[i : i + rows],
            None if t2 is None else t2[i : i + rows],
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
    mates: FloatArray | None,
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
    s_end = np.minimum(s_out, reach)
    t_end = phys.ball.time_to(v0k, s_end)
    t_recv = realistic_reach_times(b[..., None, :], a, u, v0k, t_end, phys, phys.delay_receiver, phys.robot)[
        ..., 0
    ]
    t_opp = realistic_reach_times(o, a, u, v0k, t_end, phys, phys.delay_opponent, phys.opponent_robot)
    who, first = rules.first_robot(t_opp)
    intercepted = np.isfinite(first) & (first < t_recv)
    completed = ~intercepted & np.isfinite(t_recv)
    ended = np.where(goes_out, OUT, STOPPED)
    outcome = np.where(intercepted, INTERCEPTED, np.where(completed, COMPLETED, ended)).astype(np.int8)
    time = np.where(intercepted, first, np.where(completed, t_recv, t_end))
    interceptor = np.where(intercepted, who, -1).astype(np.int64)

    def time_at(s: FloatArray) -> FloatArray:  # only a meeting before the ball leaves or stops counts
        return np.where(s <= s_end, phys.ball.time_to(v0k, np.minimum(s, s_end)), np.inf)

    block = None if mates is None else rules.standing_blocker(a, u, mates, phys.touch, time_at)
    outcome, time, interceptor, blocker = rules.apply_rules(
        outcome, time, interceptor, block, first, t_recv, np.inf
    )
    point = a[..., None, :] + u * phys.ball.distance(v0k, time)[..., None]
    return KickOutcomes(
        outcome=rules.illegal_receptions(outcome, point, field, phys.robot_radius),
        interceptor=interceptor,
        blocker=blocker,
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
        outcome: One of :data:`OUTCOME_NAMES`: ``"completed"``, ``"intercepted"``, ``"out"``,
            ``"stopped"`` (realistic physics), ``"blocked"`` or ``"illegal"``.
        receiver: The intended receiver's id.
        interceptor: The intercepting opponent's id, or ``None``.
        time: When the pass ended (s).
        point: ``(x, y)`` of the ball then (the receive point when completed or illegal).
        kick_error_deg: The direction error of this kick, degrees.
        start: ``(x, y)`` where the ball started.
        velocity: ``(vx, vy)`` of the ball.
        runs: Every robot that runs: the receiver and all opponents (the other teammates stand).
        seed: The seed used, when one was given.
        physics: The physics of the kick (``None``: the paper's, the ball at
            constant velocity). Under realistic physics the ball slows down
            along ``velocity``: its run after ``t`` s is
            ``physics.ball.distance(|velocity|, t)``.
        blocker: The id of the standing teammate that stopped the ball, or ``None``.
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
    blocker: int | None = None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly dict (with ``"physics"``, the scene file's object, under realistic physics)."""
        extra = {} if self.physics is None else {"physics": self.physics.to_dict()}
        return {
            "outcome": self.outcome,
            "receiver": self.receiver,
            "interceptor": self.interceptor,
            "blocker": self.blocker,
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
        The :class:`PassResult`, with each robot's run for an animation. The scene's other
        teammates stand (they may block the ball: :mod:`fuzzypass.judge_rules`).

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
    stand = (scenario.team_ids != scenario.possessor) & (scenario.team_ids != receiver)
    o, mates = scenario.opponent_xy, scenario.team_xy[stand]
    res = simulate_kicks(a, bi, c, o, scenario.field, scenario.speeds, err, physics=phys, teammates=mates)
    v = res.velocity[0]
    outcome = OUTCOME_NAMES[int(res.outcome[0])]
    end = float(res.time[0])
    runs = [_run("team", int(receiver), bi, a, v, float(res.receiver_time[0]), end, phys)]
    for j, (oid, oxy) in enumerate(zip(scenario.opponent_ids, scenario.opponent_xy, strict=True)):
        runs.append(_run("opponents", int(oid), oxy, a, v, float(res.opponent_times[0, j]), end, phys))
    who, mate = int(res.interceptor[0]), int(res.blocker[0])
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
        blocker=int(scenario.team_ids[stand][mate]) if mate >= 0 else None,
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
