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

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzypass.analysis import PlanSettings, robust_pick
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
from fuzzypass.util import FloatArray, IndexArray, finite_or_none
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


def chip_speed(distance: FloatArray, physics: RealisticPhysics, chip: ChipModel = CHIP) -> FloatArray:
    """The chip speed for each pass distance: the fastest on the grid that can be taken there (NaN: none).

    Taken: low enough (:meth:`~fuzzypass.physics.ChipModel.low`) and no faster along the ground
    than ``physics.v_receive``.

    Example:
        >>> from fuzzypass.physics import RealisticPhysics
        >>> chip_speed(np.array([0.5, 4.0, 30.0]), RealisticPhysics()).round(3).tolist()
        [2.578, 5.156, nan]
    """
    grid, h = _grid(chip)
    time, z, speed = chip.at_distance(grid, distance[..., None], physics.ball.acc_roll, h)
    ok = chip.reachable(h, time, z) & (speed <= physics.v_receive)
    last = SPEEDS - 1 - np.argmax(ok[..., ::-1], axis=-1)
    out: FloatArray = np.where(ok.any(axis=-1), grid[last], np.nan)
    return out


def _dangers(
    a: FloatArray, c: FloatArray, o: FloatArray, v: FloatArray, p: RealisticPhysics, chip: ChipModel
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(S, k) line danger, receiver danger, the ball's time to ``c`` and its ground speed there."""
    ac = c - a[:, None, :]
    d = np.hypot(ac[..., 0], ac[..., 1])
    acc = p.ball.acc_roll
    frac = np.arange(1, SAMPLES + 1) / SAMPLES  # inside the pass, and last the pass point
    s = d[..., None] * frac  # (S, k, K)
    h = chip.hops(v).widen()
    t_s, z_s, v_s = chip.at_distance(v, s, acc, h)
    low = chip.reachable(h, t_s, z_s)
    low[..., -1] = False  # the pass point is the receiver's (receiver danger)
    pts = a[:, None, None, :] + ac[:, :, None, :] * frac[:, None]  # (S, k, K, 2)
    rel = pts[:, :, None] - o[:, None, :, None, :]  # (S, k, m, K, 2)
    dist = np.hypot(rel[..., 0], rel[..., 1])
    present = np.isfinite(dist)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_o = p.opponent_time(np.where(present, dist, np.inf))
        ratio = np.where(t_o > 0.0, 3.0 * t_s[:, :, None] / t_o, np.inf)
        line = np.where(low[:, :, None] & present, ratio, 0.0).max(axis=(2, 3), initial=0.0)
        t_c, v_c = t_s[..., -1], v_s[..., -1]
        to_c = t_o[..., -1].min(axis=2, initial=np.inf)  # the nearest opponent is the quickest
        recv = np.where(np.isinf(to_c), 0.0, np.where(to_c > 0.0, 3.0 * t_c / to_c, np.inf))
    return line, recv, t_c, v_c


def _blocked(
    a: FloatArray,
    c: FloatArray,
    team: FloatArray,
    own: IndexArray,
    v: FloatArray,
    p: RealisticPhysics,
    chip: ChipModel,
) -> Any:
    """(S, k) whether a standing teammate (receiver ``j != own[i]``) is near a low part of chip ``i``."""
    ac = c - a[:, None, :]  # (S, n, 2)
    d = np.hypot(ac[..., 0], ac[..., 1])
    rel = team[:, None, :, :] - a[:, None, None, :]  # (S, 1, n, 2): teammate j from the passer
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (rel[..., 0] * ac[:, :, None, 0] + rel[..., 1] * ac[:, :, None, 1]) / d[..., None]  # (S, n, n)
        hh = np.abs(rel[..., 0] * ac[:, :, None, 1] - rel[..., 1] * ac[:, :, None, 0]) / d[..., None]
    r = p.touch + TEAMMATE_MARGIN
    mine = own[:, None] == np.arange(team.shape[1])
    near = (hh <= r) & (u + r >= 0.0) & (u - r <= d[..., None]) & ~mine  # NaN rows: False
    hit = np.zeros(near.shape, dtype=bool)
    si, ci, ti = np.nonzero(near)  # the few teammates near a line: gathered, checked, scattered back
    if si.size:
        w = np.sqrt(np.maximum(r * r - hh[si, ci, ti] ** 2, 0.0))
        s = np.clip(u[si, ci, ti, None] + w[:, None] * _ACROSS, 0.0, d[si, ci, None])  # (q, 5)
        vq = v[si, ci]
        h = chip.hops(vq).widen()
        t_s, z_s, _ = chip.at_distance(vq, s, p.ball.acc_roll, h)
        hit[si, ci, ti] = chip.reachable(h, t_s, z_s).any(axis=-1)
    return hit.any(axis=-1)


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
    ph = settings.physics
    s_n = c.shape[:2]
    own = np.arange(b.shape[1]) if own is None else own
    mine = b[:, own]
    move = np.hypot(c[..., 0] - mine[..., 0], c[..., 1] - mine[..., 1])
    nan = np.full(s_n, np.nan)
    if not isinstance(ph, RealisticPhysics):
        return ChipArrays(c, move, np.full((*s_n, 4), np.nan), np.full(s_n, -np.inf), nan, nan, nan, nan,
                          np.full(s_n, UNREACHABLE, np.int8))  # fmt: skip
    d = np.hypot(c[..., 0] - a[:, None, 0], c[..., 1] - a[:, None, 1])
    v = chip_speed(d, ph, chip)
    ok = np.isfinite(v) & (flat_refused != DEFENSE_AREA) & (flat_refused != AREA_RUN)
    v = np.where(ok, v, chip.v_max)
    every = (ph, *corners_of(ph))
    rows = np.empty((len(every), *s_n, 4))  # (K, S, k, 4): the paper's four inputs
    rows[..., 0], rows[..., 3] = d, goal_distance(c, field.goal)
    rows[0, ..., 1], rows[0, ..., 2], t_nominal, receive = _dangers(a, c, o, v, ph, chip)
    for k, p in enumerate(every[1:], start=1):  # a range's corners (at most two)
        rows[k, ..., 1], rows[k, ..., 2], _, _ = _dangers(a, c, o, v, p, chip)
    ok &= ph.receiver_time(move) <= t_nominal
    flat = rows.reshape(-1, 4)
    grades = np.full(flat.shape[0], -np.inf)
    good = np.tile(ok.reshape(-1), len(every))
    if good.any():
        grades[good] = np.fmax(model.grades(settings.system, flat[good], settings.compat), -np.inf)
    g = grades.reshape(len(every), -1)
    kept = robust_pick(g) if len(every) > 1 else np.zeros(g.shape[1], dtype=np.intp)
    cols = np.arange(g.shape[1])
    grade, inputs = g[kept, cols].reshape(s_n), rows.reshape(len(every), -1, 4)[kept, cols].reshape(*s_n, 4)
    blocked = _blocked(a, c, b, own, v, ph, chip) & ok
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
    kick, t, vr = (
        chips.kick_speed[row].tolist(),
        chips.ball_time[row].tolist(),
        chips.receive_speed[row].tolist(),
    )
    land = chips.landing[row].tolist()
    return tuple(
        ChipOption(
            receiver=ids[i],
            grade=grade[i],
            pass_point=(pts[i][0], pts[i][1]),
            move=move[i],
            inputs=dict(zip(names, inputs[i], strict=True)),
            kick_speed=kick[i],
            ball_time=t[i],
            receive_speed=vr[i],
            angle=chip.angle,
            landing=land[i],
            physics=physics,
            refused={} if code[i] == RATED else {REFUSAL_KEYS[code[i]]: 1},
        )
        for i in keep
    )
