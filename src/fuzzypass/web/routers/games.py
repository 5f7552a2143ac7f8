"""Routes of watched games: ``/api/games``, the live stream (``/api/live/...``), replay (``/api/replay/...``).

The app's :class:`Games` (``app.state.games``) holds the live feed
(:class:`~fuzzypass.web.live_feed.LiveFeed`, when the server was started with
a stream) and the one open log (:class:`~fuzzypass.games.GameLog`, from
``serve --log`` or an upload). Every answer is JSON except the stream
(``text/event-stream``: one ``data: <frame JSON>`` event per new frame) and the
moments as JSON lines. A missing game is 404, bad parameters 422, a file that
is not a log 400 naming the byte, an upload over the cap 413, a second upload
while one is being read 409.

An upload is the request body: the log's bytes as they are
(``Content-Type: application/octet-stream``, ``?name=`` for its name), or a
``multipart/form-data`` form with one file field; either way streamed to a
temporary file, never held in memory. A ``.gz`` upload is decompressed as it
comes (:class:`~fuzzypass.games.index.PlainSink`): its header is checked on
the first decompressed bytes (400 at once for a file that is not a log), and a
stream past :data:`~fuzzypass.world.sources.ssl_log.MAX_LOG_BYTES` decompressed,
or past :data:`~fuzzypass.world.sources.ssl_log.MAX_RATIO` times its compressed
size, is refused with 413 at the piece that passes the cap; nothing is left on disk.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import tempfile
import threading
from collections.abc import AsyncIterator, Callable
from typing import Any

from fastapi import APIRouter, Query, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import JSONResponse, Response, StreamingResponse
from starlette.types import ASGIApp, Receive, Scope, Send

from fuzzypass.games import DeciderSpec, GameLog, dumps, frame_json, moments, possession
from fuzzypass.games.follow import Follower
from fuzzypass.games.index import PlainSink
from fuzzypass.web.middleware import MAX_BODY, BodyLimit
from fuzzypass.world.sources.ssl_log import MAX_LOG_BYTES, MAX_RATIO, LogFormatError, LogTooLarge

__all__ = ["FOLLOWERS", "MAX_UPLOAD", "UPLOAD_PATH", "BodyLimits", "Games", "router"]

#: The replay walks kept (one per browser session, the least recently used dropped past it).
FOLLOWERS = 16

#: The largest log an upload may send, bytes.
MAX_UPLOAD = 2 << 30
#: Where logs are uploaded.
UPLOAD_PATH = "/api/replay/open"
#: Seconds between keep-alive comments on a stream without new frames.
_KEEPALIVE = 1.0
#: How often a stream looks for a new frame, s (well above 30 frames a second).
_POLL = 0.004

router = APIRouter()


class BodyLimits:
    """ASGI middleware: :class:`~fuzzypass.web.middleware.BodyLimit` with a larger cap for log uploads.

    Args:
        app: The application.
        limit: The cap of every other request body, bytes.
        upload_limit: The cap of a body sent to :data:`UPLOAD_PATH`, bytes.
    """

    def __init__(self, app: ASGIApp, limit: int = MAX_BODY, upload_limit: int = MAX_UPLOAD) -> None:
        self.small = BodyLimit(app, limit)
        self.large = BodyLimit(app, upload_limit)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass the request to the limit of its path."""
        if scope["type"] == "http" and scope.get("path") == UPLOAD_PATH:
            await self.large(scope, receive, send)
        else:
            await self.small(scope, receive, send)


