"""The referee's say in a pass: which commands allow one, and "the ball moved" after their restart.

A :class:`RefereeGate` takes the referee's states (:meth:`RefereeGate.take`) and says for
each world frame whether we may pass and, when not, why (:meth:`RefereeGate.allows`). It
also remembers the last half the referee gave blue (``blue_team_on_positive_half``), which
the world model's ``side="auto"`` reads.

Which commands allow a pass (``ours``: a command of our colour):

=====================================================  =======================================
command                                                pass
=====================================================  =======================================
none seen yet                                          allowed (``allow_without_referee``)
``NORMAL_START``, ``FORCE_START``                      allowed (game running)
``NORMAL_START`` after their ``PREPARE_KICKOFF``       not until the ball moved > 0.05 m
``NORMAL_START`` after a ``PREPARE_PENALTY_*``         no (a penalty is a shot, not a pass)
our ``DIRECT_FREE`` / ``INDIRECT_FREE``                allowed
their ``DIRECT_FREE`` / ``INDIRECT_FREE``              not until the ball moved > 0.05 m
our ``PREPARE_KICKOFF``                                allowed (the kick-off pass)
their ``PREPARE_KICKOFF``                              no
``HALT``, ``STOP``, ``TIMEOUT_*``, ``GOAL_*``          no
``BALL_PLACEMENT_*``, ``PREPARE_PENALTY_*``, unknown   no
=====================================================  =======================================

"The ball moved" is measured from the first ball seen after the command
arrived; once it moved, the game runs until the next command. A new command is
a change of ``command`` or ``command_counter``.

Example:
    >>> import numpy as np
    >>> from fuzzypass.world.sources.ssl_frames import RefereeState
    >>> gate = RefereeGate()
    >>> gate.take(RefereeState(0.0, 1, 9, 1))  # DIRECT_FREE_BLUE: a new command
    (True, True)
    >>> gate.allows(np.array([0.0, 0.0]), "yellow", "blue")
    (False, 'referee: DIRECT_FREE_BLUE (theirs)')
    >>> gate.allows(np.array([0.1, 0.0]), "yellow", "blue")  # the ball moved: in play
    (True, '')
"""

from __future__ import annotations

import math

from fuzzypass.util import FloatArray
from fuzzypass.world.sources.ssl_frames import COMMAND_NAMES, RefereeState

__all__ = ["RefereeGate"]


class RefereeGate:
    """The referee's state as the world model needs it.

    Args:
        kick_moved: How far the ball must move to be in play after their restart, m.
        allow_without_referee: Whether a pass is allowed before any referee packet.

    Attributes:
        state: The last referee state, ``None`` before any.
        blue_on_positive: The last ``blue_team_on_positive_half`` the referee said (``None``: never).
        previous_command: The command before the current one, by name.
    """

    def __init__(self, kick_moved: float = 0.05, allow_without_referee: bool = True) -> None:
        self.kick_moved = float(kick_moved)
        self.allow_without_referee = bool(allow_without_referee)
        self.state: RefereeState | None = None
        self.blue_on_positive: bool | None = None
        self.previous_command: str | None = None
        self._command_key: tuple[int, int] | None = None
        self._restart_ball: FloatArray | None = None
        self._in_play = False

    @property
    def command_name(self) -> str | None:
        """The current command's name (``UNKNOWN_<n>`` for a number not known), ``None`` before any."""
        ref = self.state
        return None if ref is None else COMMAND_NAMES.get(ref.command, f"UNKNOWN_{ref.command}")

    def take(self, state: RefereeState) -> tuple[bool, bool]:
        """Take one referee state: ``(a new command, the world changed)``.

        A new command is a change of ``command`` or ``command_counter`` (repeated packets of
        the same command change nothing); the world changes with a new command or a new half.
        """
        key = (int(state.command), int(state.command_counter))
        old = self.state
        new = key != self._command_key
        changed = new
        if new:
            if self._command_key is not None and old is not None:
                self.previous_command = old.command_name
            self._command_key = key
            self._restart_ball = None
            self._in_play = False
        if state.blue_on_positive is not None and state.blue_on_positive != self.blue_on_positive:
            self.blue_on_positive = bool(state.blue_on_positive)
            changed = True
        self.state = state
        return new, changed

    def allows(self, ball: FloatArray | None, team: str, them: str) -> tuple[bool, str]:
        """Whether the referee lets ``team`` pass, and the reason when not.

        Args:
            ball: The ball in league coordinates ``(2,)``, or ``None`` (for "the ball moved").
            team: Our colour.
            them: Theirs.
        """
        ref = self.state
        if ref is None:
            return self.allow_without_referee, "" if self.allow_without_referee else "referee: none seen yet"
        name = COMMAND_NAMES.get(ref.command, f"UNKNOWN_{ref.command}")
        ours = team.upper()
        theirs = them.upper()
        wait = ""
        if name == "FORCE_START":
            return True, ""
        if name == "NORMAL_START":
            prev = self.previous_command or ""
            if prev.startswith("PREPARE_PENALTY_"):
                return False, f"referee: NORMAL_START after {prev} (penalty)"
            if prev != f"PREPARE_KICKOFF_{theirs}":
                return True, ""
            wait = f"referee: NORMAL_START after {prev} (their kick-off, ball not in play yet)"
        elif name.startswith(("DIRECT_FREE_", "INDIRECT_FREE_", "PREPARE_KICKOFF_")):
            if name.endswith("_" + ours):
                return True, ""
            if name.startswith("PREPARE_KICKOFF_"):
                return False, f"referee: {name} (theirs)"
            wait = f"referee: {name} (theirs)"
        else:
            return False, f"referee: {name}"
        # their restart: not ours until the ball moved
        if not self._in_play and ball is not None:
            if self._restart_ball is None:
                self._restart_ball = ball
            elif math.hypot(*(ball - self._restart_ball)) > self.kick_moved:
                self._in_play = True
        return (True, "") if self._in_play else (False, wait)
