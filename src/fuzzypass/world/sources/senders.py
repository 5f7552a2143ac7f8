"""Which sender a stream listens to: chosen by what its datagrams hold, never by who spoke first.

Several programs may send to one stream's address (two SSL-Vision instances, a log
replayed beside the real game, a stray datagram from anything else). A
:class:`SenderLock` decides, datagram by datagram, which sender's datagrams the
stream uses:

- **Unlocked**, every datagram is checked by the stream's message check (its
  decoder): one that does not decode is counted by its kind and dropped; one that
  does is held. The stream locks onto a sender once :data:`LOCK_AFTER` of its
  datagrams decoded, or, when fewer came, :data:`HOLD_S` after the first of them
  (the sender with the most wins; a referee that sent once locks this way). The held
  datagrams are then handed on; the other candidates' count as refused.
- **Locked**, the sender's datagrams are handed on unchecked (the decoder judges
  them) and every other sender's are refused (``refused``), at the cost of a dict
  look-up. One datagram a second of each other sender is checked, to tell a second
  real sender (reported) from garbage.
- A locked sender silent for :data:`SILENCE_S` loses the lock: the stream takes the
  next sender whose datagrams decode (``relocks`` counts it).

A sender whose datagrams keep failing the check is checked at most
:data:`CHECKS_PER_S` times a second; its other datagrams are refused unread, so a
garbage flood costs no decoding. At most :data:`MAX_SENDERS` senders are remembered
(the longest silent forgotten first, never the locked one).

Example:
    >>> lock = SenderLock(lambda data: None if data.startswith(b"ok") else "malformed")
    >>> lock.take(b"junk", ("10.0.0.9", 1), 0), lock.take(b"ok1", ("10.0.0.2", 5), 1)
    ([], [])
    >>> [d for d, _ in lock.take(b"ok2", ("10.0.0.2", 5), 2) + lock.take(b"ok3", ("10.0.0.2", 5), 3)]
    [b'ok1', b'ok2', b'ok3']
    >>> lock.locked, dict(lock.kinds), lock.take(b"ok", ("10.0.0.9", 1), 4)
    (('10.0.0.2', 5), {'malformed': 1}, [])
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = ["CHECKS_PER_S", "HOLD_S", "LOCK_AFTER", "MAX_SENDERS", "SILENCE_S", "SenderLock", "SenderSeen"]

#: Datagrams of one sender that decode before the stream locks onto it.
LOCK_AFTER = 3
#: Seconds after a candidate's first good datagram when the best candidate is locked anyway.
HOLD_S = 0.1
#: Seconds of silence after which the locked sender loses the lock.
SILENCE_S = 1.0
#: Failed checks a second of one sender before its datagrams are refused unread.
CHECKS_PER_S = 8
#: Senders remembered per stream.
MAX_SENDERS = 64

_NS = 1_000_000_000
Sender = tuple[str, int]


@dataclass
class SenderSeen:
    """One sender of a stream: its datagrams, whether any decoded, and the lock's book-keeping.

    Attributes:
        address: ``(host, port)``.
        datagrams: Every datagram it sent.
        decoded: Whether a datagram of it passed the stream's check.
        last_ns: When its last datagram came, ns.
    """

    address: Sender
    datagrams: int = 0
    decoded: bool = False
    last_ns: int = 0
    held: list[tuple[bytes, int]] = field(default_factory=list)
    first_held_ns: int = 0
    window_ns: int = 0
    failures: int = 0
    sampled_ns: int = -(1 << 62)


class SenderLock:
    """The sender one stream uses, chosen by content (see the module docstring).

    Args:
        check: The stream's message check: ``None`` when the bytes decode as its message, else
            the kind of what is wrong (``"malformed"``, ``"wrong_type"``, ...).

    Attributes:
        locked: The sender in use, or ``None``.
        refused: Datagrams of other senders (and unread ones of failing senders).
        kinds: Datagrams that failed the check before a lock, by kind.
        relocks: Times a silent sender lost the lock to another.
    """

    def __init__(self, check: Callable[[bytes], str | None]) -> None:
        self.check = check
        self.locked: Sender | None = None
        self.refused = 0
        self.kinds: Counter[str] = Counter()
        self.relocks = 0
        self._seen: dict[Sender, SenderSeen] = {}
        self._ever_locked = False

    def _sender(self, address: Sender, t_ns: int) -> SenderSeen:
        s = self._seen.get(address)
        if s is None:
            if len(self._seen) >= MAX_SENDERS:  # forget the longest silent, never the locked one
                quiet = min(
                    (x for x in self._seen.values() if x.address != self.locked), key=lambda x: x.last_ns
                )
                self.refused += len(quiet.held)
                del self._seen[quiet.address]
            s = self._seen[address] = SenderSeen(address, window_ns=t_ns)
        return s

    def take(self, data: bytes | memoryview, address: Sender, t_ns: int) -> list[tuple[bytes, int]]:
        """One datagram from ``address`` at ``t_ns``; the datagrams to use now, ``(data, t_ns)`` oldest first.

        ``data`` may be a view of a buffer the caller reuses: it is copied only when kept or checked.
        """
        s = self._sender(address, t_ns)
        s.datagrams += 1
        s.last_ns = t_ns
        if self.locked == address:
            return [(bytes(data), t_ns)]
        out = self.tick(t_ns)
        if self.locked == address:  # locked just now, on what it sent before
            return [*out, (bytes(data), t_ns)]
        if self.locked is not None:
            self.refused += 1
            if not s.decoded and t_ns - s.sampled_ns >= _NS:  # a second real sender, or garbage?
                s.sampled_ns = t_ns
                s.decoded = self.check(bytes(data)) is None
            return out
        if not self._may_check(s, t_ns):
            self.refused += 1
            return out
        data = bytes(data)
        kind = self.check(data)
        if kind is not None:
            self.kinds[kind] += 1
            s.failures += 1
            return out
        s.decoded = True
        if not s.held:
            s.first_held_ns = t_ns
        s.held.append((data, t_ns))
        if len(s.held) >= LOCK_AFTER:
            return out + self._lock(s)
        return out

    def _may_check(self, s: SenderSeen, t_ns: int) -> bool:
        if t_ns - s.window_ns >= _NS:
            s.window_ns, s.failures = t_ns, 0
        return s.failures < CHECKS_PER_S

    def tick(self, now_ns: int) -> list[tuple[bytes, int]]:
        """Lose a silent sender's lock, or lock a candidate held long enough; the datagrams to use now."""
        if self.locked is not None:
            if now_ns - self._seen[self.locked].last_ns < SILENCE_S * _NS:
                return []
            self.locked = None
        waiting = [s for s in self._seen.values() if s.held]
        if not waiting or now_ns - min(s.first_held_ns for s in waiting) < HOLD_S * _NS:
            return []
        best = max(waiting, key=lambda s: (len(s.held), -s.first_held_ns))
        return self._lock(best)

    def _lock(self, s: SenderSeen) -> list[tuple[bytes, int]]:
        self.relocks += self._ever_locked
        self._ever_locked = True
        self.locked = s.address
        out, s.held = s.held, []
        for other in self._seen.values():
            self.refused += len(other.held)
            other.held = []
        return out

    def senders(self) -> list[SenderSeen]:
        """Every sender remembered, the locked one first, then by datagrams sent."""
        return sorted(self._seen.values(), key=lambda s: (s.address != self.locked, -s.datagrams))

    def report(self) -> dict[str, Any]:
        """What the lock saw (JSON-ready): the sender in use, the others that decode, and the counts.

        Example:
            >>> SenderLock(lambda data: None).report()
            {'locked': None, 'others': [], 'refused': 0, 'relocks': 0}
        """
        host = None if self.locked is None else f"{self.locked[0]}:{self.locked[1]}"
        others = [
            {"address": f"{s.address[0]}:{s.address[1]}", "datagrams": s.datagrams}
            for s in self.senders()
            if s.address != self.locked and s.decoded
        ]
        return {"locked": host, "others": others, "refused": self.refused, "relocks": self.relocks}
