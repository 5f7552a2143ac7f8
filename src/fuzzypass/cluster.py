"""Jobs that outgrow one machine, on a Ray cluster (the ``cluster`` extra: ``fuzzypass[cluster]``).

This is the one place fuzzypass talks to Ray; ``tune``, ``evaluate`` and
``replay`` reach it with ``--ray ADDRESS``. Ray schedules the tasks, moves
the data and retries the tasks of a worker (or a machine) that died; fuzzypass
decides what a task is and puts the results back together in order, so a run
gives the same numbers locally, on a local Ray instance and on a cluster.

- :func:`connect` joins a cluster (or starts a local instance) once per process.
- :func:`ray_map` runs ``fn(shared, item)`` for every item as Ray tasks and
  yields the results in input order, with a bounded number in flight. The
  ``shared`` object (the fuzzy system, the model, the physics) goes into the
  object store once; each worker process reads it once and keeps it for the
  next tasks of the same run.

What goes to the workers: the functions by reference (the package must be
importable there, installed or shipped with :func:`connect`'s
``ship_package``), the shared object and the items by value (pickled). What
they read themselves: paths in the items (logs, on shared storage).

Example:
    >>> import ray
    >>> ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)  # doctest: +SKIP
    >>> list(ray_map(pow, [1, 2, 3], shared=10))  # doctest: +SKIP
    [10, 100, 1000]
"""

from __future__ import annotations

import os
import socket
import time
import uuid
from collections import deque
from collections.abc import Callable, Generator, Iterable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

__all__ = [
    "CONNECT_TIMEOUT",
    "DEFAULT_RETRIES",
    "ClusterError",
    "Shared",
    "cluster_cpus",
    "connect",
    "package_folder",
    "ray_available",
    "ray_map",
    "share",
]

S = TypeVar("S")
T = TypeVar("T")
R = TypeVar("R")

#: How many times Ray runs a task again whose worker process (or machine) died.
DEFAULT_RETRIES = 3

#: Seconds :func:`connect` waits by default for a ``HOST:PORT`` to answer (Ray itself would wait minutes).
CONNECT_TIMEOUT = 10.0
#: The earlier name of :data:`CONNECT_TIMEOUT`.
PROBE_SECONDS = CONNECT_TIMEOUT

#: HTTP/2's client preface and an empty SETTINGS frame: a Ray head (gRPC) answers with its SETTINGS.
_HTTP2_HELLO = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])


class ClusterError(RuntimeError):
    """The cluster cannot be reached, or a task failed on every try."""


def ray_available() -> bool:
    """Whether Ray is installed (the ``cluster`` extra).

    Example:
        >>> isinstance(ray_available(), bool)
        True
    """
    try:
        import ray  # noqa: F401
    except ImportError:
        return False
    return True


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ClusterError("--ray needs Ray: pip install 'fuzzypass[cluster]'") from None
    return ray


def connect(address: str, *, ship_package: bool | None = None, timeout: float = CONNECT_TIMEOUT) -> None:
    """Join the Ray cluster at ``address`` (once per process; later calls keep the first).

    Args:
        address: ``"local"`` starts a Ray instance on this machine with its
            cores; ``"auto"`` joins the cluster this machine was added to with
            ``ray start``; anything else is a cluster address (``HOST:PORT`` of
            the head, or ``ray://HOST:10001`` for Ray Client).
        ship_package: Send this copy of the fuzzypass package to the workers
            (Ray's ``py_modules``), for clusters whose machines do not have it
            installed. Default: ship it to every cluster but a local instance.
        timeout: Seconds a ``HOST:PORT`` has to accept the connection and answer
            as a Ray head does (HTTP/2, which gRPC speaks); a port that accepts
            and says nothing fails here instead of hanging in Ray.

    Raises:
        ClusterError: Ray is not installed, or the cluster cannot be reached
            (a ``HOST:PORT`` that does not answer within ``timeout``), naming the address.
    """
    ray = _ray()
    if ray.is_initialized():
        return
    _probe(address, timeout)
    if ship_package is None:
        ship_package = address != "local"
    kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
    if ship_package:
        kwargs["runtime_env"] = {"py_modules": [package_folder()]}
    try:
        if address == "local":
            os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # a local instance reports nothing out
            ray.init(**kwargs)
        else:
            ray.init(address=address, **kwargs)
    except Exception as exc:  # Ray raises ConnectionError, ValueError, RuntimeError, ...
        if type(exc).__name__ == "AuthenticationError":
            raise ClusterError(_token_message(address)) from None
        raise ClusterError(f"cannot join the Ray cluster at {address!r}: {exc}") from None


