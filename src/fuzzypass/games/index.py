"""A recorded game on disk, indexed in one pass: :class:`LogFile` and its :class:`LogIndex`.

Indexing reads the log once (:class:`~fuzzypass.world.sources.ssl_log.LogReader`) and
keeps, for every record of a stream in the table of streams
(:mod:`fuzzypass.world.sources.streams`), its time, payload offset, size and type in
numpy arrays; which vision records carry geometry and the frame number of each
(:func:`~fuzzypass.world.sources.ssl_peek.vision_facts`, no protobuf); and the referee's
timeline of stages and commands. The file itself is never held in memory: records are
read by offset (``os.pread``), a block of them at a time (:meth:`LogFile.records`).

A ``.gz`` log is decompressed once to a temporary file first (:func:`gunzip`; an
upload as it arrives, :class:`PlainSink`): its header is checked on the first
decompressed piece, and the caps of :class:`~fuzzypass.world.sources.ssl_log.Inflater`
(:data:`~fuzzypass.world.sources.ssl_log.MAX_LOG_BYTES`,
:data:`~fuzzypass.world.sources.ssl_log.MAX_RATIO`) bound the file: a gzip bomb costs
at most the cap on disk and is refused at the piece that passes it. Records whose
time is out of line (the reader's rule) are skipped and counted (:attr:`LogIndex.damaged`),
so the duration spans the times that make sense.

Example:
    >>> import os, tempfile
    >>> from fuzzypass.world.sources.ssl_log import LogWriter, MSG_VISION_2014
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = os.path.join(d, "g.log")
    ...     with LogWriter(p) as w:
    ...         w.write(1_000_000_000, MSG_VISION_2014, bytes([0x0A, 0x02, 0x08, 0x01]))
    ...         w.write(3_500_000_000, MSG_VISION_2014, bytes([0x0A, 0x02, 0x08, 0x02]))
    ...     with LogFile(p, "g.log") as log:
    ...         got = [(i, stream, t) for i, stream, _, t in log.records(0, 2)]
    >>> got, log.index.frames.tolist(), log.duration
    ([(0, 'vision', 1000000000), (1, 'vision', 3500000000)], [0, 1], 2.5)
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import tempfile
from array import array
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzypass.util import IndexArray, IntArray
from fuzzypass.world.sources.ssl_log import (
    MAX_LOG_BYTES,
    MAX_RATIO,
    Inflater,
    LogFormatError,
    LogReader,
    LogRecord,
    LogTooLarge,
    check_header,
)
from fuzzypass.world.sources.ssl_peek import vision_facts
from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE, STREAMS

__all__ = [
    "BLOCK",
    "NS",
    "LogFile",
    "LogIndex",
    "PlainSink",
    "damaged_note",
    "gunzip",
    "index_log",
    "is_gzip",
    "timeline",
]

#: Nanoseconds in a second.
NS = 1_000_000_000
#: Records read at once by :meth:`LogFile.records` (one ``pread``).
BLOCK = 4096

_GZIP_MAGIC = b"\x1f\x8b"
_CHUNK = 1 << 16  # compressed bytes read at once (the caps are judged at this grain, and each piece)
_RECORD_HEADER = 16  # bytes before a record's payload
_HEADER_SIZE = 16  # the file's header: SSL_LOG_FILE and the version


@dataclass(frozen=True)
class LogIndex:
    """Where everything is in a log: one row per record of a stream, in file order.

    Attributes:
        t: Record times as recorded, ns ``(n,)``.
        t_search: Their running maximum, ns ``(n,)`` (what a seek searches: a log's clock may step back).
        offset: Where each payload starts in the file, bytes ``(n,)``.
        size: Payload sizes, bytes ``(n,)``.
        kind: Log record types ``(n,)`` (``docs/ssl.md``).
        geometry: Rows of the vision records that carry geometry ``(g,)``.
        referee: Rows of the referee records ``(r,)``.
        frames: Rows of the frame stream's records that hold a frame (not geometry alone) ``(f,)``.
        ticks: Times of the world frames, ns ``(w,)``: a world frame is a run of camera packets
            of one frame number, at its last packet's time (a tracker frame is one record).
        t_start_ns: The first record's time (0 for an empty log).
        duration: Seconds from the first record to the last.
        stages: ``[{"t", "stage"}]``: where the referee's stage changes (``t`` in s from the start).
        commands: ``[{"t", "command"}]``: every new referee command.
        truncated: ``None``, or where a cut or damaged file ends (the log is used up to there).
        damaged: Records skipped for a time out of line (not in the arrays).
        first_damaged: The byte offset of the first of them, or ``None``.
    """

    t: IntArray
    t_search: IntArray
    offset: IntArray
    size: IntArray
    kind: NDArray[np.int8]
    geometry: IndexArray
    referee: IndexArray
    frames: IndexArray
    ticks: IntArray
    t_start_ns: int
    duration: float
    stages: list[dict[str, Any]]
    commands: list[dict[str, Any]]
    truncated: str | None
    damaged: int = 0
    first_damaged: int | None = None


def damaged_note(damaged: int, first: int | None) -> str | None:
    """The note on records skipped for their time, or ``None`` when there are none.

    Example:
        >>> damaged_note(2, 4096)
        '2 records with a time out of line skipped (the first at byte 4096)'
    """
    if not damaged:
        return None
    return (
        f"{damaged} record{'s' * (damaged != 1)} with a time out of line skipped (the first at byte {first})"
    )


def _records_until_damage(reader: LogReader, damaged_ok: bool) -> Iterator[LogRecord]:
    """The reader's records; with ``damaged_ok``, a damaged record ends them with a note instead."""
    try:
        yield from reader
    except LogFormatError as exc:
        if not damaged_ok:
            raise
        reader.truncated = f"damaged at byte {exc.offset} ({exc.problem}); used up to there"


def index_log(
    path: str, *, tracker: bool = False, damaged_ok: bool = False, note: str | None = None
) -> LogIndex:
    """Index an uncompressed log in one sequential pass.

    Args:
        path: The log (not compressed: see :func:`gunzip`).
        tracker: The world frames are the tracker's records (else vision's).
        damaged_ok: A damaged record ends the index with a note instead of an error.
        note: Said in :attr:`LogIndex.truncated` (why a decompressed log ends early).

    Raises:
        LogFormatError: A file that is not a log, or is damaged without ``damaged_ok``.
    """
    t_ns, offset, size, kind, frame_no = array("q"), array("q"), array("q"), array("b"), array("q")
    geometry: list[int] = []
    referee: list[tuple[int, int, int, int]] = []  # t_ns, stage, command, counter
    decode = _referee_decoder()
    vision_type, referee_type = STREAMS["vision"].log_type, STREAMS["referee"].log_type
    reader = LogReader(path)
    with reader:
        for rec in _records_until_damage(reader, damaged_ok):
            if rec.kind not in STREAM_OF_LOG_TYPE:
                continue
            number = -1
            if rec.kind == vision_type:
                has_geometry, number = vision_facts(rec.payload)
                if has_geometry:
                    geometry.append(len(t_ns))
            elif rec.kind == referee_type and decode is not None:
                state = decode(rec.payload)
                if state is not None:
                    referee.append((rec.t_ns, *state))
            t_ns.append(rec.t_ns)
            offset.append(rec.offset + _RECORD_HEADER)
            size.append(len(rec.payload))
            kind.append(rec.kind)
            frame_no.append(number)
    ix = _arrays(t_ns, offset, size, kind, frame_no, geometry, referee, tracker, note or reader.truncated)
    return dataclasses.replace(ix, damaged=reader.damaged, first_damaged=reader.first_damaged)


def _arrays(
    t_ns: array[int],
    offset: array[int],
    size: array[int],
    kind: array[int],
    frame_no: array[int],
    geometry: list[int],
    referee: list[tuple[int, int, int, int]],
    tracker: bool,
    truncated: str | None,
) -> LogIndex:
    """The index's arrays from the columns the pass collected."""
    t = np.frombuffer(t_ns, dtype=np.int64).copy()
    t_search = np.maximum.accumulate(t) if t.size else t
    kinds = np.frombuffer(kind, dtype=np.int8).copy()
    frame_kind = STREAMS["tracker" if tracker else "vision"].log_type
    all_numbers = np.frombuffer(frame_no, dtype=np.int64)
    frames: IndexArray = np.flatnonzero((kinds == frame_kind) & (all_numbers != -2))
    t_start_ns = int(t[0]) if t.size else 0
    numbers = all_numbers[frames]
    # A world frame is a run of camera packets with one frame number; its time is its last packet's.
    ends = np.ones(frames.size, dtype=bool)
    if tracker is False and numbers.size > 1:
        ends[:-1] = (numbers[1:] != numbers[:-1]) | (numbers[:-1] < 0)
    stages, commands = timeline(referee, t_start_ns)
    return LogIndex(
        t=t,
        t_search=t_search,
        offset=np.frombuffer(offset, dtype=np.int64).copy(),
        size=np.frombuffer(size, dtype=np.int64).copy(),
        kind=kinds,
        geometry=np.asarray(geometry, dtype=np.intp),
        referee=np.flatnonzero(kinds == STREAMS["referee"].log_type),
        frames=frames,
        ticks=t_search[frames[ends]],
        t_start_ns=t_start_ns,
        duration=round((int(t_search[-1]) - t_start_ns) / NS, 9) if t.size else 0.0,
        stages=stages,
        commands=commands,
        truncated=truncated,
    )


class LogFile:
    """An uncompressed log open for reading by offset, with its index (a context manager).

    Args:
        path: The log (not compressed).
        name: What messages call it.
        tracker: The world frames are the tracker's records.
        damaged_ok: A damaged record ends the log with a note instead of an error.
        note: Why the log ends early, when the caller knows (a cut ``.gz`` stream).

    Attributes:
        index: The :class:`LogIndex`.
        t_start_ns, duration, stages, commands, truncated, damaged: The index's.
        frames: How many records of the frame stream (vision, or tracker) the log holds.

    Raises:
        LogFormatError: A file that is not a log (``"byte <n>: ..."``).
        OSError: When it cannot be read.
    """

    def __init__(
        self,
        path: str,
        name: str,
        *,
        tracker: bool = False,
        damaged_ok: bool = False,
        note: str | None = None,
    ) -> None:
        self.path = path
        self.name = name
        self.tracker = tracker
        self._fd: int | None = os.open(path, os.O_RDONLY)
        try:
            self.index = index_log(path, tracker=tracker, damaged_ok=damaged_ok, note=note)
        except BaseException:
            self._close_file()
            raise
        ix = self.index
        self.t_start_ns, self.duration, self.truncated = ix.t_start_ns, ix.duration, ix.truncated
        self.damaged = ix.damaged
        self.stages, self.commands = ix.stages, ix.commands
        self.frames = int(ix.frames.size)

    def read(self, first: int, last: int) -> bytes:
        """The bytes from record ``first``'s payload to record ``last``'s end (one read).

        Raises:
            ValueError: The log was closed.
        """
        if self._fd is None:
            raise ValueError(f"{self.name}: the log was closed (another one was opened)")
        start = int(self.index.offset[first])
        end = int(self.index.offset[last] + self.index.size[last])
        return os.pread(self._fd, end - start, start)

    def records(
        self, first: int, stop: int, times: IntArray | None = None
    ) -> Iterator[tuple[int, str, bytes, int]]:
        """Records ``first`` to ``stop - 1``: ``(row, stream, payload, time ns)``, :data:`BLOCK` per read.

        Args:
            first: The first row.
            stop: The row after the last.
            times: The times given (``(n,)`` ns; default :attr:`LogIndex.t_search`).
        """
        ix = self.index
        t = ix.t_search if times is None else times
        for lo in range(first, stop, BLOCK):
            hi = min(lo + BLOCK, stop)
            block = self.read(lo, hi - 1)
            base = int(ix.offset[lo])
            rows = zip(
                range(lo, hi),
                (ix.offset[lo:hi] - base).tolist(),
                ix.size[lo:hi].tolist(),
                ix.kind[lo:hi].tolist(),
                t[lo:hi].tolist(),
                strict=True,
            )
            for i, o, size, kind, tn in rows:
                yield i, STREAM_OF_LOG_TYPE[kind], block[o : o + size], tn

    def _close_file(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def close(self) -> None:
        """Close the file."""
        self._close_file()

    def __enter__(self) -> LogFile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class PlainSink:
    r"""Write a log given in pieces (plain or ``.gz``, by its magic bytes) to a file, uncompressed.

    The header is checked as soon as 16 bytes of it are known (of a ``.gz`` stream, after
    its first decompressed piece), and a ``.gz`` stream goes through an
    :class:`~fuzzypass.world.sources.ssl_log.Inflater` with the given caps, so a file
    that is not a log or a gzip bomb is refused before more than the cap is written.

    Args:
        out: Where the plain log goes (a binary file open for writing).
        max_bytes: The cap on what a ``.gz`` stream decompresses to.
        max_ratio: The cap on decompressed bytes per compressed byte.

    Attributes:
        written: Bytes written to ``out``.

    Raises:
        LogFormatError: (:meth:`write`, :meth:`finish`) not a log, or a broken gzip stream.
        LogTooLarge: (:meth:`write`) a ``.gz`` stream past a cap.

    Example:
        >>> import gzip, io
        >>> out = io.BytesIO()
        >>> sink = PlainSink(out)
        >>> packed = gzip.compress(b"SSL_LOG_FILE\x00\x00\x00\x01" + b"records")
        >>> for i in range(0, len(packed), 5):
        ...     sink.write(packed[i : i + 5])
        >>> sink.finish(), out.getvalue()[12:], sink.written
        (None, b'\x00\x00\x00\x01records', 23)
        >>> try:
        ...     PlainSink(io.BytesIO()).write(b"GIF89a" + bytes(20))
        ... except LogFormatError as exc:
        ...     exc.offset, exc.problem[:19]
        (0, 'not an SSL log file')
    """

    def __init__(self, out: Any, max_bytes: int = MAX_LOG_BYTES, max_ratio: float = MAX_RATIO) -> None:
        self._out = out
        self._inflater: Inflater | None = None
        self._caps = (max_bytes, max_ratio)
        self._start = b""  # the first bytes, until the kind and the header are known
        self._kind: str | None = None  # "gz" or "plain"
        self._checked = False
        self.written = 0

    def write(self, data: bytes) -> None:
        """Take the next piece of the file."""
        if self._kind is None:  # the magic bytes decide
            self._start += data
            if len(self._start) < len(_GZIP_MAGIC):
                return
            data, self._start = self._start, b""
            self._kind = "gz" if data.startswith(_GZIP_MAGIC) else "plain"
            if self._kind == "gz":
                self._inflater = Inflater(*self._caps)
        if self._inflater is None:
            self._plain(data)
            return
        for piece in self._inflater.inflate(data):
            self._plain(piece)

    def _plain(self, data: bytes) -> None:
        """Write plain bytes; the first 16 are checked as the header before any is written."""
        if not self._checked:
            self._start += data
            if len(self._start) < _HEADER_SIZE:
                return
            check_header(self._start)
            data, self._start, self._checked = self._start, b"", True
        self._out.write(data)
        self.written += len(data)

    def finish(self) -> str | None:
        """The end of the file: its header checked if it was too short to be; ``None`` (or a note).

        A ``.gz`` stream cut short keeps what came before (the index says where a record is cut).
        """
        if not self._checked:
            check_header(self._start)
        return None


def gunzip(
    path: str, damaged_ok: bool = False, *, max_bytes: int = MAX_LOG_BYTES, max_ratio: float = MAX_RATIO
) -> tuple[str, str | None]:
    """Decompress a ``.gz`` log to a temporary file: ``(its path, a note or None)``.

    The header is checked on the first decompressed piece, and the caps hold (:class:`PlainSink`).
    A cut stream keeps what came before the cut; so does a broken one with ``damaged_ok`` (said in the note).

    Raises:
        LogFormatError: Not a log, or a broken stream (without ``damaged_ok``, or before any record).
        LogTooLarge: Past a cap (always; the temporary file is deleted).
    """
    note: str | None = None
    fd, plain = tempfile.mkstemp(prefix="fuzzypass-", suffix=".log")
    try:
        with os.fdopen(fd, "wb") as out, open(path, "rb") as packed:
            sink = PlainSink(out, max_bytes, max_ratio)
            while chunk := packed.read(_CHUNK):
                try:
                    sink.write(chunk)
                except LogTooLarge:
                    raise
                except LogFormatError as exc:
                    if not damaged_ok or sink.written == 0:
                        raise
                    note = f"damaged at byte {sink.written} ({exc.problem}); used up to there"
                    break
            note = sink.finish() or note
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(plain)
        raise
    return plain, note


def is_gzip(path: str) -> bool:
    """Whether the file starts with gzip's magic bytes."""
    with open(path, "rb") as fh:
        return fh.read(2) == _GZIP_MAGIC


def _referee_decoder() -> Callable[[bytes], tuple[int, int, int] | None] | None:
    """``payload -> (stage, command, counter)`` or ``None`` for a bad packet; ``None`` without protobuf."""
    try:
        from fuzzypass.world.sources import ssl_decode
    except ImportError:
        return None
    decode_referee = STREAMS["referee"].decode_function()

    def decode(payload: bytes) -> tuple[int, int, int] | None:
        try:
            s = decode_referee(payload)
        except ssl_decode.PacketError:
            return None
        return int(s.stage), int(s.command), int(s.command_counter)

    return decode


def timeline(
    referee: Sequence[tuple[int, int, int, int]], t_start_ns: int
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Stage changes and new commands of the referee records ``(t_ns, stage, command, counter)``.

    Example:
        >>> st, cmd = timeline([(0, 1, 1, 0), (5, 1, 1, 0), (9, 1, 2, 1)], 0)
        >>> st, [c["command"] for c in cmd]
        ([{'t': 0.0, 'stage': 'NORMAL_FIRST_HALF'}], ['STOP', 'NORMAL_START'])
    """
    from fuzzypass.world.sources.ssl_frames import COMMAND_NAMES, STAGE_NAMES

    stages: list[dict[str, Any]] = []
    commands: list[dict[str, Any]] = []
    stage_now = key_now = None
    for t_ns, stage, command, counter in referee:
        t = round((t_ns - t_start_ns) / NS, 9)
        if stage != stage_now:
            stages.append({"t": t, "stage": STAGE_NAMES.get(stage, f"UNKNOWN_{stage}")})
            stage_now = stage
        if (command, counter) != key_now:
            commands.append({"t": t, "command": COMMAND_NAMES.get(command, f"UNKNOWN_{command}")})
            key_now = (command, counter)
    return stages, commands
