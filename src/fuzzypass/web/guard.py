"""The server's connections under hostile traffic: timeouts, a connection cap, room for files.

uvicorn times out an idle keep-alive connection, but not a request head that
never ends, a body that stops coming or a client that stops reading. Its HTTP
protocol here (:func:`guarded_protocol`, a subclass of uvicorn's ``httptools``
protocol) adds, with the figures of :class:`Shedding`:

- a **header timeout**: a request head must be complete within
  ``header_timeout`` seconds of the connection (or of the previous answer on a
  kept-alive one), however slowly its bytes come (a slow-loris client);
- a **body timeout**: a body that the app is reading must not go
  ``body_timeout`` seconds without a byte;
- a **write timeout**: a connection whose send buffer stays full for
  ``write_timeout`` seconds (a client that stopped reading) is dropped;
- a **connection cap**: at most ``max_connections`` open, lowered to fit the
  process's open-file limit with ``reserve_files`` descriptors to spare (for
  the worker pipes, logs, uploads and static files). A connection over the cap
  first closes the oldest one that is waiting for a request (idle or still
  sending its head); when none is, it is answered 503 and closed at once.

Example:
    >>> s = Shedding(max_connections=100, reserve_files=10)
    >>> s.connection_cap(open_files=20, file_limit=1024), s.connection_cap(open_files=20, file_limit=100)
    (100, 70)
"""

from __future__ import annotations

import asyncio
import contextlib
import os
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

__all__ = ["SHED_BODY", "Shedding", "guarded_protocol", "open_files"]

#: The answer to a connection over the cap (written before its request is read).
SHED_BODY = b'{"detail":"the server is at its connection limit; try again shortly"}'
_SHED = (
    b"HTTP/1.1 503 Service Unavailable\r\ncontent-type: application/json\r\nretry-after: 1\r\n"
    b"connection: close\r\ncontent-length: " + str(len(SHED_BODY)).encode() + b"\r\n\r\n" + SHED_BODY
)


@dataclass(frozen=True)
class Shedding:
    """What the server sheds: its timeouts (seconds) and its connection cap.

    Attributes:
        header_timeout: Longest time to a complete request head.
        body_timeout: Longest time a request body being read goes without a byte.
        keep_alive: Longest idle time of a kept-alive connection between requests.
        write_timeout: Longest time a connection's send buffer may stay full.
        max_connections: Most connections open at once (before the open-file limit lowers it).
        reserve_files: File descriptors kept free of connections.
    """

    header_timeout: float = 10.0
    body_timeout: float = 30.0
    keep_alive: float = 5.0
    write_timeout: float = 10.0
    max_connections: int = 1000
    reserve_files: int = 64

    def connection_cap(self, open_files: int, file_limit: int) -> int:
        """Connections allowed with ``open_files`` descriptors open and a limit of ``file_limit`` (>= 1)."""
        return max(1, min(self.max_connections, file_limit - open_files - self.reserve_files))


def open_files() -> int:
    """How many file descriptors this process has open (0 where ``/proc/self/fd`` is missing).

    Example:
        >>> open_files() >= 0
        True
    """
    try:
        return len(os.listdir("/proc/self/fd"))
    except OSError:
        return 0


def _file_limit() -> int:
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_NOFILE)[0]
    except (ImportError, OSError, ValueError):
        return 1 << 20
    return soft if soft != resource.RLIM_INFINITY else 1 << 20


def guarded_protocol(shedding: Shedding, extra_files: int = 0) -> type[HttpToolsProtocol]:
    """The HTTP protocol of uvicorn with ``shedding``'s timeouts and cap (a new class, with its own count).

    The cap is worked out now, from the descriptors open now plus ``extra_files`` that
    will be (the worker processes' pipes, say).

    Example:
        >>> cls = guarded_protocol(Shedding(max_connections=50))
        >>> cls.cap <= 50, cls.shedding.header_timeout
        (True, 10.0)
    """
    cap = shedding.connection_cap(open_files() + extra_files, _file_limit())
    return type(
        "GuardedHttpProtocol", (_Guarded,), {"shedding": shedding, "cap": cap, "waiting": OrderedDict()}
    )


class _Guarded(HttpToolsProtocol):
    """The protocol's timers and cap; the class made by :func:`guarded_protocol` holds the figures."""

    shedding: Shedding
    cap: int
    waiting: OrderedDict[Any, None]  # connections waiting for a request head, oldest first

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._timers: dict[str, asyncio.TimerHandle] = {}
        self._in_body = False

    def _arm(self, name: str, seconds: float, fire: Any) -> None:
        self._disarm(name)
        self._timers[name] = self.loop.call_later(seconds, fire)

    def _disarm(self, name: str) -> None:
        timer = self._timers.pop(name, None)
        if timer is not None:
            timer.cancel()

    def _wait_for_head(self) -> None:
        self.waiting[self] = None
        self._arm("header", self.shedding.header_timeout, self._close)

    def _close(self) -> None:
        self.waiting.pop(self, None)
        if self.transport is not None and not self.transport.is_closing():
            self.transport.close()

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        """Count the connection in; over the cap the oldest waiting one goes, else this one (503)."""
        super().connection_made(transport)
        if len(self.connections) > self.cap:
            oldest = next(iter(self.waiting), None)
            if oldest is None:
                self.connections.discard(self)
                with contextlib.suppress(Exception):
                    transport.write(_SHED)
                transport.close()
                return
            oldest._close()
        self._wait_for_head()

    def connection_lost(self, exc: Exception | None) -> None:
        """Stop the timers and count the connection out."""
        for name in list(self._timers):
            self._disarm(name)
        self.waiting.pop(self, None)
        super().connection_lost(exc)

    def data_received(self, data: bytes) -> None:
        """Feed the parser; a byte of a body being read restarts the body timeout."""
        if self._in_body:
            self._arm("body", self.shedding.body_timeout, self._body_timeout)
        super().data_received(data)

    def on_headers_complete(self) -> None:
        """The head is in: no header timeout; the body timeout runs until the message ends."""
        self._disarm("header")
        self.waiting.pop(self, None)
        self._in_body = True
        self._arm("body", self.shedding.body_timeout, self._body_timeout)
        super().on_headers_complete()

    def on_message_complete(self) -> None:
        """The body is in: no body timeout."""
        self._in_body = False
        self._disarm("body")
        super().on_message_complete()

    def _body_timeout(self) -> None:
        if self.flow is not None and self.flow.read_paused:  # the app is not reading: not the client's wait
            self._arm("body", self.shedding.body_timeout, self._body_timeout)
        else:
            self._close()

    def on_response_complete(self) -> None:
        """An answer is sent: the connection waits for the next head (the keep-alive and header timeouts)."""
        super().on_response_complete()
        if not self.transport.is_closing() and (self.cycle is None or self.cycle.response_complete):
            self._wait_for_head()

    def pause_writing(self) -> None:
        """The send buffer is full: the write timeout starts."""
        super().pause_writing()
        self._arm("write", self.shedding.write_timeout, self._write_timeout)

    def resume_writing(self) -> None:
        """The send buffer drained: no write timeout."""
        self._disarm("write")
        super().resume_writing()

    def _write_timeout(self) -> None:
        self.waiting.pop(self, None)
        if self.transport is not None:
            self.transport.abort()  # close() would wait for the buffer to drain, which it never does
