"""A bounded load test of ``fuzzypass serve`` on 127.0.0.1 (``make loadtest``).

It starts the server on a free port of 127.0.0.1 (or uses ``--url http://127.0.0.1:PORT``; any other
host is refused), then for ``--seconds`` (30 by default, at most 60) runs ``--clients`` clients
(50), each a thread with its own connection and its own session cookie, mixing:

- ``/api/plan`` on 5 v 5 and 11 v 11 random scenes from ``/api/random``, ``/api/grade_map`` (the
  default 120 x 80 grid) and ``/api/simulate``;
- hostile uploads: a large ``.fis`` with many rules (then one plan with it, then back to the paper's
  system), broken ``.fis`` files, and bodies over the server's limit;

while a prober asks ``/api/health`` every 50 ms (on a connection of its own each, at most 5
waiting), from a process of its own: in the clients' process its probes would wait for the
clients' threads too, and the figure would be partly the load test's own latency.
It prints requests/s, per-endpoint p50/p95/p99 latency (as the clients saw it, send to last
byte), errors, the prober's latency, the server's RSS (the process and its children) before, at the
peak and after, and its CPU time; then each target beside its figure with pass or MISS. An error is
a connection error or timeout, a 5xx, or a status the request did not expect: a hostile upload
expects a 4xx (the large one may also be accepted), and the plan with it may also get 503 (refused
by a work budget). The exit status is 0 even when a target is missed (it is a measurement) unless
``--strict``; 2 for bad arguments.

Run: ``python scripts/loadtest.py --seconds 30`` (``make loadtest``).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import http.client
import json
import multiprocessing
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

HOST = "127.0.0.1"
MAX_SECONDS = 60.0
MAX_CLIENTS = 200
REQUEST_TIMEOUT = 10.0  # seconds for one request: bounds the run when the server hangs
PROBE_EVERY = 0.05
MAX_PROBES_IN_FLIGHT = 5  # few, so the prober adds little to the queue it measures
COOKIE = "fuzzypass_session"

TARGET_PLAN_P99_MS = 250.0
TARGET_HEALTH_P99_MS = 50.0
TARGET_RSS_MB = 500.0

PLAN = "/api/plan"
HEALTH = "/api/health"
LARGE_PLAN = "/api/plan (large system)"
UPLOAD_LARGE = "/api/system/upload (large)"
UPLOAD_BROKEN = "/api/system/upload (broken)"
UPLOAD_OVERSIZE = "/api/system/upload (oversize)"
ENDPOINTS = (
    PLAN,
    "/api/grade_map",
    "/api/simulate",
    "/api/random",
    UPLOAD_LARGE,
    LARGE_PLAN,
    "/api/system/choose",
    UPLOAD_BROKEN,
    UPLOAD_OVERSIZE,
    HEALTH,
)

#: What each client does per step, by weight (a new random scene comes every few steps).
MIX = (
    ("plan", 0.45),
    ("grade_map", 0.15),
    ("simulate", 0.30),
    ("broken", 0.04),
    ("oversize", 0.04),
    ("large", 0.02),
)


# ----------------------------------------------------------------------------- arguments


class UsageError(Exception):
    pass


def loopback_url(url: str) -> tuple[str, int]:
    """The port of an ``http://127.0.0.1:PORT`` URL; any other host, scheme or form is refused."""
    parts = urllib.parse.urlsplit(url)
    try:
        port = parts.port
    except ValueError:
        port = None
    if (
        parts.scheme != "http"
        or port is None
        or parts.netloc != f"{HOST}:{port}"  # no user info, no other spelling of the host
        or parts.path not in ("", "/")
        or parts.query
        or parts.fragment
    ):
        raise UsageError(
            f"--url must be http://{HOST}:PORT (the load test talks to loopback only), got {url!r}"
        )
    return HOST, port


