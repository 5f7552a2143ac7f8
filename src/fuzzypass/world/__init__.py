"""The world the planner plans in: fields, speeds, scenes and where scenes come from.

- :class:`ScenarioError` (from :mod:`fuzzypass.validation`, the base layer's checks of JSON values).
- :mod:`~fuzzypass.world.fields`: :class:`Field`, :class:`Preset`, :data:`FIELD_PRESETS`,
  :class:`Speeds`, player limits, and the robot and ball sizes of :mod:`fuzzypass.physics`.
- :mod:`~fuzzypass.world.scenario`: :class:`Scenario` (one scene, its JSON file) and
  :class:`SceneBatch` (many).
- :mod:`~fuzzypass.world.sampling`: random scenes, :func:`random_scenes` and :func:`random_scenario`.
- :mod:`~fuzzypass.world.sources`: scenes from other sources (recorded and live games).
- :mod:`~fuzzypass.world.live`: :class:`WorldModel` (the world of a running game from the league's
  camera, tracker, geometry and referee frames) and :class:`LiveFrame` (one moment of it, in our frame).
  Imported on first use (planning a scene file never needs it).

Example:
    >>> s = random_scenario(7)
    >>> SceneBatch.of([s]).scenario(0) == s
    True
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from fuzzypass.validation import ScenarioError
from fuzzypass.world.fields import (
    BALL_RADIUS,
    CUSTOM_MAX_PLAYERS,
    DEFAULT_PRESET,
    FIELD_PRESETS,
    MAX_MAGNITUDE,
    MIN_PLAYERS,
    ROBOT_RADIUS,
    Field,
    Preset,
    Speeds,
    get_preset,
)
from fuzzypass.world.sampling import random_layouts, random_scenario, random_scenes
from fuzzypass.world.scenario import Scenario, SceneBatch, Side
from fuzzypass.world.sources import SceneSource

if TYPE_CHECKING:
    from fuzzypass.world.live import LiveFrame, WorldModel

__all__ = [
    "BALL_RADIUS",
    "CUSTOM_MAX_PLAYERS",
    "DEFAULT_PRESET",
    "FIELD_PRESETS",
    "MAX_MAGNITUDE",
    "MIN_PLAYERS",
    "ROBOT_RADIUS",
    "Field",
    "LiveFrame",
    "Preset",
    "Scenario",
    "ScenarioError",
    "SceneBatch",
    "SceneSource",
    "Side",
    "Speeds",
    "WorldModel",
    "get_preset",
    "random_layouts",
    "random_scenario",
    "random_scenes",
]

_LAZY = ("LiveFrame", "WorldModel")


def __getattr__(name: str) -> object:
    """The live world model's names, imported on first use (planning a scene file never needs them)."""
    if name in _LAZY:
        return getattr(importlib.import_module("fuzzypass.world.live"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
