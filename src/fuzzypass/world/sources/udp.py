"""UDP endpoints of the league's streams: join a multicast group or bind a unicast port, and drain it.

An address is ``HOST:PORT`` (:class:`Address`, read by :func:`parse_address`; both live
beside the table of streams, :mod:`.streams`, and are named here too). A multicast
``HOST`` (224.0.0.0/4) is joined on the interface given (``--interface``; the
system's choice when ``None``) with the port bound for every address, so several
programs on one machine share the group, as the league's tools do. Any other ``HOST`` is bound as is: a
unicast or loopback address, which is what the tests use (``127.0.0.1``).

A :class:`Receiver` reads every socket without blocking and hands back the
datagrams waiting, oldest first, so its caller can act on the newest and count
the rest instead of queueing work. A poll reads at most ``max_datagrams``
datagrams and for at most ``max_seconds`` (the sockets in turn, a chunk each), so
a flood never keeps the caller from deciding; what it leaves waits in the
kernel's buffer, whose overflow the kernel counts (``SO_RXQ_OVFL``, the
``kernel_drops`` count). Each datagram's time is the kernel's arrival time
(``SO_TIMESTAMPNS``; ``time.time_ns()`` at the read where the platform has
neither it nor ``recvmsg``), so the time a datagram waited in the buffer counts
in every latency measured from it.

Each stream is locked onto a sender by content (:class:`.senders.SenderLock`):
only a sender whose datagrams decode as the stream's message is used, a silent
one loses the lock after a second, and the datagrams of the others are counted
as ``unknown_source`` (refused). :meth:`Receiver.senders_text` names the
senders of a stream when more than one sent its message.

Example:
    >>> parse_address("224.5.23.2:10006"), parse_address("127.0.0.1:9")
    (Address(host='224.5.23.2', port=10006), Address(host='127.0.0.1', port=9))
    >>> parse_address("[::1]:10003").host, is_multicast("224.5.23.1"), is_multicast("127.0.0.1")
    ('::1', True, False)
    >>> parse_address("vision")
    Traceback (most recent call last):
    ...
    ValueError: 'vision': expected HOST:PORT, e.g. 224.5.23.2:10006
"""

from __future__ import annotations

import contextlib
import ipaddress
import selectors
import socket
import struct
import sys
import time
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import NamedTuple

from fuzzypass.world.sources.senders import SenderLock
from fuzzypass.world.sources.streams import STREAMS, Address, parse_address

__all__ = [
    "MAX_DATAGRAM",
    "Address",
    "Datagram",
    "Receiver",
    "Sender",
    "check_of",
    "is_loopback",
    "is_multicast",
    "open_socket",
    "parse_address",
]

#: The largest datagram read (UDP's limit); a longer one cannot arrive.
MAX_DATAGRAM = 65535

_LINUX = sys.platform.startswith("linux")
#: The kernel's arrival time of each datagram (``struct timespec``) and its drop counter (``u32``):
#: the socket options, which Python names on no platform, by their Linux numbers.
SO_TIMESTAMPNS: int | None = getattr(socket, "SO_TIMESTAMPNS", 35 if _LINUX else None)
SO_RXQ_OVFL: int | None = getattr(socket, "SO_RXQ_OVFL", 40 if _LINUX else None)
_TIMESPEC = struct.Struct("@qq")
_U32 = struct.Struct("@I")
#: Room for both control messages (``CMSG_SPACE(16) + CMSG_SPACE(4)``, generously).
_ANCILLARY = 64
#: Datagrams read from one socket before the next socket's turn.
_CHUNK = 256
#: The receive buffer asked for, bytes (Linux doubles it). It holds well over a second of a real
#: stream (SSL-Vision's packets are a few kB, 4 cameras at 60 Hz), and bounds how long a datagram
#: can wait behind a flood: a full buffer of small datagrams is read in tens of milliseconds.
RECEIVE_BUFFER = 1 << 18
#: Datagrams read from a locked stream's watch socket a poll, and its buffer (bytes).
_WATCH_READ = 32
_WATCH_BUFFER = 1 << 15


class Datagram(NamedTuple):
    """One datagram: its stream's name, its bytes, its sender and its arrival time (Unix ns, the kernel's)."""

    stream: str
    data: bytes
    sender: tuple[str, int]
    t_recv_ns: int


