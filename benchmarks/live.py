"""Live-game benchmarks: decision latency of ``fuzzypass live`` over loopback, replay speed, seeking
in a recorded game and the page's live stream.

Run alone (``python benchmarks/live.py``) or from ``make bench``. Every socket is
on 127.0.0.1; every loop is bounded.
"""

from __future__ import annotations

import io
import json
import os
import random
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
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
#: Targets of the games page (issue 13): the slowest seek in a 10-minute 11 v 11 log, on the server,
#: and world frames a second on the page's live stream (``/api/live/stream``).
SEEK_MS = 200.0
STREAM_FPS = 30.0


def game_packets(
    captures: int, cameras: int = 4, seed: int = 0, players: int | None = None
) -> list[tuple[float, bytes]]:
    """``captures`` 60 Hz captures of an 11 v 11 (or ``players`` a side) ssl-a game where we hold the
    ball: (send time, datagram).

    The robots move a little every capture (sensor noise of 2 mm), so no two frames are alike.
    """
    scene = fuzzypass.random_scenario(seed, "ssl-a", players)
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


def bench_seek(minutes: float = 10.0, seeks: int = 30) -> None:
    """Seeking in a written ``minutes`` 11 v 11 60 Hz 4-camera log, as the page's replay asks the server."""
    from fuzzypass.games import GameLog
    from fuzzypass.world.sources.ssl_game import write_game_log

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "game.log"
        start = time.perf_counter()
        info = write_game_log(str(path), minutes * 60)
        wrote = time.perf_counter() - start
        start = time.perf_counter()
        with GameLog.open(path) as game:
            indexed = time.perf_counter() - start
            rng = random.Random(13)
            times = []
            for _ in range(seeks):
                start = time.perf_counter()
                game.state_at(
                    rng.uniform(0.0, minutes * 60), lambda: Decider(WorldModel(team="yellow", preset="ssl-a"))
                )
                times.append((time.perf_counter() - start) * 1e3)
        size = path.stat().st_size
    worst = max(times)
    print(
        f"seek    {minutes:g}-minute 11v11 60 Hz 4-camera log ({size / 1e6:.0f} MB, {info['vision']:,} vision packets): "
        f"written in {wrote:.1f} s, indexed in {indexed:.2f} s; {seeks} seeks: median {float(np.median(times)):.1f} ms, "
        f"max {worst:.1f} ms (target max <= {SEEK_MS:g} ms: {'met' if worst <= SEEK_MS else 'NOT met'}, "
        f"ratio {worst / SEEK_MS:.2f})"
    )


def bench_stream(players: int = 11, cameras: int = 4, events: int = 300) -> None:
    """World frames a second on ``/api/live/stream`` of the app watching a game at 60 Hz over loopback."""
    from fastapi.testclient import TestClient

    from fuzzypass.web import create_app
    from fuzzypass.web.live_feed import LiveFeed
    from fuzzypass.world.sources.udp import Address

    # more captures than the events need at the target rate (the sender stops when the stream has them)
    packets = game_packets(int(events / STREAM_FPS * 60) + 600, cameras=cameras, players=players)
    streams = {"vision": Address("127.0.0.1", 0), "referee": Address("127.0.0.1", 0)}
    feed = LiveFeed(streams, Decider(WorldModel(team="yellow", preset="ssl-a")))
    vision, referee = feed.receiver.bound("vision").port, feed.receiver.bound("referee").port
    stop = threading.Event()

    def send() -> None:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
            tx.sendto(referee_packet("FORCE_START"), ("127.0.0.1", referee))
            start = time.monotonic()
            for t, p in packets:
                wait = start + (t - T0) - time.monotonic()
                if wait > 0 and stop.wait(wait):
                    return
                tx.sendto(p, ("127.0.0.1", vision))

    sender = threading.Thread(target=send, daemon=True)
    with TestClient(create_app(live=feed)) as client:
        sender.start()
        try:
            deadline = time.monotonic() + 30
            while client.get("/api/live/frame").status_code == 404 and time.monotonic() < deadline:
                time.sleep(0.05)
            with client.stream("GET", "/api/live/stream", params={"max_events": events}) as r:
                text = r.read().decode()
        finally:
            stop.set()
            sender.join(5)
    frames = [json.loads(line[6:]) for line in text.splitlines() if line.startswith("data: ")]
    if len(frames) < 2:
        print(f"stream  no frames on the live stream ({len(frames)})")
        return
    numbers = {f["frame"] for f in frames}
    span = frames[-1]["t"] - frames[0]["t"]
    rate = (len(numbers) - 1) / span  # world frames shown per second of the game
    print(
        f"stream  /api/live/stream, {players}v{players}, {cameras} cameras at 60 Hz: {len(frames)} events over {span:.2f} s of the game, "
        f"{rate:.1f} world frames/s (target >= {STREAM_FPS:g}: {'met' if rate >= STREAM_FPS else 'NOT met'}, "
        f"ratio {rate / STREAM_FPS:.2f})"
    )


def bench_floods() -> None:
    """``fuzzypass live`` on a 60 Hz loopback game under floods (issue 28): decisions a second and the p99
    frame age during each flood, against the targets, with the flood's datagrams as counted."""
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    import test_live_floods as floods

    for kind, what in (
        ("garbage", "garbage from another sender, 20k/s"),
        ("small", "valid small frames from another sender, 20k/s"),
        ("big", "60 kB frames of 2,000 robots from another sender, 1k/s"),
        ("garbage_from_sender", "garbage from the game's own sender, 20k/s"),
        ("small_from_sender", "valid small frames from the game's own sender, 20k/s"),
        ("big_from_sender", "60 kB frames of 2,000 robots from the game's own sender, 1k/s"),
    ):
        got = floods.run_live(kind)
        if not got["during"]:
            print(f"flood   {what}: no decision during the flood; {got['err'].strip()}")
            continue
        rate, p99 = floods.rate_and_age(got)
        fig = floods.summary_figures(got["err"])
        unread = re.search(r"unread (\d+)", got["err"])
        fig["unread"] = float(unread.group(1)) if unread else 0.0
        counted = ", ".join(
            f"{k} {int(fig.get(k, 0))}" for k in ("unknown_source", "kernel", "malformed", "unread")
        )
        print(
            f"flood   {what}: {rate:.1f} decisions/s (target >= {floods.TARGET_RATE:g}, ratio "
            f"{rate / floods.TARGET_RATE:.2f}), p99 frame age {p99:.1f} ms (target <= {floods.TARGET_AGE_MS:g}, "
            f"ratio {p99 / floods.TARGET_AGE_MS:.2f}); {got['sent']} sent, counted {counted}"
        )


def main() -> None:
    bench_replay()
    bench_seek()
    bench_stream(6, 2)  # the live game of the page tests (tests/loopback.py)
    bench_stream()
    bench_live()
    bench_floods()


if __name__ == "__main__":
    main()
