"""The world the planner plans in: fields, speeds, scenes and where scenes come from.

- :mod:`~fuzzypass.world.validation`: :class:`ScenarioError` and the checks of JSON values.
- :mod:`~fuzzypass.world.fields`: :class:`Field`, :class:`Preset`, :data:`FIELD_PRESETS`,
  :class:`Speeds`, robot and ball sizes.
- :mod:`~fuzzypass.world.scenario`: :class:`Scenario` (one scene, its JSON file) and
  :class:`SceneBatch` (many).
- :mod:`~fuzzypass.world.sampling`: random scenes, :func:`random_scenes` and :func:`random_scenario`.
- :mod:`~fuzzypass.world.sources`: scenes from other sources (recorded and live games).

Example:
    >>> s = random_scenario(7)
    >>> SceneBatch.of([s]).scenario(0) == s
    True
"""

from __future__ import annotations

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
from fuzzypass.world.validation import ScenarioError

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
    "Scenario",
    "ScenarioError",
    "SceneBatch",
    "SceneSource",
    "Side",
    "Speeds",
    "get_preset",
    "random_layouts",
    "random_scenario",
    "random_scenes",
]
