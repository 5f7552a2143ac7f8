"""scripts/loadtest.py (``make loadtest``): run very briefly on 127.0.0.1, and its refusal of other hosts.

The load test is a measurement: these tests check that it runs bounded, prints every figure and target,
and talks to loopback only; they do not assert the figures.
"""

from __future__ import annotations

import importlib.util
import re
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "loadtest.py"


def _load() -> ModuleType:
    spec = importlib.util.spec_from_file_location("fuzzypass_loadtest", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


loadtest = _load()


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    # bounded: each run here takes 3 to 7 s on an idle machine (it bounds itself: --seconds, then at
    # most three request timeouts, and the server's start and stop)
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=300, check=False
    )


def _assert_all_figures(out: str, clients: int) -> None:
    assert re.search(r"^requests: \d+ from the clients in [\d.]+ s = [\d.]+ requests/s", out, re.M), out
    assert re.search(r"^endpoint\s+count\s+p50 ms\s+p95 ms\s+p99 ms\s+errors$", out, re.M), out
    for endpoint in loadtest.ENDPOINTS:
        assert re.search(rf"^{re.escape(endpoint)}\s+\d+(\s+(nan|[\d.]+)){{3}}\s+\d+$", out, re.M), endpoint
    assert re.search(r"^/api/plan\s+[1-9]\d*\s", out, re.M), "no plan was measured"
    assert re.search(r"^/api/health\s+[1-9]\d*\s", out, re.M), "the prober measured nothing"
    assert re.search(r"^server RSS: before [\d.]+ MB, peak [\d.]+ MB, after [\d.]+ MB", out, re.M), out
    targets = {
        "errors": r"\d+",
        f"/api/plan p99 at {clients} clients": r"[\d.]+ ms",
        "/api/health p99 throughout": r"[\d.]+ ms",
        "server RSS at the end": r"[\d.]+ MB",
    }
    for name, figure in targets.items():
        assert re.search(rf"^  {re.escape(name)}\s+{figure}\s+target .+\s(pass|MISS)$", out, re.M), name
    assert re.search(r"^result: (all targets met|\d of 4 targets missed)$", out, re.M), out


def test_loadtest_runs_briefly_against_its_own_server_and_prints_every_figure_and_target() -> None:
    start = time.monotonic()
    done = _run("--seconds", "3", "--clients", "5", "--large-rules", "100")
    took = time.monotonic() - start
    assert done.returncode == 0, done.stderr
    # measured 7.0 s at best (3 s of load, the server's start and stop); bound 90 s
    assert took < 90, took
    _assert_all_figures(done.stdout, 5)
    assert "(server started by the load test)" in done.stdout
    assert re.search(r"^server exit after SIGTERM: [\d.]+ s$", done.stdout, re.M), done.stdout


@pytest.fixture
def server_port() -> Iterator[int]:
    """``fuzzypass serve`` on a free port of 127.0.0.1, stopped after the test."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = int(s.getsockname()[1])
    cmd = [sys.executable, "-m", "fuzzypass.cli", "serve", "--host", "127.0.0.1", "--port", str(port)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120  # about 2 s on an idle machine
        while time.monotonic() < deadline:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                assert proc.poll() is None, "the server exited"
                time.sleep(0.1)
        yield port
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def test_loadtest_measures_a_running_server_given_by_url_including_its_rss(server_port: int) -> None:
    done = _run("--url", f"http://127.0.0.1:{server_port}", "--seconds", "1", "--clients", "3")
    assert done.returncode == 0, done.stderr
    _assert_all_figures(done.stdout, 3)
    assert "server exit after SIGTERM" not in done.stdout  # a server it did not start is left running


def test_a_load_test_client_keeps_the_session_the_server_gave_it(server_port: int) -> None:
    """Each client is one browser: the large upload and the plan with it land in one session."""
    recorder = loadtest.Recorder()
    client = loadtest.Client(server_port, recorder)
    try:
        client.call("/api/health", "GET", "/api/health")
        first = client.cookie
        assert first is not None
        body = b'{"name": "paper"}'
        client.call("/api/system/choose", "POST", "/api/system/choose", body)
        client.call("/api/health", "GET", "/api/health")
        assert client.cookie == first
        assert [s.error for s in recorder.samples] == [None, None, None]
        client.cookie = "0" * len(first)  # a cookie the server did not issue: the client notices
        client.call("/api/health", "GET", "/api/health")
        assert recorder.samples[-1].error is not None and "new session cookie" in recorder.samples[-1].error
    finally:
        client.close()


@pytest.mark.parametrize(
    "url",
    [
        "http://10.0.0.1:8000",
        "http://192.168.1.1:8000/",
        "http://localhost:8000",
        "http://[::1]:8000",
        "http://0.0.0.0:8000",
        "http://127.0.0.1.example.com:80",
        "https://127.0.0.1:8000",
        "http://127.0.0.1",
        "http://127.0.0.1:8000/api",
        "http://user@evil.example:8000@127.0.0.1:1",
    ],
)
def test_loadtest_refuses_a_url_that_is_not_loopback(url: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert loadtest.main(["--url", url, "--seconds", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("loadtest: --url must be http://127.0.0.1:PORT"), err
    assert err.count("\n") == 1


@pytest.mark.parametrize(
    "args", [["--seconds", "61"], ["--seconds", "0"], ["--clients", "0"], ["--clients", "201"]]
)
def test_loadtest_refuses_a_run_beyond_its_bounds(
    args: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert loadtest.main(args) == 2
    assert capsys.readouterr().err.startswith("loadtest: --")


def test_loadtest_stops_at_once_when_no_server_answers_at_the_url(capsys: pytest.CaptureFixture[str]) -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = int(s.getsockname()[1])  # nothing listens once it is closed
    assert loadtest.main(["--url", f"http://127.0.0.1:{port}", "--seconds", "30"]) == 1
    assert capsys.readouterr().err.startswith(f"loadtest: no server answers at http://127.0.0.1:{port}")
