"""Passes judged in rSim, the ODE simulator of rSoccer (the ``sim`` extra): ``evaluate --judge rsim``.

Each kick of a pass is played in its own rSim world (``robosim.SSL``, steps of :data:`STEP_MS`):

* **The kick.** The passer stands with the ball on its kicker (the ball at the pass's ``A``, the
  robot :data:`KICKER` behind it), facing the pass direction turned by the kick's error (drawn as
  for every judge, from the run's seeded stream). It kicks at the judging physics' speed for the
  pass (:meth:`~fuzzypass.physics.RealisticPhysics.kick_speed`; the paper's ball speed under the
  paper's physics), plus :data:`KICK_LOSS`, what rSim's kicker loses: then the ball covers its
  first step at the planned speed.
* **The robots.** The receiver waits its reaction delay, drives to the planned point, and once
  there (or once the ball is within :data:`NEAR` of that point) to the earliest point of the
  ball's path it can reach. The opponents wait theirs and drive to the earliest point of the
  ball's path they can reach. The passer and the other teammates stand. Each robot obeys its
  team's limits (``robot`` for ours, ``opponent_robot`` for theirs) through our own controller
  (:mod:`fuzzypass.rsim_drive`): rSim's robots could go faster.
* **Who is in the world.** A world's cost grows with its robots, so only the robots that can
  matter are put in it: a standing teammate within :data:`MARGIN` of a touch of the ball's line
  (up to where a slow-stopping ball would stop or leave the field), and an opponent that could get
  within a touch of that line, running at its top speed from the kick on, before a ball slower to
  stop than rSim's gets there (:data:`BOUND_BALL`). The others cannot touch the ball.
* **The outcome**, the names of :mod:`fuzzypass.judge_rules`: the first robot to touch the ball
  (its centre within rSim's robot radius + ball radius + :data:`TOUCH_TOL`, or nearer than
  :data:`NEAR_TOUCH` when the ball's velocity jumps) ends the pass: the receiver completes it, an
  opponent intercepts it, a standing teammate blocks it (on a tie the receiver, then an
  opponent). A ball whose centre leaves the field is out; a ball that comes to rest, or is still
  rolling after :data:`MAX_TIME`, is stopped. A completed pass received in a defense area is
  illegal (:func:`~fuzzypass.judge_rules.illegal_receptions`).

rSim's worlds are Division A's and B's (:data:`RSIM_FIELDS`, metres with the origin at the centre
and ``+x`` toward the goal attacked, as fuzzypass's ``ssl-a`` and ``ssl-b``); rSim is the same for
the same commands, and the commands depend only on the pass and its kick error, so a seed gives
the same outcomes wherever the kicks are played (:func:`rsim_kicks`, ``jobs`` or ``ray``).

Example:
    >>> import pytest
    >>> _ = pytest.importorskip("robosim")
    >>> from fuzzypass.world import FIELD_PRESETS, Speeds
    >>> o = rsim_kicks([[-2.0, 0.0]], [[1.0, 0.5]], [[1.0, 0.5]], np.full((1, 1, 2), np.nan),
    ...                FIELD_PRESETS["ssl-a"].field, Speeds(), [[0.0]], physics="realistic")
    >>> OUTCOME_NAMES[o.outcome[0, 0]]
    'completed'
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from types import ModuleType
from typing import Any

import numpy as np

from fuzzypass.chunks import Piece
from fuzzypass.judge_rules import (
    BLOCKED,
    COMPLETED,
    ILLEGAL,
    INTERCEPTED,
    OUT,
    OUTCOME_NAMES,
    STOPPED,
    illegal_receptions,
)
from fuzzypass.parallel import ordered_map, resolve_jobs
from fuzzypass.physics import BallModel, Physics, RealisticPhysics, RobotModel, get_physics
from fuzzypass.policies import Policy, Situation
from fuzzypass.rsim_drive import ball_path, command, earliest_points
from fuzzypass.simulate import KickOutcomes
from fuzzypass.util import FloatArray
from fuzzypass.world import ROBOT_RADIUS, Field, Speeds

__all__ = [
    "KICKER",
    "KICK_LOSS",
    "MAX_TIME",
    "MISSING",
    "OUTCOME_NAMES",
    "RSIM_FIELDS",
    "STEP_MS",
    "RsimMissing",
    "field_type",
    "judge",
    "load_robosim",
    "play_rsim",
    "rsim_kicks",
]

#: The step of rSim's worlds, ms: 10 ms steps cost 3.6 ms with 22 robots (5 ms: 4.7, 1 ms: 8.2; each
#: step is 5 ODE sub-steps whatever its length), the ball moves at most 6.5 cm a step and rSim's
#: kick acts in one step.
STEP_MS = 10
#: The ball lies this far in front of the kicking robot's centre, m (on the kicker: rSim kicks it).
KICKER = 0.1025
#: What rSim's kicker loses, m/s: told ``v``, the ball covers its first 10 ms step at ``v - 0.165``
#: for every ``v`` from 1 to 8 m/s (measured), so the judge asks for the speed plus this.
KICK_LOSS = 0.165
#: The longest a pass lasts, s: a ball still rolling then is stopped.
MAX_TIME = 8.0
#: A touch: a robot's centre within rSim's robot radius + ball radius + this, m.
TOUCH_TOL = 0.01
#: A touch too when the ball's velocity jumps by more than :data:`JUMP` m/s in a step (a bounce
#: within the step) and a robot's centre is within rSim's touch + this, m.
NEAR_TOUCH = 0.07
#: A jump of the ball's velocity in one step, beyond its friction's loss, m/s: something hit it.
JUMP = 0.25
#: The receiver turns from the planned point to the ball when the ball is this near that point or it, m.
NEAR = 1.0
#: A robot heads for a point of the ball's path it can reach this much early, s (it waits, not chases).
SLACK = 0.15
#: Robots nearer than a touch + this to the ball's reach are put in the world, m.
MARGIN = 0.15
#: A ball slower to stop than rSim's (which slides at about -10 m/s^2 to 0.7 of its speed, then
#: rolls at about -0.7): the bound of how far and how soon the ball may go, for who is in the world.
BOUND_BALL = BallModel(acc_slide=-8.0, acc_roll=-0.5, k_switch=0.75)
#: rSim's worlds by field size (length, width), m: ``robosim.SSL``'s field type.
RSIM_FIELDS = {(12.0, 9.0): 0, (9.0, 6.0): 1}
#: rSim's robot radius and ball radius, m (``get_field_params()``).
RSIM_ROBOT_RADIUS, RSIM_BALL_RADIUS = 0.09, 0.0215

#: What to do when rSim is missing.
MISSING = "the rSim judge needs the sim extra (rc-robosim): pip install 'fuzzypass[sim]'"


class RsimMissing(ImportError):
    """``robosim`` cannot be imported: the ``sim`` extra is not installed (:data:`MISSING`)."""


def load_robosim() -> ModuleType:
    """The ``robosim`` module.

    Raises:
        RsimMissing: It cannot be imported, with :data:`MISSING` as its message.
    """
    try:
        import robosim
    except ImportError as exc:
        raise RsimMissing(MISSING) from exc
    module: ModuleType = robosim
    return module


def field_type(field: Field) -> int:
    """The rSim field type of ``field``: 0 for Division A's 12 x 9 m, 1 for Division B's 9 x 6 m.

    Raises:
        ValueError: Another field (rSim has walls and goals of its two fields only).

    Example:
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> field_type(FIELD_PRESETS["ssl-a"].field), field_type(FIELD_PRESETS["ssl-b"].field)
        (0, 1)
    """
    key = (float(field.length), float(field.width))
    if key not in RSIM_FIELDS:
        raise ValueError(
            f"the rSim judge plays on Division A's 12 x 9 m or B's 9 x 6 m field (--preset ssl-a or ssl-b), "
            f"not {key[0]:g} x {key[1]:g} m"
        )
    return RSIM_FIELDS[key]


@dataclass(frozen=True)
class Limits:
    """What a judged pass takes from its physics: the kick speed rule and each team's robots."""

    physics: RealisticPhysics | None
    ball_speed: float
    ours: RobotModel
    theirs: RobotModel
    delay_ours: float
    delay_theirs: float

    @classmethod
    def of(cls, physics: Physics, speeds: Speeds) -> Limits:
        """Realistic physics: its kick speeds, robots and delays. The paper's: its speeds, no delay."""
        if isinstance(physics, RealisticPhysics):
            return cls(
                physics,
                0.0,
                physics.robot,
                physics.opponent_robot,
                physics.delay_receiver,
                physics.delay_opponent,
            )
        robot = RobotModel(v_max=speeds.robot)
        return cls(None, float(speeds.ball), robot, robot, 0.0, 0.0)

    def kick_speed(self, d: FloatArray) -> FloatArray:
        """The kick speeds for passes over ``d`` m, m/s."""
        if self.physics is None:
            return np.full(np.shape(d), self.ball_speed)
        return self.physics.kick_speed(d)[0]