def parse_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--seconds", type=float, default=30.0, help=f"load duration (default 30, at most {MAX_SECONDS:g})"
    )
    p.add_argument(
        "--clients", type=int, default=50, help=f"concurrent clients (default 50, at most {MAX_CLIENTS})"
    )
    p.add_argument("--url", default=None, help=f"a running server at http://{HOST}:PORT (default: start one)")
    p.add_argument("--seed", type=int, default=0, help="seed of the clients' choices (default 0)")
    p.add_argument("--large-rules", type=int, default=2000, help="rules of the large upload (default 2000)")
    p.add_argument("--strict", action="store_true", help="exit 1 when a target is missed")
    args = p.parse_args(argv)
    if not 0 < args.seconds <= MAX_SECONDS:
        raise UsageError(f"--seconds must be in (0, {MAX_SECONDS:g}], got {args.seconds:g}")
    if not 1 <= args.clients <= MAX_CLIENTS:
        raise UsageError(f"--clients must be in 1..{MAX_CLIENTS}, got {args.clients}")
    if not 1 <= args.large_rules <= 100_000:
        raise UsageError(f"--large-rules must be in 1..100000, got {args.large_rules}")
    if args.seed < 0:
        raise UsageError(f"--seed must be >= 0, got {args.seed}")
    if args.url is not None:
        loopback_url(args.url)
    return args


# ----------------------------------------------------------------------------- the server's processes


