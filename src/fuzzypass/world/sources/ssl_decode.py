r"""Datagrams to frames: SSL-Vision, tracker and referee packets decoded into :mod:`.ssl_frames` types.

Each decoder takes the bytes of one datagram (or one log record's payload) and
returns wire-free frames in SI units: vision millimetres become metres, the
tracker is in metres already, referee microseconds become seconds and its
``designated_position`` millimetres become metres. Whatever is wrong with the
bytes comes out as one :class:`PacketError` whose ``kind`` says what (for the
live runner's "dropped by kind" counts) and whose message names the field:

- ``malformed``: not a protobuf message (truncated or garbage bytes);
- ``missing``: a field the league calls required is absent;
- ``bad_value``: NaN or infinite numbers, a coordinate beyond 100 m, a camera
  id above 63, a field size that is not positive, a ball model the physics
  refuses;
- ``wrong_type``: the bytes are another of the league's messages (a referee
  packet on the vision port), as well as that can be told.

No other exception escapes for any bytes (Hypothesis and atheris test this).

Vision robots without an id are left out and counted (``VisionFrame.unnamed``);
when one camera frame has the same colour and id twice, the most confident one
is kept and the others counted (``VisionFrame.duplicates``). The tracker's
robots without an id or a team are left out, and of duplicates the most
visible is kept.

**Bounded work.** A packet's robots and balls are read up to a cap, the rest
left unread and counted (``capped`` on the frame), so a packet of thousands of
robots costs what a real one does. The league's rules (RoboCup SSL rules 2024,
"Number of Robots") allow at most 11 robots a team on the field in Division A
(6 in Division B); SSL-Vision may see a few more per colour (a robot being
substituted, a false detection), so a camera frame keeps :data:`MAX_ROBOTS`
``= 11 + 5 = 16`` robots per colour in wire order, and :data:`MAX_BALLS` ``= 16``
ball candidates (one ball, the rest blobs). A tracker frame covers both teams:
:data:`MAX_TRACKED` ``= 2 * 16 = 32`` robots.

Range checks are written as they read (``0 <= c <= 1``, ``lo <= x <= hi``), never
as ``|c - 0.5| <= 0.5``, whose rounding lets ``-1e-30`` pass.

Example:
    >>> from fuzzypass.world.sources.ssl_schema import WrapperPacket
    >>> p = WrapperPacket()
    >>> d = p.detection
    >>> d.frame_number, d.camera_id, d.t_capture, d.t_sent = 9, 2, 100.0, 100.004
    >>> _ = d.robots_yellow.add(robot_id=4, x=1500.0, y=-300.0, confidence=0.9, pixel_x=0, pixel_y=0)
    >>> frame, geometry = decode_vision(p.SerializeToString())
    >>> frame.camera_id, frame.yellow.ids.tolist(), frame.yellow.xy.tolist(), geometry
    (2, [4], [[1.5, -0.3]], None)
    >>> decode_vision(b"\x0a\x05\x08")
    Traceback (most recent call last):
    ...
    fuzzypass.world.sources.ssl_decode.PacketError: malformed: SSL_WrapperPacket: 3 bytes that do not parse
"""

from __future__ import annotations

import math
import operator
from itertools import chain
from typing import Any, Literal, TypeAlias

import numpy as np

from fuzzypass.physics import BallModel
from fuzzypass.util import FloatArray
from fuzzypass.validation import ScenarioError
from fuzzypass.world.sources.ssl_frames import (
    FieldGeometry,
    RefereeState,
    RobotDetections,
    TrackedFrame,
    VisionFrame,
)
from fuzzypass.world.sources.ssl_schema import NO_ID, Referee, TrackerWrapperPacket, WrapperPacket

try:
    from google.protobuf.message import DecodeError
except ImportError as exc:  # pragma: no cover - ssl_schema raises first
    raise ImportError("live input needs the ssl extra: pip install 'fuzzypass[ssl]'") from exc

__all__ = [
    "MAX_BALLS",
    "MAX_CAMERA_ID",
    "MAX_COORDINATE",
    "MAX_ROBOTS",
    "MAX_TRACKED",
    "PacketError",
    "PacketErrorKind",
    "decode_referee",
    "decode_tracker",
    "decode_vision",
]

PacketErrorKind: TypeAlias = Literal["malformed", "missing", "bad_value", "wrong_type"]

