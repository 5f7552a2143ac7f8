"""UDP endpoints of the league's streams: join a multicast group or bind a unicast port, and drain it.

An address is ``HOST:PORT`` (:class:`Address`, read by :func:`parse_address`; both live
beside the table of streams, :mod:`.streams`, and are named here too). A multicast
``HOST`` (224.0.0.0/4) is joined on the interface given (``--interface``; the
system's choice when ``None``) with the port bound for every address, so several
programs on one machine share the group, as the league's tools do. Any other ``HOST`` is bound as is: a
unicast or loopback address, which is what the tests use (``127.0.0.1``).

A :class:`Receiver` reads every socket without blocking and hands back all
datagrams waiting, oldest first, so its caller can act on the newest and count
the rest instead of queueing work. It locks each stream onto the first sender
it hears (several senders may share a group); datagrams from other senders
are counted as ``unknown_source`` and dropped.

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

import ipaddress
import selectors
import socket
import struct
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import NamedTuple

from fuzzypass.world.sources.streams import Address, parse_address

__all__ = [
    "MAX_DATAGRAM",
    "Address",
    "Datagram",
    "Receiver",
    "Sender",
    "is_loopback",
    "is_multicast",
    "open_socket",
    "parse_address",
]

#: The largest datagram read (UDP's limit); a longer one cannot arrive.
MAX_DATAGRAM = 65535


class Datagram(NamedTuple):
    """One datagram: its stream's name, its bytes, its sender and its receive time (``time.time_ns``)."""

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
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 21)
        sock.setblocking(False)
    except OSError as exc:
        sock.close()
        what = "join" if is_multicast(address.host) else "bind"
        raise OSError(exc.errno, f"cannot {what} {address} ({exc.strerror or exc})") from None
    return sock


@dataclass
class Receiver:
    """The sockets of the streams, read without blocking.

    Attributes:
        streams: Stream name (``"vision"``, ``"tracker"``, ``"referee"``) to its address.
        interface: The interface that joins multicast groups.
        lock_source: Lock each stream onto its first sender.
        counts: ``unknown_source`` (datagrams from another sender) and ``received`` per stream.
    """

    streams: dict[str, Address]
    interface: str | None = None
    lock_source: bool = True
    counts: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._selector = selectors.DefaultSelector()
        self._sockets: dict[str, socket.socket] = {}
        self._senders: dict[str, tuple[str, int]] = {}
        try:
            for name, address in self.streams.items():
                sock = open_socket(address, self.interface)
                self._sockets[name] = sock
                self._selector.register(sock, selectors.EVENT_READ, name)
        except OSError:
            self.close()
            raise
        self.counts.setdefault("unknown_source", 0)

    def bound(self, stream: str) -> Address:
        """The local address a stream's socket is bound to (its port, when 0 was asked for)."""
        host, port = self._sockets[stream].getsockname()[:2]
        return Address(str(host), int(port))

    def poll(self, timeout: float | None) -> list[Datagram]:
        """Every datagram waiting on any stream, oldest first per stream (waits up to ``timeout`` s)."""
        out: list[Datagram] = []
        for key, _ in self._selector.select(timeout):
            name = str(key.data)
            sock = self._sockets[name]
            while True:
                try:
                    data, sender = sock.recvfrom(MAX_DATAGRAM)
                except (BlockingIOError, InterruptedError):
                    break
                except OSError:  # e.g. ICMP errors reported on the socket: not a datagram
                    break
                t = time.time_ns()
                sender = (str(sender[0]), int(sender[1]))
                if self.lock_source:
                    first = self._senders.setdefault(name, sender)
                    if first != sender:
                        self.counts["unknown_source"] += 1
                        continue
                self.counts[name] = self.counts.get(name, 0) + 1
                out.append(Datagram(name, data, sender, t))
        return out

    def close(self) -> None:
        """Close every socket."""
        for sock in self._sockets.values():
            self._selector.unregister(sock)
            sock.close()
        self._sockets.clear()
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
