"""A chipped ball in closed form: it flies, hops with damping, then rolls.

Kicked at speed ``v`` and angle ``theta`` (:attr:`ChipModel.angle`, 45 degrees by default),
the ball leaves the ground with ground speed ``v cos(theta)`` and vertical speed
``v sin(theta)``; without air drag each hop is a parabola of ``2 vz / g`` seconds at a
constant ground speed. At each bounce the vertical speed is multiplied by
:attr:`~ChipModel.z_damping` and the ground speed by :attr:`~ChipModel.xy_damping_first` at
the first bounce and :attr:`~ChipModel.xy_damping` at later ones. The hops end when the next
one would rise less than :attr:`~ChipModel.min_hop` (1 cm) or after
:attr:`~ChipModel.max_hops`; then the ball rolls at the ground speed left, slowing at the
:class:`~fuzzypass.physics.BallModel`'s rolling deceleration ``acc_roll`` (the slide of a flat
kick is its spin catching up; the bounces have done that), and stops.

The league's facts behind the defaults: the chip kick limit 5.5 m/s (TIGERs chip at up to
5.5 m/s, ER-Force at 3 m/s); the bounce damping measured by teams is 0.47-0.7 vertically at
each bounce, 0.6-0.8 along the ground at the first hop and 0.85-0.96 later (defaults 0.6, 0.7,
0.9); a robot is 0.15 m high, so a ball above that passes over it; ``g = 9.81``.

Example:
    >>> import numpy as np
    >>> c = ChipModel()
    >>> round(float(c.first_landing(5.5)), 3), round(float(c.max_distance(5.5, -0.35)), 2)
    (3.084, 10.22)
    >>> t, z, v = c.at_distance(np.array([4.5]), np.array([4.0]), -0.35)
    >>> round(float(t[0]), 3), round(float(z[0]), 3), round(float(v[0]), 3)
    (1.631, 0.0, 1.547)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import ClassVar, NamedTuple, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzypass.physics.motion import floats, fraction, store
from fuzzypass.util import BoolArray, FloatArray
from fuzzypass.validation import ScenarioError, positive

__all__ = ["ChipModel", "Hops"]

_A = TypeVar("_A", bound=np.generic)


class Hops(NamedTuple):
    """The hops of chips kicked at speeds ``v`` (shape ``(..., H)`` but the roll's ``(...)``).

    Attributes:
        vz: Vertical speed at the start of each hop, m/s (0 for hops that do not happen).
        vxy: Ground speed during each hop, m/s.
        t0: Time each hop starts, s.
        s0: Ground distance where each hop starts, m.
        active: Whether the hop happens.
        t_roll: Time the roll starts, s.
        s_roll: Ground distance where the roll starts, m.
        v_roll: Ground speed the roll starts with, m/s.
    """

    vz: FloatArray
    vxy: FloatArray
    t0: FloatArray
    s0: FloatArray
    active: BoolArray
    t_roll: FloatArray
    s_roll: FloatArray
    v_roll: FloatArray

    def widen(self) -> Hops:
        """The same hops with one more axis before the hop axis (chips of shape ``(..., 1)``).

        Example:
            >>> ChipModel().hops([3.0, 4.0]).widen().s0.shape
            (2, 1, 8)
        """
        h = self
        return Hops(
            h.vz[..., None, :], h.vxy[..., None, :], h.t0[..., None, :], h.s0[..., None, :],
            h.active[..., None, :], h.t_roll[..., None], h.s_roll[..., None], h.v_roll[..., None],
        )  # fmt: skip

    def hop_first(self) -> Hops:
        """The same hops laid out hop first: ``vz`` ... ``active`` of shape ``(H, ...)``, contiguous.

        What :meth:`ChipModel.at_distance` and :meth:`ChipModel.reachable` take with
        ``hop_axis=0``; the roll's fields are unchanged.

        Example:
            >>> ChipModel().hops([3.0, 4.0]).hop_first().s0.shape
            (8, 2)
        """
        first = [np.ascontiguousarray(np.moveaxis(x, -1, 0)) for x in self[:5]]
        return Hops._make([*first, self.t_roll, self.s_roll, self.v_roll])


_FRACTIONS = ("z_damping", "xy_damping_first", "xy_damping")


def _hop_first(hop_axis: int, extra: int) -> Callable[[NDArray[_A]], NDArray[_A]]:
    """A view of a hop field with the hop axis first and ``extra`` axes of 1 after it.

    Example:
        >>> _hop_first(-1, 1)(np.zeros((3, 8))).shape
        (8, 1, 3)
    """

    def view(x: NDArray[_A]) -> NDArray[_A]:
        y = x.transpose(x.ndim - 1, *range(x.ndim - 1)) if hop_axis == -1 else x
        return y[(slice(None),) + (None,) * extra] if extra else y

    return view


@dataclasses.dataclass(frozen=True)
class ChipModel:
    """How a chip flies and bounces (the module docstring holds the model and the facts).

    Attributes:
        angle: Launch angle above the ground, degrees, in (0, 90).
        v_max: The fastest chip, m/s (the league's 5.5).
        z_damping: Vertical speed kept at each bounce, in (0, 1].
        xy_damping_first: Ground speed kept at the first bounce, in (0, 1].
        xy_damping: Ground speed kept at each later bounce, in (0, 1].
        min_hop: A hop lower than this (m) is a roll.
        max_hops: At most this many hops, then the ball rolls.
        height: A robot's height, m: the ball above it passes over robots.
        g: Gravity, m/s^2.

    Raises:
        ScenarioError: Naming the field of a bad parameter.

    Example:
        >>> ChipModel(angle=90)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: angle: 90 must be in (0, 90) degrees
    """

    angle: float = 45.0
    v_max: float = 5.5
    z_damping: float = 0.6
    xy_damping_first: float = 0.7
    xy_damping: float = 0.9
    min_hop: float = 0.01
    max_hops: int = 8
    height: float = 0.15
    g: float = 9.81

    FIELDS: ClassVar[tuple[str, ...]] = (
        "angle", "v_max", "z_damping", "xy_damping_first", "xy_damping", "min_hop", "height", "g",
    )  # fmt: skip

    def __post_init__(self) -> None:
        for name in self.FIELDS:
            check = fraction if name in _FRACTIONS else positive
            store(self, name, check(getattr(self, name), name))
        if self.angle >= 90.0:
            raise ScenarioError("angle", f"{self.angle:g} must be in (0, 90) degrees")
        if (
            isinstance(self.max_hops, bool)
            or not isinstance(self.max_hops, int)
            or not 1 <= self.max_hops <= 64
        ):
            raise ScenarioError("max_hops", f"{self.max_hops!r} must be an integer in [1, 64]")

    def first_landing(self, v: ArrayLike) -> FloatArray:
        """Where a chip at ``v`` first touches the ground, m: ``v^2 sin(2 theta) / g``.

        Example:
            >>> round(float(ChipModel().first_landing(3.0)), 3)
            0.917
        """
        va = floats(v)
        out: FloatArray = va * va * math.sin(2.0 * math.radians(self.angle)) / self.g
        return out

    def hops(self, v: ArrayLike) -> Hops:
        """Every hop of chips at ``v`` in closed form (:class:`Hops`), over a last axis of :attr:`max_hops`.

        Example:
            >>> h = ChipModel().hops(5.5)
            >>> int(h.active.sum()), h.s0[:3].round(3).tolist(), round(float(h.s_roll), 3)
            (5, [0.0, 3.084, 4.379], 5.66)
        """
        va = floats(v)[..., None]
        th = math.radians(self.angle)
        k = np.arange(self.max_hops + 1)
        vz = va * math.sin(th) * self.z_damping**k  # (..., H + 1)
        xy = np.where(k == 0, 1.0, self.xy_damping_first * self.xy_damping ** np.maximum(k - 1, 0))
        vxy = va * math.cos(th) * xy
        active = (k < self.max_hops) & ((k == 0) | (vz * vz >= 2.0 * self.g * self.min_hop))
        dur = np.where(active, 2.0 * vz / self.g, 0.0)
        t_end = np.cumsum(dur, axis=-1)
        s_end = np.cumsum(dur * vxy, axis=-1)
        n = active.sum(axis=-1, keepdims=True)  # hops that happen: a prefix
        take = np.take_along_axis
        return Hops(
            vz=np.where(active, vz, 0.0)[..., :-1],
            vxy=vxy[..., :-1],
            t0=(t_end - dur)[..., :-1],
            s0=(s_end - dur * vxy)[..., :-1],
            active=active[..., :-1],
            t_roll=take(t_end, n - 1, axis=-1)[..., 0],
            s_roll=take(s_end, n - 1, axis=-1)[..., 0],
            v_roll=take(vxy, n, axis=-1)[..., 0],
        )

    def max_distance(self, v: ArrayLike, acc_roll: float) -> FloatArray:
        """How far a chip at ``v`` goes before it stops (hops, then the roll at ``acc_roll`` < 0), m.

        Example:
            >>> round(float(ChipModel().max_distance(3.0, -0.35)), 3)
            3.297
        """
        h = self.hops(v)
        out: FloatArray = h.s_roll + h.v_roll * h.v_roll / (-2.0 * acc_roll)
        return out

    def at_distance(
        self, v: ArrayLike, s: ArrayLike, acc_roll: float, h: Hops | None = None, *, hop_axis: int = -1
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """When a chip at ``v`` is over ground distance ``s``, how high it is and its ground speed.

        Args:
            v: Chip speeds, m/s.
            s: Ground distances along the chip, m, broadcast against ``v``.
            acc_roll: The rolling deceleration, m/s^2, negative.
            h: ``hops(v)`` if already made (``v``'s shape then broadcasts with ``s``'s).
            hop_axis: Where ``h``'s hop axis is: ``-1`` as :meth:`hops` makes them, ``0`` for
                :meth:`Hops.hop_first`'s layout (the same values; the reductions over the hops
                are then cheaper on many points).

        Returns:
            ``(time, height, ground_speed)``: time ``inf``, height 0 and speed 0 beyond where
            the ball stops.

        Example:
            >>> c = ChipModel()
            >>> h = c.hops(np.array([[4.5], [5.5]]))   # hops of (2, 1) chips, over (2, 3) points
            >>> s = np.array([[0.5, 2.0, 4.0]])
            >>> [np.array_equal(x, y) for x, y in zip(c.at_distance(0, s, -0.35, h),
            ...                                       c.at_distance(0, s, -0.35, h.hop_first(), hop_axis=0))]
            [True, True, True]
        """
        h = self.hops(v) if h is None else h
        if hop_axis not in (-1, 0):
            raise ValueError(f"hop_axis: {hop_axis} must be -1 or 0")
        sa = floats(s)
        extra = sa.ndim - h.vz.ndim + 1  # the points' axes beyond the chips'
        first = _hop_first(hop_axis, max(extra, 0))
        vz, vxy, t0, s0 = first(h.vz), first(h.vxy), first(h.t0), first(h.s0)
        active: BoolArray = first(h.active)
        tau = (sa - s0) / np.where(vxy > 0.0, vxy, np.inf)  # (H, ...): the hops first
        inside = active & (tau >= 0.0) & (tau * self.g < 2.0 * vz)
        z_hop = np.where(inside, vz * tau - 0.5 * self.g * tau * tau, 0.0)
        t_hop = np.where(inside, t0 + tau, np.inf).min(axis=0)
        v_hop = np.where(inside, vxy, 0.0).max(axis=0)
        hopping = inside.any(axis=0)
        r = sa - h.s_roll
        v2 = h.v_roll * h.v_roll + 2.0 * acc_roll * r
        v_end = np.sqrt(np.maximum(v2, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            t_roll = np.where(v2 >= 0.0, h.t_roll + 2.0 * r / (h.v_roll + v_end), np.inf)
        time: FloatArray = np.where(hopping, t_hop, t_roll)
        speed: FloatArray = np.where(hopping, v_hop, np.where(v2 >= 0.0, v_end, 0.0))
        return time, np.where(hopping, z_hop.max(axis=0), 0.0), speed

    def low(self, v: ArrayLike, s: ArrayLike, acc_roll: float, h: Hops | None = None) -> BoolArray:
        """Whether a robot can touch the chip over ``s``: at most :attr:`height` high, not the first rise.

        The first hop's rise is within the kicker's reach only; on the way down of the first
        hop, and everywhere after the first bounce, a ball low enough is reachable.

        Example:
            >>> ChipModel().low(4.5, [0.05, 0.6, 2.0, 4.0], -0.35).tolist()
            [False, False, True, True]
        """
        h = self.hops(v) if h is None else h
        time, z, _ = self.at_distance(v, s, acc_roll, h)
        return self.reachable(h, time, z)

    def reachable(self, h: Hops, time: FloatArray, z: FloatArray, *, hop_axis: int = -1) -> BoolArray:
        """:meth:`low` from :meth:`at_distance`'s time and height (``h`` the hops they were found with).

        ``hop_axis`` as in :meth:`at_distance`.

        Example:
            >>> c = ChipModel()
            >>> h = c.hops(4.5)
            >>> t, z, _ = c.at_distance(4.5, 2.0, -0.35, h)
            >>> bool(c.reachable(h, t, z))
            True
        """
        first = h.vz[0] if hop_axis == 0 else h.vz[..., 0]
        half = first / self.g  # the first apex
        ok: BoolArray = np.isfinite(time) & (z <= self.height) & (time >= half)
        return ok

    def position(self, v: ArrayLike, t: ArrayLike, acc_roll: float) -> tuple[FloatArray, FloatArray]:
        """Ground distance and height of a chip at ``v``, ``t`` s after the kick (the step simulation's test).

        Example:
            >>> s, z = ChipModel().position(5.5, [0.0, 0.2, 100.0], -0.35)
            >>> s.round(3).tolist(), z.round(3).tolist()
            ([0.0, 0.778, 10.217], [0.0, 0.582, 0.0])
        """
        h = self.hops(v)
        ta = floats(t)[..., None]
        tau = ta - h.t0
        dur = 2.0 * h.vz / self.g
        inside = h.active & (tau >= 0.0) & (tau < dur)
        s_hop = np.where(inside, h.s0 + h.vxy * tau, 0.0).max(axis=-1)
        z_hop = np.where(inside, h.vz * tau - 0.5 * self.g * tau * tau, 0.0).max(axis=-1)
        r = np.minimum(np.maximum(ta[..., 0] - h.t_roll, 0.0), h.v_roll / -acc_roll)
        s_roll = h.s_roll + h.v_roll * r + 0.5 * acc_roll * r * r
        hopping = inside.any(axis=-1)
        return np.where(hopping, s_hop, s_roll), np.where(hopping, z_hop, 0.0)
