"""The project's own schema of the league's messages: proto2, built at import from the tables below.

The tables list every message we read with its fields' names, numbers, types
and labels, exactly as ``docs/ssl.md`` (the league's wire facts fuzzypass relies
on, with units; ``tests/test_ssl_wire.py`` checks the two agree) gives them;
they become a ``FileDescriptorProto`` (package ``fuzzypass.ssl``) and message
classes through the ``protobuf`` runtime, with no ``protoc`` and no
generated code. ``docs/ssl.proto`` is the same schema as ``.proto`` text,
written by ``scripts/ssl_proto.py`` from :func:`proto_text`.

Choices that keep every packet parseable, so that the decoder and not the
parser decides what is wrong with it:

- every field is ``optional`` or ``repeated`` (a packet missing a field the
  league calls ``required`` still parses);
- fields the league types as an enum are ``int32`` here, which is the same
  encoding on the wire: a value this release does not know (a new referee
  command) comes through as its number instead of vanishing into the unknown
  fields, as a proto2 enum would make it; the enums are declared for reference;
- coordinates and angles default to NaN, so a missing one can never pass as
  ``0`` (the decoder reports it as missing); a robot id defaults to
  :data:`NO_ID` (``2**32 - 1``), which the decoder reads as "no id";
  a tracker's visibility defaults to 1;
- what planning does not use is left out (camera calibration, the referee's
  game events); a proto2 reader skips unknown fields.

Needs the ``ssl`` extra (``protobuf``); :mod:`fuzzypass` itself never imports this module.

Example:
    >>> frame = MESSAGES["SSL_DetectionFrame"](frame_number=7, camera_id=1)
    >>> robot = frame.robots_blue.add(robot_id=3, x=1500.0, y=-20.0, confidence=0.9)
    >>> again = WrapperPacket.FromString(WrapperPacket(detection=frame).SerializeToString())
    >>> again.detection.robots_blue[0].robot_id, again.detection.robots_blue[0].x
    (3, 1500.0)
    >>> again.detection.robots_blue[0].orientation  # absent: NaN, never 0
    nan
    >>> "optional uint32 frame_number = 1;" in proto_text()
    True
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, NamedTuple

from fuzzypass.world.sources.ssl_frames import COMMAND_NAMES, STAGE_NAMES

try:
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
except ImportError as exc:  # pragma: no cover - exercised in a subprocess test
    raise ImportError("live input needs the ssl extra: pip install 'fuzzypass[ssl]'") from exc

__all__ = [
    "ENUMS",
    "MESSAGES",
    "NO_ID",
    "PACKAGE",
    "Referee",
    "TrackerWrapperPacket",
    "WrapperPacket",
    "proto_text",
]

PACKAGE = "fuzzypass.ssl"
"""The proto package of our schema."""

NO_ID = 2**32 - 1
"""The default of a robot id field: the decoder reads it as "the robot has no id"."""

_NAN = "nan"


class _Field(NamedTuple):
    """One field: name, number, type (a scalar name or a message name), label and default."""

    name: str
    number: int
    type: str
    repeated: bool = False
    default: str | None = None
    enum: str | None = None  # the league's enum type of an int32 field (documentation)


def _f(name: str, number: int, type_: str, default: str | None = None, enum: str | None = None) -> _Field:
    return _Field(name, number, type_, False, default, enum)


def _r(name: str, number: int, type_: str, enum: str | None = None) -> _Field:
    return _Field(name, number, type_, True, None, enum)


def _xy(type_: str = "float", z: bool = False) -> tuple[_Field, ...]:
    fields = (_f("x", 1, type_, _NAN), _f("y", 2, type_, _NAN))
    return (*fields, _f("z", 3, type_, _NAN)) if z else fields


_SIZES = ("field_length", "field_width", "goal_width", "goal_depth", "boundary_width")
_MORE_SIZES = (
    "penalty_area_depth",
    "penalty_area_width",
    "center_circle_radius",
    "line_thickness",
    "goal_center_to_penalty_mark",
    "goal_height",
)
_TEAM_INFO_COUNTS = ("score", "red_cards")
_TEAM_INFO_MORE = ("yellow_cards", "timeouts", "timeout_time", "goalkeeper")

#: Every message by its full name inside the package ("Referee.TeamInfo" is nested in "Referee").
_TABLES: dict[str, tuple[_Field, ...]] = {
    # -- vision (SSL-Vision 2014 wrapper) -------------------------------------------------------
    "SSL_WrapperPacket": (
        _f("detection", 1, "SSL_DetectionFrame"),
        _f("geometry", 2, "SSL_GeometryData"),
        _f("source", 3, "int32", enum="SSL_Source"),
    ),
    "SSL_DetectionFrame": (
        _f("frame_number", 1, "uint32"),
        _f("t_capture", 2, "double", _NAN),
        _f("t_sent", 3, "double", _NAN),
        _f("camera_id", 4, "uint32"),
        _r("balls", 5, "SSL_DetectionBall"),
        _r("robots_yellow", 6, "SSL_DetectionRobot"),
        _r("robots_blue", 7, "SSL_DetectionRobot"),
        _f("t_capture_camera", 8, "double", _NAN),
    ),
    "SSL_DetectionBall": (
        _f("confidence", 1, "float", _NAN),
        _f("area", 2, "uint32"),
        _f("x", 3, "float", _NAN),
        _f("y", 4, "float", _NAN),
        _f("z", 5, "float", _NAN),
        _f("pixel_x", 6, "float", _NAN),
        _f("pixel_y", 7, "float", _NAN),
    ),
    "SSL_DetectionRobot": (
        _f("confidence", 1, "float", _NAN),
        _f("robot_id", 2, "uint32", str(NO_ID)),
        _f("x", 3, "float", _NAN),
        _f("y", 4, "float", _NAN),
        _f("orientation", 5, "float", _NAN),
        _f("pixel_x", 6, "float", _NAN),
        _f("pixel_y", 7, "float", _NAN),
        _f("height", 8, "float", _NAN),
    ),
    "SSL_GeometryData": (
        _f("field", 1, "SSL_GeometryFieldSize"),
        _f("models", 3, "SSL_GeometryModels"),
    ),
    "SSL_GeometryFieldSize": (
        *(_f(name, i, "int32") for i, name in enumerate(_SIZES, start=1)),
        _r("field_lines", 6, "SSL_FieldLineSegment"),
        _r("field_arcs", 7, "SSL_FieldCircularArc"),
        *(_f(name, i, "int32") for i, name in enumerate(_MORE_SIZES, start=8)),
        _f("ball_radius", 14, "float", _NAN),
        _f("max_robot_radius", 15, "float", _NAN),
        _f("boundary_width_goal_line", 16, "int32"),
    ),
    "SSL_FieldLineSegment": (
        _f("name", 1, "string"),
        _f("p1", 2, "Vector2f"),
        _f("p2", 3, "Vector2f"),
        _f("thickness", 4, "float", _NAN),
        _f("type", 5, "int32", enum="SSL_FieldShapeType"),
    ),
    "SSL_FieldCircularArc": (
        _f("name", 1, "string"),
        _f("center", 2, "Vector2f"),
        _f("radius", 3, "float", _NAN),
        _f("a1", 4, "float", _NAN),
        _f("a2", 5, "float", _NAN),
        _f("thickness", 6, "float", _NAN),
        _f("type", 7, "int32", enum="SSL_FieldShapeType"),
    ),
    "Vector2f": _xy(),
    "SSL_GeometryModels": (
        _f("straight_two_phase", 1, "SSL_BallModelStraightTwoPhase"),
        _f("chip_fixed_loss", 2, "SSL_BallModelChipFixedLoss"),
    ),
    "SSL_BallModelStraightTwoPhase": (
        _f("acc_slide", 1, "double", _NAN),
        _f("acc_roll", 2, "double", _NAN),
        _f("k_switch", 3, "double", _NAN),
    ),
    "SSL_BallModelChipFixedLoss": (
        _f("damping_xy_first_hop", 1, "double", _NAN),
        _f("damping_xy_other_hops", 2, "double", _NAN),
        _f("damping_z", 3, "double", _NAN),
    ),
    # -- tracked vision (tracker 2020), in metres -----------------------------------------------
    "TrackerWrapperPacket": (
        _f("uuid", 1, "string"),
        _f("source_name", 2, "string"),
        _f("tracked_frame", 3, "TrackedFrame"),
    ),
    "TrackedFrame": (
        _f("frame_number", 1, "uint32"),
        _f("timestamp", 2, "double", _NAN),
        _r("balls", 3, "TrackedBall"),
        _r("robots", 4, "TrackedRobot"),
        _f("kicked_ball", 5, "KickedBall"),
        _r("capabilities", 6, "int32", enum="Capability"),
    ),
    "TrackedBall": (
        _f("pos", 1, "Vector3"),
        _f("vel", 2, "Vector3"),
        _f("visibility", 3, "float", "1"),
    ),
    "KickedBall": (
        _f("pos", 1, "Vector2"),
        _f("vel", 2, "Vector3"),
        _f("start_timestamp", 3, "double", _NAN),
        _f("stop_timestamp", 4, "double", _NAN),
        _f("stop_pos", 5, "Vector2"),
        _f("robot_id", 6, "RobotId"),
    ),
    "TrackedRobot": (
        _f("robot_id", 1, "RobotId"),
        _f("pos", 2, "Vector2"),
        _f("orientation", 3, "float", _NAN),
        _f("vel", 4, "Vector2"),
        _f("vel_angular", 5, "float", _NAN),
        _f("visibility", 6, "float", "1"),
    ),
    "RobotId": (
        _f("id", 1, "uint32", str(NO_ID)),
        _f("team", 2, "int32", enum="Team"),
    ),
    "Vector2": _xy(),
    "Vector3": _xy(z=True),
    # -- referee (game controller) ---------------------------------------------------------------
    "Referee": (
        _f("packet_timestamp", 1, "uint64"),
        _f("stage", 2, "int32", enum="Stage"),
        _f("stage_time_left", 3, "sint64"),
        _f("command", 4, "int32", enum="Command"),
        _f("command_counter", 5, "uint32"),
        _f("command_timestamp", 6, "uint64"),
        _f("yellow", 7, "Referee.TeamInfo"),
        _f("blue", 8, "Referee.TeamInfo"),
        _f("designated_position", 9, "Referee.Point"),
        _f("blue_team_on_positive_half", 10, "bool"),
        _f("next_command", 12, "int32", enum="Command"),
        _f("current_action_time_remaining", 15, "int64"),
        _f("source_identifier", 18, "string"),
        _f("status_message", 20, "string"),
    ),
    "Referee.TeamInfo": (
        _f("name", 1, "string"),
        *(_f(name, i, "uint32") for i, name in enumerate(_TEAM_INFO_COUNTS, start=2)),
        _r("yellow_card_times", 4, "uint32"),
        *(_f(name, i, "uint32") for i, name in enumerate(_TEAM_INFO_MORE, start=5)),
    ),
    "Referee.Point": _xy(),
}

#: What the league's messages hold that this schema leaves out (a proto2 reader skips it).
_LEFT_OUT = {
    "SSL_GeometryData": "calib = 2 (repeated SSL_GeometryCameraCalibration): not needed for planning",
    "Referee": "game_events = 16 and the fields this list does not name: not needed for planning",
    "Referee.TeamInfo": "the optional fields from 9 on: not needed for planning",
}

#: The league's enums (for reference: the fields that carry them are int32, see the module notes).
ENUMS: Mapping[str, Mapping[int, str]] = MappingProxyType(
    {
        "SSL_Source": MappingProxyType(
            {
                0: "SSL_SOURCE_UNKNOWN",
                1: "SSL_SOURCE_OTHER",
                2: "SSL_SOURCE_SSL_VISION",
                3: "SSL_SOURCE_VISION_PROCESSOR",
                4: "SSL_SOURCE_GRSIM",
                5: "SSL_SOURCE_ER_FORCE_SIM",
            }
        ),
        "SSL_FieldShapeType": MappingProxyType(
            {
                0: "Undefined",
                1: "CenterCircle",
                2: "TopTouchLine",
                3: "BottomTouchLine",
                4: "LeftGoalLine",
                5: "RightGoalLine",
                6: "HalfwayLine",
                7: "CenterLine",
                8: "LeftPenaltyStretch",
                9: "RightPenaltyStretch",
                10: "LeftFieldLeftPenaltyStretch",
                11: "LeftFieldRightPenaltyStretch",
                12: "RightFieldLeftPenaltyStretch",
                13: "RightFieldRightPenaltyStretch",
            }
        ),
        "Team": MappingProxyType({0: "TEAM_UNKNOWN", 1: "TEAM_YELLOW", 2: "TEAM_BLUE"}),
        "Capability": MappingProxyType({0: "CAPABILITY_UNKNOWN"}),
        # the referee's enums: the one table of each, in ssl_frames (which needs no protobuf)
        "Stage": STAGE_NAMES,
        "Command": COMMAND_NAMES,
    }
)

_SCALARS = {
    "double": descriptor_pb2.FieldDescriptorProto.TYPE_DOUBLE,
    "float": descriptor_pb2.FieldDescriptorProto.TYPE_FLOAT,
    "int32": descriptor_pb2.FieldDescriptorProto.TYPE_INT32,
    "int64": descriptor_pb2.FieldDescriptorProto.TYPE_INT64,
    "uint32": descriptor_pb2.FieldDescriptorProto.TYPE_UINT32,
    "uint64": descriptor_pb2.FieldDescriptorProto.TYPE_UINT64,
    "sint64": descriptor_pb2.FieldDescriptorProto.TYPE_SINT64,
    "bool": descriptor_pb2.FieldDescriptorProto.TYPE_BOOL,
    "string": descriptor_pb2.FieldDescriptorProto.TYPE_STRING,
}


def _file_descriptor() -> Any:
    """The tables as one ``FileDescriptorProto``."""
    fdp = descriptor_pb2.FileDescriptorProto(name="fuzzypass/ssl.proto", package=PACKAGE, syntax="proto2")
    for enum_name, values in ENUMS.items():
        enum = fdp.enum_type.add(name=enum_name)
        for number, value_name in values.items():
            enum.value.add(name=value_name, number=number)
    protos: dict[str, Any] = {}
    for full_name, fields in _TABLES.items():
        parent, _, name = full_name.rpartition(".")
        proto = protos[parent].nested_type.add(name=name) if parent else fdp.message_type.add(name=name)
        protos[full_name] = proto
        for fld in fields:
            label = (
                descriptor_pb2.FieldDescriptorProto.LABEL_REPEATED
                if fld.repeated
                else descriptor_pb2.FieldDescriptorProto.LABEL_OPTIONAL
            )
            f = proto.field.add(name=fld.name, number=fld.number, label=label)
            if fld.type in _SCALARS:
                f.type = _SCALARS[fld.type]
            else:
                f.type = descriptor_pb2.FieldDescriptorProto.TYPE_MESSAGE
                f.type_name = f".{PACKAGE}.{fld.type}"
            if fld.default is not None:
                f.default_value = fld.default
    return fdp


def _classes() -> dict[str, Any]:
    pool = descriptor_pool.DescriptorPool()
    pool.Add(_file_descriptor())
    return {
        name: message_factory.GetMessageClass(pool.FindMessageTypeByName(f"{PACKAGE}.{name}"))
        for name in _TABLES
    }


#: Every message class by its wire name (nested ones as ``"Referee.TeamInfo"``).
MESSAGES: Mapping[str, Any] = MappingProxyType(_classes())

WrapperPacket: Any = MESSAGES["SSL_WrapperPacket"]
"""``SSL_WrapperPacket``: what SSL-Vision and simulators send, one per camera frame."""
TrackerWrapperPacket: Any = MESSAGES["TrackerWrapperPacket"]
"""``TrackerWrapperPacket``: a tracker's filtered frame (metres)."""
Referee: Any = MESSAGES["Referee"]
"""``Referee``: the game controller's state."""


