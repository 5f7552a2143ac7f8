"""One viewer's walk through a recorded game: :class:`Follower`, whose choices hold as a replay's do.

A seek (:meth:`fuzzypass.games.GameLog.state_at`) rebuilds the world in a fresh
decider, so the held ``choice`` of its decision line (:mod:`fuzzypass.hysteresis`)
has no history: it is the plan's best. A :class:`Follower` keeps the decider of the
frame it showed last. Asked for a later frame no more than ``gap`` seconds on (a step,
or playing), it feeds that decider the records in between and plans *every* frame
among them, in frame order (batches of :data:`BATCH`), so the choice at the frame shown
is the one ``fuzzypass replay --hold`` writes there when the walk began where the
replay's hold last started again (the log's start, a stop, a new possessor); from any
other seek it is the same rule over the frames since that seek. Asked for an earlier
frame, the same one, or one more than ``gap`` on, it seeks: a fresh decider, the
choice fresh.

Each line says which (``"hold"``): ``{"fresh": true, "since": t}`` after a seek,
``{"fresh": false, "since": t}`` when the choice has the history of the frames from
``t`` (the seek the walk began at, s from the log's start) to this one.

A decider that measures the physics plans each stretch with the estimate a replay
used at its last frame (:meth:`fuzzypass.games.GameLog.seek` pins it), not its own
estimator's.

Example:
    >>> import os, tempfile
    >>> from fuzzypass.games import DeciderSpec, GameLog
    >>> from fuzzypass.world.sources.ssl_game import write_game_log
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = write_game_log(os.path.join(d, "g.log"), 3.0, players=4, cameras=1, hz=30)
    ...     with GameLog.open(os.path.join(d, "g.log")) as game:
    ...         walk = Follower(game, DeciderSpec(team="yellow"))
    ...         a, _ = walk.frame_at(1.0)
    ...         b, _ = walk.frame_at(game.step(a["t"], 1))
    ...         c, _ = walk.frame_at(0.5)
    >>> a["hold"], b["hold"], c["hold"]["fresh"]
    ({'fresh': True, 'since': 1.0}, {'fresh': False, 'since': 1.0}, True)
"""

from __future__ import annotations

import threading
import time
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzypass.games.index import NS

if TYPE_CHECKING:
    from fuzzypass.decisions import Decider
    from fuzzypass.games.log import GameLog
    from fuzzypass.games.spec import DeciderFactory
    from fuzzypass.world.live import LiveFrame

__all__ = ["BATCH", "GAP", "Follower"]

#: Seconds forward a walk goes on over (planning every frame between); farther is a seek.
GAP = 1.0
#: Frames planned together while a walk catches up (as ``replay`` batches).
BATCH = 16


class Follower:
    """The frames one viewer is shown, the decider kept from one to the next while they go forward.

    Args:
        log: The game.
        factory: Makes the decider of a seek (:meth:`fuzzypass.games.GameLog.seek`).
        gap: Seconds forward a walk goes on over; farther, or backwards, is a seek.
    """

    def __init__(self, log: GameLog, factory: DeciderFactory, gap: float = GAP) -> None:
        self.log = log
        self.factory = factory
        self.gap = gap
        self.lock = threading.Lock()  # one viewer's requests may overlap
        self._decider: Decider | None = None
        self._row = -1  # the record row of the frame shown last
        self._since = 0.0  # where the walk began, s from the log's start
        self._shown: tuple[dict[str, Any], LiveFrame] | None = None

    def frame_at(self, t: float) -> tuple[dict[str, Any], LiveFrame]:
        """The decision line (with ``"hold"``) and the world of the newest frame at or before ``t``.

        Raises:
            ValueError: ``t`` is not finite, or the log has no frame.
        """
        with self.lock:
            began = time.perf_counter()
            row = self._row_at(t)
            log = self.log
            if self._decider is not None and self._shown is not None and row == self._row:
                return self._shown
            span = (int(log.index.t_search[row]) - int(log.index.t_search[max(self._row, 0)])) / NS
            if self._decider is None or row < self._row or span > self.gap:
                line, frame, self._decider, self._row = log.seek(t, self.factory)
                self._since = line["t"]
                line["hold"] = {"fresh": True, "since": self._since}
            else:
                line, frame = self._walk(row)
                line["latency_ms"] = round((time.perf_counter() - began) * 1e3, 3)
                line["hold"] = {"fresh": False, "since": self._since}
            self._shown = line, frame
            return line, frame

    def _row_at(self, t: float) -> int:
        """The record row of the newest frame at or before ``t`` (the first frame before it)."""
        ix = self.log.index
        if ix.frames.size == 0:
            kind = "tracker" if self.log.tracker else "vision"
            raise ValueError(f"{self.log.name}: the log has no {kind} frames")
        at = self.log._ns(t)
        j = max(int(np.searchsorted(ix.t_search[ix.frames], at, side="right")) - 1, 0)
        return int(ix.frames[j])

    def _walk(self, row: int) -> tuple[dict[str, Any], LiveFrame]:
        """Feed the records after the last frame shown up to ``row``; plan every frame among them."""
        decider, log, ix = self._decider, self.log, self.log.index
        assert decider is not None and self._shown is not None
        if decider.estimator is not None:  # measured: the estimate a replay used at this frame
            log._pin_physics(decider, self.factory, row)
        lines: list[dict[str, Any]] = []
        taken: list[Any] = []
        frame = self._shown[1]
        for _, stream, payload, tn in log.records(self._row + 1, row + 1, times=ix.t):
            if decider.feed(stream, payload, tn):
                got = decider.take()
                if got is not None:
                    taken.append(got)
                    frame = got.frame
                if len(taken) >= BATCH:
                    lines += decider.finish(taken)
                    taken = []
        lines += decider.finish(taken)
        self._row = row
        line = lines[-1] if lines else dict(self._shown[0])
        line["t"] = round((int(ix.t_search[row]) - log.t_start_ns) / NS, 9)
        return line, frame
