"""Recorded games for the page: an index of a log, the world at any time, the grade strip and the moments.

:class:`GameLog` opens a league log (``.log``, or ``.log.gz`` by its magic
bytes: decompressed once to a temporary file, deleted on :meth:`GameLog.close`)
and indexes it in one sequential pass: numpy arrays of the time, payload offset,
size and type of every vision, tracker and referee record, which vision records
carry geometry, and the referee's timeline (stages and commands). The file is
never held in memory: records are read by offset (``os.pread``).

:meth:`GameLog.state_at` rebuilds the world at a time ``t`` (seconds from the
first record) from a fresh :class:`~fuzzypass.decisions.Decider`: the last
geometry and the last referee record before a short window, then the records of
the last :data:`WARMUP` seconds up to the newest frame at ``t``; its decision is
the one ``fuzzypass replay`` writes for that frame (the same world model, the
same planner). Deterministic, and cheap: a seek reads and decodes about a
quarter of a second of the log.

:meth:`GameLog.strip` runs the log once from the start (as ``replay`` does) and
takes the decision at a few sample times per second: the best grade and the
possessor; :func:`moments` picks the best local maxima of it, at least a few
seconds apart. :func:`frame_json` is the frame JSON the page draws, shared with
the live feed (:mod:`fuzzypass.web.live_feed`).

Needs the ``ssl`` extra (the decoder) for :meth:`GameLog.state_at` and
:meth:`GameLog.strip`; the index itself decodes only referee records.
"""

from __future__ import annotations

import contextlib
import gzip
import json
import math
import os
import tempfile
import threading
import time
import zlib
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzypass.util import FloatArray, IndexArray, IntArray, json_default
from fuzzypass.world.sources.ssl_log import (
    MSG_REFEREE,
    MSG_TRACKER_2020,
    MSG_VISION_2014,
    LogFormatError,
    LogReader,
)
from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE

__all__ = ["WARMUP", "GameLog", "Sample", "dumps", "frame_json", "moments", "possession"]

#: Seconds of records fed before the frame a seek shows (cameras, ball and possession settle in it).
WARMUP = 0.25

_GZIP_MAGIC = b"\x1f\x8b"
_CHUNK = 1 << 20
_NS = 1_000_000_000

DeciderFactory = Callable[[], Any]


@dataclass(frozen=True)
class DeciderSpec:
    """A :data:`DeciderFactory` that can be sent to another process: the settings of a decider.

    Calling it makes a fresh :class:`~fuzzypass.decisions.Decider` with a new
    :class:`~fuzzypass.world.live.WorldModel`. The grade strip is computed in a child
    process from such a spec, so that it never holds the server's interpreter while a
    seek waits.

    Example:
        >>> spec = DeciderSpec(team="blue")
        >>> d = spec()
        >>> d.world.team, d.dynamic, d.physics.name
        ('blue', True, 'paper')
    """

    team: str = "yellow"
    side: str = "auto"
    preset: str | None = None
    system: Any = None
    model: Any = None
    physics: Any = None
    dynamic: bool = True

    def __call__(self) -> Any:
        from fuzzypass.decisions import Decider
        from fuzzypass.world.live import WorldModel

        extra: dict[str, Any] = {} if self.preset is None else {"preset": self.preset}
        world = WorldModel(team=self.team, side=self.side, **extra)  # type: ignore[arg-type]
        return Decider(world, self.system, dynamic=self.dynamic, physics=self.physics, model=self.model)


"""Makes a fresh :class:`~fuzzypass.decisions.Decider` (its own world model) for one seek or pass."""


def _varint(data: bytes, i: int) -> tuple[int, int]:
    """A protobuf varint at ``data[i]``: ``(value, next index)``; ``(-1, -1)`` when cut short."""
    value = shift = 0
    n = len(data)
    while i < n:
        b = data[i]
        i += 1
        value |= (b & 0x7F) << shift
        if b < 0x80:
            return value, i
        shift += 7
        if shift > 63:
            break
    return -1, -1


