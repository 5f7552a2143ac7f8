"""The league's streams, decoded: wire-free frames in SI units, between the decoder and the world model.

The decoder (:mod:`fuzzypass.world.sources.ssl_decode`) turns each datagram or
log record into one of these; the world model (:mod:`fuzzypass.world.live`)
reads only these, so it never sees protobuf. Positions are metres in the
league's coordinates (origin at the field centre, ``+x`` towards the right
goal), times are seconds (Unix time as the wire gives it), angles radians.
Arrays are read-only.

Example:
    >>> d = RobotDetections.of([3, 1], [[1.0, 2.0], [0.0, -1.0]])
    >>> d.ids.tolist(), d.xy.shape, d.confidence.tolist(), bool(np.isnan(d.orientation).all())
    ([3, 1], (2, 2), [1.0, 1.0], True)
    >>> COMMAND_NAMES[8], STAGE_NAMES[1]
    ('DIRECT_FREE_YELLOW', 'NORMAL_FIRST_HALF')
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.physics import BallModel
from fuzzypass.util import FloatArray, IntArray
from fuzzypass.world.fields import Field

__all__ = [
    "COMMAND_NAMES",
    "STAGE_NAMES",
    "Color",
    "FieldGeometry",
    "RefereeState",
    "RobotDetections",
    "TrackedFrame",
    "VisionFrame",
]

Color: TypeAlias = Literal["yellow", "blue"]
"""A team's colour, the user's choice of which one is "us"."""

#: The referee's ``command`` values (the wire enum) by number.
COMMAND_NAMES = MappingProxyType(
    {
        0: "HALT",
        1: "STOP",
        2: "NORMAL_START",
        3: "FORCE_START",
        4: "PREPARE_KICKOFF_YELLOW",
        5: "PREPARE_KICKOFF_BLUE",
        6: "PREPARE_PENALTY_YELLOW",
        7: "PREPARE_PENALTY_BLUE",
        8: "DIRECT_FREE_YELLOW",
        9: "DIRECT_FREE_BLUE",
        10: "INDIRECT_FREE_YELLOW",
        11: "INDIRECT_FREE_BLUE",
        12: "TIMEOUT_YELLOW",
        13: "TIMEOUT_BLUE",
        14: "GOAL_YELLOW",
        15: "GOAL_BLUE",
        16: "BALL_PLACEMENT_YELLOW",
        17: "BALL_PLACEMENT_BLUE",
    }
)

#: The referee's ``stage`` values (the wire enum) by number.
STAGE_NAMES = MappingProxyType(
    {
        0: "NORMAL_FIRST_HALF_PRE",
        1: "NORMAL_FIRST_HALF",
        2: "NORMAL_HALF_TIME",
        3: "NORMAL_SECOND_HALF_PRE",
        4: "NORMAL_SECOND_HALF",
        5: "EXTRA_TIME_BREAK",
        6: "EXTRA_FIRST_HALF_PRE",
        7: "EXTRA_FIRST_HALF",
        8: "EXTRA_HALF_TIME",
        9: "EXTRA_SECOND_HALF_PRE",
        10: "EXTRA_SECOND_HALF",
        11: "PENALTY_SHOOTOUT_BREAK",
        12: "PENALTY_SHOOTOUT",
        13: "POST_GAME",
    }
)


def _frozen(x: ArrayLike, dtype: type, shape_tail: tuple[int, ...]) -> Any:
    a: Any = np.array(x, dtype=dtype).reshape((-1, *shape_tail))
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class RobotDetections:
    """The robots of one colour in one frame.

    Attributes:
        ids: Robot ids, int array ``(k,)`` (robots without an id are left out by the decoder).
        xy: Positions, ``(k, 2)``, m.
        orientation: Headings, ``(k,)``, rad (NaN where the wire has none).
        confidence: Detection confidence (vision) or visibility (tracker), ``(k,)``, in [0, 1].
    """

    ids: IntArray
    xy: FloatArray
    orientation: FloatArray
    confidence: FloatArray

    @classmethod
    def of(
        cls,
        ids: ArrayLike,
        xy: ArrayLike,
        orientation: ArrayLike | None = None,
        confidence: ArrayLike | None = None,
    ) -> RobotDetections:
        """Detections from array-likes (orientation NaN and confidence 1 when not given)."""
        i = _frozen(ids, np.int64, ())
        k = i.shape[0]
        return cls(
            ids=i,
            xy=_frozen(xy, np.float64, (2,)),
            orientation=_frozen(np.full(k, np.nan) if orientation is None else orientation, np.float64, ()),
            confidence=_frozen(np.ones(k) if confidence is None else confidence, np.float64, ()),
        )

    @classmethod
    def empty(cls) -> RobotDetections:
        """No robots."""
        return cls.of(np.zeros(0, dtype=np.int64), np.zeros((0, 2)))

    def __len__(self) -> int:
        return int(self.ids.shape[0])


@dataclass(frozen=True, eq=False)
class VisionFrame:
    """One camera's detection frame (SSL-Vision ``SSL_DetectionFrame``).

    Attributes:
        camera_id: The camera, 0..63.
        frame_number: The camera's frame counter.
        t_capture: When the image was taken, s.
        t_sent: When the frame was sent, s.
        balls_xy: Ball candidates, ``(n, 2)``, m.
        balls_confidence: Their confidences, ``(n,)``.
        yellow: The yellow robots.
        blue: The blue robots.
        duplicates: Robots the decoder dropped because another of the same colour and id was
            more confident in this frame.
        unnamed: Robots the decoder dropped because they had no id.
        capped: Robots and balls the decoder left unread beyond its caps
            (:data:`~fuzzypass.world.sources.ssl_decode.MAX_ROBOTS` a colour,
            :data:`~fuzzypass.world.sources.ssl_decode.MAX_BALLS`).
    """

    camera_id: int
    frame_number: int
    t_capture: float
    t_sent: float
    balls_xy: FloatArray
    balls_confidence: FloatArray
    yellow: RobotDetections
    blue: RobotDetections
    duplicates: int = 0
    unnamed: int = 0
    capped: int = 0


@dataclass(frozen=True)
class FieldGeometry:
    """What a geometry packet says about the field (``SSL_GeometryFieldSize`` and models), in metres.

    Attributes:
        length: Between the goal lines, m.
        width: Between the touch lines, m.
        goal_width: Inner width of the goals, m.
        boundary_width: The run-off area outside the lines, m.
        ball_radius: The ball's radius if the packet gives it, m.
        robot_radius: The largest robot radius if the packet gives it, m.
        ball_model: The straight two-phase ball model if the packet carries one.
        defense_width: The penalty (defense) area's width if the packet gives it, m.
        defense_depth: Its depth if the packet gives it, m.
    """

    length: float
    width: float
    goal_width: float
    boundary_width: float
    ball_radius: float | None = None
    robot_radius: float | None = None
    ball_model: BallModel | None = None
    defense_width: float | None = None
    defense_depth: float | None = None

    def to_field(self, before: Field) -> Field:
        """The :class:`~fuzzypass.world.fields.Field` this geometry describes.

        A packet without the penalty area's sizes keeps the defense areas of the field
        ``before`` it (a preset's) where they fit on the new field, else it has none.

        Raises:
            ScenarioError: A size fuzzypass refuses (a goal wider than the field, an area larger).

        Example:
            >>> from fuzzypass.world.fields import FIELD_PRESETS
            >>> g = FieldGeometry(12.0, 9.0, 1.8, 0.3, defense_width=3.6, defense_depth=1.8)
            >>> g.to_field(FIELD_PRESETS["paper"].field).has_defense_areas
            True
            >>> FieldGeometry(9.0, 6.0, 1.0, 0.3).to_field(FIELD_PRESETS["ssl-b"].field).defense_width
            2.0
        """
        width, depth = self.defense_width, self.defense_depth
        if width is None or depth is None:
            fits = before.defense_width <= self.width and before.defense_depth <= 0.5 * self.length
            width, depth = (before.defense_width, before.defense_depth) if fits else (0.0, 0.0)
        return Field(self.length, self.width, self.goal_width, width, depth)


@dataclass(frozen=True, eq=False)
class TrackedFrame:
    """One tracker frame (``TrackedFrame``): already filtered and merged over cameras.

    Attributes:
        frame_number: The tracker's frame counter.
        timestamp: The frame's time, s.
        ball_xy: The primary (first) ball, ``(2,)`` m, or ``None`` without a ball.
        ball_velocity: Its velocity, ``(2,)`` m/s, or ``None``.
        yellow: The yellow robots (confidence: the tracker's visibility, 1 when absent).
        blue: The blue robots.
        source: The tracker's ``source_name`` ("" when absent).
        uuid: The tracker's ``uuid`` (one per running tracker: a new one is a restart).
        capped: Robots the decoder left unread beyond
            :data:`~fuzzypass.world.sources.ssl_decode.MAX_TRACKED`.
    """

    frame_number: int
    timestamp: float
    ball_xy: FloatArray | None
    ball_velocity: FloatArray | None
    yellow: RobotDetections
    blue: RobotDetections
    source: str = ""
    uuid: str = ""
    capped: int = 0


@dataclass(frozen=True)
class RefereeState:
    """The game controller's state (``Referee``).

    Attributes:
        timestamp: When the packet was sent, s.
        stage: The game stage (:data:`STAGE_NAMES`).
        command: The current command (:data:`COMMAND_NAMES`).
        command_counter: Counts commands (a new command increments it).
        blue_on_positive: ``blue_team_on_positive_half`` (blue's goal on ``+x``), ``None`` when absent.
        yellow_goalkeeper: The yellow goalkeeper's id, ``None`` when absent.
        blue_goalkeeper: The blue goalkeeper's id, ``None`` when absent.
        designated_xy: The ball placement target, ``(2,)`` m, or ``None``.
        next_command: The command that follows, ``None`` when absent.
    """

    timestamp: float
    stage: int
    command: int
    command_counter: int
    blue_on_positive: bool | None = None
    yellow_goalkeeper: int | None = None
    blue_goalkeeper: int | None = None
    designated_xy: FloatArray | None = field(default=None, compare=False)
    next_command: int | None = None

    @property
    def command_name(self) -> str:
        """The command's name (``"UNKNOWN_<n>"`` for a value this release does not know)."""
        return COMMAND_NAMES.get(self.command, f"UNKNOWN_{self.command}")
