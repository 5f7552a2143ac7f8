"""A small pool of worker processes that runs expensive requests with a time limit.

A job is a module-level function ``fn(system, *args)`` run in a worker
process. The server waits for its answer without a thread (the event loop
watches the worker's pipe), so ``/api/health`` and the static files answer
while every worker is busy. A job that passes the time limit gets
:class:`WorkerTimeout` (a 503) and its worker is killed (``SIGKILL``) and
replaced, so no CPU keeps burning for it; the same happens when the client
goes away or the request is cancelled (the server shutting down).

A fuzzy system (type-1, or interval type-2: its upper system and lower MFs)
goes to a worker once, packed (:func:`pack_system`: its rules as one array),
under a token; the worker keeps the last few it was sent, so
the next job with the same system sends only the token.

Workers are forked from a ``forkserver`` (Linux) that has imported the jobs
once. As with any ``multiprocessing`` start method other than ``fork``, a
worker imports the main module of the server: a script that serves the app
keeps its start-up under ``if __name__ == "__main__":``.

Example:
    >>> import asyncio
    >>> from fuzzypass.fuzzy import load_system
    >>> pool = WorkerPool(workers=1, time_limit=30.0)
    >>> asyncio.run(pool.run(rule_count, load_system("paper")))
    42
    >>> pool.close()
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import multiprocessing
import os
import pickle
import threading
import time
import weakref
from collections import OrderedDict
from collections.abc import Awaitable, Callable, Iterator
from multiprocessing.connection import Connection
from typing import Any

import anyio
import numpy as np

from fuzzypass.fuzzy import Rule
from fuzzypass.util import FloatArray
from fuzzypass.web.type2_view import AnySystem, is_type2, upper_of

__all__ = [
    "WorkerBusy",
    "WorkerError",
    "WorkerPool",
    "WorkerTimeout",
    "no_gc",
    "pack_system",
    "rule_count",
    "unpack_system",
]

#: Systems each worker keeps (the parent mirrors the order, so it knows what to send).
SYSTEMS_PER_WORKER = 4
#: Messages bigger than this are sent from a thread (a pipe holds about 64 KB).
_INLINE_SEND = 32 << 10
#: Longest wait for the first workers to start (s).
_START_TIMEOUT = 60.0
#: How often a waiting request checks whether its client is still there (s).
_POLL = 0.25
#: Seconds before a worker that could not start (no file descriptors left, say) is tried again.
_RETRY_START = 1.0


class WorkerError(Exception):
    """A job could not be run in a worker (the answer is a 503)."""


class WorkerTimeout(WorkerError):
    """A job passed the time limit: its worker was killed and replaced."""


class WorkerBusy(WorkerError):
    """Every worker stayed busy for a whole time limit."""


def rule_count(system: AnySystem | None) -> int:
    """How many rules ``system`` has (a trivial job, for tests and examples).

    Example:
        >>> rule_count(None)
        0
    """
    return 0 if system is None else len(system.rules)


def _dumps(obj: object) -> bytes:
    return pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)


Packed = tuple[AnySystem, FloatArray]


def pack_system(system: AnySystem) -> Packed:
    """A system as its description without rules plus one (R, inputs + outputs + 2) array of rules.

    A type-2 system keeps its lower MFs and type reduction; its upper system loses its rules.

    Pickling tens of thousands of rule objects is one C call that holds the GIL (the event
    loop of the server stalls); an array pickles at memory speed, and the rules are built
    again by :func:`unpack_system` in Python, which lets other threads run.

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> paper = load_system("paper")
        >>> unpack_system(pack_system(paper)) == paper
        True
        >>> from fuzzypass.fuzzy.type2_fis import EXAMPLE, loads
        >>> unpack_system(pack_system(loads(EXAMPLE))) == loads(EXAMPLE)
        True
    """
    width = system.n_inputs + system.n_outputs + 2
    rows = [(*r.antecedent, *r.consequent, r.weight, r.connection) for r in system.rules]
    table = np.array(rows, dtype=np.float64).reshape(len(rows), width)
    bare = upper_of(system).with_(rules=())
    return (system.with_(upper=bare) if is_type2(system) else bare), table


def _pack_dumps(system: AnySystem) -> bytes:
    return _dumps(pack_system(system))


def _number(v: float) -> float:
    return int(v) if v.is_integer() else v


_GC_LOCK = threading.Lock()
_GC_HOLDS = 0


@contextlib.contextmanager
def no_gc() -> Iterator[None]:
    """No cyclic garbage collection meanwhile (nested and thread-safe).

    Example:
        >>> import gc
        >>> with no_gc():
        ...     gc.isenabled()
        False

    Building many rule objects triggers full collections, each of which holds the GIL (and
    so the event loop) for as long as it takes to walk the whole heap.
    """
    global _GC_HOLDS
    with _GC_LOCK:
        _GC_HOLDS += 1
        if _GC_HOLDS == 1:
            gc.disable()
    try:
        yield
    finally:
        with _GC_LOCK:
            _GC_HOLDS -= 1
            if _GC_HOLDS == 0:
                gc.enable()


def unpack_system(packed: Packed) -> AnySystem:
    """The system that :func:`pack_system` packed (equal to it, rule for rule)."""
    with no_gc():
        return _unpack(packed)


def _unpack(packed: Packed) -> AnySystem:
    base, table = packed
    n_in, n_out = base.n_inputs, base.n_outputs
    rules = tuple(
        Rule(
            tuple(map(_number, row[:n_in])),
            tuple(map(_number, row[n_in : n_in + n_out])),
            row[-2],
            int(row[-1]),
        )
        for row in table.tolist()
    )
    if is_type2(base):
        return base.with_(upper=base.upper.with_(rules=rules))
    return base.with_(rules=rules)


def _watch_parent(alive: Connection) -> None:
    """Exit the worker as soon as the server's end of ``alive`` closes (the server died)."""
    with contextlib.suppress(EOFError, OSError):
        alive.recv_bytes()
    os._exit(1)


