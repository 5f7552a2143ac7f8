"""Per-browser state of the server: which fuzzy system each session plans with.

Example:
    >>> from fuzzypass.fuzzy import load_system
    >>> s = Sessions(("paper", load_system("paper")), limit=2)
    >>> s.get(None)[0], s.get("no such session")[0]
    ('paper', 'paper')
"""

from __future__ import annotations

import threading
from collections import OrderedDict

from fuzzypass.fuzzy import FuzzySystem

__all__ = ["MAX_SESSIONS", "Sessions"]

#: Sessions kept (least recently used dropped first).
MAX_SESSIONS = 2000


class Sessions:
    """Per-browser systems (uploaded or chosen), a bounded LRU; the default is shared."""

    def __init__(self, default: tuple[str, FuzzySystem], limit: int = MAX_SESSIONS) -> None:
        self._items: OrderedDict[str, tuple[str, FuzzySystem]] = OrderedDict()
        self._lock = threading.Lock()
        self.limit = limit
        self.default = default

    def get(self, sid: str | None) -> tuple[str, FuzzySystem]:
        """The session's system source and system (the shared default for a new session)."""
        with self._lock:
            if sid is not None and sid in self._items:
                self._items.move_to_end(sid)
                return self._items[sid]
        return self.default

    def set(self, sid: str, source: str, system: FuzzySystem) -> None:
        """Give session ``sid`` its own system."""
        with self._lock:
            self._items[sid] = (source, system)
            self._items.move_to_end(sid)
            while len(self._items) > self.limit:
                self._items.popitem(last=False)
