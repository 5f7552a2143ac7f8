"""``fuzzypass live`` under floods: it keeps deciding on the real stream, on fresh frames, and counts the drops.

A 6 v 6 game at 60 Hz with 2 cameras (``tests/loopback.py``) is the real stream. Beside it
a flood goes to the same vision port for :data:`FLOOD_S` seconds: garbage, valid small
frames or 60 kB frames of 2,000 robots from another socket, or garbage from the real
sender's own socket. Every socket is on 127.0.0.1 (unicast, never multicast), every loop
is bounded by a duration.

The issue's targets are at least :data:`TARGET_RATE` decisions a second and a p99 frame age
(``latency_ms``: from the kernel's arrival of the frame's datagram) under
:data:`TARGET_AGE_MS`. Measured on the 2-core machine with both cores busy (two
``nice -n 19`` spinning processes): see ``benchmarks/live.py``'s ``bench_floods``, which
prints figure, target and ratio. The wall-clock bounds here are ten times looser than measured
(:data:`MIN_RATE`, :data:`MAX_AGE_MS`); what the tests hold firmly is that the decisions go on
during the flood, all on the real stream's cameras, and that the flood is counted (refused,
unread or dropped by the kernel).
"""

from __future__ import annotations

import json
import os
import pickle
import re
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import fuzzypass
from fuzzypass.world.sources.ssl_schema import WrapperPacket
from fuzzypass.world.sources.ssl_synthetic import vision_packets
from loopback import LoopbackSender

pytest.importorskip("google.protobuf")

#: The issue's targets.
TARGET_RATE = 20.0
TARGET_AGE_MS = 100.0
#: This test's bounds: ten times looser than the worst measured on the 2-core machine under a load
#: of 12 (14 decisions/s and a p99 age of 300 ms with garbage from the locked sender; 26-47/s and
#: 135-173 ms with floods from another sender); the targets are measured by the benchmark.
MIN_RATE = 1.4
MAX_AGE_MS = 3000.0
#: Seconds of flood, after :data:`CALM_S` of the real stream alone.
FLOOD_S = 3.0
CALM_S = 1.5


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def big_frame(robots: int = 2000, camera: int = 3) -> bytes:
    """A vision packet of about 60 kB: ``robots`` yellow robots on one camera."""
    p = WrapperPacket()
    d = p.detection
    d.frame_number, d.camera_id, d.t_capture, d.t_sent = 7, camera, time.time(), time.time()
    for i in range(robots):
        d.robots_yellow.add(robot_id=i % 16, x=float(i), y=0.0, confidence=0.5, pixel_x=0, pixel_y=0)
    data = p.SerializeToString()
    assert 50_000 < len(data) < 65_000, len(data)
    return data


def small_frames() -> list[bytes]:
    scene = fuzzypass.random_scenario(11, "ssl-a", 6)
    return [
        p for i in range(32) for p in vision_packets(scene, cameras=4, frame_number=10_000 + i, t_capture=1.0)
    ]


def garbage() -> list[bytes]:
    rng = np.random.default_rng(5)
    return [rng.bytes(int(n)) for n in rng.integers(20, 200, 64)]


#: The flooding process: sends the pickled packets in turn at a rate for a time (its own process, so that
#: it takes no time from the game's thread), from the socket of file descriptor FD if given.
FLOOD = """
import pickle, socket, sys, time
path, port, rate, seconds, fd = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
packets = pickle.load(open(path, "rb"))
sock = socket.socket(fileno=fd) if fd >= 0 else socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
began, sent = time.monotonic(), 0
while time.monotonic() - began < seconds:
    for _ in range(50):
        try:
            sock.sendto(packets[sent % len(packets)], ("127.0.0.1", port))
        except OSError:
            pass
        sent += 1
    time.sleep(max(0.0, began + sent / rate - time.monotonic()))
print(sent)
"""


def flood(packets: list[bytes], port: int, rate: float, seconds: float, sock: socket.socket | None) -> int:
    """Send ``packets`` in turn at about ``rate`` a second for ``seconds`` from a child process; how many."""
    with tempfile.NamedTemporaryFile(suffix=".pickle") as f:
        pickle.dump(packets, f)
        f.flush()
        fd = -1 if sock is None else sock.fileno()
        argv = [sys.executable, "-c", FLOOD, f.name, str(port), str(rate), str(seconds), str(fd)]
        done = subprocess.run(
            argv, capture_output=True, text=True, timeout=seconds + 30, pass_fds=() if fd < 0 else (fd,)
        )
    assert done.returncode == 0, done.stderr
    return int(done.stdout)


