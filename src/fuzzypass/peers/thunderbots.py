"""UBC Thunderbots' pass rating, re-implemented here from its published formulas and constants.

Sources (UBC-Thunderbots/Software): ``src/software/ai/passing/cost_function.cpp`` (the
factors), ``src/software/ai/passing/pass.cpp`` (the kick speed from a two-phase ball) and
``src/proto/parameters.proto`` (the constants). No code of theirs is copied; the formulas
are written again from their published form, with the constants as the module-level values
below.

A pass to point ``p`` from the passer ``a`` is rated by a product of factors in ``[0, 1]``,
with Thunderbots' ``sigmoid(v, offset, width) = 1 / (1 + exp((8 / width) (offset - v)))``:

- field position (:func:`on_field`, :func:`near_own_goal`, :func:`off_enemy_defense_area`):
  a rectangle sigmoid over the field shrunk by 0.3 m (width 0.1); ``1 - exp(-0.3 * 5^(d - 2))``
  with ``d`` the distance to our own goal's centre; a sigmoid of the signed distance to the
  opponent's defense area (width 0.1), about 0 inside;
- not too close (:func:`not_too_close`): ``sigmoid(|p - a|, 1.5, 2)``;
- friendly capability (:func:`friendly_capability`): the teammate nearest ``p`` only,
  ``sigmoid(t_ball, t_robot + 0.1, 0.4)`` with ``t_ball = |p - a| / v_kick + 0.3`` and the
  robot from rest at 3 m/s^2 up to 2.5 m/s;
- forward (:func:`forward`): ``sigmoid(p_x, min(0, a_x) - 1, 4)``;
- enemy risk: ``1 - max(intercept, proximity)``; :func:`intercept_risk` is, per opponent at
  its closest point ``q`` of the pass, ``clamp(4 (t_ball(q) - t_enemy(q)), 0, 1)``, maximal over
  opponents (enemies at 3 m/s and 4 m/s^2 that may arrive at 0.5 m/s, :func:`arrival_time`);
  :func:`proximity_risk` is ``sigmoid(sum exp(-d^2 / 0.5), 1, 2)`` with ``d`` each opponent's
  distance to ``p``;
- shot (:func:`shot_score`): the open angle to the goal, clamped at 10 degrees, mapped
  linearly onto ``[0.5, 1]``.

The kick speed (:func:`kick_speed`) is the one at which Thunderbots' two-phase ball (rolling
at -0.5 m/s^2 after the switch at 5/7 of the kick speed) arrives at ``p`` at 2 m/s, clamped
to ``[2, 6]`` m/s. Thunderbots' candidates are each robot's spot plus Gaussian samples
refined by gradient ascent; here the peer rates fuzzypass's own candidate points instead
(:func:`choose`), and the judge (fuzzypass's simulator) kicks the chosen pass with the
judging physics' own kick rule, the same for every policy: the policies compete on the
choice of receiver and point.

Our reading, where the published facts leave a detail open:

- **Not too close** is written ``1 - sigmoid(d, 1.5, 2)`` in our brief, which falls with the
  distance and so rewards the very passes the factor's name penalises; we read it as the
  rising ``sigmoid(d, 1.5, 2)`` (0.5 at 1.5 m, 0.018 at 0.5 m, 0.98 at 2.5 m).
- **The sliding phase** of the ball: only the rolling deceleration and the switch are
  published for ``pass.cpp``; we slide at -6.9 m/s^2, the sliding friction of Thunderbots'
  simulator configuration.
- **Ball times**: the friendly factor keeps the published ``|p - a| / v_kick + 0.3 s``; the
  intercept risk takes the two-phase ball's time to the closest point (``inf`` where the
  ball stops short, a sure interception). No robot velocities exist in a fuzzypass scene,
  so every robot starts at rest, with no reaction delay.
- **The defense area** is the opponent's only (at ``+x``, :attr:`Field.defense_width` by
  :attr:`Field.defense_depth`); a field without areas gives the factor 1.
- **The open angle** is the widest window of the goal mouth not shadowed by an opponent's
  disk of robot radius (:func:`fuzzypass.peers.open_goal_angle`), Thunderbots' best shot.

Everything is numpy over every candidate of every scene at once (no Python loop over
scenes, receivers, candidates or opponents); :func:`choose` rates scenes in blocks that only
bound the temporaries' memory.

Example:
    >>> from fuzzypass.world import FIELD_PRESETS
    >>> field = FIELD_PRESETS["ssl-a"].field
    >>> r = rate(np.zeros((1, 2)), np.array([[[[3.0, 0.0]]]]), np.array([[[3.0, 0.5]]]),
    ...          np.full((1, 1, 2), np.nan), field)
    >>> r.score.shape, round(float(r.not_too_close[0, 0, 0]), 4), round(float(r.shot[0, 0, 0]), 2)
    ((1, 1, 1), 0.9975, 1.0)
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
    "FRIENDLY_ROBOT",
    "Rating",
    "arrival_time",
    "choose",
    "forward",
    "friendly_capability",
    "intercept_risk",
    "kick_speed",
    "near_own_goal",
    "not_too_close",
    "off_enemy_defense_area",
    "on_field",
    "proximity_risk",
    "rate",
    "rectangle_sigmoid",
    "shot_score",
    "sigmoid",
]

SIGMOID_STEEPNESS = 8.0
"""The ``8`` of ``sigmoid``: the curve goes from about 0.018 to 0.982 over ``width``."""
FIELD_MARGIN = 0.3
"""The field position's rectangle is the field shrunk by this much on every side, m."""
FIELD_WIDTH = 0.1
"""Width of the field position's and the defense area's sigmoids, m."""
OWN_GOAL_WEIGHT = 0.3
"""``w`` of the own-goal factor ``1 - exp(-w * base^(d - offset))``."""
OWN_GOAL_BASE = 5.0
"""``base`` of the own-goal factor."""
OWN_GOAL_OFFSET = 2.0
"""``offset`` of the own-goal factor, m."""
MIN_PASS_DISTANCE = 1.5
"""Centre of the not-too-close sigmoid, m."""
NOT_TOO_CLOSE_WIDTH = 2.0
"""Its width, m."""
RECEIVE_SPEED = 2.0
"""The speed a pass is kicked to arrive with, m/s."""
MIN_KICK_SPEED = 2.0
"""Slowest kick, m/s."""
MAX_KICK_SPEED = 6.0
"""Fastest kick, m/s."""
BALL = BallModel(acc_slide=-6.9, acc_roll=-0.5, k_switch=5.0 / 7.0)
"""Thunderbots' two-phase ball (the sliding deceleration is our reading)."""
PASS_DELAY = 0.3
"""Added to the friendly factor's ball time, s."""
FRIENDLY_ROBOT = RobotModel(a_max=3.0, v_max=2.5)
"""A teammate from rest: 3 m/s^2 up to 2.5 m/s."""
FRIENDLY_MARGIN = 0.1
"""The teammate should be there this much before the ball, s."""
FRIENDLY_WIDTH = 0.4
"""Width of the friendly sigmoid, s."""
FORWARD_BACK = 1.0
"""How far behind ``min(0, passer x)`` the forward sigmoid is centred, m."""
FORWARD_WIDTH = 4.0
"""Width of the forward sigmoid, m."""
ENEMY_SPEED = 3.0
"""An enemy's top speed, m/s."""
ENEMY_ACCELERATION = 4.0
"""An enemy's acceleration (and braking), m/s^2."""
ENEMY_ARRIVAL_SPEED = 0.5
"""The speed an enemy may still have when it arrives, m/s."""
INTERCEPT_GAIN = 4.0
"""Intercept risk per second the enemy is early, 1/s."""
PROXIMITY_SCALE = 0.5
"""The ``s`` of ``exp(-d^2 / s)``, m^2."""
PROXIMITY_OFFSET = 1.0
"""Centre of the proximity sigmoid."""
PROXIMITY_WIDTH = 2.0
"""Width of the proximity sigmoid."""
SHOT_MAX_DEG = 10.0
"""An open angle of this many degrees or more is a full shot score."""
SHOT_MIN_SCORE = 0.5
"""The shot score of a closed goal."""


