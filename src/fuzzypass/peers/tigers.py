"""TIGERs Mannheim's pass rating, re-implemented here from its published formulas and constants.

Sources (TIGERs Mannheim's Sumatra, ``modules/moduli-ai``): ``metis/pass/rating/``
``PassInterceptionMovingRobotRater`` (interception along the ball path), ``PassabilityRater``,
``PassPressureRater``, ``GoalRater``, ``metis/pass/PassSelectionCalc`` (the phases) and
``metis/kicking/PassFactory`` (the kick speed). No code of theirs is copied; the formulas are
written again from their published form, with the constants as the module-level values below.

- **Ball** (:data:`BALL`): two-phase, sliding at -3.0 m/s^2, rolling at -0.26 m/s^2 after the
  switch at 0.64 of the kick speed; a pass is kicked to arrive at 3.2 m/s, capped at 6.2 m/s
  (:func:`kick_speed`).
- **Interception** (:func:`interception`): along the predicted ball path, for every opponent
  and time ``t``, ``(|ball(t) - opponent| - r_slow(t)) / (r_fast(t) - r_slow(t))`` with
  :func:`reach_fast` (an opponent accelerating flat out, 3 m/s^2 up to 3 m/s, no delay) and
  :func:`reach_slow` (one that must stop: 1 m/s^2 up to 1 m/s, braking at 2.5 m/s^2, after
  0.08 s), both plus 0.1415 m. The minimum over opponents and times, clamped to ``[0, 1]``, is
  the score; 0 makes the pass worth 0. Own robots within 3 m of the passer (not the pass's
  receiver) count as blockers, like opponents.
- **Passability** (:func:`passability`): ``min(1, v_receive / 2)``, 0 below a 1 m/s kick.
- **Pressure** (:func:`pressure`) and **goal** (:func:`goal_rating`: the open angle / 0.3 rad,
  at most 1).
- **Selection** (:func:`selection_key`): in phases, each with a threshold; the first phase
  whose best valid score reaches its threshold decides, and among its winners (at least 95%
  of its best score) the highest interception score is chosen.

The peer rates fuzzypass's own candidate points (:func:`choose`), and the judge (fuzzypass's
simulator) kicks the chosen pass with the judging physics' own kick rule, the same for every
policy: the policies compete on the choice of receiver and point.

Our reading, where the published facts leave a detail open:

- **r_slow's "must stop"**: after the 0.08 s reaction the opponent accelerates, then brakes so
  that it stands still at ``t`` (a triangle or trapezoid of speed); ``r_slow(t)`` is how far
  that gets. ``r_fast - r_slow`` is clamped to at least :data:`MIN_RADIUS_GAP`.
- **Times along the ball path**: :data:`TIME_SAMPLES` equally spaced times ``T k / N``,
  ``k = 1..N``, up to the ball's arrival ``T`` at the pass point (a Python loop over those few
  samples, vectorised over every scene, candidate and robot).
- **Pressure**: the distance from the pass point to the nearest opponent over
  :data:`PRESSURE_RADIUS`, at most 1 (1 without opponents).
- **Phases** (:data:`PHASES`): "goal" (passability x interception x goal, threshold 0.5),
  "pressure" (passability x interception x pressure, threshold 0.3), then "any"
  (passability x interception, threshold 0: it decides whenever a candidate is valid).
- **The open angle** is the widest window of the goal mouth not shadowed by an opponent's
  disk of robot radius (:func:`fuzzypass.peers.open_goal_angle`). Robots start at rest
  (fuzzypass scenes carry no velocities).

Example:
    >>> import numpy as np
    >>> from fuzzypass.world import FIELD_PRESETS
    >>> r = rate(np.zeros((1, 2)), np.array([[[[3.0, 0.0]]]]), np.array([[[3.0, 0.5]]]),
    ...          np.full((1, 1, 2), np.nan), FIELD_PRESETS["ssl-a"].field)
    >>> float(r.interception[0, 0, 0]), float(r.passability[0, 0, 0]), float(r.pressure[0, 0, 0])
    (1.0, 1.0, 1.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.peers import choose_in_blocks, open_goal_angle
from fuzzypass.physics import ROBOT_RADIUS, BallModel, RobotModel
from fuzzypass.util import BoolArray, FloatArray, IndexArray
from fuzzypass.world import Field, SceneBatch

__all__ = [
    "BALL",
    "PHASES",
    "Phase",
    "Rating",
    "blockers",
    "choose",
    "goal_rating",
    "interception",
    "kick_speed",
    "passability",
    "pressure",
    "rate",
    "reach_fast",
    "reach_slow",
    "selection_key",
]

BALL = BallModel(acc_slide=-3.0, acc_roll=-0.26, k_switch=0.64)
"""TIGERs' two-phase ball."""
RECEIVE_SPEED = 3.2
"""The speed a pass is kicked to arrive with, m/s."""
MAX_KICK_SPEED = 6.2
"""Fastest kick, m/s."""
FAST_ROBOT = RobotModel(a_max=3.0, v_max=3.0)
"""The fast opponent: flat out from rest, no delay."""
SLOW_SPEED = 1.0
"""The slow opponent's top speed, m/s."""
SLOW_ACCELERATION = 1.0
"""Its acceleration, m/s^2."""
SLOW_BRAKING = 2.5
"""Its braking, m/s^2."""
SLOW_DELAY = 0.08
"""Its reaction time, s."""
REACH_MARGIN = 0.1415
"""Added to both reach radii, m."""
MIN_RADIUS_GAP = 0.01
"""``r_fast - r_slow`` is at least this, m (both are equal at the kick)."""
TIME_SAMPLES = 16
"""Times sampled along the ball path."""
BLOCKER_RADIUS = 3.0
"""Own robots this near the passer count as blockers, m."""
MIN_PASS_KICK = 1.0
"""Passability is 0 below this kick speed, m/s."""
PASSABLE_RECEIVE_SPEED = 2.0
"""Passability is ``min(1, v_receive / this)``, m/s."""
PRESSURE_RADIUS = 1.0
"""An opponent this far from the pass point or farther puts no pressure on it, m (our reading)."""
GOAL_ANGLE = 0.3
"""An open angle of this many radians or more is a full goal rating."""
WINNER_SHARE = 0.95
"""A phase's winners score at least this share of its best."""


