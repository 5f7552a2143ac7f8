"""Who has the ball: the robots nearest it in one frame, and the hysteresis over frames.

:func:`nearest_to_ball` looks at one frame: our robot that qualifies (our nearest to the
ball, within reach), whether the current possessor is still within reach, and an
opponent that takes the ball away (nearer than our nearest and within its own reach).
:class:`Possession` turns those frames into a possessor that does not flicker: a robot
becomes the possessor after ``hold_frames`` frames of qualifying in a row and stays it
until it has been out of reach for ``hold_frames`` frames, or another robot qualified for
as long. The rules are written out in :mod:`fuzzypass.world.live`.

Example:
    >>> p = Possession(hold_frames=2)
    >>> for candidate in (4, 4, None, 7):
    ...     p.step(candidate, held_in_range=candidate == 4)
    ...     print(p.possessor, p.challenger)
    None 4
    4 None
    4 None
    None 7
"""

from __future__ import annotations

import math

import numpy as np

from fuzzypass.util import FloatArray
from fuzzypass.world.detections import RobotSet

__all__ = ["Possession", "nearest_to_ball"]


def nearest_to_ball(
    ours: RobotSet, theirs: RobotSet, ball: FloatArray | None, reach: float, possessor: int | None
) -> tuple[int | None, bool, int | None]:
    """One frame's view of the ball: ``(our candidate, possessor in reach, opponent with the ball)``.

    Args:
        ours: Our robots (``xy`` in the ball's frame of reference).
        theirs: Theirs.
        ball: The ball ``(2,)``, or ``None``.
        reach: Robot radius + ball radius + margin, m.
        possessor: The current possessor's id, or ``None``.

    Returns:
        Our robot nearest the ball when within ``reach`` (and no opponent is nearer and within
        reach), whether ``possessor`` is within ``reach``, and the opponent that has the ball.

    Example:
        >>> us = RobotSet(np.array([1, 2]), np.array([[0.1, 0.0], [2.0, 0.0]]), np.zeros(2), np.ones(2))
        >>> them = RobotSet(np.array([5]), np.array([[-1.0, 0.0]]), np.zeros(1), np.ones(1))
        >>> nearest_to_ball(us, them, np.array([0.0, 0.0]), 0.15, 2)
        (1, False, None)
    """
    candidate: int | None = None
    held_in_range = False
    opponent: int | None = None
    if ball is not None and ours.ids.shape[0] + theirs.ids.shape[0]:
        d_us = np.hypot(ours.xy[:, 0] - ball[0], ours.xy[:, 1] - ball[1])
        d_them = np.hypot(theirs.xy[:, 0] - ball[0], theirs.xy[:, 1] - ball[1])
        near_us = float(d_us.min()) if d_us.size else math.inf
        near_them = float(d_them.min()) if d_them.size else math.inf
        if near_them <= reach and near_them < near_us:
            opponent = int(theirs.ids[int(np.argmin(d_them))])
        elif near_us <= reach:
            candidate = int(ours.ids[int(np.argmin(d_us))])
        if possessor is not None:
            held = d_us[ours.ids == possessor]
            held_in_range = bool(held.size and held[0] <= reach)
    return candidate, held_in_range, opponent


class Possession:
    """The possessor over frames, with ``hold_frames`` frames of hysteresis both ways.

    Args:
        hold_frames: Frames of qualifying to become the possessor, and of being out of reach
            (or of another robot qualifying) to stop being it, ``>= 1``.

    Attributes:
        possessor: Our robot with the ball, or ``None``.
        challenger: The robot qualifying to become the possessor, or ``None``.
        challenger_frames: For how many frames in a row it has qualified.
    """

    def __init__(self, hold_frames: int) -> None:
        self.hold_frames = hold_frames
        self.possessor: int | None = None
        self.challenger: int | None = None
        self.challenger_frames = 0
        self._out = 0

    def step(self, candidate: int | None, held_in_range: bool) -> None:
        """One frame: ``candidate`` qualified (or ``None``), the possessor was in reach or not."""
        hold = self.hold_frames
        if candidate is not None and candidate != self.possessor:
            if candidate == self.challenger:
                self.challenger_frames += 1
            else:
                self.challenger, self.challenger_frames = candidate, 1
            if self.challenger_frames >= hold:
                self.possessor, self._out = candidate, 0
                self.challenger, self.challenger_frames = None, 0
                return
        else:
            self.challenger, self.challenger_frames = None, 0
        if self.possessor is not None:
            self._out = 0 if held_in_range else self._out + 1
            if self._out >= hold:
                self.possessor, self._out = None, 0
