"""In-process work of the server: as many at a time as there are cores, the soonest to finish first.

A busy server has more requests than cores. Run all of them at once in threads and they share
the cores and the interpreter lock: every answer is slow, and the event loop (which answers
``/api/health`` and the page's files) waits its turn behind dozens of threads. The scheduler lets
only ``slots`` computations run at a time and queues the rest, ordered by a *virtual finish
time*: arrival time plus :data:`COST_WEIGHT` times the request's estimated run time
(:mod:`fuzzypass.budget` units in seconds) for bulk work, arrival alone for interactive work (an
estimate of at most :data:`CHEAP_SECONDS`). A plan (~1.7e6 units, ~17 ms) that arrives while grade
maps (~2.5e7 units, ~250 ms) wait goes before them, plans and kicks go in the order they came, and a
grade map that has waited longer than its weighted cost goes before new plans, so nothing starves.

Example:
    >>> import asyncio
    >>> s = Scheduler(slots=1)
    >>> asyncio.run(s.run(1_000, sum, [1, 2, 3]))
    6
    >>> s.waiting, s.running
    (0, 0)
"""

from __future__ import annotations

import asyncio
import heapq
import itertools
import os
import time
from collections.abc import Callable
from typing import Any, TypeVar

from starlette.concurrency import run_in_threadpool

from fuzzypass.budget import NS_PER_UNIT

__all__ = ["CHEAP_SECONDS", "COST_WEIGHT", "Scheduler", "default_slots"]

T = TypeVar("T")

#: A queued request's virtual finish time is its arrival plus COST_WEIGHT times its estimated run
#: time. Larger favours cheap requests more; at 8 a default grade map (~0.25 s estimated) lets plans
#: that arrive within the next ~2 s go first, then runs. Under ``make loadtest`` (50 clients, no
#: pause between requests): weight 1 gave /api/plan p50 587 ms and grade maps p50 920 ms; 20 gave
#: plans p50 40 ms and grade maps p50 4.3 s.
COST_WEIGHT = 8.0
#: Work estimated at most this many seconds (a plan, a kick, a small upload) is interactive: it
#: queues by arrival alone, before any bulk work (a grade map) that arrived less than its weighted
#: estimate ago. Under ``make loadtest`` an 11 v 11 plan (~17 ms estimated) otherwise waited its
#: own 8 x 17 ms = 139 ms behind every kick that came after it, and that wait was most of its time.
CHEAP_SECONDS = 0.05


def default_slots() -> int:
    """The cores this process may run on (at least 1).

    Example:
        >>> default_slots() >= 1
        True
    """
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class Scheduler:
    """Run blocking work in threads, ``slots`` at a time, the soonest virtual finish first.

    Args:
        slots: How many computations run at once (the cores, by default).
        weight: Seconds of queue position per estimated second of bulk work (:data:`COST_WEIGHT`).
        cheap: Estimated seconds up to which work is interactive and queues by arrival alone
            (:data:`CHEAP_SECONDS`).
    """

    def __init__(
        self, slots: int | None = None, weight: float = COST_WEIGHT, cheap: float = CHEAP_SECONDS
    ) -> None:
        self.weight = weight
        self.cheap = cheap
        self.slots = default_slots() if slots is None else slots
        if self.slots < 1:
            raise ValueError(f"slots must be at least 1, got {self.slots}")
        self.running = 0
        self._queue: list[tuple[float, int, asyncio.Future[None]]] = []
        self._seq = itertools.count()

    @property
    def waiting(self) -> int:
        """Requests queued for a slot."""
        return len(self._queue)

    def delay(self, cost: float) -> float:
        """Seconds of queue position a request of ``cost`` units gives up: none for cheap work.

        Example:
            >>> s = Scheduler(slots=1)
            >>> s.delay(1.7e6), round(s.delay(2.5e7), 3)  # an 11 v 11 plan, a 120 x 80 grade map
            (0.0, 2.0)
        """
        seconds = cost * NS_PER_UNIT * 1e-9
        return 0.0 if seconds <= self.cheap else self.weight * seconds

    async def run(self, cost: float, fn: Callable[..., T], *args: Any) -> T:
        """Run ``fn(*args)`` in a thread once a slot is free; ``cost`` (units) orders the queue."""
        if self.running >= self.slots or self._queue:
            key = time.monotonic() + self.delay(cost)
            fut: asyncio.Future[None] = asyncio.get_running_loop().create_future()
            entry = (key, next(self._seq), fut)
            heapq.heappush(self._queue, entry)
            try:
                await fut
            except asyncio.CancelledError:
                if fut.done() and not fut.cancelled():
                    self._release()  # the slot was handed over as the client left: pass it on
                else:
                    self._queue.remove(entry)
                    heapq.heapify(self._queue)
                raise
        else:
            self.running += 1
        try:
            return await run_in_threadpool(fn, *args)
        finally:
            self._release()

    def _release(self) -> None:
        """Hand the slot to the first live waiter, or free it."""
        while self._queue:
            _, _, fut = heapq.heappop(self._queue)
            if not fut.done():
                fut.set_result(None)  # the slot passes on: ``running`` stays
                return
        self.running -= 1
