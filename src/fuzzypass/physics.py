"""Pass physics: how fast the ball and the robots get somewhere.

Two models, chosen per call:

- :class:`PaperPhysics`, the paper's: the ball at a constant speed, robots at
  full speed at once (``t = d / v``).
- :class:`RealisticPhysics`: the league's "straight two-phase" ball
  (:class:`BallModel`: it slides, then rolls, then stops), robots that start at
  rest, react after a delay and accelerate up to a top speed
  (:class:`RobotModel`), and a passer who picks the kick speed so that the ball
  arrives no faster than a receiver can control.

Units: metres, seconds, m/s, m/s^2. The ball's accelerations are negative
numbers (decelerations), as in the league's geometry packet. Every method
broadcasts over numpy arrays; all are closed form, with no loop over samples.

Every parameter is checked when a model is built; a bad one raises
:class:`~fuzzypass.world.ScenarioError` naming the field (nothing is clamped):

    >>> RealisticPhysics.from_dict({"model": "realistic", "ball": {"acc_slide": 1}})
    Traceback (most recent call last):
    ...
    fuzzypass.world.ScenarioError: physics.ball.acc_slide: 1.0 must be negative (a deceleration in m/s^2)
    >>> v0, ok = get_physics("realistic").kick_speed([1.0, 5.0, 20.0, 30.0])
    >>> v0.round(3).tolist(), ok.tolist()
    ([3.5, 4.736, 6.5, 6.5], [True, True, True, False])
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, ClassVar, NamedTuple, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.util import BoolArray, FloatArray
from fuzzypass.validation import MAX_MAGNITUDE, ScenarioError, json_object, number, positive, prefixed, show

__all__ = [
    "BALL_RADIUS",
    "PHYSICS",
    "ROBOT_RADIUS",
    "BallModel",
    "Kick",
    "PaperPhysics",
    "Physics",
    "RealisticPhysics",
    "RobotModel",
    "get_physics",
    "physics_from_dict",
    "resolve_physics",
]


ROBOT_RADIUS = 0.09
"""Robot radius in metres (SSL maximum robot diameter 0.18 m)."""
BALL_RADIUS = 0.0215
"""Ball radius in metres (SSL golf ball)."""


def _f(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=np.float64)


# -- parameter checks (each names its field; -0.0 is stored as 0.0) --------------------------


def _negative(value: object, path: str) -> float:
    x = number(value, path) + 0.0
    if not x < 0.0:
        raise ScenarioError(path, f"{x} must be negative (a deceleration in m/s^2)")
    if x < -MAX_MAGNITUDE:
        raise ScenarioError(path, f"{x} is too large (at least {-MAX_MAGNITUDE:g})")
    return x


def _non_negative(value: object, path: str) -> float:
    x = number(value, path) + 0.0
    if x < 0.0:
        raise ScenarioError(path, f"{x} must not be negative")
    if x > MAX_MAGNITUDE:
        raise ScenarioError(path, f"{x} is too large (at most {MAX_MAGNITUDE:g})")
    return x


def _fraction(value: object, path: str) -> float:
    x = number(value, path) + 0.0
    if not 0.0 < x <= 1.0:
        raise ScenarioError(path, f"{x} must be in (0, 1]")
    return x


def _set(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)


@dataclasses.dataclass(frozen=True)
class BallModel:
    """The league's straight two-phase ball: it slides, then rolls, then stops.

    Kicked at ``v0``, the ball decelerates at ``acc_slide`` until its speed is
    ``k_switch * v0`` (time ``t1 = (k - 1) v0 / acc_slide``, distance ``d1``),
    then at ``acc_roll`` until it stops (time ``t_stop``, distance
    :meth:`reach`). After it stops it stays where it is. All methods take
    ``v0 >= 0`` and broadcast their arguments against each other.

    Attributes:
        acc_slide: Deceleration while sliding, m/s^2, negative.
        acc_roll: Deceleration while rolling, m/s^2, negative.
        k_switch: Speed at the switch over the kick speed, in (0, 1] (1: no sliding phase).

    Raises:
        ScenarioError: Naming the field (``acc_slide``, ...) of a bad parameter.

    Example:
        >>> ball = BallModel()
        >>> [round(float(x), 3) for x in (ball.reach(6.5), ball.time_to(6.5, 4.0), ball.speed_at(6.5, 4.0))]
        [26.235, 0.743, 4.272]
        >>> v0 = ball.kick_speed_for(4.0, 2.5)
        >>> round(float(v0), 3), round(float(ball.speed_at(v0, 4.0)), 12)
        (4.563, 2.5)
        >>> BallModel(k_switch=0)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: k_switch: 0.0 must be in (0, 1]
    """

    acc_slide: float = -3.0
    acc_roll: float = -0.35
    k_switch: float = 0.6

    FIELDS: ClassVar[tuple[str, ...]] = ("acc_slide", "acc_roll", "k_switch")

    def __post_init__(self) -> None:
        _set(self, "acc_slide", _negative(self.acc_slide, "acc_slide"))
        _set(self, "acc_roll", _negative(self.acc_roll, "acc_roll"))
        _set(self, "k_switch", _fraction(self.k_switch, "k_switch"))

    def _coefficients(self) -> tuple[float, float, float]:
        """Switch time over ``v0``, switch distance and reach over ``v0^2``: one formula for all methods."""
        k, a1, a2 = self.k_switch, self.acc_slide, self.acc_roll
        c_d1 = (k * k - 1.0) / (2.0 * a1)
        return (k - 1.0) / a1, c_d1, c_d1 - k * k / (2.0 * a2)

    def _switch(self, v0: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Speed, time and distance at the switch from sliding to rolling, and the reach."""
        c_t1, c_d1, c_reach = self._coefficients()
        v0sq = v0 * v0
        return self.k_switch * v0, c_t1 * v0, c_d1 * v0sq, c_reach * v0sq

    def stop_time(self, v0: ArrayLike) -> FloatArray:
        """Time at which a ball kicked at ``v0`` stops, s (same shape as ``v0``).

        Example:
            >>> BallModel(-3.0, -0.5, 0.5).stop_time([0.0, 6.0]).tolist()
            [0.0, 7.0]
        """
        c_t1, _, _ = self._coefficients()
        out: FloatArray = (c_t1 - self.k_switch / self.acc_roll) * _f(v0)
        return out

    def reach(self, v0: ArrayLike) -> FloatArray:
        """Total distance a ball kicked at ``v0`` travels before it stops, m.

        Example:
            >>> BallModel(-3.0, -0.5, 0.5).reach([0.0, 6.0]).tolist()
            [0.0, 13.5]
        """
        v0a = _f(v0)
        out: FloatArray = self._coefficients()[2] * (v0a * v0a)
        return out

    def distance(self, v0: ArrayLike, t: ArrayLike) -> FloatArray:
        """Distance travelled ``t`` s after a kick at ``v0`` (``t < 0``: 0; after the stop: :meth:`reach`).

        Args:
            v0: Kick speeds, m/s, any shape.
            t: Times after the kick, s, broadcast against ``v0``.

        Returns:
            The broadcast shape of ``v0`` and ``t``, m.

        Example:
            >>> BallModel(-3.0, -0.5, 0.5).distance(6.0, [0.0, 1.0, 2.0, 100.0]).tolist()
            [0.0, 4.5, 7.25, 13.5]
        """
        v0a = _f(v0)
        v1, t1, d1, reach = self._switch(v0a)
        t_stop = self.stop_time(v0a)
        tt = np.minimum(np.maximum(_f(t), 0.0), t_stop)
        slide = v0a * tt + 0.5 * self.acc_slide * tt * tt
        tau = tt - t1
        roll = d1 + v1 * tau + 0.5 * self.acc_roll * tau * tau
        out: FloatArray = np.where(tt >= t_stop, reach, np.where(tt <= t1, slide, roll))
        return out

    def speed(self, v0: ArrayLike, t: ArrayLike) -> FloatArray:
        """Speed ``t`` s after a kick at ``v0`` (``t < 0``: ``v0``; after the stop: 0), m/s.

        Example:
            >>> BallModel(-3.0, -0.5, 0.5).speed(6.0, [0.0, 1.0, 2.0, 100.0]).tolist()
            [6.0, 3.0, 2.5, 0.0]
        """
        v0a = _f(v0)
        v1, t1, _, _ = self._switch(v0a)
        tt = np.maximum(_f(t), 0.0)
        rolling = np.where(tt >= self.stop_time(v0a), 0.0, np.maximum(v1 + self.acc_roll * (tt - t1), 0.0))
        out: FloatArray = np.where(tt <= t1, v0a + self.acc_slide * tt, rolling)
        return out

    def _arrival(self, v0: FloatArray, d: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Time and speed at distance ``d`` (no care for ``d <= 0`` or ``d > reach``), and the reach."""
        k, a1, a2 = self.k_switch, self.acc_slide, self.acc_roll
        c_t1, c1, c_reach = self._coefficients()
        v0sq = v0 * v0
        d1 = c1 * v0sq
        reach = c_reach * v0sq
        sliding = d <= d1
        dd = d + d
        # speed^2 at d: v0^2 + 2 a1 d sliding; (k v0)^2 + 2 a2 (d - d1) = c2 v0^2 + 2 a2 d rolling
        v2 = np.where(sliding, v0sq + a1 * dd, (k * k - 2.0 * a2 * c1) * v0sq + a2 * dd)
        v_end = np.sqrt(np.maximum(v2, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            # uniform deceleration over a stretch: time = 2 * length / (start speed + end speed)
            t = np.where(sliding, dd / (v0 + v_end), c_t1 * v0 + 2.0 * (d - d1) / (k * v0 + v_end))
        return t, v_end, reach

    def arrival(self, v0: ArrayLike, d: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """:meth:`time_to` and :meth:`speed_at` at once (cheaper than both), s and m/s.

        Example:
            >>> t, v = BallModel(-3.0, -0.5, 0.5).arrival(6.0, [0.0, 4.5, 13.5, 14.0])
            >>> t.tolist(), v.tolist()
            ([0.0, 1.0, 7.0, inf], [6.0, 3.0, 0.0, 0.0])
        """
        v0a, da = _f(v0), _f(d)
        t, v_end, reach = self._arrival(v0a, da)
        start = da <= 0.0
        time: FloatArray = np.where(start, 0.0, np.where(da > reach, np.inf, t))
        speed: FloatArray = np.where(da >= reach, 0.0, np.where(start, v0a, v_end))
        return time, speed

    def time_to(self, v0: ArrayLike, d: ArrayLike) -> FloatArray:
        """First time the ball kicked at ``v0`` has travelled ``d``, s.

        ``d <= 0`` gives 0; a ``d`` beyond :meth:`reach` gives ``inf`` (the ball
        stops short); ``d == reach`` gives the stop time.

        Args:
            v0: Kick speeds, m/s, any shape.
            d: Distances, m, broadcast against ``v0``.

        Returns:
            The broadcast shape of ``v0`` and ``d``, s.

        Example:
            >>> BallModel(-3.0, -0.5, 0.5).time_to(6.0, [0.0, 4.5, 7.25, 13.5, 14.0]).tolist()
            [0.0, 1.0, 2.0, 7.0, inf]
        """
        v0a, da = _f(v0), _f(d)
        t, _, reach = self._arrival(v0a, da)
        out: FloatArray = np.where(da <= 0.0, 0.0, np.where(da > reach, np.inf, t))
        return out

    def speed_at(self, v0: ArrayLike, d: ArrayLike) -> FloatArray:
        """Speed of the ball kicked at ``v0`` when it has travelled ``d``, m/s.

        ``d <= 0`` gives ``v0``; a ``d`` at or beyond :meth:`reach` gives 0 (there
        :meth:`time_to` is the stop time at ``reach`` and ``inf`` beyond it).

        Example:
            >>> BallModel(-3.0, -0.5, 0.5).speed_at(6.0, [0.0, 4.5, 7.25, 13.5, 14.0]).tolist()
            [6.0, 3.0, 2.5, 0.0, 0.0]
        """
        v0a, da = _f(v0), _f(d)
        _, v_end, reach = self._arrival(v0a, da)
        out: FloatArray = np.where(da >= reach, 0.0, np.where(da <= 0.0, v0a, v_end))
        return out

    def kick_speed_for(self, d: ArrayLike, v_receive: ArrayLike) -> FloatArray:
        """The kick speed at which the ball arrives at distance ``d`` with speed exactly ``v_receive``.

        Closed form: arriving while still sliding, ``v0^2 = v_r^2 - 2 acc_slide d``;
        arriving rolling, ``v0^2 = (v_r^2 - 2 acc_roll d) / (k^2 + (1 - k^2) acc_roll / acc_slide)``.
        The arrival speed grows with the kick speed, so exactly one applies.
        ``d <= 0`` gives ``v_receive``; ``v_receive`` must be ``>= 0`` (0: the ball
        stops at ``d``). No cap: see :meth:`RealisticPhysics.kick_speed`.

        Args:
            d: Distances, m, any shape.
            v_receive: Arrival speeds, m/s, broadcast against ``d``.

        Returns:
            The broadcast shape of ``d`` and ``v_receive``, m/s.

        Example:
            >>> ball = BallModel(-3.0, -0.5, 0.5)
            >>> ball.kick_speed_for([0.0, 4.5, 7.25, 13.5], [6.0, 3.0, 2.5, 0.0]).tolist()
            [6.0, 6.0, 6.0, 6.0]
        """
        da, vr = _f(d), _f(v_receive)
        k2, a1, a2 = self.k_switch**2, self.acc_slide, self.acc_roll
        vr2 = vr * vr
        dd = da + da
        # it still slides at d iff k * v0 <= v_r for the sliding v0, i.e. 2 |a1| k^2 d <= (1 - k^2) v_r^2
        sliding = dd * (-a1 * k2) <= vr2 * (1.0 - k2)
        v0sq = np.where(sliding, vr2 - a1 * dd, (vr2 - a2 * dd) * (1.0 / (k2 + (1.0 - k2) * a2 / a1)))
        out: FloatArray = np.where(da <= 0.0, vr, np.sqrt(np.maximum(v0sq, 0.0)))
        return out

    def to_dict(self) -> dict[str, float]:
        """The ``ball`` object of the scene file's ``physics``.

        Example:
            >>> BallModel().to_dict()
            {'acc_slide': -3.0, 'acc_roll': -0.35, 'k_switch': 0.6}
        """
        return {name: getattr(self, name) for name in self.FIELDS}


@dataclasses.dataclass(frozen=True)
class RobotModel:
    """A robot from rest: it waits ``delay``, accelerates at ``a_max`` up to ``v_max``, then cruises.

    Attributes:
        a_max: Acceleration, m/s^2, positive.
        v_max: Top speed, m/s, positive.

    Raises:
        ScenarioError: Naming the field of a bad parameter.

    Example:
        >>> robot = RobotModel(a_max=2.0, v_max=2.0)       # full speed after 1 s and 1 m
        >>> robot.time_to([0.0, 0.25, 1.0, 3.0], delay=0.5).tolist()
        [0.5, 1.0, 1.5, 2.5]
        >>> robot.distance([0.0, 1.0, 1.5, 2.5], delay=0.5).tolist()
        [0.0, 0.25, 1.0, 3.0]
    """

    a_max: float = 3.0
    v_max: float = 2.0

    FIELDS: ClassVar[tuple[str, ...]] = ("a_max", "v_max")

    def __post_init__(self) -> None:
        _set(self, "a_max", positive(self.a_max, "a_max"))
        _set(self, "v_max", positive(self.v_max, "v_max"))

    def time_to(self, d: ArrayLike, delay: ArrayLike) -> FloatArray:
        """Time to cover ``d`` from rest, reaction delay included, s (``d <= 0``: ``delay``).

        Args:
            d: Distances, m, any shape.
            delay: Reaction delays (``>= 0``), s, broadcast against ``d``.

        Returns:
            The broadcast shape of ``d`` and ``delay``, s.
        """
        da = np.maximum(_f(d), 0.0)
        t_acc = self.v_max / self.a_max
        d_acc = 0.5 * self.v_max * t_acc
        accel = np.sqrt(2.0 * np.minimum(da, d_acc) / self.a_max)
        out: FloatArray = _f(delay) + np.where(da <= d_acc, accel, t_acc + (da - d_acc) / self.v_max)
        return out

    def distance(self, t: ArrayLike, delay: ArrayLike) -> FloatArray:
        """How far the robot gets by time ``t`` (the inverse of :meth:`time_to`), m.

        Args:
            t: Times, s, any shape.
            delay: Reaction delays (``>= 0``), s, broadcast against ``t``.

        Returns:
            The broadcast shape of ``t`` and ``delay``, m (0 up to the delay).
        """
        tau = np.maximum(_f(t) - _f(delay), 0.0)
        t_acc = self.v_max / self.a_max
        d_acc = 0.5 * self.v_max * t_acc
        out: FloatArray = np.where(
            tau <= t_acc, 0.5 * self.a_max * np.minimum(tau, t_acc) ** 2, d_acc + self.v_max * (tau - t_acc)
        )
        return out

    def to_dict(self) -> dict[str, float]:
        """The ``robot`` object of the scene file's ``physics``.

        Example:
            >>> RobotModel().to_dict()
            {'a_max': 3.0, 'v_max': 2.0}
        """
        return {name: getattr(self, name) for name in self.FIELDS}


class Kick(NamedTuple):
    """The kick of a pass under :class:`RealisticPhysics` (:meth:`RealisticPhysics.kick`).

    Every array has the shape of the pass distances.

    Attributes:
        speed: Kick speed, m/s (the cap where the ball does not get there).
        ok: Whether the ball gets there at all (else the point is not a candidate).
        time: The ball's time to the point, s (``inf`` where not ``ok``).
        receive_speed: The ball's speed there, m/s (``v_receive`` where the kick is not
            capped, less where it is, 0 where not ``ok``).
    """

    speed: FloatArray
    ok: BoolArray
    time: FloatArray
    receive_speed: FloatArray


@dataclasses.dataclass(frozen=True)
class RealisticPhysics:
    """The realistic pass physics: a two-phase ball, accelerating robots and a chosen kick speed.

    Attributes:
        ball: The ball model.
        robot: The robots' motion (both teams).
        v_receive: The fastest arrival a receiver can control, m/s, in ``(0, v_kick_max]``.
        v_kick_max: The fastest kick (the league's 6.5 m/s), m/s.
        delay_receiver: The receiver's reaction delay (it knows the plan), s, ``>= 0``.
        delay_opponent: The opponents' reaction delay (they see the kick), s, ``>= 0``.
        ball_radius: Ball radius, m, ``>= 0``.
        robot_radius: Robot radius, m, positive (a robot touches the ball at
            ``robot_radius + ball_radius`` from its centre: :attr:`touch`).

    Raises:
        ScenarioError: Naming the field of a bad parameter.

    Example:
        >>> p = RealisticPhysics()
        >>> v0, ok = p.kick_speed([2.0, 20.0])                  # the second kick is capped
        >>> v0.round(3).tolist(), ok.tolist(), p.ball.speed_at(v0, [2.0, 20.0]).round(3).tolist()
        ([4.195, 6.5], [True, True], [2.5, 2.089])
        >>> round(float(p.ball_time(20.0, 6.5)), 3), round(float(p.robot_time(1.0, p.delay_receiver)), 3)
        (6.04, 0.828)
        >>> RealisticPhysics(v_receive=7.0)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: v_receive: 7.0 is faster than the fastest kick v_kick_max (6.5)
    """

    name: ClassVar[str] = "realistic"
    SCALARS: ClassVar[tuple[str, ...]] = (
        "v_receive",
        "v_kick_max",
        "delay_receiver",
        "delay_opponent",
        "ball_radius",
        "robot_radius",
    )

    ball: BallModel = BallModel()
    robot: RobotModel = RobotModel()
    v_receive: float = 2.5
    v_kick_max: float = 6.5
    delay_receiver: float = 0.05
    delay_opponent: float = 0.2
    ball_radius: float = BALL_RADIUS
    robot_radius: float = ROBOT_RADIUS

    def __post_init__(self) -> None:
        if not isinstance(self.ball, BallModel):
            raise ScenarioError("ball", f"expected a BallModel, got {self.ball!r}")
        if not isinstance(self.robot, RobotModel):
            raise ScenarioError("robot", f"expected a RobotModel, got {self.robot!r}")
        _set(self, "v_kick_max", positive(self.v_kick_max, "v_kick_max"))
        v_receive = positive(self.v_receive, "v_receive")
        if v_receive > self.v_kick_max:
            raise ScenarioError(
                "v_receive", f"{v_receive} is faster than the fastest kick v_kick_max ({self.v_kick_max})"
            )
        _set(self, "v_receive", v_receive)
        _set(self, "delay_receiver", _non_negative(self.delay_receiver, "delay_receiver"))
        _set(self, "delay_opponent", _non_negative(self.delay_opponent, "delay_opponent"))
        _set(self, "ball_radius", _non_negative(self.ball_radius, "ball_radius"))
        _set(self, "robot_radius", positive(self.robot_radius, "robot_radius"))

    @property
    def touch(self) -> float:
        """Distance from a robot's centre at which it touches the ball, m.

        Example:
            >>> RealisticPhysics().touch
            0.1115
        """
        return self.robot_radius + self.ball_radius

    def kick_speed(self, d: ArrayLike) -> tuple[FloatArray, BoolArray]:
        """The kick speed for a pass over ``d``, and whether the ball gets there at all.

        The fastest kick that arrives at ``d`` no faster than :attr:`v_receive`,
        capped at :attr:`v_kick_max`. Where even the cap stops short of ``d``,
        ``ok`` is ``False`` (not a candidate) and the speed is the cap.

        Args:
            d: Pass distances, m, any shape.

        Returns:
            Kick speeds (m/s) and ``ok``, both the shape of ``d``.
        """
        da = _f(d)
        v0: FloatArray = np.minimum(self.ball.kick_speed_for(da, self.v_receive), self.v_kick_max)
        ok: BoolArray = da <= self.ball.reach(self.v_kick_max)
        return v0, ok

    def kick(self, d: ArrayLike) -> Kick:
        """The kick for a pass over ``d``: :meth:`kick_speed`, the ball's time there and its speed there.

        Args:
            d: Pass distances, m, any shape.

        Example:
            >>> k = RealisticPhysics().kick([0.0, 3.0, 20.0, 30.0])
            >>> k.speed.round(2).tolist(), k.ok.tolist()
            ([2.5, 4.38, 6.5, 6.5], [True, True, True, False])
            >>> k.time.round(2).tolist(), k.receive_speed.round(2).tolist()
            ([0.0, 0.96, 6.04, inf], [2.5, 2.5, 2.09, 0.0])
        """
        da = _f(d)
        v0, ok = self.kick_speed(da)
        time, speed = self.ball.arrival(v0, da)
        receive: FloatArray = np.where(v0 < self.v_kick_max, self.v_receive, speed)
        return Kick(v0, ok, time, receive)

    def ball_time(self, d: ArrayLike, v0: ArrayLike) -> FloatArray:
        """The ball's time to distance ``d`` when kicked at ``v0`` (:meth:`BallModel.time_to`), s."""
        return self.ball.time_to(v0, d)

    def robot_time(self, d: ArrayLike, delay: ArrayLike) -> FloatArray:
        """A robot's time to touch a ball ``d`` from its centre (:attr:`touch` less to go), s.

        Args:
            d: Centre distances to the ball, m, any shape.
            delay: Reaction delays, s (:attr:`delay_receiver`, :attr:`delay_opponent`), broadcast.
        """
        return self.robot.time_to(np.maximum(_f(d) - self.touch, 0.0), delay)

    def receiver_time(self, d: ArrayLike) -> FloatArray:
        """:meth:`robot_time` with the receiver's delay, s."""
        return self.robot_time(d, self.delay_receiver)

    def opponent_time(self, d: ArrayLike) -> FloatArray:
        """:meth:`robot_time` with the opponents' delay, s."""
        return self.robot_time(d, self.delay_opponent)

    def to_dict(self) -> dict[str, Any]:
        """The scene file's ``physics`` object (every parameter written).

        Example:
            >>> d = RealisticPhysics().to_dict()
            >>> d["model"], d["ball"]["k_switch"], d["robot"]["a_max"], d["v_receive"]
            ('realistic', 0.6, 3.0, 2.5)
            >>> RealisticPhysics.from_dict(d) == RealisticPhysics()
            True
        """
        return {
            "model": self.name,
            "ball": self.ball.to_dict(),
            "robot": self.robot.to_dict(),
            **{name: getattr(self, name) for name in self.SCALARS},
        }

    @classmethod
    def from_dict(cls, obj: object, path: str = "physics") -> RealisticPhysics:
        """Read a ``physics`` object: each key optional (defaults above), ``model`` if given ``"realistic"``.

        Args:
            obj: The parsed JSON object.
            path: Its JSON path, in front of every error's path.

        Raises:
            ScenarioError: For an unknown key or a bad value, naming it (``physics.robot.v_max: ...``).

        Example:
            >>> RealisticPhysics.from_dict({"robot": {"v_max": 3}, "delay_opponent": 0.1}).robot.v_max
            3.0
            >>> RealisticPhysics.from_dict({"robot": {"vmax": 3}})
            Traceback (most recent call last):
            ...
            fuzzypass.world.ScenarioError: physics.robot.vmax: unknown key (allowed: a_max, v_max)
        """
        top = json_object(obj, path, optional=("model", "ball", "robot", *cls.SCALARS))
        if "model" in top and top["model"] != cls.name:
            raise ScenarioError(f"{path}.model", f'expected "{cls.name}", got {show(top["model"])}')
        parts: dict[str, Any] = {}
        if "ball" in top:
            ball = json_object(top["ball"], f"{path}.ball", optional=BallModel.FIELDS)
            parts["ball"] = prefixed(f"{path}.ball", lambda: BallModel(**ball))
        if "robot" in top:
            robot = json_object(top["robot"], f"{path}.robot", optional=RobotModel.FIELDS)
            parts["robot"] = prefixed(f"{path}.robot", lambda: RobotModel(**robot))
        scalars = {name: top[name] for name in cls.SCALARS if name in top}
        return prefixed(path, lambda: cls(**parts, **scalars))


@dataclasses.dataclass(frozen=True)
class PaperPhysics:
    """The paper's physics: the ball at a constant speed, robots at full speed at once.

    Example:
        >>> p = PaperPhysics()
        >>> p.ball_time(6.0, 6.0).item(), p.robot_time([1.0, 3.0], 2.0).tolist(), p.to_dict()
        (1.0, [0.5, 1.5], {'model': 'paper'})
    """

    name: ClassVar[str] = "paper"

    def ball_time(self, d: ArrayLike, v_ball: ArrayLike) -> FloatArray:
        """The ball's time to distance ``d`` at speed ``v_ball``: ``d / v_ball``, s (broadcast)."""
        out: FloatArray = _f(d) / _f(v_ball)
        return out

    def robot_time(self, d: ArrayLike, v_robot: ArrayLike) -> FloatArray:
        """A robot's time to distance ``d`` at speed ``v_robot``: ``d / v_robot``, s (broadcast)."""
        out: FloatArray = _f(d) / _f(v_robot)
        return out

    def to_dict(self) -> dict[str, Any]:
        """The scene file's ``physics`` object: ``{"model": "paper"}``."""
        return {"model": self.name}

    @classmethod
    def from_dict(cls, obj: object, path: str = "physics") -> PaperPhysics:
        """Read ``{"model": "paper"}`` (no parameters).

        Raises:
            ScenarioError: For any other key, or another model.
        """
        top = json_object(obj, path, optional=("model",))
        if "model" in top and top["model"] != cls.name:
            raise ScenarioError(f"{path}.model", f'expected "{cls.name}", got {show(top["model"])}')
        return cls()


Physics: TypeAlias = PaperPhysics | RealisticPhysics
"""A pass physics model."""

PHYSICS: Mapping[str, Physics] = MappingProxyType({"paper": PaperPhysics(), "realistic": RealisticPhysics()})
"""The physics models by name, with default parameters (read-only)."""

_CLASSES: Mapping[str, type[PaperPhysics] | type[RealisticPhysics]] = MappingProxyType(
    {"paper": PaperPhysics, "realistic": RealisticPhysics}
)


def physics_from_dict(obj: object, path: str = "physics") -> Physics:
    """Read the scene file's ``physics`` object: ``{"model": "paper"}`` or ``{"model": "realistic", ...}``.

    Raises:
        ScenarioError: For a missing or unknown ``model``, an unknown key or a bad value, naming it.

    Example:
        >>> physics_from_dict({"model": "paper"})
        PaperPhysics()
        >>> physics_from_dict({"model": "realistic", "v_receive": 2}).v_receive
        2.0
        >>> physics_from_dict({"model": "fast"})
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: physics.model: unknown model "fast" (known: paper, realistic)
    """
    if not isinstance(obj, dict):
        raise ScenarioError(path, f"expected an object, got {show(obj)}")
    if "model" not in obj:
        raise ScenarioError(f"{path}.model", f"missing (one of: {', '.join(_CLASSES)})")
    model = obj["model"]
    if not isinstance(model, str) or model not in _CLASSES:
        raise ScenarioError(f"{path}.model", f"unknown model {show(model)} (known: {', '.join(_CLASSES)})")
    return _CLASSES[model].from_dict(obj, path)


def get_physics(physics: Physics | str | None) -> Physics:
    """A physics model by name, the model itself, or the paper's for ``None``.

    Raises:
        ValueError: For an unknown name (the message names the known ones).
        TypeError: For anything else.

    Example:
        >>> get_physics(None) is PHYSICS["paper"], get_physics("realistic") is PHYSICS["realistic"]
        (True, True)
        >>> get_physics("fast")
        Traceback (most recent call last):
        ...
        ValueError: unknown physics 'fast' (known: paper, realistic)
    """
    if physics is None:
        return PHYSICS["paper"]
    if isinstance(physics, PaperPhysics | RealisticPhysics):
        return physics
    if isinstance(physics, str):
        try:
            return PHYSICS[physics]
        except KeyError:
            raise ValueError(f"unknown physics {physics!r} (known: {', '.join(PHYSICS)})") from None
    raise TypeError(f"expected a physics model or its name, got {physics!r}")


def resolve_physics(physics: Physics | str | None, own: Physics | None) -> Physics:
    """The physics a call runs with, given a scene's own (``own``, its file's ``"physics"``).

    ``None`` is the scene's own, else the paper's. A name picks the model: with the
    scene's parameters when the scene's own physics is that model, else the
    model's defaults. A model object is itself.

    Example:
        >>> own = RealisticPhysics(v_receive=2.0)
        >>> resolve_physics("realistic", own).v_receive, resolve_physics(None, None).name
        (2.0, 'paper')
        >>> resolve_physics("paper", own).name, resolve_physics("realistic", None).v_receive
        ('paper', 2.5)
    """
    if physics is None or (isinstance(physics, str) and own is not None and own.name == physics):
        physics = own
    return get_physics(physics)