def _stat(pid: int) -> tuple[int, int] | None:
    """(parent pid, start time) of a process, or None when it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text[text.rindex(")") + 2 :].split()
    return int(fields[1]), int(fields[19])


def process_tree(root: int) -> dict[int, int]:
    """The pids of ``root`` and its descendants, each with its start time."""
    parents: dict[int, list[int]] = defaultdict(list)
    starts: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit() and (st := _stat(int(entry))) is not None:
            parents[st[0]].append(int(entry))
            starts[int(entry)] = st[1]
    tree: dict[int, int] = {}
    todo = [root]
    while todo:
        pid = todo.pop()
        if pid in starts and pid not in tree:
            tree[pid] = starts[pid]
            todo.extend(parents.get(pid, []))
    return tree


def rss_mb(root: int) -> tuple[float, int] | None:
    """Summed VmRSS (MB) of ``root`` and its descendants, and how many descendants; None if gone."""
    total_kb, found = 0, 0
    for pid in process_tree(root):
        try:
            for line in Path(f"/proc/{pid}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total_kb += int(line.split()[1])
                    found += 1
        except OSError:
            continue
    return (total_kb / 1024, found - 1) if found else None


def cpu_seconds(root: int) -> float | None:
    """User + system CPU seconds of ``root`` and its descendants (and the children they waited for)."""
    ticks, found = 0, False
    for pid in process_tree(root):
        try:
            text = Path(f"/proc/{pid}/stat").read_text()
        except OSError:
            continue
        fields = text[text.rindex(")") + 2 :].split()
        ticks += sum(int(f) for f in fields[11:15])
        found = True
    return ticks / os.sysconf("SC_CLK_TCK") if found else None


def listening_pid(port: int) -> int | None:
    """The pid holding the listening socket of 127.0.0.1:``port`` (for ``--url``), if visible."""
    want = f"0100007F:{port:04X}"
    inodes = set()
    try:
        for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
            cols = line.split()
            if cols[1] == want and cols[3] == "0A":
                inodes.add(f"socket:[{cols[9]}]")
    except OSError:
        return None
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            for fd in os.listdir(f"/proc/{entry}/fd"):
                if os.readlink(f"/proc/{entry}/fd/{fd}") in inodes:
                    return int(entry)
        except OSError:
            continue
    return None


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((HOST, 0))
        return int(s.getsockname()[1])


class Server:
    """``fuzzypass serve`` on 127.0.0.1 in a subprocess."""

    def __init__(self) -> None:
        self.port = free_port()
        self.log = tempfile.TemporaryFile()  # noqa: SIM115 - closed in stop()
        cmd = [sys.executable, "-m", "fuzzypass.cli", "serve", "--host", HOST, "--port", str(self.port)]
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        self.tree: dict[int, int] = {}

    def wait_ready(self, timeout: float = 30.0) -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the server exited with status {self.proc.returncode}:\n{self.output()}")
            try:
                conn = http.client.HTTPConnection(HOST, self.port, timeout=2)
                conn.request("GET", HEALTH)
                if conn.getresponse().status == 200:
                    conn.close()
                    return
                conn.close()
            except OSError:
                pass
            time.sleep(0.1)
        raise RuntimeError(f"the server did not answer {HEALTH} within {timeout:g} s:\n{self.output()}")

    def output(self) -> str:
        self.log.seek(0)
        return self.log.read().decode("utf-8", "replace")[-4000:]

    def stop(self) -> float | None:
        """SIGTERM, then SIGKILL after 10 s; the seconds it took to exit after SIGTERM (None: killed)."""
        self.tree.update(process_tree(self.proc.pid))
        start = time.monotonic()
        took: float | None
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(10)
            took = time.monotonic() - start
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            took = None
        for pid, started in self.tree.items():  # children it left behind, if they are still ours
            st = _stat(pid)
            if pid != self.proc.pid and st is not None and st[1] == started:
                with contextlib.suppress(OSError):
                    os.kill(pid, signal.SIGKILL)
        self.log.close()
        return took


# ----------------------------------------------------------------------------- clients


@dataclasses.dataclass
class Sample:
    endpoint: str
    status: int | None  # None: connection error or timeout
    ms: float
    error: str | None  # None when the answer was one the request expects


class Recorder:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.samples: list[Sample] = []

    def add(self, sample: Sample) -> None:
        with self.lock:
            self.samples.append(sample)


class Client:
    """One browser: its own keep-alive connection and its own session cookie."""

    def __init__(self, port: int, recorder: Recorder) -> None:
        self.port = port
        self.recorder = recorder
        self.conn: http.client.HTTPConnection | None = None
        self.cookie: str | None = None

    def close(self) -> None:
        if self.conn is not None:
            self.conn.close()
            self.conn = None

    def call(
        self,
        endpoint: str,
        method: str,
        path: str,
        body: bytes | None = None,
        ctype: str = "application/json",
        expect: frozenset[int] = frozenset({200}),
    ) -> tuple[int | None, bytes]:
        headers = {"Content-Type": ctype} if body is not None else {}
        if self.cookie is not None:
            headers["Cookie"] = f"{COOKIE}_{self.port}={self.cookie}"
        start = time.perf_counter()
        try:
            if self.conn is None:
                self.conn = http.client.HTTPConnection(HOST, self.port, timeout=REQUEST_TIMEOUT)
            self.conn.request(method, path, body=body, headers=headers)
            resp = self.conn.getresponse()
            data = resp.read()
            status = resp.status
            renewed = False
            for value in resp.headers.get_all("Set-Cookie") or []:
                key, _, rest = value.partition("=")
                if key.strip() == f"{COOKIE}_{self.port}":  # the server's cookie names its port
                    renewed = self.cookie is not None  # the session this client had was lost
                    self.cookie = rest.split(";", 1)[0]
            if resp.will_close:
                self.close()
        except (OSError, http.client.HTTPException) as exc:
            self.close()
            ms = (time.perf_counter() - start) * 1e3
            self.recorder.add(Sample(endpoint, None, ms, f"{type(exc).__name__}: {exc}"))
            return None, b""
        ms = (time.perf_counter() - start) * 1e3
        error = None
        if status not in expect:
            error = f"status {status} (expected {'/'.join(map(str, sorted(expect)))}): {data[:160]!r}"
        elif renewed:
            error = "a new session cookie: the server did not take the one it had issued to this client"
        self.recorder.add(Sample(endpoint, status, ms, error))
        return status, data

    def post(self, endpoint: str, path: str, obj: object, **kw: object) -> int | None:
        """POST ``obj`` as JSON; the status (not parsed: the clients share the CPUs with the server)."""
        return self.call(endpoint, "POST", path, json.dumps(obj).encode(), **kw)[0]  # type: ignore[arg-type]


FOUR_XX = frozenset(range(400, 500))


def large_fis(rules: int, seed: int) -> bytes:
    """The paper's system with ``rules`` random rules: a valid upload that is expensive to run."""
    from fuzzypass.fuzzy import Rule, dumps, load_system

    system = load_system("paper")
    rng = np.random.default_rng(seed)
    n_terms = np.array([len(v.terms) for v in system.inputs])
    ant = rng.integers(0, n_terms + 1, size=(rules, len(n_terms)))
    ant[ant.sum(axis=1) == 0, 0] = 1  # every rule names at least one input
    cons = rng.integers(1, len(system.outputs[0].terms) + 1, size=rules)
    new = tuple(Rule(tuple(int(i) for i in a), (int(c),), 1.0) for a, c in zip(ant, cons, strict=True))
    return dumps(dataclasses.replace(system, name="large", rules=new)).encode()


