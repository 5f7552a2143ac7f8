r"""The league's log files: read and write recorded games (``.log`` and ``.log.gz``).

A log starts with the 12 ASCII bytes ``SSL_LOG_FILE`` and a big-endian int32
format version (1). Then come records, each a big-endian int64 receive time in
nanoseconds, an int32 message type (:data:`MSG_BLANK` .. :data:`MSG_INDEX`), an
int32 payload size and the payload (one datagram's bytes). An optional index
closes the file: a type-6 record of int64 offsets, then an int64 distance back
to it and the ASCII bytes ``INDEXED``.

:class:`LogReader` yields the records and skips the index and unknown types,
counting them in ``reader.skipped``; a file cut in the middle of a record ends
the iteration with a note in ``reader.truncated``; anything that is not this
format is a :class:`LogFormatError` naming the byte offset (offsets count the
uncompressed stream of a ``.gz`` file). :class:`LogWriter` writes the same
format, atomically. Needs no protobuf: payloads stay bytes.

**Logs that cannot blow up.** The header is checked on the first 16 bytes (of
a ``.gz`` file, of its first decompressed piece). :class:`Inflater` decompresses
1 MiB at most at a time and refuses (:class:`LogTooLarge`) a stream past
:data:`MAX_LOG_BYTES`, or past :data:`MAX_RATIO` times the compressed bytes read
(from :data:`RATIO_FROM` bytes on): the same caps for ``replay``, ``serve --log``,
an upload and the many-log workers (:func:`fuzzypass.games.index.gunzip`).

A record whose time is far out of line is counted in ``reader.damaged`` and
skipped: one more than :data:`OUT_OF_LINE` seconds from the last record kept,
unless more than half of the :data:`LOOKAHEAD` records after it are within
:data:`OUT_OF_LINE` seconds of it (then the log's clock stepped, and the
record starts the new stretch). A lone record stamped 0, or years ahead, is
skipped; a clock that steps once (forward or back) is kept as it is.

Example:
    >>> import io
    >>> buf = io.BytesIO()
    >>> with LogWriter(buf) as w:
    ...     w.write(1_000, MSG_REFEREE, b"ref")
    ...     w.write(2_000, MSG_VISION_2014, b"cam0")
    >>> reader = LogReader(io.BytesIO(buf.getvalue()))
    >>> [(r.t_ns, r.kind, r.payload, r.offset) for r in reader]
    [(1000, 3, b'ref', 16), (2000, 4, b'cam0', 35)]
    >>> LogReader(io.BytesIO(b"SSL_LOG_FILE\x00\x00\x00\x07"))
    Traceback (most recent call last):
    ...
    fuzzypass.world.sources.ssl_log.LogFormatError: byte 12: unknown format version 7 (this reader knows 1)
"""

from __future__ import annotations

import contextlib
import gzip
import io
import os
import struct
import zlib
from collections import deque
from collections.abc import Iterator
from types import TracebackType
from typing import IO, Any, NamedTuple, cast

from fuzzypass.util import atomic_open
from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE, STREAMS

__all__ = [
    "HEADER",
    "KIND_NAMES",
    "LOOKAHEAD",
    "MAX_LOG_BYTES",
    "MAX_PAYLOAD",
    "MAX_RATIO",
    "MSG_BLANK",
    "MSG_INDEX",
    "MSG_REFEREE",
    "MSG_TRACKER_2020",
    "MSG_UNKNOWN",
    "MSG_VISION_2010",
    "MSG_VISION_2014",
    "OUT_OF_LINE",
    "RATIO_FROM",
    "VERSION",
    "Inflater",
    "LogFormatError",
    "LogReader",
    "LogRecord",
    "LogTooLarge",
    "LogWriter",
    "check_header",
]