def _fields(data: bytes, stop: int) -> dict[int, tuple[int, int, int]]:
    """The top-level fields of a protobuf message up to field ``stop``: ``{number: (wire, start, value)}``.

    For a length-delimited field ``start`` is where its bytes begin and ``value`` their length;
    for a varint, ``value`` is the number. Bad bytes end the walk (the decoder judges them later).

    Example:
        >>> _fields(bytes([0x08, 0x05, 0x12, 0x01, 0xFF]), 9)
        {1: (0, 2, 5), 2: (2, 4, 1)}
    """
    out: dict[int, tuple[int, int, int]] = {}
    i, n = 0, len(data)
    while i < n:
        tag, i = _varint(data, i)
        if tag < 0:
            break
        number, wire = tag >> 3, tag & 7
        if number > stop:
            break
        if wire == 0:
            value, i = _varint(data, i)
            if value < 0:
                break
            out[number] = (0, i, value)
        elif wire == 2:
            size, i = _varint(data, i)
            if size < 0 or i + size > n:
                break
            out[number] = (2, i, size)
            i += size
        elif wire == 1:
            out[number] = (1, i, 8)
            i += 8
        elif wire == 5:
            out[number] = (5, i, 4)
            i += 4
        else:
            break
    return out


def _vision_facts(payload: bytes) -> tuple[bool, int]:
    """Whether a vision wrapper carries geometry, and its detection's frame number.

    The number is ``-2`` without a detection (a geometry packet) and ``-1`` for a detection without one.

    Example:
        >>> _vision_facts(bytes([0x0A, 0x02, 0x08, 0x07, 0x12, 0x00])), _vision_facts(bytes([0x12, 0x00]))
        ((True, 7), (True, -2))
    """
    top = _fields(payload, 2)
    geometry = 2 in top and top[2][0] == 2
    det = top.get(1)
    if det is None or det[0] != 2:
        return geometry, -2
    inner = _fields(payload[det[1] : det[1] + det[2]], 1)
    number = inner.get(1)
    return geometry, number[2] if number is not None and number[0] == 0 else -1


@dataclass(frozen=True)
class Sample:
    """The decision at one sample time of the strip.

    Attributes:
        t: Seconds from the log's start.
        grade: The best pass's grade, or ``None`` (no plan).
        possessor: Our robot with the ball, or ``None``.
        receiver: The best pass's receiver, or ``None``.
        pass_point: The best pass's point ``[x, y]`` (our frame), or ``None``.
        ours: ``True`` when we have the ball, ``False`` when an opponent has it, ``None`` otherwise.
    """

    t: float
    grade: float | None
    possessor: int | None
    receiver: int | None = None
    pass_point: list[float] | None = None
    ours: bool | None = None

    def to_dict(self) -> dict[str, Any]:
        """The strip's JSON sample: ``{"t", "grade", "possessor"}``."""
        return {"t": self.t, "grade": self.grade, "possessor": self.possessor}


def _sample(t: float, line: dict[str, Any]) -> Sample:
    plan = line.get("plan")
    best = plan.get("best") if isinstance(plan, dict) else None
    reason = line.get("reason") or ""
    ours = True if line.get("possessor") is not None else (False if reason.startswith("opponent") else None)
    if not isinstance(best, dict):
        return Sample(round(t, 6), None, line.get("possessor"), ours=ours)
    grade = best.get("grade")
    return Sample(
        round(t, 6),
        None if grade is None else float(grade),
        line.get("possessor"),
        best.get("receiver"),
        [float(v) for v in best["pass_point"]] if best.get("pass_point") is not None else None,
        ours,
    )


@dataclass
class _Strip:
    samples: list[Sample] = field(default_factory=list)
    done: float = 0.0
    error: str | None = None
    thread: threading.Thread | None = None


