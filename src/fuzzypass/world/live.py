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

**Referee.** Which commands allow a pass (``ours``: a command of our colour):

=====================================================  =======================================
command                                                pass
=====================================================  =======================================
none seen yet                                          allowed (``allow_without_referee``)
``NORMAL_START``, ``FORCE_START``                      allowed (game running)
``NORMAL_START`` after their ``PREPARE_KICKOFF``       not until the ball moved > 0.05 m
``NORMAL_START`` after a ``PREPARE_PENALTY_*``         no (a penalty is a shot, not a pass)
our ``DIRECT_FREE`` / ``INDIRECT_FREE``                allowed
their ``DIRECT_FREE`` / ``INDIRECT_FREE``              not until the ball moved > 0.05 m
our ``PREPARE_KICKOFF``                                allowed (the kick-off pass)
their ``PREPARE_KICKOFF``                              no
``HALT``, ``STOP``, ``TIMEOUT_*``, ``GOAL_*``          no
``BALL_PLACEMENT_*``, ``PREPARE_PENALTY_*``, unknown   no
=====================================================  =======================================

"The ball moved" is measured from the first ball seen after the command
arrived; once it moved, the game runs until the next command. A new command is
a change of ``command`` or ``command_counter``.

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

import dataclasses
import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.physics import BallModel, RealisticPhysics
from fuzzypass.util import FloatArray, IntArray
from fuzzypass.validation import MAX_ID, MAX_MAGNITUDE, ScenarioError
from fuzzypass.world.fields import BALL_RADIUS, DEFAULT_PRESET, ROBOT_RADIUS, Field, get_preset
from fuzzypass.world.scenario import Scenario
from fuzzypass.world.sources.ssl_frames import (
    COMMAND_NAMES,
    Color,
    FieldGeometry,
    RefereeState,
    RobotDetections,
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


def _wrap(angle: FloatArray) -> FloatArray:
    """Angles into ``[-pi, pi)``."""
    out: FloatArray = np.mod(angle + math.pi, 2.0 * math.pi) - math.pi
    return out


def turn_half(xy: ArrayLike, orientation: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The 180 degree turn of the field: ``(x, y) -> (-x, -y)``, orientation ``+ pi``.

    Args:
        xy: Positions, ``(..., 2)``.
        orientation: Headings, rad, any shape (NaN stays NaN).

    Returns:
        The turned positions (same shape) and headings wrapped into ``[-pi, pi)``.

    Example:
        >>> xy, o = turn_half([[1.0, 2.0]], [0.5])
        >>> xy.tolist(), round(float(o[0]), 4)
        ([[-1.0, -2.0]], -2.6416)
    """
    return -np.asarray(xy, dtype=np.float64), _wrap(np.asarray(orientation, dtype=np.float64) + math.pi)


class _Set(NamedTuple):
    """Robots of one colour: ids ``(k,)``, xy ``(k, 2)``, orientation ``(k,)``, confidence ``(k,)``."""

    ids: IntArray
    xy: FloatArray
    ori: FloatArray
    conf: FloatArray


_EMPTY = _Set(np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros(0), np.zeros(0))


def _valid(ids: IntArray, xy: FloatArray) -> np.ndarray:
    """Detections with an id in range and a finite, not huge position, ``(k,)`` booleans."""
    inside = np.isfinite(xy).all(axis=1) & (np.abs(xy) <= MAX_MAGNITUDE).all(axis=1)
    ok: np.ndarray = inside & (ids >= 0) & (ids <= MAX_ID)
    return ok


def _merge(parts: list[_Set]) -> _Set:
    """Detections of one colour over cameras merged by id (weighted by confidence), sorted by id."""
    parts = [p for p in parts if p.ids.size]
    if not parts:
        return _EMPTY
    if len(parts) == 1:
        p = parts[0]
        ids, xy, ori, conf = p.ids, p.xy, p.ori, p.conf
    else:
        ids = np.concatenate([p.ids for p in parts])
        xy = np.concatenate([p.xy for p in parts])
        ori = np.concatenate([p.ori for p in parts])
        conf = np.concatenate([p.conf for p in parts])
    uniq, inv = np.unique(ids, return_inverse=True)
    n = uniq.shape[0]
    if n == ids.shape[0]:  # no duplicates: the detections as they are, in id order
        order = np.argsort(ids, kind="stable")
        return _Set(ids[order], xy[order], ori[order], conf[order])
    w = np.maximum(conf, 1e-12)
    total = np.bincount(inv, w, n)
    sums: FloatArray = np.stack([np.bincount(inv, w * xy[:, 0], n), np.bincount(inv, w * xy[:, 1], n)], 1)
    mean: FloatArray = sums / total[:, None]
    has = ~np.isnan(ori)
    wo = np.where(has, w, 0.0)
    o = np.where(has, ori, 0.0)
    s = np.bincount(inv, wo * np.sin(o), n)
    c = np.bincount(inv, wo * np.cos(o), n)
    angle = np.where(np.bincount(inv, wo, n) > 0, np.arctan2(s, c), np.nan)
    best = np.zeros(n)
    np.maximum.at(best, inv, conf)
    return _Set(uniq.astype(np.int64), mean, angle, best)


def _clean(d: RobotDetections, min_confidence: float) -> tuple[_Set, int, int]:
    """The usable detections of one frame, and how many were too unsure and how many invalid."""
    ok = _valid(d.ids, d.xy) & ~np.isnan(d.confidence)
    sure = d.confidence >= min_confidence
    keep = ok & sure
    low = int(np.count_nonzero(ok & ~sure))
    bad = int(ok.shape[0] - np.count_nonzero(ok))
    if keep.all():
        return _Set(d.ids, d.xy, d.orientation, d.confidence), low, bad
    return _Set(d.ids[keep], d.xy[keep], d.orientation[keep], d.confidence[keep]), low, bad


def _frozen_detections(s: _Set) -> RobotDetections:
    for a in s:
        a.flags.writeable = False
    return RobotDetections(ids=s.ids, xy=s.xy, orientation=s.ori, confidence=s.conf)


@dataclass
class _Camera:
    frame_number: int
    t_capture: float
    t_recv: float
    yellow: _Set
    blue: _Set
    balls_xy: FloatArray
    balls_conf: FloatArray


@dataclass(frozen=True, eq=False)
class LiveFrame:
    """The world at one moment, in our frame of reference (we attack ``+x``).

    Attributes:
        timestamp: The newest frame's time (vision: ``t_capture``; tracker: its timestamp), s.
        frame_number: The newest frame's number.
        source: ``"vision:<camera>"`` or ``"tracker"`` (``""`` before any frame).
        scene: The scene to plan in, or ``None`` (then ``reason`` says why).
        reason: ``""`` when ``scene`` is given, else why not (see the module docstring).
        possessor: Our robot holding the ball, or ``None``.
        ball_xy: The ball, ``(2,)`` m, or ``None``.
        clipped: Robots between the field lines and the boundary, clipped onto the lines for planning.
        dropped: Robots beyond the boundary, left out.
        physics: ``RealisticPhysics`` with the geometry's ball model, or ``None`` without one.
        team: Our robots (merged, unclipped, without the dropped ones), sorted by id.
        opponents: The opponents, likewise.
        attack_positive: Whether we attack ``+x`` in league coordinates (``False``: the world was turned).
        command: The referee's current command name, ``None`` before any referee packet.
        field: The field the scene uses.
    """

    timestamp: float
    frame_number: int
    source: str
    scene: Scenario | None
    reason: str
    possessor: int | None
    ball_xy: FloatArray | None
    clipped: int
    dropped: int
    physics: RealisticPhysics | None
    team: RobotDetections = dataclasses.field(default_factory=RobotDetections.empty)
    opponents: RobotDetections = dataclasses.field(default_factory=RobotDetections.empty)
    attack_positive: bool = True
    command: str | None = None
    field: Field | None = None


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
        if team not in ("yellow", "blue"):
            raise ValueError(f"team: {team!r} is not 'yellow' or 'blue'")
        if side not in ("auto", "positive", "negative"):
            raise ValueError(f"side: {side!r} is not 'auto', 'positive' or 'negative'")
        if isinstance(hold_frames, bool) or not isinstance(hold_frames, int) or hold_frames < 1:
            raise ValueError(f"hold_frames: {hold_frames!r} must be an integer >= 1")
        for name, value in (
            ("margin", margin),
            ("stale_after", stale_after),
            ("ball_jump", ball_jump),
            ("min_confidence", min_confidence),
            ("jump_confidence", jump_confidence),
            ("ball_merge", ball_merge),
            ("ball_memory", ball_memory),
            ("restart_frames", restart_frames),
            ("restart_seconds", restart_seconds),
            ("kick_moved", kick_moved),
        ):
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{name}: {value!r} must be a finite number >= 0")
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
        self.kick_moved = float(kick_moved)
        self.allow_without_referee = bool(allow_without_referee)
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
        self._cameras: dict[int, _Camera] = {}
        self._tracker: TrackedFrame | None = None
        self._tracker_sets: tuple[_Set, _Set] = (_EMPTY, _EMPTY)
        self._mode: Literal["vision", "tracker"] | None = None
        self._latest: tuple[float, int, str] = (0.0, 0, "")
        self._now = -math.inf
        self._seq = 0
        # state over frames
        self._last_ball: FloatArray | None = None  # league coordinates
        self._last_ball_t = -math.inf
        self._possessor: int | None = None
        self._out = 0
        self._challenger: int | None = None
        self._challenger_n = 0
        self._possession_seq = -1
        self._referee: RefereeState | None = None
        self._blue_on_positive: bool | None = None  # the last the referee said
        self._command_key: tuple[int, int] | None = None
        self._previous_command: str | None = None
        self._restart_ball: FloatArray | None = None
        self._in_play = False
        self._cache: LiveFrame | None = None

    # -- inputs ------------------------------------------------------------------------

    @property
    def attack_positive(self) -> bool:
        """Whether we attack ``+x`` in league coordinates (see the side table)."""
        if self.side == "negative":
            return True
        if self.side == "positive":
            return False
        bop = self._blue_on_positive
        if bop is None:
            return self.attack_positive_default
        ours_on_positive = bop if self.team == "blue" else not bop
        return not ours_on_positive

    def _forget(self, t_recv: float) -> None:
        if math.isfinite(t_recv):
            self._now = max(self._now, t_recv)
        old = [k for k, cam in self._cameras.items() if self._now - cam.t_recv > self.stale_after]
        for k in old:
            del self._cameras[k]
        self.counters["forgotten"] += len(old)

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
        self._forget(t_recv)
        cam = self._cameras.get(frame.camera_id)
        if cam is not None:
            if (
                cam.frame_number - frame.frame_number > self.restart_frames
                or cam.t_capture - frame.t_capture > self.restart_seconds
            ):
                c["restarts"] += 1
            elif frame.frame_number <= cam.frame_number or frame.t_capture < cam.t_capture:
                c["stale"] += 1
                return False
        yellow, low_y, bad_y = _clean(frame.yellow, self.min_confidence)
        blue, low_b, bad_b = _clean(frame.blue, self.min_confidence)
        c["low_confidence"] += low_y + low_b
        c["invalid"] += bad_y + bad_b
        bxy = np.asarray(frame.balls_xy, dtype=np.float64).reshape(-1, 2)
        bconf = np.asarray(frame.balls_confidence, dtype=np.float64).reshape(-1)
        if bconf.shape[0] != bxy.shape[0]:
            c["invalid"] += bxy.shape[0]
            bxy, bconf = bxy[:0], bconf[:0]
        lim = np.array([self.field.half_length, self.field.half_width]) + self.boundary
        keep = np.isfinite(bxy).all(axis=1) & (np.abs(bxy) <= lim).all(axis=1)
        keep &= bconf >= self.min_confidence
        if not keep.all():
            c["balls_ignored"] += int(keep.shape[0] - np.count_nonzero(keep))
            bxy, bconf = bxy[keep], bconf[keep]
        self._cameras[frame.camera_id] = _Camera(
            frame.frame_number, frame.t_capture, t_recv, yellow, blue, bxy, bconf
        )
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
        self._forget(t_recv)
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
            ok = _valid(d.ids, d.xy)
            c["invalid"] += int(ok.shape[0] - np.count_nonzero(ok))
            sets.append(_merge([_Set(d.ids[ok], d.xy[ok], d.orientation[ok], d.confidence[ok])]))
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
            (Field(length=12.0, width=9.0, goal_width=1.8), None, 1)
            >>> wm.geometry_error
            'goal_width: 10.0 is wider than the field (9.0)'
        """
        try:
            fld = Field(g.length, g.width, g.goal_width)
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
        key = (int(state.command), int(state.command_counter))
        old = self._referee
        if key != self._command_key:
            if self._command_key is not None and old is not None:
                self._previous_command = old.command_name
            self._command_key = key
            self._restart_ball = None
            self._in_play = False
            self.counters["referee_commands"] += 1
            self._cache = None
        if state.blue_on_positive is not None and state.blue_on_positive != self._blue_on_positive:
            self._blue_on_positive = bool(state.blue_on_positive)
            self._cache = None
        self._referee = state

    # -- the world ---------------------------------------------------------------------

    def _pick_ball(self, xy: FloatArray, conf: FloatArray) -> FloatArray | None:
        """The ball among the candidates (league coordinates), by the module's rule."""
        if xy.shape[0] == 0:
            return None
        last = self._last_ball if self._now - self._last_ball_t <= self.ball_memory else None
        if last is None:
            i = int(np.argmax(conf))
        else:
            d = np.hypot(xy[:, 0] - last[0], xy[:, 1] - last[1])
            near = d <= self.ball_jump
            if near.any():
                key = np.where(near, conf, -np.inf)
                best = np.flatnonzero(key == key.max())
                i = int(best[np.argmin(d[best])])
                if not near.all():
                    far = np.where(near, -np.inf, conf)
                    j = int(np.argmax(far))
                    if conf[j] >= conf[i] + self.jump_confidence:
                        i = j
            else:
                i = int(np.argmax(conf))
        same = np.hypot(xy[:, 0] - xy[i, 0], xy[:, 1] - xy[i, 1]) <= self.ball_merge
        w = np.maximum(conf[same], 1e-12)
        ball: FloatArray = (w @ xy[same]) / w.sum()
        return ball

    def _gate(self, ball: FloatArray | None) -> tuple[bool, str]:
        """Whether the referee lets us pass, and the reason when not (``ball`` in league coordinates)."""
        ref = self._referee
        if ref is None:
            return self.allow_without_referee, "" if self.allow_without_referee else "referee: none seen yet"
        name = COMMAND_NAMES.get(ref.command, f"UNKNOWN_{ref.command}")
        ours = self.team.upper()
        theirs = self.them.upper()
        wait = ""
        if name == "FORCE_START":
            return True, ""
        if name == "NORMAL_START":
            prev = self._previous_command or ""
            if prev.startswith("PREPARE_PENALTY_"):
                return False, f"referee: NORMAL_START after {prev} (penalty)"
            if prev != f"PREPARE_KICKOFF_{theirs}":
                return True, ""
            wait = f"referee: NORMAL_START after {prev} (their kick-off, ball not in play yet)"
        elif name.startswith(("DIRECT_FREE_", "INDIRECT_FREE_", "PREPARE_KICKOFF_")):
            if name.endswith("_" + ours):
                return True, ""
            if name.startswith("PREPARE_KICKOFF_"):
                return False, f"referee: {name} (theirs)"
            wait = f"referee: {name} (theirs)"
        else:
            return False, f"referee: {name}"
        # their restart: not ours until the ball moved
        if not self._in_play and ball is not None:
            if self._restart_ball is None:
                self._restart_ball = ball
            elif math.hypot(*(ball - self._restart_ball)) > self.kick_moved:
                self._in_play = True
        return (True, "") if self._in_play else (False, wait)

    def _possession(self, candidate: int | None, held_in_range: bool) -> None:
        """One frame of the possession hysteresis."""
        hold = self.hold_frames
        if candidate is not None and candidate != self._possessor:
            if candidate == self._challenger:
                self._challenger_n += 1
            else:
                self._challenger, self._challenger_n = candidate, 1
            if self._challenger_n >= hold:
                self._possessor, self._out = candidate, 0
                self._challenger, self._challenger_n = None, 0
                return
        else:
            self._challenger, self._challenger_n = None, 0
        if self._possessor is not None:
            self._out = 0 if held_in_range else self._out + 1
            if self._out >= hold:
                self._possessor, self._out = None, 0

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
        timestamp, number, source = self._latest
        gate_ball: FloatArray | None
        if self._mode is None:
            return LiveFrame(
                timestamp, number, source, None, "no frame yet", None, None, 0, 0, self.physics,
                attack_positive=self.attack_positive, command=self._command_name(), field=self.field,
            )  # fmt: skip
        new_frame = self._possession_seq != self._seq
        if self._mode == "vision":
            self._forget(self._now)
            cams = list(self._cameras.values())
            yellow = _merge([c.yellow for c in cams])
            blue = _merge([c.blue for c in cams])
            bxy = np.concatenate([c.balls_xy for c in cams]) if cams else np.zeros((0, 2))
            bconf = np.concatenate([c.balls_conf for c in cams]) if cams else np.zeros(0)
            ball = self._pick_ball(bxy, bconf)
        else:
            yellow, blue = self._tracker_sets
            tb = None if self._tracker is None else self._tracker.ball_xy
            ball = None
            if tb is not None:
                b = np.asarray(tb, dtype=np.float64).reshape(-1)
                if b.shape == (2,) and np.isfinite(b).all() and (np.abs(b) <= MAX_MAGNITUDE).all():
                    ball = b
        if new_frame and ball is not None:
            self._last_ball, self._last_ball_t = ball, self._now
        gate_ball = ball
        ours, theirs = (yellow, blue) if self.team == "yellow" else (blue, yellow)
        attack_positive = self.attack_positive
        if not attack_positive:
            oxy, oori = turn_half(ours.xy, ours.ori)
            txy, tori = turn_half(theirs.xy, theirs.ori)
            ours = _Set(ours.ids, oxy, oori, ours.conf)
            theirs = _Set(theirs.ids, txy, tori, theirs.conf)
            ball = None if ball is None else -ball

        # on the field, clipped onto it, or beyond the boundary
        half = np.array([self.field.half_length, self.field.half_width])
        outer = half + self.boundary
        n_ours = ours.ids.shape[0]
        xy_all = np.concatenate([ours.xy, theirs.xy])
        a = np.abs(xy_all)
        beyond = (a > outer).any(axis=1)
        off = (a > half).any(axis=1) & ~beyond
        clipped, dropped = int(np.count_nonzero(off)), int(np.count_nonzero(beyond))
        if dropped:
            k_o, k_t = ~beyond[:n_ours], ~beyond[n_ours:]
            ours = _Set(ours.ids[k_o], ours.xy[k_o], ours.ori[k_o], ours.conf[k_o])
            theirs = _Set(theirs.ids[k_t], theirs.xy[k_t], theirs.ori[k_t], theirs.conf[k_t])
        if new_frame:
            self.counters["clipped"] += clipped
            self.counters["dropped"] += dropped

        # possession
        reach = self.robot_radius + self.ball_radius + self.margin
        candidate: int | None = None
        held_in_range = False
        opponent: int | None = None
        if ball is not None and ours.ids.shape[0] + theirs.ids.shape[0]:
            d_us = np.hypot(ours.xy[:, 0] - ball[0], ours.xy[:, 1] - ball[1])
            d_them = np.hypot(theirs.xy[:, 0] - ball[0], theirs.xy[:, 1] - ball[1])
            near_us = float(d_us.min()) if d_us.size else math.inf
            near_them = float(d_them.min()) if d_them.size else math.inf
            if near_them <= reach and near_them < near_us:
                opponent = int(theirs.ids[int(np.argmin(d_them))])
            elif near_us <= reach:
                candidate = int(ours.ids[int(np.argmin(d_us))])
            if self._possessor is not None:
                held = d_us[ours.ids == self._possessor]
                held_in_range = bool(held.size and held[0] <= reach)
        if new_frame:
            self._possession(candidate, held_in_range)
            self._possession_seq = self._seq
        possessor = self._possessor
        if possessor is not None and not bool(np.any(ours.ids == possessor)):
            possessor = None
        if opponent is not None:
            possessor = None

        allowed, why = self._gate(gate_ball)
        if not allowed:
            reason = why
        elif ours.ids.shape[0] == 0:
            reason = "no robots of ours"
        elif ball is None:
            reason = "no ball"
        elif opponent is not None:
            reason = f"opponent has the ball ({self.them} {opponent})"
        elif possessor is None:
            if self._challenger is not None:
                reason = (
                    f"nobody has the ball yet ({self.team} {self._challenger} near it for "
                    f"{self._challenger_n} of {self.hold_frames} frames)"
                )
            else:
                reason = "nobody has the ball"
        else:
            reason = ""
        scene: Scenario | None = None
        if not reason and possessor is not None:
            lo, hi = -half, half
            preset = self.preset
            if preset is not None and max(ours.ids.shape[0], theirs.ids.shape[0]) > self._preset.max_players:
                preset = None
            try:
                scene = Scenario(
                    field=self.field,
                    team_ids=ours.ids,
                    team_xy=np.clip(ours.xy, lo, hi),
                    opponent_ids=theirs.ids,
                    opponent_xy=np.clip(theirs.xy, lo, hi),
                    possessor=possessor,
                    preset=preset,
                    robot_radius=self.robot_radius,
                )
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
            team=_frozen_detections(_Set(ours.ids.copy(), ours.xy.copy(), ours.ori.copy(), ours.conf.copy())),
            opponents=_frozen_detections(
                _Set(theirs.ids.copy(), theirs.xy.copy(), theirs.ori.copy(), theirs.conf.copy())
            ),
            attack_positive=attack_positive,
            command=self._command_name(),
            field=self.field,
        )

    def _command_name(self) -> str | None:
        ref = self._referee
        return None if ref is None else COMMAND_NAMES.get(ref.command, f"UNKNOWN_{ref.command}")
