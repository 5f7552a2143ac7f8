"""The simulation page's server: a FastAPI app assembled from its routers (extra ``web``).

Routes translate JSON to library calls and back (:mod:`fuzzypass.web.schemas`
holds the bodies; :mod:`fuzzypass.web.routers` the routes). Every static file
ships in the package: the page works with no network. A browser session (a
cookie) may upload its own ``.fis``; that replaces the system for that session
only.

Example:
    >>> from fastapi.testclient import TestClient
    >>> client = TestClient(create_app())
    >>> client.post("/api/random", json={"seed": 1}).json()["scenario"]["possessor"] in range(1, 6)
    True
"""

from __future__ import annotations

import errno
import gc
import os
import secrets
import sys
import threading
from collections.abc import AsyncIterator, Callable, Iterable
from contextlib import AbstractAsyncContextManager, asynccontextmanager
from typing import TYPE_CHECKING, Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from fastapi.staticfiles import StaticFiles
from swagger_ui_bundle import swagger_ui_path

from fuzzypass.budget import BudgetError, Limits
from fuzzypass.fuzzy import PassSystem, load_pass_system
from fuzzypass.games import DeciderSpec, GameLog
from fuzzypass.model import PassModel, get_model
from fuzzypass.version import __version__
from fuzzypass.web.middleware import (
    COOKIE,
    MAX_BODY,
    HostAllowList,
    SecurityHeaders,
    SessionCookie,
)
from fuzzypass.web.routers import games, pages, planning, systems
from fuzzypass.web.scheduler import Scheduler
from fuzzypass.web.sessions import MAX_SESSIONS, Sessions
from fuzzypass.web.workers import WorkerError, WorkerPool
from fuzzypass.world import ScenarioError

if TYPE_CHECKING:
    from fuzzypass.web.guard import Shedding

__all__ = ["COOKIE", "MAX_BODY", "MAX_SESSIONS", "SWITCH_INTERVAL", "create_app", "serve"]

#: The server's interpreter switch interval (s; Python's default is 0.005). The event loop shares
#: the interpreter lock with the threads that plan: each time it wakes it may wait this long for the
#: lock, several times per answer, so ``/api/health`` waited behind plans.
SWITCH_INTERVAL = 0.001


def create_app(
    model: PassModel | str | None = None,
    system: PassSystem | None = None,
    source: str | None = None,
    allowed_hosts: Iterable[str] | None = None,
    *,
    limits: Limits | None = None,
    live: Any = None,
    log: str | os.PathLike[str] | Any = None,
    replay_decider: Callable[[], Any] | None = None,
    max_upload: int = games.MAX_UPLOAD,
    opens: str | None = None,
) -> FastAPI:
    """Build the application (one per server; sessions live in it).

    Args:
        model: The pass model every route plans with (the paper's when ``None``).
        system: The system a new session plans with (the model's default when ``None``).
        source: What the page calls that system (its file name, say).
        allowed_hosts: ``Host`` names answered besides ``localhost``, ``127.0.0.1``, ``[::1]``
            and the address a connection came in on (``"*"``: any); other names get 400.
        limits: The work budget (:class:`~fuzzypass.budget.Limits`; its defaults when ``None``).
            Its worker processes start on the first expensive request and stop
            with the app's lifespan.
        live: A :class:`~fuzzypass.web.live_feed.LiveFeed` to watch (started and stopped with the
            app's lifespan), or ``None``.
        log: A log to replay: a path (opened and indexed now) or a :class:`~fuzzypass.games.GameLog`.
        replay_decider: Makes the decider a replayed log's world is rebuilt in (default: we play
            yellow, the server's system and model).
        max_upload: The largest log an upload may send, bytes.
        opens: The mode the page opens in (``GET /api/games``'s ``opens``): ``"replay"`` of
            ``log``, ``"live"`` (needs ``live``), or ``None``: the sandbox.

    Raises:
        ModelError: The system does not fit the model.
        ValueError: ``opens`` names a mode without its game.
    """
    m = get_model(model)
    if system is None:
        system, source = load_pass_system(m.default_system), m.default_system
    m.check(system)
    limits = Limits() if limits is None else limits
    workers = WorkerPool(limits.workers, limits.time_limit)
    if opens == "replay" and log is None:
        raise ValueError("opens='replay' needs a log")
    watched = games.Games(replay_decider or _yellow(m, system), live, max_upload=max_upload, opens=opens)
    if log is not None:
        watched.use(log if isinstance(log, GameLog) else GameLog.open(log))
    app = FastAPI(
        title="fuzzypass simulator",
        description="Plan, grade and simulate passes with the paper's fuzzy system.\n\n" + limits.describe(),
        version=__version__,
        docs_url=None,  # served by the pages router from packaged assets
        redoc_url=None,
        lifespan=_lifespan(workers, watched, live),
    )
    app.state.model = m
    app.state.limits = limits
    app.state.workers = workers
    app.state.scheduler = Scheduler()  # in-process work: one per core, cheapest first
    app.state.sessions = Sessions((source or system.name, system), max_bytes=limits.upload_memory)
    app.state.games = watched
    _add_error_handlers(app)
    _add_routes(app)
    _add_middleware(app, allowed_hosts, max_upload)
    return app