def _ip(host: str) -> ipaddress.IPv4Address | ipaddress.IPv6Address | None:
    try:
        return ipaddress.ip_address(host)
    except ValueError:
        return None


def is_multicast(host: str) -> bool:
    """Whether ``host`` is a multicast address."""
    ip = _ip(host)
    return ip is not None and ip.is_multicast


def is_loopback(host: str) -> bool:
    """Whether ``host`` is a loopback address or ``localhost``."""
    if host.lower() in ("localhost", "localhost."):
        return True
    ip = _ip(host)
    return ip is not None and ip.is_loopback


def open_socket(address: Address, interface: str | None = None) -> socket.socket:
    """A non-blocking UDP socket that receives ``address``'s datagrams.

    Args:
        address: A multicast group and port (joined), or a local address and port (bound).
        interface: The local address of the network interface that joins a group.

    Raises:
        OSError: The port cannot be bound or the group cannot be joined (the message says which).
    """
    family = socket.AF_INET6 if ":" in address.host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_DGRAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        if is_multicast(address.host):
            if hasattr(socket, "SO_REUSEPORT"):
                sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
            sock.bind(("", address.port))
            if family == socket.AF_INET:
                local = socket.inet_aton(interface) if interface else struct.pack("!I", socket.INADDR_ANY)
                mreq = socket.inet_aton(address.host) + local
                sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
            else:
                index = socket.if_nametoindex(interface) if interface else 0
                mreq = socket.inet_pton(socket.AF_INET6, address.host) + struct.pack("@I", index)
                sock.setsockopt(socket.IPPROTO_IPV6, socket.IPV6_JOIN_GROUP, mreq)
        else:
            sock.bind((address.host, address.port))
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECEIVE_BUFFER)
        for option in (SO_TIMESTAMPNS, SO_RXQ_OVFL):
            if option is not None:
                with contextlib.suppress(OSError):  # not this platform's: the read's clock, no drop counter
                    sock.setsockopt(socket.SOL_SOCKET, option, 1)
        sock.setblocking(False)
    except OSError as exc:
        sock.close()
        what = "join" if is_multicast(address.host) else "bind"
        raise OSError(exc.errno, f"cannot {what} {address} ({exc.strerror or exc})") from None
    return sock


def check_of(stream: str) -> Callable[[bytes], str | None]:
    r"""A stream's message check: ``None`` when the bytes decode as its message, else the error's kind.

    Streams outside the table (:data:`.streams.STREAMS`) take any bytes. Needs the ``ssl`` extra
    for the table's streams.

    Example:
        >>> check = check_of("vision")
        >>> check(b"\xff garbage"), check_of("elsewhere")(b"anything")
        ('malformed', None)
    """
    if stream not in STREAMS:
        return lambda data: None
    from fuzzypass.world.sources.ssl_decode import PacketError

    decode = STREAMS[stream].decode_function()

    def check(data: bytes) -> str | None:
        try:
            decode(data)
        except PacketError as exc:
            return exc.kind
        return None

    return check


