"""The decoder's checks as they read (``0 <= c <= 1``) and its caps on robots a frame (issue 28, case 5)."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("google.protobuf")

from fuzzypass.world.sources.ssl_decode import (
    MAX_BALLS,
    MAX_ROBOTS,
    MAX_TRACKED,
    PacketError,
    decode_tracker,
    decode_vision,
)
from fuzzypass.world.sources.ssl_schema import TrackerWrapperPacket, WrapperPacket

CORPUS = Path(__file__).resolve().parent / "fuzz" / "corpus" / "ssl"


def vision(confidence: float = 0.5, robots: int = 1, balls: int = 0) -> bytes:
    p = WrapperPacket()
    d = p.detection
    d.frame_number, d.camera_id, d.t_capture, d.t_sent = 1, 0, 1.0, 1.0
    for i in range(robots):
        d.robots_yellow.add(robot_id=i, x=float(i), y=0.0, confidence=confidence, pixel_x=0, pixel_y=0)
    for _ in range(balls):
        d.balls.add(x=0.0, y=0.0, confidence=confidence, pixel_x=0, pixel_y=0)
    return p.SerializeToString()


def tracker(visibility: float = 1.0, robots: int = 1) -> bytes:
    p = TrackerWrapperPacket(uuid="t")
    f = p.tracked_frame
    f.frame_number, f.timestamp = 1, 1.0
    for i in range(robots):
        r = f.robots.add()
        r.robot_id.id, r.robot_id.team, r.pos.x, r.pos.y, r.visibility = (
            i % 16,
            1 + i % 2,
            0.0,
            0.0,
            visibility,
        )
    return p.SerializeToString()


@pytest.mark.parametrize("value", [-1e-30, -1e-45, 1.0000001, float("nan")])
def test_a_confidence_just_outside_zero_to_one_is_refused(value: float) -> None:
    with pytest.raises(PacketError, match="confidence") as e:
        decode_vision(vision(value))
    assert e.value.kind == "bad_value"
    with pytest.raises(PacketError, match="visibility"):
        decode_tracker(tracker(value))


@pytest.mark.parametrize("value", [0.0, 1.0, 1e-30])
def test_a_confidence_at_or_inside_the_ends_is_taken(value: float) -> None:
    assert decode_vision(vision(value))[0].yellow.confidence.shape == (1,)
    assert decode_tracker(tracker(value)).yellow.confidence.shape == (1,)


def test_the_corpus_keeps_the_two_confidences_below_zero() -> None:
    for name, decode in (
        ("broken_confidence_below_zero.bin", decode_vision),
        ("broken_visibility_below_zero.bin", decode_tracker),
    ):
        with pytest.raises(PacketError, match="not in \\[0, 1\\]"):
            decode((CORPUS / name).read_bytes())


def test_a_frame_of_thousands_of_robots_is_read_up_to_the_cap_and_the_rest_counted() -> None:
    frame, _ = decode_vision(vision(robots=2000, balls=40))
    assert len(frame.yellow) == MAX_ROBOTS and frame.balls_xy.shape == (MAX_BALLS, 2)
    assert frame.capped == 2000 - MAX_ROBOTS + 40 - MAX_BALLS
    t = decode_tracker(tracker(robots=500))
    assert len(t.yellow) + len(t.blue) <= MAX_TRACKED and t.capped == 500 - MAX_TRACKED
    small, _ = decode_vision(vision(robots=11))
    assert len(small.yellow) == 11 and small.capped == 0