MAX_CAMERA_ID = 63
"""The largest camera id SSL-Vision uses."""
MAX_COORDINATE = 100.0
"""The largest ``|coordinate|`` accepted, in metres (``1e5`` mm on the vision wire)."""
MAX_ROBOTS = 11 + 5
"""Robots of one colour read from a camera frame: Division A's 11 a team and a margin of 5."""
MAX_BALLS = 16
"""Ball candidates read from a camera frame (one ball and blobs taken for balls)."""
MAX_TRACKED = 2 * MAX_ROBOTS
"""Robots read from a tracker frame (both teams)."""

_MM = 0.001
_US = 1e-6
_LIMIT_MM = MAX_COORDINATE * 1000.0
_YELLOW, _BLUE = 1, 2  # the tracker's Team enum


class PacketError(ValueError):
    """A datagram that cannot be decoded: ``str(error)`` is ``"<kind>: <message>"``.

    Attributes:
        kind: ``"malformed"``, ``"missing"``, ``"bad_value"`` or ``"wrong_type"``.
        message: What is wrong, naming the field (``detection.robots_blue[2].x: ...``).

    Example:
        >>> e = PacketError("bad_value", "detection.camera_id: 77 is above 63")
        >>> e.kind, str(e)
        ('bad_value', 'bad_value: detection.camera_id: 77 is above 63')
    """

    def __init__(self, kind: PacketErrorKind, message: str) -> None:
        super().__init__(f"{kind}: {message}")
        self.kind: PacketErrorKind = kind
        self.message = message


def _parse(cls: Any, data: bytes, what: str) -> Any:
    try:
        return cls.FromString(data if type(data) is bytes else bytes(data))
    except (DecodeError, RuntimeError, ValueError, TypeError):
        raise PacketError("malformed", f"{what}: {len(data)} bytes that do not parse") from None


def _looks_like(data: bytes) -> str | None:
    """Which league message ``data`` parses as with its required fields, if any (error path only)."""
    for name, cls, test in (
        ("referee", Referee, _is_referee),
        ("tracker", TrackerWrapperPacket, _is_tracker),
        ("vision", WrapperPacket, _is_vision),
    ):
        try:
            if test(cls.FromString(bytes(data))):
                return name
        except Exception:  # any failure means "not this type"
            continue
    return None


def _is_referee(m: Any) -> bool:
    return all(m.HasField(f) for f in ("packet_timestamp", "stage", "command", "command_counter"))


def _is_tracker(m: Any) -> bool:
    return bool(m.HasField("tracked_frame") and m.tracked_frame.HasField("frame_number") and m.uuid)


def _is_vision(m: Any) -> bool:
    det = m.detection
    return bool(
        (m.HasField("detection") and det.HasField("camera_id") and det.HasField("frame_number"))
        or (m.HasField("geometry") and m.geometry.field.HasField("field_length"))
    )


def _retyped(error: PacketError, data: bytes, expected: str) -> PacketError:
    """``error``, or a ``wrong_type`` one when the bytes are another league message."""
    if error.kind in ("malformed", "missing", "wrong_type"):
        other = _looks_like(data)
        if other is not None and other != expected:
            return PacketError("wrong_type", f"a {other} packet, not a {expected} packet ({error.message})")
    return error


def _require(msg: Any, fields: tuple[str, ...], path: str) -> None:
    for name in fields:
        if not msg.HasField(name):
            raise PacketError("missing", f"{path}{name}: required field is absent")


def _finite(value: float, path: str) -> float:
    if not math.isfinite(value):
        raise PacketError("bad_value", f"{path}: {value} is not a finite number")
    return value


# -- vision ------------------------------------------------------------------------------------------


def decode_vision(data: bytes) -> tuple[VisionFrame | None, FieldGeometry | None]:
    """Decode one ``SSL_WrapperPacket`` (SSL-Vision, grSim): its detection frame and its geometry.

    Args:
        data: The datagram's bytes.

    Returns:
        ``(frame, geometry)``, each ``None`` when the packet has none (SSL-Vision sends geometry in
        packets of its own; grSim sends both in one).

    Raises:
        PacketError: For anything the packet does not hold as the league specifies it.

    Example:
        >>> from fuzzypass.world.sources.ssl_synthetic import geometry_packet
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> frame, g = decode_vision(geometry_packet(FIELD_PRESETS["ssl-b"].field))
        >>> frame, g.length, g.width, g.goal_width, g.boundary_width
        (None, 9.0, 6.0, 1.0, 0.3)
    """
    try:
        packet = _parse(WrapperPacket, data, "SSL_WrapperPacket")
        has_detection, has_geometry = packet.HasField("detection"), packet.HasField("geometry")
        if not (has_detection or has_geometry):
            if not data:
                raise PacketError("missing", "detection, geometry: the packet has neither")
            raise PacketError("wrong_type", "neither detection nor geometry: not an SSL_WrapperPacket")
        frame = _vision_frame(packet.detection) if has_detection else None
        geometry = _geometry(packet.geometry) if has_geometry else None
    except PacketError as error:
        raise _retyped(error, data, "vision") from None
    return frame, geometry


