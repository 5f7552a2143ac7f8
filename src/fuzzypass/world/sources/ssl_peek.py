"""A few facts of a packet read from its bytes, without protobuf: for indexing logs and skipping work.

Indexing a recorded game (:mod:`fuzzypass.games`) must know, for every vision record,
whether it carries geometry and which detection frame it belongs to, and must not pay
for decoding each packet. :func:`vision_facts` walks the top-level fields of an
``SSL_WrapperPacket`` by the protobuf wire rules (a tag is ``field << 3 | wire type``;
varints; length-delimited fields; fixed 32 and 64 bits) and looks no deeper than the
detection's ``frame_number`` (field numbers in ``docs/ssl.md``). Bad bytes end the walk:
the decoder (:mod:`.ssl_decode`) judges them when the packet is used.

The live loop reads every datagram waiting but decodes only the newest of each kind
(:func:`datagram_key`: a camera's detections, geometry, a tracker frame, a referee
state, or bytes that look like none of these), so a flood costs a few microseconds a
datagram, not a decode.

Example:
    >>> vision_facts(bytes([0x0A, 0x02, 0x08, 0x07, 0x12, 0x00])), vision_facts(bytes([0x12, 0x00]))
    ((True, 7), (True, -2))
"""

from __future__ import annotations

__all__ = ["datagram_key", "top_fields", "varint", "vision_facts"]


def varint(data: bytes, i: int) -> tuple[int, int]:
    """A protobuf varint at ``data[i]``: ``(value, next index)``; ``(-1, -1)`` when cut short or too long.

    Example:
        >>> varint(bytes([0xAC, 0x02]), 0), varint(bytes([0x80]), 0)
        ((300, 2), (-1, -1))
    """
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


def top_fields(data: bytes, stop: int) -> dict[int, tuple[int, int, int]]:
    """The top-level fields of a protobuf message up to field ``stop``: ``{number: (wire, start, value)}``.

    For a length-delimited field ``start`` is where its bytes begin and ``value`` their length;
    for a varint, ``value`` is the number. Bad bytes end the walk (the decoder judges them later).

    Example:
        >>> top_fields(bytes([0x08, 0x05, 0x12, 0x01, 0xFF]), 9)
        {1: (0, 2, 5), 2: (2, 4, 1)}
    """
    out: dict[int, tuple[int, int, int]] = {}
    i, n = 0, len(data)
    while i < n:
        tag, i = varint(data, i)
        if tag < 0:
            break
        number, wire = tag >> 3, tag & 7
        if number > stop:
            break
        if wire == 0:
            value, i = varint(data, i)
            if value < 0:
                break
            out[number] = (0, i, value)
        elif wire == 2:
            size, i = varint(data, i)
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


def vision_facts(payload: bytes) -> tuple[bool, int]:
    """Whether a vision wrapper (``SSL_WrapperPacket``) carries geometry, and its detection's frame number.

    The number is ``-2`` without a detection (a geometry packet) and ``-1`` for a detection without one.

    Example:
        >>> vision_facts(bytes([0x0A, 0x00])), vision_facts(b"")
        ((False, -1), (False, -2))
    """
    top = top_fields(payload, 2)
    geometry = 2 in top and top[2][0] == 2
    det = top.get(1)
    if det is None or det[0] != 2:
        return geometry, -2
    inner = top_fields(payload[det[1] : det[1] + det[2]], 1)
    number = inner.get(1)
    return geometry, number[2] if number is not None and number[0] == 0 else -1


#: The largest camera id a key names (SSL-Vision's; a larger one is keyed as unreadable).
_MAX_CAMERA = 63
#: Every top-level field number (protobuf's largest), for a walk that stops at none.
_ALL = (1 << 29) - 1


def _has(top: dict[int, tuple[int, int, int]], wires: dict[int, int]) -> bool:
    return all(n in top and top[n][0] == w for n, w in wires.items())


def datagram_key(stream: str, data: bytes) -> tuple[str, int]:
    r"""What a datagram is, from a walk of its top-level fields: the newest of a key supersedes the rest.

    A vision packet is keyed by its detection's camera (``("vision", camera)``, camera 0..63),
    ``("geometry", camera)`` when it also carries geometry (``-1``: geometry alone); a tracker
    packet with its ``uuid`` and frame is ``("tracker", 0)``, a referee packet with its
    timestamp, stage, command and counter ``("referee", 0)``. Anything else is
    ``("?" + stream, 0)``: bytes the decoder will refuse, so garbage never hides a frame.

    Args:
        stream: The stream the datagram came on (``"vision"``, ``"tracker"``, ``"referee"``).
        data: Its bytes.

    Example:
        >>> datagram_key("vision", bytes([0x0A, 0x02, 0x20, 0x03])), datagram_key("vision", b"\x12\x00")
        (('vision', 3), ('geometry', -1))
        >>> datagram_key("vision", b"\xff\x00garbage"), datagram_key("referee", bytes([0x08, 0x01]))
        (('?vision', 0), ('?referee', 0))
    """
    top = top_fields(data, _ALL)
    if stream == "vision":
        geometry = 2 in top and top[2][0] == 2
        det = top.get(1)
        camera = -1
        if det is not None and det[0] == 2:
            inner = top_fields(data[det[1] : det[1] + det[2]], 4).get(4)
            if inner is None or inner[0] != 0 or inner[2] > _MAX_CAMERA:
                return ("?vision", 0)
            camera = inner[2]
        elif not geometry:
            return ("?vision", 0)
        return ("geometry" if geometry else "vision", camera)
    if stream == "tracker" and _has(top, {1: 2, 3: 2}):
        return ("tracker", 0)
    if stream == "referee" and _has(top, {1: 0, 2: 0, 4: 0, 5: 0}):
        return ("referee", 0)
    return ("?" + stream, 0)
