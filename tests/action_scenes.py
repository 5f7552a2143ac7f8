"""The scenes the shot and chip tests share (``test_shots``, ``test_chips``, ``test_shots_live``, ``test_page_actions``).

Each is a scene file's object (:func:`scene_dict`) or its :class:`fuzzypass.Scenario`
(:func:`scene`), on the Division A field unless told, the first teammate holding the ball.
"""

from __future__ import annotations

from typing import Any

import fuzzypass
from fuzzypass.world import FIELD_PRESETS

HL = FIELD_PRESETS["ssl-a"].field.half_length  # 6.0
"""Half the Division A field's length, m: its goal line."""

Points = list[tuple[float, float]]

OPEN_GOAL: tuple[Points, Points] = ([(HL - 2, 0.0), (-3.0, 2.0), (-2.0, -3.0)], [(-5.0, -3.0), (0.0, 3.0)])
"""The holder 2 m in front of an open goal; teammates and opponents far away."""

KEEPER_AND_TEAMMATE: tuple[Points, Points] = (
    [(HL - 2, 0.0), (HL - 3.5, -2.6), (-2.0, -3.0)],
    [(HL - 0.15, 0.0), (-2.3, -3.0)],
)
"""The same holder, a goalkeeper in the middle of the goal, an open teammate in front of it."""

CHIP: tuple[Points, Points] = ([(-3.0, 0.0), (1.0, 0.0)], [(-2.4, 0.0)])
"""The chips' acceptance scene: a receiver 4 m away, an opponent 0.6 m in front of the passer on the line."""


def scene_dict(team: Points, opponents: Points, field: str = "ssl-a") -> dict[str, Any]:
    """A scene file's object whose possessor is the first teammate."""
    return {
        "field": field,
        "team": [{"id": i + 1, "x": x, "y": y} for i, (x, y) in enumerate(team)],
        "opponents": [{"id": i + 1, "x": x, "y": y} for i, (x, y) in enumerate(opponents)],
        "possessor": 1,
    }


def scene(team: Points, opponents: Points, field: str = "ssl-a") -> fuzzypass.Scenario:
    """:func:`scene_dict` as a scenario."""
    return fuzzypass.Scenario.from_dict(scene_dict(team, opponents, field))