def _worker_main(conn: Connection, alive: Connection) -> None:  # pragma: no cover - in the worker
    """A worker's loop: read a job, run it, send ``("ok", value)`` or ``("error", exception)``."""
    threading.Thread(target=_watch_parent, args=(alive,), daemon=True).start()
    systems: OrderedDict[int, AnySystem] = OrderedDict()
    while True:
        try:
            msg = conn.recv_bytes()
        except (EOFError, OSError):
            return
        token, payload, fn, args = pickle.loads(msg)
        system = None
        if payload is not None:
            systems[token] = system = unpack_system(pickle.loads(payload))
            while len(systems) > SYSTEMS_PER_WORKER:
                systems.popitem(last=False)
        elif token is not None:
            system = systems.get(token)
            if system is None:
                conn.send_bytes(pickle.dumps(("missing", token)))
                continue
            systems.move_to_end(token)
        try:
            answer = pickle.dumps(("ok", fn(system, *args)))
        except Exception as exc:  # sent back and raised in the server
            try:
                answer = pickle.dumps(("error", exc))
                pickle.loads(answer)
            except Exception:
                answer = pickle.dumps(("error", ValueError(str(exc))))
        conn.send_bytes(answer)


class _Worker:
    """One worker process, its pipe, and the tokens of the systems it holds."""

    def __init__(self, ctx: Any) -> None:
        opened: list[Connection] = []
        try:  # at the open-file limit any step may fail: what was opened is closed again
            self.conn, child = ctx.Pipe()
            opened += [self.conn, child]
            alive_r, self.alive = ctx.Pipe(duplex=False)
            opened += [alive_r, self.alive]
            self.process = ctx.Process(target=_worker_main, args=(child, alive_r), daemon=True)
            self.process.start()
        except BaseException:
            for c in opened:
                with contextlib.suppress(Exception):
                    c.close()
            raise
        child.close()
        alive_r.close()
        self.tokens: OrderedDict[int, None] = OrderedDict()

    def kill(self) -> None:
        """Stop the process now (``SIGKILL``) and close its pipes."""
        with contextlib.suppress(Exception):
            self.process.kill()
        with contextlib.suppress(Exception):
            self.process.join(1.0)
        for c in (self.conn, self.alive):
            with contextlib.suppress(Exception):
                c.close()