class Games:
    """The server's games: the live feed, the open log and how a log's world is rebuilt.

    Args:
        factory: Makes a fresh decider for a seek or the strip (team, side, field, physics, system).
        live: The live feed, if the server watches a stream.
        samples_per_second: The strip's samples per second of the log.
        max_upload: The largest upload, bytes.
        max_log_bytes: The most a ``.gz`` upload may decompress to, bytes.
        max_ratio: The most a ``.gz`` upload may decompress to per compressed byte.
        opens: What the page opens in: ``"replay"`` (of the open log), ``"live"``, or ``None``
            (the sandbox: a scene of its own).
    """

    def __init__(
        self,
        factory: Callable[[], Any],
        live: Any = None,
        *,
        samples_per_second: float = 4.0,
        max_upload: int = MAX_UPLOAD,
        max_log_bytes: int = MAX_LOG_BYTES,
        max_ratio: float = MAX_RATIO,
        opens: str | None = None,
    ) -> None:
        if opens not in (None, "replay", "live") or (opens == "live" and live is None):
            raise ValueError(f"opens: {opens!r} is not None, 'replay' or 'live' (with a live feed)")
        self.opens = opens
        self.factory = factory
        self.max_log_bytes, self.max_ratio = max_log_bytes, max_ratio
        self.live = live
        self.samples_per_second = samples_per_second
        self.max_upload = max_upload
        self.log: GameLog | None = None
        self._lock = threading.Lock()
        self._uploading = False
        self._followers: dict[str, Follower] = {}  # by session, least recently used first

    def follower(self, sid: str, log: GameLog) -> Follower:
        """The replay walk of session ``sid`` through ``log`` (:class:`~fuzzypass.games.follow.Follower`)."""
        with self._lock:
            walk = self._followers.pop(sid, None)
            if walk is None or walk.log is not log:
                walk = Follower(log, self.factory)
            self._followers[sid] = walk
            while len(self._followers) > FOLLOWERS:
                self._followers.pop(next(iter(self._followers)))
            return walk

    def use(self, log: GameLog) -> None:
        """Make ``log`` the open log (the previous one is closed) and start its strip.

        A factory that measures the physics starts the log's physics pass too (its seeks plan with it).
        """
        with self._lock:
            old, self.log = self.log, log
            self._followers.clear()
        if old is not None:
            old.close()
        if isinstance(self.factory, DeciderSpec) and self.factory.measures:
            log.start_physics(self.factory)
        log.start_strip(self.factory, self.samples_per_second)

    def close(self) -> None:
        """Close the log and stop the live feed."""
        with self._lock:
            log, self.log = self.log, None
        if log is not None:
            log.close()
        if self.live is not None:
            self.live.close()


def _games(request: Request) -> Games:
    games: Games = request.app.state.games
    return games


def _log(request: Request) -> GameLog:
    log = _games(request).log
    if log is None:
        raise _Missing("no log is open: start the server with `serve --log FILE` or upload one")
    return log


class _Missing(LookupError):
    pass


def _json(value: Any, status: int = 200) -> Response:
    return Response(dumps(value), status_code=status, media_type="application/json")


@router.get("/api/games", tags=["games"])
def games(request: Request) -> Response:
    """What can be watched and what the page opens in.

    ``{"live": bool, "log": {"name", "duration", "frames"} | null, "opens": "replay" | "live" | null,
    "team": {"live": colour | null, "replay": colour | null}}``: ``opens`` is the mode the page
    starts in (``serve --log FILE``: the replay of that log; ``serve --live``: the live game;
    otherwise ``null``, the sandbox); ``team`` is our colour ("me") in each.
    """
    g = _games(request)
    log = g.log
    opens = g.opens if g.opens != "replay" or log is not None else None
    return _json(
        {
            "live": g.live is not None,
            "log": None
            if log is None
            else {"name": log.name, "duration": log.duration, "frames": log.frames},
            "opens": opens,
            "team": {
                "live": _colour(getattr(getattr(g.live, "decider", None), "world", None)),
                "replay": _colour(g.factory),
            },
        }
    )


def _colour(owner: Any) -> str | None:
    """Our colour of a decider spec or a world model (its ``team``), or ``None`` when it has none.

    Example:
        >>> from fuzzypass.games import DeciderSpec
        >>> _colour(DeciderSpec(team="blue")), _colour(None)
        ('blue', None)
    """
    team = getattr(owner, "team", None)
    return team if team in ("yellow", "blue") else None


# -- live --------------------------------------------------------------------------------