def _field_line(fld: _Field, indent: str) -> str:
    label = "repeated" if fld.repeated else "optional"
    options = f" [default = {fld.default}]" if fld.default is not None else ""
    note = f"  // enum {fld.enum} on the league's schema" if fld.enum else ""
    return f"{indent}{label} {fld.type.rpartition('.')[2]} {fld.name} = {fld.number}{options};{note}"


def _message_text(full_name: str, indent: str) -> list[str]:
    name = full_name.rpartition(".")[2]
    lines = [f"{indent}message {name} {{"]
    for nested in (n for n in _TABLES if n.rpartition(".")[0] == full_name):
        lines += _message_text(nested, indent + "  ")
    lines += [_field_line(fld, indent + "  ") for fld in _TABLES[full_name]]
    if full_name in _LEFT_OUT:
        lines.append(f"{indent}  // left out: {_LEFT_OUT[full_name]}")
    lines.append(f"{indent}}}")
    return lines


def proto_text() -> str:
    """The schema as ``.proto`` text (what ``docs/ssl.proto`` holds).

    Returns:
        The text of a proto2 file, enums first, then the messages in table order.

    Example:
        >>> text = proto_text()
        >>> text.splitlines()[2], "message TeamInfo {" in text
        ('syntax = "proto2";', True)
    """
    lines = [
        "// fuzzypass's schema of the SSL messages it reads (from docs/ssl.md).",
        "// Generated by scripts/ssl_proto.py from fuzzypass.world.sources.ssl_schema: do not edit.",
        'syntax = "proto2";',
        f"package {PACKAGE};",
        "",
    ]
    for enum_name, values in ENUMS.items():
        lines.append(f"enum {enum_name} {{")
        lines += [f"  {value_name} = {number};" for number, value_name in values.items()]
        lines += ["}", ""]
    for full_name in _TABLES:
        if "." not in full_name:
            lines += [*_message_text(full_name, ""), ""]
    return "\n".join(lines)
