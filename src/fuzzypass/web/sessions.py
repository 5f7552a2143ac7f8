"""Per-browser state of the server: which fuzzy system (type-1 or interval type-2) each session plans with.

Sessions are a least-recently-used store with two bounds: a count
(:data:`MAX_SESSIONS`) and one byte budget over all sessions together for the
systems they hold (estimated by :func:`fuzzypass.budget.system_bytes` when a
system is uploaded). Past either bound, the least recently used sessions go
first; they fall back to the shared default system.

Example:
    >>> from fuzzypass.fuzzy import load_system
    >>> s = Sessions(("paper", load_system("paper")), limit=2)
    >>> s.get(None)[0], s.get("no such session")[0]
    ('paper', 'paper')
    >>> s = Sessions(("paper", load_system("paper")), max_bytes=100)
    >>> s.set("a", "mine", load_system("paper"), size=60)
    >>> s.set("b", "mine", load_system("paper"), size=60)
    >>> s.get("a")[0], s.get("b")[0], s.bytes
    ('paper', 'mine', 60)
"""

from __future__ import annotations

import threading
from collections import OrderedDict

from fuzzypass.web.type2_view import AnySystem

__all__ = ["MAX_SESSIONS", "SESSION_BYTES", "Sessions"]

#: Sessions kept (least recently used dropped first).
MAX_SESSIONS = 2000
#: Bytes counted for a session that holds a shared (shipped) system: its entry only.
SESSION_BYTES = 512


class Sessions:
    """Per-browser systems (uploaded or chosen), a bounded LRU; the default is shared.

    Args:
        default: ``(source, system)`` of a session that has chosen nothing.
        limit: Most sessions kept.
        max_bytes: Most bytes of systems held by all sessions together.
    """

    def __init__(
        self, default: tuple[str, AnySystem], limit: int = MAX_SESSIONS, max_bytes: int = 256 << 20
    ) -> None:
        self._items: OrderedDict[str, tuple[str, AnySystem, int]] = OrderedDict()
        self._lock = threading.Lock()
        self.limit = limit
        self.max_bytes = max_bytes
        self.default = default
        self.bytes = 0

    def __len__(self) -> int:
        """How many sessions have their own system."""
        return len(self._items)

    def get(self, sid: str | None) -> tuple[str, AnySystem]:
        """The session's system source and system (the shared default for a new session)."""
        with self._lock:
            item = self._items.get(sid) if sid is not None else None
            if item is not None:
                self._items.move_to_end(sid)  # type: ignore[arg-type]
                return item[0], item[1]
        return self.default

    def set(self, sid: str, source: str, system: AnySystem, size: int = SESSION_BYTES) -> None:
        """Give session ``sid`` its own system, which holds about ``size`` bytes.

        Raises:
            ValueError: ``size`` alone is over the byte budget (nothing changes).
        """
        if size > self.max_bytes:
            raise ValueError(
                f"this system needs about {size / 1e6:.1f} MB of memory, over the server's "
                f"upload memory budget of {self.max_bytes / 1e6:.1f} MB"
            )
        with self._lock:
            old = self._items.pop(sid, None)
            if old is not None:
                self.bytes -= old[2]
            self._items[sid] = (source, system, size)
            self.bytes += size
            while len(self._items) > self.limit or self.bytes > self.max_bytes:
                _, (_, _, dropped) = self._items.popitem(last=False)
                self.bytes -= dropped
