"""The frame JSON the page draws, for a recorded frame or a live one: :func:`frame_json` and :func:`dumps`.

A frame is ``{"t", "frame", "world", "decision", "stats"}``: the robots, ball, field,
referee command and stage in our frame of reference (we attack ``+x``), and the
decision line planned on it. The replay routes and the live feed
(:mod:`fuzzypass.web.live_feed`) send the same frames.

Example:
    >>> import numpy as np
    >>> from fuzzypass.world.live import WorldModel
    >>> frame = frame_json(0.0, WorldModel(team="yellow").snapshot(), {"plan": None})
    >>> sorted(frame), frame["world"]["ball"], dumps({"n": np.int64(3)})
    (['decision', 'frame', 'stats', 't', 'world'], None, '{"n": 3}')
"""

from __future__ import annotations

import json
import math
from typing import TYPE_CHECKING, Any

from fuzzypass.util import json_default

if TYPE_CHECKING:
    from fuzzypass.world.live import LiveFrame
    from fuzzypass.world.sources.ssl_frames import RobotDetections

__all__ = ["dumps", "frame_json"]


def _robots(d: RobotDetections) -> list[dict[str, Any]]:
    """Robots as the page's JSON: ``[{"id", "x", "y", "orientation"}]`` (m and rad to 4 places)."""
    ori = d.orientation.tolist()
    return [
        {
            "id": int(i),
            "x": round(float(xy[0]), 4),
            "y": round(float(xy[1]), 4),
            "orientation": None if not math.isfinite(o) else round(o, 4),
        }
        for i, xy, o in zip(d.ids.tolist(), d.xy.tolist(), ori, strict=True)
    ]


def frame_json(
    t: float,
    frame: LiveFrame,
    line: dict[str, Any],
    *,
    stage: str | None = None,
    stats: dict[str, Any] | None = None,
    scenario: bool = False,
) -> dict[str, Any]:
    """The frame JSON the page draws: ``{"t", "frame", "world", "decision", "stats"}`` (+ ``"scenario"``).

    Args:
        t: The frame's time (s: from the log's start, or the capture time live).
        frame: The world (:class:`~fuzzypass.world.live.LiveFrame`).
        line: Its decision line (:mod:`fuzzypass.decisions`).
        stage: The referee's stage name, if known.
        stats: The ``"stats"`` object.
        scenario: Add ``"scenario"``: the frame's scene file (``None`` when it has no scene).
    """
    ball = frame.ball_xy
    fld = frame.field
    out: dict[str, Any] = {
        "t": t,
        "frame": int(frame.frame_number),
        "world": {
            "team": _robots(frame.team),
            "opponents": _robots(frame.opponents),
            "ball": None if ball is None else [round(float(ball[0]), 4), round(float(ball[1]), 4)],
            "possessor": frame.possessor,
            "field": None
            if fld is None
            else fld.to_dict(),  # with the defense areas' sizes where the field has them
            "command": frame.command,
            "stage": stage,
        },
        "decision": line,
        "stats": stats or {},
    }
    if scenario:
        out["scenario"] = None if frame.scene is None else frame.scene.to_dict()
    return out


def dumps(value: Any) -> str:
    """Strict JSON text of a frame or a line (numpy numbers as numbers; a numpy NaN is ``null``).

    Example:
        >>> import numpy as np
        >>> dumps({"a": np.float32("nan"), "b": np.int64(3)})
        '{"a": null, "b": 3}'
    """
    return json.dumps(value, allow_nan=False, default=json_default)
