"""The world of a running game, from the league's streams: :class:`WorldModel` and :class:`LiveFrame`.

The model reads the decoded frames of :mod:`fuzzypass.world.sources.ssl_frames`
(never protobuf): camera frames or tracker frames, geometry and the referee. Its
:meth:`WorldModel.snapshot` gives the current world in OUR frame of reference
(we attack ``+x``) and, when a pass may be planned, the
:class:`~fuzzypass.world.scenario.Scenario` to plan it in; otherwise the scene
is ``None`` and ``reason`` says why.

**Cameras.** Each camera keeps its latest frame. A frame that is not newer
than the camera's last one (``frame_number`` not higher, or ``t_capture``
earlier) is dropped (counter ``stale``); one whose ``frame_number`` goes back by
more than ``restart_frames`` (100) or whose ``t_capture`` goes back by more than
``restart_seconds`` (1 s) means the source restarted: the camera is reset to
that frame (``restarts``). A camera not heard from for ``stale_after`` seconds of
receive time is forgotten (``forgotten``). Robots with a confidence below
``min_confidence`` are left out (``low_confidence``), and so are detections with
a non-finite or huge position or an id outside ``[0, 2^31 - 1]`` (``invalid``).

**Merging.** The robots of all live cameras are merged by (colour, id): the
position is the confidence-weighted mean, the orientation the
confidence-weighted circular mean (``atan2`` of the weighted sines and
cosines; NaN when no camera gave one), the confidence the largest. So a robot
seen by two to four cameras in the overlaps becomes one robot.

**The ball.** Ball candidates below ``min_confidence`` or beyond the field's
boundary are ignored. Without a recent ball (none chosen within
``ball_memory`` seconds) the most confident candidate wins. Otherwise the most
confident candidate within ``ball_jump`` metres of the last ball wins (the
closest on a tie), and a candidate farther away replaces it only when its
confidence is higher by at least ``jump_confidence`` (0.2); with no candidate
near the last ball, the most confident one wins (the ball was kicked). The
winner is then averaged, weighted by confidence, with the candidates within
``ball_merge`` (0.1 m) of it: the same ball seen by overlapping cameras. No
candidate gives ``reason = "no ball"``.

**Geometry.** The field (length, width, goal width), the boundary width, the
ball and robot radii and the two-phase ball model come from
:meth:`WorldModel.on_geometry`. Until the first geometry the field is the
preset's (``preset``, with a 0.3 m boundary) and the scene names the preset;
after it the scene has a custom field. Geometry whose sizes fuzzypass refuses
(a :class:`~fuzzypass.world.Field` error, a negative boundary, a bad radius) is
ignored and counted (``geometry_refused``); the previous geometry stays. When
the last accepted geometry carried a ball model,
:attr:`LiveFrame.physics` is ``RealisticPhysics(ball=that model)`` with the
geometry's radii (other parameters default), else ``None``.

**Sides.** ``side`` names the half we DEFEND, as the league's
``blue_team_on_positive_half`` does (true: blue's goal is on ``+x``, so blue
attacks ``-x``):

=============  ===============  =============  =============
``side``       our goal         we attack      world turned
=============  ===============  =============  =============
``negative``   on ``-x``        ``+x``         no
``positive``   on ``+x``        ``-x``         yes
=============  ===============  =============  =============

``auto`` takes our half from the referee's ``blue_team_on_positive_half`` for
our colour (yellow's goal is on ``+x`` when it is false; a packet without it
keeps the last one said), and before the referee says,
``attack_positive_default``.

When we attack ``-x`` the world is turned by 180 degrees: ``(x, y) -> (-x,
-y)`` and orientation ``+ pi`` (:func:`turn_half`; flipping ``x`` alone would
mirror the field).

**Robots off the field.** On the wire a robot may stand outside the field lines
in the run-off area (up to ``boundary_width``); a
:class:`~fuzzypass.world.scenario.Scenario` holds only robots on the field. The
model clips such robots onto the nearest field line for planning (counted per
frame in :attr:`LiveFrame.clipped` and overall in ``counters["clipped"]``), so
the scene format stays as it is and a robot just outside the line stays a
threat or a receiver where it almost is. Robots beyond the boundary cannot be
on the pitch (false detections): they are left out (:attr:`LiveFrame.dropped`,
``counters["dropped"]``). :attr:`LiveFrame.team` and :attr:`LiveFrame.opponents`
keep the unclipped positions, and possession uses them.

**Possession.** A robot of ours "qualifies" in a frame when it is our robot
nearest the ball and within ``robot_radius + ball_radius + margin`` of it. It
becomes the possessor after ``hold_frames`` consecutive frames of qualifying,
and stays the possessor until it has been out of that range (or unseen) for
``hold_frames`` consecutive frames, or another robot has qualified for
``hold_frames`` consecutive frames. Two robots equally close thus do not make it
flicker. An opponent nearer the ball than our nearest robot and within its own
range takes the decision away: ``"opponent has the ball (blue 3)"``. A frame
here is a snapshot of new world data (a camera or tracker frame); a snapshot
after only a referee or geometry change does not count as a frame.

**Referee.** Which commands allow a pass, and when "the ball moved" after their
restart: the table of :mod:`fuzzypass.world.referee_gate`.

**Reasons**, first that applies: the referee (``"referee: STOP"``,
``"referee: DIRECT_FREE_BLUE (theirs)"``), ``"no robots of ours"``,
``"no ball"``, ``"opponent has the ball (blue 3)"``, ``"nobody has the
ball"``, and ``"scene refused: ..."`` when the scene cannot be built (a
:class:`~fuzzypass.world.ScenarioError`, never raised). The possessor is
reported whenever one is inferred, even when the referee stops the pass.

**Tracker.** :meth:`WorldModel.on_tracker` is the alternative to cameras: its
robots are already merged, and its first ball is the ball. Rotation, clipping,
possession and the referee apply as to vision; the newest input of either kind
decides what :meth:`~WorldModel.snapshot` shows. A new tracker ``uuid`` or a
counter going back by a lot is a restart.

Example:
    >>> from fuzzypass.world.sources.ssl_frames import RobotDetections, VisionFrame
    >>> wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    >>> def frame(n):
    ...     return VisionFrame(0, n, n / 60, n / 60, np.array([[0.1, 0.0]]), np.array([0.9]),
    ...                        yellow=RobotDetections.of([1, 2], [[0.0, 0.0], [2.0, 1.0]]),
    ...                        blue=RobotDetections.of([3], [[3.0, 0.0]]))
    >>> wm.on_vision(frame(1), 0.0), wm.on_vision(frame(1), 0.01)
    (True, False)
    >>> f = wm.snapshot()
    >>> f.possessor, f.reason, f.scene.team_ids.tolist(), f.source, wm.counters["stale"]
    (1, '', [1, 2], 'vision:0', 1)
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from fuzzypass.physics import BallModel, RealisticPhysics
from fuzzypass.util import FloatArray
from fuzzypass.validation import MAX_MAGNITUDE, ScenarioError
from fuzzypass.world.cameras import Cameras
from fuzzypass.world.detections import (
    EMPTY_SET,
    RobotSet,
    frozen_detections,
    merge_sets,
    pick_ball,
    turn_half,
    turned,
    valid_detections,
)
from fuzzypass.world.fields import BALL_RADIUS, DEFAULT_PRESET, ROBOT_RADIUS, Field, get_preset
from fuzzypass.world.live_frame import LiveFrame, on_the_field, planning_scene
from fuzzypass.world.possession import Possession, nearest_to_ball
from fuzzypass.world.referee_gate import RefereeGate
from fuzzypass.world.scenario import Scenario
from fuzzypass.world.sources.ssl_frames import (
    Color,
    FieldGeometry,
    RefereeState,
    TrackedFrame,
    VisionFrame,
)

__all__ = ["DEFAULT_BOUNDARY", "LiveFrame", "WorldModel", "turn_half"]

DEFAULT_BOUNDARY = 0.3
"""The run-off width outside the lines before geometry arrives, m (the league's usual)."""

_COUNTERS = (
    "vision_frames",
    "tracker_frames",
    "stale",
    "restarts",
    "forgotten",
    "duplicates",
    "unnamed",
    "low_confidence",
    "invalid",
    "balls_ignored",
    "clipped",
    "dropped",
    "geometry",
    "geometry_refused",
    "referee_commands",
    "scene_refused",
)

#: The world model's numeric settings that must be finite and ``>= 0``, by name.
_NUMBERS = (
    "margin",
    "stale_after",
    "ball_jump",
    "min_confidence",
    "jump_confidence",
    "ball_merge",
    "ball_memory",
    "restart_frames",
    "restart_seconds",
    "kick_moved",
)


def _check_settings(team: object, side: object, hold_frames: object, numbers: dict[str, object]) -> None:
    """Refuse a bad colour, side, ``hold_frames`` or numeric setting, naming it (``ValueError``)."""
    if team not in ("yellow", "blue"):
        raise ValueError(f"team: {team!r} is not 'yellow' or 'blue'")
    if side not in ("auto", "positive", "negative"):
        raise ValueError(f"side: {side!r} is not 'auto', 'positive' or 'negative'")
    if isinstance(hold_frames, bool) or not isinstance(hold_frames, int) or hold_frames < 1:
        raise ValueError(f"hold_frames: {hold_frames!r} must be an integer >= 1")
    for name in _NUMBERS:
        value = numbers[name]
        if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
            raise ValueError(f"{name}: {value!r} must be a finite number >= 0")


class WorldModel:
    """The world of a running game from camera or tracker frames, geometry and the referee.

    Feed it with :meth:`on_vision` (or :meth:`on_tracker`), :meth:`on_geometry` and
    :meth:`on_referee`; ask :meth:`snapshot` for the world in our frame. See the
    module docstring for every rule.

    Args:
        team: Our colour.
        side: The half we defend: ``"positive"`` (our goal on ``+x``: we attack ``-x``),
            ``"negative"`` (we attack ``+x``) or ``"auto"`` (from the referee).
        attack_positive_default: With ``side="auto"``, whether we attack ``+x`` until the
            referee says which half is ours.
        preset: The field preset used until geometry arrives.
        margin: Possession range beyond touching (robot radius + ball radius), m.
        hold_frames: Frames of hysteresis for possession, ``>= 1``.
        stale_after: A camera silent this long (receive time) is forgotten, s.
        ball_jump: A ball farther than this from the last one is a jump, m.
        min_confidence: Robots and balls less confident than this are left out.
        jump_confidence: How much more confident a jump must be than the best near candidate.
        ball_merge: Ball candidates this close to the chosen one are the same ball, m.
        ball_memory: How long the last ball is remembered for the jump rule, s.
        restart_frames: A camera's ``frame_number`` going back by more is a restart.
        restart_seconds: A camera's ``t_capture`` going back by more is a restart, s.
        kick_moved: How far the ball must move to be in play after their restart, m.
        allow_without_referee: Whether a pass is allowed before any referee packet.

    Raises:
        ValueError: Naming the argument, for a bad colour, side or parameter.
        ScenarioError: For an unknown preset.

    Example:
        >>> wm = WorldModel(team="blue", side="positive")
        >>> wm.attack_positive, wm.snapshot().reason
        (False, 'no frame yet')
    """

    def __init__(
        self,
        *,
        team: Color,
        side: Literal["auto", "positive", "negative"] = "auto",
        attack_positive_default: bool = True,
        preset: str = DEFAULT_PRESET,
        margin: float = 0.05,
        hold_frames: int = 3,
        stale_after: float = 0.25,
        ball_jump: float = 1.0,
        min_confidence: float = 0.1,
        jump_confidence: float = 0.2,
        ball_merge: float = 0.1,
        ball_memory: float = 1.0,
        restart_frames: int = 100,
        restart_seconds: float = 1.0,
        kick_moved: float = 0.05,
        allow_without_referee: bool = True,
    ) -> None:
        given: tuple[float, ...] = (margin, stale_after, ball_jump, min_confidence, jump_confidence)
        given += (ball_merge, ball_memory, restart_frames, restart_seconds, kick_moved)
        _check_settings(team, side, hold_frames, dict(zip(_NUMBERS, given, strict=True)))
        self.team: Color = team
        self.them: Color = "blue" if team == "yellow" else "yellow"
        self.side = side
        self.attack_positive_default = bool(attack_positive_default)
        self._preset = get_preset(preset, "preset")
        self.margin = float(margin)
        self.hold_frames = hold_frames
        self.stale_after = float(stale_after)
        self.ball_jump = float(ball_jump)
        self.min_confidence = float(min_confidence)
        self.jump_confidence = float(jump_confidence)
        self.ball_merge = float(ball_merge)
        self.ball_memory = float(ball_memory)
        self.restart_frames = int(restart_frames)
        self.restart_seconds = float(restart_seconds)
        self.counters: dict[str, int] = dict.fromkeys(_COUNTERS, 0)
        """What happened so far, by kind (see the module docstring)."""
        # geometry
        self.field: Field = self._preset.field
        self.preset: str | None = self._preset.name
        self.boundary = DEFAULT_BOUNDARY
        self.robot_radius = ROBOT_RADIUS
        self.ball_radius = BALL_RADIUS
        self.physics: RealisticPhysics | None = None
        self.geometry_error = ""
        # inputs
        self._cameras = Cameras(
            self.counters,
            stale_after=self.stale_after,
            restart_frames=self.restart_frames,
            restart_seconds=self.restart_seconds,
            min_confidence=self.min_confidence,
        )
        self._tracker: TrackedFrame | None = None
        self._tracker_sets: tuple[RobotSet, RobotSet] = (EMPTY_SET, EMPTY_SET)
        self._mode: Literal["vision", "tracker"] | None = None
        self._latest: tuple[float, int, str] = (0.0, 0, "")
        self._seq = 0
        # state over frames
        self._last_ball: FloatArray | None = None  # league coordinates
        self._last_ball_t = -math.inf
        self._possession = Possession(hold_frames)
        self._possession_seq = -1
        self._referee = RefereeGate(kick_moved, allow_without_referee)
        self._cache: LiveFrame | None = None

    @property
    def kick_moved(self) -> float:
        """How far the ball must move to be in play after their restart, m."""
        return self._referee.kick_moved

    @property
    def allow_without_referee(self) -> bool:
        """Whether a pass is allowed before any referee packet."""
        return self._referee.allow_without_referee

    # -- inputs ------------------------------------------------------------------------

    @property
    def attack_positive(self) -> bool:
        """Whether we attack ``+x`` in league coordinates (see the side table)."""
        if self.side == "negative":
            return True
        if self.side == "positive":
            return False
        bop = self._referee.blue_on_positive
        if bop is None:
            return self.attack_positive_default
        ours_on_positive = bop if self.team == "blue" else not bop
        return not ours_on_positive

    def on_vision(self, frame: VisionFrame, t_recv: float) -> bool:
        """Take one camera's frame received at ``t_recv`` (s); ``False`` when it was dropped as stale.

        Example:
            >>> from fuzzypass.world.sources.ssl_frames import RobotDetections, VisionFrame
            >>> wm = WorldModel(team="yellow")
            >>> e = RobotDetections.empty()
            >>> [wm.on_vision(VisionFrame(0, n, t, t, np.zeros((0, 2)), np.zeros(0), e, e), 0.0)
            ...  for n, t in ((10, 1.0), (9, 0.9), (500, 2.0), (3, 0.1))]
            [True, False, True, True]
            >>> wm.counters["stale"], wm.counters["restarts"]
            (1, 1)
        """
        c = self.counters
        c["vision_frames"] += 1
        c["duplicates"] += int(frame.duplicates)
        c["unnamed"] += int(frame.unnamed)
        lim = np.array([self.field.half_length, self.field.half_width]) + self.boundary
        if not self._cameras.take(frame, t_recv, lim):
            return False
        self._mode = "vision"
        self._latest = (float(frame.t_capture), int(frame.frame_number), f"vision:{frame.camera_id}")
        self._seq += 1
        self._cache = None
        return True

    def on_tracker(self, frame: TrackedFrame, t_recv: float) -> bool:
        """Take one tracker frame received at ``t_recv`` (s); ``False`` when it was dropped as stale.

        Example:
            >>> from fuzzypass.world.sources.ssl_frames import RobotDetections, TrackedFrame
            >>> wm = WorldModel(team="yellow", side="positive")
            >>> y = RobotDetections.of([0, 1], [[1.0, 1.0], [3.0, 0.0]])
            >>> wm.on_tracker(TrackedFrame(5, 1.0, np.array([1.05, 1.0]), None, y,
            ...                            RobotDetections.empty()), 1.0)
            True
            >>> f = wm.snapshot()
            >>> f.source, f.ball_xy.tolist(), f.team.xy.tolist()
            ('tracker', [-1.05, -1.0], [[-1.0, -1.0], [-3.0, -0.0]])
            >>> f.reason
            'nobody has the ball yet (yellow 0 near it for 1 of 3 frames)'
        """
        c = self.counters
        c["tracker_frames"] += 1
        self._cameras.forget(t_recv)
        last = self._tracker
        if last is not None:
            if (
                (frame.uuid and last.uuid and frame.uuid != last.uuid)
                or last.frame_number - frame.frame_number > self.restart_frames
                or last.timestamp - frame.timestamp > self.restart_seconds
            ):
                c["restarts"] += 1
            elif frame.frame_number <= last.frame_number or frame.timestamp < last.timestamp:
                c["stale"] += 1
                return False
        sets = []
        for d in (frame.yellow, frame.blue):
            ok = valid_detections(d.ids, d.xy)
            c["invalid"] += int(ok.shape[0] - np.count_nonzero(ok))
            sets.append(merge_sets([RobotSet(d.ids[ok], d.xy[ok], d.orientation[ok], d.confidence[ok])]))
        self._tracker_sets = (sets[0], sets[1])
        self._tracker = frame
        self._mode = "tracker"
        self._latest = (float(frame.timestamp), int(frame.frame_number), "tracker")
        self._seq += 1
        self._cache = None
        return True

    def on_geometry(self, g: FieldGeometry) -> None:
        """Take the field's geometry; sizes fuzzypass refuses keep the previous geometry (counted).

        Example:
            >>> from fuzzypass.world.sources.ssl_frames import FieldGeometry
            >>> wm = WorldModel(team="yellow")
            >>> wm.on_geometry(FieldGeometry(12.0, 9.0, 1.8, 0.3))
            >>> wm.on_geometry(FieldGeometry(12.0, 9.0, 10.0, 0.3))
            >>> wm.field, wm.preset, wm.counters["geometry_refused"]
            (Field(length=12.0, width=9.0, goal_width=1.8, defense_width=0.0, defense_depth=0.0), None, 1)
            >>> wm.geometry_error
            'goal_width: 10.0 is wider than the field (9.0)'
        """
        try:
            fld = g.to_field(self.field)
            boundary = float(g.boundary_width)
            if not (math.isfinite(boundary) and 0.0 <= boundary <= MAX_MAGNITUDE):
                raise ScenarioError("boundary_width", f"{boundary} must be a finite number >= 0")
            robot_radius = ROBOT_RADIUS if g.robot_radius is None else float(g.robot_radius)
            ball_radius = BALL_RADIUS if g.ball_radius is None else float(g.ball_radius)
            ball = BallModel() if g.ball_model is None else g.ball_model
            physics = RealisticPhysics(ball=ball, robot_radius=robot_radius, ball_radius=ball_radius)
        except (ScenarioError, TypeError, ValueError) as e:
            self.counters["geometry_refused"] += 1
            self.geometry_error = str(e)
            return
        self.counters["geometry"] += 1
        self.field, self.preset, self.boundary = fld, None, boundary
        self.robot_radius, self.ball_radius = physics.robot_radius, physics.ball_radius
        self.physics = physics if g.ball_model is not None else None
        self._cache = None

    def on_referee(self, state: RefereeState) -> None:
        """Take the referee's state (repeated packets of the same command change nothing).

        Example:
            >>> from fuzzypass.world.sources.ssl_frames import RefereeState
            >>> wm = WorldModel(team="yellow")
            >>> wm.on_referee(RefereeState(0.0, 1, 1, 1, blue_on_positive=False))
            >>> wm.attack_positive, wm.snapshot().command
            (False, 'STOP')
        """
        new, changed = self._referee.take(state)
        if new:
            self.counters["referee_commands"] += 1
        if changed:
            self._cache = None

    # -- the world ---------------------------------------------------------------------

    def snapshot(self) -> LiveFrame:
        """The current world in our frame (we attack ``+x``), and the scene when a pass may be planned.

        Repeated calls without new input return the same frame; possession and the ball's
        memory advance once per new camera or tracker frame.
        """
        if self._cache is not None:
            return self._cache
        frame = self._compute()
        self._cache = frame
        return frame

    def _compute(self) -> LiveFrame:
        """The world now (see :meth:`snapshot`): one frame of possession when new data came."""
        timestamp, number, source = self._latest
        command = self._referee.command_name
        if self._mode is None:
            return LiveFrame(
                timestamp, number, source, None, "no frame yet", None, None, 0, 0, self.physics,
                attack_positive=self.attack_positive, command=command, field=self.field,
            )  # fmt: skip
        new_frame = self._possession_seq != self._seq
        yellow, blue, ball = self._inputs()
        if new_frame and ball is not None:
            self._last_ball, self._last_ball_t = ball, self._cameras.now
        gate_ball = ball  # the referee's "ball moved" is measured in league coordinates
        ours, theirs = (yellow, blue) if self.team == "yellow" else (blue, yellow)
        attack_positive = self.attack_positive
        if not attack_positive:
            ours, theirs = turned(ours), turned(theirs)
            ball = None if ball is None else -ball
        ours, theirs, clipped, dropped = on_the_field(ours, theirs, self.field, self.boundary)
        if new_frame:
            self.counters["clipped"] += clipped
            self.counters["dropped"] += dropped
        possessor, opponent = self._who_has_the_ball(ours, theirs, ball, new_frame)
        reason = self._reason(gate_ball, ours, ball, possessor, opponent)
        scene: Scenario | None = None
        if not reason and possessor is not None:
            preset = self.preset
            if preset is not None and max(ours.ids.shape[0], theirs.ids.shape[0]) > self._preset.max_players:
                preset = None
            try:
                scene = planning_scene(ours, theirs, possessor, self.field, preset, self.robot_radius)
            except ScenarioError as e:
                self.counters["scene_refused"] += int(new_frame)
                reason = f"scene refused: {e}"
        return LiveFrame(
            timestamp=timestamp,
            frame_number=number,
            source=source,
            scene=scene,
            reason=reason,
            possessor=possessor,
            ball_xy=None if ball is None else np.array(ball, dtype=np.float64),
            clipped=clipped,
            dropped=dropped,
            physics=self.physics,
            team=frozen_detections(
                RobotSet(ours.ids.copy(), ours.xy.copy(), ours.ori.copy(), ours.conf.copy())
            ),
            opponents=frozen_detections(
                RobotSet(theirs.ids.copy(), theirs.xy.copy(), theirs.ori.copy(), theirs.conf.copy())
            ),
            attack_positive=attack_positive,
            command=command,
            field=self.field,
        )

    def _inputs(self) -> tuple[RobotSet, RobotSet, FloatArray | None]:
        """Yellow, blue and the ball in league coordinates, from the cameras or the tracker."""
        if self._mode == "vision":
            yellow, blue, bxy, bconf = self._cameras.merged()
            last = self._last_ball if self._cameras.now - self._last_ball_t <= self.ball_memory else None
            ball = pick_ball(
                bxy,
                bconf,
                last,
                jump=self.ball_jump,
                jump_confidence=self.jump_confidence,
                merge=self.ball_merge,
            )
            return yellow, blue, ball
        yellow, blue = self._tracker_sets
        tb = None if self._tracker is None else self._tracker.ball_xy
        if tb is not None:
            b = np.asarray(tb, dtype=np.float64).reshape(-1)
            if b.shape == (2,) and np.isfinite(b).all() and (np.abs(b) <= MAX_MAGNITUDE).all():
                return yellow, blue, b
        return yellow, blue, None

    def _who_has_the_ball(
        self, ours: RobotSet, theirs: RobotSet, ball: FloatArray | None, new_frame: bool
    ) -> tuple[int | None, int | None]:
        """``(our possessor, the opponent with the ball)``, each ``None`` when nobody.

        A new frame steps the possession hysteresis; a snapshot of the same frame does not.
        """
        reach = self.robot_radius + self.ball_radius + self.margin
        held = self._possession
        candidate, held_in_range, opponent = nearest_to_ball(ours, theirs, ball, reach, held.possessor)
        if new_frame:
            held.step(candidate, held_in_range)
            self._possession_seq = self._seq
        possessor = held.possessor
        if possessor is not None and not bool(np.any(ours.ids == possessor)):
            possessor = None
        if opponent is not None:
            possessor = None
        return possessor, opponent

    def _reason(
        self,
        gate_ball: FloatArray | None,
        ours: RobotSet,
        ball: FloatArray | None,
        possessor: int | None,
        opponent: int | None,
    ) -> str:
        """Why no pass may be planned (the first reason of the module docstring), ``""`` when one may."""
        allowed, why = self._referee.allows(gate_ball, self.team, self.them)
        if not allowed:
            return why
        if ours.ids.shape[0] == 0:
            return "no robots of ours"
        if ball is None:
            return "no ball"
        if opponent is not None:
            return f"opponent has the ball ({self.them} {opponent})"
        if possessor is not None:
            return ""
        challenger = self._possession.challenger
        if challenger is None:
            return "nobody has the ball"
        return (
            f"nobody has the ball yet ({self.team} {challenger} near it for "
            f"{self._possession.challenger_frames} of {self.hold_frames} frames)"
        )
