"""What a measured decider plans with at every moment of a log: :class:`PhysicsTimeline`.

A decider made with ``physics="measured"`` (:mod:`fuzzypass.decisions`) learns the
physics from every camera frame it has seen and renews its estimate once every
:data:`~fuzzypass.decisions.ESTIMATE_EVERY` s of stream time, at a world frame. A seek
(:meth:`fuzzypass.games.GameLog.state_at`) rebuilds the world from a quarter of a second
of the log, which is too little to learn from; so, once per log, :func:`timeline_pass`
runs the log from the start through such a decider, as ``fuzzypass replay --physics
measured`` does, and notes each estimate where the decider renewed it: the row of the
record whose frame renewed it (:attr:`PhysicsTimeline.rows`, numpy) and the estimate.
The physics of the frame at a row is then the last estimate at or before that row, the
very estimate the replay planned that frame with, looked up with one ``searchsorted``,
the same whichever way the page seeks.

The pass decodes every record once and plans nothing: on a 10-minute 11 v 11 game of 4
cameras at 60 Hz (144,000 camera frames, 600 estimates) 20 s in-process on a quiet
machine of two cores (about 17 s of it decoding and the world model, 9 s the estimates,
timed apart), up to 40 s when the machine was busy, and 28 to 62 s in its child process
beside a server that seeks. :meth:`PhysicsTimeline.start` runs it in a child process,
so it never holds the server's interpreter while a seek waits; the estimates come in as
the pass reads, so a seek behind the pass is answered at once and one ahead of it waits
a little (:meth:`PhysicsTimeline.at`) and is then answered with what was learned so far,
saying so.

Example:
    >>> import os, tempfile
    >>> from fuzzypass.games.index import LogFile
    >>> from fuzzypass.games.spec import DeciderSpec
    >>> from fuzzypass.world.sources.ssl_game import write_game_log
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = write_game_log(os.path.join(d, "g.log"), 3.0, players=4, cameras=2, hz=30)
    ...     with LogFile(os.path.join(d, "g.log"), "g.log") as log:
    ...         tl = PhysicsTimeline.build(log, DeciderSpec(team="yellow", physics="measured"))
    ...         est, whole = tl.at(int(log.index.frames[-1]))
    >>> len(tl), tl.times.round(2).tolist(), est.source, whole
    (3, [0.0, 1.0, 2.0], 'default', True)
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from fuzzypass.games.index import NS, LogFile
from fuzzypass.games.spec import DeciderSpec
from fuzzypass.util import FloatArray, IndexArray
from fuzzypass.world.live import WorldModel

if TYPE_CHECKING:
    from fuzzypass.decisions import Decider
    from fuzzypass.estimation import PhysicsEstimate, PhysicsEstimator
    from fuzzypass.world.sources.ssl_frames import TrackedFrame, VisionFrame

__all__ = ["PROGRESS_EVERY", "PhysicsTimeline", "pin_estimate", "timeline_pass"]

#: Records read between two reports of the pass (about 4 s of an 11 v 11 game at 60 Hz).
PROGRESS_EVERY = 1024

Report = Callable[[int, list[int], list["PhysicsEstimate"]], None]
"""Told, now and then, how many records were read and the estimates renewed since the last report."""


class _Clocked(WorldModel):
    """A world model that keeps the time of the newest frame it took (its snapshot's ``timestamp``)."""

    t_frame = float("nan")

    def on_vision(self, frame: VisionFrame, t_recv: float) -> bool:
        taken = super().on_vision(frame, t_recv)
        if taken:
            self.t_frame = float(frame.t_capture)
        return taken

    def on_tracker(self, frame: TrackedFrame, t_recv: float) -> bool:
        taken = super().on_tracker(frame, t_recv)
        if taken:
            self.t_frame = float(frame.timestamp)
        return taken


def timeline_pass(
    log: LogFile, spec: DeciderSpec, *, report: Report | None = None, stop: threading.Event | None = None
) -> tuple[list[int], list[PhysicsEstimate]]:
    """Run the log through a measured decider of ``spec``: the rows where it renewed its estimate, and them.

    Every record is fed (as ``replay`` feeds them, at the log's times) and every world frame asks
    the decider for its estimate at the frame's time (what a replay's frame does before it is
    planned); nothing is planned.

    Args:
        log: The log.
        spec: The decider's settings (``physics="measured"``).
        report: Called every :data:`PROGRESS_EVERY` records and at the end (see :data:`Report`).
        stop: Ends the pass early (at the next report) when set.

    Raises:
        ValueError: A spec that does not measure.
    """
    if not spec.measures:
        raise ValueError(f"the physics timeline needs physics='measured', not {spec.physics!r}")
    decider = spec.decider(_Clocked)
    world = cast(_Clocked, decider.world)
    if log.tracker:
        decider.frame_streams = ("tracker",)
    rows: list[int] = []
    estimates: list[PhysicsEstimate] = []
    sent = 0
    last: PhysicsEstimate | None = None
    n = int(log.index.t.size)
    for i, stream, payload, tn in log.records(0, n, times=log.index.t):
        if i % PROGRESS_EVERY == 0 and i:
            if report is not None:
                report(i, rows[sent:], estimates[sent:])
                sent = len(rows)
            if stop is not None and stop.is_set():
                return rows, estimates
        if decider.feed(stream, payload, tn):
            decider.discard()
            est = decider.estimate(world.t_frame)
            if est is not last and est is not None:
                rows.append(i)
                estimates.append(est)
                last = est
    if report is not None:
        report(n, rows[sent:], estimates[sent:])
    return rows, estimates


class _Known:
    """Stands in for a decider's estimator: its estimate is one learned elsewhere (the timeline's)."""

    def __init__(self, estimate: PhysicsEstimate) -> None:
        self._estimate = estimate

    def estimate(self, newest: bool = True) -> PhysicsEstimate:
        return self._estimate


def pin_estimate(decider: Decider, estimate: PhysicsEstimate) -> None:
    """Make a fresh measured decider plan with ``estimate`` (its range and its ``physics`` line).

    The decider asks its estimator for an estimate only (:meth:`~fuzzypass.decisions.Decider.estimate`),
    so the estimate is handed to it in the estimator's place: it builds the range from it and
    writes the decision line's ``physics`` object exactly as a replay's decider does.
    """
    decider.estimator = cast("PhysicsEstimator", _Known(estimate))


class PhysicsTimeline:
    """The estimates a measured decider made over a log, by the row of the frame that renewed each.

    Filled by :meth:`build` (here, at once) or :meth:`start` (a child process, as it reads).

    Attributes:
        rows: Where each estimate took effect: the row of the record whose world frame renewed it ``(k,)``.
        times: Those records' times, s from the log's start ``(k,)``.
        estimates: The :class:`~fuzzypass.estimation.PhysicsEstimate` of each.
    """

    def __init__(self) -> None:
        self.rows: IndexArray = np.zeros(0, dtype=np.intp)
        self.times: FloatArray = np.zeros(0)
        self.estimates: list[PhysicsEstimate] = []
        self.read = 0  # records read by the pass
        self.total = 0  # records of the log
        self.done = False
        self.error: str | None = None
        self.seconds: float | None = None  # how long the whole pass took
        self._changed = threading.Condition()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._child: Any = None
        self._log: LogFile | None = None

    def __len__(self) -> int:
        return len(self.estimates)

    @classmethod
    def build(cls, log: LogFile, spec: DeciderSpec) -> PhysicsTimeline:
        """The whole timeline of ``log``, made here and now (:func:`timeline_pass`)."""
        tl = cls()
        tl._log, tl.total = log, int(log.index.t.size)
        began = time.perf_counter()
        timeline_pass(log, spec, report=tl._add)
        tl._finish(None, time.perf_counter() - began)
        return tl

    def _add(self, read: int, rows: list[int], estimates: list[PhysicsEstimate]) -> None:
        """Take a report of the pass (see :data:`Report`)."""
        log = self._log
        with self._changed:
            if rows and log is not None:
                new = np.asarray(rows, dtype=np.intp)
                self.rows = np.concatenate([self.rows, new])
                self.times = np.concatenate([self.times, (log.index.t[new] - log.t_start_ns) / NS])
                self.estimates = self.estimates + list(estimates)
            self.read = max(self.read, read)
            self._changed.notify_all()

    def _finish(self, error: str | None, seconds: float | None) -> None:
        with self._changed:
            self.error, self.seconds = error, seconds
            self.done = True
            self._changed.notify_all()

    def started(self) -> bool:
        """Whether :meth:`build` or :meth:`start` filled (or is filling) it."""
        return self._log is not None

    def start(self, log: LogFile, spec: DeciderSpec) -> None:
        """Run :func:`timeline_pass` in a child process reading the same file (once; then it does nothing)."""
        with self._changed:
            if self._log is not None:
                return
            self._log, self.total = log, int(log.index.t.size)
        self._thread = threading.Thread(
            target=self._run, args=(log, spec), name="fuzzypass-physics", daemon=True
        )
        self._thread.start()

    def _run(self, log: LogFile, spec: DeciderSpec) -> None:
        """The parent's side: start the child, take its reports off the pipe, note the end."""
        import multiprocessing

        began = time.perf_counter()
        ctx = multiprocessing.get_context("spawn")
        receive, send = ctx.Pipe(duplex=False)
        error: str | None = None
        try:
            child = ctx.Process(
                target=_timeline_child,
                args=(log.path, log.name, log.tracker, log.truncated is not None, spec, send),
                name="fuzzypass-physics",
                daemon=True,
            )
            child.start()
            send.close()
            self._child = child
            error = self._receive(receive)
        except Exception as exc:  # the child could not start: say so, keep the server
            error = f"the physics timeline could not start: {exc}"
        finally:
            receive.close()
            child = self._child
            if child is not None:
                child.join(timeout=5)
                if child.is_alive():
                    child.kill()
        self._finish(error, None if error else time.perf_counter() - began)

    def _receive(self, receive: Any) -> str | None:
        """The child's reports until its last; ``None``, or what went wrong."""
        while True:
            try:
                kind, read, rows, estimates = receive.recv()
            except EOFError:
                return None if self._stop.is_set() else "the physics timeline's process ended early"
            if kind == "error":
                return str(rows)
            self._add(read, rows, estimates)
            if kind == "done":
                return None

    def at(self, row: int, wait: float = 0.0) -> tuple[PhysicsEstimate | None, bool]:
        """The estimate of the frame at record ``row``, and whether the pass has read that far.

        A frame the pass has not reached yet waits up to ``wait`` s for it; then it gets the
        newest estimate so far (``None`` before the first), with ``False``.
        """
        deadline = time.monotonic() + max(wait, 0.0)
        with self._changed:
            while not (self.done or self.read > row):
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                self._changed.wait(left)
            whole = (self.done and self.error is None) or self.read > row
            if not self.estimates:
                return None, whole
            j = int(np.searchsorted(self.rows, row, side="right")) - 1
            return self.estimates[max(j, 0)], whole

    def state(self) -> dict[str, Any]:
        """``{"done": the share of records read (1: finished), "estimates": k, "seconds", "error"}``."""
        with self._changed:
            done = 1.0 if self.done else min(self.read / self.total if self.total else 0.0, 0.9999)
            return {
                "done": round(done, 4),
                "estimates": len(self.estimates),
                "seconds": self.seconds,
                "error": self.error,
            }

    def close(self) -> None:
        """Stop the pass: the child is killed, the thread waited for (5 s at most)."""
        self._stop.set()
        child = self._child
        if child is not None and child.is_alive():
            child.kill()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=5)


def _timeline_child(
    path: str, name: str, tracker: bool, damaged_ok: bool, spec: DeciderSpec, conn: Any
) -> None:
    """The timeline's process: index the file again (up to its damage, as the parent did), run the pass."""
    try:
        with LogFile(path, name, tracker=tracker, damaged_ok=damaged_ok) as log:
            total = int(log.index.t.size)

            def report(read: int, rows: list[int], estimates: list[PhysicsEstimate]) -> None:
                conn.send(("done" if read >= total else "part", read, rows, estimates))

            timeline_pass(log, spec, report=report)
    except Exception as exc:  # said by the parent
        conn.send(("error", 0, str(exc), []))
    finally:
        conn.close()
