"""The pass planner: the paper's static and dynamic analysis over a whole scene.

For every teammate of the ball holder, :func:`plan` rates the pass to where the
teammate stands (static analysis) and to every candidate reception point in the
region it reaches before the ball (dynamic analysis, the Apollonius disk), and
picks the best. All candidates of all receivers go through one batched
evaluation of the fuzzy system.

Every entry point takes ``physics=`` (:mod:`fuzzypass.physics`): ``None`` is
the scene's own (its file's ``"physics"`` object) or else the paper's. Under
realistic physics the dangers are the time form of :mod:`fuzzypass.timing`,
the reach region is found by bisection along rays from the receiver, and each
option carries its kick (speed, ball time, receive speed).

The planner asks the pass model for everything about a pass: the entry points
turn their keyword arguments into one :class:`~fuzzypass.analysis.PlanSettings`
(:meth:`~fuzzypass.model.PassModel.settings`), and :func:`decide_batch` asks the
model for the candidates, their inputs and grades, and the kicks; what it adds
is the choice (each receiver's best candidate, each scene's best receiver). The
answers are the values of :mod:`fuzzypass.plans`, named here too.

Example:
    >>> import fuzzypass
    >>> scene = fuzzypass.random_scenario(7)
    >>> p = plan(scene)
    >>> p.best.receiver in scene.team_ids, p.best.grade >= p.best.static_grade
    (True, True)
    >>> [o.grade for o in p.options] == sorted((o.grade for o in p.options), reverse=True)
    True
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.analysis import Pending, PlanSettings, grade_pending, robust_pick
from fuzzypass.chips import better_chips, pending_chips
from fuzzypass.chips import check_model as check_chip_model
from fuzzypass.fuzzy import PassSystem
from fuzzypass.model import PassModel, get_model
from fuzzypass.pass_rules import REFUSAL_KEYS, refusals
from fuzzypass.physics import Physics, corners_of
from fuzzypass.plans import (
    Decision,
    GradeMap,
    PassEvaluation,
    PassOption,
    Plan,
    ShotOption,
    frozen_value,
    plan_of,
)
from fuzzypass.shots import check_model, pending_shots
from fuzzypass.util import FloatArray, IndexArray, IntArray
from fuzzypass.world import Field, Scenario, SceneBatch

__all__ = [
    "Decision",
    "GradeMap",
    "PassEvaluation",
    "PassOption",
    "Plan",
    "ShotOption",
    "decide",
    "decide_batch",
    "evaluate_pass",
    "grade_map",
    "plan",
    "plan_many",
]


def plan(
    scenario: Scenario,
    system: PassSystem | None = None,
    dynamic: bool = True,
    radii: int | None = None,
    angles: int | None = None,
    *,
    compat: str = "matlab",
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    shots: bool = False,
    chips: bool = False,
) -> Plan:
    """Rate every pass of a scene and pick the best.

    Args:
        scenario: The scene.
        system: A fuzzy system with the model's inputs in order (for the
            paper's model: ``distance, line_danger, receiver_danger,
            goal_distance``); the model's default system when ``None``.
        dynamic: Run the dynamic analysis (candidates in the Apollonius disk).
        radii: Rings of candidates ``n_r`` (the model's default when ``None``).
        angles: Candidates per ring ``n_a`` (the model's default when ``None``).
        compat: Engine conventions (``matlab`` by default).
        model: The pass model (:data:`~fuzzypass.model.PAPER` when ``None``).
        physics: The pass physics, or its name; ``None``: the scene's own, else the paper's.
        shots: Rate a shot on goal too (:mod:`fuzzypass.shots`): the plan's JSON then has an
            ``"action"`` in every option, the shot among them, and ``best`` the best action.
        chips: Rate a chip to each receiver's pass point too (:mod:`fuzzypass.chips`; realistic
            physics only, none under the paper's): ``"action"`` in every option as with shots.

    Returns:
        The :class:`Plan`.

    Raises:
        ValueError: A system that does not fit the model, or negative counts.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": -4, "y": 0.5},
        ...   {"id": 2, "x": 1, "y": 2}], "opponents": [{"id": 1, "x": 3, "y": -1}],
        ...   "possessor": 1}''')
        >>> p = plan(s)
        >>> p.best.receiver, round(p.best.static_grade, 2), round(p.best.grade, 2)
        (2, 18.0, 18.0)
        >>> r = plan(s, physics="realistic").best
        >>> r.receiver, round(r.kick_speed, 2), round(r.ball_time, 2), round(r.receive_speed, 9)
        (2, 4.82, 1.76, 2.5)
    """
    m = get_model(model)
    settings = m.settings(
        system,
        dynamic=dynamic,
        radii=radii,
        angles=angles,
        compat=compat,
        physics=physics,
        scene_physics=scenario.physics,
    )
    d = decide_batch(SceneBatch.one(scenario), m, settings, shots=shots, chips=chips)
    return plan_of(d, 0, int(scenario.possessor), m, settings)


def plan_many(
    scenarios: Sequence[Scenario],
    system: PassSystem | None = None,
    *,
    dynamic: bool = True,
    radii: int | None = None,
    angles: int | None = None,
    compat: str = "matlab",
    model: PassModel | str | None = None,
    physics: Physics | str | Sequence[Physics | str | None] | None = None,
    shots: bool = False,
    chips: bool = False,
) -> list[Plan]:
    """:func:`plan` of many scenes at once: the same plans, in one batched evaluation per kind of scene.

    Scenes that share a field, speeds, physics and team sizes are planned
    together (:func:`decide`), which saves most of the fixed cost of a call; a
    recorded game's frames are such scenes. Each plan equals :func:`plan` of
    its scene (rows of a batch are evaluated independently).

    Args:
        scenarios: The scenes.
        system: As in :func:`plan`.
        dynamic: As in :func:`plan`.
        radii: As in :func:`plan`.
        angles: As in :func:`plan`.
        compat: As in :func:`plan`.
        model: As in :func:`plan`.
        physics: One physics for every scene, or one per scene (as in :func:`plan`).
        shots: As in :func:`plan`.
        chips: As in :func:`plan`.

    Returns:
        The plans, in the order of ``scenarios``.

    Example:
        >>> import fuzzypass
        >>> scenes = [fuzzypass.random_scenario(i) for i in range(3)]
        >>> [p.to_dict() for p in plan_many(scenes)] == [plan(s).to_dict() for s in scenes]
        True
    """
    m = get_model(model)
    base = m.settings(system, dynamic=dynamic, radii=radii, angles=angles, compat=compat)
    if isinstance(physics, Sequence) and not isinstance(physics, str):
        if len(physics) != len(scenarios):
            raise ValueError(f"physics: {len(physics)} given for {len(scenarios)} scenes")
        each = [base.for_scene(p, s.physics) for p, s in zip(physics, scenarios, strict=True)]
    else:
        each = [base.for_scene(physics, s.physics) for s in scenarios]
    groups: dict[tuple[Any, ...], list[int]] = {}
    for i, (s, settings) in enumerate(zip(scenarios, each, strict=True)):
        key = (
            s.field,
            s.speeds,
            s.preset,
            s.physics,
            settings.physics,
            s.team_ids.shape[0],
            s.opponent_ids.shape[0],
        )
        groups.setdefault(key, []).append(i)
    out: list[Plan | None] = [None] * len(scenarios)
    for members in groups.values():
        settings = each[members[0]]
        d = decide_batch(
            SceneBatch.of([scenarios[i] for i in members]), m, settings, shots=shots, chips=chips
        )
        for row, i in enumerate(members):
            out[i] = plan_of(d, row, int(scenarios[i].possessor), m, settings)
    return [p for p in out if p is not None]


def decide(
    scenes: SceneBatch,
    system: PassSystem | None = None,
    *,
    model: PassModel | str | None = None,
    dynamic: bool = True,
    radii: int | None = None,
    angles: int | None = None,
    compat: str = "matlab",
    physics: Physics | str | None = None,
    shots: bool = False,
    chips: bool = False,
) -> Decision:
    """The planner over many scenes of the same shape at once (what :func:`plan` runs).

    Receivers are in scene order; ``best`` breaks ties by the lower index, so
    with receivers in id order it is :func:`plan`'s choice.

    Args:
        scenes: The scenes (:class:`~fuzzypass.world.SceneBatch`).
        system: The fuzzy system (the model's default when ``None``).
        model: The pass model (:data:`~fuzzypass.model.PAPER` when ``None``).
        dynamic: Run the dynamic analysis.
        radii: Candidate rings (the model's default when ``None``).
        angles: Candidates per ring (the model's default when ``None``).
        compat: Engine conventions.
        physics: The pass physics, or its name; ``None``: the batch's own, else the paper's.
        shots: Rate each scene's shot on goal too (:attr:`Decision.shots`).
        chips: Rate a chip to each receiver's pass point too (:attr:`Decision.chips`).

    Returns:
        The :class:`Decision` arrays.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.random_scenario(0)
        >>> d = decide(SceneBatch.of([s]))
        >>> int(d.best_receiver()[0]) == fuzzypass.plan(s).best.receiver
        True
    """
    m = get_model(model)
    settings = m.settings(
        system,
        dynamic=dynamic,
        radii=radii,
        angles=angles,
        compat=compat,
        physics=physics,
        scene_physics=scenes.physics,
    )
    return decide_batch(scenes, m, settings, shots=shots, chips=chips)


@lru_cache(maxsize=64)
def _others(n: int) -> IndexArray:
    """(n, n - 1): row ``p`` lists ``0 .. n - 1`` but ``p``, in order (read-only)."""
    base = np.arange(n - 1)
    rows: IndexArray = base + (base >= np.arange(n)[:, None])
    rows.flags.writeable = False
    return rows


def decide_batch(
    scenes: SceneBatch, model: PassModel, settings: PlanSettings, *, shots: bool = False, chips: bool = False
) -> Decision:
    """The planner's kernel: :func:`decide` with the model and the settings already made.

    The passers pass to every teammate (in file order); the model gives the
    candidates of each receiver and rates them in one evaluation; each receiver's
    pass is its best candidate (ties: the smallest move), each scene's the best
    receiver (ties: the first), and the model gives the kick of each chosen pass.
    With ``shots``, each scene's shot on goal too (:func:`fuzzypass.shots.rate_shots`); with
    ``chips``, a chip to each receiver's chosen point (:func:`fuzzypass.chips.rate_chips`); the
    shot's and the chips' rows are graded in one evaluation (:func:`~fuzzypass.analysis.grade_pending`).
    Whole-batch array operations, no loop over scenes, receivers or candidates.

    Raises:
        ValueError: Negative candidate counts.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.model import PAPER
        >>> s = fuzzypass.random_scenario(0)
        >>> d = decide_batch(SceneBatch.one(s), PAPER, PAPER.settings())
        >>> int(d.best_receiver()[0]) == fuzzypass.plan(s).best.receiver
        True
    """
    if settings.radii < 0 or settings.angles < 0:
        raise ValueError(f"radii and angles must be >= 0, got {settings.radii} and {settings.angles}")
    if shots:
        check_model(model)
    if chips:
        check_chip_model(model)
    fld, speeds = scenes.field, scenes.speeds
    a, b, index, ids = _passers_and_receivers(scenes)
    cands = model.candidates(a, b, fld, speeds, settings)
    inputs, grades = model.rate(a, scenes.opponent_xy, cands, fld, speeds, settings)
    c2 = cands.xy
    n_s, n, n_c = grades.shape
    to_b = c2 - b.transpose(2, 0, 1)[..., None]  # (2, S, n, n_c)
    move = np.hypot(to_b[0], to_b[1])
    # Highest grade; among equal grades the smallest move.
    top = grades.max(axis=2, keepdims=True)
    choice = np.argmin(np.where(grades == top, move, np.inf), axis=2)
    grade = top[..., 0]
    chosen = c2.reshape(2, -1).take(choice + (np.arange(n_s * n) * n_c).reshape(n_s, n), axis=1)  # (2, S, n)
    kick, ball_time, receive, _ = model.kick(
        settings.physics, np.hypot(chosen[0] - a[:, 0, None], chosen[1] - a[:, 1, None]), speeds
    )
    return frozen_value(
        Decision,
        {
            "receivers": ids,
            "receiver_index": index,
            "candidates": cands.points,
            "valid": cands.valid,
            "inputs": inputs,
            "grades": grades,
            "move": move,
            "choice": choice,
            "grade": grade,
            "static_grade": grades[:, :, 0].copy(),
            "best": np.argmax(grade, axis=1),  # first maximum: the lower index
            "disks": cands.disks,
            "kick_speed": kick,
            "ball_time": ball_time,
            "receive_speed": receive,
            "regions": cands.regions,
            "refused": cands.refused,
            **_actions(a, b, scenes, chosen, choice, cands.refused, model, settings, shots, chips),
        },
    )


def _actions(
    a: FloatArray,
    b: FloatArray,
    scenes: SceneBatch,
    chosen: FloatArray,
    choice: IndexArray,
    refused: Any,
    model: PassModel,
    settings: PlanSettings,
    shots: bool,
    chips: bool,
) -> dict[str, Any]:
    """The decision's ``shots`` and ``chips`` (``None`` when not asked), all their rows in one evaluation."""
    if not (shots or chips):
        return {"shots": None, "chips": None}
    o, fld = scenes.opponent_xy, scenes.field
    pending = {}
    if shots:
        pending["shots"] = pending_shots(a, o, b, fld, scenes.speeds, model, settings)
    if chips:
        pending["chips"] = _chips(a, b, o, chosen, choice, fld, refused, settings)
    grades = functools.partial(model.grades, settings.system, compat=settings.compat)
    done = dict(zip(pending, grade_pending(list(pending.values()), grades), strict=True))
    if chips:
        done["chips"] = better_chips(done["chips"]) if choice.shape[0] else done["chips"]
    return {"shots": done.get("shots"), "chips": done.get("chips")}


def _chips(
    a: FloatArray,
    b: FloatArray,
    o: FloatArray,
    chosen: FloatArray,
    choice: IndexArray,
    fld: Field,
    refused: Any,
    settings: PlanSettings,
) -> Pending:
    """The chips to each receiver's spot and to its chosen point (``chosen`` (2, S, n)), to be graded.

    Their :class:`~fuzzypass.chips.ChipArrays` hold ``2n`` chips, the spots' first (for
    :func:`~fuzzypass.chips.better_chips`).
    """
    n = choice.shape[1]
    c = np.concatenate([b, chosen.transpose(1, 2, 0)], axis=1)  # (S, 2n, 2): the spots, the chosen points
    at = np.concatenate([np.zeros_like(choice), choice], axis=1)  # candidate 0 is the spot
    own = np.concatenate([np.arange(n)] * 2)
    rows = np.arange(choice.shape[0])[:, None]
    codes = np.zeros(at.shape, np.int8) if refused is None else refused[rows, own[None, :], at]
    return pending_chips(a, c, b, o, fld, codes, settings, own=own)


def _passers_and_receivers(scenes: SceneBatch) -> tuple[FloatArray, FloatArray, IndexArray, IntArray]:
    """Each scene's passer ``a`` (S, 2), its receivers ``b`` (S, n, 2), their rows and their ids (S, n).

    The receivers are everyone but the possessor, in file order; gathers are flat
    ``take``s (several times cheaper than fancy indexing on the small arrays of one frame).
    """
    team_ids, team_xy = scenes.team_ids, scenes.team_xy
    n_s, n_team = team_ids.shape
    pidx = (team_ids == scenes.possessor[:, None]).argmax(axis=1)
    index = _others(n_team)[pidx]  # (S, n) receivers in file order: everyone but the possessor
    points = team_xy.reshape(-1, 2)
    if n_s == 1:
        flat, a = index, points[pidx]
    else:
        start = np.arange(n_s) * n_team
        flat, a = index + start[:, None], points.take(pidx + start, axis=0)  # a: (S, 2)
    return a, points.take(flat, axis=0), index, team_ids.reshape(-1).take(flat)


def evaluate_pass(
    scenario: Scenario,
    receiver: int,
    pass_point: ArrayLike | None = None,
    system: PassSystem | None = None,
    *,
    compat: str = "matlab",
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
) -> PassEvaluation:
    """Grade one pass: to ``pass_point``, or to where ``receiver`` stands when ``None``.

    ``physics`` as in :func:`plan`. The grade is the system's for the pass whatever the rules
    say; ``refused`` names the rule of the game that refuses it (:mod:`fuzzypass.pass_rules`),
    so the planner would never choose it.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.random_scenario(3)
        >>> r = int(s.receivers[0][0])
        >>> e = evaluate_pass(s, r)
        >>> e.grade == plan(s).option(r).static_grade, e.move
        (True, 0.0)
        >>> e = evaluate_pass(s, r, physics="realistic")
        >>> e.grade == plan(s, physics="realistic").option(r).static_grade
        True
        >>> round(e.receive_speed, 9), e.reachable
        (2.5, True)
    """
    m = get_model(model)
    settings = m.settings(system, compat=compat, physics=physics, scene_physics=scenario.physics)
    ph = settings.physics
    ids, b = scenario.receivers
    hits = np.flatnonzero(ids == receiver)
    if hits.size == 0:
        raise ValueError(
            f"receiver: {receiver} is not a teammate of the possessor "
            f"(receivers: {', '.join(map(str, ids.tolist()))})"
        )
    bi = b[hits[0]]
    c = bi.copy() if pass_point is None else np.asarray(pass_point, dtype=float).reshape(2)
    if not np.all(np.isfinite(c)):
        raise ValueError(f"pass_point: {c.tolist()} is not finite")
    if not scenario.field.contains(c):
        raise ValueError(f"pass_point: ({c[0]:g}, {c[1]:g}) is off the field")
    a, o, fld, speeds = scenario.possessor_xy, scenario.opponent_xy, scenario.field, scenario.speeds
    raw = m.features_one(a, c[None, :], o, fld, speeds, ph)
    corners = corners_of(ph)
    if corners:  # the robust rating over the nominal physics and the corners
        more = [m.features_one(a, c[None, :], o, fld, speeds, p) for p in corners]
        rows = np.concatenate([raw, *more])  # (K, n_inputs), one evaluation
        every = m.grades(settings.system, rows, compat)
        kept = int(robust_pick(np.fmax(every, -np.inf)[:, None])[0])  # nothing fired (NaN) is -inf
        raw, grade = rows[kept : kept + 1], float(every[kept])
    else:
        grade = float(m.grades(settings.system, raw, compat)[0])
    clipped = m.clip(settings.system, raw)
    move = float(np.hypot(*(c - bi)))
    distance = float(np.hypot(*(c - a)))
    reach = m.in_reach(a, bi, c, scenario.speeds, ph)
    kick, ball_time, receive, _ = m.kick(ph, distance, scenario.speeds)
    points = np.broadcast_to(c, (1, b.shape[0], 1, 2))
    code = refusals(a[None], b[None], points, np.ones((1, b.shape[0], 1), bool), scenario.field, ph)
    rule = REFUSAL_KEYS.get(int(code[0, hits[0], 0]))
    return PassEvaluation(
        receiver=int(receiver),
        pass_point=(float(c[0]), float(c[1])),
        grade=grade,
        inputs=dict(zip(m.input_names, map(float, raw[0]), strict=True)),
        clipped=dict(zip(m.input_names, map(float, clipped[0]), strict=True)),
        move=move,
        reachable=bool(reach),
        kick_speed=float(kick),
        ball_time=float(ball_time),
        receive_speed=float(receive),
        physics=ph.name,
        refused=rule,
    )


def grade_map(
    scenario: Scenario,
    nx: int = 120,
    ny: int = 80,
    system: PassSystem | None = None,
    *,
    compat: str = "matlab",
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    jobs: int | None = None,
) -> GradeMap:
    """The heatmap of pass grades over the field (one batched evaluation); ``physics`` as in :func:`plan`.

    ``jobs``: threads of the evaluation of big grids (:func:`fuzzypass.parallel.evaluate_rows`).

    Example:
        >>> import fuzzypass
        >>> m = grade_map(fuzzypass.random_scenario(1), nx=12, ny=8)
        >>> m.grades.shape, bool(m.grades.min() >= 0 and m.grades.max() <= 20)
        ((8, 12), True)
    """
    if nx < 1 or ny < 1 or nx * ny > 4_000_000:
        raise ValueError(f"grid size must be between 1x1 and 4,000,000 cells, got {nx}x{ny}")
    m = get_model(model)
    settings = m.settings(system, compat=compat, physics=physics, scene_physics=scenario.physics)
    f = scenario.field
    xs = np.asarray((np.arange(nx) + 0.5) * (f.length / nx) - f.half_length, dtype=np.float64)
    ys = np.asarray((np.arange(ny) + 0.5) * (f.width / ny) - f.half_width, dtype=np.float64)
    pts = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    every: tuple[Physics, ...] = (settings.physics, *corners_of(settings.physics))  # a range: its corners too
    a, o = scenario.possessor_xy, scenario.opponent_xy
    inputs = np.concatenate([m.features_one(a, pts, o, f, scenario.speeds, p) for p in every])
    grades = m.grades(settings.system, inputs, compat, jobs=jobs).reshape(len(every), -1)
    if len(every) > 1:  # the robust rating (NaN, nothing fired, stays NaN)
        pick = robust_pick(np.fmax(grades, -np.inf))
        grades = np.take_along_axis(grades, pick[None], axis=0)
    return GradeMap(xs, ys, grades[0].reshape(ny, nx))