def sigmoid(v: ArrayLike, offset: ArrayLike, width: float) -> FloatArray:
    """Thunderbots' sigmoid, ``1 / (1 + exp((8 / width) (offset - v)))``: 0.5 at ``offset``.

    Example:
        >>> sigmoid([0.0, 1.0, 2.0], 1.0, 2.0).round(4).tolist()
        [0.018, 0.5, 0.982]
    """
    z = (SIGMOID_STEEPNESS / width) * (np.asarray(offset, dtype=float) - np.asarray(v, dtype=float))
    result: FloatArray = 1.0 / (1.0 + np.exp(np.minimum(z, 700.0)))
    return result


def rectangle_sigmoid(
    points: ArrayLike, x_lo: float, x_hi: float, y_lo: float, y_hi: float, width: float
) -> FloatArray:
    """About 1 inside the rectangle, 0 outside, 0.5 on a side: the product of each axis' two sigmoids.

    Per axis ``sigmoid(u, lo, w) + sigmoid(-u, -hi, w) - 1`` (``u`` the coordinate).

    Example:
        >>> pts = [[0.0, 0.0], [1.0, 0.0], [2.0, 2.0]]
        >>> rectangle_sigmoid(pts, -1.0, 1.0, -1.0, 1.0, 0.1).round(4).tolist()
        [1.0, 0.5, 0.0]
    """
    p = np.asarray(points, dtype=float)
    x, y = p[..., 0], p[..., 1]
    along_x = sigmoid(x, x_lo, width) + sigmoid(-x, -x_hi, width) - 1.0
    along_y = sigmoid(y, y_lo, width) + sigmoid(-y, -y_hi, width) - 1.0
    result: FloatArray = along_x * along_y
    return result


