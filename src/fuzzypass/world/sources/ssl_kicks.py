"""Synthetic logs with known physics: kicks, chips and robots at their limits, for measuring the physics.

:func:`write_physics_log` writes a league log (vision 2014 records and geometry
packets) of a small game played by a script whose physics are known exactly, so
that :mod:`fuzzypass.estimation` can be tested against the truth:

- **Kicks.** A robot drives to the ball lying still, waits, and kicks it at a
  speed drawn from ``speeds`` at a continuous time between two frames (towards a
  teammate, or into the open field). From then on the ball follows the
  :class:`~fuzzypass.physics.BallModel` ``ball`` exactly: it slides, rolls and
  stops, unless it comes within touch distance of a robot (it is trapped there
  and rests: that robot kicks next) or reaches the wall at the boundary (it
  stops there; a robot fetches it and dribbles it back onto the field slowly).
- **Chips** (``chips`` of them among the kicks): the ball hops: parabolas in
  the air with its ground projection at a constant speed, bounces that cut both
  speeds, then a roll. The cameras see a ball in the air projected from their
  own position (4 m above their tile's centre), so overlapping cameras disagree
  and the path does not fit the two-phase model.
- **Robots.** ``players`` a side (ids 0..players-1). They amble (slowly, to
  nearby points, with pauses); now and then one of each team runs at its
  team's limits (``ours`` or ``theirs``: accelerates at ``a_max`` to ``v_max``,
  cruises and brakes at ``a_max``) from rest to the farthest corner. After a kick by
  our team, the two opponents nearest the ball react ``delay_opponent`` s
  later (at that exact time, between frames) by running at their limits
  towards where the ball will be.
- **Vision.** ``cameras`` cameras tile the field with ``overlap`` m of overlap
  (:func:`~fuzzypass.world.sources.ssl_synthetic.camera_tiles`) and see every
  ball and robot in their area, with Gaussian noise (``noise`` on the ball,
  ``robot_noise`` on robots) and a share ``missing`` of ball detections
  dropped, each camera drawing its own. Geometry packets (every 3 s) carry
  ``geometry_ball`` as their two-phase ball model when one is given (it may
  differ from the truth: a prior to be corrected).
- **Odd data**, each at a time (s from the start) when asked for: ``teleport``
  (the referee puts the ball elsewhere at once), ``vanish`` (the robot of ours
  moving fastest then is not seen for a second), ``repeat`` (camera 0 repeats one frame's detections
  for a second under new frame numbers and capture times, each packet sent
  twice).

Everything is deterministic given ``seed`` (one numpy Generator); a minute of
log is written in a fraction of a second. Needs the ``ssl`` extra.

Example:
    >>> import os, tempfile
    >>> from fuzzypass.physics import BallModel, RobotModel
    >>> with tempfile.TemporaryDirectory() as d:
    ...     log = write_physics_log(os.path.join(d, "k.log"), ball=BallModel(-3.2, -0.3, 0.66),
    ...                             ours=RobotModel(2.5, 2.8), theirs=RobotModel(2.0, 2.4),
    ...                             delay_opponent=0.15, seed=1, kicks=3, chips=1)
    >>> len(log.kicks), sum(k.chip for k in log.kicks), log.params["ball.k_switch"]
    (4, 1, 0.66)
    >>> log.params["opponent.v_max"], log.frames > 0
    (2.4, True)
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from fuzzypass.physics import BallModel, RobotModel
from fuzzypass.physics.models import BALL_RADIUS, ROBOT_RADIUS
from fuzzypass.util import FloatArray, generator
from fuzzypass.world.fields import FIELD_PRESETS, Field
from fuzzypass.world.sources.ssl_frames import Color
from fuzzypass.world.sources.ssl_log import MSG_VISION_2014, LogWriter
from fuzzypass.world.sources.ssl_schema import WrapperPacket
from fuzzypass.world.sources.ssl_synthetic import camera_tiles, geometry_packet

__all__ = ["CAMERA_HEIGHT", "T0", "KickTruth", "PhysicsLog", "write_physics_log"]

T0 = 1_700_000_000.0
"""The log's first capture time, Unix s."""
CAMERA_HEIGHT = 4.0
"""How high the cameras hang above their tile's centre, m (a ball in the air is seen projected)."""