class GameLog:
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
        self.path = path
        self.name = name
        self.tracker = tracker
        self._delete = delete
        self._damaged_ok = damaged_ok
        self._note = note
        self._fd: int | None = os.open(path, os.O_RDONLY)
        self._strip = _Strip()
        self._strip_lock = threading.Lock()
        self._stop = threading.Event()
        try:
            self._index()
        except BaseException:
            self.close()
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
        with open(path, "rb") as fh:
            gz = fh.read(2) == _GZIP_MAGIC
        if not gz:
            return cls(path, name, tracker=tracker, delete=delete, damaged_ok=damaged_ok)
        plain, note = _gunzip(path, damaged_ok)
        if delete:
            os.unlink(path)
        try:
            return cls(plain, name, tracker=tracker, delete=True, damaged_ok=damaged_ok, note=note)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(plain)
            raise

    # -- the index ---------------------------------------------------------------------

    def _index(self) -> None:
        from array import array

        t_ns, offset, size, kind, frame_no = array("q"), array("q"), array("q"), array("b"), array("q")
        geometry: list[int] = []
        referee: list[tuple[int, int, int, int]] = []  # t_ns, stage, command, counter
        decode = _referee_decoder()
        reader = LogReader(self.path)
        with reader:
            for rec in self._records_until_damage(reader):
                if rec.kind not in STREAM_OF_LOG_TYPE:
                    continue
                number = -1
                if rec.kind == MSG_VISION_2014:
                    has_geometry, number = _vision_facts(rec.payload)
                    if has_geometry:
                        geometry.append(len(t_ns))
                elif rec.kind == MSG_REFEREE and decode is not None:
                    state = decode(rec.payload)
                    if state is not None:
                        referee.append((rec.t_ns, *state))
                t_ns.append(rec.t_ns)
                offset.append(rec.offset + 16)
                size.append(len(rec.payload))
                kind.append(rec.kind)
                frame_no.append(number)
        self.truncated = self._note or reader.truncated
        self._t = np.frombuffer(t_ns, dtype=np.int64).copy()
        self._t_search = np.maximum.accumulate(self._t) if self._t.size else self._t
        self._offset = np.frombuffer(offset, dtype=np.int64).copy()
        self._size = np.frombuffer(size, dtype=np.int64).copy()
        self._kind = np.frombuffer(kind, dtype=np.int8).copy()
        self._geometry: IndexArray = np.asarray(geometry, dtype=np.intp)
        self._referee_pos: IndexArray = np.flatnonzero(self._kind == MSG_REFEREE)
        frame_kind = MSG_TRACKER_2020 if self.tracker else MSG_VISION_2014
        all_numbers = np.frombuffer(frame_no, dtype=np.int64)
        self._frames: IndexArray = np.flatnonzero((self._kind == frame_kind) & (all_numbers != -2))
        self.t_start_ns = int(self._t[0]) if self._t.size else 0
        self.duration = round((int(self._t_search[-1]) - self.t_start_ns) / _NS, 9) if self._t.size else 0.0
        self.frames = int(self._frames.size)
        numbers = all_numbers[self._frames]
        # A world frame is a run of camera packets with one frame number; its time is its last packet's.
        ends = np.ones(self._frames.size, dtype=bool)
        if self.tracker is False and numbers.size > 1:
            ends[:-1] = (numbers[1:] != numbers[:-1]) | (numbers[:-1] < 0)
        self._ticks: IntArray = self._t_search[self._frames[ends]]
        self.stages, self.commands = _timeline(referee, self.t_start_ns)

    def _records_until_damage(self, reader: LogReader) -> Iterator[Any]:
        """The reader's records; with ``damaged_ok``, a damaged record ends them with a note instead."""
        try:
            yield from reader
        except LogFormatError as exc:
            if not self._damaged_ok:
                raise
            reader.truncated = f"damaged at byte {exc.offset} ({exc.problem}); used up to there"

    def frame_times(self) -> FloatArray:
        """The times of the world frames, s from the start, ascending (a frame: all cameras of one number)."""
        out: FloatArray = (self._ticks - self.t_start_ns) / _NS
        return out

    def step(self, t: float, step: int) -> float:
        """The time of the world frame ``step`` frames from the one shown at ``t`` (clamped to the log)."""
        if self._ticks.size == 0:
            return 0.0
        at = self._ns(t)
        i = int(np.searchsorted(self._ticks, at, side="right")) - 1
        j = min(max(i + step, 0), self._ticks.size - 1)
        return float((self._ticks[j] - self.t_start_ns) / _NS)

    def _ns(self, t: float) -> int:
        if not math.isfinite(t):
            raise ValueError(f"t: {t} is not a finite number")
        return self.t_start_ns + round(t * _NS)

    # -- reading -----------------------------------------------------------------------

    def _read(self, first: int, last: int) -> bytes:
        """The bytes from record ``first``'s payload to record ``last``'s end (one read)."""
        if self._fd is None:
            raise ValueError(f"{self.name}: the log was closed (another one was opened)")
        start = int(self._offset[first])
        end = int(self._offset[last] + self._size[last])
        return os.pread(self._fd, end - start, start)

    def state_at(self, t: float, factory: DeciderFactory) -> tuple[dict[str, Any], Any]:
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
        began = time.perf_counter()
        if self._frames.size == 0:
            raise ValueError(f"{self.name}: the log has no {'tracker' if self.tracker else 'vision'} frames")
        at = self._ns(t)
        frame_t = self._t_search[self._frames]
        j = max(int(np.searchsorted(frame_t, at, side="right")) - 1, 0)
        last = int(self._frames[j])
        first = int(np.searchsorted(self._t_search, self._t_search[last] - round(WARMUP * _NS), side="left"))
        first = min(first, last)
        decider = factory()
        if self.tracker:
            decider.frame_streams = ("tracker",)
        feed = decider.feed
        before: list[int] = []
        g = int(np.searchsorted(self._geometry, first)) - 1
        if g >= 0:
            before.append(int(self._geometry[g]))
        r = int(np.searchsorted(self._referee_pos, first)) - 1
        if r >= 0:
            before.append(int(self._referee_pos[r]))
        for i in sorted(before):
            feed(STREAM_OF_LOG_TYPE[int(self._kind[i])], self._read(i, i), int(self._t[i]))
        block = self._read(first, last)
        base = int(self._offset[first])
        offsets = (self._offset[first : last + 1] - base).tolist()
        sizes = self._size[first : last + 1].tolist()
        kinds = self._kind[first : last + 1].tolist()
        times = self._t[first : last + 1].tolist()
        snapshot = decider.world.snapshot
        for o, n, k, tn in zip(offsets, sizes, kinds, times, strict=True):
            if feed(STREAM_OF_LOG_TYPE[k], block[o : o + n], tn):
                snapshot()  # every frame counts for possession, as in a replay
        taken = decider.take()
        if taken is None:  # every frame of the window was refused (stale or broken packets)
            raise ValueError(f"t: no usable frame in the {WARMUP} s before {t:g} s")
        line = decider.finish([taken])[0]
        line["latency_ms"] = round((time.perf_counter() - began) * 1e3, 3)
        line["t"] = round((int(self._t[last]) - self.t_start_ns) / _NS, 9)
        return line, taken.frame

    def referee_at(self, t: float) -> tuple[str | None, str | None]:
        """The referee's ``(stage, command)`` names at ``t`` (``None`` before the first referee record)."""
        at = self._ns(t) - self.t_start_ns
        stage = next((s["stage"] for s in reversed(self.stages) if s["t"] * _NS <= at), None)
        command = next((c["command"] for c in reversed(self.commands) if c["t"] * _NS <= at), None)
        return stage, command

    # -- the strip ---------------------------------------------------------------------

    def strip(
        self,
        factory: DeciderFactory,
        samples_per_second: float = 4.0,
        *,
        progress: Callable[[float, list[Sample]], None] | None = None,
        batch: int = 16,
    ) -> list[Sample]:
        """The decision at ``samples_per_second`` sample times, from one pass over the log.

        Sample ``k`` (at ``k / samples_per_second`` s) is the decision on the newest frame at or
        before its time, with the world model run from the start of the log.

        Args:
            factory: Makes the decider of the pass.
            samples_per_second: Samples per second of the log (0.1 to 60).
            progress: Called now and then with the fraction done and the samples so far.
            batch: Frames planned together.

        Raises:
            ValueError: A rate out of range.
        """
        if not (0.1 <= samples_per_second <= 60.0):
            raise ValueError(f"samples_per_second: {samples_per_second} is not in [0.1, 60]")
        count = math.floor(self.duration * samples_per_second + 1e-9) + 1
        times = np.arange(count) / samples_per_second
        at_ns = self.t_start_ns + np.round(times * _NS).astype(np.int64)
        decider = factory()
        if self.tracker:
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
                line = last_line or {"plan": None, "possessor": None, "reason": "no frame yet"}
                samples.append(_sample(float(times[k]), line))
            pending.clear()
            if progress is not None:
                progress(len(samples) / count, samples)

        snapshot = decider.world.snapshot
        k = 0
        n = int(self._t.size)
        step = 4096
        for first in range(0, n, step):
            if self._stop.is_set():
                return samples
            last = min(first + step, n) - 1
            block = self._read(first, last)
            base = int(self._offset[first])
            rows = zip(
                (self._offset[first : last + 1] - base).tolist(),
                self._size[first : last + 1].tolist(),
                self._kind[first : last + 1].tolist(),
                self._t_search[first : last + 1].tolist(),
                strict=True,
            )
            for o, size, kind, tn in rows:
                while k < count and tn > at_ns[k]:
                    pending.append((k, decider.take()))
                    k += 1
                    if len(pending) >= batch:
                        flush()
                if decider.feed(STREAM_OF_LOG_TYPE[kind], block[o : o + size], tn):
                    snapshot()  # every frame counts for possession, as in a replay
        while k < count:
            pending.append((k, decider.take()))
            k += 1
        flush()
        return samples

    def start_strip(self, factory: DeciderFactory, samples_per_second: float = 4.0) -> None:
        """Compute the strip in the background (once; see :meth:`strip_state`).

        A :class:`DeciderSpec` runs in a child process that reads the same file, so the
        strip's minute of planning never competes with a seek for this interpreter; any
        other factory runs in a thread.
        """
        with self._strip_lock:
            if self._strip.thread is not None:
                return

            def progress(done: float, samples: list[Sample]) -> None:
                with self._strip_lock:
                    self._strip.done, self._strip.samples = done, list(samples)

            def run() -> None:
                try:
                    if isinstance(factory, DeciderSpec):
                        samples = self._strip_in_child(factory, samples_per_second, progress)
                    else:
                        samples = self.strip(factory, samples_per_second, progress=progress)
                    with self._strip_lock:
                        self._strip.samples = samples
                        self._strip.done = 1.0 if not self._stop.is_set() else self._strip.done
                except Exception as exc:  # a broken record: say so on the strip, keep the server
                    with self._strip_lock:
                        self._strip.error, self._strip.done = str(exc), 1.0

            self._strip.thread = threading.Thread(target=run, name="fuzzypass-strip", daemon=True)
            self._strip.thread.start()

    def _strip_in_child(
        self, spec: DeciderSpec, samples_per_second: float, progress: Callable[[float, list[Sample]], None]
    ) -> list[Sample]:
        """:meth:`strip` in a child process; its progress comes over a pipe (this thread waits in I/O)."""
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        receive, send = ctx.Pipe(duplex=False)
        child = ctx.Process(
            target=_strip_child,
            args=(self.path, self.name, self.tracker, spec, samples_per_second, send),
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
                    if self._stop.is_set():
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

    def strip_state(self) -> tuple[float, list[Sample], str | None]:
        """``(fraction done, samples so far, error or None)`` of the background strip."""
        with self._strip_lock:
            return self._strip.done, list(self._strip.samples), self._strip.error

    def close(self) -> None:
        """Stop the strip, close the file and delete a temporary one."""
        self._stop.set()
        child = getattr(self, "_child", None)
        if child is not None and child.is_alive():
            child.kill()
        thread = self._strip.thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=5)
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
        if self._delete:
            with contextlib.suppress(OSError):
                os.unlink(self.path)
            self._delete = False

    def __enter__(self) -> GameLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _strip_child(
    path: str, name: str, tracker: bool, spec: DeciderSpec, samples_per_second: float, conn: Any
) -> None:
    """The strip's process: index the file again, run :meth:`GameLog.strip`, send the samples as they come."""
    sent = 0
    try:
        with GameLog(path, name, tracker=tracker) as log:

            def progress(done: float, samples: list[Sample]) -> None:
                nonlocal sent
                conn.send(("part", done, samples[sent:]))
                sent = len(samples)

            samples = log.strip(spec, samples_per_second, progress=progress)
            conn.send(("done", 1.0, samples[sent:]))
    except Exception as exc:  # said on the strip by the parent
        conn.send(("error", 1.0, str(exc)))
    finally:
        conn.close()