def on_field(points: ArrayLike, field: Field) -> FloatArray:
    """The rectangle sigmoid over the field shrunk by :data:`FIELD_MARGIN` (width :data:`FIELD_WIDTH`).

    Example:
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> on_field([[0.0, 0.0], [5.7, 0.0]], FIELD_PRESETS["ssl-a"].field).round(4).tolist()
        [1.0, 0.5]
    """
    hl, hw = field.half_length - FIELD_MARGIN, field.half_width - FIELD_MARGIN
    return rectangle_sigmoid(points, -hl, hl, -hw, hw, FIELD_WIDTH)


def near_own_goal(points: ArrayLike, field: Field) -> FloatArray:
    """``1 - exp(-0.3 * 5^(d - 2))``, ``d`` the distance to our own goal's centre ``(-length / 2, 0)``.

    Example:
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> near_own_goal([[-4.0, 0.0], [0.0, 0.0]], FIELD_PRESETS["ssl-a"].field).round(4).tolist()
        [0.2592, 1.0]
    """
    p = np.asarray(points, dtype=float)
    d = np.hypot(p[..., 0] + field.half_length, p[..., 1])
    result: FloatArray = 1.0 - np.exp(
        -OWN_GOAL_WEIGHT * OWN_GOAL_BASE ** np.minimum(d - OWN_GOAL_OFFSET, 50.0)
    )
    return result


def enemy_defense_distance(points: ArrayLike, field: Field) -> FloatArray:
    """Signed distance to the opponent's defense area at ``+x`` (negative inside; ``inf`` without areas).

    Example:
        >>> from fuzzypass.world import Field
        >>> f = Field(12.0, 9.0, 1.8, defense_width=3.6, defense_depth=1.8)
        >>> enemy_defense_distance([[5.0, 0.0], [3.0, 0.0], [3.2, 2.8]], f).round(4).tolist()
        [-0.8, 1.2, 1.4142]
    """
    p = np.asarray(points, dtype=float)
    width, depth = field.defense_width, field.defense_depth
    if not (width > 0 and depth > 0):
        return np.where(np.isnan(p[..., 0] + p[..., 1]), np.nan, np.inf)
    qx = np.maximum(field.half_length - depth - p[..., 0], p[..., 0] - field.half_length)
    qy = np.abs(p[..., 1]) - 0.5 * width
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    result: FloatArray = outside + np.minimum(np.maximum(qx, qy), 0.0)
    return result


