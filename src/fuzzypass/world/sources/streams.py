"""The league's streams in one table: name, default address, log record type, decoder and handler.

Every fact about a stream that more than one place needs is an entry of
:data:`STREAMS`: the socket code (:mod:`.udp`), the log files (:mod:`.ssl_log`),
the decision loop (:class:`fuzzypass.decisions.Decider`), the recorded games
(:mod:`fuzzypass.games`, :mod:`fuzzypass.replay_many`), the live page and the
command line all read it. The wire facts behind the numbers are in
``docs/ssl.md``.

A :class:`Stream` names its decoder (a function of
:mod:`.ssl_decode`, which needs the ``ssl`` extra) and its handler (the method of
:class:`fuzzypass.world.live.WorldModel` that takes its frames) by name, so this
table imports neither protobuf nor the world model. Geometry has no socket of its
own: SSL-Vision sends it in the vision stream's packets, so its entry is
*carried* by ``"vision"`` (same address, same log records, same decoder; the
second item of what the decoder gives). The streams with their own sockets and
log records are :data:`WIRES`.

Adding a packet kind is one entry here, its decoder in :mod:`.ssl_decode` and its
handler on the world model.

Example:
    >>> STREAMS["referee"].address, STREAMS["referee"].log_type, STREAMS["referee"].handler
    (Address(host='224.5.23.1', port=10003), 3, 'on_referee')
    >>> WIRES, STREAM_OF_LOG_TYPE[4], [s.name for s in carried_by("vision")]
    (('vision', 'tracker', 'referee'), 'vision', ['geometry', 'vision'])
    >>> frame_streams(["vision", "tracker", "referee"]), frame_streams(["vision", "referee"])
    (('tracker',), ('vision',))
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, NamedTuple

__all__ = [
    "STREAMS",
    "STREAM_OF_LOG_TYPE",
    "WIRES",
    "Address",
    "Stream",
    "StreamAddressError",
    "carried_by",
    "frame_streams",
    "parse_address",
    "stream_addresses",
]


class Address(NamedTuple):
    """A host and a port.

    Example:
        >>> str(Address("224.5.23.2", 10006)), str(Address("::1", 10003))
        ('224.5.23.2:10006', '[::1]:10003')
    """

    host: str
    port: int

    def __str__(self) -> str:
        return f"[{self.host}]:{self.port}" if ":" in self.host else f"{self.host}:{self.port}"


def parse_address(text: str) -> Address:
    """``HOST:PORT`` (``[v6]:PORT`` for IPv6) as an :class:`Address`.

    Args:
        text: The address as given on the command line.

    Returns:
        The host (brackets removed) and the port.

    Raises:
        ValueError: Without a port, or with a port outside 1..65535, naming the text.

    Example:
        >>> parse_address("224.5.23.2:10006"), parse_address("[::1]:10003").host
        (Address(host='224.5.23.2', port=10006), '::1')
        >>> parse_address("vision")
        Traceback (most recent call last):
        ...
        ValueError: 'vision': expected HOST:PORT, e.g. 224.5.23.2:10006
    """
    host, sep, port = text.strip().rpartition(":")
    host = host.strip("[]")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"{text!r}: expected HOST:PORT, e.g. 224.5.23.2:10006")
    return Address(host, int(port))


@dataclass(frozen=True)
class Stream:
    """One of the league's streams (or a packet kind another stream's packets carry).

    Attributes:
        name: What the command line, the counts and the decision loop call it.
        address: The league's multicast group and port for it.
        log_type: The type number of its records in a log file (``docs/ssl.md``).
        decoder: The :mod:`.ssl_decode` function that turns its datagrams into frames.
        handler: The :class:`~fuzzypass.world.live.WorldModel` method that takes those frames.
        frame_rank: ``0`` when its frames only update the world's state (geometry, referee);
            else its frames are world frames (the handler takes ``(frame, t_recv)`` and says
            whether the frame was new), and of several such streams listened to, the one of
            the highest rank makes the world frames (the tracker's over vision's).
        carrier: The stream whose datagrams carry it (``None``: its own socket and records).
        part: Which item of the decoder's result is its frame (``None``: the whole result).
    """

    name: str
    address: Address
    log_type: int
    decoder: str
    handler: str
    frame_rank: int = 0
    carrier: str | None = None
    part: int | None = None

    @property
    def wire(self) -> str:
        """The stream whose socket and log records its packets come in (its own name, or the carrier's)."""
        return self.carrier or self.name

    def decode_function(self) -> Callable[[bytes], Any]:
        """Its decoder, imported on first use (needs the ``ssl`` extra).

        Raises:
            ImportError: Without protobuf.
        """
        module = importlib.import_module("fuzzypass.world.sources.ssl_decode")
        decode: Callable[[bytes], Any] = getattr(module, self.decoder)
        return decode


_VISION_ADDRESS = Address("224.5.23.2", 10006)

#: Every stream by name: the three the league sends, and geometry inside vision's packets.
STREAMS: Mapping[str, Stream] = MappingProxyType(
    {
        s.name: s
        for s in (
            Stream("vision", _VISION_ADDRESS, 4, "decode_vision", "on_vision", frame_rank=1, part=0),
            Stream("tracker", Address("224.5.23.2", 10010), 5, "decode_tracker", "on_tracker", frame_rank=2),
            Stream("referee", Address("224.5.23.1", 10003), 3, "decode_referee", "on_referee"),
            Stream("geometry", _VISION_ADDRESS, 4, "decode_vision", "on_geometry", carrier="vision", part=1),
        )
    }
)

#: The streams with sockets and log records of their own, in table order.
WIRES: tuple[str, ...] = tuple(s.name for s in STREAMS.values() if s.carrier is None)

#: The stream of a log record type (the types the table does not name are no stream's).
STREAM_OF_LOG_TYPE: Mapping[int, str] = MappingProxyType({STREAMS[w].log_type: w for w in WIRES})


def carried_by(wire: str) -> tuple[Stream, ...]:
    """The entries whose frames come in ``wire``'s datagrams: state-only ones first, then world frames.

    That is the order a decoded datagram is applied in (a grSim packet's geometry before its detections).

    Example:
        >>> [s.name for s in carried_by("tracker")], carried_by("nothing")
        (['tracker'], ())
    """
    riders = [s for s in STREAMS.values() if s.wire == wire]
    return tuple(sorted(riders, key=lambda s: s.frame_rank > 0))


def frame_streams(listened: Iterable[str]) -> tuple[str, ...]:
    """The stream whose frames are the world frames, of the streams ``listened`` to (as a 1-tuple).

    The highest :attr:`Stream.frame_rank` wins: with the tracker, vision gives the geometry
    only. Vision's when none of them makes frames (the decision loop's default).

    Example:
        >>> frame_streams(["referee"]), frame_streams({"tracker": 0})
        (('vision',), ('tracker',))
    """
    ranked = [STREAMS[n] for n in listened if n in STREAMS and STREAMS[n].frame_rank > 0]
    if not ranked:
        return ("vision",)
    return (max(ranked, key=lambda s: s.frame_rank).name,)


class StreamAddressError(ValueError):
    """A stream's address that does not parse: ``str(error)`` says why, :attr:`stream` says whose.

    Attributes:
        stream: The stream's name (the command line's option is ``--<stream>``).
    """

    def __init__(self, stream: str, message: str) -> None:
        super().__init__(message)
        self.stream = stream


def stream_addresses(
    vision: str | None = None, tracker: str | None = None, referee: str | None = None
) -> dict[str, Address]:
    """The streams to listen to, from the addresses given (``HOST:PORT`` or ``None``), by name.

    With a tracker address: the tracker, then vision if given (for the geometry only).
    Without one: vision, at the league's address when not given. Then the referee if given
    (the command line gives the league's unless told ``--no-referee``).

    Raises:
        StreamAddressError: An address that does not parse, naming its stream.

    Example:
        >>> stream_addresses(referee="224.5.23.1:10003")
        {'vision': Address(host='224.5.23.2', port=10006), 'referee': Address(host='224.5.23.1', port=10003)}
        >>> list(stream_addresses("127.0.0.1:10006", "127.0.0.1:10010"))
        ['tracker', 'vision']
        >>> stream_addresses(tracker="10010")
        Traceback (most recent call last):
        ...
        fuzzypass.world.sources.streams.StreamAddressError: '10010': expected HOST:PORT, e.g. 224.5.23.2:10006
    """
    given: list[tuple[str, str]] = []
    if tracker is not None:
        given.append(("tracker", tracker))
        if vision is not None:
            given.append(("vision", vision))
    else:
        given.append(("vision", vision if vision is not None else str(STREAMS["vision"].address)))
    if referee is not None:
        given.append(("referee", referee))
    out: dict[str, Address] = {}
    for name, text in given:
        try:
            out[name] = parse_address(text)
        except ValueError as exc:
            raise StreamAddressError(name, str(exc)) from None
    return out
