"""The SSL wire layer: our schema against hand-encoded bytes, the decoders, and the synthetic packets.

The hand-encoded packets are built here from the protobuf wire rules (tag = field << 3 | wire type,
varints, little-endian fixed32/64), independently of the schema, so a wrong field number or type in
the schema's tables fails these tests.
"""

from __future__ import annotations

import math
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzypass.physics import BallModel
from fuzzypass.world import FIELD_PRESETS, Field, Scenario
from fuzzypass.world.sources.ssl_decode import PacketError, decode_referee, decode_tracker, decode_vision
from fuzzypass.world.sources.ssl_frames import VisionFrame
from fuzzypass.world.sources.ssl_schema import (
    MESSAGES,
    Referee,
    TrackerWrapperPacket,
    WrapperPacket,
    proto_text,
)
from fuzzypass.world.sources.ssl_synthetic import (
    geometry_packet,
    referee_packet,
    tracker_packet,
    vision_packets,
)
from fuzzypass.world.sources.streams import (
    STREAM_OF_LOG_TYPE,
    STREAMS,
    WIRES,
    StreamAddressError,
    carried_by,
    frame_streams,
    stream_addresses,
)
from mutation import FUZZ, mutated

ROOT = Path(__file__).resolve().parent.parent

# -- the wire rules, written out ---------------------------------------------------------------------


def varint(n: int) -> bytes:
    out = bytearray()
    while True:
        low, n = n & 0x7F, n >> 7
        out.append(low | (0x80 if n else 0))
        if not n:
            return bytes(out)


def tag(field: int, wire_type: int) -> bytes:
    return varint(field << 3 | wire_type)


def v(field: int, n: int) -> bytes:  # varint field (n >= 0)
    return tag(field, 0) + varint(n)


def zz(field: int, n: int) -> bytes:  # sint64 field (zigzag)
    return tag(field, 0) + varint((n << 1) ^ (n >> 63))


def d(field: int, x: float) -> bytes:  # double
    return tag(field, 1) + struct.pack("<d", x)


def f(field: int, x: float) -> bytes:  # float
    return tag(field, 5) + struct.pack("<f", x)


def m(field: int, body: bytes) -> bytes:  # length-delimited: message, string, bytes
    return tag(field, 2) + varint(len(body)) + body


def detection_bytes(
    *, camera_id: int = 3, yellow: bytes = b"", blue: bytes = b"", balls: bytes = b""
) -> bytes:
    header = v(1, 42) + d(2, 1500.25) + d(3, 1500.27) + v(4, camera_id)
    return m(1, header + balls + yellow + blue)


def robot(
    field: int, robot_id: int | None, x: float, y: float, conf: float = 0.9, orientation: float = 1.0
) -> bytes:
    body = f(1, conf) + (v(2, robot_id) if robot_id is not None else b"") + f(3, x) + f(4, y)
    return m(field, body + f(5, orientation) + f(6, 10.0) + f(7, 20.0) + f(8, 150.0))


# -- the schema ----------------------------------------------------------------------------------------


def test_hand_encoded_detection_frame_decodes_in_metres_and_seconds() -> None:
    ball = m(5, f(1, 0.8) + v(2, 77) + f(3, 100.0) + f(4, -200.0) + f(5, 0.0) + f(6, 1.0) + f(7, 2.0))
    data = detection_bytes(
        balls=ball,
        yellow=robot(6, 5, 1000.0, 2000.0, orientation=1.25),
        blue=robot(7, 0, -3000.0, 500.0, conf=0.5, orientation=-2.5),
    ) + v(3, 2)
    raw = WrapperPacket.FromString(data)
    assert raw.detection.balls[0].area == 77 and raw.source == 2
    frame, geometry = decode_vision(data)
    assert geometry is None and frame is not None
    assert (frame.camera_id, frame.frame_number, frame.t_capture, frame.t_sent) == (3, 42, 1500.25, 1500.27)
    np.testing.assert_allclose(frame.balls_xy, [[0.1, -0.2]], atol=1e-9)
    np.testing.assert_allclose(frame.balls_confidence, [0.8], atol=1e-6)
    assert frame.yellow.ids.tolist() == [5] and frame.blue.ids.tolist() == [0]
    np.testing.assert_allclose(frame.yellow.xy, [[1.0, 2.0]], atol=1e-9)
    np.testing.assert_allclose(frame.blue.xy, [[-3.0, 0.5]], atol=1e-9)
    np.testing.assert_allclose(frame.yellow.orientation, [1.25], atol=1e-6)
    np.testing.assert_allclose(frame.blue.orientation, [-2.5], atol=1e-6)
    np.testing.assert_allclose(frame.blue.confidence, [0.5], atol=1e-6)


