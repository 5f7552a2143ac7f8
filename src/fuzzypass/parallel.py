"""Both cores for big jobs: the one place fuzzypass splits work across cores.

Two tools, each where it pays (measured on the 2-core development machine):

- **processes** (:func:`ordered_map`): ``fis eval`` on big inputs (parsing and
  printing hold Python's GIL), ``evaluate`` and ``plan`` over many files. The
  workers are forked once per run, after the parent has loaded the system,
  and hand back their results in input order; small inputs never start them.
- **threads** (:func:`evaluate_rows`): one big batch of rows through the
  engine (``grade_map`` at high resolution), where numpy's loops run without
  the GIL and the rows need not be copied to another process.

Results never depend on the number of jobs: rows, scenes and files are
independent, and every random draw stays in the parent, in input order.

``jobs`` means the same everywhere: ``None`` is every core this process may
use (:func:`cpu_count`), ``1`` runs in-process, ``N`` at most ``N`` workers.
Inside a worker, ``jobs`` is always 1 (no pool starts a pool).

Example:
    >>> list(ordered_map(abs, [-3, 1, -2], jobs=2))  # three items: too few for a pool
    [3, 1, 2]
    >>> import fuzzypass
    >>> x = np.tile([[11.0, 3, 2, 3]], (5, 1))
    >>> evaluate_rows(fuzzypass.load_system("paper"), x, jobs=2)[:, 0].round(4)
    array([14.6374, 14.6374, 14.6374, 14.6374, 14.6374])
"""

from __future__ import annotations

import os
import signal
from collections import deque
from collections.abc import Callable, Generator, Iterable, Iterator
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:  # multiprocessing and concurrent.futures load when a pool starts (not for small jobs)
    from concurrent.futures import Future, ProcessPoolExecutor

    from fuzzypass.fuzzy import FuzzySystem

__all__ = [
    "MAX_JOBS",
    "MIN_THREAD_ROWS",
    "WorkerError",
    "WorkerPool",
    "cpu_count",
    "evaluate_rows",
    "in_worker",
    "ordered_map",
    "resolve_jobs",
]

MAX_JOBS = 256
"""Most workers one run may ask for."""

MIN_THREAD_ROWS = 50_000
"""Fewest rows :func:`evaluate_rows` splits across threads (below, one call in this thread)."""

_IN_WORKER = False

T = TypeVar("T")
R = TypeVar("R")


class WorkerError(RuntimeError):
    """A worker process died (killed, out of memory) before it could hand back its result."""


def cpu_count() -> int:
    """The cores this process may run on (its CPU affinity where the system has one).

    Example:
        >>> cpu_count() >= 1
        True
    """
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def in_worker() -> bool:
    """Whether this process is a worker of :func:`ordered_map`."""
    return _IN_WORKER


def resolve_jobs(jobs: int | None) -> int:
    """The number of workers ``jobs`` asks for: ``None`` is :func:`cpu_count`; 1 inside a worker.

    Raises:
        ValueError: ``jobs`` is not in ``1..MAX_JOBS``.

    Example:
        >>> resolve_jobs(1), resolve_jobs(None) == cpu_count()
        (1, True)
    """
    if jobs is None:
        n = cpu_count()
    elif isinstance(jobs, bool) or not isinstance(jobs, int | np.integer) or not 1 <= jobs <= MAX_JOBS:
        raise ValueError(f"jobs must be an integer in 1..{MAX_JOBS} (or None: every core), got {jobs!r}")
    else:
        n = int(jobs)
    return 1 if _IN_WORKER else n


def _start_worker(initializer: Callable[..., None] | None, initargs: tuple[Any, ...]) -> None:
    global _IN_WORKER
    _IN_WORKER = True
    # Ctrl-C is the parent's to handle: it stops the run (and says so); the workers just end.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if initializer is not None:
        initializer(*initargs)