def _gunzip(path: str, damaged_ok: bool = False) -> tuple[str, str | None]:
    """Decompress a ``.gz`` log to a temporary file: ``(its path, a note or None)``.

    A cut stream keeps what came before the cut; so does a broken one with ``damaged_ok`` (said in the note).
    """
    note: str | None = None
    fd, plain = tempfile.mkstemp(prefix="fuzzypass-", suffix=".log")
    position = 0
    try:
        with os.fdopen(fd, "wb") as out, gzip.open(path, "rb") as gz:
            while True:
                try:
                    chunk = gz.read1(_CHUNK)
                except EOFError:  # cut short
                    break
                except (gzip.BadGzipFile, zlib.error) as exc:
                    if not damaged_ok or position == 0:
                        raise LogFormatError(position, f"broken gzip stream ({exc})") from None
                    note = f"damaged at byte {position} (broken gzip stream: {exc}); used up to there"
                    break
                if not chunk:
                    break
                out.write(chunk)
                position += len(chunk)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(plain)
        raise
    return plain, note


def _referee_decoder() -> Callable[[bytes], tuple[int, int, int] | None] | None:
    """``payload -> (stage, command, counter)`` or ``None`` for a bad packet; ``None`` without protobuf."""
    try:
        from fuzzypass.world.sources import ssl_decode
    except ImportError:
        return None

    def decode(payload: bytes) -> tuple[int, int, int] | None:
        try:
            s = ssl_decode.decode_referee(payload)
        except ssl_decode.PacketError:
            return None
        return int(s.stage), int(s.command), int(s.command_counter)

    return decode


