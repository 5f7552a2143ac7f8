"""A recorded game for the page: :class:`GameLog`, a log indexed for seeking, with its grade strip.

:meth:`GameLog.open` takes a ``.log`` or a ``.log.gz`` (by its magic bytes: decompressed
once to a temporary file, deleted on :meth:`GameLog.close`) and indexes it
(:mod:`fuzzypass.games.index`). :meth:`GameLog.state_at` rebuilds the world at a time
from a fresh decider: the last geometry and the last referee record before a short
window, then the records of the last :data:`WARMUP` seconds up to the newest frame at
that time; its decision is the one ``fuzzypass replay`` writes for that frame (the same
world model, the same planner). Deterministic, and cheap: a seek reads and decodes about
a quarter of a second of the log. The strip (:mod:`fuzzypass.games.strip`) runs in the
background once started.

A decider that measures the physics (``DeciderSpec(physics="measured")``) cannot learn
it from a quarter of a second: its seeks plan with the estimate a replay would be using
at that frame, from the log's :class:`~fuzzypass.games.physics_timeline.PhysicsTimeline`
(one pass over the log, in the background: :meth:`GameLog.start_physics`, or at the
first such seek), and their decision lines carry its ``physics`` object.
"""

from __future__ import annotations

import contextlib
import math
import os
import time
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzypass.games.index import NS, LogFile, gunzip, is_gzip
from fuzzypass.games.physics_timeline import PhysicsTimeline, pin_estimate
from fuzzypass.games.samples import Sample
from fuzzypass.games.spec import DeciderFactory, DeciderSpec
from fuzzypass.games.strip import Progress, Strip, strip_samples
from fuzzypass.util import FloatArray

if TYPE_CHECKING:
    from fuzzypass.decisions import Decider
    from fuzzypass.world.live import LiveFrame

__all__ = ["PHYSICS_WAIT", "WARMUP", "GameLog"]

#: Seconds of records fed before the frame a seek shows (cameras, ball and possession settle in it).
WARMUP = 0.25
#: Seconds a measured seek ahead of the physics timeline's pass waits for it (then: what is known so far).
PHYSICS_WAIT = 0.5


