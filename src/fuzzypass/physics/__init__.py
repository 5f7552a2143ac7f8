"""Pass physics: how fast the ball and the robots get somewhere.

- :mod:`~fuzzypass.physics.motion`: :class:`BallModel` and :class:`RobotModel`, and the
  checks of their parameters.
- :mod:`~fuzzypass.physics.models`: :class:`PaperPhysics`, :class:`RealisticPhysics` and its
  :class:`Kick`, :data:`PHYSICS`, the scene file's ``"physics"`` object, the robot and ball radii.
- :mod:`~fuzzypass.physics.ranges`: :class:`PhysicsRange`, realistic physics with intervals
  (the scene file's ``"interval"``), and the corners the planner's robust rating grades at.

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

from fuzzypass.physics.chip import ChipModel
from fuzzypass.physics.models import (
    BALL_RADIUS,
    PHYSICS,
    ROBOT_RADIUS,
    Kick,
    PaperPhysics,
    Physics,
    RealisticPhysics,
    get_physics,
    resolve_physics,
)
from fuzzypass.physics.motion import BallModel, RobotModel
from fuzzypass.physics.ranges import PhysicsRange, corners_of, physics_from_dict

__all__ = [
    "BALL_RADIUS",
    "PHYSICS",
    "ROBOT_RADIUS",
    "BallModel",
    "ChipModel",
    "Kick",
    "PaperPhysics",
    "Physics",
    "PhysicsRange",
    "RealisticPhysics",
    "RobotModel",
    "corners_of",
    "get_physics",
    "physics_from_dict",
    "resolve_physics",
]
