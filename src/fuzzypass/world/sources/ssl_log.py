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
from collections.abc import Iterator
from types import TracebackType
from typing import IO, Any, NamedTuple

from fuzzypass.util import atomic_open
from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE, STREAMS

__all__ = [
    "HEADER",
    "KIND_NAMES",
    "MAX_PAYLOAD",
    "MSG_BLANK",
    "MSG_INDEX",
    "MSG_REFEREE",
    "MSG_TRACKER_2020",
    "MSG_UNKNOWN",
    "MSG_VISION_2010",
    "MSG_VISION_2014",
    "VERSION",
    "LogFormatError",
    "LogReader",
    "LogRecord",
    "LogWriter",
]

HEADER = b"SSL_LOG_FILE"
"""The first 12 bytes of every log file."""
VERSION = 1
"""The format version this module reads and writes."""
MAX_PAYLOAD = 16 * 1024 * 1024
"""The largest payload accepted, bytes (a datagram is at most 64 KiB; more is a broken file)."""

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
_GZIP_MAGIC = b"\x1f\x8b"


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

    The header is checked when the reader is made. Iterating yields
    :class:`LogRecord` values of types 0 to 5 in file order; index records, the
    index trailer and unknown types are skipped and counted in
    :attr:`skipped`. A record cut short ends the iteration and sets
    :attr:`truncated` to a sentence naming its byte offset.

    Args:
        source: A path, or a binary file object open for reading (not closed by the reader).

    Raises:
        LogFormatError: For a wrong header or version, and (while iterating) for a payload
            size below 0 or above :data:`MAX_PAYLOAD`, or a broken gzip stream.
        OSError: When the file cannot be opened.

    Attributes:
        version: The file's format version.
        skipped: Counts of what was skipped, by ``"index"`` and ``"unknown type <n>"``.
        truncated: ``None``, or what was cut short (``"record at byte 120 cut short: ..."``).

    Example:
        >>> import io
        >>> r = LogReader(io.BytesIO(HEADER + b"\x00\x00\x00\x01" + _RECORD.pack(5, 3, 4) + b"ab"))
        >>> list(r), r.truncated
        ([], 'record at byte 16 cut short: its payload has 2 of 4 bytes')
    """

    def __init__(self, source: str | os.PathLike[str] | IO[bytes]) -> None:
        self._own: IO[bytes] | None = None
        if isinstance(source, str | os.PathLike):
            raw: IO[bytes] = open(source, "rb")  # noqa: SIM115 - closed by close()
            self._own = raw
        else:
            raw = source
        try:
            self._stream: Any = self._open(raw)
            self.skipped: dict[str, int] = {}
            self.truncated: str | None = None
            self.version = self._header()
        except BaseException:
            self.close()
            raise

    @staticmethod
    def _open(raw: IO[bytes]) -> Any:
        buffered: Any = raw if hasattr(raw, "peek") else io.BufferedReader(raw)
        if buffered.peek(2)[:2] == _GZIP_MAGIC:
            return gzip.GzipFile(fileobj=buffered, mode="rb")
        return buffered

    def _read(self, n: int) -> bytes:
        try:
            return bytes(self._stream.read1(n))  # read1: a cut .gz file loses no data before the cut
        except EOFError:  # a .gz file cut short
            return b""
        except (gzip.BadGzipFile, zlib.error, OSError) as exc:
            raise LogFormatError(self._position, f"broken gzip stream ({exc})") from None

    def _header(self) -> int:
        self._position = 0
        head = b""
        while len(head) < len(HEADER) + 4:
            more = self._read(len(HEADER) + 4 - len(head))
            if not more:
                break
            head += more
        if head[: len(HEADER)] != HEADER:
            raise LogFormatError(0, f"not an SSL log file (starts with {head[: len(HEADER)]!r})")
        if len(head) < len(HEADER) + 4:
            raise LogFormatError(len(HEADER), "the file ends inside its format version")
        (version,) = _VERSION.unpack_from(head, len(HEADER))
        if version != VERSION:
            raise LogFormatError(
                len(HEADER), f"unknown format version {version} (this reader knows {VERSION})"
            )
        self._position = len(head)
        return int(version)

    def _skip(self, key: str) -> None:
        self.skipped[key] = self.skipped.get(key, 0) + 1

    def __iter__(self) -> Iterator[LogRecord]:
        """The records in file order (iterate once; a file the reader opened is closed at the end)."""
        try:
            yield from self._records()
        finally:
            self.close()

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
