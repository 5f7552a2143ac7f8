"""Which sender a stream uses: chosen by content, never blinded by a stray datagram, re-locked after silence.

Every socket is on 127.0.0.1 (unicast), every loop bounded by a deadline of a few seconds.
"""

from __future__ import annotations

import io
import json
import socket
import threading
import time

import pytest

import fuzzypass
from fuzzypass.world.sources.senders import SILENCE_S
from fuzzypass.world.sources.ssl_synthetic import referee_packet, vision_packets
from fuzzypass.world.sources.udp import Address, Datagram, Receiver

pytest.importorskip("google.protobuf")

SCENE = fuzzypass.random_scenario(5, "ssl-a", 6)


def frames(n: int, start: int = 0, cameras: int = 2) -> list[bytes]:
    return [
        p
        for i in range(start, start + n)
        for p in vision_packets(SCENE, cameras=cameras, frame_number=i, t_capture=1.0 + i / 60)
    ]


def drain(r: Receiver, until: float = 0.5) -> list[Datagram]:
    """Everything the receiver hands on within ``until`` seconds of quiet."""
    got: list[Datagram] = []
    end = time.monotonic() + until
    while time.monotonic() < end:
        got += r.poll(0.02)
    return got


@pytest.fixture
def receiver() -> Receiver:
    r = Receiver({"vision": Address("127.0.0.1", 0)})
    yield r
    r.close()


def send(sock: socket.socket, r: Receiver, packets: list[bytes], gap: float = 0.0) -> None:
    for p in packets:
        sock.sendto(p, tuple(r.bound("vision")))
        if gap:
            time.sleep(gap)


def test_a_stray_garbage_datagram_first_does_not_blind_the_stream(receiver: Receiver) -> None:
    with (
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as stray,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as vision,
    ):
        send(stray, receiver, [b"\x00garbage\xff"])
        time.sleep(0.05)
        receiver.poll(0.05)
        send(vision, receiver, frames(20))
        got = drain(receiver)
        real = vision.getsockname()[1]
    assert len(got) == 40 and {d.sender[1] for d in got} == {real}
    assert receiver.take_dropped()["malformed"] == 1


def test_a_second_sender_never_displaces_the_locked_one_and_is_reported(receiver: Receiver) -> None:
    with (
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as real,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as other,
    ):
        send(real, receiver, frames(5))
        first = drain(receiver, 0.2)
        for i in range(10):  # both at once: the other's frames are newer and decode too
            send(other, receiver, frames(1, 1000 + i))
            send(real, receiver, frames(1, 5 + i))
        got = drain(receiver, 0.3)
        other_port = other.getsockname()[1]
        real_port = real.getsockname()[1]
    assert {d.sender[1] for d in first + got} == {real_port}
    assert len(got) == 20
    assert receiver.counts["unknown_source"] >= 20
    text = receiver.senders_text()
    assert text.count("\n") == 1 and f":{real_port}" in text and f":{other_port}" in text, text


def test_a_silent_sender_loses_the_lock_to_the_next_that_decodes(receiver: Receiver) -> None:
    with (
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as old,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as new,
    ):
        send(old, receiver, frames(5))
        drain(receiver, 0.2)
        send(new, receiver, frames(3, 100))  # refused while the old one is heard
        refused = drain(receiver, 0.1)
        time.sleep(SILENCE_S + 0.2)
        send(new, receiver, frames(5, 200), gap=0.005)
        got = drain(receiver, 0.4)
        new_port = new.getsockname()[1]
    assert refused == []
    assert got and {d.sender[1] for d in got} == {new_port}
    assert receiver.locks["vision"].relocks == 1


def test_a_garbage_sender_is_checked_a_few_times_a_second_not_per_datagram(receiver: Receiver) -> None:
    calls = {"n": 0}
    check = receiver.locks["vision"].check

    def counting(data: bytes) -> str | None:
        calls["n"] += 1
        return check(data)

    receiver.locks["vision"].check = counting
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as junk:
        send(junk, receiver, [b"\xff" * 50] * 2000)
        drain(receiver, 0.3)
    # one sender of garbage is checked a few times a second, never 2,000 times
    assert calls["n"] <= 20 and receiver.counts["unknown_source"] >= 500  # the rest the kernel may drop


def test_live_decides_on_the_real_stream_after_a_stray_datagram() -> None:
    """Case 1 of the issue end to end: one garbage datagram from another socket, then the game."""
    from fuzzypass.cli import main

    r = Receiver({"vision": Address("127.0.0.1", 0), "referee": Address("127.0.0.1", 0)})
    vision, referee = r.bound("vision").port, r.bound("referee").port
    r.close()
    out, err = io.StringIO(), io.StringIO()
    argv = ["live", "--team", "yellow", "--field", "ssl-a", "--vision", f"127.0.0.1:{vision}",
            "--referee", f"127.0.0.1:{referee}", "--max-frames", "20", "--duration", "15"]  # fmt: skip
    run = threading.Thread(
        target=main, args=(argv,), kwargs={"stdout": out, "stderr": err, "stdin": io.StringIO("")}
    )
    run.start()
    deadline = time.monotonic() + 10
    while "listening" not in err.getvalue() and time.monotonic() < deadline:
        time.sleep(0.02)
    with (
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as stray,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as game,
    ):
        stray.sendto(b"\x00garbage\xff", ("127.0.0.1", vision))
        time.sleep(0.1)
        game.sendto(referee_packet("FORCE_START", timestamp=1.0), ("127.0.0.1", referee))
        for i in range(120):
            if not run.is_alive():
                break
            for p in vision_packets(SCENE, cameras=2, frame_number=i, t_capture=time.time()):
                game.sendto(p, ("127.0.0.1", vision))
            time.sleep(1 / 60)
    run.join(20)
    lines = [json.loads(x) for x in out.getvalue().splitlines() if x.strip()]
    assert len(lines) == 20, err.getvalue()
    assert "malformed 1" in err.getvalue() and "unknown_source 0" in err.getvalue(), err.getvalue()


def test_the_page_live_feed_counts_what_live_counts() -> None:
    """The page's live feed takes the receiver's drops as ``live`` does: a stray sender's garbage is counted."""
    from fuzzypass.decisions import Decider
    from fuzzypass.web.live_feed import LiveFeed
    from fuzzypass.world.live import WorldModel

    feed = LiveFeed({"vision": Address("127.0.0.1", 0)}, Decider(WorldModel(team="yellow", preset="ssl-a")))
    try:
        to = tuple(feed.receiver.bound("vision"))
        with (
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as stray,
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as vision,
        ):
            stray.sendto(b"\x00garbage", to)
            for p in frames(12):
                vision.sendto(p, to)
            deadline = time.monotonic() + 5.0
            got = []
            while time.monotonic() < deadline and not any(s == "vision" for s, _, _ in got):
                got += feed._poll(0.05)
            stray.sendto(b"\x00more garbage", to)  # refused: another sender than the locked one
            time.sleep(0.05)
            feed._poll(0.05)
        dropped = feed.decider.stats.dropped
        assert got and dropped["malformed"] + dropped["unknown_source"] >= 2, dict(dropped)
    finally:
        feed.close()
