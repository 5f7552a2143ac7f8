"""The page's physics parameters panel: what each realistic parameter is called, its unit and a hint.

The values (defaults) come from :mod:`fuzzypass.physics` itself (``to_dict``); this module only
says how the page shows them. ``GET /api/physics`` answers :func:`physics_json`.

Example:
    >>> body = physics_json()
    >>> body["models"]["realistic"]["robot"]["v_max"], body["parameters"][3]["path"]
    (2.0, 'robot.a_max')
"""

from __future__ import annotations

from typing import Any, NamedTuple

from fuzzypass.physics import PHYSICS

__all__ = ["NOT_SHOWN", "PHYSICS_PARAMETERS", "PhysicsParameter", "physics_json"]


class PhysicsParameter(NamedTuple):
    """One number input of the panel.

    Attributes:
        path: Where it sits in the scene file's ``physics`` object (``"robot.v_max"``).
        label: What the page calls it.
        unit: Its unit (``""``: a pure number).
        hint: One line on what it does.
    """

    path: str
    label: str
    unit: str
    hint: str


#: The realistic parameters the panel edits, in its order.
PHYSICS_PARAMETERS: tuple[PhysicsParameter, ...] = (
    PhysicsParameter(
        "ball.acc_slide",
        "sliding deceleration",
        "m/s²",
        "the ball just after the kick slides and slows fast (< 0)",
    ),
    PhysicsParameter("ball.acc_roll", "rolling deceleration", "m/s²", "then it rolls and slows gently (< 0)"),
    PhysicsParameter(
        "ball.k_switch",
        "roll from",
        "× kick speed",
        "the ball rolls once its speed is this share of the kick's, in (0, 1]",
    ),
    PhysicsParameter(
        "robot.a_max", "robot acceleration", "m/s²", "every robot starts from rest and speeds up at this rate"
    ),
    PhysicsParameter("robot.v_max", "robot top speed", "m/s", "…up to this speed (both teams)"),
    PhysicsParameter(
        "v_receive",
        "receive speed",
        "m/s",
        "the fastest ball a receiver controls: the kick is chosen to arrive at it",
    ),
    PhysicsParameter(
        "v_kick_max",
        "fastest kick",
        "m/s",
        "the league allows 6.5; a pass that needs more is not a candidate",
    ),
    PhysicsParameter(
        "delay_receiver", "receiver reacts after", "s", "the receiver knows the plan: a short delay"
    ),
    PhysicsParameter(
        "delay_opponent", "opponents react after", "s", "opponents start once they see the kick"
    ),
)

#: Realistic parameters the panel leaves at their defaults: the page draws robots at the model's radius.
NOT_SHOWN: tuple[str, ...] = ("ball_radius", "robot_radius")


def physics_json() -> dict[str, Any]:
    """The body of ``GET /api/physics``: each model's default ``physics`` object and the panel's parameters.

    Example:
        >>> [p["label"] for p in physics_json()["parameters"]][:2]
        ['sliding deceleration', 'rolling deceleration']
    """
    return {
        "models": {name: physics.to_dict() for name, physics in PHYSICS.items()},
        "parameters": [p._asdict() for p in PHYSICS_PARAMETERS],
        "not_shown": list(NOT_SHOWN),
    }