def off_enemy_defense_area(points: ArrayLike, field: Field) -> FloatArray:
    """``sigmoid(signed distance to the opponent's defense area, 0, 0.1)``: about 0 inside, 1 away.

    Example:
        >>> from fuzzypass.world import Field
        >>> f = Field(12.0, 9.0, 1.8, defense_width=3.6, defense_depth=1.8)
        >>> off_enemy_defense_area([[5.0, 0.0], [4.2, 0.0], [0.0, 0.0]], f).round(4).tolist()
        [0.0, 0.5, 1.0]
    """
    d = enemy_defense_distance(points, field)
    result: FloatArray = np.where(np.isinf(d), 1.0, sigmoid(np.where(np.isinf(d), 0.0, d), 0.0, FIELD_WIDTH))
    return result


def not_too_close(points: ArrayLike, passer: ArrayLike) -> FloatArray:
    """``sigmoid(|p - a|, 1.5, 2)``: short passes count little (see "our reading").

    Example:
        >>> not_too_close([[0.5, 0.0], [1.5, 0.0], [2.5, 0.0]], [0.0, 0.0]).round(4).tolist()
        [0.018, 0.5, 0.982]
    """
    d = np.asarray(points, dtype=float) - np.asarray(passer, dtype=float)
    return sigmoid(np.hypot(d[..., 0], d[..., 1]), MIN_PASS_DISTANCE, NOT_TOO_CLOSE_WIDTH)


def kick_speed(d: ArrayLike) -> FloatArray:
    """The kick speed that arrives at distance ``d`` at 2 m/s on :data:`BALL`, clamped to ``[2, 6]`` m/s.

    Example:
        >>> kick_speed([0.0, 4.0, 20.0]).round(4).tolist()
        [2.0, 3.8289, 6.0]
    """
    v = BALL.kick_speed_for(d, RECEIVE_SPEED)
    result: FloatArray = np.clip(v, MIN_KICK_SPEED, MAX_KICK_SPEED)
    return result


def friendly_capability(
    points: ArrayLike, passer: ArrayLike, teammates: ArrayLike, kick: ArrayLike
) -> FloatArray:
    """``sigmoid(t_ball, t_robot + 0.1, 0.4)`` for the teammate nearest each point.

    Args:
        points: Pass points, ``(..., 2)``.
        passer: The passer, broadcastable to ``points``.
        teammates: The teammates who may receive, broadcastable to ``(..., n, 2)`` (NaN: absent).
        kick: Kick speeds, broadcastable to ``(...,)``, m/s.

    Returns:
        ``(...,)``; ``t_ball = |p - a| / kick + 0.3`` and ``t_robot`` the nearest teammate's time
        from rest (:data:`FRIENDLY_ROBOT`).

    Example:
        >>> friendly_capability([[4.0, 0.0]], [0.0, 0.0], [[4.0, 1.5]], 4.0).round(4).tolist()
        [0.9751]
    """
    p = np.asarray(points, dtype=float)
    gap = np.asarray(teammates, dtype=float) - p[..., None, :]
    nearest = np.fmin.reduce(np.hypot(gap[..., 0], gap[..., 1]), axis=-1, initial=np.inf)
    d = p - np.asarray(passer, dtype=float)
    t_ball = np.hypot(d[..., 0], d[..., 1]) / np.asarray(kick, dtype=float) + PASS_DELAY
    t_robot = FRIENDLY_ROBOT.time_to(np.where(np.isinf(nearest), 0.0, nearest), 0.0)
    return np.where(np.isinf(nearest), 0.0, sigmoid(t_ball, t_robot + FRIENDLY_MARGIN, FRIENDLY_WIDTH))


def forward(points: ArrayLike, passer: ArrayLike) -> FloatArray:
    """``sigmoid(p_x, min(0, a_x) - 1, 4)``: passes far back count little.

    Example:
        >>> forward([[-1.0, 0.0], [-4.0, 0.0]], [[2.0, 0.0], [-3.0, 0.0]]).round(4).tolist()
        [0.5, 0.5]
    """
    a = np.asarray(passer, dtype=float)
    return sigmoid(
        np.asarray(points, dtype=float)[..., 0], np.minimum(0.0, a[..., 0]) - FORWARD_BACK, FORWARD_WIDTH
    )


