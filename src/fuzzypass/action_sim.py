"""One shot or one chip kicked, for the page's playback: :func:`simulate_pass`'s answer for the other actions.

A pass is kicked by :func:`fuzzypass.simulate.simulate_pass`; a shot and a chip are kicked here,
each judged by its batch judge with one kick (no second judge): :func:`simulate_shot` by
:func:`fuzzypass.shot_judge.simulate_shots` (outcomes ``goal``, ``intercepted`` (saved),
``blocked``, ``out`` (wide), ``stopped``), :func:`simulate_chip` by
:func:`fuzzypass.chip_judge.simulate_chips` (a pass's outcomes; opponents touch the ball only
where it is low). The kick error is drawn as :func:`~fuzzypass.simulate.simulate_pass` draws
it: one normal draw of the same seed, so a seed gives the same error to every action.

The answer is an :class:`ActionResult`, a :class:`~fuzzypass.simulate.PassResult` with the
action's name, its kick speed, the shot's aim and the chip's flight as samples
``(t, x, y, z)`` (the page plays the chip's height and bounces from them, with no chip model
of its own).

Example:
    >>> import fuzzypass
    >>> s = fuzzypass.Scenario.from_json('''{"field": "ssl-a", "team": [{"id": 1, "x": 4, "y": 0},
    ...   {"id": 2, "x": -3, "y": 2}], "opponents": [{"id": 1, "x": -5, "y": -3}], "possessor": 1}''')
    >>> r = simulate_shot(s, (6, 0), rng=0)
    >>> r.outcome, r.action, r.to_dict()["receiver"], r.to_dict()["aim"]
    ('goal', 'shot', None, [6.0, 0.0])
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.chip_judge import simulate_chips
from fuzzypass.chips import CHIP, chip_speed
from fuzzypass.judge_rules import OUTCOME_NAMES
from fuzzypass.model import PassModel, get_model
from fuzzypass.physics import ChipModel, Physics, RealisticPhysics, resolve_physics
from fuzzypass.shot_judge import shot_speed, simulate_shots
from fuzzypass.simulate import KickOutcomes, PassResult, RobotRun
from fuzzypass.util import BoolArray, FloatArray, generator
from fuzzypass.world import Scenario

__all__ = [
    "ACTIONS",
    "MAX_PATH_SAMPLES",
    "PATH_STEP",
    "ActionResult",
    "chip_path",
    "simulate_chip",
    "simulate_shot",
]

#: The actions the page can send.
ACTIONS = ("pass", "shot", "chip")
#: Seconds between the chip flight's samples (at most :data:`MAX_PATH_SAMPLES` of them; the bounces besides).
PATH_STEP = 0.02
#: The most samples of a chip's flight.
MAX_PATH_SAMPLES = 1000

Sample = tuple[float, float, float, float]


@dataclass(frozen=True)
class ActionResult(PassResult):
    """One kicked action: a :class:`~fuzzypass.simulate.PassResult` and what the action adds.

    For a shot, ``receiver`` is the shooter's id (nobody receives a shot; ``null`` in the JSON)
    and ``outcome`` may be ``"goal"``.

    Attributes:
        action: ``"shot"`` or ``"chip"`` (``"pass"`` for a pass).
        kick_speed: The kick speed, m/s: the shot's (:func:`~fuzzypass.shot_judge.shot_speed`), the chip's.
        aim: The shot's aim ``(x, y)`` (``None`` for a chip).
        path: The chip's flight, ``(t, x, y, z)`` samples from the kick to ``time`` (empty for a shot).
        stop_time: When the chip would come to rest untouched, s (``None`` for a shot).
        low_height: A chip's ball at most this high (m) can be touched: the chip model's robot height.
    """

    action: Literal["pass", "shot", "chip"] = "pass"
    kick_speed: float | None = None
    aim: tuple[float, float] | None = None
    path: tuple[Sample, ...] = ()
    stop_time: float | None = None
    low_height: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """:meth:`PassResult.to_dict` with ``"action"``, ``"kick_speed"``, and ``"aim"`` or ``"path"``."""
        out = super().to_dict()
        out["action"] = self.action
        out["kick_speed"] = self.kick_speed
        if self.action == "shot":
            out["receiver"] = None
        if self.aim is not None:
            out["aim"] = [self.aim[0], self.aim[1]]
        if self.path:
            out["path"] = [list(p) for p in self.path]
            out["low_height"] = self.low_height
        return out


def _kick_error(
    rng: int | np.random.Generator, sigma_deg: float | None, model: PassModel | str | None
) -> tuple[float, int | None]:
    """One direction error, radians, drawn as :func:`~fuzzypass.simulate.simulate_pass` draws it; the seed.

    The seed is ``None`` when ``rng`` is a Generator.
    """
    sigma = get_model(model).kick_sigma_deg if sigma_deg is None else sigma_deg
    if not math.isfinite(sigma) or sigma < 0:
        raise ValueError("kick_sigma_deg must be finite and >= 0")
    seed = int(rng) if isinstance(rng, int | np.integer) and not isinstance(rng, bool) else None
    err = generator(rng).normal(0.0, math.radians(float(sigma) + 0.0), size=1)
    return float(err[0]), seed


def _point(value: ArrayLike, name: str) -> FloatArray:
    """``value`` as a finite (2,) point (a ``ValueError`` naming it otherwise)."""
    p = np.asarray(value, dtype=float).reshape(-1)
    if p.shape != (2,) or not np.all(np.isfinite(p)):
        raise ValueError(f"{name}: expected a finite point (x, y)")
    return p


def _runs(
    scenario: Scenario,
    receiver: tuple[int, FloatArray, float] | None,
    opponent_times: FloatArray,
    end: float,
    where: Callable[[float], FloatArray],
) -> tuple[RobotRun, ...]:
    """Every robot that runs: the receiver (if any) and every opponent, each toward where it meets the ball.

    ``where(t)`` is the ball's ground point ``t`` s after the kick; a robot that never reaches
    the ball heads for where the ball is at ``end``.
    """

    def run(side: Literal["team", "opponents"], rid: int, xy: FloatArray, reach: float) -> RobotRun:
        hit = math.isfinite(reach)
        target = where(reach if hit else end)
        return RobotRun(side, rid, (float(xy[0]), float(xy[1])), (float(target[0]), float(target[1])),
                        reach if hit else None)  # fmt: skip

    out = [] if receiver is None else [run("team", *receiver)]
    opp = zip(scenario.opponent_ids.tolist(), scenario.opponent_xy, opponent_times.tolist(), strict=True)
    out.extend(run("opponents", int(oid), oxy, float(t)) for oid, oxy, t in opp)
    return tuple(out)


def _outcome(
    res: KickOutcomes, scenario: Scenario, stand: BoolArray, a: FloatArray, err: float
) -> dict[str, Any]:
    """The fields of an :class:`ActionResult` that one judged kick (row 0 of ``res``) gives, by name."""
    who, mate = int(res.interceptor[0]), int(res.blocker[0])
    v = res.velocity[0]
    return {
        "outcome": OUTCOME_NAMES[int(res.outcome[0])],
        "interceptor": int(scenario.opponent_ids[who]) if who >= 0 else None,
        "time": float(res.time[0]),
        "point": (float(res.point[0, 0]), float(res.point[0, 1])),
        "kick_error_deg": math.degrees(err),
        "start": (float(a[0]), float(a[1])),
        "velocity": (float(v[0]), float(v[1])),
        "blocker": int(scenario.team_ids[stand][mate]) if mate >= 0 else None,
    }


def simulate_shot(
    scenario: Scenario,
    aim: ArrayLike | None,
    rng: int | np.random.Generator,
    *,
    kick_sigma_deg: float | None = None,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
) -> ActionResult:
    """Kick one shot at ``aim`` and see what happens (:func:`~fuzzypass.shot_judge.simulate_shots`).

    Args:
        scenario: The scene (its possessor shoots at the goal at ``+x``).
        aim: Where the shot is aimed, ``(x, y)`` (the plan's shot's ``pass_point``); ``None``:
            the middle of the goal mouth.
        rng: A seed or a numpy Generator (the kick error is drawn from it).
        kick_sigma_deg: Standard deviation of the direction error (the model's default when ``None``).
        model: The pass model (its kick error).
        physics: The physics or its name, as in :func:`~fuzzypass.simulate.simulate_pass`.

    Returns:
        The :class:`ActionResult`: every opponent runs, every teammate stands (and may block).

    Raises:
        ValueError: A bad aim or kick error.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.Scenario.from_json('''{"field": "ssl-a", "team": [{"id": 1, "x": 4, "y": 0},
        ...   {"id": 2, "x": 0, "y": 3}], "opponents": [{"id": 7, "x": 5.85, "y": 0}], "possessor": 1}''')
        >>> r = simulate_shot(s, (6, 0), rng=1, physics="realistic")
        >>> r.outcome, r.interceptor, r.kick_speed
        ('intercepted', 7, 6.5)
    """
    field = scenario.field
    c = np.array([field.half_length, 0.0]) if aim is None else _point(aim, "aim")
    err, seed = _kick_error(rng, kick_sigma_deg, model)
    a = scenario.possessor_xy
    phys = resolve_physics(physics, scenario.physics)
    stand = scenario.team_ids != scenario.possessor
    mates = scenario.team_xy[stand]
    o = scenario.opponent_xy
    res = simulate_shots(a, c, o, field, scenario.speeds, [err], physics=phys, teammates=mates)
    v0 = shot_speed(phys, scenario.speeds)
    v = res.velocity[0]
    u = v / v0
    ball = phys.ball if isinstance(phys, RealisticPhysics) else None

    def where(t: float) -> FloatArray:  # the ball's point t s after the kick
        out: FloatArray = a + (v * t if ball is None else u * float(ball.distance(v0, t)))
        return out

    end = float(res.time[0])
    return ActionResult(
        **_outcome(res, scenario, stand, a, err),
        receiver=int(scenario.possessor),
        runs=_runs(scenario, None, res.opponent_times[0], end, where),
        seed=seed,
        physics=phys if isinstance(phys, RealisticPhysics) else None,
        action="shot",
        kick_speed=v0,
        aim=(float(c[0]), float(c[1])),
    )


def chip_path(
    a: ArrayLike, u: ArrayLike, speed: float, end: float, acc_roll: float, chip: ChipModel = CHIP
) -> FloatArray:
    """A chip's flight from ``a`` along the unit ``u`` up to ``end`` s as ``(t, x, y, z)`` samples.

    Every :data:`PATH_STEP` s (a longer step when more than :data:`MAX_PATH_SAMPLES` would be
    needed), every bounce before ``end`` (the ball on the ground there), and ``end``.

    Returns:
        (N, 4) samples, ``t`` ascending from 0 to ``end``.

    Example:
        >>> p = chip_path([0.0, 0.0], [1.0, 0.0], 4.5, 1.0, -0.35)
        >>> p.shape, p[0].tolist(), round(float(p[:, 3].max()), 3), float(p[-1, 0])
        ((52, 4), [0.0, 0.0, 0.0, 0.0], 0.516, 1.0)
    """
    end = max(float(end), 0.0)
    step = max(PATH_STEP, end / (MAX_PATH_SAMPLES - 1))
    h = chip.hops(speed)
    bounces = h.t0[h.active & (h.t0 > 0.0) & (h.t0 < end)]
    t = np.unique(np.concatenate([np.arange(0.0, end, step), bounces, [end]]))
    s, z = chip.position(speed, t, acc_roll)
    xy = np.asarray(a, dtype=float) + s[:, None] * np.asarray(u, dtype=float)
    out: FloatArray = np.column_stack([t, xy, z])
    return out


def _chip_kick(
    scenario: Scenario,
    receiver: int,
    point: ArrayLike | None,
    speed: float | None,
    physics: Physics | str | None,
    chip: ChipModel,
) -> tuple[RealisticPhysics, FloatArray, FloatArray, float]:
    """A chip's checked physics, the receiver's spot, the aim point and the speed (:func:`simulate_chip`)."""
    phys = resolve_physics(physics, scenario.physics)
    if not isinstance(phys, RealisticPhysics):
        raise ValueError(f"action: the {phys.name}'s physics has no chip (only realistic physics)")
    ids, b = scenario.receivers
    hit = np.flatnonzero(ids == receiver)
    if hit.size == 0:
        raise ValueError(f"receiver: {receiver} is not a teammate of the possessor")
    bi = b[hit[0]]
    c = bi if point is None else _point(point, "pass_point")
    a = scenario.possessor_xy
    v0 = float(chip_speed(np.array([np.hypot(*(c - a))]), phys, chip)[0]) if speed is None else float(speed)
    if not 0.0 < v0 <= chip.v_max:  # NaN too: no chip can be taken there
        raise ValueError(f"kick_speed: {v0:g} must be in (0, {chip.v_max:g}] m/s (no chip is taken there)")
    return phys, bi, c, v0


def simulate_chip(
    scenario: Scenario,
    receiver: int,
    point: ArrayLike | None,
    speed: float | None,
    rng: int | np.random.Generator,
    *,
    kick_sigma_deg: float | None = None,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    chip: ChipModel = CHIP,
) -> ActionResult:
    """Chip the ball once to ``receiver`` and see what happens (:func:`~fuzzypass.chip_judge.simulate_chips`).

    Args:
        scenario: The scene.
        receiver: The teammate the chip is for.
        point: Where the chip is aimed (the plan's chip's ``pass_point``); ``None``: the receiver's spot.
        speed: The chip speed, m/s, in ``(0, chip.v_max]``; ``None``: the planner's for the
            distance (:func:`~fuzzypass.chips.chip_speed`).
        rng: A seed or a numpy Generator (the kick error is drawn from it).
        kick_sigma_deg: Standard deviation of the direction error (the model's default when ``None``).
        model: The pass model (its kick error).
        physics: Realistic physics or its name, as in :func:`~fuzzypass.simulate.simulate_pass`.
        chip: The chip model.

    Returns:
        The :class:`ActionResult` with the flight (:func:`chip_path`) up to the end: the receiver
        and every opponent run, the other teammates stand.

    Raises:
        ValueError: Not realistic physics (the paper's has no chip), a receiver that is no
            teammate, a bad point, speed or kick error.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.Scenario.from_json('''{"field": "ssl-a", "team": [{"id": 1, "x": -3, "y": 0},
        ...   {"id": 2, "x": 1, "y": 0}], "opponents": [{"id": 1, "x": -2.4, "y": 0}], "possessor": 1}''')
        >>> r = simulate_chip(s, 2, (1, 0), None, rng=0, physics="realistic")
        >>> r.outcome, r.kick_speed, round(max(p[3] for p in r.path), 2)
        ('completed', 5.15625, 0.68)
    """
    phys, bi, c, v0 = _chip_kick(scenario, receiver, point, speed, physics, chip)
    a = scenario.possessor_xy
    err, seed = _kick_error(rng, kick_sigma_deg, model)
    stand = (scenario.team_ids != scenario.possessor) & (scenario.team_ids != receiver)
    o, mates = scenario.opponent_xy, scenario.team_xy[stand]
    res = simulate_chips(a, c, v0, bi, o, scenario.field, [err], physics=phys, teammates=mates, chip=chip)
    v = res.velocity[0]
    u = v / np.hypot(*v)
    acc = phys.ball.acc_roll

    def where(t: float) -> FloatArray:  # the ball's ground point t s after the kick
        s, _ = chip.position(v0, t, acc)
        out: FloatArray = a + u * float(s)
        return out

    end = float(res.time[0])
    h, path = chip.hops(v0), chip_path(a, u, v0, end, acc, chip)
    me = (int(receiver), bi, float(res.receiver_time[0]))
    return ActionResult(
        **_outcome(res, scenario, stand, a, err),
        receiver=int(receiver),
        runs=_runs(scenario, me, res.opponent_times[0], end, where),
        seed=seed,
        physics=phys,
        action="chip",
        kick_speed=v0,
        path=tuple((t, x, y, z) for t, x, y, z in path.tolist()),
        stop_time=float(h.t_roll + h.v_roll / -acc),
        low_height=chip.height,
    )
