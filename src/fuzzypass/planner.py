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

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.fuzzy import FuzzySystem, load_system
from fuzzypass.geometry import (
    apollonius_disk,
    check_apollonius_k,
    clip_inputs,
    disk_candidates,
    input_columns,
    inputs_by_pass,
    inside_by_axis,
)
from fuzzypass.model import PassModel, get_model
from fuzzypass.physics import PaperPhysics, Physics, RealisticPhysics, resolve_physics
from fuzzypass.timing import kick_of, reach_candidates, reaches
from fuzzypass.util import BoolArray, FloatArray, IndexArray, IntArray, finite_or_none
from fuzzypass.world import Scenario, SceneBatch

__all__ = [
    "Decision",
    "GradeMap",
    "PassEvaluation",
    "PassOption",
    "Plan",
    "decide",
    "evaluate_pass",
    "grade_map",
    "plan",
    "plan_many",
]

_T = TypeVar("_T")


def _setup(
    system: FuzzySystem | None, model: PassModel | str | None
) -> tuple[FuzzySystem, PassModel, tuple[float, float]]:
    """The system (the model's default when ``None``), the model, and the grade range; checked."""
    m = get_model(model)
    s = load_system(m.default_system) if system is None else system
    return s, m, m.check(s)


def _physics(physics: Physics | str | None, scene: Scenario | SceneBatch) -> Physics:
    """The physics to plan with (:func:`~fuzzypass.physics.resolve_physics` with the scene's own)."""
    return resolve_physics(physics, getattr(scene, "physics", None))