_TOUCH = ROBOT_RADIUS + BALL_RADIUS
_G = 9.81
_BOUNDARY = 0.3  # the run-off area, m (the wall stands there)
_ROBOT_HEIGHT = 0.15  # a ball higher than this passes over robots
_AMBLE_V, _AMBLE_A = (0.3, 0.8), (0.3, 0.6)  # ranges of each robot's ambling limits
_APPROACH_V, _APPROACH_A = 1.2, 1.2  # a kicker going to the ball (at most its team's limits)
_CARRY_V, _CARRY_A = 0.9, 0.8  # dribbling the ball back onto the field
_REACTORS = 2  # opponents that react to our kick
_EVENT_SECONDS = 1.0  # how long a vanished robot or a repeating camera lasts
_SEEN, _EDGE, _BALL_CONF = 0.95, 0.6, 0.9


@dataclasses.dataclass(frozen=True)
class KickTruth:
    """One kick of a synthetic log, as it was played.

    Attributes:
        t: When the ball left the robot, s (Unix, as the capture times).
        speed: The kick speed, m/s (a chip's: its ground speed).
        color: The kicker's colour.
        robot: The kicker's id.
        chip: Whether it was a chip (the ball in the air).
        xy: Where the ball lay, ``(2,)`` m.
    """

    t: float
    speed: float
    color: Color
    robot: int
    chip: bool
    xy: tuple[float, float]


@dataclasses.dataclass(frozen=True)
class PhysicsLog:
    """What :func:`write_physics_log` wrote, and the truth it was played with.

    Attributes:
        path: The log file.
        seconds: The game's length, s.
        frames: Camera frame times (each camera sends one packet per frame it works).
        packets: Vision packets written (geometry-only packets included).
        kicks: Every kick, in time order (chips included, ``chip`` true).
        params: The truth by the keys of ``--physics-param`` (``ball.acc_slide``, ... ``robot.*``
            for ``our_color``, ``opponent.*`` for the other, ``delay_opponent``).
        our_color: The colour of ``ours``.
        events: The odd events played, by name (``teleport``, ``vanish``, ``repeat``), Unix s.
    """

    path: str
    seconds: float
    frames: int
    packets: int
    kicks: tuple[KickTruth, ...]
    params: dict[str, float]
    our_color: Color
    events: dict[str, float]


@dataclasses.dataclass
class _Flight:
    """The ball's free motion after a kick: rolling from ``t0`` at ``p0`` along ``u``, maybe after hops."""

    t0: float
    p0: FloatArray
    u: FloatArray
    v0: float
    hops: list[tuple[float, float, float, float, float]]  # (t start, t end, s start, ground speed, up speed)
    roll: tuple[float, float, float]  # (t start, s start, v0) of the final roll
    t_stop: float
    kicker: int