HEADER = b"SSL_LOG_FILE"
"""The first 12 bytes of every log file."""
VERSION = 1
"""The format version this module reads and writes."""
MAX_PAYLOAD = 16 * 1024 * 1024
"""The largest payload accepted, bytes (a datagram is at most 64 KiB; more is a broken file)."""
MAX_LOG_BYTES = 16 << 30
"""The most a ``.gz`` log may decompress to, bytes (16 GiB: a long game's vision and tracker)."""
MAX_RATIO = 200
"""The most a ``.gz`` log may decompress to per compressed byte (synthetic logs 7 to 15; zeros 1,000)."""
RATIO_FROM = 4 << 20
"""Decompressed bytes from which :data:`MAX_RATIO` is judged (4 MiB: a log's start may pack tighter)."""
OUT_OF_LINE = 10.0
"""Seconds a record's time may be from its neighbours' before it counts as damaged."""
LOOKAHEAD = 8
"""Records after a record out of line with the last one that decide whether the clock stepped."""

# The record types (docs/ssl.md); the streams' own are their entries' in the table of streams.
MSG_BLANK = 0
MSG_UNKNOWN = 1
MSG_VISION_2010 = 2
MSG_REFEREE = STREAMS["referee"].log_type  # 3
MSG_VISION_2014 = STREAMS["vision"].log_type  # 4
MSG_TRACKER_2020 = STREAMS["tracker"].log_type  # 5
MSG_INDEX = 6

#: The message types by number (a stream's type by the stream's name).
KIND_NAMES = dict(
    sorted(
        {
            MSG_BLANK: "blank",
            MSG_UNKNOWN: "unknown",
            MSG_VISION_2010: "vision 2010",
            MSG_INDEX: "index",
        }.items()
        | STREAM_OF_LOG_TYPE.items()
    )
)

_RECORD = struct.Struct(">qii")
_VERSION = struct.Struct(">i")
_TRAILER = b"INDEXED"
_TRAILER_SIZE = 8 + len(_TRAILER)  # int64 distance back, then the marker
_CHUNK = 1 << 20
_RAW_CHUNK, _SLICE = 1 << 16, 1 << 12  # compressed bytes read at once, and decompressed at once
_GZIP_MAGIC = b"\x1f\x8b"
_NS = 1_000_000_000


class LogFormatError(ValueError):
    """A file that is not an SSL log: ``str(error)`` is ``"byte <offset>: <problem>"``.

    Attributes:
        offset: The byte offset of the problem (in the uncompressed stream of a ``.gz`` file).
        problem: What is wrong there.

    Example:
        >>> str(LogFormatError(0, "not an SSL log file"))
        'byte 0: not an SSL log file'
    """

    def __init__(self, offset: int, problem: str) -> None:
        super().__init__(f"byte {offset}: {problem}")
        self.offset = offset
        self.problem = problem


class LogTooLarge(LogFormatError):
    """A ``.gz`` log past a cap of :class:`Inflater`: ``offset`` is where it was refused (decompressed bytes).

    Example:
        >>> str(LogTooLarge(1 << 20, "decompresses to more than 1048576 bytes"))[:12]
        'byte 1048576'
    """


def check_header(head: bytes) -> int:
    r"""The format version of a log whose first bytes are ``head`` (at least 16, unless the file is shorter).

    Raises:
        LogFormatError: Not a log, a file that ends inside its version, or an unknown version.

    Example:
        >>> check_header(HEADER + b"\x00\x00\x00\x01")
        1
        >>> check_header(b"SSL_LOG_FILE\x00\x00")
        Traceback (most recent call last):
        ...
        fuzzypass.world.sources.ssl_log.LogFormatError: byte 12: the file ends inside its format version
    """
    if head[: len(HEADER)] != HEADER:
        raise LogFormatError(0, f"not an SSL log file (starts with {head[: len(HEADER)]!r})")
    if len(head) < len(HEADER) + 4:
        raise LogFormatError(len(HEADER), "the file ends inside its format version")
    (version,) = _VERSION.unpack_from(head, len(HEADER))
    if version != VERSION:
        raise LogFormatError(len(HEADER), f"unknown format version {version} (this reader knows {VERSION})")
    return int(version)