@dataclass(frozen=True)
class PassOption:
    """The planner's answer for one receiver.

    Attributes:
        receiver: The teammate's id.
        grade: The dynamic grade (the static one with the dynamic analysis off).
        static_grade: The grade of the pass to where the receiver stands.
        pass_point: ``(x, y)`` where the ball is played.
        move: How far the receiver moves to reach it, ``|BC|``.
        inputs: The unclipped inputs of the chosen pass point, by the model's input names.
        kick_speed: The kick speed, m/s (the paper's physics: the constant ball speed).
        ball_time: The ball's travel time to the pass point, s (the paper's: ``|AC| / v_ball``).
        receive_speed: The ball's speed on arrival, m/s (the paper's: the ball speed).
        physics: The name of the physics planned with.
    """

    receiver: int
    grade: float
    static_grade: float
    pass_point: tuple[float, float]
    move: float
    inputs: dict[str, float]
    kick_speed: float = float("nan")
    ball_time: float = float("nan")
    receive_speed: float = float("nan")
    physics: str = "paper"

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``pass-model.md`` ("Plan output").

        The kick (``kick_speed``, ``ball_time``, ``receive_speed``) is written
        under realistic physics only: the paper-physics JSON stays what it was.
        """
        out: dict[str, Any] = {
            "receiver": self.receiver,
            "grade": finite_or_none(self.grade),
            "static_grade": finite_or_none(self.static_grade),
            "pass_point": [self.pass_point[0], self.pass_point[1]],
            "move": self.move,
            "inputs": {k: finite_or_none(v) for k, v in self.inputs.items()},
        }
        if self.physics != "paper":
            out["kick_speed"] = finite_or_none(self.kick_speed)
            out["ball_time"] = finite_or_none(self.ball_time)
            out["receive_speed"] = finite_or_none(self.receive_speed)
        return out


@dataclass(frozen=True)
class Plan:
    """A decision for one scene.

    Attributes:
        possessor: Id of the ball holder.
        options: One :class:`PassOption` per teammate, best first.
        dynamic: Whether the dynamic analysis ran.
        receivers: (n,) receiver ids in scene order (the arrays below follow it).
        candidates: (n, n_cand, 2) every candidate pass point (index 0 is ``B``).
        valid: (n, n_cand) candidates on the field.
        candidate_grades: (n, n_cand) their grades (``-inf`` where not valid).
        disks: (n, 3) each receiver's Apollonius disk: centre x, centre y, radius (under
            realistic physics: the circle about the mean of the region's edge points through
            the farthest of them, which holds every edge point).
        grade_range: The system's grade range ``(low, high)``.
        model: The pass model planned with.
        physics: The physics planned with.
        regions: (n, n_a, 2) under realistic physics the edge of each receiver's reach region
            along the candidate rays; ``None`` under the paper's (the disks are exact).
    """

    possessor: int
    options: tuple[PassOption, ...]
    dynamic: bool
    receivers: IntArray = field(repr=False)
    candidates: FloatArray = field(repr=False)
    valid: BoolArray = field(repr=False)
    candidate_grades: FloatArray = field(repr=False)
    disks: FloatArray = field(repr=False)
    grade_range: tuple[float, float]
    model: PassModel = field(repr=False)
    physics: Physics = field(default=PaperPhysics(), repr=False)
    regions: FloatArray | None = field(default=None, repr=False)

    @property
    def best(self) -> PassOption:
        """The best pass: highest grade, ties to the lower id."""
        return self.options[0]

    def option(self, receiver: int) -> PassOption:
        """The option of one receiver (``KeyError`` if it is not a receiver)."""
        for o in self.options:
            if o.receiver == receiver:
                return o
        raise KeyError(f"robot {receiver} is not a receiver in this plan")

    def to_dict(self) -> dict[str, Any]:
        """Exactly the plan JSON of ``pass-model.md``: possessor, best, options (best first)."""
        options = [o.to_dict() for o in self.options]
        return {"possessor": self.possessor, "best": options[0], "options": options}


def plan(
    scenario: Scenario,
    system: FuzzySystem | None = None,
    dynamic: bool = True,
    radii: int | None = None,
    angles: int | None = None,
    *,
    compat: str = "matlab",
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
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
    sys_, m, grade_range = _setup(system, model)
    ph = _physics(physics, scenario)
    d = _decide(SceneBatch.one(scenario), sys_, m, dynamic, radii, angles, compat, ph)
    return _plan_of(d, 0, int(scenario.possessor), dynamic, grade_range, m, ph)


def _frozen(cls: type[_T], values: dict[str, Any]) -> _T:
    """An instance of the frozen dataclass ``cls`` with these field values (all of them).

    What its ``__init__`` does for a class without defaults to fill in or ``__post_init__``,
    at a fraction of the cost: the planner builds a few of these per frame.
    """
    obj = object.__new__(cls)
    obj.__dict__.update(values)
    return obj


def _plan_of(
    d: Decision,
    row: int,
    possessor: int,
    dynamic: bool,
    grade_range: tuple[float, float],
    m: PassModel,
    ph: Physics,
) -> Plan:
    """Scene ``row`` of a decision as a :class:`Plan`."""
    ids = d.receivers[row]
    cand = d.candidates[row]
    n, n_c = cand.shape[:2]
    order = np.lexsort((ids, -d.grade[row])).tolist()  # grade descending, then lower id
    at = d.choice[row] + np.arange(n) * n_c  # each receiver's chosen candidate, flat
    # Python numbers once per array, not one numpy scalar per value (the fixed cost of a frame).
    id_list, grade, static = ids.tolist(), d.grade[row].tolist(), d.static_grade[row].tolist()
    points, move = cand.reshape(-1, 2).take(at, axis=0).tolist(), d.move[row].reshape(-1).take(at).tolist()
    inputs = d.inputs[row].reshape(n * n_c, -1).take(at, axis=0).tolist()
    names = m.input_names
    kick, ball_time = d.kick_speed[row].tolist(), d.ball_time[row].tolist()
    receive = d.receive_speed[row].tolist()
    name = ph.name
    options = tuple(
        _frozen(
            PassOption,
            {
                "receiver": id_list[i],
                "grade": grade[i],
                "static_grade": static[i],
                "pass_point": (points[i][0], points[i][1]),
                "move": move[i],
                "inputs": dict(zip(names, inputs[i], strict=True)),
                "kick_speed": kick[i],
                "ball_time": ball_time[i],
                "receive_speed": receive[i],
                "physics": name,
            },
        )
        for i in order
    )
    return _frozen(
        Plan,
        {
            "possessor": possessor,
            "options": options,
            "dynamic": dynamic,
            "receivers": ids.copy(),
            "candidates": cand,
            "valid": d.valid[row],
            "candidate_grades": d.grades[row],
            "disks": d.disks[row],
            "grade_range": grade_range,
            "model": m,
            "physics": ph,
            "regions": None if d.regions is None else d.regions[row],
        },
    )


def plan_many(
    scenarios: Sequence[Scenario],
    system: FuzzySystem | None = None,
    *,
    dynamic: bool = True,
    radii: int | None = None,
    angles: int | None = None,
    compat: str = "matlab",
    model: PassModel | str | None = None,
    physics: Physics | str | Sequence[Physics | str | None] | None = None,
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

    Returns:
        The plans, in the order of ``scenarios``.

    Example:
        >>> import fuzzypass
        >>> scenes = [fuzzypass.random_scenario(i) for i in range(3)]
        >>> [p.to_dict() for p in plan_many(scenes)] == [plan(s).to_dict() for s in scenes]
        True
    """
    sys_, m, grade_range = _setup(system, model)
    if isinstance(physics, Sequence) and not isinstance(physics, str):
        if len(physics) != len(scenarios):
            raise ValueError(f"physics: {len(physics)} given for {len(scenarios)} scenes")
        each = [_physics(p, s) for p, s in zip(physics, scenarios, strict=True)]
    else:
        each = [_physics(physics, s) for s in scenarios]
    groups: dict[tuple[Any, ...], list[int]] = {}
    for i, (s, ph) in enumerate(zip(scenarios, each, strict=True)):
        key = (s.field, s.speeds, s.preset, s.physics, ph, s.team_ids.shape[0], s.opponent_ids.shape[0])
        groups.setdefault(key, []).append(i)
    out: list[Plan | None] = [None] * len(scenarios)
    for members in groups.values():
        batch = SceneBatch.of([scenarios[i] for i in members])
        ph = each[members[0]]
        d = _decide(batch, sys_, m, dynamic, radii, angles, compat, ph)
        for row, i in enumerate(members):
            out[i] = _plan_of(d, row, int(scenarios[i].possessor), dynamic, grade_range, m, ph)
    return [p for p in out if p is not None]