#: Vision rows are (id, x, y, orientation, confidence); a row is fine when ``low <= row <= high``
#: (orientation may also be NaN: absent). A ball's row repeats its confidence as id and orientation.
_ROW_LOW = np.array([-np.inf, -_LIMIT_MM, -_LIMIT_MM, -1e3, 0.0])
_ROW_HIGH = np.array([np.inf, _LIMIT_MM, _LIMIT_MM, 1e3, 1.0])
_ROW_SCALE = np.array([1.0, _MM, _MM, 1.0, 1.0])
_ROBOT_ROW = operator.attrgetter("robot_id", "x", "y", "orientation", "confidence")
_BALL_ROW = operator.attrgetter("confidence", "x", "y", "confidence", "confidence")


def _rows_fine(flat: list[float], rows: Any, low: Any = _ROW_LOW, high: Any = _ROW_HIGH) -> bool:
    """Whether all rows (id, x, y, orientation, confidence, ...) hold fine values.

    Fine: every coordinate finite and within the limit, every confidence in [0, 1], every
    orientation NaN (absent) or a finite angle. A sum and one pass of array operations.
    """
    if bool(((rows < low) | (rows > high)).any()):  # NaN passes here
        return False
    # NaN anywhere but in the orientations: the sum of the flat list catches the usual case at once
    return math.isfinite(sum(flat)) or not math.isnan(float(rows[:, 1:3].sum()) + float(rows[:, 4].sum()))


def _name_bad_field(msgs: Any, path: str, has_orientation: bool) -> None:
    """Raise naming the first bad field of ``msgs`` (the slow path, after :func:`_check_rows` failed)."""
    for i, msg in enumerate(msgs):
        for name in ("x", "y", "confidence", "orientation"):
            if name == "orientation" and not has_orientation:
                continue
            value = getattr(msg, name)
            where = f"{path}[{i}].{name}"
            if name == "orientation":
                if math.isinf(value) or abs(value) > 1e3:
                    raise PacketError("bad_value", f"{where}: {value} is not an angle")
                continue
            if not msg.HasField(name):
                raise PacketError("missing", f"{where}: required field is absent")
            if name == "confidence":
                if not 0.0 <= value <= 1.0:
                    raise PacketError("bad_value", f"{where}: {value} is not in [0, 1]")
            elif not math.isfinite(value):
                raise PacketError("bad_value", f"{where}: {value} is not a finite coordinate")
            elif abs(value) > _LIMIT_MM:
                raise PacketError("bad_value", f"{where}: {value} mm is beyond {_LIMIT_MM:.0f} mm")


def _readonly(a: Any) -> Any:
    a.flags.writeable = False
    return a


def _detections(rows: Any, ids: list[int], id_array: Any) -> tuple[RobotDetections, int, int]:
    """Detections from read-only ``(k, 5)`` rows (id, x, y, orientation, confidence).

    ``ids`` are the rows' ids as a list and ``id_array`` as a read-only int array. Returns the
    detections, how many rows had no id and how many were less confident duplicates.
    """
    if NO_ID not in ids and len(set(ids)) == len(ids):  # the usual case: views of the rows
        return RobotDetections(id_array, rows[:, 1:3], rows[:, 3], rows[:, 4]), 0, 0
    unnamed = duplicates = 0
    if NO_ID in ids:
        named = rows[:, 0] != NO_ID
        rows = rows[named]
        unnamed = len(ids) - rows.shape[0]
        ids = [i for i in ids if i != NO_ID]
    if len(set(ids)) < len(ids):
        id_col = rows[:, 0]
        # the most confident row of each id, kept in wire order
        order = np.lexsort((-rows[:, 4], id_col))
        keep = np.sort(order[np.unique(id_col[order], return_index=True)[1]])
        duplicates = rows.shape[0] - keep.shape[0]
        rows = _readonly(rows[keep])
    id_array = _readonly(rows[:, 0].astype(np.int64))
    detections = RobotDetections(id_array, rows[:, 1:3], rows[:, 3], rows[:, 4])
    return detections, unnamed, duplicates