def package_folder() -> str:
    """The folder of this fuzzypass package (what :func:`connect` ships), found without importing the package.

    Example:
        >>> import fuzzypass, os
        >>> package_folder() == os.path.dirname(fuzzypass.__file__)
        True
    """
    return os.path.dirname(os.path.abspath(__file__))  # this module sits at the package's top


#: Where Ray looks for the cluster's token (the locked Ray, 2.61, has token authentication on by default).
TOKEN_SOURCES = "RAY_AUTH_TOKEN (the token), RAY_AUTH_TOKEN_PATH (a file holding it) or ~/.ray/auth_token"


def _token_message(address: str) -> str:
    """What to do when the cluster refused this machine's token, or it has none.

    Example:
        >>> "ray get-auth-token" in _token_message("head:6379")
        True
    """
    has = any(os.environ.get(v) for v in ("RAY_AUTH_TOKEN", "RAY_AUTH_TOKEN_PATH")) or os.path.exists(
        os.path.expanduser("~/.ray/auth_token")
    )
    found = "its token does not match this machine's" if has else "this machine has no token"
    return (
        f"cannot join the Ray cluster at {address!r}: it uses token authentication and {found}. "
        "Run `ray get-auth-token` on the head to print the cluster's token, then give it to this "
        f"machine in {TOKEN_SOURCES}"
    )


def _probe(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Fail within ``timeout`` s, naming the address, when the head at ``HOST:PORT`` does not answer.

    The head must accept the connection and answer HTTP/2's preface (``ray://HOST:PORT`` too:
    both are gRPC servers). With ``RAY_USE_TLS`` set, any answer will do.

    Example:
        >>> _probe("local"), _probe("auto")  # nothing to probe: Ray starts or finds the instance
        (None, None)
    """
    if address in ("local", "auto"):
        return
    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit():
        return  # not HOST:PORT: Ray says what is wrong with it
    deadline = time.monotonic() + timeout
    try:
        sock = socket.create_connection((host.strip("[]"), int(port)), timeout=timeout)
    except TimeoutError:
        raise ClusterError(
            f"cannot join the Ray cluster at {address!r}: no answer within {timeout:g} s"
        ) from None
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ClusterError(f"cannot join the Ray cluster at {address!r}: {reason}") from None
    with sock:
        answer = _first_answer(sock, deadline)
    if answer is None:
        raise ClusterError(
            f"cannot join the Ray cluster at {address!r}: it accepted the connection but did not answer "
            f"within {timeout:g} s (--ray-timeout sets the wait)"
        )
    tls = os.environ.get("RAY_USE_TLS", "0").lower() in ("1", "true")
    if not tls and not (len(answer) >= 4 and answer[3] == 4):  # the first frame: the server's SETTINGS
        raise ClusterError(
            f"cannot join the Ray cluster at {address!r}: it answers, but not as a Ray head does "
            "(no HTTP/2 answer; is it the head's GCS port, 6379 by default?)"
        )


def _first_answer(sock: socket.socket, deadline: float) -> bytes | None:
    """The first bytes ``sock`` answers HTTP/2's preface with (``b""``: closed; ``None``: nothing in time)."""
    got = b""
    try:
        sock.sendall(_HTTP2_HELLO)
        while len(got) < 9:  # one frame header
            left = deadline - time.monotonic()
            if left <= 0:
                break
            sock.settimeout(left)
            chunk = sock.recv(9 - len(got))
            if not chunk:
                return got
            got += chunk
    except TimeoutError:
        pass
    except OSError:
        return got  # reset: something is there, and Ray says what
    return got or None


def _connected() -> Any:
    """The ``ray`` module, once this process has joined a cluster (else :class:`ClusterError`)."""
    ray = _ray()
    if not ray.is_initialized():
        raise ClusterError("not connected to a Ray cluster (fuzzypass.cluster.connect)")
    return ray


def cluster_cpus() -> int:
    """CPUs of the connected cluster (at least 1).

    Raises:
        ClusterError: Not connected (see :func:`connect`).
    """
    return max(1, int(_connected().cluster_resources().get("CPU", 1)))