def run_live(kind: str) -> dict[str, Any]:
    """``fuzzypass live`` on the loopback game with a flood of ``kind``: its lines, summary and the window."""
    vision, referee = free_port(), free_port()
    cmd = [
        sys.executable, "-m", "fuzzypass.cli", "live", "--team", "yellow", "--field", "ssl-a",
        "--vision", f"127.0.0.1:{vision}", "--referee", f"127.0.0.1:{referee}",
        "--duration", str(CALM_S + FLOOD_S + 1.0),
    ]  # fmt: skip
    make, rate = {
        "garbage": (garbage, 20_000.0),
        "small": (small_frames, 20_000.0),
        "big": (lambda: [big_frame()], 1_000.0),
        "garbage_from_sender": (garbage, 20_000.0),
        "small_from_sender": (small_frames, 20_000.0),
        "big_from_sender": (lambda: [big_frame()], 1_000.0),
    }[kind]
    packets = make()
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    # stdout to a file, not a pipe: nobody reads a pipe while flooding, and a full one would stall `live`
    with tempfile.TemporaryFile(mode="w+") as sink:
        proc = subprocess.Popen(cmd, stdout=sink, stderr=subprocess.PIPE, text=True, env=env)
        try:
            assert proc.stderr is not None and "listening" in proc.stderr.readline()
            with LoopbackSender(vision, referee, seconds=CALM_S + FLOOD_S + 3.0) as game:
                time.sleep(CALM_S)
                t0 = time.time()
                own = game.sock if kind.endswith("_from_sender") else None
                sent = flood(packets, vision, rate, FLOOD_S, own)
                t1 = time.time()
                _, err = proc.communicate(timeout=60)
        finally:
            proc.kill()
        sink.seek(0)
        out = sink.read()
    lines = [json.loads(x) for x in out.splitlines() if x.strip()]
    # decisions on frames captured during the flood (after its first half second)
    during = [x for x in lines if t0 + 0.5 <= x["timestamp"] <= t1]
    return {"lines": lines, "during": during, "err": err, "window": t1 - t0 - 0.5, "sent": sent}


def rate_and_age(got: dict[str, Any]) -> tuple[float, float]:
    during = got["during"]
    assert during, got["err"]
    ages = np.array([x["latency_ms"] for x in during])
    return len(during) / got["window"], float(np.percentile(ages, 99))


def summary_figures(err: str) -> dict[str, float]:
    """The summary's decisions a second, p99 latency and drops by kind."""
    rate = re.search(r"([\d.]+) decisions/s", err)
    p99 = re.search(r"p99 ([\d.]+) ms", err)
    drops = dict(re.findall(r"(\w+) (\d+)", err.split("dropped: ", 1)[1].split("\n", 1)[0]))
    assert rate and p99, err
    return {
        "rate": float(rate.group(1)),
        "p99": float(p99.group(1)),
        **{k: float(v) for k, v in drops.items()},
    }


def check_flood(kind: str, counted: Callable[[dict[str, float]], bool]) -> None:
    got = run_live(kind)
    rate, p99 = rate_and_age(got)
    assert rate >= MIN_RATE, (kind, rate, got["err"])
    assert p99 <= MAX_AGE_MS, (kind, p99, got["err"])
    assert all(x["source"] in ("vision:0", "vision:1") for x in got["during"]), "a decision on the flood"
    figures = summary_figures(got["err"])
    assert figures["rate"] >= MIN_RATE and counted(figures), got["err"]


def test_garbage_flood_from_another_sender_leaves_the_decisions_going() -> None:
    check_flood("garbage", lambda f: f["unknown_source"] > 10_000)


def test_valid_small_frames_from_another_sender_never_displace_the_game() -> None:
    check_flood("small", lambda f: f["unknown_source"] > 10_000)


def test_big_frames_from_another_sender_leave_the_decisions_going() -> None:
    check_flood("big", lambda f: f["unknown_source"] + f.get("kernel", 0) > 1_000)


def test_garbage_flood_from_the_locked_sender_is_read_not_decoded() -> None:
    got = run_live("garbage_from_sender")
    rate, p99 = rate_and_age(got)
    assert rate >= MIN_RATE and p99 <= MAX_AGE_MS, (rate, p99, got["err"])
    unread = int(re.search(r"unread (\d+)", got["err"]).group(1))  # type: ignore[union-attr]
    figures = summary_figures(got["err"])
    # the garbage is read and counted: most of it superseded unread, the newest of each poll malformed
    bad = sum(figures.get(k, 0) for k in ("malformed", "missing", "bad_value", "wrong_type", "kernel"))
    assert unread + bad > 0.5 * got["sent"], got["err"]


def test_valid_frames_flooding_from_the_locked_sender_leave_the_decisions_going() -> None:
    """The issue's worst case: the locked sender itself floods valid frames; the newest per camera is decoded."""
    for kind in ("small_from_sender", "big_from_sender"):
        got = run_live(kind)
        rate, p99 = rate_and_age(got)
        assert rate >= MIN_RATE and p99 <= MAX_AGE_MS, (kind, rate, p99, got["err"])
        unread = int(re.search(r"unread (\d+)", got["err"]).group(1))  # type: ignore[union-attr]
        figures = summary_figures(got["err"])
        assert unread + figures.get("kernel", 0) > 0.5 * got["sent"], (kind, got["err"])