def test_hand_encoded_geometry_with_the_two_phase_ball_model() -> None:
    size = v(1, 12000) + v(2, 9000) + v(3, 1800) + v(4, 180) + v(5, 300) + f(14, 21.5) + f(15, 90.0)
    line = m(
        6,
        m(1, b"TopTouchLine")
        + m(2, f(1, -6000.0) + f(2, 4500.0))
        + m(3, f(1, 6000) + f(2, 4500))
        + f(4, 10)
        + v(5, 2),
    )
    arc = m(
        7,
        m(1, b"CenterCircle")
        + m(2, f(1, 0) + f(2, 0))
        + f(3, 500)
        + f(4, 0)
        + f(5, 6.283)
        + f(6, 10)
        + v(7, 1),
    )
    models = m(3, m(1, d(1, -3.2) + d(2, -0.4) + d(3, 0.65)) + m(2, d(1, 0.5) + d(2, 0.6) + d(3, 0.7)))
    data = m(2, m(1, size + line + arc + v(8, 1000)) + models)
    raw = WrapperPacket.FromString(data)
    assert raw.geometry.field.field_lines[0].name == "TopTouchLine"
    assert raw.geometry.field.field_lines[0].type == 2 and raw.geometry.field.field_arcs[0].radius == 500.0
    assert raw.geometry.models.chip_fixed_loss.damping_z == 0.7
    frame, g = decode_vision(data)
    assert frame is None and g is not None
    assert (g.length, g.width, g.goal_width, g.boundary_width) == (12.0, 9.0, 1.8, 0.3)
    assert g.ball_radius == pytest.approx(0.0215) and g.robot_radius == pytest.approx(0.09)
    assert g.ball_model == BallModel(acc_slide=-3.2, acc_roll=-0.4, k_switch=0.65)


def test_hand_encoded_referee_packet_decodes_in_seconds_and_metres() -> None:
    yellow = m(
        7,
        m(1, b"Yellow")
        + v(2, 1)
        + v(3, 0)
        + m(4, varint(5) + varint(6))
        + v(5, 1)
        + v(6, 4)
        + v(7, 3)
        + v(8, 7),
    )
    blue = m(8, m(1, b"Blue") + v(2, 2) + v(8, 1))
    data = (
        v(1, 1_700_000_000_250_000)
        + v(2, 4)
        + zz(3, -5)
        + v(4, 16)
        + v(5, 12)
        + v(6, 1_700_000_000_000_000)
        + yellow
        + blue
        + m(9, f(1, 1500.0) + f(2, -250.0))
        + v(10, 1)
        + v(12, 8)
        + m(16, b"\x08\x01")  # a game event: not in our schema, skipped
        + m(18, b"gc-1")
    )
    raw = Referee.FromString(data)
    assert raw.stage_time_left == -5 and raw.source_identifier == "gc-1" and raw.yellow.name == "Yellow"
    assert list(raw.yellow.yellow_card_times) == [5, 6]
    r = decode_referee(data)
    assert r.timestamp == pytest.approx(1_700_000_000.25)
    assert (r.stage, r.command, r.command_counter, r.next_command) == (4, 16, 12, 8)
    assert r.command_name == "BALL_PLACEMENT_YELLOW"
    assert r.blue_on_positive is True and (r.yellow_goalkeeper, r.blue_goalkeeper) == (7, 1)
    assert r.designated_xy is not None
    np.testing.assert_allclose(r.designated_xy, [1.5, -0.25])