def broken_fis(good: bytes, rng: np.random.Generator) -> bytes:
    """A broken ``.fis``: the large one cut short, with a bad line, or not a .fis at all."""
    kind = rng.integers(0, 3)
    if kind == 0:
        return good[: int(rng.integers(10, min(len(good), 4000)))]
    if kind == 1:
        return good.replace(b"NumInputs=4", b"NumInputs=four", 1)
    return bytes(rng.integers(0, 256, size=2000, dtype=np.uint8))


def run_client(
    index: int, port: int, recorder: Recorder, deadline: float, seed: int, large: bytes, oversize: bytes
) -> None:
    rng = np.random.default_rng([seed, index])
    client = Client(port, recorder)
    names = [m for m, _ in MIX]
    weights = np.array([w for _, w in MIX])
    scene: dict[str, object] | None = None
    step = 0
    try:
        while time.monotonic() < deadline:
            if scene is None or step % 5 == 0:
                players, preset = (5, "paper") if rng.random() < 0.5 else (11, ("paper", "ssl-a")[step % 2])
                body = {"preset": preset, "players": players, "seed": int(rng.integers(0, 2**31))}
                status, data = client.call("/api/random", "POST", "/api/random", json.dumps(body).encode())
                with contextlib.suppress(ValueError, TypeError, KeyError):
                    scene = json.loads(data)["scenario"] if status == 200 else scene
                if scene is None:
                    time.sleep(0.05)
                    step += 1
                    continue
            step += 1
            action = names[int(rng.choice(len(names), p=weights / weights.sum()))]
            if action == "plan":
                client.post(PLAN, PLAN, {"scenario": scene})
            elif action == "grade_map":
                client.post("/api/grade_map", "/api/grade_map", {"scenario": scene})
            elif action == "simulate":
                team = [int(r["id"]) for r in scene["team"]]  # type: ignore[attr-defined]
                receiver = int(rng.choice([t for t in team if t != scene["possessor"]]))
                body = {"scenario": scene, "receiver": receiver, "seed": int(rng.integers(0, 2**31))}
                client.post("/api/simulate", "/api/simulate", body)
            elif action == "broken":
                client.call(
                    UPLOAD_BROKEN,
                    "POST",
                    "/api/system/upload?name=broken.fis",
                    broken_fis(large, rng),
                    "text/plain",
                    FOUR_XX,
                )
            elif action == "oversize":
                client.call(
                    UPLOAD_OVERSIZE,
                    "POST",
                    "/api/system/upload?name=huge.fis",
                    oversize,
                    "text/plain",
                    FOUR_XX,
                )
            else:
                status, _ = client.call(
                    UPLOAD_LARGE,
                    "POST",
                    "/api/system/upload?name=large.fis",
                    large,
                    "text/plain",
                    FOUR_XX | {200},
                )
                if status == 200:
                    client.post(LARGE_PLAN, PLAN, {"scenario": scene}, expect=FOUR_XX | {200, 503})
                    client.post("/api/system/choose", "/api/system/choose", {"name": "paper"})
    finally:
        client.close()


