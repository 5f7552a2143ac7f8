"""``--ray`` with a deadline (issue 28, case 7): a port that accepts and never answers exits 2 in time.

Everything on 127.0.0.1: a listening socket that accepts connections and says nothing.
"""

from __future__ import annotations

import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator

import pytest

from fuzzypass import cluster


@pytest.fixture
def silent_port() -> Iterator[int]:
    """A loopback port that accepts every connection and never sends a byte."""
    server = socket.create_server(("127.0.0.1", 0))
    held: list[socket.socket] = []
    stop = threading.Event()

    def accept() -> None:
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                held.append(server.accept()[0])
            except TimeoutError:
                continue
            except OSError:
                return

    t = threading.Thread(target=accept, daemon=True)
    t.start()
    try:
        yield int(server.getsockname()[1])
    finally:
        stop.set()
        t.join(5)
        for s in held:
            s.close()
        server.close()


def test_connect_to_a_port_that_never_answers_fails_at_the_deadline_naming_it(
    silent_port: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    ray = pytest.importorskip("ray")
    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    monkeypatch.setattr(ray, "init", lambda **kwargs: pytest.fail("Ray was asked to join a silent address"))
    started = time.monotonic()
    with pytest.raises(
        cluster.ClusterError, match=rf"'127\.0\.0\.1:{silent_port}'.*did not answer within 1\.5 s"
    ):
        cluster.connect(f"127.0.0.1:{silent_port}", timeout=1.5)
    took = time.monotonic() - started
    assert 1.4 <= took < 15  # measured 1.50 s


def test_a_port_that_answers_but_not_as_ray_does_is_refused_naming_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    ray = pytest.importorskip("ray")
    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    monkeypatch.setattr(ray, "init", lambda **kwargs: pytest.fail("Ray was asked to join a web server"))
    monkeypatch.delenv("RAY_USE_TLS", raising=False)
    server = socket.create_server(("127.0.0.1", 0))
    port = server.getsockname()[1]

    def answer() -> None:
        conn, _ = server.accept()
        with conn:
            conn.recv(64)
            conn.sendall(b"HTTP/1.1 400 Bad Request\r\n\r\n")

    t = threading.Thread(target=answer, daemon=True)
    t.start()
    try:
        with pytest.raises(cluster.ClusterError, match=rf"'127\.0\.0\.1:{port}'.*not as a Ray head does"):
            cluster.connect(f"127.0.0.1:{port}", timeout=5.0)
    finally:
        t.join(5)
        server.close()


def test_an_http2_answer_passes_the_probe_and_ray_is_asked() -> None:
    server = socket.create_server(("127.0.0.1", 0))
    port = server.getsockname()[1]

    def answer() -> None:
        conn, _ = server.accept()
        with conn:
            conn.recv(64)
            conn.sendall(bytes([0, 0, 0, 4, 0, 0, 0, 0, 0]))  # an empty SETTINGS frame, as gRPC sends

    t = threading.Thread(target=answer, daemon=True)
    t.start()
    try:
        cluster._probe(f"127.0.0.1:{port}", 5.0)  # no exception: Ray would be asked next
    finally:
        t.join(5)
        server.close()


def _fuzzypass(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "fuzzypass.cli", *args],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


def test_evaluate_with_ray_at_a_silent_port_exits_2_within_its_ray_timeout(silent_port: int) -> None:
    pytest.importorskip("ray")
    started = time.monotonic()
    done = _fuzzypass(
        "evaluate", "--scenarios", "10", "--ray", f"127.0.0.1:{silent_port}", "--ray-timeout", "1.5"
    )
    took = time.monotonic() - started
    assert done.returncode == 2, done.stderr
    assert f"127.0.0.1:{silent_port}" in done.stderr and "did not answer within 1.5 s" in done.stderr
    assert "Traceback" not in done.stderr
    assert took < 60  # measured about 4 s (1.5 s of it the deadline, the rest the start); it hung for minutes


@pytest.mark.parametrize("value", ["0", "-1", "nan", "601"])
def test_a_ray_timeout_out_of_range_exits_2(value: str) -> None:
    pytest.importorskip("ray")
    done = _fuzzypass("evaluate", "--scenarios", "10", "--ray", "127.0.0.1:1", "--ray-timeout", value)
    assert done.returncode == 2 and "--ray-timeout" in done.stderr, done.stderr