def _lifespan(
    workers: WorkerPool, watched: games.Games, live: Any
) -> Callable[[FastAPI], AbstractAsyncContextManager[None]]:
    """The app's lifespan: warm the workers and start the live feed; then stop the workers and the games."""

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        threading.Thread(target=workers.start, daemon=True).start()  # warm, off the event loop
        if live is not None:
            live.start()
        yield
        workers.close()
        watched.close()

    return lifespan


def _add_error_handlers(app: FastAPI) -> None:
    """The answers to errors: bad requests, scenes, values, over budget (422); no worker or file (503)."""

    @app.exception_handler(RequestValidationError)
    async def bad_request(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = exc.errors()
        first = errors[0] if errors else {"loc": (), "msg": "invalid request"}
        where = ".".join(str(p) for p in first.get("loc", ()) if p != "body") or "body"
        return JSONResponse(
            {"detail": f"{where}: {first.get('msg', 'invalid')}", "field": where, "errors": _plain(errors)},
            status_code=422,
        )

    @app.exception_handler(ScenarioError)
    async def bad_scene(request: Request, exc: ScenarioError) -> JSONResponse:
        return JSONResponse({"detail": str(exc), "field": exc.path}, status_code=422)

    @app.exception_handler(BudgetError)
    async def over_budget(request: Request, exc: BudgetError) -> JSONResponse:
        return JSONResponse({"detail": str(exc), "cost": exc.cost, "limit": exc.limit}, status_code=422)

    @app.exception_handler(WorkerError)
    async def stopped(request: Request, exc: WorkerError) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=503)

    @app.exception_handler(ValueError)
    async def bad_value(request: Request, exc: ValueError) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=422)

    @app.exception_handler(OSError)
    async def out_of_files(request: Request, exc: OSError) -> JSONResponse:
        if exc.errno not in (errno.EMFILE, errno.ENFILE):
            raise exc  # any other: the server's error (500), as without this handler
        detail = "the server is at its open-file limit; try again shortly"
        return JSONResponse({"detail": detail}, status_code=503, headers={"Retry-After": "1"})


def _add_routes(app: FastAPI) -> None:
    """The routers (pages, planning, systems, games) and the packaged static files."""
    app.include_router(pages.router)
    app.include_router(planning.router)
    app.include_router(systems.router)
    app.include_router(games.router)
    games.install(app)
    app.mount("/static", StaticFiles(directory=pages.static_dir()), name="static")
    app.mount("/docs-assets", StaticFiles(directory=str(swagger_ui_path)), name="docs-assets")


def _add_middleware(app: FastAPI, allowed_hosts: Iterable[str] | None, max_upload: int) -> None:
    """Ours, innermost first: the session cookie, the body limits, the Host allow-list, the headers."""
    app.add_middleware(SessionCookie, secret=secrets.token_bytes(32))
    app.add_middleware(games.BodyLimits, upload_limit=max_upload)  # the middleware's cap; uploads: theirs
    app.add_middleware(HostAllowList, extra=tuple(allowed_hosts or ()))
    app.add_middleware(SecurityHeaders)  # outermost of ours: every answer has the headers


def _yellow(model: PassModel, system: PassSystem) -> Callable[[], Any]:
    """The default replay decider: we play yellow, with the server's system and model."""
    return DeciderSpec(team="yellow", system=system, model=model)


def _plain(errors: Any) -> Any:
    """Validation errors without non-JSON values (pydantic may include exceptions in ``ctx``)."""
    out = []
    for e in errors:
        item = {k: v for k, v in e.items() if k in ("loc", "msg", "type")}
        item["loc"] = [str(p) for p in item.get("loc", ())]
        out.append(item)
    return out


def serve(
    host: str = "127.0.0.1",
    port: int = 8000,
    model: PassModel | str | None = None,
    system: PassSystem | None = None,
    source: str | None = None,
    limits: Limits | None = None,
    allowed_hosts: Iterable[str] | None = None,
    *,
    live: Any = None,
    log: Any = None,
    replay_decider: Callable[[], Any] | None = None,
    shedding: Shedding | None = None,
    opens: str | None = None,
) -> None:  # pragma: no cover - runs forever
    """Run the server (blocking); the arguments are :func:`create_app`'s.

    The bound ``host`` is always an allowed ``Host`` name, besides ``allowed_hosts``.
    ``shedding`` sets the connections' timeouts and cap
    (:class:`~fuzzypass.web.guard.Shedding`; its defaults when ``None``).

    On SIGTERM or Ctrl-C the server waits at most half a second for running
    requests (expensive ones run in worker processes, which are then killed).
    """
    import uvicorn

    from fuzzypass.web.guard import Shedding, guarded_protocol

    app = create_app(
        model,
        system,
        source,
        [host, *(allowed_hosts or ())],
        limits=limits,
        live=live,
        log=log,
        replay_decider=replay_decider,
        opens=opens,
    )
    shedding = Shedding() if shedding is None else shedding
    workers = (limits or Limits()).workers
    sys.setswitchinterval(SWITCH_INTERVAL)
    gc.collect()
    gc.freeze()  # the imports and the app live as long as the server: full collections skip them
    config = uvicorn.Config(
        app,
        host=host,
        port=port,
        log_level="warning",
        http=guarded_protocol(shedding, extra_files=8 + 4 * workers),  # the listening socket, the pipes
        timeout_keep_alive=shedding.keep_alive,  # type: ignore[arg-type]  # (typed int; a float works)
    )
    config.timeout_graceful_shutdown = 0.5  # type: ignore[assignment]  # (typed int; a float works)
    uvicorn.Server(config).run()