def run_prober(port: int, recorder: Recorder, stop: threading.Event, skipped: list[int]) -> None:
    """A probe of /api/health every PROBE_EVERY seconds, each on its own connection and thread.

    The probes keep their pace while the server is slow, so a stall shows in their latency (at most
    MAX_PROBES_IN_FLIGHT wait at once; a probe that finds that many waiting is not sent, and counted in
    ``skipped[0]``).
    """
    slots = threading.Semaphore(MAX_PROBES_IN_FLIGHT)
    probes: list[threading.Thread] = []
    first = Client(port, recorder)  # one session for all probes, as one monitoring client would have
    first.call(HEALTH, "GET", HEALTH)
    first.close()

    def probe() -> None:
        client = Client(port, recorder)
        client.cookie = first.cookie
        try:
            client.call(HEALTH, "GET", HEALTH)
        finally:
            client.close()
            slots.release()

    next_at = time.monotonic()
    while not stop.is_set():
        if slots.acquire(blocking=False):
            t = threading.Thread(target=probe, daemon=True)
            t.start()
            probes.append(t)
        else:
            skipped[0] += 1
        next_at += PROBE_EVERY
        stop.wait(max(0.0, next_at - time.monotonic()))
    for t in probes:
        t.join(REQUEST_TIMEOUT + 1)


def _prober_process(port: int, stop: Any, out: Any) -> None:
    """:func:`run_prober` in a child process; its samples and skipped count go back through ``out``."""
    recorder, skipped = Recorder(), [0]
    run_prober(port, recorder, stop, skipped)
    out.put(([dataclasses.astuple(x) for x in recorder.samples], skipped[0]))


def start_prober(port: int) -> tuple[Any, Any, Any]:
    """Start the prober in its own process (before any client thread): ``(process, stop, results)``."""
    ctx = multiprocessing.get_context("fork")
    stop, results = ctx.Event(), ctx.Queue()
    proc = ctx.Process(target=_prober_process, args=(port, stop, results), daemon=True)
    proc.start()
    return proc, stop, results


def finish_prober(prober: tuple[Any, Any, Any], recorder: Recorder, skipped: list[int]) -> None:
    """Stop the prober's process and add its samples to ``recorder`` (none if it died)."""
    proc, stop, results = prober
    stop.set()
    try:
        samples, skipped[0] = results.get(timeout=REQUEST_TIMEOUT + 5)
    except Exception:  # the queue is empty: the prober died; its samples are missing, not made up
        samples = []
    for x in samples:
        recorder.add(Sample(*x))
    proc.join(5)


def run_rss_sampler(pid: int | None, peak: list[float], stop: threading.Event) -> None:
    while pid is not None and not stop.wait(0.5):
        now = rss_mb(pid)
        if now is not None:
            peak[0] = max(peak[0], now[0])


# ----------------------------------------------------------------------------- report


def percentiles(ms: list[float]) -> tuple[float, float, float]:
    if not ms:
        return (float("nan"),) * 3
    p50, p95, p99 = np.percentile(np.array(ms), [50, 95, 99])
    return float(p50), float(p95), float(p99)


@dataclasses.dataclass
class Run:
    """What one run measured besides the samples."""

    planned: float  # seconds asked for
    seconds: float  # seconds the clients ran
    clients: int
    url: str
    rss_before: tuple[float, int] | None  # MB, child processes
    rss_peak: float
    rss_after: tuple[float, int] | None
    stop_seconds: float | str | None  # None: a server the load test did not start
    server_cpu: float | None
    client_cpu: float
    probes_skipped: int