def test_hand_encoded_tracker_packet_stays_in_metres() -> None:
    ball = m(
        3, m(1, f(1, 1.5) + f(2, -0.5) + f(3, 0.0)) + m(2, f(1, 2.0) + f(2, 0.0) + f(3, 0.0)) + f(3, 0.9)
    )
    robots = m(4, m(1, v(1, 4) + v(2, 1)) + m(2, f(1, 0.25) + f(2, 1.0)) + f(3, 0.5) + f(6, 0.75))
    robots += m(4, m(1, v(1, 9) + v(2, 2)) + m(2, f(1, -2.0) + f(2, 3.0)) + f(3, 3.0))
    robots += m(4, m(1, v(1, 2)) + m(2, f(1, 0.0) + f(2, 0.0)) + f(3, 0.0))  # team unknown: left out
    frame = m(3, v(1, 99) + d(2, 1234.5) + ball + robots + v(6, 1))
    data = m(1, b"uuid-1") + m(2, b"TIGERs") + frame
    t = decode_tracker(data)
    assert t is not None
    assert (t.frame_number, t.timestamp, t.uuid, t.source) == (99, 1234.5, "uuid-1", "TIGERs")
    assert t.ball_xy is not None and t.ball_velocity is not None
    np.testing.assert_allclose(t.ball_xy, [1.5, -0.5])
    np.testing.assert_allclose(t.ball_velocity, [2.0, 0.0])
    assert t.yellow.ids.tolist() == [4] and t.blue.ids.tolist() == [9]
    np.testing.assert_allclose(t.yellow.xy, [[0.25, 1.0]])
    np.testing.assert_allclose(t.yellow.confidence, [0.75])
    np.testing.assert_allclose(t.blue.confidence, [1.0])  # no visibility: 1
    assert list(TrackerWrapperPacket.FromString(data).tracked_frame.capabilities) == [1]


def test_schema_has_every_message_and_only_optional_or_repeated_fields() -> None:
    expected = {
        "SSL_WrapperPacket", "SSL_DetectionFrame", "SSL_DetectionBall", "SSL_DetectionRobot", "SSL_GeometryData",
        "SSL_GeometryFieldSize", "SSL_FieldLineSegment", "SSL_FieldCircularArc", "Vector2f", "SSL_GeometryModels",
        "SSL_BallModelStraightTwoPhase", "SSL_BallModelChipFixedLoss", "TrackerWrapperPacket", "TrackedFrame",
        "TrackedBall", "KickedBall", "TrackedRobot", "RobotId", "Vector2", "Vector3", "Referee",
        "Referee.TeamInfo", "Referee.Point",
    }  # fmt: skip
    assert set(MESSAGES) == expected
    for name, cls in MESSAGES.items():
        for fd in cls.DESCRIPTOR.fields:
            assert not fd.is_required, f"{name}.{fd.name} is required"
    assert (
        WrapperPacket().detection.robots_blue.add().x != WrapperPacket().detection.robots_blue.add().x
    )  # NaN


def test_docs_proto_file_is_the_schema_written_by_the_script() -> None:
    assert (ROOT / "docs" / "ssl.proto").read_text(encoding="utf-8") == proto_text()
    text = proto_text()
    assert "optional uint32 camera_id = 4;" in text and "repeated SSL_DetectionRobot robots_blue = 7;" in text
    assert "optional sint64 stage_time_left = 3;" in text and "message TeamInfo {" in text


def _doc_tables() -> dict[str, list[list[str]]]:
    """docs/ssl.md's tables: the rows under each ``#### `Name``` heading, and under ``## Streams``."""
    tables: dict[str, list[list[str]]] = {}
    heading = ""
    for line in (ROOT / "docs" / "ssl.md").read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            heading = line.lstrip("#").strip().strip("`")
        elif line.startswith("| ") and not line.startswith("| number") and not line.startswith("| stream"):
            tables.setdefault(heading, []).append([c.strip() for c in line.strip("|").split("|")])
    return tables


def test_docs_ssl_md_gives_every_field_of_the_schema_with_its_number_and_type() -> None:
    from google.protobuf.descriptor import FieldDescriptor

    scalar = {v: k[5:].lower() for k, v in vars(FieldDescriptor).items() if k.startswith("TYPE_")}
    tables = _doc_tables()
    for name, cls in MESSAGES.items():
        want = []
        for fd in cls.DESCRIPTOR.fields:
            kind = fd.message_type.full_name.split("ssl.", 1)[1] if fd.message_type else scalar[fd.type]
            want.append([str(fd.number), fd.name, f"{kind} (repeated)" if fd.is_repeated else kind])
        assert [row[:3] for row in tables[name]] == want, name
    streams = {row[0]: row[1:] for row in tables["Streams"]}
    assert streams == {
        s.name: [s.address.host, str(s.address.port), streams[s.name][2], str(s.log_type)]
        for s in STREAMS.values()
        if s.name in WIRES
    }


def _run(code: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )


