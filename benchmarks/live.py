"""Live-game benchmarks: decision latency of ``fuzzypass live`` over loopback, and replay speed.

Run alone (``python benchmarks/live.py``) or from ``make bench``. Every socket is
on 127.0.0.1; every loop is bounded.
"""

from __future__ import annotations

import io
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from typing import Any

import numpy as np

import fuzzypass
from fuzzypass.cli.replay import REPLAY_BATCH
from fuzzypass.decisions import Decider
from fuzzypass.world.live import WorldModel
from fuzzypass.world.sources.ssl_decode import decode_vision
from fuzzypass.world.sources.ssl_log import MSG_REFEREE, MSG_VISION_2014, LogReader, LogWriter
from fuzzypass.world.sources.ssl_synthetic import referee_packet, vision_packets

T0 = 1_700_000_000.0
#: Targets of issue 12.
LATENCY_P99_MS = 3.0
REPLAY_PLAN_FPS = 2000.0
REPLAY_PARSE_FPS = 50000.0


def game_packets(captures: int, cameras: int = 4, seed: int = 0) -> list[tuple[float, bytes]]:
    """``captures`` 60 Hz captures of an 11 v 11 ssl-a game where we hold the ball: (send time, datagram).

    The robots move a little every capture (sensor noise of 2 mm), so no two frames are alike.
    """
    scene = fuzzypass.random_scenario(seed, "ssl-a")
    rng = np.random.default_rng(seed)
    out = []
    for i in range(captures):
        t = T0 + i / 60
        packets = vision_packets(scene, cameras=cameras, frame_number=i, t_capture=t, noise=0.002, rng=rng)
        for j, p in enumerate(packets):
            out.append((t + (j + 0.5) / (60 * cameras), p))  # cameras are not in step
    return out


def _log_bytes(packets: list[tuple[float, bytes]]) -> bytes:
    buf = io.BytesIO()
    with LogWriter(buf) as w:
        w.write(int((T0 - 1) * 1e9), MSG_REFEREE, referee_packet("NORMAL_START"))
        for t, p in packets:
            w.write(int(t * 1e9), MSG_VISION_2014, p)
    return buf.getvalue()


def bench_replay(captures: int = 1000) -> None:
    """Frames per second of a replay: planning every frame, tracking only, and decoding only."""
    packets = game_packets(captures)
    data = _log_bytes(packets)
    frames = len(packets)

    def replay(plan: bool, batch: int = REPLAY_BATCH) -> float:
        decider = Decider(WorldModel(team="yellow", preset="ssl-a"))
        taken: list[Any] = []
        start = time.perf_counter()
        with LogReader(io.BytesIO(data)) as reader:
            for rec in reader:
                stream = "referee" if rec.kind == MSG_REFEREE else "vision"
                if decider.feed(stream, rec.payload, time.time_ns()):
                    if plan:  # as `fuzzypass replay` does
                        taken.append(decider.take())
                        if len(taken) >= batch:
                            decider.finish(taken)
                            taken.clear()
                    else:
                        decider.world.snapshot()
                        decider.discard()
        decider.finish(taken)
        elapsed = time.perf_counter() - start
        if plan:
            assert decider.stats.plans > 0.9 * frames, decider.stats.summary()
        return frames / elapsed

    replay(True)  # warm up
    with_plan = max(replay(True) for _ in range(2))
    one_by_one = max(replay(True, 1) for _ in range(2))
    tracked = max(replay(False) for _ in range(2))
    payloads = [p for _, p in packets]
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        for p in payloads:
            decode_vision(p)
        best = min(best, time.perf_counter() - start)
    parsed = frames / best
    print(
        f"replay  11v11, 4 cameras, {frames} frames: planning every frame {with_plan:,.0f} frames/s "
        f"in batches of {REPLAY_BATCH} (target {REPLAY_PLAN_FPS:,.0f}, ratio {with_plan / REPLAY_PLAN_FPS:.2f}; "
        f"one by one {one_by_one:,.0f}); "
        f"tracking only {tracked:,.0f} frames/s; decoding only {parsed:,.0f} frames/s "
        f"(target {REPLAY_PARSE_FPS:,.0f}, ratio {parsed / REPLAY_PARSE_FPS:.2f})"
    )


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def bench_live(seconds: float = 10.0) -> None:
    """Decision latency of a running ``fuzzypass live``, fed 240 datagrams/s (4 cameras at 60 Hz) over loopback."""
    packets = game_packets(int(seconds * 60))
    vision, referee = _free_port(), _free_port()
    cmd = [
        sys.executable, "-m", "fuzzypass.cli", "live", "--team", "yellow", "--field", "ssl-a",
        "--vision", f"127.0.0.1:{vision}", "--referee", f"127.0.0.1:{referee}",
        "--duration", str(seconds + 3),
    ]  # fmt: skip
    # stdout to a file, not a pipe: nobody reads a pipe while sending, and a full one would stall the loop
    with tempfile.TemporaryFile(mode="w+") as sink:
        proc = subprocess.Popen(
            cmd, stdout=sink, stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"}
        )
        assert proc.stderr is not None
        ready = proc.stderr.readline()
        if "listening" not in ready:
            proc.kill()
            print(f"live    could not start: {ready.strip()}")
            return
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
            tx.sendto(referee_packet("NORMAL_START"), ("127.0.0.1", referee))
            start = time.monotonic()
            for t, p in packets:
                wait = start + (t - T0) - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
                tx.sendto(p, ("127.0.0.1", vision))
            sent_for = time.monotonic() - start
        _, err = proc.communicate(timeout=seconds + 30)
        sink.seek(0)
        out = sink.read()
    lines = [json.loads(x) for x in out.splitlines() if x.strip()]
    lat = np.array([x["latency_ms"] for x in lines if x["plan"] is not None])
    skipped = sum(x["skipped"] for x in lines)
    if not lat.size:
        print(f"live    no decisions with a plan; stderr: {err.strip()}")
        return
    p50, p99 = np.percentile(lat, [50, 99])
    print(
        f"live    11v11, 4 cameras at 60 Hz ({len(packets) / sent_for:.0f} datagrams/s for {sent_for:.1f} s): "
        f"{len(lines)} decisions ({lat.size} with a plan), {skipped} frames skipped; latency p50 {p50:.2f} ms, "
        f"p99 {p99:.2f} ms (target p99 <= {LATENCY_P99_MS:g} ms: {'met' if p99 <= LATENCY_P99_MS else 'NOT met'}, "
        f"ratio {p99 / LATENCY_P99_MS:.2f})"
    )


def main() -> None:
    bench_replay()
    bench_live()


if __name__ == "__main__":
    main()