@dataclass(frozen=True)
class Settings:
    """What every judged kick of a run shares: the field, rSim's field type and the limits."""

    field: Field
    kind: int
    limits: Limits
    robot_radius: float


@dataclass
class Kicks:
    """Kicks to judge, flat.

    (N, 2) passers, receivers, targets; (N,) headings and kick speeds; (N, m, 2) opponents and
    (N, t, 2) standing teammates (NaN rows: absent).
    """

    a: FloatArray
    b: FloatArray
    c: FloatArray
    heading: FloatArray
    v0: FloatArray
    opponents: FloatArray
    mates: FloatArray

    def part(self, lo: int, hi: int) -> Kicks:
        """The kicks ``lo:hi``."""
        return Kicks(*(getattr(self, f)[lo:hi] for f in self.__dataclass_fields__))


def _reach(a: FloatArray, u: FloatArray, v0: float, field: Field) -> tuple[FloatArray, FloatArray]:
    """The ball's possible path, a bound (:data:`BOUND_BALL`): (J, 2) points every 5 cm and (J,) times."""
    half = np.array([field.half_length, field.half_width])
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(u > 0, (half - a) / u, np.where(u < 0, (-half - a) / u, np.inf))
    s_end = min(float(t.min()), float(BOUND_BALL.reach(v0)))
    s = np.linspace(0.0, max(s_end, 0.0), max(2, int(s_end / 0.05) + 2))
    return a + np.outer(s, u), BOUND_BALL.time_to(v0, s)


