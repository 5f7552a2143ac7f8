"""What the planner answers: plans, options, the batched decision arrays, one pass, a grade map.

Plain frozen values: :class:`Plan` (one scene's decision, :class:`PassOption`
per receiver, best first), :class:`Decision` (the arrays of a batch of scenes,
what :func:`fuzzypass.planner.decide` returns), :class:`PassEvaluation` (one
pass, the page's Destination panel) and :class:`GradeMap`. :func:`plan_of`
turns a scene of a decision into its plan. :mod:`fuzzypass.planner` computes
them and names them all.

Example:
    >>> import fuzzypass
    >>> p = fuzzypass.plan(fuzzypass.random_scenario(7))
    >>> isinstance(p, Plan), p.to_dict()["best"] == p.best.to_dict()
    (True, True)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from fuzzypass.analysis import PlanSettings
from fuzzypass.chips import ChipArrays, ChipOption, chip_options
from fuzzypass.model import PassModel
from fuzzypass.pass_rules import RATED, REFUSAL_KEYS, RULE_KEYS, UNREACHABLE
from fuzzypass.physics import PaperPhysics, Physics
from fuzzypass.util import BoolArray, FloatArray, IndexArray, IntArray, finite_or_none

__all__ = [
    "Decision",
    "GradeMap",
    "PassEvaluation",
    "PassOption",
    "Plan",
    "ShotArrays",
    "ShotOption",
    "frozen_value",
    "plan_of",
]

_T = TypeVar("_T")
_RULE_CODES = np.array(list(RULE_KEYS.values()), dtype=np.int8)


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
        refused: How many of the receiver's candidates each rule of the game refused, by
            :data:`~fuzzypass.pass_rules.RULE_KEYS` name (``defense_area``, ``defense_area_run``,
            ``teammate``), the rules that refused none left out. A receiver with no candidate
            left has a ``-inf`` grade (``null`` in JSON) and its spot as pass point.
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
    refused: dict[str, int] = field(default_factory=dict)
    action: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``pass-model.md`` ("Plan output").

        The kick (``kick_speed``, ``ball_time``, ``receive_speed``) is written
        under realistic physics only: the paper-physics JSON stays what it was.
        ``"action": "pass"`` comes first in a plan asked for shots only (``action`` set).
        """
        out: dict[str, Any] = {} if self.action is None else {"action": self.action}
        out |= {
            "receiver": self.receiver,
            "grade": finite_or_none(self.grade),
            "static_grade": finite_or_none(self.static_grade),
            "pass_point": [self.pass_point[0], self.pass_point[1]],
            "move": self.move,
            "inputs": {k: finite_or_none(v) for k, v in self.inputs.items()},
            "refused": dict(self.refused),
        }
        if self.physics != "paper":
            out["kick_speed"] = finite_or_none(self.kick_speed)
            out["ball_time"] = finite_or_none(self.ball_time)
            out["receive_speed"] = finite_or_none(self.receive_speed)
        return out


