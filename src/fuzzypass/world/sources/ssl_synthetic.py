"""Packets from scenes: the league's datagrams built from :class:`~fuzzypass.world.Scenario` objects.

For tests, benchmarks and ``replay --send``: what SSL-Vision, a tracker and the
game controller would send for a scene, built with the schema classes of
:mod:`.ssl_schema`. A scene is in our frame of reference (we attack ``+x``);
the packets are in the league's: the scene's team becomes ``our_color``, and
the world turns by 180 degrees when we attack ``-x``.

Vision cameras tile the field in a grid (1, 2 side by side along ``x``, or 4 as
2 x 2); each camera sees what lies within its tile grown by ``overlap`` metres,
so a robot near a tile edge appears in 2 to 4 packets, as in the league. A
detection in the tile's own area gets confidence 0.95, one in the overlap
margin 0.6 (noise, when asked for, jitters both). Everything is deterministic
given the seed.

Example:
    >>> from fuzzypass.world import random_scenario
    >>> from fuzzypass.world.sources.ssl_decode import decode_vision
    >>> scene = random_scenario(3, "ssl-a")
    >>> packets = vision_packets(scene, cameras=4, frame_number=10, t_capture=50.0)
    >>> frames = [decode_vision(p)[0] for p in packets]
    >>> [f.camera_id for f in frames], sum(len(f.yellow) for f in frames) >= len(scene.team_ids)
    ([0, 1, 2, 3], True)
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.physics import BallModel
from fuzzypass.util import FloatArray, generator
from fuzzypass.world.fields import BALL_RADIUS, Field
from fuzzypass.world.scenario import Scenario
from fuzzypass.world.sources.ssl_frames import COMMAND_NAMES, Color
from fuzzypass.world.sources.ssl_schema import Referee, TrackerWrapperPacket, WrapperPacket

__all__ = [
    "camera_tiles",
    "geometry_packet",
    "league_frame",
    "referee_packet",
    "tracker_packet",
    "vision_packets",
]

_COMMANDS = {name: value for value, name in COMMAND_NAMES.items()}
_SEEN_CONFIDENCE, _EDGE_CONFIDENCE = 0.95, 0.6
_LATENCY = 0.004  # s between capture and sending
_BALL_CONFIDENCE = 0.9


def camera_tiles(field: Field, cameras: int) -> FloatArray:
    """The cameras' own areas: ``(cameras, 4)`` rows of ``x_min, x_max, y_min, y_max`` in metres.

    Outer edges are infinite, so every camera at the field's edge also sees the run-off area.

    Args:
        field: The field.
        cameras: 1, 2 (left and right halves) or 4 (2 x 2 quadrants; camera 0 bottom left).

    Returns:
        The tiles, camera ``i`` in row ``i``.

    Example:
        >>> camera_tiles(Field(12, 9, 1.8), 2).tolist()
        [[-inf, 0.0, -inf, inf], [0.0, inf, -inf, inf]]
    """
    inf = np.inf
    if cameras == 1:
        return np.array([[-inf, inf, -inf, inf]])
    if cameras == 2:
        return np.array([[-inf, 0.0, -inf, inf], [0.0, inf, -inf, inf]])
    if cameras == 4:
        return np.array(
            [[-inf, 0.0, -inf, 0.0], [0.0, inf, -inf, 0.0], [-inf, 0.0, 0.0, inf], [0.0, inf, 0.0, inf]]
        )
    raise ValueError(f"cameras: {cameras} must be 1, 2 or 4")


def league_frame(xy: ArrayLike, we_attack_positive: bool) -> FloatArray:
    """Points ``(..., 2)`` of our frame in the league's: turned by 180 degrees when we attack ``-x``.

    Example:
        >>> league_frame([[1.0, 2.0]], False).tolist()
        [[-1.0, -2.0]]
    """
    a: FloatArray = np.array(xy, dtype=np.float64)
    return a if we_attack_positive else -a


def _ball_of(scene: Scenario) -> FloatArray:
    """In front of the possessor (our frame): touching it on its ``+x`` side."""
    ball: FloatArray = scene.possessor_xy + np.array([scene.robot_radius + BALL_RADIUS, 0.0])
    return ball


def _sides(scene: Scenario, our_color: Color) -> tuple[tuple[Any, Any], tuple[Any, Any]]:
    ours = (scene.team_ids, scene.team_xy)
    theirs = (scene.opponent_ids, scene.opponent_xy)
    return (ours, theirs) if our_color == "yellow" else (theirs, ours)


def vision_packets(
    scene: Scenario,
    *,
    cameras: int = 4,
    overlap: float = 0.2,
    frame_number: int = 0,
    t_capture: float = 0.0,
    our_color: Color = "yellow",
    we_attack_positive: bool = True,
    ball_xy: ArrayLike | None = None,
    noise: float = 0.0,
    rng: int | np.random.Generator | None = None,
    extra_balls: int = 0,
    geometry: bool = False,
    ball_model: BallModel | None = None,
) -> list[bytes]:
    """What SSL-Vision sends for ``scene``: one ``SSL_WrapperPacket`` per camera.

    Args:
        scene: The scene, in our frame (we attack ``+x``).
        cameras: 1, 2 or 4 (see :func:`camera_tiles`).
        overlap: How far (m) each camera sees beyond its tile.
        frame_number: Every camera's frame number.
        t_capture: Capture time, s (sent 4 ms later).
        our_color: The colour the scene's team plays in.
        we_attack_positive: ``False`` turns the world by 180 degrees.
        ball_xy: The ball in our frame (default: touching the possessor on its ``+x`` side).
        noise: Standard deviation (m) of Gaussian noise on each detection, drawn per camera.
        rng: Seed or generator for noise and extra balls (``None``: seed 0, so still deterministic).
        extra_balls: False ball detections (confidence 0.1 to 0.3) anywhere on the field.
        geometry: Whether camera 0's packet also carries the geometry (as grSim does).
        ball_model: The geometry's two-phase ball model, when ``geometry``.

    Returns:
        The packets' bytes, camera ``i`` at index ``i``.

    Example:
        >>> from fuzzypass.world import random_scenario
        >>> len(vision_packets(random_scenario(1), cameras=2, extra_balls=2, noise=0.01, rng=5))
        2
    """
    gen = generator(0 if rng is None else rng)
    tiles = camera_tiles(scene.field, cameras)
    ball = league_frame(_ball_of(scene) if ball_xy is None else ball_xy, we_attack_positive).reshape(2)
    (y_ids, y_xy), (b_ids, b_xy) = _sides(scene, our_color)
    y_xy = league_frame(y_xy, we_attack_positive).reshape(-1, 2)
    b_xy = league_frame(b_xy, we_attack_positive).reshape(-1, 2)
    half = np.array([scene.field.half_length, scene.field.half_width])
    false_balls = (gen.random((extra_balls, 2)) * 2.0 - 1.0) * half
    false_conf = 0.1 + 0.2 * gen.random(extra_balls)
    packets = []
    for cam, tile in enumerate(tiles):
        packet = WrapperPacket()
        det = packet.detection
        det.frame_number, det.camera_id = frame_number, cam
        det.t_capture, det.t_sent = t_capture, t_capture + _LATENCY
        _add_balls(det.balls, ball, (false_balls, false_conf), tile, overlap, gen, noise)
        _add_robots(det.robots_yellow, y_ids, y_xy, ball, tile, overlap, gen, noise)
        _add_robots(det.robots_blue, b_ids, b_xy, ball, tile, overlap, gen, noise)
        if geometry and cam == 0:
            _fill_geometry(packet.geometry, scene.field, ball_model)
        packets.append(packet.SerializeToString())
    return packets


def _add_balls(
    balls: Any,
    ball: FloatArray,
    false: tuple[FloatArray, FloatArray],
    tile: FloatArray,
    overlap: float,
    gen: np.random.Generator,
    noise: float,
) -> None:
    """One camera's ball detections: the ball ``(2,)`` when it sees it, then the false balls it sees.

    ``false`` is the false balls' positions ``(k, 2)`` and confidences ``(k,)``; noise (the
    generator's draws in camera order) moves the real ball only.
    """
    for xy, conf in _seen(ball[None, :], tile, overlap):
        xy = xy + gen.normal(0.0, noise, 2) if noise > 0 else xy
        b = balls.add(confidence=conf * _BALL_CONFIDENCE / _SEEN_CONFIDENCE, area=80)
        b.x, b.y, b.z = xy[0] * 1000.0, xy[1] * 1000.0, 0.0
        b.pixel_x, b.pixel_y = xy[0] * 100.0, xy[1] * 100.0
    for (xy, conf), seen_conf in zip(_seen(false[0], tile, overlap), false[1], strict=False):
        b = balls.add(confidence=float(seen_conf) * conf / _SEEN_CONFIDENCE, area=20)
        b.x, b.y, b.pixel_x, b.pixel_y = xy[0] * 1000.0, xy[1] * 1000.0, 0.0, 0.0


def _add_robots(
    robots: Any,
    ids: Any,
    xy_all: FloatArray,
    ball: FloatArray,
    tile: FloatArray,
    overlap: float,
    gen: np.random.Generator,
    noise: float,
) -> None:
    """One camera's detections of one colour: the robots ``(k, 2)`` it sees, each facing the ball.

    A robot in the tile's own area gets confidence 0.95, one in the overlap margin 0.6;
    noise jitters both position and confidence (draws in robot order).
    """
    mask = _inside(xy_all, tile, overlap)
    for rid, xy, edge in zip(
        np.asarray(ids)[mask], xy_all[mask], ~_inside(xy_all[mask], tile, 0.0), strict=True
    ):
        xy = xy + gen.normal(0.0, noise, 2) if noise > 0 else xy
        conf = _EDGE_CONFIDENCE if edge else _SEEN_CONFIDENCE
        if noise > 0:
            conf = float(np.clip(conf + gen.normal(0.0, 0.02), 0.0, 1.0))
        heading = float(np.arctan2(ball[1] - xy[1], ball[0] - xy[0]))
        robots.add(
            robot_id=int(rid),
            confidence=conf,
            x=xy[0] * 1000.0,
            y=xy[1] * 1000.0,
            orientation=heading,
            pixel_x=xy[0] * 100.0,
            pixel_y=xy[1] * 100.0,
            height=150.0,
        )


def _inside(xy: FloatArray, tile: FloatArray, grow: float) -> Any:
    return (
        (xy[:, 0] >= tile[0] - grow)
        & (xy[:, 0] <= tile[1] + grow)
        & (xy[:, 1] >= tile[2] - grow)
        & (xy[:, 1] <= tile[3] + grow)
    )


def _seen(points: FloatArray, tile: FloatArray, overlap: float) -> list[tuple[FloatArray, float]]:
    """The points this camera sees, each with its confidence (lower in the overlap margin)."""
    points = points.reshape(-1, 2)
    core = _inside(points, tile, 0.0)
    grown = _inside(points, tile, overlap)
    return [
        (p, _SEEN_CONFIDENCE if c else _EDGE_CONFIDENCE)
        for p, c, g in zip(points, core, grown, strict=True)
        if g
    ]


def _fill_geometry(geo: Any, field: Field, ball_model: BallModel | None, boundary_width: float = 0.3) -> None:
    size = geo.field
    hl, hw = field.half_length * 1000.0, field.half_width * 1000.0
    size.field_length = round(field.length * 1000.0)
    size.field_width = round(field.width * 1000.0)
    size.goal_width = round(field.goal_width * 1000.0)
    size.goal_depth = 180
    size.penalty_area_width = round(field.defense_width * 1000.0)
    size.penalty_area_depth = round(field.defense_depth * 1000.0)
    size.boundary_width = round(boundary_width * 1000.0)
    size.ball_radius = BALL_RADIUS * 1000.0
    size.max_robot_radius = 90.0
    size.center_circle_radius = 500
    size.line_thickness = 10
    for name, kind, (x1, y1, x2, y2) in (
        ("TopTouchLine", 2, (-hl, hw, hl, hw)),
        ("BottomTouchLine", 3, (-hl, -hw, hl, -hw)),
        ("LeftGoalLine", 4, (-hl, -hw, -hl, hw)),
        ("RightGoalLine", 5, (hl, -hw, hl, hw)),
        ("HalfwayLine", 6, (0.0, -hw, 0.0, hw)),
        ("CenterLine", 7, (-hl, 0.0, hl, 0.0)),
    ):
        line = size.field_lines.add(name=name, thickness=10.0, type=kind)
        line.p1.x, line.p1.y, line.p2.x, line.p2.y = x1, y1, x2, y2
    arc = size.field_arcs.add(name="CenterCircle", radius=500.0, a1=0.0, a2=2 * np.pi, thickness=10.0, type=1)
    arc.center.x, arc.center.y = 0.0, 0.0
    if ball_model is not None:
        two = geo.models.straight_two_phase
        two.acc_slide, two.acc_roll, two.k_switch = (
            ball_model.acc_slide,
            ball_model.acc_roll,
            ball_model.k_switch,
        )


def geometry_packet(
    field: Field, ball_model: BallModel | None = None, *, boundary_width: float = 0.3
) -> bytes:
    """A geometry-only ``SSL_WrapperPacket`` (as SSL-Vision sends every few seconds).

    Args:
        field: The field (sizes go on the wire in whole millimetres).
        ball_model: The straight two-phase ball model to include, if any.
        boundary_width: The run-off area, m.

    Returns:
        The packet's bytes, with the field lines and the centre circle.

    Example:
        >>> from fuzzypass.world.sources.ssl_decode import decode_vision
        >>> decode_vision(geometry_packet(Field(12, 9, 1.8), BallModel()))[1].ball_model
        BallModel(acc_slide=-3.0, acc_roll=-0.35, k_switch=0.6)
    """
    packet = WrapperPacket()
    _fill_geometry(packet.geometry, field, ball_model, boundary_width)
    return bytes(packet.SerializeToString())


def tracker_packet(
    scene: Scenario,
    *,
    frame_number: int = 0,
    timestamp: float = 0.0,
    our_color: Color = "yellow",
    we_attack_positive: bool = True,
    ball_xy: ArrayLike | None = None,
    ball_velocity: ArrayLike | None = None,
    uuid: str = "fuzzypass-synthetic",
    source_name: str = "fuzzypass",
) -> bytes:
    """What a tracker sends for ``scene``: one ``TrackerWrapperPacket`` in metres.

    Args:
        scene: The scene, in our frame.
        frame_number: The tracker's frame counter.
        timestamp: The frame's time, s.
        our_color: The colour the scene's team plays in.
        we_attack_positive: ``False`` turns the world by 180 degrees.
        ball_xy: The ball in our frame (default: touching the possessor).
        ball_velocity: The ball's velocity in our frame, m/s (left out when ``None``).
        uuid: The tracker's id.
        source_name: The tracker's name.

    Returns:
        The packet's bytes.

    Example:
        >>> from fuzzypass.world import random_scenario
        >>> from fuzzypass.world.sources.ssl_decode import decode_tracker
        >>> s = random_scenario(2)
        >>> t = decode_tracker(tracker_packet(s, our_color="blue", we_attack_positive=False))
        >>> bool(np.allclose(t.blue.xy, -s.team_xy, atol=1e-6)), t.uuid
        (True, 'fuzzypass-synthetic')
    """
    packet = TrackerWrapperPacket(uuid=uuid, source_name=source_name)
    frame = packet.tracked_frame
    frame.frame_number, frame.timestamp = frame_number, timestamp
    ball = league_frame(_ball_of(scene) if ball_xy is None else ball_xy, we_attack_positive).reshape(2)
    tb = frame.balls.add(visibility=1.0)
    tb.pos.x, tb.pos.y, tb.pos.z = float(ball[0]), float(ball[1]), 0.0
    if ball_velocity is not None:
        v = league_frame(ball_velocity, we_attack_positive).reshape(2)
        tb.vel.x, tb.vel.y, tb.vel.z = float(v[0]), float(v[1]), 0.0
    for team, (ids, xy) in zip((1, 2), _sides(scene, our_color), strict=True):
        for rid, p in zip(np.asarray(ids), league_frame(xy, we_attack_positive).reshape(-1, 2), strict=True):
            r = frame.robots.add(
                orientation=float(np.arctan2(ball[1] - p[1], ball[0] - p[0])), visibility=1.0
            )
            r.robot_id.id, r.robot_id.team = int(rid), team
            r.pos.x, r.pos.y = float(p[0]), float(p[1])
    return bytes(packet.SerializeToString())


def referee_packet(
    command: int | str,
    *,
    blue_on_positive: bool | None = None,
    counter: int = 0,
    stage: int = 1,
    timestamp: float = 0.0,
    designated_xy: ArrayLike | None = None,
    next_command: int | str | None = None,
    yellow_goalkeeper: int = 0,
    blue_goalkeeper: int = 0,
) -> bytes:
    """What the game controller sends: one ``Referee`` packet.

    Args:
        command: The command, by wire value or name (``"STOP"``).
        blue_on_positive: ``blue_team_on_positive_half`` (left out when ``None``).
        counter: The command counter.
        stage: The stage's wire value (1: first half).
        timestamp: The packet time, s (microseconds on the wire; also the command's time).
        designated_xy: The ball placement target in league coordinates, m.
        next_command: The following command, by value or name.
        yellow_goalkeeper: The yellow goalkeeper's id.
        blue_goalkeeper: The blue goalkeeper's id.

    Returns:
        The packet's bytes.

    Example:
        >>> from fuzzypass.world.sources.ssl_decode import decode_referee
        >>> decode_referee(referee_packet("STOP", counter=4)).command
        1
    """
    ref = Referee()
    us = round(timestamp * 1e6)
    ref.packet_timestamp, ref.command_timestamp = us, us
    ref.stage, ref.command, ref.command_counter = stage, _command(command), counter
    ref.yellow.name, ref.blue.name = "yellow team", "blue team"
    for info, keeper in ((ref.yellow, yellow_goalkeeper), (ref.blue, blue_goalkeeper)):
        info.score = info.red_cards = info.yellow_cards = 0
        info.timeouts, info.timeout_time, info.goalkeeper = 4, 300_000_000, keeper
    if blue_on_positive is not None:
        ref.blue_team_on_positive_half = blue_on_positive
    if designated_xy is not None:
        p = np.asarray(designated_xy, dtype=np.float64).reshape(2)
        ref.designated_position.x, ref.designated_position.y = p[0] * 1000.0, p[1] * 1000.0
    if next_command is not None:
        ref.next_command = _command(next_command)
    return bytes(ref.SerializeToString())


def _command(command: int | str) -> int:
    if isinstance(command, str):
        if command not in _COMMANDS:
            raise ValueError(f"command: unknown name {command!r}")
        return _COMMANDS[command]
    return int(command)