def _who_matters(k: Kicks, i: int, field: Field, v_max: float) -> tuple[np.ndarray, np.ndarray]:
    """The opponents and the standing teammates of kick ``i`` that can touch the ball (indices)."""
    u = np.array([math.cos(k.heading[i]), math.sin(k.heading[i])])
    path, times = _reach(k.a[i], u, float(k.v0[i]), field)
    touch = RSIM_ROBOT_RADIUS + RSIM_BALL_RADIUS + MARGIN

    def dist(robots: FloatArray) -> FloatArray:
        d = robots[:, None, :] - path[None, :, :]
        return np.asarray(np.hypot(d[..., 0], d[..., 1]) - touch)  # (n, J); NaN rows stay NaN

    opp = np.flatnonzero((dist(k.opponents[i]) <= v_max * times[None, :]).any(axis=1))
    mates = np.flatnonzero((dist(k.mates[i]) <= 0.0).any(axis=1))
    return opp, mates


@dataclass
class World:
    """One kick's robots in rSim.

    Blue are the passer, the receiver and the standing teammates (``mates``: their rows in the
    kick's teammates), yellow the opponents (``opp``: their rows).
    """

    sim: Any
    opp: np.ndarray
    mates: np.ndarray
    v_max: FloatArray
    a_max: FloatArray
    delay: FloatArray

    @property
    def n(self) -> int:
        """The robots in the world."""
        return len(self.v_max)


def _world(robosim: ModuleType, s: Settings, k: Kicks, i: int) -> World:
    """Kick ``i``'s world: the ball on the passer's kicker, only the robots that can matter."""
    lim = s.limits
    opp, mates = _who_matters(k, i, s.field, lim.theirs.v_max)
    h = float(k.heading[i])
    deg = math.degrees(h) % 360.0
    passer = k.a[i] - KICKER * np.array([math.cos(h), math.sin(h)])
    blue = [[*passer, deg], [*k.b[i], deg]] + [[*k.mates[i, j], 0.0] for j in mates]
    yellow = [[*k.opponents[i, j], 0.0] for j in opp]
    ball = [float(k.a[i, 0]), float(k.a[i, 1]), 0.0, 0.0, 0.0, 0.0]
    sim = robosim.SSL(s.kind, len(blue), len(yellow), STEP_MS, ball, blue, yellow)
    n_b, n_y = len(blue), len(yellow)
    ours, theirs = lim.ours, lim.theirs
    v_max = np.array([ours.v_max] * n_b + [theirs.v_max] * n_y)
    a_max = np.array([ours.a_max] * n_b + [theirs.a_max] * n_y)
    delay = np.array([np.inf, lim.delay_ours] + [np.inf] * (n_b - 2) + [lim.delay_theirs] * n_y)
    return World(sim, opp, mates, v_max, a_max, delay)  # delay inf: stands