@dataclass(frozen=True)
class Phase:
    """A phase of the selection: its name, its threshold, and whether it rates the goal or the pressure.

    Attributes:
        name: Its name.
        threshold: It decides when its best valid score reaches this.
        goal: Its score multiplies in the goal rating.
        pressure: Its score multiplies in the pressure rating.
    """

    name: str
    threshold: float
    goal: bool = False
    pressure: bool = False


PHASES: tuple[Phase, ...] = (
    Phase("goal", 0.5, goal=True),
    Phase("pressure", 0.3, pressure=True),
    Phase("any", 0.0),
)
"""The phases in order (our reading of the thresholds); every score is passability x interception x ...."""


def kick_speed(d: ArrayLike) -> FloatArray:
    """The kick speed that arrives at distance ``d`` at 3.2 m/s on :data:`BALL`, at most 6.2 m/s.

    Example:
        >>> kick_speed([0.0, 1.0, 4.0, 15.0]).round(4).tolist()
        [3.2, 4.0299, 5.1709, 6.2]
    """
    result: FloatArray = np.minimum(BALL.kick_speed_for(d, RECEIVE_SPEED), MAX_KICK_SPEED)
    return result


def reach_fast(t: ArrayLike) -> FloatArray:
    """How far the fast opponent gets in ``t`` s (3 m/s^2 up to 3 m/s, no delay), plus 0.1415 m.

    Example:
        >>> reach_fast([0.0, 1.0, 2.0]).round(4).tolist()
        [0.1415, 1.6415, 4.6415]
    """
    result: FloatArray = FAST_ROBOT.distance(t, 0.0) + REACH_MARGIN
    return result


