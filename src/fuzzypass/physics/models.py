"""The pass physics by name: the paper's and the realistic one, their kicks, and the scene file's object.

:class:`PaperPhysics` is the paper's (the ball at a constant speed, robots at
full speed at once); :class:`RealisticPhysics` the two-phase ball and
accelerating robots of :mod:`fuzzypass.physics.motion` with a chosen kick speed
(:class:`Kick`). :data:`PHYSICS` holds both with default parameters;
:func:`physics_from_dict` reads the scene file's ``"physics"`` object,
:func:`get_physics` and :func:`resolve_physics` pick the physics of a call. The
robot and ball radii are here too: physical facts, which the world names.

Example:
    >>> get_physics("realistic").touch == ROBOT_RADIUS + BALL_RADIUS
    True
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, ClassVar, NamedTuple, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.physics.motion import BallModel, RobotModel, floats, non_negative, store
from fuzzypass.util import BoolArray, FloatArray
from fuzzypass.validation import ScenarioError, json_object, positive, prefixed, show

__all__ = [
    "BALL_RADIUS",
    "PHYSICS",
    "ROBOT_RADIUS",
    "Kick",
    "PaperPhysics",
    "Physics",
    "RealisticPhysics",
    "get_physics",
    "physics_from_dict",
    "resolve_physics",
]

ROBOT_RADIUS = 0.09
"""Robot radius in metres (SSL maximum robot diameter 0.18 m)."""
BALL_RADIUS = 0.0215
"""Ball radius in metres (SSL golf ball)."""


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
        robot: Our robots' motion (the passer's team: the receiver, and the standing teammates).
        opponent: The opponents' motion; ``None`` (the default) is the same as :attr:`robot`. An
            opponent model equal to :attr:`robot` is stored as ``None``, so the two spellings are
            one physics (equal, one hash, one scene file). :attr:`opponent_robot` resolves it.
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
        >>> slow = RealisticPhysics(opponent=RobotModel(a_max=1.5, v_max=2.2))   # the league's lowest
        >>> round(float(slow.opponent_time(1.0)), 3), round(float(slow.receiver_time(1.0)), 3)
        (1.288, 0.828)
        >>> RealisticPhysics(opponent=RobotModel()).opponent is None          # the same as ours
        True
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

    ball: BallModel = BallModel()  # noqa: RUF009 - frozen, shared safely
    robot: RobotModel = RobotModel()  # noqa: RUF009 - frozen, shared safely
    v_receive: float = 2.5
    v_kick_max: float = 6.5
    delay_receiver: float = 0.05
    delay_opponent: float = 0.2
    ball_radius: float = BALL_RADIUS
    robot_radius: float = ROBOT_RADIUS
    opponent: RobotModel | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.ball, BallModel):
            raise ScenarioError("ball", f"expected a BallModel, got {self.ball!r}")
        if not isinstance(self.robot, RobotModel):
            raise ScenarioError("robot", f"expected a RobotModel, got {self.robot!r}")
        if self.opponent is not None and not isinstance(self.opponent, RobotModel):
            raise ScenarioError("opponent", f"expected a RobotModel or None, got {self.opponent!r}")
        if self.opponent == self.robot:
            store(self, "opponent", None)  # the same as ours: one spelling
        store(self, "v_kick_max", positive(self.v_kick_max, "v_kick_max"))
        v_receive = positive(self.v_receive, "v_receive")
        if v_receive > self.v_kick_max:
            raise ScenarioError(
                "v_receive", f"{v_receive} is faster than the fastest kick v_kick_max ({self.v_kick_max})"
            )
        store(self, "v_receive", v_receive)
        store(self, "delay_receiver", non_negative(self.delay_receiver, "delay_receiver"))
        store(self, "delay_opponent", non_negative(self.delay_opponent, "delay_opponent"))
        store(self, "ball_radius", non_negative(self.ball_radius, "ball_radius"))
        store(self, "robot_radius", positive(self.robot_radius, "robot_radius"))

    @property
    def opponent_robot(self) -> RobotModel:
        """The opponents' motion: :attr:`opponent`, or :attr:`robot` when it is ``None``.

        Example:
            >>> RealisticPhysics().opponent_robot == RealisticPhysics().robot
            True
            >>> RealisticPhysics(opponent=RobotModel(v_max=3.2, a_max=3.3)).opponent_robot.v_max
            3.2
        """
        return self.robot if self.opponent is None else self.opponent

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
        da = floats(d)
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
        da = floats(d)
        v0, ok = self.kick_speed(da)
        time, speed = self.ball.arrival(v0, da)
        receive: FloatArray = np.where(v0 < self.v_kick_max, self.v_receive, speed)
        return Kick(v0, ok, time, receive)

    def ball_time(self, d: ArrayLike, v0: ArrayLike) -> FloatArray:
        """The ball's time to distance ``d`` when kicked at ``v0`` (:meth:`BallModel.time_to`), s."""
        return self.ball.time_to(v0, d)

    def robot_time(self, d: ArrayLike, delay: ArrayLike, robot: RobotModel | None = None) -> FloatArray:
        """A robot's time to touch a ball ``d`` from its centre (:attr:`touch` less to go), s.

        Args:
            d: Centre distances to the ball, m, any shape.
            delay: Reaction delays, s (:attr:`delay_receiver`, :attr:`delay_opponent`), broadcast.
            robot: The robot's motion (``None``: ours, :attr:`robot`; the opponents' is
                :attr:`opponent_robot`).

        Returns:
            The broadcast shape of ``d`` and ``delay``, s.
        """
        model = self.robot if robot is None else robot
        return model.time_to(np.maximum(floats(d) - self.touch, 0.0), delay)

    def receiver_time(self, d: ArrayLike) -> FloatArray:
        """:meth:`robot_time` of our robot (:attr:`robot`) with the receiver's delay, s."""
        return self.robot_time(d, self.delay_receiver)

    def opponent_time(self, d: ArrayLike) -> FloatArray:
        """:meth:`robot_time` of an opponent (:attr:`opponent_robot`) with the opponents' delay, s.

        Example:
            >>> p = RealisticPhysics(opponent=RobotModel(a_max=2.0, v_max=2.0), delay_opponent=0.5)
            >>> p.opponent_time(p.touch + np.array([0.25, 3.0])).tolist()   # 1 s and 1 m to full speed
            [1.0, 2.5]
        """
        return self.robot_time(d, self.delay_opponent, self.opponent_robot)

    def to_dict(self) -> dict[str, Any]:
        """The scene file's ``physics`` object (every parameter written).

        ``"opponent"`` (both its keys) only when the opponents' motion differs from ours, so a
        file written before it existed reads and writes back unchanged.

        Example:
            >>> d = RealisticPhysics().to_dict()
            >>> d["model"], d["ball"]["k_switch"], d["robot"]["a_max"], d["v_receive"], "opponent" in d
            ('realistic', 0.6, 3.0, 2.5, False)
            >>> RealisticPhysics.from_dict(d) == RealisticPhysics()
            True
            >>> RealisticPhysics(opponent=RobotModel(v_max=2.2, a_max=1.5)).to_dict()["opponent"]
            {'a_max': 1.5, 'v_max': 2.2}
        """
        theirs = {} if self.opponent is None else {"opponent": self.opponent.to_dict()}
        return {
            "model": self.name,
            "ball": self.ball.to_dict(),
            "robot": self.robot.to_dict(),
            **theirs,
            **{name: getattr(self, name) for name in self.SCALARS},
        }

    @classmethod
    def from_dict(cls, obj: object, path: str = "physics") -> RealisticPhysics:
        """Read a ``physics`` object: each key optional (defaults above), ``model`` if given ``"realistic"``.

        Args:
            obj: The parsed JSON object.
            path: Its JSON path, in front of every error's path.

        ``"opponent"`` is the opponents' ``{"a_max", "v_max"}``, each key optional: a missing one
        takes ``robot``'s value (the file's, else the default).

        Raises:
            ScenarioError: For an unknown key or a bad value, naming it (``physics.robot.v_max: ...``).

        Example:
            >>> RealisticPhysics.from_dict({"robot": {"v_max": 3}, "delay_opponent": 0.1}).robot.v_max
            3.0
            >>> RealisticPhysics.from_dict({"robot": {"a_max": 2}, "opponent": {"v_max": 2.2}}).opponent
            RobotModel(a_max=2.0, v_max=2.2)
            >>> RealisticPhysics.from_dict({"robot": {"vmax": 3}})
            Traceback (most recent call last):
            ...
            fuzzypass.world.ScenarioError: physics.robot.vmax: unknown key (allowed: a_max, v_max)
            >>> RealisticPhysics.from_dict({"opponent": {"v_max": -1}})
            Traceback (most recent call last):
            ...
            fuzzypass.world.ScenarioError: physics.opponent.v_max: -1.0 must be positive
        """
        top = json_object(obj, path, optional=("model", "ball", "robot", *cls.SCALARS, "opponent"))
        if "model" in top and top["model"] != cls.name:
            raise ScenarioError(f"{path}.model", f'expected "{cls.name}", got {show(top["model"])}')
        parts: dict[str, Any] = {}
        if "ball" in top:
            ball = json_object(top["ball"], f"{path}.ball", optional=BallModel.FIELDS)
            parts["ball"] = prefixed(f"{path}.ball", lambda: BallModel(**ball))
        if "robot" in top:
            robot = json_object(top["robot"], f"{path}.robot", optional=RobotModel.FIELDS)
            parts["robot"] = prefixed(f"{path}.robot", lambda: RobotModel(**robot))
        if "opponent" in top:
            theirs = json_object(top["opponent"], f"{path}.opponent", optional=RobotModel.FIELDS)
            ours = parts.get("robot", RobotModel()).to_dict()
            parts["opponent"] = prefixed(f"{path}.opponent", lambda: RobotModel(**{**ours, **theirs}))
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
        out: FloatArray = floats(d) / floats(v_ball)
        return out

    def robot_time(self, d: ArrayLike, v_robot: ArrayLike) -> FloatArray:
        """A robot's time to distance ``d`` at speed ``v_robot``: ``d / v_robot``, s (broadcast)."""
        out: FloatArray = floats(d) / floats(v_robot)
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
