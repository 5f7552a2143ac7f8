"""The scripted game behind :mod:`.ssl_kicks`: kicks, chips, robots at their limits and reacting opponents.

:class:`Game` plays the episodes that :func:`~fuzzypass.world.sources.ssl_kicks.write_physics_log`
describes, one camera frame at a time (the robots exactly, with piecewise-constant
accelerations, a reaction's onset between two frames; the ball in closed form),
and :func:`play` runs it to the end: the ball's ground point and height and every
robot's position at each frame time. No randomness but the one Generator given;
no packets here (:mod:`.ssl_kicks` renders them).

Example:
    >>> from fuzzypass.physics import BallModel, RobotModel
    >>> from fuzzypass.util import generator
    >>> from fuzzypass.world.fields import FIELD_PRESETS
    >>> game = Game(generator(1), FIELD_PRESETS["ssl-b"].field, 6, (RobotModel(), RobotModel()),
    ...             BallModel(), 0, 0.2, 60.0, True)
    >>> ball, height, robots = play(game, 60.0, kicks=2, chips=0, speeds=(2.0, 6.0), events={}, tail=1.0)
    >>> len(game.kicks), ball.shape == (robots.shape[0], 2), robots.shape[1:], float(height.max())
    (2, True, (12, 2), 0.0)
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from fuzzypass.physics import BallModel, RobotModel
from fuzzypass.physics.models import BALL_RADIUS, ROBOT_RADIUS
from fuzzypass.util import FloatArray
from fuzzypass.world.fields import Field
from fuzzypass.world.sources.ssl_frames import Color

__all__ = ["BOUNDARY", "EVENT_SECONDS", "T0", "Game", "KickTruth", "play"]

T0 = 1_700_000_000.0
"""The log's first capture time, Unix s."""

_TOUCH = ROBOT_RADIUS + BALL_RADIUS
_G = 9.81
BOUNDARY = 0.3
"""The run-off area, m: the wall stands there."""
_ROBOT_HEIGHT = 0.15  # a ball higher than this passes over robots
_AMBLE_V, _AMBLE_A = (0.3, 0.8), (0.3, 0.6)  # ranges of each robot's ambling limits
_APPROACH_V, _APPROACH_A = 1.4, 1.2  # a kicker going to the ball (at most its team's limits)
_CARRY_V, _CARRY_A = 0.9, 0.8  # dribbling the ball back onto the field
_REACTORS = 2  # opponents that react to our kick
EVENT_SECONDS = 1.0
"""How long a vanished robot or a repeating camera lasts, s."""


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