class Inflater:
    r"""Decompress a gzip stream fed in pieces, a bounded piece at a time, with caps on what comes out.

    Members one after another and zero padding between them are read as :mod:`gzip` reads them.

    Args:
        max_bytes: The most it may give, bytes.
        max_ratio: The most it may give per compressed byte read, once it has given ``ratio_from`` bytes.
        ratio_from: Bytes given before the ratio is judged (each piece holds 1 MiB at most).

    Attributes:
        read, given: Compressed bytes decompressed and decompressed bytes given, so far.
        cut: Whether the stream so far ends inside a member (a cut file, when nothing more comes).

    Raises:
        LogTooLarge: (:meth:`inflate`) past a cap, before the piece that passes it; LogFormatError: broken.

    Example:
        >>> import gzip
        >>> z = Inflater(max_bytes=1000)
        >>> [len(p) for p in z.inflate(gzip.compress(b"x" * 600))], z.cut
        ([600], False)
        >>> list(z.inflate(gzip.compress(b"x" * 600)))
        Traceback (most recent call last):
        ...
        fuzzypass.world.sources.ssl_log.LogTooLarge: byte 600: decompresses to more than 1000 bytes (the cap)
    """

    def __init__(
        self, max_bytes: int = MAX_LOG_BYTES, max_ratio: float = MAX_RATIO, ratio_from: int = RATIO_FROM
    ) -> None:
        self.max_bytes, self.max_ratio, self.ratio_from, self.piece = max_bytes, max_ratio, ratio_from, _CHUNK
        self.read = 0
        self.given = 0
        self._member: Any = None  # the decompressor of the member being read, None between members

    @property
    def cut(self) -> bool:
        """Whether the bytes fed so far end inside a member."""
        return self._member is not None

    def inflate(self, data: bytes) -> Iterator[bytes]:
        """The decompressed pieces of ``data``, ``piece`` bytes at most (take all before feeding more)."""
        view = memoryview(data)  # fed 4 KiB at a time: a broken stream keeps what came before it
        for at in range(0, len(view), _SLICE):
            yield from self._inflate(bytes(view[at : at + _SLICE]))

    def _inflate(self, pending: bytes) -> Iterator[bytes]:
        while True:
            if self._member is None:
                pending = pending.lstrip(b"\0")
                if not pending:
                    return
                self._member = zlib.decompressobj(wbits=31)
            before = len(pending)
            try:
                out = self._member.decompress(pending, self.piece)
            except zlib.error as exc:
                raise LogFormatError(self.given, f"broken gzip stream ({exc})") from None
            tail = self._member.unused_data if self._member.eof else self._member.unconsumed_tail
            self.read += before - len(tail)
            if out:
                self._check(len(out))
                self.given += len(out)
                yield out
            if self._member.eof:
                pending, self._member = tail, None
                continue
            pending = tail
            if not pending and len(out) < self.piece:
                return

    def _check(self, more: int) -> None:
        given = self.given + more
        if given > self.max_bytes:
            raise LogTooLarge(self.given, f"decompresses to more than {self.max_bytes} bytes (the cap)")
        if given >= self.ratio_from and given > self.max_ratio * max(self.read, 1):
            raise LogTooLarge(
                self.given,
                f"decompresses to more than {self.max_ratio:g} times its compressed size "
                f"({given} bytes from {self.read}: refused as a gzip bomb)",
            )


class _Gunzipped:
    """A ``.gz`` file read through an :class:`Inflater` (``read1``)."""

    def __init__(self, raw: Any, inflater: Inflater) -> None:
        self._raw, self._inflater = raw, inflater
        self._pieces: Iterator[bytes] = iter(())
        self._buf = b""
        self._eof = False

    def read1(self, n: int) -> bytes:
        while not self._buf:
            piece = next(self._pieces, None)
            if piece is not None:
                self._buf = piece
                break
            if self._eof:
                return b""
            data = self._raw.read(_RAW_CHUNK)
            self._eof = not data
            self._pieces = self._inflater.inflate(data)
        out, self._buf = self._buf[:n], self._buf[n:]
        return out


