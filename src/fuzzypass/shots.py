"""The shot option: a shot on goal rated by the pass system, the goal as a receiver that does not move.

A plan asked for shots (``plan(..., shots=True)``) rates one shot per scene beside
the passes, with the same fuzzy system and the same 0-20 grade, so the two compare:

- **Aim**: the centre (in angle, seen from the ball) of the widest open interval of the
  goal mouth. The mouth runs between the posts less a ball radius at each; every opponent
  (the goalkeeper too) in front of the goal line is a disk of robot radius + ball radius
  that shades the angles ``bearing +- asin(radius / distance)``. No open interval: no shot.
- **Kick**: the league's fastest, the physics' ``v_kick_max`` under realistic physics
  (capped there; a goal beyond that kick's reach: no shot), the paper's constant ball speed
  under the paper's.
- **Inputs** (the pass model's four): ``distance``, the shot's length but never less than
  :func:`free_distance`, the shortest distance at which the system grades a free pass to
  the goal best (the paper's system: 5 m, the start of "medium"). The pass rules rate a near
  pass lower because it gains little ground; a shot ends the move however short it is, so a
  2 m shot at an open goal must not grade below a 5 m one. Longer shots keep their length,
  and the line danger is the real shot's. The shot's ``length`` is reported beside it.
  ``line_danger`` as for a
  pass to the aim point (``3 * t_ball / t_opponent`` over the opponents whose foot on the line
  falls inside the shot), with that kick's ball times: the goalkeeper beside the line is what
  makes a shot at an open corner dangerous; ``receiver_danger`` 0, the universe's low end:
  nobody has to control the ball at the goal, and an opponent near the aim point is already
  on the line (it counts in line danger, and it shades the mouth); ``goal_distance`` 0, the
  ball ends in the goal. A :class:`~fuzzypass.physics.PhysicsRange` rates the shot at the
  nominal physics and its corners and keeps the robust grade, as for passes.
- **Rules** (:mod:`fuzzypass.pass_rules`): a teammate within the touch distance plus
  :data:`~fuzzypass.pass_rules.TEAMMATE_MARGIN` of the shot's line stops the ball: the shot is
  refused (``"refused": {"teammate": 1}``, grade ``-inf``, ``null`` in JSON). The defense-area
  rules are about receiving a ball; nobody receives a shot, so they do not apply.

Only models whose inputs are the paper's four rate shots (:func:`check_model`).

Example:
    >>> import fuzzypass
    >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 5.5, "y": 0},
    ...   {"id": 2, "x": -3, "y": 2}], "opponents": [{"id": 1, "x": -5, "y": -3}], "possessor": 1}''')
    >>> p = fuzzypass.plan(s, shots=True)
    >>> p.best_action.action, [round(v, 3) for v in p.shot.pass_point], round(p.shot.grade, 2)
    ('shot', [7.5, 0.0], 19.73)
"""

from __future__ import annotations

import functools
import threading
import weakref

import numpy as np

from fuzzypass.analysis import Pending, PlanSettings, grade_pending, input_ranges, robust_pick
from fuzzypass.features import require_paper_inputs
from fuzzypass.fuzzy import PassSystem
from fuzzypass.geometry import segments_blocked
from fuzzypass.model import PassModel
from fuzzypass.pass_rules import RATED, TEAMMATE, TEAMMATE_MARGIN, UNREACHABLE, radii
from fuzzypass.physics import BALL_RADIUS, PaperPhysics, Physics, RealisticPhysics, corners_of
from fuzzypass.plans import ShotArrays, frozen_value
from fuzzypass.util import FloatArray
from fuzzypass.world import Field, Speeds

__all__ = ["check_model", "free_distance", "open_aim", "pending_shots", "rate_shots", "shot_kick"]

#: Distances of :func:`free_distance`'s scan over the distance universe.
FREE_SCAN = 181

_FREE: dict[tuple[int, str], tuple[weakref.ref[PassSystem], float]] = {}
_FREE_LOCK = threading.Lock()


def check_model(model: PassModel) -> None:
    """Refuse a model whose inputs are not the paper's four (a shot's inputs are defined for those).

    Raises:
        ValueError: Naming the model and its inputs.

    Example:
        >>> from fuzzypass.model import PAPER
        >>> check_model(PAPER)
    """
    require_paper_inputs(model.name, model.input_names, "shots")


