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

from fuzzypass.judge_rules import OUTCOME_NAMES
from fuzzypass.model import PassModel, get_model
from fuzzypass.physics import Physics, RealisticPhysics, resolve_physics
from fuzzypass.shot_judge import shot_speed, simulate_shots
from fuzzypass.simulate import PassResult, RobotRun
from fuzzypass.util import FloatArray, generator
from fuzzypass.world import Scenario

__all__ = ["ACTIONS", "PATH_STEP", "ActionResult", "simulate_shot"]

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
    """

    action: Literal["pass", "shot", "chip"] = "pass"
    kick_speed: float | None = None
    aim: tuple[float, float] | None = None
    path: tuple[Sample, ...] = ()
    stop_time: float | None = None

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
    who, mate = int(res.interceptor[0]), int(res.blocker[0])
    return ActionResult(
        outcome=OUTCOME_NAMES[int(res.outcome[0])],
        receiver=int(scenario.possessor),
        interceptor=int(scenario.opponent_ids[who]) if who >= 0 else None,
        time=end,
        point=(float(res.point[0, 0]), float(res.point[0, 1])),
        kick_error_deg=math.degrees(err),
        start=(float(a[0]), float(a[1])),
        velocity=(float(v[0]), float(v[1])),
        runs=_runs(scenario, None, res.opponent_times[0], end, where),
        seed=seed,
        physics=phys if isinstance(phys, RealisticPhysics) else None,
        blocker=int(scenario.team_ids[stand][mate]) if mate >= 0 else None,
        action="shot",
        kick_speed=v0,
        aim=(float(c[0]), float(c[1])),
    )