class Game:
    """The scripted game: robots, ball and the kick episodes, stepped one frame at a time.

    Args:
        rng: The Generator of everything random.
        field: The field.
        players: Robots a side.
        limits: Yellow's and blue's robot limits.
        ball: The ball model.
        our_index: Our colour (0 yellow, 1 blue): its kicks make the other colour react.
        delay: The opponents' reaction delay, s.
        fps: Frames per second.
        hurry: Whether robots ever run at their limits.
    """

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
        self.wall = self.half + BOUNDARY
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

    def _clear(self, b: FloatArray, u: FloatArray, kicker: int, receiver: int) -> bool:
        """Whether no robot but the kicker and the receiver stands within touch of the ball's first 0.6 m."""
        rel = self.p - b
        along = np.clip(rel @ u, 0.0, 0.6)
        dist = np.linalg.norm(rel - along[:, None] * u, axis=1)
        dist[kicker] = np.inf
        if receiver >= 0:
            dist[receiver] = np.inf
        return bool(dist.min() > _TOUCH + 0.05)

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
        self.turn = 1 - int(self.color[k])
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
            # how far the ball runs on the field, nothing if a robot stands in its way right away
            free = self._free(b, u) if self._clear(b, u, k, receiver) else 0.0
            if free > best[0]:
                best = (free, u, receiver)
            if free > 2.5:
                break
        chip = self.chips_left > 0 and self.rng.random() < self.chips_left / max(self.kicks_left, 1)
        lo, hi = self.speeds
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
            if self.kicker >= 0 and not outside and self.color[self.kicker] != self.turn:
                self._amble(self.kicker)  # the teams kick in turn: the other one comes for the ball
                self.kicker = -1
            if self.kicker < 0:
                team = np.flatnonzero(((self.color == self.turn) | outside) & (self.mode != 3))
                self.kicker = int(team[np.argmin(np.linalg.norm(self.p[team] - self.ball, axis=1))])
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
            self.phase, self.phase_end = "settle", t + float(self.rng.uniform(0.15, 0.35))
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
        self.phase, self.phase_end = "pause", t + float(self.rng.uniform(0.2, 0.5))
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
        """End a pause that is over: the next kick is chosen."""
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
        gap = self.target - self.p
        at_rest = gap[:, 0] ** 2 + gap[:, 1] ** 2 < 0.02**2
        self.wait[idle & at_rest] -= dt
        new = np.flatnonzero(idle & at_rest & (self.wait <= 0.0))
        if new.size:
            step = rng.uniform(0.5, 2.0, new.size)[:, None] * self._directions(new.size)
            self.target[new] = self._inside(self.p[new] + step, 0.5)
            self.wait[new] = rng.uniform(0.0, 1.5, new.size)
        ended = (self.mode == 1) & at_rest & (self.v[:, 0] ** 2 + self.v[:, 1] ** 2 < 0.05**2)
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
        dist = np.sqrt(to[:, 0] ** 2 + to[:, 1] ** 2)
        direction = to / np.maximum(dist, 1e-9)[:, None]
        speed = np.minimum(self.v_lim, np.sqrt(2.0 * self.a_lim * dist))
        dv = direction * speed[:, None] - self.v
        dvn = np.sqrt(dv[:, 0] ** 2 + dv[:, 1] ** 2)
        active = self.frac * dt
        scale = np.minimum(1.0, self.a_lim * active / np.maximum(dvn, 1e-12))
        acc = dv * (scale / np.maximum(active, 1e-12))[:, None]
        self.p = self.p + self.v * dt + 0.5 * acc * (active * active)[:, None]
        self.v = self.v + acc * active[:, None]

    chips_left = 0
    kicks_left = 0
    speeds = (2.0, 6.0)


def play(
    game: Game,
    fps: float,
    *,
    kicks: int,
    chips: int,
    speeds: tuple[float, float],
    events: dict[str, float],
    tail: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Play ``kicks`` flat kicks and ``chips`` chips, then ``tail`` s (and past the events).

    Returns:
        The ball's ground point ``(F, 2)`` and height ``(F,)``, and the robots' positions
        ``(F, R, 2)``, at the frame times ``(1..F) / fps`` s.
    """
    game.chips_left, game.kicks_left, game.speeds = chips, kicks + chips, speeds
    dt = 1.0 / fps
    total = kicks + chips
    ball_xy, ball_z, robots_xy = [], [], []
    t, end = 0.0, math.inf
    teleport = events.get("teleport")
    last_event = max(events.values(), default=0.0) + EVENT_SECONDS + 0.5
    for _ in range(int((60.0 + 15.0 * total) * fps)):
        if teleport is not None and t >= teleport:
            game.teleport(t)
            teleport = None
        before_kicks = len(game.kicks)
        if game.phase == "choose" and before_kicks >= total:
            game.phase = "done"
            end = t + tail
        game.script(t)
        if len(game.kicks) > before_kicks:
            game.kicks_left -= 1
            game.chips_left -= int(game.kicks[-1].chip)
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
    return (
        np.array(ball_xy, dtype=np.float64),
        np.array(ball_z, dtype=np.float64),
        np.array(robots_xy, dtype=np.float64),
    )