def free_distance(system: PassSystem, model: PassModel, compat: str = "matlab") -> float:
    """The shortest distance at which ``system`` grades a free pass into the goal best.

    The grade of ``(d, 0, 0, 0)`` (the other inputs at their universes' low ends, clipped) for
    :data:`FREE_SCAN` distances over the distance universe; the first maximum. Kept by the
    system's identity while it lives (a system is immutable).

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.model import PAPER
        >>> free_distance(fuzzypass.load_system("paper"), PAPER)
        5.0
    """
    key = (id(system), compat)
    item = _FREE.get(key)
    if item is not None and item[0]() is system:
        return item[1]
    ranges = input_ranges(system)
    rows = np.zeros((FREE_SCAN, ranges.shape[0]))
    rows[:] = ranges[:, 0]
    rows[:, 0] = np.linspace(ranges[0, 0], ranges[0, 1], FREE_SCAN)
    grades = np.fmax(model.grades(system, rows, compat), -np.inf)
    best = float(rows[int(np.argmax(grades)), 0])
    with _FREE_LOCK:
        if len(_FREE) > 256:
            for k in [k for k, (ref, _) in _FREE.items() if ref() is None]:
                del _FREE[k]
        _FREE[key] = (weakref.ref(system), best)
    return best


def open_aim(a: FloatArray, o: FloatArray, field: Field, reach: float) -> tuple[FloatArray, FloatArray]:
    """The aim point of each scene's shot and the angle of its open interval.

    The widest open angular interval of the goal mouth seen from ``a`` (its posts less a ball
    radius), opponents ``o`` shading ``bearing +- asin(reach / distance)`` (all of the half
    plane when touching); its centre, in angle, on the goal line. Opponents beyond the goal
    line (``x - reach >= half_length``) and absent ones (NaN rows) shade nothing. The intervals
    are merged by sorting them by their start and a running maximum of their ends: numpy over
    scenes and opponents, no loop.

    Args:
        a: (S, 2) ball holders.
        o: (S, m, 2) opponents (NaN rows: absent).
        field: The field (its goal line and mouth).
        reach: An opponent's shading radius, m (robot radius + ball radius).

    Returns:
        ``(aim (S, 2), width (S,))``: the aim point and the open interval's angle, radians;
        where nothing is open (or the ball is on or past the goal line) the aim is NaN and the
        width 0.

    Example:
        >>> from fuzzypass.world import FIELD_PRESETS
        >>> fld = FIELD_PRESETS["ssl-a"].field
        >>> aim, width = open_aim(np.array([[4.0, 0.0]]), np.array([[[5.9, 0.0]]]), fld, 0.111)
        >>> aim[0].round(3).tolist(), round(float(np.degrees(width[0])), 1)   # two equal gaps: the lower
        ([6.0, -0.481], 20.4)
    """
    hl, half_mouth = field.half_length, field.goal_width / 2.0 - BALL_RADIUS
    dx = hl - a[:, 0]  # (S,)
    with np.errstate(invalid="ignore", divide="ignore"):
        low = np.arctan2(-half_mouth - a[:, 1], dx)
        high = np.arctan2(half_mouth - a[:, 1], dx)
        rel = o - a[:, None, :]  # (S, m, 2)
        d = np.hypot(rel[..., 0], rel[..., 1])
        bearing = np.arctan2(rel[..., 1], rel[..., 0])
        half = np.where(d > reach, np.arcsin(np.minimum(reach / d, 1.0)), np.pi / 2)
        shades = np.isfinite(d) & (o[..., 0] - reach < hl)
    lo_, hi_ = low[:, None], high[:, None]
    start = np.where(shades, np.clip(bearing - half, lo_, hi_), lo_)  # (S, m); none: empty at low
    end = np.where(shades, np.clip(bearing + half, lo_, hi_), lo_)
    n_s, m = start.shape
    order = (
        np.argsort(start, axis=1) + (np.arange(n_s) * m)[:, None]
    )  # flat takes: cheaper than along an axis
    start, end = start.take(order), end.take(order)
    lefts = np.maximum.accumulate(np.concatenate([lo_, end], axis=1), axis=1)  # (S, m + 1)
    rights = np.concatenate([start, hi_], axis=1)
    gaps = rights - lefts
    pick = np.argmax(gaps, axis=1) + np.arange(n_s) * (m + 1)  # the widest, the first (lowest angle) on a tie
    width = gaps.take(pick)
    centre = 0.5 * (lefts.take(pick) + rights.take(pick))
    ok = (dx > 0.0) & (width > 0.0)
    aim = np.empty((n_s, 2))
    aim[:, 0], aim[:, 1] = hl, a[:, 1] + dx * np.tan(centre)
    aim[~ok] = np.nan
    return aim, np.where(ok, width, 0.0)


