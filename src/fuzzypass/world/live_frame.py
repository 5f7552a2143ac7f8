"""The world model's answer: :class:`LiveFrame`, and the steps that make its scene from the robots.

A :class:`LiveFrame` is the world at one moment in our frame of reference (we attack
``+x``): the robots, the ball, the possessor, and the scene to plan a pass in or why
there is none. :func:`on_the_field` leaves out the robots beyond the boundary (and counts
those between the lines and the boundary), and :func:`planning_scene` builds the scene
with those robots clipped onto the field lines. The rules are in
:mod:`fuzzypass.world.live` ("Robots off the field").

Example:
    >>> from fuzzypass.world.fields import FIELD_PRESETS
    >>> field = FIELD_PRESETS["ssl-b"].field  # 9 x 6 m
    >>> ours = RobotSet(np.array([1, 2]), np.array([[0.0, 0.0], [4.6, 0.0]]), np.zeros(2), np.ones(2))
    >>> theirs = RobotSet(np.array([7]), np.array([[6.0, 0.0]]), np.zeros(1), np.ones(1))
    >>> ours, theirs, clipped, dropped = on_the_field(ours, theirs, field, 0.3)
    >>> clipped, dropped, theirs.ids.tolist()
    (1, 1, [])
    >>> planning_scene(ours, theirs, 1, field, "ssl-b", 0.09).team_xy.tolist()
    [[0.0, 0.0], [4.5, 0.0]]
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from fuzzypass.physics import RealisticPhysics
from fuzzypass.util import FloatArray
from fuzzypass.world.detections import RobotSet
from fuzzypass.world.fields import Field
from fuzzypass.world.scenario import Scenario
from fuzzypass.world.sources.ssl_frames import RobotDetections

__all__ = ["LiveFrame", "on_the_field", "planning_scene"]


@dataclass(frozen=True, eq=False)
class LiveFrame:
    """The world at one moment, in our frame of reference (we attack ``+x``).

    Attributes:
        timestamp: The newest frame's time (vision: ``t_capture``; tracker: its timestamp), s.
        frame_number: The newest frame's number.
        source: ``"vision:<camera>"`` or ``"tracker"`` (``""`` before any frame).
        scene: The scene to plan in, or ``None`` (then ``reason`` says why).
        reason: ``""`` when ``scene`` is given, else why not (see the module docstring).
        possessor: Our robot holding the ball, or ``None``.
        ball_xy: The ball, ``(2,)`` m, or ``None``.
        clipped: Robots between the field lines and the boundary, clipped onto the lines for planning.
        dropped: Robots beyond the boundary, left out.
        physics: ``RealisticPhysics`` with the geometry's ball model, or ``None`` without one.
        team: Our robots (merged, unclipped, without the dropped ones), sorted by id.
        opponents: The opponents, likewise.
        attack_positive: Whether we attack ``+x`` in league coordinates (``False``: the world was turned).
        command: The referee's current command name, ``None`` before any referee packet.
        field: The field the scene uses.
    """

    timestamp: float
    frame_number: int
    source: str
    scene: Scenario | None
    reason: str
    possessor: int | None
    ball_xy: FloatArray | None
    clipped: int
    dropped: int
    physics: RealisticPhysics | None
    team: RobotDetections = dataclasses.field(default_factory=RobotDetections.empty)
    opponents: RobotDetections = dataclasses.field(default_factory=RobotDetections.empty)
    attack_positive: bool = True
    command: str | None = None
    field: Field | None = None


def on_the_field(
    ours: RobotSet, theirs: RobotSet, field: Field, boundary: float
) -> tuple[RobotSet, RobotSet, int, int]:
    """Both teams without the robots beyond the boundary: ``(ours, theirs, clipped, dropped)``.

    Args:
        ours: Our robots, in our frame of reference.
        theirs: Theirs.
        field: The field.
        boundary: The run-off width outside the lines, m.

    Returns:
        The two sets without the robots beyond the boundary, how many robots stand between the
        lines and the boundary (to be clipped for planning) and how many were left out.
    """
    half = np.array([field.half_length, field.half_width])
    outer = half + boundary
    n_ours = ours.ids.shape[0]
    a = np.abs(np.concatenate([ours.xy, theirs.xy]))
    beyond = (a > outer).any(axis=1)
    off = (a > half).any(axis=1) & ~beyond
    clipped, dropped = int(np.count_nonzero(off)), int(np.count_nonzero(beyond))
    if dropped:
        ours, theirs = ours.where(~beyond[:n_ours]), theirs.where(~beyond[n_ours:])
    return ours, theirs, clipped, dropped


def planning_scene(
    ours: RobotSet, theirs: RobotSet, possessor: int, field: Field, preset: str | None, robot_radius: float
) -> Scenario:
    """The scene to plan in: both teams with the robots outside the lines clipped onto them.

    Args:
        ours: Our robots (none beyond the boundary: see :func:`on_the_field`).
        theirs: Theirs.
        possessor: Our robot with the ball.
        field: The field.
        preset: The preset the scene names, or ``None`` for a custom field.
        robot_radius: The robots' radius, m.

    Raises:
        ScenarioError: The scene cannot be built (an id twice, robots on top of each other, ...).
    """
    half = np.array([field.half_length, field.half_width])
    lo, hi = -half, half
    return Scenario(
        field=field,
        team_ids=ours.ids,
        team_xy=np.clip(ours.xy, lo, hi),
        opponent_ids=theirs.ids,
        opponent_xy=np.clip(theirs.xy, lo, hi),
        possessor=possessor,
        preset=preset,
        robot_radius=robot_radius,
    )