@dataclass(frozen=True)
class ShotOption:
    """The planner's shot on goal (:mod:`fuzzypass.shots`): the goal as a receiver that does not move.

    Attributes:
        grade: Its grade on the passes' scale (``-inf``, ``null`` in JSON, when a rule refuses it).
        pass_point: ``(x, y)`` the aim point on the goal line.
        length: The shot's length ``|A aim|``, m (``inputs["distance"]`` is never below
            :func:`fuzzypass.shots.free_distance`).
        inputs: The unclipped inputs, by the model's input names.
        open_angle: The angle of the open interval aimed at, seen from the ball, degrees.
        kick_speed: The kick speed, m/s (the fastest kick; the paper's: the ball speed).
        ball_time: The ball's time to the goal line, s.
        receive_speed: The ball's speed there, m/s.
        physics: The name of the physics planned with.
        refused: ``{"teammate": 1}`` when a teammate stands on the shot's line, else ``{}``.
    """

    grade: float
    pass_point: tuple[float, float]
    length: float
    inputs: dict[str, float]
    open_angle: float
    kick_speed: float
    ball_time: float
    receive_speed: float
    physics: str = "paper"
    refused: dict[str, int] = field(default_factory=dict)
    action: str = "shot"
    receiver: None = None

    def to_dict(self) -> dict[str, Any]:
        """The shot's JSON object (``pass-model.md``, "Plan output"): a pass option's keys in order, and more.

        ``receiver`` is ``null``, ``static_grade`` the grade and ``move`` 0 (the goal does not
        move); the kick is written under either physics, then ``length`` and ``open_angle``.
        """
        return {
            "action": "shot",
            "receiver": None,
            "grade": finite_or_none(self.grade),
            "static_grade": finite_or_none(self.grade),
            "pass_point": [self.pass_point[0], self.pass_point[1]],
            "move": 0.0,
            "inputs": {k: finite_or_none(v) for k, v in self.inputs.items()},
            "refused": dict(self.refused),
            "kick_speed": finite_or_none(self.kick_speed),
            "ball_time": finite_or_none(self.ball_time),
            "receive_speed": finite_or_none(self.receive_speed),
            "length": self.length,
            "open_angle": self.open_angle,
        }


@dataclass(frozen=True)
class ShotArrays:
    """The shots of ``S`` scenes (:func:`fuzzypass.shots.rate_shots`).

    Attributes:
        aim: (S, 2) aim points (NaN: no open interval, no shot).
        length: (S,) the shots' lengths ``|A aim|``, m.
        open_angle: (S,) the open interval's angle, degrees (0: none).
        inputs: (S, n_inputs) unclipped inputs (NaN: no shot).
        grade: (S,) grades (``-inf``: no shot, or refused).
        kick_speed: (S,) m/s.
        ball_time: (S,) s.
        receive_speed: (S,) m/s.
        refused: (S,) int8 :mod:`fuzzypass.pass_rules` codes: ``RATED``, ``UNREACHABLE`` (no
            open interval, or the goal beyond the kick's reach: no shot option), ``TEAMMATE``.
    """

    aim: FloatArray
    length: FloatArray
    open_angle: FloatArray
    inputs: FloatArray
    grade: FloatArray
    kick_speed: FloatArray
    ball_time: FloatArray
    receive_speed: FloatArray
    refused: NDArray[np.int8]