def arrival_time(d: ArrayLike, v_max: float, a_max: float, v_end: float) -> FloatArray:
    """Time from rest to cover ``d`` at ``a_max`` up to ``v_max``, braking to arrive at ``v_end`` at most.

    It accelerates and brakes at ``a_max``; a robot that would still be slower than ``v_end``
    on arrival accelerates all the way.

    Example:
        >>> arrival_time([0.0, 0.02, 2.0, 5.0], 3.0, 4.0, 0.5).round(4).tolist()
        [0.0, 0.1, 1.3001, 2.3021]
    """
    da = np.maximum(np.asarray(d, dtype=float), 0.0)
    v_peak = np.sqrt(a_max * da + 0.5 * v_end * v_end)
    cruise_from = (2.0 * v_max * v_max - v_end * v_end) / (2.0 * a_max)
    ramp = np.where(v_peak <= v_max, (2.0 * v_peak - v_end) / a_max, 0.0)
    cruise = (2.0 * v_max - v_end) / a_max + (da - cruise_from) / v_max
    result: FloatArray = np.where(
        da <= v_end * v_end / (2.0 * a_max),
        np.sqrt(2.0 * da / a_max),
        np.where(v_peak <= v_max, ramp, cruise),
    )
    return result


def intercept_risk(points: ArrayLike, passer: ArrayLike, opponents: ArrayLike, kick: ArrayLike) -> FloatArray:
    """Max over opponents of ``clamp(4 (t_ball - t_enemy), 0, 1)`` at each one's closest point of the pass.

    Args:
        points: Pass points, ``(..., 2)``.
        passer: The passer, broadcastable to ``points``.
        opponents: Opponents, broadcastable to ``(..., m, 2)`` (NaN rows: absent, no risk).
        kick: Kick speeds, broadcastable to ``(...,)``, m/s.

    Returns:
        ``(...,)``, 0 without opponents.

    Example:
        >>> opp = [[[2.0, 0.5]], [[2.0, 3.0]]]
        >>> intercept_risk([[4.0, 0.0], [4.0, 0.0]], [0.0, 0.0], opp, 4.0).round(4).tolist()
        [0.3486, 0.0]
    """
    p = np.asarray(points, dtype=float)
    a = np.broadcast_to(np.asarray(passer, dtype=float), p.shape)
    o = np.asarray(opponents, dtype=float)
    ab = (p - a)[..., None, :]
    ao = o - a[..., None, :]
    length2 = (ab * ab).sum(-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(length2 > 0, np.clip((ao * ab).sum(-1) / length2, 0.0, 1.0), 0.0)
    gap = ao - t[..., None] * ab
    t_enemy = arrival_time(
        np.hypot(gap[..., 0], gap[..., 1]), ENEMY_SPEED, ENEMY_ACCELERATION, ENEMY_ARRIVAL_SPEED
    )
    t_ball = BALL.time_to(np.asarray(kick, dtype=float)[..., None], t * np.sqrt(length2))
    with np.errstate(invalid="ignore"):
        risk = np.clip(INTERCEPT_GAIN * (t_ball - t_enemy), 0.0, 1.0)
    result: FloatArray = np.fmax.reduce(np.where(np.isnan(t_enemy), 0.0, risk), axis=-1, initial=0.0)
    return result


def proximity_risk(points: ArrayLike, opponents: ArrayLike) -> FloatArray:
    """``sigmoid(sum over opponents of exp(-d^2 / 0.5), 1, 2)``, ``d`` each one's distance to the point.

    Example:
        >>> proximity_risk([[0.0, 0.0], [0.0, 0.0]], [[[np.nan, np.nan]], [[0.0, 0.0]]]).round(4).tolist()
        [0.018, 0.5]
    """
    p = np.asarray(points, dtype=float)
    gap = np.asarray(opponents, dtype=float) - p[..., None, :]
    d2 = gap[..., 0] ** 2 + gap[..., 1] ** 2
    crowd = np.where(np.isnan(d2), 0.0, np.exp(-np.nan_to_num(d2) / PROXIMITY_SCALE)).sum(axis=-1)
    return sigmoid(crowd, PROXIMITY_OFFSET, PROXIMITY_WIDTH)


def shot_score(open_angle_deg: ArrayLike) -> FloatArray:
    """The open angle (degrees), clamped at 10, mapped linearly onto ``[0.5, 1]``.

    Example:
        >>> shot_score([0.0, 5.0, 10.0, 20.0]).tolist()
        [0.5, 0.75, 1.0, 1.0]
    """
    angle = np.clip(np.asarray(open_angle_deg, dtype=float), 0.0, SHOT_MAX_DEG)
    result: FloatArray = SHOT_MIN_SCORE + (1.0 - SHOT_MIN_SCORE) * angle / SHOT_MAX_DEG
    return result


@dataclass(frozen=True)
class Rating:
    """Every factor of the rating of each candidate, each ``(S, R, n_c)``.

    Attributes:
        kick_speed: The peer's kick speed, m/s.
        on_field: :func:`on_field`.
        near_own_goal: :func:`near_own_goal`.
        defense_area: :func:`off_enemy_defense_area`.
        not_too_close: :func:`not_too_close`.
        friendly: :func:`friendly_capability`.
        forward: :func:`forward`.
        intercept: :func:`intercept_risk`.
        proximity: :func:`proximity_risk`.
        shot: :func:`shot_score` of the open angle.
    """

    kick_speed: FloatArray
    on_field: FloatArray
    near_own_goal: FloatArray
    defense_area: FloatArray
    not_too_close: FloatArray
    friendly: FloatArray
    forward: FloatArray
    intercept: FloatArray
    proximity: FloatArray
    shot: FloatArray

    @property
    def enemy(self) -> FloatArray:
        """``1 - max(intercept, proximity)``."""
        result: FloatArray = 1.0 - np.maximum(self.intercept, self.proximity)
        return result

    @property
    def score(self) -> FloatArray:
        """The product of every factor."""
        static = self.on_field * self.near_own_goal * self.defense_area
        result: FloatArray = (
            static * self.not_too_close * self.friendly * self.forward * self.enemy * self.shot
        )
        return result


def rate(
    passer: FloatArray, candidates: FloatArray, teammates: FloatArray, opponents: FloatArray, field: Field
) -> Rating:
    """Thunderbots' rating of every candidate of every scene.

    Args:
        passer: (S, 2) the passers.
        candidates: (S, R, n_c, 2) the pass points.
        teammates: (S, n, 2) the teammates who may receive (the passer left out; NaN: absent).
        opponents: (S, m, 2) the opponents (NaN rows: absent).
        field: The field.

    Returns:
        The :class:`Rating` (every factor ``(S, R, n_c)``).

    Example:
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> r = rate(np.zeros((1, 2)), np.array([[[[3.0, 0.0]]]]), np.array([[[3.0, 0.5]]]),
        ...          np.array([[[1.5, 0.1]]]), FIELD_PRESETS["ssl-a"].field)
        >>> float(r.intercept[0, 0, 0]), round(float(r.score[0, 0, 0]), 6)
        (1.0, 0.0)
    """
    a = passer[:, None, None, :]
    d = candidates - a
    kick = kick_speed(np.hypot(d[..., 0], d[..., 1]))
    opp = opponents[:, None, None, :, :]
    angle = open_goal_angle(candidates, opp, field.goal, field.goal_width, ROBOT_RADIUS)
    return Rating(
        kick_speed=kick,
        on_field=on_field(candidates, field),
        near_own_goal=near_own_goal(candidates, field),
        defense_area=off_enemy_defense_area(candidates, field),
        not_too_close=not_too_close(candidates, a),
        friendly=friendly_capability(candidates, a, teammates[:, None, None, :, :], kick),
        forward=forward(candidates, a),
        intercept=intercept_risk(candidates, a, opp, kick),
        proximity=proximity_risk(candidates, opp),
        shot=shot_score(np.degrees(angle)),
    )


def choose(scenes: SceneBatch, candidates: FloatArray, valid: BoolArray) -> tuple[IndexArray, FloatArray]:
    """Each scene's valid candidate of the highest Thunderbots rating (receiver 0's spot if none is valid).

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
    per_scene = n_r * n_c * max(1, scenes.opponent_xy.shape[1], n_r)
    return choose_in_blocks(
        scenes, candidates, valid, per_scene, lambda a, pts, b, o, f, _: rate(a, pts, b, o, f).score
    )