_FRAME_REQUIRED = ("frame_number", "t_capture", "t_sent", "camera_id")


def _vision_frame(det: Any) -> VisionFrame:
    _require(det, _FRAME_REQUIRED, "detection.")
    camera_id = det.camera_id
    if camera_id > MAX_CAMERA_ID:
        raise PacketError("bad_value", f"detection.camera_id: {camera_id} is above {MAX_CAMERA_ID}")
    t_capture = _finite(det.t_capture, "detection.t_capture")
    t_sent = _finite(det.t_sent, "detection.t_sent")
    balls, yellow_msgs, blue_msgs = det.balls, det.robots_yellow, det.robots_blue
    capped = max(0, len(balls) - MAX_BALLS) + max(0, len(yellow_msgs) - MAX_ROBOTS)
    capped += max(0, len(blue_msgs) - MAX_ROBOTS)
    if capped:  # read no further than the caps
        balls, yellow_msgs, blue_msgs = balls[:MAX_BALLS], yellow_msgs[:MAX_ROBOTS], blue_msgs[:MAX_ROBOTS]
    # one flat list of every row (balls as robot rows), one array, one check: the protobuf boundary
    flat = list(
        chain.from_iterable(
            chain(map(_BALL_ROW, balls), map(_ROBOT_ROW, yellow_msgs), map(_ROBOT_ROW, blue_msgs))
        )
    )
    n_balls = 5 * len(balls)
    n_yellow = n_balls + 5 * len(yellow_msgs)
    rows = np.array(flat, dtype=np.float64).reshape(-1, 5)
    if not _rows_fine(flat, rows):
        _name_bad_field(balls, "detection.balls", False)
        _name_bad_field(yellow_msgs, "detection.robots_yellow", True)
        _name_bad_field(blue_msgs, "detection.robots_blue", True)
        raise PacketError("bad_value", "detection: a value out of range")  # pragma: no cover
    rows *= _ROW_SCALE  # mm to m, one contiguous pass
    rows.flags.writeable = False
    nb, ny = n_balls // 5, n_yellow // 5
    ids = _readonly(rows[:, 0].astype(np.int64))
    yellow, y_unnamed, y_dup = _detections(rows[nb:ny], flat[n_balls:n_yellow:5], ids[nb:ny])
    blue, b_unnamed, b_dup = _detections(rows[ny:], flat[n_yellow::5], ids[ny:])
    return VisionFrame(
        camera_id=camera_id,
        frame_number=det.frame_number,
        t_capture=t_capture,
        t_sent=t_sent,
        balls_xy=rows[:nb, 1:3],
        balls_confidence=rows[:nb, 4],
        yellow=yellow,
        blue=blue,
        duplicates=y_dup + b_dup,
        unnamed=y_unnamed + b_unnamed,
        capped=capped,
    )


def _geometry(geo: Any) -> FieldGeometry:
    _require(geo, ("field",), "geometry.")
    size = geo.field
    path = "geometry.field."
    _require(size, ("field_length", "field_width", "goal_width", "boundary_width"), path)
    values = {}
    for name in ("field_length", "field_width", "goal_width", "boundary_width"):
        v = getattr(size, name)
        if v <= 0 or v > _LIMIT_MM:
            raise PacketError(
                "bad_value", f"{path}{name}: {v} mm must be positive and at most {_LIMIT_MM:.0f}"
            )
        values[name] = v * _MM
    if values["goal_width"] > values["field_width"]:
        raise PacketError("bad_value", f"{path}goal_width: {size.goal_width} mm is wider than the field")
    radii: dict[str, float | None] = {}
    for name in ("penalty_area_width", "penalty_area_depth"):
        radii[name] = None
        if size.HasField(name):
            v = getattr(size, name)
            if not 0 <= v <= _LIMIT_MM:
                raise PacketError("bad_value", f"{path}{name}: {v} mm must be in [0, {_LIMIT_MM:.0f}]")
            radii[name] = v * _MM
    for name in ("ball_radius", "max_robot_radius"):
        radii[name] = None
        if size.HasField(name):
            v = getattr(size, name)
            if not 0.0 < v <= 1000.0:  # also refuses NaN
                raise PacketError("bad_value", f"{path}{name}: {v} mm must be in (0, 1000]")
            radii[name] = v * _MM
    model = None
    if geo.HasField("models") and geo.models.HasField("straight_two_phase"):
        two = geo.models.straight_two_phase
        where = "geometry.models.straight_two_phase."
        _require(two, BallModel.FIELDS, where)
        try:
            model = BallModel(acc_slide=two.acc_slide, acc_roll=two.acc_roll, k_switch=two.k_switch)
        except ScenarioError as exc:
            raise PacketError("bad_value", f"{where}{exc}") from None
    return FieldGeometry(
        length=values["field_length"],
        width=values["field_width"],
        goal_width=values["goal_width"],
        boundary_width=values["boundary_width"],
        ball_radius=radii["ball_radius"],
        robot_radius=radii["max_robot_radius"],
        ball_model=model,
        defense_width=radii["penalty_area_width"],
        defense_depth=radii["penalty_area_depth"],
    )


