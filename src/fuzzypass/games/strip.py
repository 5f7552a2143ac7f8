"""The grade strip of a recorded game: the decision at a few sample times a second, from one pass.

:func:`strip_samples` runs the log once from the start, as ``fuzzypass replay`` does,
and takes the decision on the newest frame at or before each sample time (frames
planned in batches; a measured decider renews its physics at the frames a replay renews
it at, so each sample plans with the replay's estimate). :class:`Strip` computes it in
the background for the page: in a child process when the factory is a
:class:`~fuzzypass.games.spec.DeciderSpec` (plain data, so the minute of planning never
competes with a seek for the server's interpreter), else in a thread; the samples so
far and the fraction done can be read at any time.

Example:
    >>> import os, tempfile
    >>> from fuzzypass.games.spec import DeciderSpec
    >>> from fuzzypass.world.sources.ssl_game import write_game_log
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = write_game_log(os.path.join(d, "g.log"), 2.0, players=4, cameras=1, hz=10)
    ...     with LogFile(os.path.join(d, "g.log"), "g.log") as log:
    ...         samples = strip_samples(log, DeciderSpec(team="yellow"), 2.0)
    >>> [s.t for s in samples], all(s.possessor is not None for s in samples[1:])
    ([0.0, 0.5, 1.0, 1.5], True)
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import numpy as np

from fuzzypass.games.index import BLOCK, NS, LogFile
from fuzzypass.games.samples import Sample, sample_of, sample_times
from fuzzypass.games.spec import DeciderFactory, DeciderSpec

__all__ = ["Progress", "Strip", "strip_samples"]

Progress = Callable[[float, list[Sample]], None]
"""Told now and then of the fraction done and the samples so far."""

_NO_FRAME = {"plan": None, "possessor": None, "reason": "no frame yet"}


def strip_samples(
    log: LogFile,
    factory: DeciderFactory,
    samples_per_second: float = 4.0,
    *,
    progress: Progress | None = None,
    batch: int = 16,
    stop: threading.Event | None = None,
) -> list[Sample]:
    """The decision at ``samples_per_second`` sample times, from one pass over the log.

    Sample ``k`` (at ``k / samples_per_second`` s) is the decision on the newest frame at or
    before its time, with the world model run from the start of the log; there are at most
    :data:`~fuzzypass.games.samples.MAX_SAMPLES` (:func:`~fuzzypass.games.samples.sample_times`).

    Args:
        log: The log.
        factory: Makes the decider of the pass.
        samples_per_second: Samples per second of the log (0.1 to 60).
        progress: Called now and then with the fraction done and the samples so far.
        batch: Frames planned together.
        stop: Ends the pass early (at the next block of records) when set: the samples so far.

    Raises:
        ValueError: A rate out of range.
    """
    if not (0.1 <= samples_per_second <= 60.0):
        raise ValueError(f"samples_per_second: {samples_per_second} is not in [0.1, 60]")
    times = sample_times(log.duration, samples_per_second)  # bounded: MAX_SAMPLES
    count = int(times.size)
    at_ns = log.t_start_ns + np.round(times * NS).astype(np.int64)
    decider = factory()
    if log.tracker:
        decider.frame_streams = ("tracker",)
    samples: list[Sample] = []
    pending: list[tuple[int, Any]] = []  # (sample index, taken or None: as the previous sample)
    last_line: dict[str, Any] | None = None

    def flush() -> None:
        nonlocal last_line
        todo = [tk for _, tk in pending if tk is not None]
        lines = iter(decider.finish(todo)) if todo else iter(())
        for k, tk in pending:
            if tk is not None:
                last_line = next(lines)
            samples.append(sample_of(float(times[k]), last_line or _NO_FRAME))
        pending.clear()
        if progress is not None:
            progress(len(samples) / count, samples)

    snapshot = decider.world.snapshot
    measures = decider.estimator is not None
    k = 0
    for i, stream, payload, tn in log.records(0, int(log.index.t.size)):
        if i % BLOCK == 0 and stop is not None and stop.is_set():
            return samples
        while k < count and tn > at_ns[k]:
            pending.append((k, decider.take()))
            k += 1
            if len(pending) >= batch:
                flush()
        if decider.feed(stream, payload, tn):
            frame = snapshot()  # every frame counts for possession, as in a replay
            if measures:  # and the measured physics is renewed at the frames a replay renews it at
                decider.estimate(frame.timestamp)
    while k < count:
        pending.append((k, decider.take()))
        k += 1
    flush()
    return samples


class Strip:
    """A log's strip computed in the background: started once, read at any time, stopped on close."""

    def __init__(self) -> None:
        self.stop = threading.Event()
        """Set by :meth:`close`: the pass ends early."""
        self._samples: list[Sample] = []
        self._done = 0.0
        self._error: str | None = None
        self._thread: threading.Thread | None = None
        self._child: Any = None
        self._lock = threading.Lock()

    def start(self, log: LogFile, factory: DeciderFactory, samples_per_second: float = 4.0) -> None:
        """Start the pass over ``log`` (once; later calls do nothing).

        A :class:`~fuzzypass.games.spec.DeciderSpec` runs in a child process that reads the same
        file; any other factory runs in a thread.
        """
        with self._lock:
            if self._thread is not None:
                return

            def progress(done: float, samples: list[Sample]) -> None:
                with self._lock:
                    self._done, self._samples = done, list(samples)

            def run() -> None:
                try:
                    if isinstance(factory, DeciderSpec):
                        samples = self._in_child(log, factory, samples_per_second, progress)
                    else:
                        samples = strip_samples(
                            log, factory, samples_per_second, progress=progress, stop=self.stop
                        )
                    with self._lock:
                        self._samples = samples
                        self._done = 1.0 if not self.stop.is_set() else self._done
                except Exception as exc:  # a broken record: say so on the strip, keep the server
                    with self._lock:
                        self._error, self._done = str(exc), 1.0

            self._thread = threading.Thread(target=run, name="fuzzypass-strip", daemon=True)
            self._thread.start()

    def _in_child(
        self, log: LogFile, spec: DeciderSpec, samples_per_second: float, progress: Progress
    ) -> list[Sample]:
        """:func:`strip_samples` in a child process; progress comes over a pipe (this thread waits in I/O)."""
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        receive, send = ctx.Pipe(duplex=False)
        child = ctx.Process(
            target=_strip_child,
            args=(log.path, log.name, log.tracker, spec, samples_per_second, send),
            name="fuzzypass-strip",
            daemon=True,
        )
        child.start()
        send.close()
        self._child = child
        samples: list[Sample] = []
        try:
            while True:
                try:
                    kind, done, new = receive.recv()
                except EOFError:
                    if self.stop.is_set():
                        return samples
                    raise RuntimeError("the strip's process ended early") from None
                if kind == "error":
                    raise RuntimeError(str(new))
                samples.extend(new)
                progress(done, samples)
                if kind == "done":
                    return samples
        finally:
            receive.close()
            child.join(timeout=5)
            if child.is_alive():
                child.kill()

    def state(self) -> tuple[float, list[Sample], str | None]:
        """``(fraction done, samples so far, error or None)``."""
        with self._lock:
            return self._done, list(self._samples), self._error

    def close(self) -> None:
        """Stop the pass: the child process is killed, the thread waited for (5 s at most)."""
        self.stop.set()
        child = self._child
        if child is not None and child.is_alive():
            child.kill()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=5)


def _strip_child(
    path: str, name: str, tracker: bool, spec: DeciderSpec, samples_per_second: float, conn: Any
) -> None:
    """The strip's process: index the file again, run :func:`strip_samples`, send the samples as they come."""
    sent = 0
    try:
        with LogFile(path, name, tracker=tracker) as log:

            def progress(done: float, samples: list[Sample]) -> None:
                nonlocal sent
                conn.send(("part", done, samples[sent:]))
                sent = len(samples)

            samples = strip_samples(log, spec, samples_per_second, progress=progress)
            conn.send(("done", 1.0, samples[sent:]))
    except Exception as exc:  # said on the strip by the parent
        conn.send(("error", 1.0, str(exc)))
    finally:
        conn.close()