def test_without_protobuf_the_core_imports_and_the_schema_names_the_extra() -> None:
    code = (
        "import sys\n"
        "sys.modules['google.protobuf'] = None\n"
        "import fuzzypass, fuzzypass.world.sources, fuzzypass.world.sources.ssl_log\n"
        "assert 'fuzzypass.world.sources.ssl_schema' not in sys.modules\n"
        "try:\n"
        "    import fuzzypass.world.sources.ssl_decode\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    out = _run(code)
    assert out.returncode == 0, out.stderr
    assert "live input needs the ssl extra: pip install 'fuzzypass[ssl]'" in out.stdout


# -- decoding synthetic packets ------------------------------------------------------------------------

SCENE = Scenario(
    field=Field(12.0, 9.0, 1.8, 3.6, 1.8),
    team_ids=[1, 2, 3, 4],
    team_xy=[[-4.0, -3.0], [0.05, 0.05], [4.0, 3.0], [0.1, -2.0]],
    opponent_ids=[1, 7],
    opponent_xy=[[3.0, -3.0], [-2.0, 2.5]],
    possessor=3,
    preset="ssl-a",
)


# -- the table of streams ---------------------------------------------------------------------------


def test_the_table_of_streams_names_decoders_and_world_model_handlers_that_exist() -> None:
    from fuzzypass.world.live import WorldModel
    from fuzzypass.world.sources import ssl_decode
    from fuzzypass.world.sources.ssl_log import KIND_NAMES, LogRecord

    assert WIRES == ("vision", "tracker", "referee")
    for s in STREAMS.values():
        assert callable(getattr(ssl_decode, s.decoder)) and callable(getattr(WorldModel, s.handler))
        assert s.decode_function() is getattr(ssl_decode, s.decoder)
        carrier = STREAMS[s.wire]
        assert (s.address, s.log_type, s.decoder) == (carrier.address, carrier.log_type, carrier.decoder)
        assert KIND_NAMES[s.log_type] == s.wire == LogRecord(0, s.log_type, b"", 16).stream
    # grSim's packet: one decode, geometry first, then the detections it carries
    vision, geometry = carried_by("vision")[1], carried_by("vision")[0]
    frame_geometry = decode_vision(geometry_packet(FIELD_PRESETS["ssl-b"].field))
    assert (vision.part, geometry.part, frame_geometry[0]) == (0, 1, None)
    assert sorted(STREAM_OF_LOG_TYPE.items()) == [(3, "referee"), (4, "vision"), (5, "tracker")]


@pytest.mark.parametrize(
    ("given", "expected"),
    [
        ({}, {"vision": "224.5.23.2:10006"}),
        ({"referee": "224.5.23.1:10003"}, {"vision": "224.5.23.2:10006", "referee": "224.5.23.1:10003"}),
        ({"vision": "127.0.0.1:9"}, {"vision": "127.0.0.1:9"}),
        ({"tracker": "[::1]:10010"}, {"tracker": "[::1]:10010"}),
        (
            {"tracker": "h:1", "vision": "h:2", "referee": "h:3"},
            {"tracker": "h:1", "vision": "h:2", "referee": "h:3"},
        ),
    ],
)
def test_stream_addresses_follow_the_league_defaults(given: dict[str, str], expected: dict[str, str]) -> None:
    got = stream_addresses(**given)
    assert [(k, str(a)) for k, a in got.items()] == list(expected.items())
    assert frame_streams(got) == (("tracker",) if "tracker" in got else ("vision",))


@pytest.mark.parametrize(
    ("stream", "text"),
    [("vision", "224.5.23.2"), ("tracker", "h:0"), ("referee", ":10003"), ("vision", "h:65536")],
)
def test_a_stream_address_that_does_not_parse_names_its_stream(stream: str, text: str) -> None:
    with pytest.raises(StreamAddressError) as caught:
        stream_addresses(**{stream: text, **({"tracker": "h:1"} if stream == "vision" else {})})
    assert caught.value.stream == stream
    assert str(caught.value) == f"{text!r}: expected HOST:PORT, e.g. 224.5.23.2:10006"


def _frames(packets: list[bytes]) -> list[VisionFrame]:
    frames = [decode_vision(p)[0] for p in packets]
    assert all(fr is not None for fr in frames)
    return [fr for fr in frames if fr is not None]


def test_four_cameras_see_robots_near_the_tile_edges_in_two_to_four_packets() -> None:
    frames = _frames(vision_packets(SCENE, cameras=4, overlap=0.2, frame_number=5, t_capture=10.0))
    seen = {rid: [fr.camera_id for fr in frames if rid in fr.yellow.ids] for rid in (1, 2, 3, 4)}
    assert seen == {1: [0], 2: [0, 1, 2, 3], 3: [3], 4: [0, 1]}
    for fr in frames:
        assert fr.frame_number == 5 and fr.t_capture == 10.0 and fr.t_sent > fr.t_capture
        for rid, xy, conf in zip(fr.yellow.ids, fr.yellow.xy, fr.yellow.confidence, strict=True):
            np.testing.assert_allclose(xy, SCENE.team_xy[SCENE.team_ids.tolist().index(rid)], atol=1e-5)
            core = bool(np.all(np.abs(xy) > 0.0)) and rid != 2 and rid != 4
            assert conf == pytest.approx(0.95) or not core
    ball_cams = [fr.camera_id for fr in frames if len(fr.balls_xy)]
    assert ball_cams == [3]  # the ball touches robot 3 at (4, 3)


def test_other_colour_and_mirrored_side_turn_the_world_by_180_degrees() -> None:
    frames = _frames(vision_packets(SCENE, cameras=1, our_color="blue", we_attack_positive=False))
    (fr,) = frames
    assert fr.blue.ids.tolist() == SCENE.team_ids.tolist() and fr.yellow.ids.tolist() == [1, 7]
    np.testing.assert_allclose(fr.blue.xy, -SCENE.team_xy, atol=1e-5)
    np.testing.assert_allclose(fr.yellow.xy, -SCENE.opponent_xy, atol=1e-5)
    np.testing.assert_allclose(
        fr.balls_xy[0], -(SCENE.possessor_xy + np.array([0.09 + 0.0215, 0.0])), atol=1e-5
    )


def test_noise_and_extra_balls_are_deterministic_given_the_seed() -> None:
    a = vision_packets(SCENE, cameras=2, noise=0.01, rng=4, extra_balls=3)
    assert a == vision_packets(SCENE, cameras=2, noise=0.01, rng=4, extra_balls=3)
    assert a != vision_packets(SCENE, cameras=2, noise=0.01, rng=5, extra_balls=3)
    frames = _frames(a)
    balls = np.concatenate([fr.balls_confidence for fr in frames])
    assert len(balls) >= 4 and (balls <= 0.3).sum() >= 3 and balls.max() >= 0.85
    for fr in frames:
        for rid, xy in zip(fr.yellow.ids, fr.yellow.xy, strict=True):
            assert np.abs(xy - SCENE.team_xy[SCENE.team_ids.tolist().index(rid)]).max() < 0.06


def test_geometry_rides_in_camera_zero_as_grsim_sends_it() -> None:
    packets = vision_packets(SCENE, cameras=2, geometry=True, ball_model=BallModel(-2.5, -0.3, 0.7))
    decoded = [decode_vision(p) for p in packets]
    assert decoded[0][0] is not None and decoded[0][1] is not None and decoded[1][1] is None
    assert decoded[0][1].ball_model == BallModel(-2.5, -0.3, 0.7) and decoded[0][1].length == 12.0


def test_geometry_packet_of_every_preset_decodes_to_its_field() -> None:
    for preset in FIELD_PRESETS.values():
        frame, g = decode_vision(geometry_packet(preset.field))
        assert frame is None and g is not None and g.ball_model is None
        assert (g.length, g.width, g.goal_width) == (
            preset.field.length,
            preset.field.width,
            preset.field.goal_width,
        )


def test_tracker_packet_round_trip_with_velocity() -> None:
    t = decode_tracker(tracker_packet(SCENE, frame_number=3, timestamp=7.5, ball_velocity=[1.0, -0.5]))
    assert t is not None and t.frame_number == 3 and t.timestamp == 7.5
    np.testing.assert_allclose(t.yellow.xy, SCENE.team_xy, atol=1e-6)
    np.testing.assert_allclose(t.blue.xy, SCENE.opponent_xy, atol=1e-6)
    assert t.ball_velocity is not None
    np.testing.assert_allclose(t.ball_velocity, [1.0, -0.5])
    assert decode_tracker(TrackerWrapperPacket(uuid="x").SerializeToString()) is None


def test_referee_packet_round_trip_of_changes() -> None:
    states = [
        decode_referee(referee_packet(c, counter=i, timestamp=100.0 + i, blue_on_positive=i % 2 == 0))
        for i, c in enumerate(("HALT", "STOP", "PREPARE_KICKOFF_YELLOW", "NORMAL_START", "DIRECT_FREE_BLUE"))
    ]
    assert [s.command_name for s in states] == [
        "HALT",
        "STOP",
        "PREPARE_KICKOFF_YELLOW",
        "NORMAL_START",
        "DIRECT_FREE_BLUE",
    ]
    assert [s.command_counter for s in states] == [0, 1, 2, 3, 4]
    assert [s.blue_on_positive for s in states] == [True, False, True, False, True]
    assert states[3].timestamp == pytest.approx(103.0)
    r = decode_referee(referee_packet(16, designated_xy=[1.25, -2.0], next_command="FORCE_START"))
    assert r.designated_xy is not None and r.next_command == 3
    np.testing.assert_allclose(r.designated_xy, [1.25, -2.0])
    assert decode_referee(referee_packet(1)).blue_on_positive is None
    assert (
        decode_referee(referee_packet(21)).command_name == "UNKNOWN_21"
    )  # a newer command still comes through


# -- duplicates and robots without an id -----------------------------------------------------------------


def test_duplicate_ids_keep_the_most_confident_and_are_counted() -> None:
    yellow = robot(6, 3, 1000.0, 0.0, conf=0.5) + robot(6, 3, 2000.0, 0.0, conf=0.9) + robot(6, 1, 0.0, 0.0)
    yellow += robot(6, 3, 3000.0, 0.0, conf=0.7)
    blue = robot(7, 3, -1000.0, 0.0, conf=0.4)  # the same id in the other colour is no duplicate
    frame, _ = decode_vision(detection_bytes(yellow=yellow, blue=blue))
    assert frame is not None and frame.duplicates == 2
    assert frame.yellow.ids.tolist() == [3, 1]
    np.testing.assert_allclose(frame.yellow.xy[:, 0], [2.0, 0.0])
    np.testing.assert_allclose(frame.yellow.confidence, [0.9, 0.9], atol=1e-6)
    assert frame.blue.ids.tolist() == [3]


def test_robots_without_an_id_are_dropped_and_counted() -> None:
    yellow = robot(6, None, 1000.0, 0.0) + robot(6, 2, 500.0, 0.0) + robot(6, None, 0.0, 0.0)
    frame, _ = decode_vision(detection_bytes(yellow=yellow, blue=robot(7, None, 1.0, 1.0)))
    assert frame is not None and frame.unnamed == 3 and frame.duplicates == 0
    assert frame.yellow.ids.tolist() == [2] and len(frame.blue) == 0
    np.testing.assert_allclose(frame.yellow.xy, [[0.5, 0.0]])


def test_absent_orientation_is_nan_and_decoded_arrays_are_read_only() -> None:
    body = m(6, f(1, 0.9) + v(2, 1) + f(3, 10.0) + f(4, 20.0) + f(6, 0) + f(7, 0))
    frame, _ = decode_vision(detection_bytes(yellow=body))
    assert frame is not None and math.isnan(frame.yellow.orientation[0])
    for a in (frame.yellow.xy, frame.yellow.ids, frame.yellow.confidence, frame.balls_xy):
        with pytest.raises(ValueError, match="read-only"):
            a[...] = 0


# -- every error kind ---------------------------------------------------------------------------------------

VALID_VISION = vision_packets(SCENE, cameras=1)[0]
VALID_TRACKER = tracker_packet(SCENE)
VALID_REFEREE = referee_packet("STOP", blue_on_positive=True)


def _error(decode: object, data: bytes) -> PacketError:
    with pytest.raises(PacketError) as info:
        decode(data)  # type: ignore[operator]
    return info.value


@pytest.mark.parametrize("decode", [decode_vision, decode_tracker, decode_referee])
def test_truncated_and_garbage_bytes_are_malformed(decode: object) -> None:
    valid = {decode_vision: VALID_VISION, decode_tracker: VALID_TRACKER, decode_referee: VALID_REFEREE}[
        decode
    ]  # type: ignore[index]
    for data in (valid[: len(valid) // 2], b"\xff\xff\xff\xff", b"\x0a\x7f\x00"):
        e = _error(decode, data)
        assert e.kind == "malformed", e
        assert "do not parse" in e.message


@pytest.mark.parametrize(
    ("data", "field"),
    [
        (m(1, v(1, 1) + d(2, 1.0) + d(3, 1.0)), "detection.camera_id"),
        (m(1, v(4, 1) + d(2, 1.0) + d(3, 1.0)), "detection.frame_number"),
        (detection_bytes(yellow=m(6, f(1, 0.9) + v(2, 1) + f(4, 20.0))), "detection.robots_yellow[0].x"),
        (detection_bytes(balls=m(5, f(3, 1.0) + f(4, 2.0))), "detection.balls[0].confidence"),
        (m(2, m(1, v(1, 9000) + v(2, 6000) + v(3, 1000))), "geometry.field.boundary_width"),
        (m(2, m(1, v(1, 9000) + v(2, 6000) + v(3, 1000) + v(5, 300)) + m(3, m(1, d(1, -3.0)))), "acc_roll"),
        (b"", "detection, geometry"),
    ],
)
def test_absent_required_vision_fields_are_missing_by_name(data: bytes, field: str) -> None:
    e = _error(decode_vision, data)
    assert e.kind == "missing" and field in e.message, e


def test_absent_required_tracker_and_referee_fields_are_missing_by_name() -> None:
    e = _error(decode_tracker, m(3, v(1, 1) + d(2, 1.0)))
    assert e.kind == "missing" and "uuid" in e.message
    e = _error(decode_tracker, m(1, b"u") + m(3, v(1, 1)))
    assert e.kind == "missing" and "tracked_frame.timestamp" in e.message
    e = _error(decode_tracker, m(1, b"u") + m(3, v(1, 1) + d(2, 1.0) + m(4, m(1, v(1, 1) + v(2, 1)))))
    assert e.kind == "missing" and "tracked_frame.robots[0].pos" in e.message
    e = _error(decode_referee, v(1, 5) + v(2, 1) + v(5, 0))
    assert e.kind == "missing" and "command" in e.message


@pytest.mark.parametrize(
    ("data", "field"),
    [
        (detection_bytes(camera_id=64), "detection.camera_id: 64"),
        (detection_bytes(yellow=robot(6, 1, math.nan, 0.0)), "detection.robots_yellow[0].x"),
        (
            detection_bytes(yellow=robot(6, 1, 0.0, 0.0) + robot(6, 2, 0.0, math.inf)),
            "detection.robots_yellow[1].y",
        ),
        (detection_bytes(blue=robot(7, 1, 1e5 + 1000, 0.0)), "detection.robots_blue[0].x"),
        (
            detection_bytes(blue=robot(7, 1, 0.0, 0.0, orientation=math.inf)),
            "detection.robots_blue[0].orientation",
        ),
        (detection_bytes(blue=robot(7, 1, 0.0, 0.0, conf=1.5)), "detection.robots_blue[0].confidence"),
        (detection_bytes(balls=m(5, f(1, 0.5) + f(3, -2e5) + f(4, 0.0))), "detection.balls[0].x"),
        (m(1, v(1, 1) + d(2, math.nan) + d(3, 1.0) + v(4, 0)), "detection.t_capture"),
        (m(2, m(1, v(1, 0) + v(2, 6000) + v(3, 1000) + v(5, 300))), "geometry.field.field_length"),
        (m(2, m(1, v(1, 9000) + v(2, 2**32 - 6000) + v(3, 1000) + v(5, 300))), "geometry.field.field_width"),
        (m(2, m(1, v(1, 9000) + v(2, 6000) + v(3, 7000) + v(5, 300))), "geometry.field.goal_width"),
        (
            m(2, m(1, v(1, 9000) + v(2, 6000) + v(3, 1000) + v(5, 300) + f(14, -1.0))),
            "geometry.field.ball_radius",
        ),
        (
            m(
                2,
                m(1, v(1, 9000) + v(2, 6000) + v(3, 1000) + v(5, 300))
                + m(3, m(1, d(1, -3) + d(2, -0.3) + d(3, 2.0))),
            ),
            "k_switch",
        ),
    ],
)
def test_bad_vision_values_are_named(data: bytes, field: str) -> None:
    e = _error(decode_vision, data)
    assert e.kind == "bad_value" and field in e.message, e


def test_bad_tracker_and_referee_values_are_named() -> None:
    frame = v(1, 1) + d(2, 1.0)
    bad_ball = m(1, b"u") + m(3, frame + m(3, m(1, f(1, 150.0) + f(2, 0.0) + f(3, 0.0))))
    e = _error(decode_tracker, bad_ball)
    assert e.kind == "bad_value" and "tracked_frame.balls[0].pos.x" in e.message
    bad_robot = m(1, b"u") + m(3, frame + m(4, m(1, v(1, 1) + v(2, 1)) + m(2, f(1, 0.0) + f(2, math.inf))))
    e = _error(decode_tracker, bad_robot)
    assert e.kind == "bad_value" and "tracked_frame.robots[0].pos.y" in e.message
    e = _error(decode_referee, referee_packet(16, designated_xy=[200.0, 0.0]))
    assert e.kind == "bad_value" and "designated_position.x" in e.message


def test_another_league_message_is_the_wrong_type() -> None:
    for decode, data, other in (
        (decode_vision, VALID_REFEREE, "referee"),
        (decode_referee, VALID_VISION, "vision"),
        (decode_referee, VALID_TRACKER, "tracker"),
        (decode_tracker, VALID_REFEREE, "referee"),
        (decode_tracker, VALID_VISION, "vision"),
        (decode_tracker, geometry_packet(SCENE.field), "vision"),
        (decode_vision, VALID_TRACKER, "tracker"),
    ):
        e = _error(decode, data)
        assert e.kind == "wrong_type" and f"a {other} packet" in e.message, (decode, e)


# -- fuzzing: only PacketError ever escapes ------------------------------------------------------------

VALID = [VALID_VISION, VALID_TRACKER, VALID_REFEREE, geometry_packet(SCENE.field, BallModel())]
VALID += vision_packets(SCENE, cameras=4, extra_balls=2, noise=0.01, geometry=True)
DECODERS = (decode_vision, decode_tracker, decode_referee)


def _decode_all(data: bytes) -> None:
    for decode in DECODERS:
        try:
            out = decode(data)
        except PacketError as e:
            assert e.kind in ("malformed", "missing", "bad_value", "wrong_type")
            continue
        frames = out if isinstance(out, tuple) else (out,)
        for fr in frames:
            if isinstance(fr, VisionFrame):
                assert 0 <= fr.camera_id <= 63
                for side in (fr.yellow, fr.blue):
                    assert np.all(np.abs(side.xy) <= 100.0) and len(set(side.ids.tolist())) == len(side)
                assert np.all(np.abs(fr.balls_xy) <= 100.0)


@FUZZ
@given(st.binary(max_size=600))
def test_decoders_raise_only_packet_errors_for_random_bytes(data: bytes) -> None:
    _decode_all(data)


@FUZZ
@given(mutated(VALID))
def test_decoders_raise_only_packet_errors_for_mutated_valid_packets(data: bytes) -> None:
    _decode_all(data)


@FUZZ
@given(
    st.lists(
        st.tuples(
            st.integers(-(2**31), 2**32 + 5),
            st.floats(allow_nan=True, allow_infinity=True, width=32),
            st.floats(allow_nan=True, allow_infinity=True, width=32),
            st.floats(allow_nan=True, allow_infinity=True, width=32),
        ),
        max_size=12,
    ),
    st.integers(0, 2**32 - 1),
)
def test_vision_decoder_on_structured_robots(
    rows: list[tuple[int, float, float, float]], camera: int
) -> None:
    body = b"".join(
        robot(6 + (i % 2), rid % 2**32 if rid >= 0 else None, x, y, conf=abs(c) if c == c else c)
        for i, (rid, x, y, c) in enumerate(rows)
    )
    _decode_all(detection_bytes(camera_id=camera, yellow=body))


def test_hand_encoded_huge_and_negative_varints_do_not_escape() -> None:
    for data in (
        v(1, 2**64 - 1),
        m(1, v(4, 2**64 - 1)),
        zz(3, -(2**62)) + v(1, 1) + v(2, 1) + v(4, 2**63) + v(5, 1),
    ):
        _decode_all(data)


def test_tracker_teams_split_in_wire_order_and_duplicates_keep_the_most_visible() -> None:
    def tracked(rid: int, team: int, x: float, vis: float) -> bytes:
        return m(4, m(1, v(1, rid) + v(2, team)) + m(2, f(1, x) + f(2, 0.0)) + f(3, 0.0) + f(6, vis))

    robots = (
        tracked(5, 2, 1.0, 1.0) + tracked(3, 1, 2.0, 0.5) + tracked(5, 1, 3.0, 1.0) + tracked(3, 1, 4.0, 0.75)
    )
    robots += tracked(1, 0, 5.0, 1.0) + tracked(2, 2, 6.0, 1.0)
    t = decode_tracker(m(1, b"u") + m(3, v(1, 1) + d(2, 1.0) + robots))
    assert t is not None
    assert t.yellow.ids.tolist() == [5, 3] and t.blue.ids.tolist() == [5, 2]
    np.testing.assert_allclose(t.yellow.xy[:, 0], [3.0, 4.0])
    np.testing.assert_allclose(t.blue.xy[:, 0], [1.0, 6.0])