class _Game:
    """The scripted game: robots, ball and the kick episodes, stepped one frame at a time."""

    def __init__(
        self,
        rng: np.random.Generator,
        field: Field,
        players: int,
        limits: tuple[RobotModel, RobotModel],
        ball: BallModel,
        our_index: int,
        delay: float,
        fps: float,
        hurry: bool,
    ) -> None:
        self.rng, self.field, self.ball_model, self.delay = rng, field, ball, delay
        self.dt = 1.0 / fps
        self.half = np.array([field.half_length, field.half_width])
        self.wall = self.half + _BOUNDARY
        self.n = 2 * players
        self.color = np.repeat([0, 1], players)
        self.ids = np.tile(np.arange(players), 2)
        self.our_index, self.hurry = our_index, hurry
        self.team_a = np.array([limits[c].a_max for c in self.color])
        self.team_v = np.array([limits[c].v_max for c in self.color])
        self.amble_a = rng.uniform(*_AMBLE_A, self.n)
        self.amble_v = rng.uniform(*_AMBLE_V, self.n)
        self.p = self._spread(self.n)
        self.v = np.zeros((self.n, 2))
        self.target = self.p.copy()
        self.a_lim, self.v_lim = self.amble_a.copy(), self.amble_v.copy()
        self.mode = np.zeros(self.n, dtype=np.int64)  # 0 amble, 1 sprint, 2 busy (kicker, carrier), 3 react
        self.wait = rng.uniform(0.0, 1.0, self.n)  # amble pause left, s
        self.frac = np.ones(self.n)  # the share of the next step a robot accelerates in
        self.reactions: list[tuple[float, int, FloatArray]] = []  # (onset, robot, target)
        self.next_sprint = rng.uniform(0.5, 2.5, 2)
        # the ball and the script
        self.ball = self._spread(1)[0]
        self.z = 0.0
        self.flight: _Flight | None = None
        self.phase, self.phase_end = "choose", 0.0
        self.kicker = self.receiver = -1
        self.plan: tuple[FloatArray, float, bool] = (np.array([1.0, 0.0]), 3.0, False)
        self.carry_dir = np.zeros(2)
        self.turn = int(rng.integers(2))
        self.kicks: list[KickTruth] = []

    # -- helpers -------------------------------------------------------------------------

    def _spread(self, n: int) -> FloatArray:
        out: FloatArray = (self.rng.random((n, 2)) * 2.0 - 1.0) * (self.half - 0.5)
        return out

    def _inside(self, xy: FloatArray, margin: float = 0.3) -> FloatArray:
        out: FloatArray = np.clip(xy, -(self.half - margin), self.half - margin)
        return out

    def _free(self, p: FloatArray, u: FloatArray) -> float:
        """How far the ball runs from ``p`` along ``u`` before it leaves the field, m."""
        with np.errstate(divide="ignore"):
            ts = np.where(u > 0, (self.half - p) / u, np.where(u < 0, (-self.half - p) / u, np.inf))
        return float(np.min(ts))

    def _go(self, i: int, target: FloatArray, a: float, v: float, mode: int) -> None:
        self.target[i], self.a_lim[i], self.v_lim[i], self.mode[i] = target, a, v, mode

    def _amble(self, i: int, wait: float = 0.0) -> None:
        self._go(i, self.p[i].copy(), self.amble_a[i], self.amble_v[i], 0)
        self.wait[i] = wait

    # -- the ball ------------------------------------------------------------------------

    def _ball_at(self, f: _Flight, t: float) -> tuple[FloatArray, float, bool]:
        """Where the flight puts the ball at ``t``: ground point, height, and whether it has stopped."""
        if t < f.t0:
            return f.p0, 0.0, False
        for t_a, t_b, s_a, vh, vz in f.hops:
            if t < t_b:
                tau = t - t_a
                return f.p0 + f.u * (s_a + vh * tau), max(vz * tau - 0.5 * _G * tau * tau, 0.0), False
        t_r, s_r, v_r = f.roll
        s = s_r + float(self.ball_model.distance(v_r, t - t_r))
        return f.p0 + f.u * s, 0.0, t >= f.t_stop

    def _kick(self, t_kick: float) -> None:
        u, speed, chip = self.plan
        k = self.kicker
        p0 = self.ball.copy()
        if self.receiver >= 0:
            to = self.p[self.receiver] - p0
            u = to / max(float(np.linalg.norm(to)), 1e-9)
        hops: list[tuple[float, float, float, float, float]] = []
        t_r, s_r, v_r = t_kick, 0.0, speed
        if chip:
            vh, vz, t_a, s_a = speed, float(self.rng.uniform(2.0, 3.2)), t_kick, 0.0
            while vz >= 0.5:
                t_f = 2.0 * vz / _G
                hops.append((t_a, t_a + t_f, s_a, vh, vz))
                t_a, s_a = t_a + t_f, s_a + vh * t_f
                vz, vh = 0.5 * vz, 0.85 * vh
            t_r, s_r, v_r = t_a, s_a, vh
        t_stop = t_r + float(self.ball_model.stop_time(v_r))
        self.flight = _Flight(t_kick, p0, u, speed, hops, (t_r, s_r, v_r), t_stop, k)
        color: Color = "yellow" if self.color[k] == 0 else "blue"
        self.kicks.append(
            KickTruth(T0 + t_kick, speed, color, int(self.ids[k]), chip, (float(p0[0]), float(p0[1])))
        )
        self._amble(k, wait=0.5)
        if self.color[k] == self.our_index:
            theirs = np.flatnonzero((self.color != self.our_index) & (self.mode != 2))
            near = theirs[np.argsort(np.linalg.norm(self.p[theirs] - p0, axis=1))[:_REACTORS]]
            onset = t_kick + self.delay
            aim, _, _ = self._ball_at(self.flight, onset + 0.8)
            for i in near:
                self.reactions.append((onset, int(i), self._inside(aim.copy())))

    def _plan_kick(self) -> None:
        """The next kick's receiver (who then waits still) or open direction, speed and kind; the approach."""
        k, b = self.kicker, self.ball
        mates = np.flatnonzero((self.color == self.color[k]) & (np.arange(self.n) != k) & (self.mode == 0))
        far = mates[np.linalg.norm(self.p[mates] - b, axis=1) > 1.0]
        best: tuple[float, FloatArray, int] = (-1.0, np.array([1.0, 0.0]), -1)
        for _ in range(12):
            receiver = int(self.rng.choice(far)) if far.size and self.rng.random() < 0.8 else -1
            if receiver >= 0:
                to = self.p[receiver] - b
            else:
                a = self.rng.uniform(0.0, 2.0 * np.pi)
                to = np.array([math.cos(a), math.sin(a)])
            u = to / max(float(np.linalg.norm(to)), 1e-9)
            free = self._free(b, u)
            if free > best[0]:
                best = (free, u, receiver)
            if free > 2.5:
                break
        chip = self._chips_left > 0 and self.rng.random() < self._chips_left / max(self._kicks_left, 1)
        lo, hi = self._speeds
        speed = float(self.rng.uniform(2.0, 3.5) if chip else self.rng.uniform(lo, hi))
        self.plan = (best[1], speed, bool(chip))
        self.receiver = best[2]
        if self.receiver >= 0:
            self._go(self.receiver, self.p[self.receiver].copy(), self.amble_a[self.receiver], 0.0, 2)
            self.v[self.receiver] *= 0.0 if float(np.linalg.norm(self.v[self.receiver])) < 0.05 else 1.0
        self._go(
            k, b - best[1] * _TOUCH, min(_APPROACH_A, self.team_a[k]), min(_APPROACH_V, self.team_v[k]), 2
        )

    # -- one frame -----------------------------------------------------------------------

    def script(self, t: float) -> None:
        """The episode's step at frame time ``t``: choose a kicker, approach, kick, watch the ball."""
        if self.phase == "done":
            return
        if self.phase == "choose":
            outside = bool((np.abs(self.ball) > self.half - 0.05).any())
            if self.kicker < 0:
                team = np.flatnonzero(((self.color == self.turn) | outside) & (self.mode != 3))
                self.kicker = int(team[np.argmin(np.linalg.norm(self.p[team] - self.ball, axis=1))])
                self.turn = 1 - self.turn
            k = self.kicker
            if outside:
                inward = self._inside(self.ball, 1.0) - self.ball
                self.carry_dir = inward / max(float(np.linalg.norm(inward)), 1e-9)
                self._go(k, self.ball - self.carry_dir * _TOUCH, _APPROACH_A, _APPROACH_V, 2)
                self.phase, self.phase_end = "fetch", t + 15.0
            else:
                self._plan_kick()
                self.phase, self.phase_end = "approach", t + 12.0
            return
        k = self.kicker
        arrived = (
            float(np.linalg.norm(self.p[k] - self.target[k])) < 0.01
            and float(np.linalg.norm(self.v[k])) < 0.05
        )
        if self.phase == "fetch" and (arrived or t > self.phase_end):
            self.p[k], self.v[k] = self.target[k], 0.0
            spot = self._inside(self.ball, 0.8)
            self._go(k, spot - self.carry_dir * _TOUCH, _CARRY_A, _CARRY_V, 2)
            self.phase, self.phase_end = "carry", t + 20.0
        elif self.phase == "carry":
            if arrived or t > self.phase_end:
                self.v[k] = 0.0
                self._amble(k, wait=0.3)
                self.phase = "choose"
        elif self.phase == "approach" and (arrived or t > self.phase_end):
            self.p[k], self.v[k] = self.target[k], 0.0
            self.phase, self.phase_end = "settle", t + float(self.rng.uniform(0.2, 0.5))
        elif self.phase == "settle":
            self.v[k] = 0.0
            if t >= self.phase_end:
                self._kick(t + float(self.rng.uniform(0.0, self.dt)))
                self.kicker = -1
                self.phase = "flight"

    def ball_step(self, t: float, before: FloatArray) -> None:
        """Move a flying ball to frame time ``t``; stop it at a robot it touches, at the wall, or at rest."""
        if self.phase == "carry":
            self.ball = self.p[self.kicker] + self.carry_dir * _TOUCH
        f = self.flight
        if f is None or self.phase != "flight":
            return
        p, z, stopped = self._ball_at(f, t)
        if z < _ROBOT_HEIGHT:
            # the first contact along this frame's straight move, with robots where they are now
            d = p - before
            length = float(np.linalg.norm(d))
            rel = self.p - before
            along = rel @ d / max(length * length, 1e-12)
            closest = before + np.clip(along, 0.0, 1.0)[:, None] * d
            dist = np.linalg.norm(self.p - closest, axis=1)
            near_kick = float(np.linalg.norm(p - f.p0)) < 0.3
            dist[f.kicker] = np.inf if near_kick else dist[f.kicker]
            hit = dist < _TOUCH
            if hit.any():
                i = int(np.argmin(np.where(hit, along, np.inf)))
                # where along the move the ball first comes within touch distance of robot i
                perp2 = float(np.linalg.norm(rel[i] - along[i] * d)) ** 2
                back = math.sqrt(max(_TOUCH * _TOUCH - perp2, 0.0)) / max(length, 1e-12)
                s = float(np.clip(along[i] - back, 0.0, 1.0))
                self.ball, self.z = before + s * d, 0.0
                self._rest(t, kicker=i)
                return
        if (np.abs(p) > self.wall).any():
            self.ball, self.z = np.clip(p, -self.wall, self.wall), 0.0
            self._rest(t, kicker=-1)
            return
        self.ball, self.z = p, z
        if stopped:
            self._rest(t, kicker=-1)

    def _rest(self, t: float, kicker: int) -> None:
        """The ball lies still: the reactions end, and the robot that stopped it (if any) kicks next."""
        self.flight = None
        self.phase, self.phase_end = "pause", t + float(self.rng.uniform(0.3, 0.8))
        for i in np.flatnonzero(self.mode == 3):
            self._amble(int(i), wait=0.5)
        self.reactions.clear()
        if self.receiver >= 0 and self.mode[self.receiver] == 2:
            self._amble(self.receiver, wait=0.3)
        self.receiver = -1
        self.kicker = kicker
        if kicker >= 0:
            self._amble(kicker)
            self.mode[kicker] = 2

    def pause(self, t: float) -> None:
        if self.phase == "pause" and t >= self.phase_end:
            self.phase = "choose"

    def teleport(self, t: float) -> None:
        """The referee puts the ball elsewhere at once: the episode ends, the ball lies still there."""
        for _ in range(20):
            spot = self._spread(1)[0]
            if float(np.linalg.norm(spot - self.ball)) > 2.0:
                break
        if self.kicker >= 0:
            self._amble(self.kicker)
        self.ball, self.z = spot, 0.0
        self._rest(t, kicker=-1)

    def robots(self, t: float) -> None:
        """Every robot's step to ``t + dt``: pick ambling and sprint targets, react, then move."""
        dt, rng = self.dt, self.rng
        self.frac[:] = 1.0
        for onset, i, aim in [r for r in self.reactions if r[0] < t + dt]:
            a, v = (self.team_a[i], self.team_v[i]) if self.hurry else (self.amble_a[i], self.amble_v[i])
            self._go(i, aim, a, v, 3)
            self.frac[i] = (t + dt - max(onset, t)) / dt
            self.reactions.remove((onset, i, aim))
        idle = self.mode == 0
        at_rest = np.linalg.norm(self.target - self.p, axis=1) < 0.02
        self.wait[idle & at_rest] -= dt
        new = np.flatnonzero(idle & at_rest & (self.wait <= 0.0))
        if new.size:
            step = rng.uniform(0.5, 2.0, new.size)[:, None] * self._directions(new.size)
            self.target[new] = self._inside(self.p[new] + step, 0.5)
            self.wait[new] = rng.uniform(0.0, 1.5, new.size)
        ended = (self.mode == 1) & at_rest & (np.linalg.norm(self.v, axis=1) < 0.05)
        for j in np.flatnonzero(ended).tolist():
            self._amble(j, wait=0.5)
        for c in (0, 1):
            if self.hurry and t >= self.next_sprint[c]:
                self._sprint(c)
                self.next_sprint[c] = t + rng.uniform(2.5, 5.0)
        self._move()

    def _directions(self, n: int) -> FloatArray:
        a = self.rng.uniform(0.0, 2.0 * np.pi, n)
        out: FloatArray = np.stack([np.cos(a), np.sin(a)], axis=1)
        return out

    def _sprint(self, c: int) -> None:
        """One idle robot of colour ``c``, standing still, runs at its team's limits to the farthest corner.

        Of the robots standing still, the one with the longest run to a corner (inside a 0.5 m
        margin) runs: long enough to reach its top speed and cruise when the field allows.
        """
        still = (self.color == c) & (self.mode == 0) & (np.linalg.norm(self.v, axis=1) < 0.05)
        still &= np.linalg.norm(self.p - self.ball, axis=1) > 0.5
        candidates = np.flatnonzero(still)
        if not candidates.size:
            return
        corners = (self.half - 0.5) * np.array([[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]])
        dist = np.linalg.norm(self.p[candidates, None, :] - corners[None], axis=2)  # (k, 4)
        pick = int(np.argmax(dist.max(axis=1) + self.rng.uniform(0.0, 1.0, candidates.size)))
        i = int(candidates[pick])
        self._go(i, corners[int(np.argmax(dist[pick]))].copy(), self.team_a[i], self.team_v[i], 1)

    def _move(self) -> None:
        """Each robot accelerates (at most ``a_lim``) towards the speed that stops it at its target."""
        dt = self.dt
        to = self.target - self.p
        dist = np.linalg.norm(to, axis=1)
        direction = to / np.maximum(dist, 1e-9)[:, None]
        speed = np.minimum(self.v_lim, np.sqrt(2.0 * self.a_lim * dist))
        dv = direction * speed[:, None] - self.v
        dvn = np.linalg.norm(dv, axis=1)
        active = self.frac * dt
        scale = np.minimum(1.0, self.a_lim * active / np.maximum(dvn, 1e-12))
        acc = dv * (scale / np.maximum(active, 1e-12))[:, None]
        self.p = self.p + self.v * dt + 0.5 * acc * (active * active)[:, None]
        self.v = self.v + acc * active[:, None]

    _chips_left = 0
    _kicks_left = 0
    _speeds = (2.0, 6.0)