def reach_slow(t: ArrayLike) -> FloatArray:
    """How far the slow opponent gets and stands still at ``t`` s, plus 0.1415 m.

    After :data:`SLOW_DELAY` it accelerates at 1 m/s^2 (up to 1 m/s) and brakes at 2.5 m/s^2 so as
    to stop at ``t``.

    Example:
        >>> reach_slow([0.0, 0.08, 1.08, 2.48]).round(5).tolist()
        [0.1415, 0.1415, 0.49864, 1.8415]
    """
    tau = np.maximum(np.asarray(t, dtype=float) - SLOW_DELAY, 0.0)
    a, b, v = SLOW_ACCELERATION, SLOW_BRAKING, SLOW_SPEED
    peak = tau * a * b / (a + b)  # accelerate for peak / a, brake for peak / b: together tau
    t_full = v / a + v / b
    triangle = 0.5 * peak * tau
    trapezoid = v * v / (2.0 * a) + v * v / (2.0 * b) + v * (tau - t_full)
    result: FloatArray = np.where(peak <= v, triangle, trapezoid) + REACH_MARGIN
    return result


def blockers(passer: FloatArray, teammates: FloatArray) -> FloatArray:
    """The own robots that block each receiver's passes: within 3 m of the passer, not the receiver.

    Args:
        passer: (S, 2) the passers.
        teammates: (S, R, 2) the receivers (the passer left out), in the candidates' receiver order.

    Returns:
        (S, R, R, 2): for receiver ``r``'s passes, teammate ``r'``'s position where it blocks, else NaN.

    Example:
        >>> b = blockers(np.zeros((1, 2)), np.array([[[1.0, 0.0], [2.0, 0.0], [5.0, 0.0]]]))
        >>> np.isnan(b[0, ..., 0]).tolist()
        [[True, False, True], [False, True, True], [False, False, True]]
    """
    n_r = teammates.shape[1]
    near = np.hypot(*(teammates - passer[:, None, :]).transpose(2, 0, 1)) <= BLOCKER_RADIUS  # (S, R)
    counts = near[:, None, :] & ~np.eye(n_r, dtype=bool)[None]  # (S, R, R')
    result: FloatArray = np.where(counts[..., None], teammates[:, None, :, :], np.nan)
    return result


