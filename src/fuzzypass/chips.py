"""Chip passes under realistic physics: a ball that flies over robots, hops and rolls.

A plan asked for chips (``plan(..., chips=True)``) rates, next to each receiver's flat pass,
a chip to the same pass point and one to where the receiver stands, and keeps the better
(the spot on a tie): two chips per receiver, not one per candidate, bound the cost. They are
graded with the same system, so the plan can say which action it chose and at what speed.
The flight is :class:`~fuzzypass.physics.ChipModel`'s closed form (45 degrees, at most
5.5 m/s, damped hops, then a roll at the ball model's rolling deceleration).

- **Speed**: the fastest chip on a grid of :data:`SPEEDS` speeds up to ``v_max`` that is over
  the pass point low enough to take (at most the robot height, not in the first rise) and no
  faster along the ground than the physics' ``v_receive``, as the flat kick is the fastest that
  arrives at ``v_receive``. No such speed (too far, or always high there): no chip.
- **Receiver**: it must get to the point by the chip's time there (the reach region's rule
  with the chip's ball time); else no chip.
- **Inputs** (the paper's four): ``distance`` and ``goal_distance`` as for a flat pass to the
  point. ``line_danger``: the path is sampled at :data:`SAMPLES` ground distances inside the
  pass; each sample where the ball is low (at most the robot height; the first rise is the
  kicker's) counts, and the danger is the largest ``3 * t_ball / t_opponent`` over opponents
  and those samples, ``t_opponent`` the time to touch the ball there. A flat pass counts an
  opponent at the foot of its perpendicular only; the samples also count the other points, so
  a chip's line danger is never kinder than the flat rule on a path low all along.
  ``receiver_danger``: ``3 * t_ball / t_opponent`` at the point, the nearest opponent, as for
  flat passes. A :class:`~fuzzypass.physics.PhysicsRange` rates at the nominal physics and its
  corners and keeps the robust grade (the speed is chosen with the nominal physics).
- **Rules**: the flat pass's refusals of the point hold (defense areas), but a teammate blocks
  a chip only where the ball is low: within the touch distance plus
  :data:`~fuzzypass.pass_rules.TEAMMATE_MARGIN` of the line at a low part of the path (checked
  at five points across the teammate's disk). Such a chip is refused (grade ``-inf``).
- **Paper physics**: the paper has no chip; a plan asked for chips under it has none (the JSON
  still marks every option's ``"action"``).

Example:
    >>> import fuzzypass
    >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 0, "y": 0},
    ...   {"id": 2, "x": 4, "y": 0}], "opponents": [{"id": 1, "x": 0.6, "y": 0}],
    ...   "possessor": 1}''')
    >>> p = fuzzypass.plan(s, physics="realistic", chips=True, dynamic=False)
    >>> p.best_action.action, round(p.best_action.kick_speed, 3), round(p.best_action.landing, 2)
    ('chip', 5.156, 2.71)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from fuzzypass.analysis import Pending, PlanSettings, grade_pending, robust_pick
from fuzzypass.features import require_paper_inputs
from fuzzypass.geometry import goal_distance
from fuzzypass.model import PassModel
from fuzzypass.pass_rules import (
    AREA_RUN,
    DEFENSE_AREA,
    RATED,
    REFUSAL_KEYS,
    TEAMMATE,
    TEAMMATE_MARGIN,
    UNREACHABLE,
)
from fuzzypass.physics import ChipModel, RealisticPhysics, corners_of
from fuzzypass.physics.chip import Hops
from fuzzypass.util import BoolArray, FloatArray, IndexArray, finite_or_none
from fuzzypass.world import Field

__all__ = [
    "CHIP",
    "SAMPLES",
    "SPEEDS",
    "ChipArrays",
    "ChipOption",
    "better_chips",
    "check_model",
    "chip_options",
    "chip_speed",
    "pending_chips",
    "rate_chips",
]


def check_model(model: PassModel) -> None:
    """Refuse a model whose inputs are not the paper's four (a chip's inputs are defined for those).

    Raises:
        ValueError: Naming the model and its inputs.

    Example:
        >>> from fuzzypass.model import PAPER
        >>> check_model(PAPER)
    """
    require_paper_inputs(model.name, model.input_names, "chips")


#: The default chip model.
CHIP = ChipModel()
#: Speeds of the chip speed's grid (``v_max / SPEEDS`` apart).
SPEEDS = 32
#: Samples of the path inside a pass for the line danger.
SAMPLES = 16
_ACROSS = np.array([-1.0, -0.5, 0.0, 0.5, 1.0])
_FRACTIONS = np.arange(1, SAMPLES + 1) / SAMPLES  # inside the pass, and last the pass point
_INSIDE = _FRACTIONS < 1.0


@dataclass(frozen=True)
class ChipArrays:
    """The chips of ``S`` scenes of ``n`` receivers (:func:`rate_chips`), each ``(S, n, ...)``.

    Attributes:
        point: (S, n, 2) the pass points (each receiver's flat pass point).
        move: (S, n) the receiver's move there.
        inputs: (S, n, 4) unclipped inputs.
        grade: (S, n) grades (``-inf``: no chip, or refused).
        kick_speed: (S, n) the chip speed, m/s (NaN: no chip).
        ball_time: (S, n) the ball's time to the point, s.
        receive_speed: (S, n) its ground speed there, m/s.
        landing: (S, n) where it first lands, m from the passer.
        refused: (S, n) int8 codes: ``RATED``, ``UNREACHABLE`` (no chip), ``TEAMMATE``.
    """

    point: FloatArray
    move: FloatArray
    inputs: FloatArray
    grade: FloatArray
    kick_speed: FloatArray
    ball_time: FloatArray
    receive_speed: FloatArray
    landing: FloatArray
    refused: NDArray[np.int8]


@dataclass(frozen=True)
class ChipOption:
    """A chip to one receiver (``"action": "chip"`` in the plan JSON).

    Attributes:
        receiver: The teammate's id.
        grade: Its grade (``-inf``, ``null`` in JSON, when a teammate blocks it).
        pass_point: ``(x, y)`` where the ball is taken (the flat pass's point).
        move: The receiver's move there.
        inputs: The unclipped inputs, by name.
        kick_speed: The chip speed, m/s (at most the chip model's ``v_max``).
        ball_time: The ball's time to the point, s.
        receive_speed: Its ground speed there, m/s.
        angle: The launch angle, degrees.
        landing: Where it first lands, m from the passer.
        physics: The physics planned with.
        refused: ``{"teammate": 1}`` when a teammate stands where the ball is low, else ``{}``.
    """

    receiver: int
    grade: float
    pass_point: tuple[float, float]
    move: float
    inputs: dict[str, float]
    kick_speed: float
    ball_time: float
    receive_speed: float
    angle: float
    landing: float
    physics: str = "realistic"
    refused: dict[str, int] = field(default_factory=dict)
    action: str = "chip"

    def to_dict(self) -> dict[str, Any]:
        """The chip's JSON: a pass option's keys (``static_grade`` is the grade), ``angle``, ``landing``."""
        return {
            "action": "chip",
            "receiver": self.receiver,
            "grade": finite_or_none(self.grade),
            "static_grade": finite_or_none(self.grade),
            "pass_point": [self.pass_point[0], self.pass_point[1]],
            "move": self.move,
            "inputs": {k: finite_or_none(v) for k, v in self.inputs.items()},
            "refused": dict(self.refused),
            "kick_speed": finite_or_none(self.kick_speed),
            "ball_time": finite_or_none(self.ball_time),
            "receive_speed": finite_or_none(self.receive_speed),
            "angle": self.angle,
            "landing": finite_or_none(self.landing),
        }


@lru_cache(maxsize=32)
def _grid(chip: ChipModel) -> tuple[FloatArray, Hops]:
    """The chip speed grid and its hops (built once per chip model)."""
    grid = chip.v_max * np.arange(1, SPEEDS + 1) / SPEEDS
    return grid, chip.hops(grid)


@lru_cache(maxsize=32)
def _grid_first(chip: ChipModel) -> tuple[Hops, IndexArray]:
    """The grid's hops laid out hop first (:meth:`~fuzzypass.physics.chip.Hops.hop_first`), their counts."""
    _, h = _grid(chip)
    counts = h.active.sum(axis=-1)  # the hops that happen are a prefix
    counts.flags.writeable = False
    return h.hop_first(), counts


def _hops_at(chip: ChipModel, index: IndexArray) -> Hops:
    """The hops of grid speeds ``index`` (any shape), hop first: ``(H, *index.shape)``, ``hops``' values.

    The hop axis is cut after the last hop any of these chips makes (the hops that do not
    happen count nowhere), so the flights work on fewer hops.
    """
    first, counts = _grid_first(chip)
    last = int(counts.take(index).max(initial=1))
    hop = (x[:last].take(index, axis=1) for x in first[:5])
    return Hops._make([*hop, *(x.take(index) for x in first[5:])])


#: Ground distance (m) about each end of :func:`_table`'s pieces inside which the grid decides.
_MARGIN = 1e-9


@lru_cache(maxsize=32)
def _table(
    chip: ChipModel, acc_roll: float, v_receive: float
) -> tuple[FloatArray, FloatArray, IndexArray, FloatArray, FloatArray]:
    """Where each grid speed can be taken, as pieces of ground distance (built once per chip and physics).

    Each hop is low on its way down below :attr:`~ChipModel.height` and, after the first, on its
    way up to it too (the roots of ``vz tau - g tau^2 / 2 = height``; the whole hop when its apex
    is not higher); it can be taken there when its ground speed is at most ``v_receive``. The roll
    can be taken from where it has slowed to ``v_receive`` to where it stops. Returns the pieces'
    ``lo``, ``hi`` (m), their grid speed index, and the distances near which rounding decides
    with a margin each: the pieces' ends (the root of a hop whose apex is near the height is
    ill-conditioned: a wider margin) and every hop's start and end.
    """
    grid, h = _grid(chip)
    g = chip.g
    vz, vxy, s0 = h.vz, h.vxy, h.s0  # (G, H)
    end = s0 + vxy * (2.0 * vz / g)
    disc = vz * vz - 2.0 * g * chip.height
    root = np.sqrt(np.maximum(disc, 0.0))
    high = disc > 0.0
    first = np.arange(vz.shape[1]) == 0
    up = np.where(high, s0 + vxy * (vz - root) / g, end)  # the way up is low to here (not the first hop's)
    down = np.where(high, s0 + vxy * (vz + root) / g, np.where(first, s0 + vxy * vz / g, end))
    fast = h.active & (vxy <= v_receive)
    with np.errstate(divide="ignore"):
        wide = np.where(high, _MARGIN + vxy * 1e-12 / root, _MARGIN)
    r_stop = h.v_roll * h.v_roll / (-2.0 * acc_roll)
    r_slow = np.maximum((h.v_roll * h.v_roll - v_receive * v_receive) / (-2.0 * acc_roll), 0.0)
    index = np.broadcast_to(np.arange(grid.shape[0])[:, None], vz.shape)
    keep_up, keep_down = fast & ~first, fast & (down < end)
    lo = np.concatenate([s0[keep_up], down[keep_down], h.s_roll + r_slow])
    hi = np.concatenate([up[keep_up], end[keep_down], h.s_roll + r_stop])
    at = np.concatenate([index[keep_up], index[keep_down], np.arange(grid.shape[0])])
    # Every hop's start and end too: rounding can leave a point between two hops in neither.
    bounds = np.concatenate([s0[h.active], end[h.active]])
    ends = np.concatenate([lo, hi, bounds])
    n_up, n_down, n_g = int(keep_up.sum()), int(keep_down.sum()), grid.shape[0]
    margin = np.concatenate(  # lo's, hi's, the bounds'
        [np.full(n_up, _MARGIN), wide[keep_down], np.full(n_g, _MARGIN), wide[keep_up]]
    )
    margin = np.concatenate([margin, np.full(n_down + n_g + bounds.shape[0], _MARGIN)])
    for x in (lo, hi, at, ends, margin):
        x.flags.writeable = False
    return lo, hi, at, ends, margin


def _grid_index(distance: FloatArray, physics: RealisticPhysics, chip: ChipModel) -> IndexArray:
    """:func:`_speed_index` by evaluating the flight at every grid speed (the definition)."""
    grid, h = _grid(chip)
    time, z, speed = chip.at_distance(grid, distance[..., None], physics.ball.acc_roll, h)
    ok = chip.reachable(h, time, z) & (speed <= physics.v_receive)
    out: IndexArray = np.where(ok.any(axis=-1), SPEEDS - 1 - np.argmax(ok[..., ::-1], axis=-1), -1)
    return out


def _speed_index(distance: FloatArray, physics: RealisticPhysics, chip: ChipModel) -> IndexArray:
    """The grid index of :func:`chip_speed` for each distance (-1: none), from :func:`_table`'s pieces.

    A distance within a piece end's margin is left to :func:`_grid_index` (rounding decides
    there), so the index is the grid's exactly.
    """
    lo, hi, at, ends, margin = _table(chip, physics.ball.acc_roll, physics.v_receive)
    dd = distance[..., None]
    out: IndexArray = np.where((dd >= lo) & (dd <= hi), at, -1).max(axis=-1, initial=-1)
    near = (np.abs(dd - ends) < margin).any(axis=-1)
    if near.any():
        out[near] = _grid_index(distance[near], physics, chip)
    return out


def chip_speed(distance: FloatArray, physics: RealisticPhysics, chip: ChipModel = CHIP) -> FloatArray:
    """The chip speed for each pass distance: the fastest on the grid that can be taken there (NaN: none).

    Taken: low enough (:meth:`~fuzzypass.physics.ChipModel.low`) and no faster along the ground
    than ``physics.v_receive``. Found from the pieces of ground distance where each grid speed
    can be taken (worked out once per chip model and physics), not by flying every grid speed.

    Example:
        >>> from fuzzypass.physics import RealisticPhysics
        >>> chip_speed(np.array([0.5, 4.0, 30.0]), RealisticPhysics()).round(3).tolist()
        [2.578, 5.156, nan]
    """
    grid, _ = _grid(chip)
    index = _speed_index(np.asarray(distance, dtype=float), physics, chip)
    out: FloatArray = np.where(index >= 0, grid[index], np.nan)
    return out


class _Ball(NamedTuple):
    """Chips of (S, k) passes: each one's vector ``ac`` (S, k, 2), length ``d``, grid speed ``at``."""

    ac: FloatArray
    d: FloatArray
    at: IndexArray


class _Flight(NamedTuple):
    """Chips over ground distances: the ball's time there, its ground speed, whether it is low."""

    time: FloatArray
    speed: FloatArray
    low: BoolArray


def _flight(chip: ChipModel, index: IndexArray, s: FloatArray, acc_roll: float) -> _Flight:
    """``(time, ground speed, low)`` (P, K) of the grid's chips ``index`` (P,) over distances ``s`` (P, K)."""
    h = Hops._make([x[..., None] for x in _hops_at(chip, index)])  # (H, P, 1): over the distances
    v = _grid(chip)[0].take(index)[:, None]
    t, z, speed = chip.at_distance(v, s, acc_roll, h, hop_axis=0)
    return _Flight(t, speed, chip.reachable(h, t, z, hop_axis=0))


def _dangers(
    a: FloatArray,
    o: FloatArray,
    ball: _Ball,
    p: RealisticPhysics,
    chip: ChipModel,
    flight: _Flight | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(S, k) line danger, receiver danger, the ball's time to the pass point and its ground speed there.

    ``flight``: the chips' :func:`_flight` over the samples (S, k, K) under ``p``, if made. An
    opponent's time to touch the ball grows with its distance, so the danger at each sample is
    the nearest opponent's: the opponents' distances are reduced to their minimum before any
    time is worked out.
    """
    ac, d, at = ball
    if flight is None:
        s = (d[..., None] * _FRACTIONS).reshape(-1, SAMPLES)
        flight = _Flight._make(
            x.reshape(*d.shape, SAMPLES) for x in _flight(chip, at.reshape(-1), s, p.ball.acc_roll)
        )
    t_s, v_s, low = flight
    low = low & _INSIDE  # the pass point is the receiver's (receiver danger)
    px, py = (a[:, None, None, i] + ac[:, :, None, i] * _FRACTIONS for i in (0, 1))  # (S, k, K) the samples
    ox, oy = (o[..., i].T[:, :, None, None] for i in (0, 1))  # (m, S, 1, 1): the opponents first
    dist = np.hypot(px - ox, py - oy)  # (m, S, k, K)
    near = np.fmin.reduce(dist, axis=0, initial=np.inf)  # (S, k, K) the nearest opponent (none: inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_o = p.opponent_time(near)
        ratio = np.where(t_o > 0.0, 3.0 * t_s / t_o, np.inf)
        line = np.where(low, ratio, 0.0).max(axis=2, initial=0.0)
        t_c, v_c, to_c = t_s[..., -1], v_s[..., -1], t_o[..., -1]
        recv = np.where(np.isinf(to_c), 0.0, np.where(to_c > 0.0, 3.0 * t_c / to_c, np.inf))
    return line, recv, t_c, v_c


def _near_teammates(
    a: FloatArray, team: FloatArray, own: IndexArray, ball: _Ball, r: float
) -> tuple[IndexArray, FloatArray]:
    """Standing teammates (receiver ``j != own[i]``) within ``r`` of chip ``i``'s line: the chips and where.

    Returns ``(q, s)``: each such pair's chip (flat) and five distances along it across the
    teammate's disk (q, 5), where :func:`_flight` tells whether the ball is low.
    """
    ac, d, _ = ball
    rx, ry = (team[..., i] - a[:, None, i] for i in (0, 1))  # (S, n): teammate j from the passer
    ax, ay = ac[..., 0, None], ac[..., 1, None]  # (S, k, 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (rx[:, None] * ax + ry[:, None] * ay) / d[..., None]  # (S, k, n)
        hh = np.abs(rx[:, None] * ay - ry[:, None] * ax) / d[..., None]
    mine = own[:, None] == np.arange(team.shape[1])
    near = (hh <= r) & (u + r >= 0.0) & (u - r <= d[..., None]) & ~mine  # NaN rows: False
    at = np.flatnonzero(near)  # the few teammates near a line
    q = at // near.shape[-1]
    w = np.sqrt(np.maximum(r * r - hh.reshape(-1).take(at) ** 2, 0.0))
    s = np.maximum(u.reshape(-1).take(at)[:, None] + w[:, None] * _ACROSS, 0.0)
    return q, np.minimum(s, d.reshape(-1).take(q)[:, None])  # (q, 5) along the chip, inside it


def _fly(
    a: FloatArray, b: FloatArray, own: IndexArray, ball: _Ball, ph: RealisticPhysics, chip: ChipModel
) -> tuple[_Flight, BoolArray]:
    """The chips' :func:`_flight` over their samples (S, k, K), and whether a teammate blocks each (S, k).

    One flight for the samples of every path and the points where a teammate is near a line
    (:func:`_near_teammates`; it blocks only where the ball is low there).
    """
    d, n = ball.d, ball.d.size
    q, s_b = _near_teammates(a, b, own, ball, ph.touch + TEAMMATE_MARGIN)
    s = np.zeros((n + q.shape[0], SAMPLES))
    s[:n], s[n:, : _ACROSS.shape[0]] = (d[..., None] * _FRACTIONS).reshape(n, SAMPLES), s_b
    flat = ball.at.reshape(-1)
    t, speed, low = _flight(chip, np.concatenate([flat, flat.take(q)]), s, ph.ball.acc_roll)
    hit = np.zeros(n, dtype=bool)
    hit[q[low[n:, : _ACROSS.shape[0]].any(axis=-1)]] = True
    samples = _Flight._make(x[:n].reshape(*d.shape, SAMPLES) for x in (t, speed, low))
    return samples, hit.reshape(d.shape)


def rate_chips(
    a: FloatArray,
    c: FloatArray,
    b: FloatArray,
    o: FloatArray,
    field: Field,
    flat_refused: NDArray[np.int8],
    model: PassModel,
    settings: PlanSettings,
    chip: ChipModel = CHIP,
    own: IndexArray | None = None,
) -> ChipArrays:
    """A chip to each pass point: its speed, inputs, grade and refusal, in one evaluation.

    Args:
        a: (S, 2) ball holders.
        c: (S, k, 2) the pass points, chip ``i`` to receiver ``own[i]``.
        b: (S, n, 2) the receivers (each may block the others' chips).
        o: (S, m, 2) opponents (NaN rows: absent).
        field: The field (the goal distance).
        flat_refused: (S, k) the flat pass's refusal code at ``c``.
        model: The pass model (the paper's four inputs).
        settings: The plan's settings; a physics that is not realistic gives no chips.
        chip: The chip model.
        own: (k,) each chip's receiver (``None``: ``0 .. n - 1``, one chip each).

    Example:
        >>> from fuzzypass.model import PAPER
        >>> a, c = np.zeros((1, 2)), np.array([[[4.0, 0.0]]])
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> r = rate_chips(a, c, c, np.array([[[0.6, 0.0]]]), FIELD_PRESETS["ssl-a"].field,
        ...                np.zeros((1, 1), np.int8), PAPER, PAPER.settings(physics="realistic"))
        >>> round(float(r.kick_speed[0, 0]), 3), int(r.refused[0, 0])
        (5.156, 0)
    """
    pending = [pending_chips(a, c, b, o, field, flat_refused, settings, chip, own)]
    out: ChipArrays = grade_pending(
        pending, functools.partial(model.grades, settings.system, compat=settings.compat)
    )[0]
    return out


def pending_chips(
    a: FloatArray,
    c: FloatArray,
    b: FloatArray,
    o: FloatArray,
    field: Field,
    flat_refused: NDArray[np.int8],
    settings: PlanSettings,
    chip: ChipModel = CHIP,
    own: IndexArray | None = None,
) -> Pending:
    """:func:`rate_chips` up to the evaluation: the chips' input rows, and what makes their arrays of them.

    The arguments are :func:`rate_chips`'s (the model aside); the planner grades these rows
    in one evaluation with the shot's (:func:`~fuzzypass.analysis.grade_pending`).

    Example:
        >>> from fuzzypass.model import PAPER
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> a, c = np.zeros((1, 2)), np.array([[[4.0, 0.0]]])
        >>> st = PAPER.settings(physics="realistic")
        >>> p = pending_chips(a, c, c, np.array([[[0.6, 0.0]]]), FIELD_PRESETS["ssl-a"].field,
        ...                   np.zeros((1, 1), np.int8), st)
        >>> p.rows.shape, round(float(p.finish(PAPER.grades(st.system, p.rows)).grade[0, 0]), 2)
        ((1, 4), 16.38)
    """
    ph = settings.physics
    s_n = c.shape[:2]
    own = np.arange(b.shape[1]) if own is None else own
    move = np.hypot(*(c - b[:, own]).transpose(2, 0, 1))  # to each chip's receiver
    if not isinstance(ph, RealisticPhysics):
        nan = np.full(s_n, np.nan)
        none = ChipArrays(c, move, np.full((*s_n, 4), np.nan), np.full(s_n, -np.inf), nan, nan, nan, nan,
                          np.full(s_n, UNREACHABLE, np.int8))  # fmt: skip
        return Pending(np.empty((0, 4)), lambda _: none)
    ac = c - a[:, None, :]
    d = np.hypot(ac[..., 0], ac[..., 1])
    index = _speed_index(d, ph, chip)
    ok = (index >= 0) & (flat_refused != DEFENSE_AREA) & (flat_refused != AREA_RUN)
    index = np.where(ok, index, SPEEDS - 1)  # the grid's last speed is v_max
    v, ball = _grid(chip)[0].take(index), _Ball(ac, d, index)
    nominal, blocked = _fly(a, b, own, ball, ph, chip)
    every = (ph, *corners_of(ph))
    rows = np.empty((len(every), *s_n, 4))  # (K, S, k, 4): the paper's four inputs
    rows[..., 0], rows[..., 3] = d, goal_distance(c, field.goal)
    rows[0, ..., 1], rows[0, ..., 2], t_nominal, receive = _dangers(a, o, ball, ph, chip, nominal)
    for k, p in enumerate(every[1:], start=1):  # a range's corners (at most two)
        rows[k, ..., 1], rows[k, ..., 2], _, _ = _dangers(a, o, ball, p, chip)
    ok &= ph.receiver_time(move) <= t_nominal
    blocked &= ok
    good = np.tile(ok.reshape(-1), len(every))
    flat_rows = rows.reshape(-1, 4)

    def finish(graded: FloatArray) -> ChipArrays:
        grades = np.full(flat_rows.shape[0], -np.inf)
        grades[good] = np.fmax(graded, -np.inf)
        g = grades.reshape(len(every), -1)
        kept = robust_pick(g) if len(every) > 1 else np.zeros(g.shape[1], dtype=np.intp)
        cols = np.arange(g.shape[1])
        grade, inputs = (
            g[kept, cols].reshape(s_n),
            rows.reshape(len(every), -1, 4)[kept, cols].reshape(*s_n, 4),
        )
        refused = np.where(ok, np.where(blocked, TEAMMATE, RATED), UNREACHABLE).astype(np.int8)
        return ChipArrays(
            point=c,
            move=move,
            inputs=np.where(ok[..., None], inputs, np.nan),
            grade=np.where(refused == RATED, grade, -np.inf),
            kick_speed=np.where(ok, v, np.nan),
            ball_time=np.where(ok, t_nominal, np.nan),
            receive_speed=np.where(ok, receive, np.nan),
            landing=np.where(ok, chip.first_landing(v), np.nan),
            refused=refused,
        )

    return Pending(flat_rows[good], finish)


def better_chips(both: ChipArrays) -> ChipArrays:
    """Each receiver's better chip of two: ``both`` holds ``2n`` chips, the first ``n`` win ties.

    Example:
        >>> from fuzzypass.model import PAPER
        >>> a, b = np.zeros((1, 2)), np.array([[[4.0, 0.0]]])
        >>> o, st = np.full((1, 1, 2), np.nan), PAPER.settings(physics="realistic")
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> c, fld = np.concatenate([b, b * 0.5], axis=1), FIELD_PRESETS["ssl-a"].field
        >>> two = rate_chips(a, c, b, o, fld,
        ...                  np.zeros((1, 2), np.int8), PAPER, st, own=np.array([0, 0]))
        >>> better_chips(two).point.tolist()
        [[[4.0, 0.0]]]
    """
    n = both.grade.shape[1] // 2
    take = both.grade[:, n:] > both.grade[:, :n]  # (S, n)
    values = {}
    for name in ChipArrays.__dataclass_fields__:  # nine arrays, not candidates
        x = getattr(both, name)
        values[name] = np.where(take.reshape(take.shape + (1,) * (x.ndim - 2)), x[:, n:], x[:, :n])
    return ChipArrays(**values)


def chip_options(
    chips: ChipArrays, row: int, ids: list[int], names: tuple[str, ...], physics: str, chip: ChipModel = CHIP
) -> tuple[ChipOption, ...]:
    """Scene ``row``'s chips as options, by grade then receiver id (no chip: left out).

    Example:
        >>> import fuzzypass
        >>> fuzzypass.plan(fuzzypass.random_scenario(0), chips=True).chip_options   # paper physics
        ()
    """
    code = chips.refused[row].tolist()
    grade = chips.grade[row].tolist()
    keep = sorted((i for i, k in enumerate(code) if k != UNREACHABLE), key=lambda i: (-grade[i], ids[i]))
    pts, move, inputs = chips.point[row].tolist(), chips.move[row].tolist(), chips.inputs[row].tolist()
    kick, t, vr, land = (
        getattr(chips, k)[row].tolist() for k in ("kick_speed", "ball_time", "receive_speed", "landing")
    )
    return tuple(
        _option(
            {
                "receiver": ids[i],
                "grade": grade[i],
                "pass_point": (pts[i][0], pts[i][1]),
                "move": move[i],
                "inputs": dict(zip(names, inputs[i], strict=True)),
                "kick_speed": kick[i],
                "ball_time": t[i],
                "receive_speed": vr[i],
                "angle": chip.angle,
                "landing": land[i],
                "physics": physics,
                "refused": {} if code[i] == RATED else {REFUSAL_KEYS[code[i]]: 1},
                "action": "chip",
            }
        )
        for i in keep
    )


def _option(values: dict[str, Any]) -> ChipOption:
    """A :class:`ChipOption` of every field's value, without ``__init__``'s cost (one a receiver)."""
    (obj := object.__new__(ChipOption)).__dict__.update(values)
    return obj