class GameLog(LogFile):
    """A recorded game, indexed for seeking (open with :meth:`open`; a context manager).

    Attributes:
        name: What the page calls the log (its file name).
        path: The uncompressed file read by offset.
        t_start_ns: The first record's time, ns.
        duration: Seconds from the first record to the last.
        frames: How many records of the frame stream (vision, or tracker) the log holds.
        stages: ``[{"t", "stage"}]``: where the referee's stage changes (``t`` in s from the start).
        commands: ``[{"t", "command"}]``: every new referee command.
        truncated: ``None``, or where a cut file ends (the log is used up to there).

    Example:
        >>> import os, tempfile
        >>> from fuzzypass.world.sources.ssl_log import LogWriter, MSG_VISION_2014
        >>> with tempfile.TemporaryDirectory() as d:
        ...     p = os.path.join(d, "g.log.gz")
        ...     with LogWriter(p) as w:
        ...         w.write(1_000_000_000, MSG_VISION_2014, bytes([0x0A, 0x02, 0x08, 0x01]))
        ...         w.write(3_500_000_000, MSG_VISION_2014, bytes([0x0A, 0x02, 0x08, 0x02]))
        ...     with GameLog.open(p) as g:
        ...         (g.name, g.duration, g.frames, os.path.exists(g.path))
        ('g.log.gz', 2.5, 2, True)
    """

    def __init__(
        self,
        path: str,
        name: str,
        *,
        tracker: bool = False,
        delete: bool = False,
        damaged_ok: bool = False,
        note: str | None = None,
    ) -> None:
        self._delete = delete
        self._strip = Strip()
        self._physics: dict[tuple[str, str | None], PhysicsTimeline] = {}  # by the spec's team and field
        try:
            super().__init__(path, name, tracker=tracker, damaged_ok=damaged_ok, note=note)
        except BaseException:
            self._delete_file()
            raise

    @classmethod
    def open(
        cls,
        path: str | os.PathLike[str],
        name: str | None = None,
        *,
        tracker: bool = False,
        delete: bool = False,
        damaged_ok: bool = False,
    ) -> GameLog:
        """Open and index a log (``.gz`` decompressed once to a temporary file).

        Args:
            path: The log file.
            name: What to call it (its base name when ``None``).
            tracker: Frames are the log's tracker records (vision then gives the geometry only).
            delete: Delete ``path`` itself on :meth:`close` (an uploaded temporary file).
            damaged_ok: A log damaged after its header (a bad record, a broken gzip stream) is used
                up to the damage, said in :attr:`truncated`, instead of refused.

        Raises:
            LogFormatError: A file that is not a log (``"byte <n>: ..."``).
            OSError: When it cannot be read.
        """
        path = os.fspath(path)
        name = os.path.basename(path) if name is None else name
        if not is_gzip(path):
            return cls(path, name, tracker=tracker, delete=delete, damaged_ok=damaged_ok)
        plain, note = gunzip(path, damaged_ok)
        if delete:
            os.unlink(path)
        try:
            return cls(plain, name, tracker=tracker, delete=True, damaged_ok=damaged_ok, note=note)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(plain)
            raise

    # -- time --------------------------------------------------------------------------

    def frame_times(self) -> FloatArray:
        """The times of the world frames, s from the start, ascending (a frame: all cameras of one number)."""
        out: FloatArray = (self.index.ticks - self.t_start_ns) / NS
        return out

    def step(self, t: float, step: int) -> float:
        """The time of the world frame ``step`` frames from the one shown at ``t`` (clamped to the log)."""
        ticks = self.index.ticks
        if ticks.size == 0:
            return 0.0
        at = self._ns(t)
        i = int(np.searchsorted(ticks, at, side="right")) - 1
        j = min(max(i + step, 0), ticks.size - 1)
        return float((ticks[j] - self.t_start_ns) / NS)

    def _ns(self, t: float) -> int:
        if not math.isfinite(t):
            raise ValueError(f"t: {t} is not a finite number")
        return self.t_start_ns + round(t * NS)

    def referee_at(self, t: float) -> tuple[str | None, str | None]:
        """The referee's ``(stage, command)`` names at ``t`` (``None`` before the first referee record)."""
        at = self._ns(t) - self.t_start_ns
        stage = next((s["stage"] for s in reversed(self.stages) if s["t"] * NS <= at), None)
        command = next((c["command"] for c in reversed(self.commands) if c["t"] * NS <= at), None)
        return stage, command

    # -- seeking -----------------------------------------------------------------------

    def state_at(self, t: float, factory: DeciderFactory) -> tuple[dict[str, Any], LiveFrame]:
        """The decision and the world at ``t`` s from the start (the newest frame at or before it).

        Args:
            t: Seconds from the log's start (before the first frame: the first frame).
            factory: Makes the fresh decider the world is rebuilt in.

        Returns:
            ``(decision line, LiveFrame)``; the line's ``latency_ms`` is the seek's own time.

        Raises:
            ValueError: ``t`` is not finite, or the log has no frame.

        Example:
            >>> import os, tempfile
            >>> from fuzzypass.decisions import Decider
            >>> from fuzzypass.world.live import WorldModel
            >>> from fuzzypass.world.sources.ssl_game import write_game_log
            >>> with tempfile.TemporaryDirectory() as d:
            ...     _ = write_game_log(os.path.join(d, "g.log"), 3.0, players=4, cameras=2, hz=30)
            ...     with GameLog.open(os.path.join(d, "g.log")) as game:
            ...         line, world = game.state_at(2.0, lambda: Decider(WorldModel(team="yellow")))
            ...         nxt = game.step(line["t"], 1)
            >>> line["frame"], world.possessor == line["possessor"] is not None, round(nxt - line["t"], 4)
            (59, True, 0.0333)
        """
        line, frame, _, _ = self.seek(t, factory)
        return line, frame

    def seek(self, t: float, factory: DeciderFactory) -> tuple[dict[str, Any], LiveFrame, Decider, int]:
        """:meth:`state_at`, with the fresh decider it rebuilt the world in and the frame's record row.

        A viewer that steps on from this frame feeds that decider the records after the row
        (:class:`fuzzypass.games.follow.Follower`), so its choices hold as a replay's do.

        Raises:
            ValueError: ``t`` is not finite, or the log has no frame.
        """
        began = time.perf_counter()
        ix = self.index
        if ix.frames.size == 0:
            raise ValueError(f"{self.name}: the log has no {'tracker' if self.tracker else 'vision'} frames")
        at = self._ns(t)
        j = max(int(np.searchsorted(ix.t_search[ix.frames], at, side="right")) - 1, 0)
        last = int(ix.frames[j])
        first = int(np.searchsorted(ix.t_search, ix.t_search[last] - round(WARMUP * NS), side="left"))
        first = min(first, last)
        decider = factory()
        if self.tracker:
            decider.frame_streams = ("tracker",)
        learning = None if decider.estimator is None else self._pin_physics(decider, factory, last)
        # the state before the window: the last geometry and the last referee record
        before: list[int] = []
        g = int(np.searchsorted(ix.geometry, first)) - 1
        if g >= 0:
            before.append(int(ix.geometry[g]))
        r = int(np.searchsorted(ix.referee, first)) - 1
        if r >= 0:
            before.append(int(ix.referee[r]))
        for i in sorted(before):
            for _, stream, payload, tn in self.records(i, i + 1, times=ix.t):
                decider.feed(stream, payload, tn)
        snapshot = decider.world.snapshot
        for _, stream, payload, tn in self.records(first, last + 1, times=ix.t):
            if decider.feed(stream, payload, tn):
                snapshot()  # every frame counts for possession, as in a replay
        taken = decider.take()
        if taken is None:  # every frame of the window was refused (stale or broken packets)
            raise ValueError(f"t: no usable frame in the {WARMUP} s before {t:g} s")
        line = decider.finish([taken])[0]
        if learning is not None:
            line["physics"]["learning"] = learning
        line["latency_ms"] = round((time.perf_counter() - began) * 1e3, 3)
        line["t"] = round((int(ix.t_search[last]) - self.t_start_ns) / NS, 9)
        return line, taken.frame, decider, last

    # -- the measured physics ----------------------------------------------------------

    def start_physics(self, spec: DeciderSpec, *, background: bool = True) -> PhysicsTimeline:
        """Start learning the log's physics for a measured ``spec`` (once per team and field): its timeline.

        The pass runs in a child process (:meth:`~fuzzypass.games.physics_timeline.PhysicsTimeline.start`),
        or here and now without ``background``; a measured seek starts it too, when it was not started.

        Raises:
            ValueError: A spec that does not measure.
        """
        key = (spec.team, spec.preset)
        timeline = self._physics.get(key)
        if timeline is None:
            if not spec.measures:
                raise ValueError(f"the physics timeline needs physics='measured', not {spec.physics!r}")
            if background:
                timeline = PhysicsTimeline()
                timeline.start(self, spec)
            else:
                timeline = PhysicsTimeline.build(self, spec)
            self._physics[key] = timeline
        return timeline

    def physics_state(self) -> dict[str, Any] | None:
        """The measured physics' pass: ``{"done", "estimates", "seconds", "error"}`` (``None``: none runs)."""
        if not self._physics:
            return None
        return next(iter(self._physics.values())).state()

    def _pin_physics(self, decider: Decider, factory: DeciderFactory, row: int) -> dict[str, Any] | None:
        """Make a measured seek plan with the timeline's estimate at ``row``: ``None``, or what is not known.

        Raises:
            ValueError: The factory is not a :class:`~fuzzypass.games.spec.DeciderSpec` (the pass needs one).
        """
        if not isinstance(factory, DeciderSpec):
            raise ValueError("measured physics on a log needs a DeciderSpec (its pass makes deciders)")
        timeline = self.start_physics(factory)
        estimate, whole = timeline.at(row, PHYSICS_WAIT)
        if estimate is not None:
            pin_estimate(decider, estimate)
        if whole:
            return None
        ix, read = self.index, timeline.read
        note: dict[str, Any] = {
            "read": round((int(ix.t_search[read - 1]) - self.t_start_ns) / NS, 3) if read else 0.0,
            "duration": self.duration,
        }
        if timeline.error is not None:
            note["error"] = timeline.error
        return note

    # -- the strip ---------------------------------------------------------------------

    def strip(
        self,
        factory: DeciderFactory,
        samples_per_second: float = 4.0,
        *,
        progress: Progress | None = None,
        batch: int = 16,
    ) -> list[Sample]:
        """The decision at ``samples_per_second`` sample times, from one pass over the log.

        See :func:`fuzzypass.games.strip.strip_samples` (closing the log ends the pass early).
        """
        return strip_samples(
            self, factory, samples_per_second, progress=progress, batch=batch, stop=self._strip.stop
        )

    def start_strip(self, factory: DeciderFactory, samples_per_second: float = 4.0) -> None:
        """Compute the strip in the background (once; see :meth:`strip_state`).

        A :class:`~fuzzypass.games.spec.DeciderSpec` runs in a child process that reads the same
        file, so the strip's minute of planning never competes with a seek for this interpreter;
        any other factory runs in a thread.
        """
        self._strip.start(self, factory, samples_per_second)

    def strip_state(self) -> tuple[float, list[Sample], str | None]:
        """``(fraction done, samples so far, error or None)`` of the background strip."""
        return self._strip.state()

    def _delete_file(self) -> None:
        if self._delete:
            with contextlib.suppress(OSError):
                os.unlink(self.path)
            self._delete = False

    def close(self) -> None:
        """Stop the strip and the physics' pass, close the file and delete a temporary one."""
        self._strip.close()
        for timeline in self._physics.values():
            timeline.close()
        super().close()
        self._delete_file()

    def __enter__(self) -> GameLog:
        return self