def _toucher(w: World, d: FloatArray, jumped: bool) -> tuple[int, int]:
    """Who touched the ball this step: (outcome, robot index in the world), or (-1, -1)."""
    touch = RSIM_ROBOT_RADIUS + RSIM_BALL_RADIUS
    near = d <= touch + (NEAR_TOUCH if jumped else TOUCH_TOL)
    near[0] = False  # the passer does not play the ball it kicked
    if not near.any():
        return -1, -1
    n_b = 2 + len(w.mates)
    if near[1]:
        return COMPLETED, 1
    if near[n_b:].any():
        return INTERCEPTED, n_b + int(np.argmin(np.where(near[n_b:], d[n_b:], np.inf)))
    return BLOCKED, 2 + int(np.argmin(np.where(near[2:n_b], d[2:n_b], np.inf)))


def _play(robosim: ModuleType, s: Settings, k: Kicks, i: int) -> tuple[int, float, FloatArray, int, int]:
    """Kick ``i`` played in rSim: outcome, time, ball point, interceptor and blocker (-1: none)."""
    w = _world(robosim, s, k, i)
    dt = STEP_MS / 1000.0
    acts = np.zeros((w.n, 8))
    acts[0, 5] = float(k.v0[i]) + KICK_LOSS
    v_cmd = np.zeros((w.n, 2))
    target = np.broadcast_to(k.b[i], (w.n, 2)).copy()
    planned, turned = k.c[i], False
    prev_v = float(k.v0[i]) * np.array([math.cos(k.heading[i]), math.sin(k.heading[i])])
    half = np.array([s.field.half_length, s.field.half_width])
    prev_xy = np.asarray(w.sim.get_state())[5:].reshape(w.n, 11)[:, :2]
    touch = RSIM_ROBOT_RADIUS + RSIM_BALL_RADIUS
    for step in range(1, int(MAX_TIME / dt) + 1):
        w.sim.step(acts.tolist())
        st = np.asarray(w.sim.get_state())
        t, ball, bv = step * dt, st[0:2], st[3:5]
        rob = st[5:].reshape(w.n, 11)
        xy = rob[:, :2]
        d = np.hypot(xy[:, 0] - ball[0], xy[:, 1] - ball[1])
        jumped = step > 1 and float(np.hypot(*(bv - prev_v))) > JUMP
        what, who = _toucher(w, d, jumped)
        if what >= 0:
            return _ended(w, what, who, t, ball)
        if np.any(np.abs(ball) > half):
            return OUT, t, ball, -1, -1
        speed = float(np.hypot(bv[0], bv[1]))
        if step > 1 and speed < 0.02:
            return STOPPED, t, ball, -1, -1
        prev_v = bv
        path, times = ball_path(ball, bv, 3.0, 0.02)
        vel = (xy - prev_xy) / dt
        prev_xy = xy
        runs = earliest_points(xy, w.v_max, w.a_max, path, times, touch, SLACK, vel)
        there = float(np.hypot(*(xy[1] - planned))) < 0.05
        turned = turned or there or min(float(d[1]), float(np.hypot(*(ball - planned)))) < NEAR
        target[1:] = runs[1:]
        if not turned:  # where the ball's line passes the planned point
            target[1] = path[np.argmin(np.hypot(path[:, 0] - planned[0], path[:, 1] - planned[1]))]
        moving = t >= w.delay
        target = np.where(moving[:, None], target, xy)
        v_cmd, local = command(xy, np.radians(rob[:, 2]), target, v_cmd, w.v_max, w.a_max, dt)
        acts[:, 1:3] = local
        acts[0, 5] = 0.0
    return STOPPED, MAX_TIME, np.asarray(w.sim.get_state())[0:2], -1, -1