def _cameras(field: Field, cameras: int) -> tuple[FloatArray, FloatArray]:
    """The cameras' tiles ``(C, 4)`` and where they hang, ``(C, 2)`` on the ground (their tile's centre)."""
    tiles = camera_tiles(field, cameras)
    lo = np.maximum(tiles[:, [0, 2]], [-field.half_length, -field.half_width])
    hi = np.minimum(tiles[:, [1, 3]], [field.half_length, field.half_width])
    return tiles, 0.5 * (lo + hi)


def _seen(xy: FloatArray, tiles: FloatArray, overlap: float) -> Any:
    """Which cameras see which points: ``xy (..., 2)`` against ``tiles (C, 4)`` -> ``(..., C)`` bool."""
    x, y = xy[..., 0, None], xy[..., 1, None]
    return (
        (x >= tiles[:, 0] - overlap)
        & (x <= tiles[:, 1] + overlap)
        & (y >= tiles[:, 2] - overlap)
        & (y <= tiles[:, 3] + overlap)
    )


def write_physics_log(
    path: str,
    *,
    ball: BallModel,
    ours: RobotModel,
    theirs: RobotModel,
    delay_opponent: float,
    seed: int,
    kicks: int = 20,
    speeds: tuple[float, float] = (2.0, 6.0),
    noise: float = 0.001,
    robot_noise: float = 0.0013,
    missing: float = 0.05,
    cameras: int = 2,
    chips: int = 2,
    preset: str = "ssl-b",
    fps: float = 60.0,
    players: int | None = None,
    our_color: Color = "yellow",
    geometry_ball: BallModel | None = None,
    overlap: float = 0.5,
    hurry: bool = True,
    teleport: float | None = None,
    vanish: float | None = None,
    repeat: float | None = None,
    tail: float = 1.0,
) -> PhysicsLog:
    """Write a synthetic game with known physics to ``path`` (``.gz``: compressed); what was played.

    Args:
        path: The log file.
        ball: The true ball model.
        ours: The true limits of the team playing ``our_color``.
        theirs: The other team's.
        delay_opponent: How long after our kick the nearest two opponents start running, s.
        seed: The seed of everything random.
        kicks: Flat kicks (the game ends when they and the chips are played).
        speeds: The range of flat kick speeds, m/s.
        noise: Standard deviation of the ball's vision noise, m.
        robot_noise: That of the robots', m.
        missing: The share of ball detections each camera drops.
        cameras: 1, 2 or 4.
        chips: Chip kicks among the kicks.
        preset: The field preset.
        fps: Camera frames per second.
        players: Robots a side (the preset's number when ``None``).
        our_color: The colour of ``ours``.
        geometry_ball: The ball model the geometry packets carry (none when ``None``).
        overlap: How far each camera sees beyond its tile, m.
        hurry: Whether robots ever run at their limits (``False``: they only amble, reactions too).
        teleport: When the referee puts the ball elsewhere, s from the start.
        vanish: When the robot of ours moving fastest vanishes for a second, s from the start.
        repeat: When camera 0 starts repeating a frame for a second, s from the start.
        tail: Seconds played after the last kick's ball has come to rest.

    Returns:
        The truth and what was written (:class:`PhysicsLog`).

    Raises:
        ValueError: For a bad count, speed range, rate or share.
    """
    if kicks < 0 or chips < 0 or kicks + chips < 1:
        raise ValueError("kicks and chips must be >= 0, and at least one kick")
    if not 0.0 < speeds[0] <= speeds[1] or fps <= 0 or not 0.0 <= missing < 1.0:
        raise ValueError("speeds must be positive and ordered, fps positive, missing in [0, 1)")
    rng = generator(seed)
    pr = FIELD_PRESETS[preset]
    field = pr.field
    n_side = pr.max_players if players is None else players
    our_index = 0 if our_color == "yellow" else 1
    limits = (ours, theirs) if our_index == 0 else (theirs, ours)
    game = _Game(rng, field, n_side, limits, ball, our_index, delay_opponent, fps, hurry)
    game._chips_left, game._kicks_left, game._speeds = chips, kicks + chips, speeds
    dt = 1.0 / fps
    total = kicks + chips
    events = {
        name: at
        for name, at in (("teleport", teleport), ("vanish", vanish), ("repeat", repeat))
        if at is not None
    }
    ball_xy, ball_z, robots_xy = [], [], []
    t, end = 0.0, math.inf
    max_frames = int((60.0 + 15.0 * total) * fps)
    done_events: set[str] = set()
    last_event = max(events.values(), default=0.0) + _EVENT_SECONDS + 0.5
    for _ in range(max_frames):
        if "teleport" in events and "teleport" not in done_events and t >= events["teleport"]:
            game.teleport(t)
            done_events.add("teleport")
        before_kicks = len(game.kicks)
        if game.phase == "choose" and before_kicks >= total:
            game.phase = "done"
            end = t + tail
        game.script(t)
        if len(game.kicks) > before_kicks:
            kind = game.kicks[-1]
            game._kicks_left -= 1
            game._chips_left -= int(kind.chip)
            if game.phase != "flight":  # pragma: no cover - the script always flies a kick
                raise AssertionError("kick without a flight")
        before = game.ball.copy()
        game.robots(t)
        t += dt
        game.ball_step(t, before)
        game.pause(t)
        if game.phase == "done" and t >= max(end, last_event):
            break
        ball_xy.append(game.ball.copy())
        ball_z.append(game.z)
        robots_xy.append(game.p.copy())
    bxy = np.array(ball_xy, dtype=np.float64)
    bz = np.array(ball_z, dtype=np.float64)
    rxy = np.array(robots_xy, dtype=np.float64)
    frames = bxy.shape[0]
    times: FloatArray = np.arange(1, frames + 1, dtype=np.float64) * dt
    packets = _write(path, field, times, bxy, bz, rxy, game, rng, cameras, overlap, noise, robot_noise,
                     missing, geometry_ball, events, our_index)  # fmt: skip
    ours_key, theirs_key = (ours, theirs)
    params = {
        "ball.acc_slide": ball.acc_slide,
        "ball.acc_roll": ball.acc_roll,
        "ball.k_switch": ball.k_switch,
        "robot.v_max": ours_key.v_max,
        "robot.a_max": ours_key.a_max,
        "opponent.v_max": theirs_key.v_max,
        "opponent.a_max": theirs_key.a_max,
        "delay_opponent": float(delay_opponent),
    }
    return PhysicsLog(
        path=path,
        seconds=float(frames * dt),
        frames=frames,
        packets=packets,
        kicks=tuple(game.kicks),
        params=params,
        our_color=our_color,
        events={k: T0 + v for k, v in events.items()},
    )


