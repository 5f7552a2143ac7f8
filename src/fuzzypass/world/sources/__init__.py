"""Where scenes come from besides files and random draws: the home of live and recorded inputs.

A source turns something outside fuzzypass (SSL-Vision and tracker packets, a
recorded game log, a robot's own world model) into the world's own types, so
the planner never sees a wire format. Each source lives in a module of this
package named after what it reads (for example ``vision.py`` for SSL-Vision
detection frames) and follows the :class:`SceneSource` protocol: it yields
:class:`~fuzzypass.world.scenario.Scenario` objects in our frame of reference
(``+x`` attacking, metres), or ``None`` with a reason when a frame has no scene
to plan (no ball, no possessor).

The league's streams (issue 12) live here too. Without protobuf this package
gives the decoded frames (:mod:`.ssl_frames`: ``VisionFrame``, ``TrackedFrame``,
``FieldGeometry``, ``RefereeState``, loaded on first use so that
:mod:`fuzzypass.physics` and this package can import each other), the log
files (:mod:`.ssl_log`), the table of streams (:mod:`.streams`: each stream's
address, log record type, decoder and world-model handler) and a vision packet's
facts read from its bytes (:mod:`.ssl_peek`); the schema, the decoders and the synthetic packets need
the ``ssl`` extra and are imported from their modules:
``fuzzypass.world.sources.ssl_decode``, ``.ssl_schema``, ``.ssl_synthetic``.

Example:
    >>> from fuzzypass.world import random_scenario
    >>> class Fixed:
    ...     def frames(self):
    ...         yield 0.0, random_scenario(1), ""
    >>> isinstance(Fixed(), SceneSource)
    True
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from fuzzypass.world.scenario import Scenario
from fuzzypass.world.sources.ssl_log import (
    MSG_BLANK,
    MSG_INDEX,
    MSG_REFEREE,
    MSG_TRACKER_2020,
    MSG_UNKNOWN,
    MSG_VISION_2010,
    MSG_VISION_2014,
    LogFormatError,
    LogReader,
    LogRecord,
    LogWriter,
)

if TYPE_CHECKING:
    from fuzzypass.world.sources.ssl_frames import (
        COMMAND_NAMES,
        STAGE_NAMES,
        Color,
        FieldGeometry,
        RefereeState,
        RobotDetections,
        TrackedFrame,
        VisionFrame,
    )

__all__ = [
    "COMMAND_NAMES",
    "MSG_BLANK",
    "MSG_INDEX",
    "MSG_REFEREE",
    "MSG_TRACKER_2020",
    "MSG_UNKNOWN",
    "MSG_VISION_2010",
    "MSG_VISION_2014",
    "STAGE_NAMES",
    "Color",
    "FieldGeometry",
    "LogFormatError",
    "LogReader",
    "LogRecord",
    "LogWriter",
    "RefereeState",
    "RobotDetections",
    "SceneSource",
    "TrackedFrame",
    "VisionFrame",
]

_FRAMES = frozenset(
    {
        "COMMAND_NAMES",
        "STAGE_NAMES",
        "Color",
        "FieldGeometry",
        "RefereeState",
        "RobotDetections",
        "TrackedFrame",
        "VisionFrame",
    }
)


def __getattr__(name: str) -> Any:
    """The :mod:`.ssl_frames` names, imported on first use (it imports :mod:`fuzzypass.physics`)."""
    if name in _FRAMES:
        return getattr(importlib.import_module("fuzzypass.world.sources.ssl_frames"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@runtime_checkable
class SceneSource(Protocol):
    """Anything that yields timed scenes: ``(timestamp in s, scene or None, reason)``."""

    def frames(self) -> Iterator[tuple[float, Scenario | None, str]]:
        """The scenes in time order; ``reason`` says why a scene is ``None`` (else ``""``)."""
        ...