def _ended(
    w: World, what: int, who: int, t: float, ball: FloatArray
) -> tuple[int, float, FloatArray, int, int]:
    """The result of a touch by robot ``who`` of the world, indices mapped back to the kick's rows."""
    n_b = 2 + len(w.mates)
    if what == INTERCEPTED:
        return what, t, ball, int(w.opp[who - n_b]), -1
    if what == BLOCKED:
        return what, t, ball, -1, int(w.mates[who - 2])
    return what, t, ball, -1, -1


def judge(s: Settings, k: Kicks) -> tuple[np.ndarray, FloatArray, FloatArray, np.ndarray, np.ndarray]:
    """Every kick of ``k`` played in rSim, one after another.

    Returns (N,) outcomes, times, (N, 2) points, (N,) interceptors and blockers (-1: none), the
    illegal receptions marked.
    """
    robosim = load_robosim()
    played = [_play(robosim, s, k, i) for i in range(len(k.v0))]
    outcome = np.array([p[0] for p in played], dtype=np.int8)
    time = np.array([p[1] for p in played], dtype=float)
    point = np.array([p[2] for p in played], dtype=float).reshape(-1, 2)
    who = np.array([p[3] for p in played], dtype=np.int64)
    mate = np.array([p[4] for p in played], dtype=np.int64)
    return illegal_receptions(outcome, point, s.field, s.robot_radius), time, point, who, mate


#: Kicks per task on worker processes or Ray.
TASK = 8

_SETTINGS: dict[str, Settings] = {}


def _set(settings: Settings) -> None:
    _SETTINGS["s"] = settings


def _judge_here(k: Kicks) -> tuple[np.ndarray, FloatArray, FloatArray, np.ndarray, np.ndarray]:
    return judge(_SETTINGS["s"], k)


def _tasks(k: Kicks) -> Iterator[Kicks]:
    return (k.part(lo, lo + TASK) for lo in range(0, len(k.v0), TASK))


def _judged(s: Settings, k: Kicks, jobs: int | None, ray: str | None) -> list[Any]:
    """:func:`judge` of every task of ``k``, in order: here, on ``jobs`` worker processes, or on Ray."""
    load_robosim()
    if ray is not None:
        from fuzzypass import cluster

        cluster.connect(ray)
        return list(cluster.ray_map(judge, _tasks(k), shared=s))
    return list(ordered_map(_judge_here, _tasks(k), jobs=resolve_jobs(jobs), initializer=_set, initargs=(s,)))