class LogRecord(NamedTuple):
    """One record of a log file.

    Attributes:
        t_ns: Receive time, ns (Unix).
        kind: Message type (``MSG_*``).
        payload: The message's bytes.
        offset: Where the record starts in the (uncompressed) file, bytes.
    """

    t_ns: int
    kind: int
    payload: bytes
    offset: int

    @property
    def stream(self) -> str | None:
        """The stream the record's datagram came in (``"vision"``, ...), ``None`` for other types.

        Example:
            >>> LogRecord(0, MSG_TRACKER_2020, b"", 16).stream, LogRecord(0, MSG_VISION_2010, b"", 16).stream
            ('tracker', None)
        """
        return STREAM_OF_LOG_TYPE.get(self.kind)


class LogReader:
    r"""Iterate over the records of a log file (``.gz`` recognised by its magic bytes).

    The header is checked when the reader is made, on the first 16 bytes (of a ``.gz``
    file, of its first decompressed piece). Iterating yields :class:`LogRecord` values of
    types 0 to 5 in file order; index records, the index trailer and unknown types are
    skipped and counted in :attr:`skipped`, and a record whose time is out of line
    (see the module's docs) in :attr:`damaged`. A record cut short ends the iteration
    and sets :attr:`truncated` to a sentence naming its byte offset.

    Args:
        source: A path, or a binary file object open for reading (not closed by the reader).
        max_bytes: A ``.gz`` file's cap on what it decompresses to (:data:`MAX_LOG_BYTES`).
        max_ratio: A ``.gz`` file's cap on decompressed bytes per compressed byte (:data:`MAX_RATIO`).
        out_of_line: Seconds from its neighbours a record's time may be (:data:`OUT_OF_LINE`);
            ``None`` keeps every record.

    Raises:
        LogFormatError: For a wrong header or version, and (while iterating) for a payload
            size below 0 or above :data:`MAX_PAYLOAD`, or a broken gzip stream.
        LogTooLarge: A ``.gz`` file past a cap (while iterating, or at once for its first piece).
        OSError: When the file cannot be opened.

    Attributes:
        version: The file's format version.
        skipped: Counts of what was skipped, by ``"index"`` and ``"unknown type <n>"``.
        damaged: Records skipped for a time out of line.
        first_damaged: The byte offset of the first of them, or ``None``.
        truncated: ``None``, or what was cut short (``"record at byte 120 cut short: ..."``).

    Example:
        >>> import io
        >>> r = LogReader(io.BytesIO(HEADER + b"\x00\x00\x00\x01" + _RECORD.pack(5, 3, 4) + b"ab"))
        >>> list(r), r.truncated
        ([], 'record at byte 16 cut short: its payload has 2 of 4 bytes')
        >>> buf = io.BytesIO()
        >>> with LogWriter(buf) as w:
        ...     for t in [50, 51, 0, 52, 53, 54]:  # seconds; one record stamped 0
        ...         w.write(t * 10**9, MSG_REFEREE, b"")
        >>> r = LogReader(io.BytesIO(buf.getvalue()))
        >>> [rec.t_ns // 10**9 for rec in r], r.damaged, r.first_damaged
        ([50, 51, 52, 53, 54], 1, 48)
    """

    def __init__(
        self,
        source: str | os.PathLike[str] | IO[bytes],
        *,
        max_bytes: int = MAX_LOG_BYTES,
        max_ratio: float = MAX_RATIO,
        out_of_line: float | None = OUT_OF_LINE,
    ) -> None:
        own = open(source, "rb") if isinstance(source, str | os.PathLike) else None  # noqa: SIM115 - close()
        self._own: IO[bytes] | None = own
        raw: IO[bytes] = source if own is None else own  # type: ignore[assignment]
        self._out_of_line = None if out_of_line is None else round(out_of_line * _NS)
        self.skipped: dict[str, int] = {}
        self.damaged, self.first_damaged = 0, cast("int | None", None)
        self.truncated: str | None = None
        self._position = 0
        try:
            self._stream: Any = self._open(raw, Inflater(max_bytes, max_ratio))
            self.version = self._header()
        except BaseException:
            self.close()
            raise

    @staticmethod
    def _open(raw: IO[bytes], inflater: Inflater) -> Any:
        buffered: Any = raw if hasattr(raw, "peek") else io.BufferedReader(raw)
        if buffered.peek(2)[:2] == _GZIP_MAGIC:
            return _Gunzipped(buffered, inflater)
        return buffered

    def _read(self, n: int) -> bytes:
        try:
            return bytes(self._stream.read1(n))  # read1: a cut .gz file loses no data before the cut
        except (gzip.BadGzipFile, zlib.error, OSError) as exc:
            raise LogFormatError(self._position, f"broken gzip stream ({exc})") from None

    def _header(self) -> int:
        head = b""
        while len(head) < len(HEADER) + 4:
            more = self._read(len(HEADER) + 4 - len(head))
            if not more:
                break
            head += more
        version = check_header(head)
        self._position = len(head)
        return version

    def _skip(self, key: str) -> None:
        self.skipped[key] = self.skipped.get(key, 0) + 1

    def __iter__(self) -> Iterator[LogRecord]:
        """The records in file order (iterate once; a file the reader opened is closed at the end)."""
        try:
            records = self._records()
            yield from records if self._out_of_line is None else self._in_line(records, self._out_of_line)
        finally:
            self.close()

    def _in_line(self, records: Iterator[LogRecord], gap: int) -> Iterator[LogRecord]:
        """The records whose time is in line (the module's rule; ``gap`` ns), given LOOKAHEAD records late."""
        ahead: deque[LogRecord] = deque()
        last: int | None = None  # the time of the last record kept
        error: LogFormatError | None = None  # a damaged file: raised once the records before are given
        while True:
            rec: LogRecord | None = None
            try:
                ahead.append(rec := next(records))
            except StopIteration:
                pass
            except LogFormatError as exc:
                error = exc
            while len(ahead) > (LOOKAHEAD if rec is not None else 0):
                head = ahead.popleft()
                t = head.t_ns
                if (
                    (last is not None and abs(t - last) <= gap)
                    or (last is None and not ahead)
                    or 2 * sum(abs(t - other.t_ns) <= gap for other in ahead) > len(ahead)
                ):
                    last = t
                    yield head
                    continue
                self.damaged += 1
                self.first_damaged = head.offset if self.first_damaged is None else self.first_damaged
            if rec is None:
                break
        if error is not None:
            raise error

    def _records(self) -> Iterator[LogRecord]:
        buf = b""
        pos = 0  # in buf
        base = self._position  # file offset of buf[0]
        header_size = _RECORD.size
        unpack = _RECORD.unpack_from
        eof = False
        while True:
            if len(buf) - pos < header_size and not eof:
                more = self._read(_CHUNK)
                base += pos
                buf, pos = buf[pos:] + more, 0
                eof = not more
                continue
            available = len(buf) - pos
            if available == 0:
                break
            offset = base + pos
            if available < header_size:
                if available == _TRAILER_SIZE and buf.endswith(_TRAILER):
                    self._skip("index")
                else:
                    self.truncated = (
                        f"record at byte {offset} cut short: its header has {available} of 16 bytes"
                    )
                break
            t_ns, kind, size = unpack(buf, pos)
            if size < 0 or size > MAX_PAYLOAD:
                raise LogFormatError(
                    offset, f"record of type {kind}: payload size {size} is not in 0..{MAX_PAYLOAD}"
                )
            end = pos + header_size + size
            if end > len(buf) and not eof:
                while end > len(buf) and not eof:
                    more = self._read(max(_CHUNK, end - len(buf)))
                    eof = not more
                    base += pos
                    end -= pos
                    buf, pos = buf[pos:] + more, 0
                continue
            if end > len(buf):
                got = len(buf) - pos - header_size
                self.truncated = f"record at byte {offset} cut short: its payload has {got} of {size} bytes"
                break
            payload = buf[pos + header_size : end]
            pos = end
            if MSG_BLANK <= kind < MSG_INDEX:
                yield LogRecord(t_ns, kind, payload, offset)
            elif kind == MSG_INDEX:
                self._skip("index")
            else:
                self._skip(f"unknown type {kind}")
        self._position = base + pos

    def close(self) -> None:
        """Close the file if the reader opened it."""
        if self._own is not None:
            self._own.close()
            self._own = None

    def __enter__(self) -> LogReader:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()