@dataclass
class Receiver:
    """The sockets of the streams, read without blocking, each stream locked onto a sender by content.

    Attributes:
        streams: Stream name (``"vision"``, ``"tracker"``, ``"referee"``) to its address.
        interface: The interface that joins multicast groups.
        lock_source: Lock each stream onto a sender whose datagrams decode as its message
            (``False``: every sender's datagrams are used).
        counts: ``unknown_source`` (datagrams of refused senders), ``kernel_drops`` (datagrams the
            kernel dropped, its buffer full) and the datagrams used, per stream.
        max_datagrams: Datagrams one poll reads at most.
        max_seconds: Seconds one poll reads for at most (after its wait).
        checks: A message check per stream (:func:`check_of`'s when not given).

    Example:
        >>> r = Receiver({"vision": Address("127.0.0.1", 0)}, checks={"vision": lambda d: None})
        >>> with Sender() as s:
        ...     s.send(b"one", r.bound("vision"))
        >>> [d.data for d in r.poll(1.0)], r.counts["kernel_drops"]
        ([], 0)
        >>> r.close()
    """

    streams: dict[str, Address]
    interface: str | None = None
    lock_source: bool = True
    counts: dict[str, int] = field(default_factory=dict)
    max_datagrams: int = 4096
    max_seconds: float = 0.01
    checks: dict[str, Callable[[bytes], str | None]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._selector = selectors.DefaultSelector()
        self._sockets: dict[str, socket.socket] = {}
        self.locks: dict[str, SenderLock] = {}
        self._overflow: dict[str, int] = {}
        self._taken: Counter[str] = Counter()
        self._buffer = bytearray(MAX_DATAGRAM)
        self._watch: dict[str, socket.socket] = {}
        self._watch_drops: dict[str, int] = {}
        self._connected: dict[str, tuple[str, int]] = {}
        try:
            for name, address in self.streams.items():
                sock = open_socket(address, self.interface)
                self._sockets[name] = sock
                self._selector.register(sock, selectors.EVENT_READ, name)
                if self.lock_source:
                    self.locks[name] = SenderLock(self.checks.get(name) or check_of(name))
        except OSError:
            self.close()
            raise
        self.counts.setdefault("unknown_source", 0)
        self.counts.setdefault("kernel_drops", 0)

    def bound(self, stream: str) -> Address:
        """The local address a stream's socket is bound to (its port, when 0 was asked for)."""
        host, port = self._sockets[stream].getsockname()[:2]
        return Address(str(host), int(port))

    def poll(self, timeout: float | None) -> list[Datagram]:
        """The datagrams waiting, oldest first per stream (waits up to ``timeout`` s; a bounded batch)."""
        out: list[Datagram] = []
        ready = [str(key.data) for key, _ in self._selector.select(timeout)]
        deadline = time.perf_counter() + self.max_seconds
        budget = self.max_datagrams
        while ready and budget > 0:
            still = []
            for name in ready:
                n = min(_CHUNK, budget)
                got = self._read(name, n, out)
                budget -= got
                if got == n:
                    still.append(name)
            ready = still
            if time.perf_counter() >= deadline:
                break
        for name, watch in self._watch.items():
            self._read(name, _WATCH_READ, out, watch)
        now = time.time_ns()
        for name, lock in self.locks.items():
            self._use(name, lock.tick(now), None, out)
            if lock.locked is not None and lock.locked != self._connected.get(name):
                self._follow(name, lock.locked)
        refused = sum(lock.refused for lock in self.locks.values())
        self.counts["unknown_source"] = refused + sum(self._watch_drops.values())
        self.counts["kernel_drops"] = sum(self._overflow.values())
        return out

    def _follow(self, name: str, sender: tuple[str, int]) -> None:
        """Let the kernel filter a locked stream: its socket connected to the sender, the others' to a watch.

        A connected UDP socket receives only its peer's datagrams, so a flood from any other sender
        costs this process nothing; a second socket on the same address (the watch) receives the
        rest, read :data:`_WATCH_READ` a poll (a second real sender is still seen and reported, a
        silent sender's successor still found); what it cannot hold the kernel drops and counts,
        as refused.
        """
        sock = self._sockets[name]
        try:
            if name not in self._watch:
                group = is_multicast(self.streams[name].host)
                watch = open_socket(self.streams[name] if group else self.bound(name), self.interface)
                watch.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, _WATCH_BUFFER)
                self._watch[name] = watch
            sock.connect(sender)
        except OSError:  # no kernel filter here: the lock alone refuses the others
            return
        self._connected[name] = sender

    def _read(self, name: str, n: int, out: list[Datagram], watch: socket.socket | None = None) -> int:
        """Read up to ``n`` datagrams of one stream (of its watch) into ``out``; how many were read."""
        sock = self._sockets[name] if watch is None else watch
        lock = self.locks.get(name)
        stamped = hasattr(sock, "recvmsg_into")
        buf = self._buffer
        view = memoryview(buf)
        for i in range(n):
            try:
                if stamped:  # into one buffer: a refused datagram is never copied
                    size, ancillary, _, sender = sock.recvmsg_into([buf], _ANCILLARY)
                    data: bytes | memoryview = view[:size]
                    t = self._kernel_time(
                        name, ancillary, self._overflow if watch is None else self._watch_drops
                    )
                else:  # pragma: no cover - platforms without recvmsg
                    data, sender = sock.recvfrom(MAX_DATAGRAM)
                    t = time.time_ns()
            except (BlockingIOError, InterruptedError):
                return i
            except OSError:  # e.g. ICMP errors reported on the socket: not a datagram
                return i
            address = (str(sender[0]), int(sender[1]))
            if watch is not None and lock is not None and address == lock.locked:
                continue  # a group's datagram the connected socket has too
            if lock is None:
                self._use(name, [(bytes(data), t)], address, out)
            else:
                self._use(name, lock.take(data, address, t), lock.locked, out)
        return n

    def _kernel_time(self, name: str, ancillary: list[tuple[int, int, bytes]], drops: dict[str, int]) -> int:
        """The kernel's arrival time in control messages (ns; now without); the drop count to ``drops``."""
        t = 0
        for level, kind, payload in ancillary:
            if level != socket.SOL_SOCKET:
                continue
            if kind == SO_TIMESTAMPNS and len(payload) >= _TIMESPEC.size:
                sec, nsec = _TIMESPEC.unpack_from(payload)
                t = sec * 1_000_000_000 + nsec
            elif kind == SO_RXQ_OVFL and len(payload) >= _U32.size:
                drops[name] = _U32.unpack_from(payload)[0]
        return t or time.time_ns()

    def _use(
        self, name: str, got: list[tuple[bytes, int]], sender: tuple[str, int] | None, out: list[Datagram]
    ) -> None:
        if got:
            self.counts[name] = self.counts.get(name, 0) + len(got)
            lock = self.locks.get(name)
            who = sender or (lock.locked if lock is not None and lock.locked else ("", 0))
            out.extend(Datagram(name, data, who, t) for data, t in got)

    def take_dropped(self) -> Counter[str]:
        """The datagrams dropped since the last call, by kind.

        ``unknown_source`` (refused senders), ``kernel`` (the kernel's drops) and the kinds of the
        datagrams that failed the check before a stream was locked (``malformed``, ``wrong_type``, ...).
        """
        now: Counter[str] = Counter()
        for lock in self.locks.values():
            now.update(lock.kinds)
        now["unknown_source"] = self.counts["unknown_source"]
        now["kernel"] = self.counts["kernel_drops"]
        delta = now - self._taken
        self._taken = now
        return delta

    def senders_text(self) -> str:
        """A line per stream that more than one sender sent its message to, naming them ('' when none).

        Example:
            >>> r = Receiver({"vision": Address("127.0.0.1", 0)})
            >>> r.senders_text()
            ''
            >>> r.close()
        """
        lines = []
        for name, lock in self.locks.items():
            rep = lock.report()
            if rep["locked"] is None or not rep["others"]:
                continue
            others = ", ".join(f"{o['address']} ({o['datagrams']} datagrams)" for o in rep["others"][:4])
            more = len(rep["others"]) - 4
            lines.append(
                f"{name}: {1 + len(rep['others'])} senders of {name} packets: used {rep['locked']}, "
                f"refused {others}{f' and {more} more' if more > 0 else ''}\n"
            )
        return "".join(lines)

    def close(self) -> None:
        """Close every socket."""
        for sock in self._sockets.values():
            self._selector.unregister(sock)
            sock.close()
        for sock in self._watch.values():
            sock.close()
        self._sockets.clear()
        self._watch.clear()
        self._selector.close()

    def __enter__(self) -> Receiver:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class Sender:
    """Datagrams to fixed addresses (``--out`` decisions, ``replay --send`` packets).

    Example:
        >>> with Sender() as s:
        ...     s.send(b"x", Address("127.0.0.1", 9))
    """

    def __init__(self) -> None:
        self._sockets: dict[int, socket.socket] = {}
        self.errors = 0

    def send(self, data: bytes, address: Address) -> None:
        """Send one datagram; a send error (no listener, a full buffer) is counted in ``errors``."""
        family = socket.AF_INET6 if ":" in address.host else socket.AF_INET
        sock = self._sockets.get(family)
        if sock is None:
            sock = self._sockets[family] = socket.socket(family, socket.SOCK_DGRAM)
            sock.setblocking(False)
        try:
            sock.sendto(data, (address.host, address.port))
        except OSError:
            self.errors += 1

    def close(self) -> None:
        """Close the sockets."""
        for sock in self._sockets.values():
            sock.close()
        self._sockets.clear()

    def __enter__(self) -> Sender:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def streams_of(pairs: Iterable[tuple[str, str | None]]) -> dict[str, Address]:
    """The streams given as ``(name, "HOST:PORT" or None)``, the ``None`` ones left out.

    Example:
        >>> streams_of([("vision", "127.0.0.1:10006"), ("tracker", None)])
        {'vision': Address(host='127.0.0.1', port=10006)}
    """
    return {name: parse_address(text) for name, text in pairs if text is not None}