@dataclass(frozen=True)
class Decision:
    """The planner's arrays for ``S`` scenes of ``n`` receivers and ``n_c`` candidates each.

    Attributes:
        receivers: (S, n) the receivers' ids, in scene (file) order.
        receiver_index: (S, n) their rows in the batch's ``team_xy``.
        candidates: (S, n, n_c, 2) candidate pass points (index 0: the receiver).
        valid: (S, n, n_c) candidates on the field.
        inputs: (S, n, n_c, n_inputs) unclipped inputs (NaN where not valid).
        grades: (S, n, n_c) grades (``-inf`` where not valid).
        move: (S, n, n_c) distance from the receiver to each candidate.
        choice: (S, n) index of each receiver's chosen candidate.
        grade: (S, n) dynamic grade (of the chosen candidate).
        static_grade: (S, n) grade of the pass to the receiver's spot.
        best: (S,) index of the best receiver (highest grade, ties: first index).
        disks: (S, n, 3) Apollonius disks: centre x, centre y, radius (realistic physics: see
            :attr:`Plan.disks`).
        kick_speed: (S, n) the kick speed of each receiver's chosen pass, m/s.
        ball_time: (S, n) its ball travel time, s.
        receive_speed: (S, n) its speed on arrival, m/s.
        regions: (S, n, n_a, 2) the reach regions' edge points (realistic physics), else ``None``.
    """

    receivers: IntArray
    receiver_index: IndexArray
    candidates: FloatArray
    valid: BoolArray
    inputs: FloatArray
    grades: FloatArray
    move: FloatArray
    choice: IndexArray
    grade: FloatArray
    static_grade: FloatArray
    best: IndexArray
    disks: FloatArray
    kick_speed: FloatArray
    ball_time: FloatArray
    receive_speed: FloatArray
    regions: FloatArray | None = None

    def pass_points(self) -> FloatArray:
        """(S, n, 2) each receiver's chosen pass point."""
        s, n = self.choice.shape
        points: FloatArray = self.candidates[np.arange(s)[:, None], np.arange(n)[None, :], self.choice]
        return points

    def best_receiver(self) -> IntArray:
        """(S,) the id of each scene's best receiver."""
        ids: IntArray = self.receivers[np.arange(self.best.shape[0]), self.best]
        return ids