def _live(request: Request) -> Any:
    live = _games(request).live
    if live is None:
        raise _Missing("the server watches no stream: start it with `fuzzypass serve --live ...`")
    return live


@router.get("/api/live/frame", tags=["games"])
def live_frame(request: Request) -> Response:
    """The newest live frame with ``"scenario"`` (the scene file of it, for pausing); 404 before the first."""
    frame = _live(request).frame()
    if frame is None:
        raise _Missing("no live frame yet: nothing has come from the stream")
    return _json(frame)


@router.get("/api/live/stream", tags=["games"])
async def live_stream(
    request: Request, max_events: int | None = Query(None, ge=1, le=10**9, description="end after this many")
) -> Response:
    """Server-sent events: ``data: <frame JSON>`` for every new frame (the newest only: never a backlog).

    A viewer whose writes stay stuck (it stopped reading) gives its place to a new one
    (:class:`~fuzzypass.web.live_feed.Viewers`) and its stream ends.
    """
    live = _live(request)
    viewer = live.subscribe()
    if viewer is None:
        return _json({"detail": "too many viewers of the live stream, all of them reading"}, 503)

    async def events() -> AsyncIterator[str]:
        loop = asyncio.get_running_loop()
        last, sent = -1, 0
        quiet_since = checked = loop.time()
        try:
            yield "retry: 500\n\n"
            while not viewer.dropped:
                viewer.wrote()  # running here, the stream is not stuck on a write
                got = live.latest()
                now = loop.time()
                if got is not None and got[0] != last:
                    last = got[0]
                    yield f"data: {got[1]}\n\n"
                    sent += 1
                    quiet_since = now
                    if max_events is not None and sent >= max_events:
                        return
                elif now - quiet_since > _KEEPALIVE:
                    yield ": waiting for frames\n\n"
                    quiet_since = now
                if now - checked > 0.25:
                    checked = now
                    if await request.is_disconnected():
                        return
                await asyncio.sleep(_POLL)
        finally:
            live.unsubscribe(viewer)

    return StreamingResponse(
        events(),
        media_type="text/event-stream",
        headers={"Cache-Control": "no-store", "X-Accel-Buffering": "no"},
    )


# -- replay ------------------------------------------------------------------------------


def _info(log: GameLog) -> dict[str, Any]:
    _, samples, _ = log.strip_state()
    return {
        "name": log.name,
        "duration": log.duration,
        "t_start": log.t_start_ns / 1e9,
        "frames": log.frames,
        "stages": log.stages,
        "commands": log.commands,
        "possession": possession(samples, log.duration),
        "truncated": log.truncated,
        "physics": log.physics_state(),
    }


@router.get("/api/replay/info", tags=["games"])
def replay_info(request: Request) -> Response:
    """The open log's timeline: name, duration, t_start (Unix s), frames, stages, commands, possession.

    ``physics``: with measured physics, how far the pass that learns it got
    (``{"done", "estimates", "seconds", "error"}``), else ``null``.
    """
    return _json(_info(_log(request)))


@router.get("/api/replay/frame", tags=["games"])
def replay_frame(
    request: Request,
    t: float = Query(..., ge=-1e9, le=1e9, description="seconds from the log's start"),
    step: int = Query(0, ge=-1, le=1, description="-1: the previous frame, 1: the next one"),
) -> Response:
    """The frame shown at ``t`` (or the frame before or after it) as frame JSON with ``"scenario"``.

    The decision's held ``choice`` goes on from the frame this browser was shown last when
    this one is later by at most a second (every frame between planned, as ``replay`` does);
    earlier or farther is a seek, and the choice starts fresh. The decision's ``"hold"`` says
    which: ``{"fresh": bool, "since": t}`` (see :mod:`fuzzypass.games.follow`).
    """
    log = _log(request)
    if step:
        t = log.step(t, step)
    line, world = _games(request).follower(request.state.sid, log).frame_at(t)
    stage, _ = log.referee_at(line["t"])
    stats = {"seek_ms": line["latency_ms"], "latency_ms": line["latency_ms"], "skipped": 0, "dropped": {}}
    return _json(frame_json(line["t"], world, line, stage=stage, stats=stats, scenario=True))