def report(samples: list[Sample], run: Run) -> list[tuple[str, bool | None]]:
    """Print the figures; return each target's (name, passed), passed None when not measured."""
    by: dict[str, list[Sample]] = defaultdict(list)
    for s in samples:
        by[s.endpoint].append(s)
    load = [s for s in samples if s.endpoint != HEALTH]
    errors = [s for s in samples if s.error is not None]
    print(
        f"fuzzypass load test: {run.clients} clients with their own cookies "
        f"for {run.planned:g} s on {run.url}"
    )
    print(
        f"requests: {len(load)} from the clients in {run.seconds:.1f} s "
        f"= {len(load) / run.seconds:.1f} requests/s "
        f"(and {len(by[HEALTH])} health probes, {run.probes_skipped} not sent while "
        f"{MAX_PROBES_IN_FLIGHT} waited); errors: {len(errors)}"
    )
    print()
    print(f"{'endpoint':<32}{'count':>7}{'p50 ms':>10}{'p95 ms':>10}{'p99 ms':>10}{'errors':>8}")
    for name in (*ENDPOINTS, *sorted(set(by) - set(ENDPOINTS))):
        rows = by.get(name, [])
        p50, p95, p99 = percentiles([s.ms for s in rows])
        n_err = sum(s.error is not None for s in rows)
        print(f"{name:<32}{len(rows):>7}{p50:>10.1f}{p95:>10.1f}{p99:>10.1f}{n_err:>8}")
    statuses: dict[str, int] = defaultdict(int)
    for s in samples:
        statuses[str(s.status) if s.status is not None else "no answer"] += 1
    print("statuses: " + ", ".join(f"{k}: {v}" for k, v in sorted(statuses.items())))
    if errors:
        print("first errors:")
        seen: set[tuple[str, str]] = set()
        for s in errors:
            key = (s.endpoint, (s.error or "")[:60])
            if key not in seen and len(seen) < 8:
                seen.add(key)
                print(f"  {s.endpoint}: {s.error}")
    print()

    def mb(r: tuple[float, int] | None) -> str:
        return "n/a" if r is None else f"{r[0]:.1f} MB"

    children = "" if run.rss_after is None else f" (the server and {run.rss_after[1]} child processes)"
    peak = "n/a" if run.rss_before is None else f"{run.rss_peak:.1f} MB"
    print(f"server RSS: before {mb(run.rss_before)}, peak {peak}, after {mb(run.rss_after)}{children}")
    server_cpu = "n/a" if run.server_cpu is None else f"{run.server_cpu:.1f} s"
    print(
        f"CPU: server {server_cpu}, the load test's own clients {run.client_cpu:.1f} s, "
        f"in {run.seconds:.1f} s on {os.cpu_count()} CPUs"
    )
    if run.stop_seconds is not None:
        took = run.stop_seconds if isinstance(run.stop_seconds, str) else f"{run.stop_seconds:.2f} s"
        print(f"server exit after SIGTERM: {took}")
    print()

    _, _, plan_p99 = percentiles([s.ms for s in by.get(PLAN, [])])
    _, _, health_p99 = percentiles([s.ms for s in by.get(HEALTH, [])])
    rows = [
        ("errors", f"{len(errors)}", "= 0", len(errors) == 0),
        (
            f"{PLAN} p99 at {run.clients} clients",
            f"{plan_p99:.1f} ms",
            f"<= {TARGET_PLAN_P99_MS:g} ms",
            None if np.isnan(plan_p99) else bool(plan_p99 <= TARGET_PLAN_P99_MS),
        ),
        (
            f"{HEALTH} p99 throughout",
            f"{health_p99:.1f} ms",
            f"<= {TARGET_HEALTH_P99_MS:g} ms",
            None if np.isnan(health_p99) else bool(health_p99 <= TARGET_HEALTH_P99_MS),
        ),
        (
            "server RSS at the end",
            mb(run.rss_after),
            f"<= {TARGET_RSS_MB:g} MB",
            None if run.rss_after is None else bool(run.rss_after[0] <= TARGET_RSS_MB),
        ),
    ]
    limits = {1: (plan_p99, TARGET_PLAN_P99_MS), 2: (health_p99, TARGET_HEALTH_P99_MS)}
    if run.rss_after is not None:
        limits[3] = (run.rss_after[0], TARGET_RSS_MB)
    print("targets (ratio: the figure over its target; at most 1.00x meets it):")
    for i, (name, figure, target, passed) in enumerate(rows):
        verdict = "n/a" if passed is None else "pass" if passed else "MISS"
        value, limit = limits.get(i, (float("nan"), 1.0))
        ratio = "" if np.isnan(value) else f"{value / limit:.2f}x"
        print(f"  {name:<30}{figure:>12}   target {target:<12}{ratio:>7}  {verdict}")
    missed = sum(passed is False for *_, passed in rows)
    print("result: all targets met" if missed == 0 else f"result: {missed} of {len(rows)} targets missed")
    return [(name, passed) for name, _, _, passed in rows]