# -- tracker -----------------------------------------------------------------------------------------


def decode_tracker(data: bytes) -> TrackedFrame | None:
    """Decode one ``TrackerWrapperPacket`` (metres already).

    Args:
        data: The datagram's bytes.

    Returns:
        The tracked frame, or ``None`` when the packet carries none (a tracker announcing itself).

    Raises:
        PacketError: For anything the packet does not hold as the league specifies it.

    Example:
        >>> from fuzzypass.world.sources.ssl_schema import TrackerWrapperPacket
        >>> p = TrackerWrapperPacket(uuid="t1")
        >>> f = p.tracked_frame
        >>> f.frame_number, f.timestamp = 5, 12.5
        >>> r = f.robots.add()
        >>> r.robot_id.id, r.robot_id.team, r.pos.x, r.pos.y = 2, 2, 1.0, -0.5
        >>> t = decode_tracker(p.SerializeToString())
        >>> t.frame_number, t.ball_xy, t.blue.ids.tolist(), t.blue.xy.tolist(), t.blue.confidence.tolist()
        (5, None, [2], [[1.0, -0.5]], [1.0])
    """
    try:
        packet = _parse(TrackerWrapperPacket, data, "TrackerWrapperPacket")
        if not packet.HasField("uuid"):
            raise PacketError("missing", "uuid: required field is absent")
        uuid, source = packet.uuid, packet.source_name
        if not packet.HasField("tracked_frame"):
            other = _looks_like(data)  # rare in a tracker's stream: worth telling another message apart
            if other not in (None, "tracker"):
                raise PacketError("wrong_type", f"a {other} packet, not a tracker packet (no tracked_frame)")
            return None
        return _tracked_frame(packet.tracked_frame, uuid, source)
    except UnicodeDecodeError:
        raise PacketError("malformed", "uuid, source_name: not UTF-8 text") from None
    except PacketError as error:
        raise _retyped(error, data, "tracker") from None


#: Tracker rows are (id, x, y, orientation, visibility, team), in metres.
_TRACKED_ROW = operator.attrgetter(
    "robot_id.id", "pos.x", "pos.y", "orientation", "visibility", "robot_id.team"
)
_TRACKED_LOW = np.array([-np.inf, -MAX_COORDINATE, -MAX_COORDINATE, -1e3, 0.0, -np.inf])
_TRACKED_HIGH = np.array([np.inf, MAX_COORDINATE, MAX_COORDINATE, 1e3, 1.0, np.inf])
_TEAM_EDGES = np.array([_YELLOW, _BLUE, _BLUE + 1])