class LogWriter:
    """Write a log file: the header, then one record per :meth:`write`; a context manager.

    A path is written atomically (to a temporary file renamed over it when the
    block ends without an error; see :func:`fuzzypass.util.atomic_open`), and
    gzip-compressed when its name ends in ``.gz``. A file object is written
    as it is (not closed). An exception leaving the block discards the file, so a
    recording stopped with Ctrl-C should catch ``KeyboardInterrupt`` inside the block.

    Args:
        target: A path, or a binary file object open for writing.
        index: Whether to end the file with an index (offsets of every record).

    Example:
        >>> import os, tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     with LogWriter(os.path.join(d, "game.log.gz")) as w:
        ...         w.write(7, MSG_TRACKER_2020, b"t")
        ...     with LogReader(os.path.join(d, "game.log.gz")) as r:
        ...         [rec.payload for rec in r]
        [b't']
    """

    def __init__(self, target: str | os.PathLike[str] | IO[bytes], *, index: bool = False) -> None:
        self._target = target
        self._index = index
        self._offsets: list[int] = []
        self._position = 0
        self._stack = contextlib.ExitStack()
        self._out: IO[bytes] | None = None

    def __enter__(self) -> LogWriter:
        if isinstance(self._target, str | os.PathLike):
            fh = self._stack.enter_context(atomic_open(self._target))
            if str(self._target).endswith(".gz"):
                gz: Any = gzip.GzipFile(fileobj=fh, mode="wb", mtime=0)
                fh = self._stack.enter_context(gz)
        else:
            fh = self._target
        self._out = fh
        self._put(HEADER + _VERSION.pack(VERSION))
        return self

    def _put(self, data: bytes) -> None:
        assert self._out is not None, "use LogWriter in a with block"
        self._out.write(data)
        self._position += len(data)

    def write(self, t_ns: int, kind: int, payload: bytes) -> None:
        """Append one record.

        Args:
            t_ns: Receive time, ns.
            kind: Message type (``MSG_*``).
            payload: The message's bytes (at most :data:`MAX_PAYLOAD`).

        Raises:
            ValueError: For a payload above :data:`MAX_PAYLOAD`.
        """
        if len(payload) > MAX_PAYLOAD:
            raise ValueError(f"payload: {len(payload)} bytes is above {MAX_PAYLOAD}")
        self._offsets.append(self._position)
        self._put(_RECORD.pack(t_ns, kind, len(payload)) + bytes(payload))

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        try:
            if exc_type is None and self._index:
                start = self._position
                body = b"".join(struct.pack(">q", o) for o in self._offsets)
                self._put(_RECORD.pack(0, MSG_INDEX, len(body)) + body)
                self._put(struct.pack(">q", self._position - start) + _TRAILER)
        finally:
            self._stack.__exit__(exc_type, exc, tb)
            self._out = None