def _timeline(
    referee: Sequence[tuple[int, int, int, int]], t_start_ns: int
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Stage changes and new commands of the referee records ``(t_ns, stage, command, counter)``.

    Example:
        >>> st, cmd = _timeline([(0, 1, 1, 0), (5, 1, 1, 0), (9, 1, 2, 1)], 0)
        >>> st, [c["command"] for c in cmd]
        ([{'t': 0.0, 'stage': 'NORMAL_FIRST_HALF'}], ['STOP', 'NORMAL_START'])
    """
    from fuzzypass.world.sources.ssl_frames import COMMAND_NAMES, STAGE_NAMES

    stages: list[dict[str, Any]] = []
    commands: list[dict[str, Any]] = []
    stage_now = key_now = None
    for t_ns, stage, command, counter in referee:
        t = round((t_ns - t_start_ns) / _NS, 9)
        if stage != stage_now:
            stages.append({"t": t, "stage": STAGE_NAMES.get(stage, f"UNKNOWN_{stage}")})
            stage_now = stage
        if (command, counter) != key_now:
            commands.append({"t": t, "command": COMMAND_NAMES.get(command, f"UNKNOWN_{command}")})
            key_now = (command, counter)
    return stages, commands


def moments(samples: Sequence[Sample], n: int, min_gap: float = 3.0) -> list[dict[str, Any]]:
    """The ``n`` best passing chances: local maxima of the strip's grade, at least ``min_gap`` s apart.

    Args:
        samples: The strip (ascending times).
        n: How many (at most).
        min_gap: Seconds between two moments, at least.

    Returns:
        ``[{"t", "possessor", "receiver", "grade", "pass_point"}]``, best first (ties: earlier first).

    Example:
        >>> grades = [(0.0, 1.0), (1.0, 5.0), (2.0, 4.0), (3.0, 4.5), (8.0, 1.0), (9.0, 3.0), (10.0, 2.0)]
        >>> s = [Sample(t, g, 1, 2) for t, g in grades]
        >>> [(m["t"], m["grade"]) for m in moments(s, 5, min_gap=3.0)]
        [(1.0, 5.0), (9.0, 3.0)]
    """
    grades = np.array([np.nan if s.grade is None else s.grade for s in samples], dtype=np.float64)
    if grades.size == 0 or n <= 0:
        return []
    padded = np.concatenate([[-np.inf], np.where(np.isnan(grades), -np.inf, grades), [-np.inf]])
    peak = ~np.isnan(grades) & (padded[1:-1] >= padded[:-2]) & (padded[1:-1] >= padded[2:])
    idx = np.flatnonzero(peak)
    order = idx[np.lexsort((idx, -grades[idx]))]
    times = np.array([s.t for s in samples])
    chosen: list[int] = []
    for i in order.tolist():
        if all(abs(times[i] - times[j]) >= min_gap for j in chosen):
            chosen.append(i)
            if len(chosen) >= n:
                break
    return [
        {
            "t": samples[i].t,
            "possessor": samples[i].possessor,
            "receiver": samples[i].receiver,
            "grade": samples[i].grade,
            "pass_point": samples[i].pass_point,
        }
        for i in chosen
    ]


def possession(samples: Sequence[Sample], duration: float) -> list[dict[str, Any]]:
    """Spans where a side had the ball: ``[{"t0", "t1", "ours"}]`` from the strip's samples.

    Example:
        >>> s = [Sample(0.0, None, 1, ours=True), Sample(1.0, None, None, ours=False)]
        >>> s.append(Sample(2.0, None, None))
        >>> possession(s, 3.0)
        [{'t0': 0.0, 't1': 1.0, 'ours': True}, {'t0': 1.0, 't1': 2.0, 'ours': False}]
    """
    spans: list[dict[str, Any]] = []
    for i, s in enumerate(samples):
        end = samples[i + 1].t if i + 1 < len(samples) else duration
        if s.ours is None:
            continue
        if spans and spans[-1]["ours"] == s.ours and spans[-1]["t1"] == s.t:
            spans[-1]["t1"] = end
        else:
            spans.append({"t0": s.t, "t1": end, "ours": s.ours})
    return spans


def _robots(d: Any) -> list[dict[str, Any]]:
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
    frame: Any,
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
            else {"length": fld.length, "width": fld.width, "goal_width": fld.goal_width},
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
        >>> dumps({"a": np.float32("nan"), "b": np.int64(3)})
        '{"a": null, "b": 3}'
    """
    return json.dumps(value, allow_nan=False, default=json_default)