@router.get("/api/replay/strip", tags=["games"])
def replay_strip(request: Request) -> Response:
    """The grade strip so far: ``{"done": fraction, "samples": [{"t", "grade", "possessor"}]}``."""
    done, samples, error = _log(request).strip_state()
    out: dict[str, Any] = {"done": round(done, 4), "samples": [s.to_dict() for s in samples]}
    if error is not None:
        out["error"] = error
    return _json(out)


@router.get("/api/replay/moments", tags=["games"])
def replay_moments(
    request: Request,
    n: int = Query(10, ge=1, le=1000),
    min_gap: float = Query(3.0, ge=0.0, le=3600.0),
    format: str = Query("json", pattern="^(json|jsonl)$"),
) -> Response:
    """The ``n`` best passing chances (of the strip so far), best first; ``format=jsonl`` as a download."""
    log = _log(request)
    _, samples, _ = log.strip_state()
    best = moments(samples, n, min_gap)
    if format == "jsonl":
        stem = os.path.splitext(os.path.basename(log.name))[0].replace('"', "") or "log"
        body = "".join(dumps(m) + "\n" for m in best)
        return Response(
            body,
            media_type="application/x-ndjson",
            headers={"Content-Disposition": f'attachment; filename="{stem}-moments.jsonl"'},
        )
    return _json(best)


@router.post(UPLOAD_PATH, tags=["games"])
async def replay_open(request: Request, name: str | None = Query(None, max_length=255)) -> Response:
    """Upload a log (the body, or one file of a multipart form); it becomes the open log: its info."""
    g = _games(request)
    with g._lock:
        if g._uploading:
            return _json({"detail": "another log is being uploaded; try again when it is done"}, 409)
        g._uploading = True
    fd, path = tempfile.mkstemp(prefix="fuzzypass-upload-", suffix=".log")
    kept = False
    note: str | None = None
    try:
        with os.fdopen(fd, "wb") as out:
            sink = PlainSink(out, g.max_log_bytes, g.max_ratio)  # a .gz upload decompressed as it comes
            try:
                size, name = await _body(request, sink, g.max_upload, name)
                if size > 0:
                    note = sink.finish()
            except LogTooLarge as exc:  # a gzip bomb: refused at the piece past the cap
                return _json({"detail": f"{_label(name)}: {exc}"}, 413)
            except LogFormatError as exc:  # "byte <n>: ...", from the first bytes for a wrong header
                return _json({"detail": f"{_label(name)}: {exc}"}, 400)
        if size < 0:
            return _json({"detail": f"the log is larger than {g.max_upload} bytes"}, 413)
        if size == 0:
            return _json({"detail": "body: the upload is empty (send the log file's bytes)"}, 400)
        label = _label(name)
        try:
            log = await run_in_threadpool(lambda: GameLog(path, label, delete=True, note=note))
        except ValueError as exc:  # LogFormatError: "byte <n>: ..."
            return _json({"detail": f"{label}: {exc}"}, 400)
        kept = True
        g.use(log)
        return _json(_info(log))
    finally:
        with g._lock:
            g._uploading = False
        if not kept:
            with contextlib.suppress(OSError):
                os.unlink(path)


def _label(name: str | None) -> str:
    return os.path.basename(name or "uploaded.log") or "uploaded.log"


async def _body(request: Request, sink: PlainSink, cap: int, name: str | None) -> tuple[int, str | None]:
    """Stream the upload (raw or a form's file) to ``sink``: ``(its size or -1 past cap, its name)``."""
    ctype = request.headers.get("content-type", "")
    if ctype.startswith("multipart/form-data"):
        size, filename = await _multipart(request, ctype, sink, cap)
        return size, name or filename
    return await _raw(request, sink, cap), name


async def _raw(request: Request, out: Any, cap: int) -> int:
    """Stream the body to ``out``; its size, or -1 past ``cap``."""
    size = 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > cap:
            return -1
        if chunk:
            await run_in_threadpool(out.write, chunk)
    return size