@dataclass(frozen=True)
class Plan:
    """A decision for one scene.

    Attributes:
        possessor: Id of the ball holder.
        options: One :class:`PassOption` per teammate, best first.
        dynamic: Whether the dynamic analysis ran.
        receivers: (n,) receiver ids in scene order (the arrays below follow it).
        candidates: (n, n_cand, 2) every candidate pass point (index 0 is ``B``).
        valid: (n, n_cand) candidates rated (on the field, in time, allowed by the rules).
        candidate_grades: (n, n_cand) their grades (``-inf`` where not valid).
        disks: (n, 3) each receiver's Apollonius disk: centre x, centre y, radius (under
            realistic physics: the circle about the mean of the region's edge points through
            the farthest of them, which holds every edge point).
        grade_range: The system's grade range ``(low, high)``.
        model: The pass model planned with.
        physics: The physics planned with.
        regions: (n, n_a, 2) under realistic physics the edge of each receiver's reach region
            along the candidate rays; ``None`` under the paper's (the disks are exact).
        refused: (n, n_cand) int8: why each candidate was not rated
            (:data:`~fuzzypass.pass_rules.REFUSALS`; 0: it was).
        shots: Whether shots were asked for (``plan(..., shots=True)``).
        shot: The shot option, ``None`` without shots or with no open interval.
        chips: Whether chips were asked for (``plan(..., chips=True)``).
        chip_options: The chips (:mod:`fuzzypass.chips`), best first; none under the paper's physics.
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
    refused: NDArray[np.int8] | None = field(default=None, repr=False)
    shots: bool = False
    shot: ShotOption | None = None
    chips: bool = False
    chip_options: tuple[ChipOption, ...] = ()

    @property
    def best(self) -> PassOption:
        """The best pass: highest grade, ties to the lower id (:attr:`best_action` may be a shot)."""
        return self.options[0]

    @property
    def actions(self) -> tuple[PassOption | ShotOption | ChipOption, ...]:
        """Every option best first.

        The shot among the passes by grade (a tie goes to the shot), the chips among those by
        grade (a tie goes to what is not a chip).
        """
        base: tuple[PassOption | ShotOption | ChipOption, ...] = self.options
        if self.shot is not None:
            g = self.shot.grade
            at = next((i for i, o in enumerate(self.options) if o.grade <= g), len(self.options))
            base = (*self.options[:at], self.shot, *self.options[at:])
        if not self.chip_options:
            return base
        keyed = [(-o.grade, 0, i, o) for i, o in enumerate(base)]
        keyed += [(-o.grade, 1, i, o) for i, o in enumerate(self.chip_options)]
        return tuple(k[3] for k in sorted(keyed, key=lambda k: k[:3]))

    @property
    def best_action(self) -> PassOption | ShotOption | ChipOption:
        """The best action: the best pass, the shot or a chip, whichever grades best (ties as in actions)."""
        return self.actions[0]

    def option(self, receiver: int) -> PassOption:
        """The option of one receiver (``KeyError`` if it is not a receiver)."""
        for o in self.options:
            if o.receiver == receiver:
                return o
        raise KeyError(f"robot {receiver} is not a receiver in this plan")

    def to_dict(self) -> dict[str, Any]:
        """Exactly the plan JSON of ``pass-model.md``: possessor, best, options (best first).

        With shots asked for, ``best`` is the best action and the options hold the shot too.
        """
        options = [o.to_dict() for o in self.actions]
        return {"possessor": self.possessor, "best": options[0], "options": options}


@dataclass(frozen=True)
class Decision:
    """The planner's arrays for ``S`` scenes of ``n`` receivers and ``n_c`` candidates each.

    Attributes:
        receivers: (S, n) the receivers' ids, in scene (file) order.
        receiver_index: (S, n) their rows in the batch's ``team_xy``.
        candidates: (S, n, n_c, 2) candidate pass points (index 0: the receiver).
        valid: (S, n, n_c) candidates rated (on the field, in time, allowed by the rules).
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
        refused: (S, n, n_c) int8: why each candidate was not rated (:mod:`fuzzypass.pass_rules`).
        shots: Each scene's shot (``decide(..., shots=True)``), else ``None``.
        chips: Each receiver's chip (``decide(..., chips=True)``), else ``None``.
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
    refused: NDArray[np.int8] | None = None
    shots: ShotArrays | None = None
    chips: ChipArrays | None = None

    def pass_points(self) -> FloatArray:
        """(S, n, 2) each receiver's chosen pass point."""
        s, n = self.choice.shape
        points: FloatArray = self.candidates[np.arange(s)[:, None], np.arange(n)[None, :], self.choice]
        return points

    def best_receiver(self) -> IntArray:
        """(S,) the id of each scene's best receiver."""
        ids: IntArray = self.receivers[np.arange(self.best.shape[0]), self.best]
        return ids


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
        refused: The rule of the game that refuses the pass (``"defense_area"``,
            ``"defense_area_run"``, ``"teammate"``; :mod:`fuzzypass.pass_rules`), else ``None``.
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
    refused: str | None = None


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


def frozen_value(cls: type[_T], values: dict[str, Any]) -> _T:
    """An instance of the frozen dataclass ``cls`` with these field values (all of them).

    What its ``__init__`` does for a class without defaults to fill in or ``__post_init__``,
    at a fraction of the cost: the planner builds a few of these per frame.

    Example:
        >>> g = frozen_value(GradeMap, {"x": np.zeros(1), "y": np.zeros(1), "grades": np.zeros((1, 1))})
        >>> g.grades.shape
        (1, 1)
    """
    obj = object.__new__(cls)
    obj.__dict__.update(values)
    return obj