def _tracked_frame(frame: Any, uuid: str, source: str) -> TrackedFrame:
    path = "tracked_frame."
    _require(frame, ("frame_number", "timestamp"), path)
    timestamp = _finite(frame.timestamp, f"{path}timestamp")
    ball_xy: FloatArray | None = None
    ball_velocity: FloatArray | None = None
    if len(frame.balls):
        ball = frame.balls[0]
        if not ball.HasField("pos"):
            raise PacketError("missing", f"{path}balls[0].pos: required field is absent")
        ball_xy = _point(ball.pos.x, ball.pos.y, f"{path}balls[0].pos")
        if ball.HasField("vel"):
            ball_velocity = _point(ball.vel.x, ball.vel.y, f"{path}balls[0].vel")
    robots = frame.robots
    capped = max(0, len(robots) - MAX_TRACKED)
    if capped:  # read no further than the cap
        robots = robots[:MAX_TRACKED]
    flat = list(chain.from_iterable(map(_TRACKED_ROW, robots)))
    rows = np.array(flat, dtype=np.float64).reshape(-1, 6)
    if not _rows_fine(flat, rows, _TRACKED_LOW, _TRACKED_HIGH):
        _bad_tracked_robot(robots, f"{path}robots")
    # the teams as two contiguous blocks (stable: wire order within a team); unknown teams fall outside
    rows = _readonly(rows[np.argsort(rows[:, 5], kind="stable")])
    y0, y1, b1 = np.searchsorted(rows[:, 5], _TEAM_EDGES).tolist()
    ids = _readonly(rows[:, 0].astype(np.int64))
    id_list = ids.tolist()
    yellow = _detections(rows[y0:y1, :5], id_list[y0:y1], ids[y0:y1])[0]
    blue = _detections(rows[y1:b1, :5], id_list[y1:b1], ids[y1:b1])[0]
    return TrackedFrame(
        frame_number=frame.frame_number,
        timestamp=timestamp,
        ball_xy=ball_xy,
        ball_velocity=ball_velocity,
        yellow=yellow,
        blue=blue,
        source=source,
        uuid=uuid,
        capped=capped,
    )


def _point(x: float, y: float, path: str, limit: float = MAX_COORDINATE) -> FloatArray:
    for name, v in (("x", x), ("y", y)):
        if math.isnan(v):
            raise PacketError("missing", f"{path}.{name}: absent or NaN")
        if not abs(v) <= limit:
            raise PacketError("bad_value", f"{path}.{name}: {v} is beyond {limit:g}")
    point: FloatArray = _readonly(np.array([x, y], dtype=np.float64))
    return point


def _bad_tracked_robot(robots: Any, path: str) -> None:
    for i, r in enumerate(robots):
        where = f"{path}[{i}]"
        if not r.HasField("pos"):
            raise PacketError("missing", f"{where}.pos: required field is absent")
        _point(r.pos.x, r.pos.y, f"{where}.pos")
        if math.isinf(r.orientation) or abs(r.orientation) > 1e3:
            raise PacketError("bad_value", f"{where}.orientation: {r.orientation} is not an angle")
        if not 0.0 <= r.visibility <= 1.0:
            raise PacketError("bad_value", f"{where}.visibility: {r.visibility} is not in [0, 1]")
    raise AssertionError("unreachable: a bad row without a bad field")  # pragma: no cover


# -- referee -----------------------------------------------------------------------------------------


def decode_referee(data: bytes) -> RefereeState:
    """Decode one ``Referee`` packet of the game controller.

    Args:
        data: The datagram's bytes.

    Returns:
        The referee state (timestamps in seconds, the designated position in metres).

    Raises:
        PacketError: For anything the packet does not hold as the league specifies it.

    Example:
        >>> from fuzzypass.world.sources.ssl_synthetic import referee_packet
        >>> r = decode_referee(referee_packet("DIRECT_FREE_BLUE", blue_on_positive=True, timestamp=3.5))
        >>> r.command_name, r.blue_on_positive, r.timestamp, r.stage
        ('DIRECT_FREE_BLUE', True, 3.5, 1)
    """
    try:
        ref = _parse(Referee, data, "Referee")
        _require(ref, ("packet_timestamp", "stage", "command", "command_counter"), "")
        designated = None
        if ref.HasField("designated_position"):
            p = ref.designated_position
            designated = _point(p.x * _MM, p.y * _MM, "designated_position")
        return RefereeState(
            timestamp=ref.packet_timestamp * _US,
            stage=ref.stage,
            command=ref.command,
            command_counter=ref.command_counter,
            blue_on_positive=(
                ref.blue_team_on_positive_half if ref.HasField("blue_team_on_positive_half") else None
            ),
            yellow_goalkeeper=ref.yellow.goalkeeper if ref.yellow.HasField("goalkeeper") else None,
            blue_goalkeeper=ref.blue.goalkeeper if ref.blue.HasField("goalkeeper") else None,
            designated_xy=designated,
            next_command=ref.next_command if ref.HasField("next_command") else None,
        )
    except PacketError as error:
        raise _retyped(error, data, "referee") from None