@dataclass(frozen=True)
class Shared(Generic[S]):
    """An object put in the object store once, for several :func:`ray_map` calls (see :func:`share`).

    Attributes:
        token: Names the object: a worker that has read it keeps it while its tasks carry this token.
        ref: The object's reference, in a list so that Ray does not read it for every task.
    """

    token: str
    ref: list[Any]


def share(value: S) -> Shared[S]:
    """Put ``value`` in the object store once, for every :func:`ray_map` of a run (a tuning run's data).

    Each worker process reads it once, on its first task that needs it, and
    keeps it for the following tasks and calls.

    Example:
        >>> data = share({"scenes": [1, 2, 3]})  # doctest: +SKIP
        >>> list(ray_map(lambda d, i: d["scenes"][i], [0, 2], shared=data))  # doctest: +SKIP
        [1, 3]

    Raises:
        ClusterError: Not connected (see :func:`connect`).
    """
    return Shared(uuid.uuid4().hex, [_connected().put(value)])


# In each worker process: the shared object of the run it last served.
_WORKER_SHARED: dict[str, Any] = {}


def _task(fn: Callable[[Any, Any], Any], token: str, shared: list[Any], item: Any) -> Any:
    """One item on a worker: ``fn(shared, item)``, the shared object read once per run and process."""
    if _WORKER_SHARED.get("token") != token:
        from fuzzypass.memory import keep_freed_memory

        keep_freed_memory()  # as the fuzzypass command does: a worker process is a fresh interpreter
        ray = _ray()
        value = ray.get(shared[0])  # wrapped in a list so that Ray does not read it for every task
        _WORKER_SHARED.clear()
        _WORKER_SHARED.update(token=token, value=value)
    return fn(_WORKER_SHARED["value"], item)


_REMOTE: dict[int, Any] = {}


def _remote(retries: int) -> Any:
    if retries not in _REMOTE:
        _REMOTE[retries] = _ray().remote(num_cpus=1, max_retries=retries)(_task)
    return _REMOTE[retries]


def ray_map(
    fn: Callable[[S, T], R],
    items: Iterable[T],
    *,
    shared: S | Shared[S],
    ahead: int | None = None,
    retries: int = DEFAULT_RETRIES,
) -> Generator[R, None, None]:
    """``fn(shared, item)`` for every item as Ray tasks, yielded in input order.

    At most ``ahead`` tasks (default twice the cluster's CPUs) are submitted
    and not yet handed back, so memory stays bounded however many items there
    are. A task whose worker dies is run again (up to ``retries`` times) by
    Ray, and its result is taken once. An exception raised by ``fn`` reaches
    the caller when its turn comes, as itself.

    Args:
        fn: The work of one item (a module-level function: workers import it).
        items: The items (picklable), consumed lazily.
        shared: What every task needs (put in the object store once), or a
            :class:`Shared` object already there (:func:`share`).
        ahead: Most tasks in flight.
        retries: Tries after a worker's death.

    Yields:
        ``fn(shared, item)``, item by item.

    Raises:
        ClusterError: Not connected, or a task's worker died on every try.
    """
    ray = _ray()
    limit = ahead if ahead is not None else 2 * cluster_cpus()
    remote = _remote(retries)
    handle = shared if isinstance(shared, Shared) else share(shared)
    token, shared_ref = handle.token, handle.ref
    pending: deque[Any] = deque()
    source = iter(items)
    try:
        for item in source:
            pending.append(remote.remote(fn, token, shared_ref, item))
            while pending and (len(pending) >= limit or _ready(ray, pending[0])):
                yield _get(ray, pending.popleft())
        while pending:
            yield _get(ray, pending.popleft())
    finally:
        for ref in pending:
            ray.cancel(ref, force=False)


def _ready(ray: Any, ref: Any) -> bool:
    done, _ = ray.wait([ref], timeout=0)
    return bool(done)


def _get(ray: Any, ref: Any) -> Any:
    from ray.exceptions import RayError, RayTaskError

    try:
        return ray.get(ref)
    except RayTaskError as exc:  # fn raised: the caller sees its exception, as in-process
        cause = getattr(exc, "cause", None)
        if isinstance(cause, Exception):
            raise cause from None
        raise ClusterError(f"a task failed: {exc}") from None
    except RayError as exc:  # the worker, its machine or the object died on every try
        raise ClusterError(f"a task failed on every try: {type(exc).__name__}: {exc}") from None