def plan_of(d: Decision, row: int, possessor: int, model: PassModel, settings: PlanSettings) -> Plan:
    """Scene ``row`` of a decision as a :class:`Plan` (options best first: grade descending, then lower id).

    Args:
        d: The decision of a batch of scenes.
        row: The scene's row in it.
        possessor: The id of its ball holder.
        model: The pass model planned with (the options' input names).
        settings: The settings planned with (analysis, grade range, physics).

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.model import PAPER
        >>> from fuzzypass.world import SceneBatch
        >>> s = fuzzypass.random_scenario(2)
        >>> d = fuzzypass.decide(SceneBatch.one(s))
        >>> plan_of(d, 0, int(s.possessor), PAPER, PAPER.settings()).to_dict() == fuzzypass.plan(s).to_dict()
        True
    """
    ids = d.receivers[row]
    cand = d.candidates[row]
    n, n_c = cand.shape[:2]
    order = np.lexsort((ids, -d.grade[row])).tolist()  # grade descending, then lower id
    at = d.choice[row] + np.arange(n) * n_c  # each receiver's chosen candidate, flat
    # Python numbers once per array, not one numpy scalar per value (the fixed cost of a frame).
    id_list, grade, static = ids.tolist(), d.grade[row].tolist(), d.static_grade[row].tolist()
    points, move = cand.reshape(-1, 2).take(at, axis=0).tolist(), d.move[row].reshape(-1).take(at).tolist()
    inputs = d.inputs[row].reshape(n * n_c, -1).take(at, axis=0).tolist()
    names = model.input_names
    kick, ball_time = d.kick_speed[row].tolist(), d.ball_time[row].tolist()
    receive = d.receive_speed[row].tolist()
    ph = settings.physics
    name, chips = ph.name, d.chips
    codes = d.refused[row] if d.refused is not None else None
    refused: list[dict[str, int]] = [{} for _ in range(n)]
    if codes is not None and (codes > UNREACHABLE).any():
        counts = (codes[..., None] == _RULE_CODES).sum(axis=1).tolist()  # (n, rules)
        refused = [{k: c for k, c in zip(RULE_KEYS, row_counts, strict=True) if c} for row_counts in counts]
    options = tuple(
        frozen_value(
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
                "refused": refused[i],
                "action": None if d.shots is None and chips is None else "pass",
            },
        )
        for i in order
    )
    return frozen_value(
        Plan,
        {
            "possessor": possessor,
            "options": options,
            "dynamic": settings.dynamic,
            "receivers": ids.copy(),
            "candidates": cand,
            "valid": d.valid[row],
            "candidate_grades": d.grades[row],
            "disks": d.disks[row],
            "grade_range": settings.grade_range,
            "model": model,
            "physics": ph,
            "regions": None if d.regions is None else d.regions[row],
            "refused": codes,
            "shots": d.shots is not None,
            "shot": None if d.shots is None else _shot_of(d.shots, row, names, name),
            "chips": chips is not None,
            "chip_options": () if chips is None else chip_options(chips, row, id_list, names, name),
        },
    )


def _shot_of(shots: ShotArrays, row: int, names: tuple[str, ...], physics: str) -> ShotOption | None:
    """Scene ``row``'s shot as a :class:`ShotOption`; ``None`` when it has none (nothing open)."""
    code = int(shots.refused[row])
    if code == UNREACHABLE:
        return None
    aim = shots.aim[row].tolist()
    return frozen_value(
        ShotOption,
        {
            "grade": float(shots.grade[row]),
            "pass_point": (aim[0], aim[1]),
            "length": float(shots.length[row]),
            "inputs": dict(zip(names, shots.inputs[row].tolist(), strict=True)),
            "open_angle": float(shots.open_angle[row]),
            "kick_speed": float(shots.kick_speed[row]),
            "ball_time": float(shots.ball_time[row]),
            "receive_speed": float(shots.receive_speed[row]),
            "physics": physics,
            "refused": {} if code == RATED else {REFUSAL_KEYS[code]: 1},
        },
    )
