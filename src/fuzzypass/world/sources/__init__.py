"""Where scenes come from besides files and random draws: the home of live and recorded inputs.

A source turns something outside fuzzypass (SSL-Vision and tracker packets, a
recorded game log, a robot's own world model) into the world's own types, so
the planner never sees a wire format. Each source lives in a module of this
package named after what it reads (for example ``vision.py`` for SSL-Vision
detection frames) and follows the :class:`SceneSource` protocol: it yields
:class:`~fuzzypass.world.scenario.Scenario` objects in our frame of reference
(``+x`` attacking, metres), or ``None`` with a reason when a frame has no scene
to plan (no ball, no possessor).

Example:
    >>> from fuzzypass.world import random_scenario
    >>> class Fixed:
    ...     def frames(self):
    ...         yield 0.0, random_scenario(1), ""
    >>> isinstance(Fixed(), SceneSource)
    True
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Protocol, runtime_checkable

from fuzzypass.world.scenario import Scenario

__all__ = ["SceneSource"]


@runtime_checkable
class SceneSource(Protocol):
    """Anything that yields timed scenes: ``(timestamp in s, scene or None, reason)``."""

    def frames(self) -> Iterator[tuple[float, Scenario | None, str]]:
        """The scenes in time order; ``reason`` says why a scene is ``None`` (else ``""``)."""
        ...