def rsim_kicks(
    a: Any,
    receiver: Any,
    target: Any,
    opponents: Any,
    field: Field,
    speeds: Speeds,
    errors: Any,
    *,
    physics: Physics | str | None = None,
    teammates: Any = None,
    jobs: int | None = 1,
    ray: str | None = None,
) -> KickOutcomes:
    """:func:`fuzzypass.simulate.simulate_kicks`, judged in rSim: every kick played in its own world.

    Args:
        a: (S, 2) passers.
        receiver: (S, 2) receivers.
        target: (S, 2) pass points the kicks aim at.
        opponents: (S, m, 2) opponents (NaN rows: absent).
        field: The field: Division A's or B's (:func:`field_type`).
        speeds: The paper's speeds (its physics' kick speed and robots).
        errors: (S, K) kick direction errors, radians.
        physics: The physics whose kick speeds and robot limits the judge takes (the paper's
            when ``None``), or its name.
        teammates: (S, t, 2) the standing teammates (NaN rows: absent); ``None``: none.
        jobs: Worker processes (:func:`fuzzypass.parallel.resolve_jobs`; ``None``: every core).
        ray: Play on the Ray cluster at this address instead.

    Returns:
        The :class:`~fuzzypass.simulate.KickOutcomes`, (S, K): ``receiver_time`` is when the
        receiver touched the ball (``inf``: it did not), ``opponent_times`` is ``inf`` but for the
        interceptor, ``velocity`` the kick's.

    Raises:
        RsimMissing: rSim is not installed.
        ValueError: A field rSim does not have.
    """
    phys = get_physics(physics)
    lim = Limits.of(phys, speeds)
    s = Settings(
        field,
        field_type(field),
        lim,
        phys.robot_radius if isinstance(phys, RealisticPhysics) else ROBOT_RADIUS,
    )
    a_, b_, c_ = (np.asarray(x, dtype=float).reshape(-1, 2) for x in (a, receiver, target))
    e = np.asarray(errors, dtype=float)
    n_s, n_k = e.shape
    o_ = np.asarray(opponents, dtype=float).reshape(n_s, -1, 2)
    m_ = (
        np.full((n_s, 0, 2), np.nan)
        if teammates is None
        else np.asarray(teammates, dtype=float).reshape(n_s, -1, 2)
    )
    heading = np.arctan2(c_[:, 1] - a_[:, 1], c_[:, 0] - a_[:, 0])[:, None] + e  # (S, K)
    v0 = lim.kick_speed(np.hypot(c_[:, 0] - a_[:, 0], c_[:, 1] - a_[:, 1]))
    rep = np.repeat(np.arange(n_s), n_k)
    k = Kicks(a_[rep], b_[rep], c_[rep], heading.reshape(-1), v0[rep], o_[rep], m_[rep])
    parts = _judged(s, k, jobs, ray)
    outcome, time, point, who, mate = (np.concatenate([p[j] for p in parts]) for j in range(5))
    opp_times = np.full((n_s * n_k, o_.shape[1]), np.inf)
    hit = np.flatnonzero(who >= 0)
    opp_times[hit, who[hit]] = time[hit]
    u = np.stack([np.cos(heading), np.sin(heading)], axis=-1)
    return KickOutcomes(
        outcome=outcome.reshape(n_s, n_k),
        interceptor=who.reshape(n_s, n_k),
        blocker=mate.reshape(n_s, n_k),
        time=time.reshape(n_s, n_k),
        point=point.reshape(n_s, n_k, 2),
        receiver_time=np.where(np.isin(outcome, (COMPLETED, ILLEGAL)), time, np.inf).reshape(n_s, n_k),
        opponent_times=opp_times.reshape(n_s, n_k, -1),
        velocity=u * v0[:, None, None],
    )


def play_rsim(
    sit: Situation, policies: Mapping[str, Policy], jobs: int | None = 1, ray: str | None = None
) -> Piece:
    """:func:`fuzzypass.chunks.play` with every kick judged in rSim (no shots, chips or calibration).

    The policies choose in order, here (the random one draws from ``sit.rng`` as under the other
    judge). A pass two policies chose alike (the same scene, receiver and point) is played once:
    its kicks are the same commands, so rSim gives the same outcomes. The passes go in the order of
    their scenes, so ``jobs`` and ``ray`` change nothing but the time.

    Args:
        sit: The chunk's situation (its judging physics, kick errors and standing teammates).
        policies: The policies, by name.
        jobs: Worker processes for the kicks (``None``: every core).
        ray: Play the kicks on the Ray cluster at this address instead.

    Returns:
        The :class:`~fuzzypass.chunks.Piece`: each policy's (S, K) outcomes and progress (m).
    """
    n_s = len(sit.a)
    rows = np.arange(n_s)
    chosen = []
    for policy in policies.values():
        choice = policy(sit)
        chosen.append(np.column_stack([rows, choice[0], choice[1]]))
    keys, inverse = np.unique(np.concatenate(chosen), axis=0, return_inverse=True)
    s, r = keys[:, 0].astype(np.intp), keys[:, 1].astype(np.intp)
    out = rsim_kicks(
        sit.a[s],
        sit.receiver_xy[s, r],
        keys[:, 2:4],
        sit.opponents[s],
        sit.scenes.field,
        sit.scenes.speeds,
        sit.errors[s],
        physics=sit.physics,
        teammates=sit.teammates[s, r],
        jobs=jobs,
        ray=ray,
    )
    goal = sit.scenes.field.goal
    before = np.hypot(sit.a[s, 0] - goal[0], sit.a[s, 1] - goal[1])
    progress = before[:, None] - np.hypot(out.point[..., 0] - goal[0], out.point[..., 1] - goal[1])
    which = inverse.reshape(len(policies), n_s)
    kicks = {name: (out.outcome[which[p]], progress[which[p]]) for p, name in enumerate(policies)}
    return Piece(kicks)