async def _multipart(request: Request, ctype: str, out: Any, cap: int) -> tuple[int, str | None]:
    """Stream the first file of a multipart form to ``out``: ``(its size or -1 past cap, its file name)``."""
    boundary = None
    for part in ctype.split(";")[1:]:
        key, _, value = part.strip().partition("=")
        if key.lower() == "boundary":
            boundary = value.strip('"')
    if not boundary:
        raise ValueError("content-type: multipart/form-data without a boundary")
    parser = _FilePart(boundary.encode("latin-1"))
    size = 0
    async for chunk in request.stream():
        data = parser.feed(chunk)
        if data:
            size += len(data)
            if size > cap:
                return -1, parser.filename
            await run_in_threadpool(out.write, data)
        if parser.done:
            break
    if not parser.found:
        raise ValueError("body: the form has no file field (send the log as a file)")
    return size, parser.filename


class _FilePart:
    r"""A streaming reader of the first file part of a multipart body: :meth:`feed` gives its bytes.

    Example:
        >>> p = _FilePart(b"XY")
        >>> body = b'--XY\r\nContent-Disposition: form-data; name="a"\r\n\r\n1\r\n--XY\r\n'
        >>> body += b'Content-Disposition: form-data; name="f"; filename="g.log"\r\n\r\nDATA\r\n--XY--\r\n'
        >>> b"".join(p.feed(body[i : i + 3]) for i in range(0, len(body), 3)), p.filename, p.done
        (b'DATA', 'g.log', True)
    """

    def __init__(self, boundary: bytes) -> None:
        self.delimiter = b"\r\n--" + boundary
        self.buf = b"\r\n"  # the first delimiter has no line break before it
        self.state = "seek"  # seek: look for a part; head: its headers; body: a field; file: the file
        self.filename: str | None = None
        self.found = False
        self.done = False

    def feed(self, chunk: bytes) -> bytes:
        """Take more of the body; the file's bytes it completes (empty when none)."""
        self.buf += chunk
        out = b""
        while not self.done:
            if self.state in ("seek", "body"):
                i = self.buf.find(self.delimiter)
                if i < 0:
                    self.buf = self.buf[-len(self.delimiter) :]
                    return out
                self.buf = self.buf[i + len(self.delimiter) :]
                self.state = "head"
            elif self.state == "head":
                end = self.buf.find(b"\r\n\r\n")
                if end < 0:
                    if self.buf.startswith(b"--"):  # the closing delimiter
                        self.done = True
                    elif len(self.buf) > 16384:
                        raise ValueError("body: a multipart header is over 16 KiB")
                    return out
                head = self.buf[:end].decode("latin-1")
                self.buf = self.buf[end + 4 :]
                filename = _filename(head)
                if filename is None:
                    self.state = "body"
                else:
                    self.filename, self.found, self.state = filename, True, "file"
            else:  # file
                i = self.buf.find(self.delimiter)
                if i >= 0:
                    out += self.buf[:i]
                    self.buf, self.done = b"", True
                    return out
                keep = len(self.delimiter)
                out += self.buf[:-keep]
                self.buf = self.buf[-keep:]
                return out
        return out


def _filename(head: str) -> str | None:
    """The ``filename`` of a part's ``Content-Disposition`` header, ``None`` for a plain field."""
    for line in head.split("\r\n"):
        key, _, value = line.partition(":")
        if key.strip().lower() != "content-disposition":
            continue
        for item in value.split(";"):
            k, _, v = item.strip().partition("=")
            if k.lower() == "filename":
                return v.strip().strip('"')
    return None


def install(app: Any) -> None:
    """Answer a missing game with 404 (registered by :func:`fuzzypass.web.app.create_app`)."""
    app.add_exception_handler(_Missing, _missing)


async def _missing(request: Request, exc: Exception) -> JSONResponse:
    return JSONResponse({"detail": str(exc)}, status_code=404)
