"""The server sheds what it cannot serve (issue 28, cases 6 and 8), on 127.0.0.1 with bounded loops.

Each test runs ``fuzzypass.web.app.serve`` in a subprocess with short timeouts
(:class:`fuzzypass.web.guard.Shedding`), so the waits stay a few seconds.
"""

from __future__ import annotations

import asyncio
import errno
import json
import os
import socket
import subprocess
import sys
import textwrap
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("fastapi")
pytest.importorskip("uvicorn")

SERVER = textwrap.dedent(
    """
    import json, resource, sys, time
    opts = json.loads(sys.argv[1])
    if opts.get("files"):
        resource.setrlimit(resource.RLIMIT_NOFILE, (opts["files"], opts["files"]))
    from fuzzypass.budget import Limits
    from fuzzypass.web.app import serve
    from fuzzypass.web.guard import Shedding
    live = None
    if opts.get("live"):
        from fuzzypass.decisions import Decider
        from fuzzypass.web.live_feed import LiveFeed, Viewers
        from fuzzypass.world.live import WorldModel
        from fuzzypass.world.sources.udp import Address
        live = LiveFeed({"vision": Address("127.0.0.1", 0)}, Decider(WorldModel(team="yellow")))
        live.viewers = Viewers(limit=opts["live"], idle_after=0.5, write_timeout=30.0)
        frames = iter(range(1, 1 << 62))
        big = json.dumps({"pad": "x" * 20000})
        live.latest = lambda: (next(frames), big)  # a new 20 kB frame at every look
    if __name__ == "__main__":
        serve("127.0.0.1", opts["port"], limits=Limits(workers=1), live=live,
              shedding=Shedding(**opts["shedding"]))
    """
)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Server:
    """A server subprocess on a free port; its stderr kept for the checks."""

    def __init__(self, tmp: Path, **opts: Any) -> None:
        self.port = _free_port()
        script = tmp / "server.py"
        script.write_text(SERVER)
        self.err = (tmp / "stderr.txt").open("w+")
        args = json.dumps({"port": self.port, **opts})
        self.proc = subprocess.Popen([sys.executable, str(script), args], stderr=self.err)
        for _ in range(300):  # at most 30 s to start (about 2 s measured)
            if self.proc.poll() is not None:
                raise AssertionError(f"the server exited: {self.stderr()}")
            try:
                if self.get("/api/health")[0] == 200:
                    return
            except OSError:
                pass
            time.sleep(0.1)
        raise AssertionError("the server did not start")

    def connect(self) -> socket.socket:
        return socket.create_connection(("127.0.0.1", self.port), timeout=10)

    def get(self, path: str) -> tuple[int, bytes]:
        """One request on its own connection: (status, body)."""
        with self.connect() as s:
            s.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n".encode())
            data = _read_to_end(s)
        head, _, body = data.partition(b"\r\n\r\n")
        return int(head.split()[1]), body

    def stderr(self) -> str:
        self.err.flush()
        self.err.seek(0)
        return self.err.read()

    def stop(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(10)
        self.err.close()


def _read_to_end(s: socket.socket, limit: float = 10.0) -> bytes:
    """Everything until the server closes (bounded by ``limit`` seconds)."""
    s.settimeout(limit)
    chunks = []
    while True:
        try:
            chunk = s.recv(65536)
        except ConnectionResetError:
            break
        if not chunk:
            break
        chunks.append(chunk)
    return b"".join(chunks)


def _closed_within(s: socket.socket, seconds: float) -> bool:
    """Whether the server closes ``s`` within ``seconds`` (whatever it sends first is read and dropped)."""
    deadline = time.monotonic() + seconds
    while (left := deadline - time.monotonic()) > 0:
        s.settimeout(left)
        try:
            if not s.recv(65536):
                return True
        except ConnectionResetError:
            return True
        except TimeoutError:
            return False
    return False


@pytest.fixture
def server(tmp_path: Path, request: pytest.FixtureRequest) -> Iterator[Server]:
    opts = getattr(request, "param", {})
    shedding = {"header_timeout": 1.0, "body_timeout": 1.0, "keep_alive": 1.0, "write_timeout": 1.0}
    shedding.update(opts.pop("shedding", {}))
    srv = Server(tmp_path, shedding=shedding, **opts)
    try:
        yield srv
    finally:
        srv.stop()


def test_half_sent_request_heads_are_closed_at_the_header_timeout_while_others_are_served(
    server: Server,
) -> None:
    loris = []
    for _ in range(200):
        s = server.connect()
        s.sendall(b"GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")  # never ends
        loris.append(s)
    drip = server.connect()  # one byte every 0.2 s: the head is never complete
    started = time.monotonic()
    assert server.get("/api/health")[0] == 200  # served meanwhile
    drip.sendall(b"GET / HTTP/1.1\r\n")
    closed_drip = False
    while time.monotonic() - started < 10:
        try:
            drip.sendall(b"X")
        except OSError:
            closed_drip = True
            break
        drip.settimeout(0.2)
        try:
            if not drip.recv(1):
                closed_drip = True
                break
        except TimeoutError:
            pass
        except ConnectionResetError:
            closed_drip = True
            break
    assert closed_drip, "a head dripping a byte at a time was not timed out"
    # measured: all closed 1.0-1.2 s after they were opened (header timeout 1 s); bound 10 s each
    assert all(_closed_within(s, 10.0) for s in loris)
    assert time.monotonic() - started < 30
    for s in [*loris, drip]:
        s.close()
    assert server.get("/api/health")[0] == 200


def test_a_body_that_stops_coming_is_closed_at_the_body_timeout(server: Server) -> None:
    with server.connect() as s:
        s.sendall(
            b"POST /api/plan HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
            b'Content-Length: 1000\r\n\r\n{"scenario": '
        )
        assert _closed_within(s, 10.0)  # measured about 1 s (body timeout 1 s)
    assert server.get("/api/health")[0] == 200


def test_an_idle_kept_alive_connection_is_closed_at_the_keep_alive_timeout(server: Server) -> None:
    with server.connect() as s:
        s.sendall(b"GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
        s.settimeout(10)
        assert s.recv(65536).startswith(b"HTTP/1.1 200")
        started = time.monotonic()
        assert _closed_within(s, 10.0)
        assert time.monotonic() - started >= 0.5  # kept alive first (keep-alive timeout 1 s)


@pytest.mark.parametrize(
    "server", [{"shedding": {"max_connections": 20, "header_timeout": 30.0}}], indirect=True
)
def test_over_the_connection_cap_the_oldest_waiting_connection_gives_way(server: Server) -> None:
    idle = [server.connect() for _ in range(30)]  # more than the cap, each waiting for a head
    time.sleep(0.3)
    assert server.get("/api/health")[0] == 200  # the newcomer is served
    assert _closed_within(idle[0], 5.0)  # the oldest went
    assert not _closed_within(idle[-1], 0.3)  # the newest stays
    for s in idle:
        s.close()


@pytest.mark.parametrize(
    "server",
    [{"shedding": {"max_connections": 10, "body_timeout": 30.0, "header_timeout": 30.0}}],
    indirect=True,
)
def test_over_the_connection_cap_with_none_waiting_a_new_connection_gets_503(server: Server) -> None:
    busy = []
    for _ in range(10):  # each has sent a head and is sending its body: not waiting, not to close
        s = server.connect()
        s.sendall(b"POST /api/plan HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100\r\n\r\n{")
        busy.append(s)
    time.sleep(0.3)
    with server.connect() as s:
        data = _read_to_end(s)
    assert data.startswith(b"HTTP/1.1 503"), data[:200]
    assert b"connection limit" in data
    for s in busy:
        s.close()
    time.sleep(0.3)
    assert server.get("/api/health")[0] == 200


@pytest.mark.parametrize("server", [{"files": 160}], indirect=True)
def test_at_the_open_file_limit_connections_are_refused_and_no_thread_dies(server: Server) -> None:
    held = []
    for _ in range(400):  # far more than the server's 160 descriptors
        try:
            held.append(server.connect())
        except OSError:
            break
    time.sleep(0.5)
    fds = len(os.listdir(f"/proc/{server.proc.pid}/fd"))
    assert fds < 160  # the cap keeps descriptors free
    status, _ = server.get("/api/health")
    assert status == 200
    body = json.dumps({"seed": 1}).encode()
    with server.connect() as s:  # a request with a body is still served
        s.sendall(
            b"POST /api/random HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
            b"Connection: close\r\nContent-Length: " + str(len(body)).encode() + b"\r\n\r\n" + body
        )
        assert _read_to_end(s).startswith(b"HTTP/1.1 200")
    for s in held:
        s.close()
    assert server.proc.poll() is None
    assert "Traceback" not in server.stderr(), server.stderr()


def test_a_worker_pool_at_the_open_file_limit_answers_503_and_recovers(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from fuzzypass.web import workers

    real = workers._Worker

    def no_files(ctx: Any) -> Any:
        raise OSError(errno.EMFILE, "Too many open files")

    monkeypatch.setattr(workers, "_Worker", no_files)
    monkeypatch.setattr(workers, "_RETRY_START", 0.0)
    pool = workers.WorkerPool(workers=1, time_limit=5.0)
    try:
        pool.start()  # no exception leaves: the thread that starts the pool lives on
        assert pool.start_error == "Too many open files"
        with pytest.raises(workers.WorkerError, match="no worker process could start"):
            asyncio.run(pool.run(workers.rule_count, None))
        monkeypatch.setattr(workers, "_Worker", real)  # descriptors free again: the next job starts one
        assert asyncio.run(pool.run(workers.rule_count, None)) == 0
    finally:
        pool.close()


def test_a_request_that_finds_no_file_descriptor_gets_503() -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web.app import create_app

    app = create_app()

    def no_files() -> None:
        raise OSError(errno.EMFILE, "Too many open files")

    def other() -> None:
        raise OSError(errno.EACCES, "Permission denied")

    app.add_api_route("/no-files", no_files)
    app.add_api_route("/other", other)
    client = TestClient(app, raise_server_exceptions=False)
    got = client.get("/no-files")
    assert got.status_code == 503 and "open-file limit" in got.json()["detail"]
    assert client.get("/other").status_code == 500  # any other OSError stays the server's error


def _viewer(server: Server, read: bool) -> socket.socket:
    s = socket.socket()
    if not read:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # fills at once
    s.settimeout(10)
    s.connect(("127.0.0.1", server.port))
    s.sendall(b"GET /api/live/stream HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
    return s


def _status(s: socket.socket) -> int:
    head = b""
    while b"\r\n" not in head:
        chunk = s.recv(256)
        if not chunk:
            break
        head += chunk
    return int(head.split()[1])


@pytest.mark.parametrize("server", [{"live": 4, "shedding": {"write_timeout": 2.0}}], indirect=True)
def test_viewers_that_never_read_give_their_places_to_new_viewers(server: Server) -> None:
    deaf = [_viewer(server, read=False) for _ in range(4)]  # every place, never read
    time.sleep(2.0)  # their buffers fill, their writes stick: idle after 0.5 s
    fresh = _viewer(server, read=True)
    assert _status(fresh) == 200  # a stuck viewer gave way (it was 503 before)
    got = b""
    fresh.settimeout(10)
    while b"data: " not in got and len(got) < 1 << 20:
        got += fresh.recv(65536)
    assert b"data: " in got  # and the newcomer sees frames
    # the deaf viewers' connections are dropped at the write timeout (2 s): reading them now ends
    assert all(_closed_within(s, 15.0) for s in deaf)
    for s in [*deaf, fresh]:
        s.close()


@pytest.mark.parametrize("server", [{"live": 2}], indirect=True)
def test_viewers_that_read_keep_their_places(server: Server) -> None:
    import threading

    stop = threading.Event()
    readers = [_viewer(server, read=True) for _ in range(2)]

    def drain(s: socket.socket) -> None:
        s.settimeout(0.5)
        while not stop.is_set():
            try:
                if not s.recv(1 << 20):
                    return
            except TimeoutError:
                continue
            except OSError:
                return

    threads = [threading.Thread(target=drain, args=(s,), daemon=True) for s in readers]
    for t in threads:
        t.start()
    try:
        time.sleep(1.5)
        third = _viewer(server, read=True)
        assert _status(third) == 503  # both places taken by viewers that read
        third.close()
    finally:
        stop.set()
        for t in threads:
            t.join(5)
        for s in readers:
            s.close()