def interception(passer: ArrayLike, points: ArrayLike, obstacles: ArrayLike, kick: ArrayLike) -> FloatArray:
    """The interception score: the minimum over robots and sampled times, clamped to ``[0, 1]``.

    Args:
        passer: The passer, broadcastable to ``points``.
        points: Pass points, ``(..., 2)``.
        obstacles: Opponents and blockers, broadcastable to ``(..., M, 2)`` (NaN rows: absent).
        kick: Kick speeds on :data:`BALL`, broadcastable to ``(...,)``, m/s.

    Returns:
        ``(...,)``: 1 where no robot comes near, 0 where one surely gets the ball. The radii are
        the same for every robot, so the minimum over robots at a time is the nearest robot's
        score: one squared distance per robot and time, from ``|o - a|^2`` and ``u . (o - a)``.

    Example:
        >>> interception([0.0, 0.0], [[4.0, 0.0], [4.0, 0.0]], [[[2.0, 0.0]], [[2.0, 6.0]]], 5.0).tolist()
        [0.0, 1.0]
    """
    p = np.asarray(points, dtype=float)
    a = np.asarray(passer, dtype=float)
    o = np.asarray(obstacles, dtype=float)
    v = np.asarray(kick, dtype=float)
    to_p = p - a
    d = np.hypot(to_p[..., 0], to_p[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(d[..., None] > 0, to_p / d[..., None], 0.0)
    arrive = BALL.time_to(v, d)
    arrive = np.where(np.isinf(arrive), BALL.stop_time(v), arrive)
    # |o - ball(t)|^2 = |o - a|^2 - 2 s(t) u.(o - a) + s(t)^2 with s(t) the ball's distance: the
    # radii do not depend on the robot, so the minimum over robots is the nearest robot's
    rel = o - a[..., None, :]
    far2 = rel[..., 0] * rel[..., 0] + rel[..., 1] * rel[..., 1]  # (..., M), no candidate axis
    along = rel[..., 0] * u[..., None, 0] + rel[..., 1] * u[..., None, 1]  # (..., M)
    absent = np.isnan(far2)
    far2 = np.where(absent, np.inf, far2)
    along = np.where(np.isnan(along), 0.0, along)
    best = np.full(np.broadcast_shapes(d.shape, along.shape[:-1]), np.inf)
    for k in range(1, TIME_SAMPLES + 1):  # a few times along the path; everything else at once
        t = arrive * (k / TIME_SAMPLES)
        s = BALL.distance(v, t)
        gap2 = along * (-2.0 * s)[..., None]
        gap2 += far2
        nearest = np.sqrt(np.maximum(gap2.min(axis=-1, initial=np.inf) + s * s, 0.0))
        r_slow = reach_slow(t)
        span = np.maximum(reach_fast(t) - r_slow, MIN_RADIUS_GAP)
        best = np.minimum(best, (nearest - r_slow) / span)
    result: FloatArray = np.clip(best, 0.0, 1.0)
    return result


def passability(kick: ArrayLike, receive: ArrayLike) -> FloatArray:
    """``min(1, v_receive / 2)``, and 0 below a 1 m/s kick.

    Example:
        >>> passability([0.5, 1.5, 3.0], [0.4, 1.2, 2.9]).tolist()
        [0.0, 0.6, 1.0]
    """
    k, r = np.asarray(kick, dtype=float), np.asarray(receive, dtype=float)
    result: FloatArray = np.where(k < MIN_PASS_KICK, 0.0, np.minimum(1.0, r / PASSABLE_RECEIVE_SPEED))
    return result


def pressure(points: ArrayLike, opponents: ArrayLike) -> FloatArray:
    """The nearest opponent's distance to the point over :data:`PRESSURE_RADIUS`, at most 1 (our reading).

    Example:
        >>> pressure([[0.0, 0.0], [0.0, 0.0]], [[[0.5, 0.0]], [[np.nan, np.nan]]]).tolist()
        [0.5, 1.0]
    """
    p = np.asarray(points, dtype=float)
    gap = np.asarray(opponents, dtype=float) - p[..., None, :]
    nearest = np.fmin.reduce(np.hypot(gap[..., 0], gap[..., 1]), axis=-1, initial=np.inf)
    result: FloatArray = np.minimum(1.0, nearest / PRESSURE_RADIUS)
    return result


def goal_rating(open_angle: ArrayLike) -> FloatArray:
    """The open angle (radians) over 0.3, at most 1.

    Example:
        >>> goal_rating([0.0, 0.15, 0.6]).tolist()
        [0.0, 0.5, 1.0]
    """
    result: FloatArray = np.minimum(1.0, np.asarray(open_angle, dtype=float) / GOAL_ANGLE)
    return result


@dataclass(frozen=True)
class Rating:
    """Every rating of each candidate, each ``(S, R, n_c)``.

    Attributes:
        kick_speed: The peer's kick speed, m/s.
        receive_speed: The ball's speed at the pass point, m/s.
        interception: :func:`interception`.
        passability: :func:`passability`.
        pressure: :func:`pressure`.
        goal: :func:`goal_rating` of the open angle.
    """

    kick_speed: FloatArray
    receive_speed: FloatArray
    interception: FloatArray
    passability: FloatArray
    pressure: FloatArray
    goal: FloatArray

    def phase_score(self, phase: Phase) -> FloatArray:
        """A phase's score: passability x interception, times the goal or pressure rating it names."""
        score = self.passability * self.interception
        if phase.goal:
            score = score * self.goal
        if phase.pressure:
            score = score * self.pressure
        return score


def rate(
    passer: FloatArray, candidates: FloatArray, teammates: FloatArray, opponents: FloatArray, field: Field
) -> Rating:
    """TIGERs' ratings of every candidate of every scene.

    Args:
        passer: (S, 2) the passers.
        candidates: (S, R, n_c, 2) the pass points.
        teammates: (S, R, 2) the receivers, in the candidates' receiver order (for the blockers).
        opponents: (S, m, 2) the opponents (NaN rows: absent).
        field: The field.

    Returns:
        The :class:`Rating` (every rating ``(S, R, n_c)``).

    Example:
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> r = rate(np.zeros((1, 2)), np.array([[[[3.0, 0.0]]]]), np.array([[[3.0, 0.5]]]),
        ...          np.array([[[1.5, 0.05]]]), FIELD_PRESETS["ssl-a"].field)
        >>> float(r.interception[0, 0, 0])
        0.0
    """
    a = passer[:, None, None, :]
    d = candidates - a
    dist = np.hypot(d[..., 0], d[..., 1])
    kick = kick_speed(dist)
    opp = opponents[:, None, None, :, :]
    own = blockers(passer, teammates)[:, :, None, :, :]  # (S, R, 1, R', 2)
    obstacles = np.concatenate([np.broadcast_to(opp, (*own.shape[:3], opp.shape[3], 2)), own], axis=3)
    angle = open_goal_angle(candidates, opp, field.goal, field.goal_width, ROBOT_RADIUS)
    receive = BALL.speed_at(kick, dist)
    return Rating(
        kick_speed=kick,
        receive_speed=receive,
        interception=interception(a, candidates, obstacles, kick),
        passability=passability(kick, receive),
        pressure=pressure(candidates, opp),
        goal=goal_rating(angle),
    )


def selection_key(rating: Rating, valid: BoolArray) -> FloatArray:
    """A key whose highest valid value is the phases' choice (``(S, R, n_c)``).

    The first phase of :data:`PHASES` whose best valid score reaches its threshold decides;
    its winners (valid, at least :data:`WINNER_SHARE` of its best) get ``1 + interception``,
    every other candidate 0.

    Example:
        >>> one = np.ones((1, 1, 3))
        >>> r = Rating(one, one, np.array([[[1.0, 0.95, 0.2]]]), one, np.array([[[0.92, 1.0, 1.0]]]),
        ...            np.zeros((1, 1, 3)))  # no goal phase; pressure scores 0.92, 0.95, 0.2: two winners
        >>> selection_key(r, np.ones((1, 1, 3), dtype=bool)).tolist()
        [[[2.0, 1.95, 0.0]]]
    """
    n_s = valid.shape[0]
    scores = np.stack([np.where(valid, rating.phase_score(ph), -np.inf).reshape(n_s, -1) for ph in PHASES])
    best = scores.max(axis=2)  # (phases, S)
    thresholds = np.array([ph.threshold for ph in PHASES])[:, None]
    phase = np.argmax(best >= thresholds, axis=0)  # the first that decides (0 where none is valid)
    rows = np.arange(n_s)
    chosen, top = scores[phase, rows], best[phase, rows]
    winners = valid.reshape(n_s, -1) & (chosen >= WINNER_SHARE * top[:, None])
    key = np.where(winners, 1.0 + rating.interception.reshape(n_s, -1), 0.0)
    result: FloatArray = key.reshape(valid.shape)
    return result


def choose(scenes: SceneBatch, candidates: FloatArray, valid: BoolArray) -> tuple[IndexArray, FloatArray]:
    """Each scene's choice by TIGERs' phases among the valid candidates (receiver 0's spot if none is valid).

    Args:
        scenes: The scenes.
        candidates: (S, R, n_c, 2) fuzzypass's candidate points (:attr:`Decision.candidates`).
        valid: (S, R, n_c) the ones allowed (:attr:`Decision.valid`); no other is chosen.

    Returns:
        (S,) receiver indices and (S, 2) pass points.

    Example:
        >>> from fuzzypass.planner import decide
        >>> from fuzzypass.world import random_scenes
        >>> import fuzzypass
        >>> batch = random_scenes(0, 4)
        >>> d = decide(batch, fuzzypass.load_system("paper"))
        >>> r, point = choose(batch, d.candidates, d.valid)
        >>> r.shape, point.shape
        ((4,), (4, 2))
    """
    _, n_r, n_c = valid.shape
    per_scene = 2 * n_r * n_c * (scenes.opponent_xy.shape[1] + n_r)
    return choose_in_blocks(
        scenes,
        candidates,
        valid,
        per_scene,
        lambda a, pts, b, o, f, ok: selection_key(rate(a, pts, b, o, f), ok),
    )