def decide(
    scenes: SceneBatch,
    system: FuzzySystem | None = None,
    *,
    model: PassModel | str | None = None,
    dynamic: bool = True,
    radii: int | None = None,
    angles: int | None = None,
    compat: str = "matlab",
    physics: Physics | str | None = None,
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

    Returns:
        The :class:`Decision` arrays.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.random_scenario(0)
        >>> d = decide(SceneBatch.of([s]))
        >>> int(d.best_receiver()[0]) == fuzzypass.plan(s).best.receiver
        True
    """
    sys_, m, _ = _setup(system, model)
    return _decide(scenes, sys_, m, dynamic, radii, angles, compat, _physics(physics, scenes))


@lru_cache(maxsize=64)
def _others(n: int) -> IndexArray:
    """(n, n - 1): row ``p`` lists ``0 .. n - 1`` but ``p``, in order (read-only)."""
    base = np.arange(n - 1)
    rows: IndexArray = base + (base >= np.arange(n)[:, None])
    rows.flags.writeable = False
    return rows


def _decide(
    scenes: SceneBatch,
    sys_: FuzzySystem,
    m: PassModel,
    dynamic: bool,
    radii: int | None,
    angles: int | None,
    compat: str,
    ph: Physics,
) -> Decision:
    # One pass of whole-batch array operations; gathers are flat ``take``s (several times
    # cheaper than fancy or boolean indexing on the small arrays of one frame).
    radii = m.radii if radii is None else radii
    angles = m.angles if angles is None else angles
    if radii < 0 or angles < 0:
        raise ValueError(f"radii and angles must be >= 0, got {radii} and {angles}")
    fld, speeds = scenes.field, scenes.speeds
    team_ids, team_xy = scenes.team_ids, scenes.team_xy
    n_s, n_team = team_ids.shape
    n = n_team - 1
    pidx = (team_ids == scenes.possessor[:, None]).argmax(axis=1)
    index = _others(n_team)[pidx]  # (S, n) receivers in file order: everyone but the possessor
    points = team_xy.reshape(-1, 2)
    if n_s == 1:
        flat, a_ = index, points[pidx]
    else:
        start = np.arange(n_s) * n_team
        flat, a_ = index + start[:, None], points.take(pidx + start, axis=0)  # a_: (S, 2)
    ids = team_ids.reshape(-1).take(flat)
    b_ = points.take(flat, axis=0)  # (S, n, 2)
    regions: FloatArray | None = None
    centre: FloatArray | None = None
    radius: FloatArray | None = None
    # Candidates coordinate-major, c2 (2, S, n, n_c): x of all, then y of all, each contiguous.
    if dynamic and isinstance(ph, RealisticPhysics):
        cand, regions, valid = reach_candidates(a_[:, None, :], b_, ph, radii, angles)
        c2 = cand.transpose(3, 0, 1, 2)
        valid &= inside_by_axis(c2, fld.length, fld.width)  # in time (the ball gets there) and on the field
        valid[:, :, 0] = True
    else:
        if dynamic:
            c2, centre, radius = disk_candidates(
                a_[:, None, :], b_, check_apollonius_k(speeds.k), radii, angles
            )
            valid = inside_by_axis(c2, fld.length, fld.width)  # (S, n, n_c)
            valid[:, :, 0] = True  # B itself: robots stand on the field
        else:
            c2 = np.ascontiguousarray(b_.transpose(2, 0, 1))[..., None]
            valid = np.ones((n_s, n, 1), dtype=bool)
        cand = np.ascontiguousarray(c2.transpose(1, 2, 3, 0))  # (S, n, n_c, 2)
    n_c = cand.shape[2]
    ok = valid.reshape(-1)
    if dynamic and n_s == 1:
        # One frame: the features of the valid candidates only (a quarter are off the field).
        at = np.flatnonzero(ok)
        pts = c2.reshape(2, 1, -1).take(at, axis=2).transpose(1, 2, 0)  # (1, N_valid, 2), x then y
        sel = input_columns(m.features_many(a_, pts, scenes.opponent_xy, fld, speeds, ph))
        g = m.grades(sys_, sel.T, compat)  # one evaluation for every valid candidate
        cols = np.full((sel.shape[0], ok.shape[0]), np.nan)
        cols[:, at] = sel
        inputs = inputs_by_pass(cols, cand.shape[:-1])
    else:
        # The features read the coordinate-major view (no copy); the plan keeps ``cand``.
        inputs = m.features_many(a_, c2.transpose(1, 2, 3, 0), scenes.opponent_xy, fld, speeds, ph)
        cols = input_columns(inputs)  # (n_inputs, N), one row per input
        if dynamic:
            at = np.flatnonzero(ok)
            g = m.grades(sys_, cols.take(at, axis=1).T, compat)  # one evaluation for every valid candidate
            inputs = inputs_by_pass(np.where(ok, cols, np.nan), cand.shape[:-1])
    if dynamic:
        flat_grades = np.full(ok.shape, -np.inf)
        flat_grades[at] = np.fmax(g, -np.inf)  # NaN (nothing fired) is -inf
    else:  # every candidate is valid
        flat_grades = np.fmax(m.grades(sys_, cols.T, compat), -np.inf)
    grades = flat_grades.reshape(n_s, n, n_c)
    b2 = b_.transpose(2, 0, 1)[..., None]  # (2, S, n, 1)
    to_b = c2 - b2
    move = np.hypot(to_b[0], to_b[1])
    # Highest grade; among equal grades the smallest move.
    top = grades.max(axis=2, keepdims=True)
    choice = np.argmin(np.where(grades == top, move, np.inf), axis=2)
    grade = top[..., 0]
    best = np.argmax(grade, axis=1)  # first maximum: the lower index
    if centre is None or radius is None:
        if regions is None:
            centre, radius = apollonius_disk(a_[:, None, :], b_, speeds.k)
        else:
            centre = cand[:, :, 1]  # the mean of the edge points; the circle about it through the farthest
            reach = np.hypot(regions[..., 0] - centre[:, :, None, 0], regions[..., 1] - centre[:, :, None, 1])
            radius = reach.max(axis=2, initial=0.0)
    disks = np.empty((n_s, n, 3))
    disks[..., :2] = centre
    disks[..., 2] = radius
    chosen = c2.reshape(2, -1).take(choice + (np.arange(n_s * n) * n_c).reshape(n_s, n), axis=1)  # (2, S, n)
    kick, ball_time, receive, _ = kick_of(
        ph, np.hypot(chosen[0] - a_[:, 0, None], chosen[1] - a_[:, 1, None]), speeds
    )
    return _frozen(
        Decision,
        {
            "receivers": ids,
            "receiver_index": index,
            "candidates": cand,
            "valid": valid,
            "inputs": inputs,
            "grades": grades,
            "move": move,
            "choice": choice,
            "grade": grade,
            "static_grade": grades[:, :, 0].copy(),
            "best": best,
            "disks": disks,
            "kick_speed": kick,
            "ball_time": ball_time,
            "receive_speed": receive,
            "regions": regions,
        },
    )


@dataclass(frozen=True)
class PassEvaluation:
    """One pass, as the paper's Destination panel shows it.

    Attributes:
        receiver: The teammate's id.
        pass_point: ``(x, y)``.
        grade: Its grade.
        inputs: The unclipped inputs, by name.
        clipped: The inputs as the fuzzy system saw them, by name.
        move: ``|BC|``.
        reachable: Whether the receiver gets there no later than the ball
            (``k |BC| <= |AC|``; realistic physics: its time, and the ball gets there at all).
        kick_speed: The kick speed, m/s (as in :class:`PassOption`).
        ball_time: The ball's travel time to the pass point, s.
        receive_speed: The ball's speed on arrival, m/s.
        physics: The name of the physics graded with.
    """

    receiver: int
    pass_point: tuple[float, float]
    grade: float
    inputs: dict[str, float]
    clipped: dict[str, float]
    move: float
    reachable: bool
    kick_speed: float = float("nan")
    ball_time: float = float("nan")
    receive_speed: float = float("nan")
    physics: str = "paper"


def evaluate_pass(
    scenario: Scenario,
    receiver: int,
    pass_point: ArrayLike | None = None,
    system: FuzzySystem | None = None,
    *,
    compat: str = "matlab",
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
) -> PassEvaluation:
    """Grade one pass: to ``pass_point``, or to where ``receiver`` stands when ``None``.

    ``physics`` as in :func:`plan`.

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
    sys_, m, _ = _setup(system, model)
    ph = _physics(physics, scenario)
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
    a = scenario.possessor_xy
    k = scenario.speeds.k
    raw = m.features_one(a, c[None, :], scenario.opponent_xy, scenario.field, scenario.speeds, ph)
    clipped = clip_inputs(raw, np.array([v.range for v in sys_.inputs], dtype=float))
    grade = float(m.grades(sys_, raw, compat)[0])
    move = float(np.hypot(*(c - bi)))
    distance = float(np.hypot(*(c - a)))
    reach = bool(reaches(a, bi, c, ph)) if isinstance(ph, RealisticPhysics) else k * move <= distance + 1e-12
    kick, ball_time, receive, _ = kick_of(ph, distance, scenario.speeds)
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
    )


@dataclass(frozen=True)
class GradeMap:
    """Grades of a pass from the possessor to every cell centre of a grid.

    Attributes:
        x: (nx,) cell-centre x coordinates.
        y: (ny,) cell-centre y coordinates.
        grades: (ny, nx) grade of the pass to ``(x[j], y[i])`` at ``grades[i, j]``.
    """

    x: FloatArray
    y: FloatArray
    grades: FloatArray


def grade_map(
    scenario: Scenario,
    nx: int = 120,
    ny: int = 80,
    system: FuzzySystem | None = None,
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
    sys_, m, _ = _setup(system, model)
    f = scenario.field
    xs = np.asarray((np.arange(nx) + 0.5) * (f.length / nx) - f.half_length, dtype=np.float64)
    ys = np.asarray((np.arange(ny) + 0.5) * (f.width / ny) - f.half_width, dtype=np.float64)
    pts = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    ph = _physics(physics, scenario)
    inputs = m.features_one(scenario.possessor_xy, pts, scenario.opponent_xy, f, scenario.speeds, ph)
    return GradeMap(xs, ys, m.grades(sys_, inputs, compat, jobs=jobs).reshape(ny, nx))