def _write(
    path: str,
    field: Field,
    times: FloatArray,
    bxy: FloatArray,
    bz: FloatArray,
    rxy: FloatArray,
    game: _Game,
    rng: np.random.Generator,
    cameras: int,
    overlap: float,
    noise: float,
    robot_noise: float,
    missing: float,
    geometry_ball: BallModel | None,
    events: dict[str, float],
    our_index: int,
) -> int:
    """Render the played frames as camera packets (vectorised noise and visibility) and write the log."""
    tiles, centres = _cameras(field, cameras)
    frames, n = rxy.shape[0], rxy.shape[1]
    # the ball as each camera sees it: projected from the camera when it is in the air
    lift = CAMERA_HEIGHT / (CAMERA_HEIGHT - np.minimum(bz, 0.8 * CAMERA_HEIGHT))
    seen_xy = centres[None, :, :] + (bxy[:, None, :] - centres[None, :, :]) * lift[:, None, None]
    seen_xy = seen_xy + rng.normal(0.0, noise, seen_xy.shape) if noise > 0 else seen_xy
    x, y = seen_xy[..., 0], seen_xy[..., 1]
    ball_seen = (
        (x >= tiles[:, 0] - overlap)
        & (x <= tiles[:, 1] + overlap)
        & (y >= tiles[:, 2] - overlap)
        & (y <= tiles[:, 3] + overlap)
        & (rng.random((frames, cameras)) >= missing)
    )
    robot_seen = _seen(rxy, tiles, overlap)  # (F, n, C)
    robot_core = _seen(rxy, tiles, 0.0)
    robot_obs = rxy[:, :, None, :] + (
        rng.normal(0.0, robot_noise, (frames, n, cameras, 2)) if robot_noise > 0 else 0.0
    )
    ball_dir = bxy[:, None, :] - rxy
    heading = np.arctan2(ball_dir[..., 1], ball_dir[..., 0])
    if "vanish" in events:
        # the robot of ours moving fastest then (a run cut in two is the harder case)
        gone = (times >= events["vanish"]) & (times < events["vanish"] + _EVENT_SECONDS)
        if gone.any():
            k = int(np.argmax(gone))
            ours = np.flatnonzero(game.color == our_index)
            step = np.linalg.norm(rxy[min(k + 1, frames - 1), ours] - rxy[k, ours], axis=1)
            robot_seen[gone, int(ours[int(np.argmax(step))]), :] = False
    frozen = np.zeros(frames, dtype=bool)
    frozen_at = -1
    if "repeat" in events:
        frozen = (times >= events["repeat"]) & (times < events["repeat"] + _EVENT_SECONDS)
        frozen_at = int(np.argmax(frozen)) if frozen.any() else -1
    geometry = geometry_packet(field, geometry_ball, boundary_width=_BOUNDARY)
    written = 0
    colors = game.color
    next_geo = 0.0
    with LogWriter(path) as w:
        for i in range(frames):
            t = times[i]
            while next_geo <= t:
                w.write(int((T0 + next_geo) * 1e9), MSG_VISION_2014, geometry)
                written += 1
                next_geo += 3.0
            t_capture = T0 + t
            for c in range(cameras):
                src = frozen_at if (c == 0 and frozen[i]) else i
                packet = WrapperPacket()
                det = packet.detection
                det.frame_number, det.camera_id = i, c
                det.t_capture, det.t_sent = t_capture, t_capture + 0.004
                if ball_seen[src, c]:
                    bx, by = seen_xy[src, c] * 1000.0
                    det.balls.add(
                        confidence=_BALL_CONF, area=80, x=bx, y=by, z=0.0, pixel_x=bx / 10, pixel_y=by / 10
                    )
                for r in np.flatnonzero(robot_seen[src, :, c]):
                    rx, ry = robot_obs[src, r, c] * 1000.0
                    robots = det.robots_yellow if colors[r] == 0 else det.robots_blue
                    robots.add(
                        robot_id=int(game.ids[r]),
                        confidence=_SEEN if robot_core[src, r, c] else _EDGE,
                        x=rx,
                        y=ry,
                        orientation=float(heading[src, r]),
                        pixel_x=rx / 10,
                        pixel_y=ry / 10,
                        height=150.0,
                    )
                data = packet.SerializeToString()
                t_ns = int((t_capture + 0.005 + c * 1e-4) * 1e9)
                w.write(t_ns, MSG_VISION_2014, data)
                written += 1
                if c == 0 and frozen[i]:
                    w.write(t_ns + 1000, MSG_VISION_2014, data)
                    written += 1
    return written
