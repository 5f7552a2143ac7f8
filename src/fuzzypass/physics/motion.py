"""How the ball and the robots move under the realistic pass physics, and the checks of its parameters.

:class:`BallModel` is the league's straight two-phase ball (it slides, then
rolls, then stops), in closed form; :class:`RobotModel` a robot that reacts,
accelerates and cruises. Every parameter is checked when a model is built, by
the checks here (each names its field; nothing is clamped).

Example:
    >>> ball, robot = BallModel(), RobotModel()
    >>> round(float(ball.reach(6.5)), 3), robot.time_to(1.5, delay=0.0).item()
    (26.235, 1.0833333333333333)
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.util import FloatArray
from fuzzypass.validation import MAX_MAGNITUDE, ScenarioError, number, positive

__all__ = ["BallModel", "RobotModel", "floats", "fraction", "negative", "non_negative", "store"]


def floats(x: ArrayLike) -> FloatArray:
    """``x`` as a float64 array.

    Example:
        >>> floats([1, 2]).dtype
        dtype('float64')
    """
    return np.asarray(x, dtype=np.float64)


# -- parameter checks (each names its field; -0.0 is stored as 0.0) --------------------------


def negative(value: object, path: str) -> float:
    """A negative number (a deceleration, m/s^2), at most :data:`~fuzzypass.validation.MAX_MAGNITUDE` in size.

    Raises:
        ScenarioError: At ``path``, naming the value.

    Example:
        >>> negative(-3, "acc_slide"), negative(-0.5, "acc_roll")
        (-3.0, -0.5)
    """
    x = number(value, path) + 0.0
    if not x < 0.0:
        raise ScenarioError(path, f"{x} must be negative (a deceleration in m/s^2)")
    if x < -MAX_MAGNITUDE:
        raise ScenarioError(path, f"{x} is too large (at least {-MAX_MAGNITUDE:g})")
    return x


def non_negative(value: object, path: str) -> float:
    """A number ``>= 0`` (``-0.0`` is stored as 0.0), at most :data:`~fuzzypass.validation.MAX_MAGNITUDE`.

    Raises:
        ScenarioError: At ``path``, naming the value.

    Example:
        >>> non_negative(-0.0, "delay_receiver")
        0.0
    """
    x = number(value, path) + 0.0
    if x < 0.0:
        raise ScenarioError(path, f"{x} must not be negative")
    if x > MAX_MAGNITUDE:
        raise ScenarioError(path, f"{x} is too large (at most {MAX_MAGNITUDE:g})")
    return x


def fraction(value: object, path: str) -> float:
    """A number in ``(0, 1]``.

    Raises:
        ScenarioError: At ``path``, naming the value.

    Example:
        >>> fraction(0.6, "k_switch")
        0.6
    """
    x = number(value, path) + 0.0
    if not 0.0 < x <= 1.0:
        raise ScenarioError(path, f"{x} must be in (0, 1]")
    return x


def store(obj: object, name: str, value: object) -> None:
    """Set a field of a frozen dataclass in its ``__post_init__`` (the checked value for the given one)."""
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
        store(self, "acc_slide", negative(self.acc_slide, "acc_slide"))
        store(self, "acc_roll", negative(self.acc_roll, "acc_roll"))
        store(self, "k_switch", fraction(self.k_switch, "k_switch"))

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
        out: FloatArray = (c_t1 - self.k_switch / self.acc_roll) * floats(v0)
        return out

    def reach(self, v0: ArrayLike) -> FloatArray:
        """Total distance a ball kicked at ``v0`` travels before it stops, m.

        Example:
            >>> BallModel(-3.0, -0.5, 0.5).reach([0.0, 6.0]).tolist()
            [0.0, 13.5]
        """
        v0a = floats(v0)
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
        v0a = floats(v0)
        v1, t1, d1, reach = self._switch(v0a)
        t_stop = self.stop_time(v0a)
        tt = np.minimum(np.maximum(floats(t), 0.0), t_stop)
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
        v0a = floats(v0)
        v1, t1, _, _ = self._switch(v0a)
        tt = np.maximum(floats(t), 0.0)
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
        v0a, da = floats(v0), floats(d)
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
        v0a, da = floats(v0), floats(d)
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
        v0a, da = floats(v0), floats(d)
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
        da, vr = floats(d), floats(v_receive)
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
        store(self, "a_max", positive(self.a_max, "a_max"))
        store(self, "v_max", positive(self.v_max, "v_max"))

    def time_to(self, d: ArrayLike, delay: ArrayLike) -> FloatArray:
        """Time to cover ``d`` from rest, reaction delay included, s (``d <= 0``: ``delay``).

        Args:
            d: Distances, m, any shape.
            delay: Reaction delays (``>= 0``), s, broadcast against ``d``.

        Returns:
            The broadcast shape of ``d`` and ``delay``, s.
        """
        da = np.maximum(floats(d), 0.0)
        t_acc = self.v_max / self.a_max
        d_acc = 0.5 * self.v_max * t_acc
        accel = np.sqrt(2.0 * np.minimum(da, d_acc) / self.a_max)
        out: FloatArray = floats(delay) + np.where(da <= d_acc, accel, t_acc + (da - d_acc) / self.v_max)
        return out

    def distance(self, t: ArrayLike, delay: ArrayLike) -> FloatArray:
        """How far the robot gets by time ``t`` (the inverse of :meth:`time_to`), m.

        Args:
            t: Times, s, any shape.
            delay: Reaction delays (``>= 0``), s, broadcast against ``t``.

        Returns:
            The broadcast shape of ``t`` and ``delay``, m (0 up to the delay).
        """
        tau = np.maximum(floats(t) - floats(delay), 0.0)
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
