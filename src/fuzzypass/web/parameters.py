"""The page's physics parameters panel: what each realistic parameter is called, its unit and a hint.

The values (defaults) come from :mod:`fuzzypass.physics` itself (``to_dict``, and the opponents'
limits resolved: ``opponent_robot``); this module only says how the page shows them.
``GET /api/physics`` answers :func:`physics_json`.

Example:
    >>> body = physics_json()
    >>> body["models"]["realistic"]["robot"]["v_max"], body["parameters"][3]["path"]
    (2.0, 'robot.a_max')
    >>> body["models"]["realistic"]["opponent"], body["parameters"][5]["path"]
    ({'a_max': 3.0, 'v_max': 2.0}, 'opponent.a_max')
"""

from __future__ import annotations

from typing import Any, NamedTuple

from fuzzypass.physics import PHYSICS, RealisticPhysics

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
        "robot.a_max", "robot acceleration", "m/s²", "our robots start from rest and speed up at this rate"
    ),
    PhysicsParameter("robot.v_max", "robot top speed", "m/s", "…up to this speed (our team)"),
    PhysicsParameter(
        "opponent.a_max",
        "opponent acceleration",
        "m/s²",
        "the opponents' rate (league teams: 1.5 to 3.5; a file without it: the same as ours)",
    ),
    PhysicsParameter(
        "opponent.v_max",
        "opponent top speed",
        "m/s",
        "…and their top speed (league teams: 2.2 to 3.2; a file without it: the same as ours)",
    ),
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

    The realistic object carries ``"opponent"`` too (the opponents' limits, the same as ours by
    default), so every parameter of the panel has its default there.

    Example:
        >>> [p["label"] for p in physics_json()["parameters"]][:2]
        ['sliding deceleration', 'rolling deceleration']
    """
    models = {name: physics.to_dict() for name, physics in PHYSICS.items()}
    realistic = PHYSICS["realistic"]
    assert isinstance(realistic, RealisticPhysics)
    models["realistic"] = _with_opponent(models["realistic"], realistic)
    return {
        "models": models,
        "parameters": [p._asdict() for p in PHYSICS_PARAMETERS],
        "not_shown": list(NOT_SHOWN),
    }


def _with_opponent(obj: dict[str, Any], physics: RealisticPhysics) -> dict[str, Any]:
    """``obj`` (its ``to_dict``) with ``"opponent"`` after ``"robot"``: the opponents' resolved limits."""
    out: dict[str, Any] = {}
    for key, value in obj.items():
        out[key] = value
        if key == "robot":
            out["opponent"] = physics.opponent_robot.to_dict()
    return out