def shot_kick(physics: Physics, distance: FloatArray, speeds: Speeds) -> tuple[float, FloatArray, FloatArray]:
    """The shot's kick: speed, the ball's time to ``distance`` and its speed there.

    Realistic physics: ``v_kick_max`` (time ``inf`` and speed 0 beyond its reach); the paper's:
    the constant ball speed.

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> v, t, r = shot_kick(PHYSICS["realistic"], np.array([2.0]), Speeds())
        >>> v, round(float(t[0]), 3), round(float(r[0]), 3)
        (6.5, 0.333, 5.5)
    """
    if isinstance(physics, RealisticPhysics):
        v0 = physics.v_kick_max
        ok = distance <= physics.ball.reach(v0)
        with np.errstate(invalid="ignore"):
            time, speed = physics.ball.arrival(v0, np.where(ok, distance, 0.0))
        return v0, np.where(ok, time, np.inf), np.where(ok, speed, 0.0)
    v = speeds.ball
    return v, distance / v, np.full(distance.shape, v)


def _line_danger(
    a: FloatArray, aim: FloatArray, o: FloatArray, physics: Physics, speeds: Speeds, length: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(S,) the shot's line danger ``3 * t_ball / t_opponent`` (the pass model's, with the shot's kick).

    Also the kick over ``length`` (S,): :func:`shot_kick`'s ball time and speed there, under
    realistic physics from the same call of the ball model as the opponents' feet.
    """
    ac = aim - a  # (S, 2)
    l2 = (ac * ac).sum(axis=1)[:, None]
    norm = np.sqrt(l2)
    rel = o - a[:, None, :]  # (S, m, 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        dot = rel[..., 0] * ac[:, None, 0] + rel[..., 1] * ac[:, None, 1]
        cross = rel[..., 0] * ac[:, None, 1] - rel[..., 1] * ac[:, None, 0]
        counts = (dot > 0.0) & (dot <= l2)
        am, h = np.where(counts, dot / norm, 0.0), np.where(counts, np.abs(cross) / norm, 1.0)
        if isinstance(physics, PaperPhysics):
            t_ball, t_opp = physics.ball_time(am, speeds.ball), physics.robot_time(h, speeds.robot)
            _, time, speed = shot_kick(physics, length, speeds)
        else:
            _, t_all, v_all = shot_kick(physics, np.concatenate([am, length[:, None]], axis=1), speeds)
            t_ball, t_opp, time, speed = t_all[:, :-1], physics.opponent_time(h), t_all[:, -1], v_all[:, -1]
        ratio = np.where(t_opp > 0.0, 3.0 * t_ball / t_opp, np.inf)
    line: FloatArray = np.where(counts, ratio, 0.0).max(axis=1, initial=0.0)
    return line, time, speed


def rate_shots(
    a: FloatArray,
    o: FloatArray,
    team: FloatArray,
    field: Field,
    speeds: Speeds,
    model: PassModel,
    settings: PlanSettings,
) -> ShotArrays:
    """Each scene's shot: its aim, inputs, grade, kick and refusal, in one evaluation of the system.

    Args:
        a: (S, 2) ball holders.
        o: (S, m, 2) opponents (NaN rows: absent).
        team: (S, n, 2) the holder's teammates (each may block the shot).
        field: The field.
        speeds: The speeds (the paper's ball and robot speeds).
        model: The pass model (its inputs must be the paper's four).
        settings: The plan's settings (system, compat, physics).

    Returns:
        The :class:`~fuzzypass.plans.ShotArrays`; a scene without an open interval (or out of
        the kick's reach) has ``refused`` :data:`~fuzzypass.pass_rules.UNREACHABLE` (no shot
        option), one a teammate blocks :data:`~fuzzypass.pass_rules.TEAMMATE` (grade ``-inf``).

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.model import PAPER
        >>> s = fuzzypass.random_scenario(1, "ssl-a")
        >>> b = s.receivers[1][None]
        >>> shots = rate_shots(s.possessor_xy[None], s.opponent_xy[None], b, s.field, s.speeds,
        ...                    PAPER, PAPER.settings())
        >>> shots.grade.shape, shots.inputs.shape
        ((1,), (1, 4))
    """
    check_model(model)
    pending = pending_shots(a, o, team, field, speeds, model, settings)
    out: ShotArrays = grade_pending(
        [pending], functools.partial(model.grades, settings.system, compat=settings.compat)
    )[0]
    return out


def pending_shots(
    a: FloatArray,
    o: FloatArray,
    team: FloatArray,
    field: Field,
    speeds: Speeds,
    model: PassModel,
    settings: PlanSettings,
) -> Pending:
    """:func:`rate_shots` up to the evaluation: the shots' input rows and what makes their ``ShotArrays``.

    The arguments are :func:`rate_shots`'s (``model`` for :func:`free_distance`); the planner
    grades these rows in one evaluation with the chips' (:func:`~fuzzypass.analysis.grade_pending`).

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.model import PAPER
        >>> s, st = fuzzypass.random_scenario(1, "ssl-a"), PAPER.settings()
        >>> p = pending_shots(s.possessor_xy[None], s.opponent_xy[None], s.receivers[1][None], s.field,
        ...                   s.speeds, PAPER, st)
        >>> p.finish(PAPER.grades(st.system, p.rows)).grade.shape
        (1,)
    """
    ph = settings.physics
    _, touch = radii(ph)
    aim, width = open_aim(a, o, field, touch)
    distance = np.hypot(aim[:, 0] - a[:, 0], aim[:, 1] - a[:, 1])
    v0 = ph.v_kick_max if isinstance(ph, RealisticPhysics) else speeds.ball  # shot_kick's speed
    n_s = a.shape[0]
    every = (ph, *corners_of(ph))
    rows = np.zeros((len(every), n_s, 4))
    rows[..., 0] = np.maximum(distance, free_distance(settings.system, model, settings.compat))
    towards = np.where(np.isfinite(distance)[:, None], aim, a + 1.0)  # no aim: any line (not graded)
    rows[0, :, 1], ball_time, receive = _line_danger(a, towards, o, ph, speeds, distance)
    ok = np.isfinite(distance) & np.isfinite(ball_time)
    for k, p in enumerate(every[1:], start=1):  # a range's corners (at most two)
        rows[k, :, 1] = _line_danger(a, towards, o, p, speeds, distance)[0]
    flat = rows.reshape(-1, 4)
    good = np.tile(ok, len(every))

    def finish(graded: FloatArray) -> ShotArrays:
        grades = np.full(len(every) * n_s, -np.inf)
        grades[good] = np.fmax(graded, -np.inf)
        g = grades.reshape(len(every), n_s)
        kept = robust_pick(g) if len(every) > 1 else np.zeros(n_s, dtype=np.intp)
        grade, inputs = g[kept, np.arange(n_s)], rows[kept, np.arange(n_s)]
        inputs[~ok] = np.nan
        blocked = np.zeros(n_s, dtype=bool)
        if team.shape[1]:
            blocked = segments_blocked(
                a, aim[:, None, None, :], team, touch + TEAMMATE_MARGIN, skip_own=False
            )
            blocked = blocked.reshape(n_s, -1).any(axis=1) & ok
        refused = np.where(ok, np.where(blocked, TEAMMATE, RATED), UNREACHABLE).astype(np.int8)
        return frozen_value(
            ShotArrays,
            {
                "aim": aim,
                "length": np.where(ok, distance, np.nan),
                "open_angle": np.degrees(width),
                "inputs": inputs,
                "grade": np.where(refused == RATED, grade, -np.inf),
                "kick_speed": np.where(ok, v0, np.nan),
                "ball_time": np.where(ok, ball_time, np.nan),
                "receive_speed": np.where(ok, receive, np.nan),
                "refused": refused,
            },
        )

    return Pending(flat[good], finish)
