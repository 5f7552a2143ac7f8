"""Fields and speeds: the field presets, player limits, ball and robot speeds.

The robot and ball radii are physical facts of :mod:`fuzzypass.physics`; they are
named here too, beside the field they are played on.

Example:
    >>> FIELD_PRESETS["ssl-a"].field, Speeds().k
    (Field(length=12.0, width=9.0, goal_width=1.8, defense_width=3.6, defense_depth=1.8), 3.0)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.geometry import in_defense_area, inside_field
from fuzzypass.physics import BALL_RADIUS, ROBOT_RADIUS
from fuzzypass.util import BoolArray, FloatArray
from fuzzypass.validation import MAX_MAGNITUDE, ScenarioError, at_least_zero, positive, show

__all__ = [
    "BALL_RADIUS",
    "CUSTOM_MAX_PLAYERS",
    "DEFAULT_PRESET",
    "FIELD_PRESETS",
    "MAX_MAGNITUDE",
    "MIN_PLAYERS",
    "ROBOT_RADIUS",
    "Field",
    "Preset",
    "Speeds",
    "get_preset",
]

CUSTOM_MAX_PLAYERS = 11
"""Maximum players per side on a custom (non-preset) field."""
MIN_PLAYERS = 2
"""Fewest players per side a random scene has (a passer and a receiver)."""
DEFAULT_PRESET = "paper"
"""The field used when a scenario file names none."""


@dataclasses.dataclass(frozen=True)
class Field:
    """A rectangular field centred at the origin, goal centred at ``(length / 2, 0)``.

    Each goal has a defense area in front of it, ``defense_width`` along ``y`` (centred on
    the goal) by ``defense_depth`` from the goal line into the field, where only the
    goalkeeper may be (the league's rule: a robot is in it as soon as any part of it is).
    Either size 0 means no defense areas (the paper's field has none).

    Attributes:
        length: Extent along ``x`` (towards the opponent goal), metres.
        width: Extent along ``y``, metres.
        goal_width: Width of the goal mouth, ``<= width``.
        defense_width: Width of each defense area, ``<= width`` (0: none).
        defense_depth: Depth of each defense area, ``<= length / 2`` (0: none).

    Example:
        >>> f = Field(15, 10, 1.8)
        >>> f.goal, f.half_length, f.half_width, f.has_defense_areas
        (array([7.5, 0. ]), 7.5, 5.0, False)
        >>> f.contains([[7.5, -5.0], [7.6, 0.0]])
        array([ True, False])
        >>> Field(12, 9, 1.8, 3.6, 1.8).in_defense_area([[5.0, 0.0], [4.0, 0.0], [-4.15, 1.0]], 0.09)
        array([ True, False,  True])
        >>> Field(15, -1, 1.8)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: width: -1.0 must be positive
    """

    length: float
    width: float
    goal_width: float
    defense_width: float = 0.0
    defense_depth: float = 0.0

    def __post_init__(self) -> None:
        for name in ("length", "width", "goal_width"):
            object.__setattr__(self, name, positive(getattr(self, name), name))
        if self.goal_width > self.width:
            raise ScenarioError("goal_width", f"{self.goal_width} is wider than the field ({self.width})")
        for name, most in (("defense_width", self.width), ("defense_depth", 0.5 * self.length)):
            v = at_least_zero(getattr(self, name), name)
            if v > most:
                raise ScenarioError(name, f"{v} is more than the field allows ({most})")
            object.__setattr__(self, name, v)

    @property
    def goal(self) -> FloatArray:
        """Centre of the opponent goal ``G = (length / 2, 0)``, shape ``(2,)``."""
        return np.array([0.5 * self.length, 0.0])

    @property
    def half_length(self) -> float:
        """``length / 2``: the goal lines are at ``x = +-half_length``."""
        return 0.5 * self.length

    @property
    def half_width(self) -> float:
        """``width / 2``: the touch lines are at ``y = +-half_width``."""
        return 0.5 * self.width

    def contains(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """Whether points ``(..., 2)`` are on the field, keeping ``margin`` from the lines.

        The boundary is inside. Returns booleans of shape ``(...,)``.
        """
        return inside_field(points, self.length, self.width, margin)

    @property
    def has_defense_areas(self) -> bool:
        """Whether the field has defense areas (both sizes positive)."""
        return self.defense_width > 0.0 and self.defense_depth > 0.0

    def in_defense_area(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """Whether points ``(..., 2)`` are within ``margin`` of either defense area: ``(...,)``.

        With ``margin`` a robot's radius, whether a robot standing there breaks the rule.
        """
        return in_defense_area(points, self.half_length, self.defense_width, self.defense_depth, margin)

    def to_dict(self) -> dict[str, float]:
        """The scenario file's custom-field object (the defense area's sizes where it has one)."""
        out = {"length": self.length, "width": self.width, "goal_width": self.goal_width}
        if self.defense_width or self.defense_depth:
            out.update(defense_width=self.defense_width, defense_depth=self.defense_depth)
        return out


@dataclasses.dataclass(frozen=True)
class Preset:
    """A named field with its default and maximum number of players per side.

    Example:
        >>> p = FIELD_PRESETS["ssl-b"]
        >>> p.field, p.default_players, p.max_players
        (Field(length=9.0, width=6.0, goal_width=1.0, defense_width=2.0, defense_depth=1.0), 6, 6)
    """

    name: str
    field: Field
    default_players: int
    max_players: int


FIELD_PRESETS: Mapping[str, Preset] = MappingProxyType(
    {
        p.name: p
        for p in (
            Preset("paper", Field(15.0, 10.0, 1.8), 5, 11),
            Preset("ssl-a", Field(12.0, 9.0, 1.8, 3.6, 1.8), 11, 11),
            Preset("ssl-b", Field(9.0, 6.0, 1.0, 2.0, 1.0), 6, 6),
        )
    }
)
"""The field presets of the pass model, by name (read-only)."""


def get_preset(name: str, path: str = "field") -> Preset:
    """The preset called ``name``.

    Raises:
        ScenarioError: At ``path``, for an unknown name.

    Example:
        >>> get_preset("ssl-a").field.length
        12.0
        >>> get_preset("ssl-c")
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: field: unknown preset "ssl-c" (known: paper, ssl-a, ssl-b)
    """
    try:
        return FIELD_PRESETS[name]
    except (KeyError, TypeError):
        known = ", ".join(FIELD_PRESETS)
        raise ScenarioError(path, f"unknown preset {show(name)} (known: {known})") from None


@dataclasses.dataclass(frozen=True)
class Speeds:
    """Ball and robot speeds in m/s; the ball must be faster (``k > 1``).

    Example:
        >>> Speeds().k, Speeds(6.5, 2.0).k
        (3.0, 3.25)
        >>> Speeds(2.0, 2.0)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: ball: 2.0 is not faster than the robot (2.0), k must be > 1
    """

    ball: float = 6.0
    robot: float = 2.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "ball", positive(self.ball, "ball"))
        object.__setattr__(self, "robot", positive(self.robot, "robot"))
        if self.ball <= self.robot:
            raise ScenarioError(
                "ball",
                f"{self.ball} is not faster than the robot ({self.robot}), k must be > 1",
            )

    @property
    def k(self) -> float:
        """Ball speed over robot speed, ``Vb / Vp`` (the paper's 3)."""
        return self.ball / self.robot

    def to_dict(self) -> dict[str, float]:
        """The scenario file's ``speeds`` object."""
        return {"ball": self.ball, "robot": self.robot}