def _process_pool(
    jobs: int, initializer: Callable[..., None] | None, initargs: tuple[Any, ...]
) -> ProcessPoolExecutor:
    """``jobs`` worker processes, forked where the system can.

    Forked workers start in milliseconds with this process's state, and ``initargs`` need no pickling.
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else None)
    return ProcessPoolExecutor(
        jobs, mp_context=context, initializer=_start_worker, initargs=(initializer, initargs)
    )


def ordered_map(
    fn: Callable[[T], R],
    items: Iterable[T],
    *,
    jobs: int | None = None,
    initializer: Callable[..., None] | None = None,
    initargs: tuple[Any, ...] = (),
    min_items: int = 4,
    ahead: int | None = None,
) -> Generator[R, None, None]:
    """``fn(item)`` for every item, in input order, on up to ``jobs`` worker processes.

    The workers start (once) only when ``jobs`` is more than 1 and ``items``
    has at least ``min_items`` items; otherwise everything runs in this
    process, lazily. At most ``ahead`` items (default ``4 * jobs``) are in
    flight, so memory stays bounded however long ``items`` is. ``fn`` and the
    items must be picklable; ``initializer(*initargs)`` runs once in every
    worker (or once here), before the first item: with the ``fork`` start
    method (Linux) ``initargs`` are inherited, not pickled, so they can be big.

    An exception of ``fn``, or of ``items`` itself, reaches the caller when
    its turn comes, as if everything ran in order here: the results before it
    are all delivered, those after it are dropped.

    Args:
        fn: The work of one item (a module-level function).
        items: The items, consumed lazily.
        jobs: Workers (see :func:`resolve_jobs`).
        initializer: Set-up of each worker (module-level function).
        initargs: Its arguments.
        min_items: Fewest items worth starting the workers for.
        ahead: Most items submitted and not yet handed back.

    Yields:
        ``fn(item)``, item by item.

    Raises:
        WorkerError: A worker died.
    """
    n = resolve_jobs(jobs)
    source = iter(items)
    head, failure = _head(source, min_items) if n > 1 else ([], None)
    if n <= 1 or len(head) < min_items:
        yield from _here(fn, head, failure, source, initializer, initargs)
        return
    limit = ahead if ahead is not None else 4 * n
    yield from _on_pool(fn, _chain(head, source), _process_pool(n, initializer, initargs), limit)


def _head(source: Iterator[T], count: int) -> tuple[list[T], Exception | None]:
    """Up to ``count`` items of ``source``, and the exception that stopped it short, if one did."""
    head: list[T] = []
    try:
        for item in source:
            head.append(item)
            if len(head) >= count:
                break
    except Exception as exc:
        return head, exc
    return head, None


def _here(
    fn: Callable[[T], R],
    head: list[T],
    failure: Exception | None,
    source: Iterator[T],
    initializer: Callable[..., None] | None,
    initargs: tuple[Any, ...],
) -> Generator[R, None, None]:
    """:func:`ordered_map` here: ``head``, then ``failure`` if it stopped the items short, then the rest."""
    if initializer is not None:
        initializer(*initargs)
    for item in head:
        yield fn(item)
    if failure is not None:
        raise failure
    for item in source:
        yield fn(item)


def _on_pool(
    fn: Callable[[T], R], items: Iterator[T], pool: ProcessPoolExecutor, limit: int
) -> Generator[R, None, None]:
    """:func:`ordered_map` on ``pool``, at most ``limit`` items in flight; the pool is shut down at the end.

    An exception of ``items`` comes after the results of every item before it.
    """
    pending: deque[Future[R]] = deque()
    failure: Exception | None = None
    try:
        while True:
            try:
                item = next(items)
            except StopIteration:
                break
            except Exception as exc:
                failure = exc
                break
            pending.append(pool.submit(fn, item))
            # What is done is handed back at once (a slow stream of items sees its results early).
            while pending and (len(pending) >= limit or pending[0].done()):
                yield _result(pending.popleft())
        while pending:
            yield _result(pending.popleft())
        if failure is not None:
            raise failure
    finally:
        for f in pending:
            f.cancel()
        pool.shutdown(wait=True, cancel_futures=True)


class WorkerPool:
    """Worker processes started once for many batches of work (tuning: one batch a generation).

    With one job (or inside a worker) there are no processes: ``initializer``
    runs here and :meth:`map` calls ``fn`` in this process. Use it as a
    context manager; leaving it stops the workers.

    Example:
        >>> with WorkerPool(1) as pool:
        ...     pool.map(abs, [-1, 2, -3])
        [1, 2, 3]
    """

    def __init__(
        self,
        jobs: int | None = None,
        *,
        initializer: Callable[..., None] | None = None,
        initargs: tuple[Any, ...] = (),
    ) -> None:
        self.jobs = resolve_jobs(jobs)
        self._pool: ProcessPoolExecutor | None = None
        if self.jobs > 1:
            self._pool = _process_pool(self.jobs, initializer, initargs)
        elif initializer is not None:
            initializer(*initargs)

    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> list[R]:
        """``[fn(item) for item in items]``, the items shared among the workers."""
        if self._pool is None:
            return [fn(item) for item in items]
        futures = [self._pool.submit(fn, item) for item in items]
        try:
            return [_result(f) for f in futures]
        finally:
            for f in futures:
                f.cancel()

    def close(self) -> None:
        """Stop the workers (what is queued is dropped; what runs is awaited)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _chain(head: list[T], rest: Iterator[T]) -> Iterator[T]:
    yield from head
    yield from rest


def _result(future: Future[R]) -> R:
    from concurrent.futures.process import BrokenProcessPool

    try:
        return future.result()
    except BrokenProcessPool:
        raise WorkerError("a worker process ended unexpectedly (out of memory, or killed)") from None


def evaluate_rows(
    system: FuzzySystem,
    x: NDArray[np.float64],
    *,
    compat: str = "matlab",
    points: int | None = None,
    jobs: int | None = None,
) -> NDArray[np.float64]:
    """The outputs (N, n_outputs) of ``system`` for the rows ``x`` (N, n_inputs), on up to ``jobs`` threads.

    The same bits as ``infer(system, x, compat=compat, points=points).outputs``
    (the rows are independent); batches under :data:`MIN_THREAD_ROWS` rows run
    in this thread. Threads pay here because the engine's time is in numpy
    loops, which run without the GIL.

    Example:
        >>> import fuzzypass
        >>> evaluate_rows(fuzzypass.load_system("paper"), np.array([[11.0, 3, 2, 3]]))
        array([[14.63736264]])
    """
    from concurrent.futures import ThreadPoolExecutor

    from fuzzypass.fuzzy import infer

    x = np.asarray(x, dtype=np.float64)
    n = resolve_jobs(jobs)
    rows = x.shape[0] if x.ndim == 2 else 0
    if n <= 1 or rows < MIN_THREAD_ROWS:
        return infer(system, x, compat=compat, points=points).outputs
    parts = min(n, rows // (MIN_THREAD_ROWS // 2))
    bounds = np.linspace(0, rows, parts + 1).astype(int)

    def one(i: int) -> NDArray[np.float64]:
        return infer(system, x[bounds[i] : bounds[i + 1]], compat=compat, points=points).outputs

    with ThreadPoolExecutor(parts) as pool:
        pieces = list(pool.map(one, range(parts)))
    return np.concatenate(pieces, axis=0)