# ----------------------------------------------------------------------------- main


def main(argv: list[str] | None = None) -> int:
    try:
        args = parse_args(sys.argv[1:] if argv is None else argv)
    except UsageError as exc:
        print(f"loadtest: {exc}", file=sys.stderr)
        return 2
    large = large_fis(args.large_rules, args.seed)
    oversize = b"%" * ((1 << 20) + 1024)  # over the server's 1 MiB body limit
    server: Server | None = None
    if args.url is None:
        server = Server()
        try:
            server.wait_ready()
        except RuntimeError as exc:
            server.stop()
            print(f"loadtest: {exc}", file=sys.stderr)
            return 1
        port, pid = server.port, server.proc.pid
    else:
        _, port = loopback_url(args.url)
        try:
            conn = http.client.HTTPConnection(HOST, port, timeout=REQUEST_TIMEOUT)
            conn.request("GET", HEALTH)
            status = conn.getresponse().status
            conn.close()
        except (OSError, http.client.HTTPException) as exc:
            print(f"loadtest: no server answers at {args.url} ({exc})", file=sys.stderr)
            return 1
        if status != 200:
            print(f"loadtest: http://{HOST}:{port}{HEALTH} answers {status}, not 200", file=sys.stderr)
            return 1
        pid = listening_pid(port)
    url = f"http://{HOST}:{port}/" + (" (server started by the load test)" if server else "")

    recorder = Recorder()
    rss_before = rss_mb(pid) if pid is not None else None
    cpu_before = cpu_seconds(pid) if pid is not None else None
    own_cpu_before = time.process_time()
    peak = [rss_before[0] if rss_before else 0.0]
    stop = threading.Event()
    skipped = [0]
    prober = start_prober(port)  # forked before any thread of this process starts
    helpers = [threading.Thread(target=run_rss_sampler, args=(pid, peak, stop), daemon=True)]
    for t in helpers:
        t.start()
    start = time.monotonic()
    deadline = start + args.seconds
    clients = [
        threading.Thread(
            target=run_client, args=(i, port, recorder, deadline, args.seed, large, oversize), daemon=True
        )
        for i in range(args.clients)
    ]
    for t in clients:
        t.start()
    for t in clients:
        t.join(max(0.0, deadline + REQUEST_TIMEOUT * 3 - time.monotonic()))
    elapsed = time.monotonic() - start
    stop.set()
    finish_prober(prober, recorder, skipped)
    for t in helpers:
        t.join(REQUEST_TIMEOUT + 1)
    rss_after = rss_mb(pid) if pid is not None else None
    cpu_after = cpu_seconds(pid) if pid is not None else None
    if rss_after is not None:
        peak[0] = max(peak[0], rss_after[0])
    stop_seconds: float | str | None = None
    if server is not None:
        took = server.stop()
        stop_seconds = took if took is not None else "did not exit within 10 s (killed)"
    with recorder.lock:
        samples = list(recorder.samples)
    run = Run(
        planned=args.seconds,
        seconds=elapsed,
        clients=args.clients,
        url=url,
        rss_before=rss_before,
        rss_peak=peak[0],
        rss_after=rss_after,
        stop_seconds=stop_seconds,
        server_cpu=None if cpu_before is None or cpu_after is None else cpu_after - cpu_before,
        client_cpu=time.process_time() - own_cpu_before,
        probes_skipped=skipped[0],
    )
    results = report(samples, run)
    return 1 if args.strict and any(passed is False for _, passed in results) else 0


if __name__ == "__main__":
    sys.exit(main())