class WorkerPool:
    """Worker processes (``forkserver`` on Linux, else ``spawn``), started on first use.

    Args:
        workers: How many processes.
        time_limit: Seconds a job may run (and may wait for a free worker).

    Attributes:
        killed: How many workers were killed at the time limit (or for a gone client).
        start_error: Why the last worker that could not start did not (``None``: none failed).
    """

    def __init__(self, workers: int = 2, time_limit: float = 10.0) -> None:
        self.size = workers
        self.time_limit = time_limit
        self.killed = 0
        methods = multiprocessing.get_all_start_methods()
        self._ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
        if self._ctx.get_start_method() == "forkserver":
            # Workers fork from a process that has imported the jobs (numpy, the planner) once:
            # a replacement for a killed worker is ready in milliseconds.
            self._ctx.set_forkserver_preload(["fuzzypass.web.jobs"])
        self._lock = threading.Lock()
        self._idle: list[_Worker] = []
        self._all: list[_Worker] = []
        self._started = False
        self._closed = threading.Event()
        self._ready = threading.Event()
        self._tokens: dict[int, tuple[weakref.ref[AnySystem], int]] = {}
        self._next_token = 1
        self._starting = 0
        self._failed_at = -float("inf")
        self.start_error: str | None = None
        weakref.finalize(self, _kill_all, self._all)

    @property
    def pids(self) -> list[int]:
        """The process ids of the live workers."""
        with self._lock:
            return [w.process.pid for w in self._all if w.process.pid is not None]

    def _start(self) -> None:
        with self._lock:
            if self._started or self._closed.is_set():
                return
            self._started = True
        try:
            self._fill()
        finally:
            self._ready.set()

    def _fill(self) -> None:
        """Start workers up to the pool's size; fewer when one cannot start (the open-file limit, say).

        A worker that cannot start is noted in :attr:`start_error` and tried again later
        (:meth:`_acquire`); no exception leaves, so no thread dies of it.
        """
        while True:
            with self._lock:
                if self._closed.is_set() or len(self._all) + self._starting >= self.size:
                    return
                self._starting += 1
            try:  # outside the lock: the first fork waits for the forkserver
                w = _Worker(self._ctx)
            except OSError as exc:
                self.start_error = f"{exc.strerror or exc}"
                self._failed_at = time.monotonic()
                return
            finally:
                with self._lock:
                    self._starting -= 1
            with self._lock:
                if not self._closed.is_set():
                    self._all.append(w)
                    self._idle.append(w)
                    continue
            w.kill()
            return

    def _token(self, system: AnySystem) -> int:
        with self._lock:
            item = self._tokens.get(id(system))
            if item is not None and item[0]() is system:
                return item[1]
            if len(self._tokens) > 256:
                self._tokens = {k: v for k, v in self._tokens.items() if v[0]() is not None}
            token = self._next_token
            self._next_token += 1
            self._tokens[id(system)] = (weakref.ref(system), token)
            return token

    def start(self) -> None:
        """Start the workers now (else the first job does); blocks until they are forked."""
        self._start()
        self._ready.wait(_START_TIMEOUT)

    async def _acquire(self) -> _Worker:
        if not self._started:
            await anyio.to_thread.run_sync(self._start)  # the first start imports the jobs: ~1 s
        started = time.monotonic()
        while not self._ready.is_set():  # started elsewhere (the lifespan): the wait is not the job's
            if time.monotonic() - started > _START_TIMEOUT:
                raise WorkerError("the worker processes did not start")
            await asyncio.sleep(0.01)
        deadline = time.monotonic() + self.time_limit
        while True:
            with self._lock:
                if self._closed.is_set():
                    raise WorkerError("the server is shutting down")
                if self._idle:
                    return self._idle.pop()
                short = len(self._all) + self._starting < self.size
                none = not self._all and not self._starting
            if short and time.monotonic() - self._failed_at > _RETRY_START:
                await anyio.to_thread.run_sync(self._fill)  # a worker that could not start: try again
                with self._lock:
                    if self._idle:
                        return self._idle.pop()
                    none = not self._all and not self._starting
            if none:
                raise WorkerError(
                    f"no worker process could start ({self.start_error or 'unknown'}); try again shortly"
                )
            if time.monotonic() >= deadline:
                raise WorkerBusy(
                    f"every worker stayed busy for {self.time_limit:g} s (the time limit); try again later"
                )
            await asyncio.sleep(0.01)

    def _release(self, w: _Worker) -> None:
        with self._lock:
            if self._closed.is_set():
                w.kill()
            else:
                self._idle.append(w)

    def _replace(self, w: _Worker) -> None:
        w.kill()
        with self._lock:
            if w in self._all:
                self._all.remove(w)
        self._fill()

    async def run(
        self,
        fn: Callable[..., Any],
        system: AnySystem | None,
        *args: Any,
        disconnected: Callable[[], Awaitable[bool]] | None = None,
    ) -> Any:
        """Run ``fn(system, *args)`` in a worker and return its value (or raise its exception).

        Args:
            fn: A module-level function (pickled by reference).
            system: The fuzzy system (sent once per worker), or ``None``.
            args: Picklable arguments.
            disconnected: Checked while waiting; when it says ``True`` the job is
                stopped (its worker killed) and :class:`WorkerError` raised.

        Raises:
            WorkerTimeout: The job passed the time limit (its worker was killed and replaced).
            WorkerBusy: No worker became free within the time limit.
            WorkerError: The worker died, or the client went away.
        """
        w = await self._acquire()
        deadline = time.monotonic() + self.time_limit
        ok = False
        try:
            token = None if system is None else self._token(system)
            kind, value = await self._exchange(w, token, system, fn, args, deadline, disconnected)
            ok = True
        finally:
            if ok:
                self._release(w)
            else:
                self._replace(w)  # timed out, cancelled, failed: the process goes
        if kind == "error":
            if isinstance(value, ValueError):
                raise value  # the job's own refusal (a bad receiver, say): the worker stays
            raise WorkerError(f"the request failed in its worker ({type(value).__name__}: {value})")
        return value

    async def _exchange(
        self,
        w: _Worker,
        token: int | None,
        system: AnySystem | None,
        fn: Callable[..., Any],
        args: tuple[Any, ...],
        deadline: float,
        disconnected: Callable[[], Awaitable[bool]] | None,
    ) -> tuple[str, Any]:
        resend = False
        while True:
            payload = None
            if system is not None and token is not None and (resend or token not in w.tokens):
                # packed in a thread, in Python: the event loop keeps running meanwhile
                payload = await anyio.to_thread.run_sync(_pack_dumps, system)
            if token is not None:
                w.tokens[token] = None
                w.tokens.move_to_end(token)
                while len(w.tokens) > SYSTEMS_PER_WORKER:
                    w.tokens.popitem(last=False)
            msg = pickle.dumps((token, payload, fn, args), protocol=pickle.HIGHEST_PROTOCOL)
            if len(msg) > _INLINE_SEND:
                await anyio.to_thread.run_sync(w.conn.send_bytes, msg)
            else:
                w.conn.send_bytes(msg)
            await self._wait_readable(w, deadline, disconnected)
            try:  # in a thread: a large answer arrives as fast as the worker is scheduled to write it
                data = await anyio.to_thread.run_sync(w.conn.recv_bytes)
            except (EOFError, OSError):
                raise WorkerError("the worker process stopped unexpectedly") from None
            if len(data) > _INLINE_SEND:
                kind, value = await anyio.to_thread.run_sync(pickle.loads, data)
            else:
                kind, value = pickle.loads(data)
            if kind == "missing" and not resend:
                resend = True
                continue
            if kind in ("ok", "error"):
                return kind, value
            raise WorkerError(f"the worker could not run the job ({kind})")

    async def _wait_readable(
        self, w: _Worker, deadline: float, disconnected: Callable[[], Awaitable[bool]] | None
    ) -> None:
        loop = asyncio.get_running_loop()
        ready = loop.create_future()

        def wake() -> None:
            if not ready.done():
                ready.set_result(None)

        fd = w.conn.fileno()
        loop.add_reader(fd, wake)
        try:
            while True:
                left = deadline - time.monotonic()
                if left <= 0:
                    self.killed += 1
                    raise WorkerTimeout(
                        f"the request passed the time limit of {self.time_limit:g} s and was stopped; "
                        "ask for less (fewer cells or candidates, a smaller system)"
                    )
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(asyncio.shield(ready), min(left, _POLL))
                if ready.done():
                    return
                if disconnected is not None and await disconnected():
                    self.killed += 1
                    raise WorkerError("the client went away; the request was stopped")
        finally:
            loop.remove_reader(fd)
            # uvloop makes a watched descriptor non-blocking; the answer is then read whole.
            with contextlib.suppress(OSError):
                os.set_blocking(fd, True)

    def close(self) -> None:
        """Kill every worker (busy or not); later jobs raise :class:`WorkerError`."""
        with self._lock:
            self._closed.set()
            workers = list(self._all)
            self._all.clear()
            self._idle.clear()
        _kill_all(workers)


def _kill_all(workers: list[_Worker]) -> None:
    for w in list(workers):
        w.kill()
