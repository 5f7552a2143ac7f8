"""The server's in-process scheduler: at most ``slots`` at a time, cheap work first, no slot lost."""

from __future__ import annotations

import asyncio
import threading
import time

import pytest

pytest.importorskip("starlette", reason="the scheduler is part of the web extra")

from fuzzypass.web.scheduler import Scheduler


def test_never_more_than_slots_run_at_once() -> None:
    s = Scheduler(slots=2)
    lock = threading.Lock()
    now = 0
    peak = 0

    def work() -> None:
        nonlocal now, peak
        with lock:
            now += 1
            peak = max(peak, now)
        time.sleep(0.01)
        with lock:
            now -= 1

    async def main() -> None:
        await asyncio.gather(*(s.run(1_000, work) for _ in range(12)))

    asyncio.run(main())
    assert peak == 2
    assert (s.running, s.waiting) == (0, 0)


def test_a_cheap_request_queued_after_an_expensive_one_runs_first() -> None:
    s = Scheduler(slots=1)
    order: list[str] = []
    gate = threading.Event()

    async def main() -> None:
        first = asyncio.create_task(s.run(1, gate.wait, 5))  # holds the one slot
        await asyncio.sleep(0.01)
        dear = asyncio.create_task(s.run(5e7, order.append, "grade map"))  # ~0.5 s estimated
        await asyncio.sleep(0.01)
        cheap = asyncio.create_task(s.run(1e6, order.append, "plan"))  # ~10 ms estimated
        await asyncio.sleep(0.01)
        assert s.waiting == 2
        gate.set()
        await asyncio.gather(first, dear, cheap)

    asyncio.run(main())
    assert order == ["plan", "grade map"]


def test_an_expensive_request_that_waited_long_enough_goes_before_new_cheap_ones() -> None:
    s = Scheduler(slots=1, weight=1.0)
    order: list[str] = []
    gate = threading.Event()

    async def main() -> None:
        first = asyncio.create_task(s.run(1, gate.wait, 5))
        await asyncio.sleep(0.01)
        dear = asyncio.create_task(s.run(1e6, order.append, "old"))  # 10 ms estimated
        await asyncio.sleep(0.1)  # it has waited longer than its estimate
        cheap = asyncio.create_task(s.run(1e3, order.append, "new"))
        await asyncio.sleep(0.01)
        gate.set()
        await asyncio.gather(first, dear, cheap)

    asyncio.run(main())
    assert order == ["old", "new"]


def test_a_client_that_leaves_while_queued_loses_no_slot() -> None:
    s = Scheduler(slots=1)
    gate = threading.Event()

    async def main() -> None:
        first = asyncio.create_task(s.run(1, gate.wait, 5))
        await asyncio.sleep(0.01)
        gone = asyncio.create_task(s.run(1, time.sleep, 0))
        await asyncio.sleep(0.01)
        gone.cancel()
        await asyncio.sleep(0.01)
        assert s.waiting == 0
        gate.set()
        await first
        assert await s.run(1, sum, [2, 3]) == 5

    asyncio.run(main())
    assert (s.running, s.waiting) == (0, 0)


def test_slots_must_be_positive() -> None:
    with pytest.raises(ValueError, match="slots must be at least 1"):
        Scheduler(slots=0)


def test_interactive_requests_keep_their_arrival_order() -> None:
    """A plan queued before a kick is not overtaken by it: cheap work waits by arrival alone."""
    s = Scheduler(slots=1)
    order: list[str] = []
    gate = threading.Event()

    async def main() -> None:
        first = asyncio.create_task(s.run(1, gate.wait, 5))
        await asyncio.sleep(0.01)
        plan = asyncio.create_task(s.run(1.7e6, order.append, "plan"))  # an 11 v 11 plan, ~17 ms
        await asyncio.sleep(0.01)
        kick = asyncio.create_task(s.run(240, order.append, "kick"))
        await asyncio.sleep(0.01)
        dear = asyncio.create_task(s.run(2.5e7, order.append, "grade map"))  # ~0.25 s: bulk
        await asyncio.sleep(0.01)
        late = asyncio.create_task(s.run(240, order.append, "late kick"))
        await asyncio.sleep(0.01)
        gate.set()
        await asyncio.gather(first, plan, kick, dear, late)

    asyncio.run(main())
    assert order == ["plan", "kick", "late kick", "grade map"]
    assert s.delay(1.7e6) == 0.0 and s.delay(2.5e7) == pytest.approx(8 * 0.25)
