"""Request and response bodies of the simulator's JSON API: the only place JSON meets numpy.

Example:
    >>> PlanRequest.model_validate({"scenario": {"team": [], "opponents": [], "possessor": 1}}).dynamic
    True
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    PlainValidator,
    StrictBool,
    StrictInt,
    WithJsonSchema,
)

from fuzzypass.chips import CHIP
from fuzzypass.fuzzy import PASS_SYSTEMS, Explanation, FuzzySystem
from fuzzypass.model import PAPER
from fuzzypass.pass_rules import UNREACHABLE
from fuzzypass.physics import PHYSICS, Physics, RealisticPhysics, get_physics, physics_from_dict
from fuzzypass.planner import Plan
from fuzzypass.util import FloatArray, IndexArray, finite_or_none, rounded_or_none
from fuzzypass.validation import show
from fuzzypass.web.type2_view import AnySystem, Type2Explanation, is_type2, lower_curve, upper_of
from fuzzypass.world import (
    CUSTOM_MAX_PLAYERS,
    DEFAULT_PRESET,
    FIELD_PRESETS,
    MIN_PLAYERS,
    Scenario,
    ScenarioError,
)

__all__ = [
    "ChooseRequest",
    "GradeMapRequest",
    "PassRequest",
    "PlanRequest",
    "RandomRequest",
    "ScenarioRequest",
    "SimulateRequest",
    "explanation_json",
    "physics_of",
    "plan_json",
    "plus_zero",
    "scenario_of",
    "system_json",
    "type2_explanation_json",
]


def plus_zero(value: float) -> float:
    """``value`` with ``-0.0`` made ``0.0`` (numpy refuses a scale of ``-0.0`` as negative).

    Example:
        >>> str(plus_zero(-0.0)), plus_zero(-2.5)
        ('0.0', -2.5)
    """
    return value + 0.0


#: The pass physics of a request: a model's name, the scene file's ``"physics"`` object (every
#: parameter checked, :func:`~fuzzypass.physics.physics_from_dict`), or ``None``: the scene's own,
#: else the paper's. A name keeps the scene's parameters when the scene names the same model.


def _physics_param(value: object) -> str | dict[str, Any] | None:
    """A request's ``physics`` as sent (a known name, an object, ``None``); the object is read later."""
    if value is None or isinstance(value, dict) or (isinstance(value, str) and value in PHYSICS):
        return value
    raise ValueError(f"expected {', '.join(map(repr, PHYSICS))}, a physics object or null, got {show(value)}")


PhysicsParam = Annotated[
    str | dict[str, Any] | None,
    PlainValidator(_physics_param),
    WithJsonSchema({"anyOf": [{"enum": list(PHYSICS)}, {"type": "object"}, {"type": "null"}]}),
]

_PHYSICS_HELP = (
    'a name ("paper", "realistic"), the scene file\'s "physics" object '
    '({"model": "realistic", "ball": {...}, "robot": {...}, ...}), or null: the scene\'s own, else paper'
)

Coordinate = Annotated[float, Field(ge=-1000.0, le=1000.0), AfterValidator(plus_zero)]
#: A kick direction error in degrees, from 0 (``-0.0`` included) to 45.
KickSigma = Annotated[float, Field(ge=0.0, le=45.0), AfterValidator(plus_zero)]


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid")


class RandomRequest(_Body):
    """``POST /api/random``: the paper's Random Positioning."""

    preset: Literal[tuple(FIELD_PRESETS)] = DEFAULT_PRESET  # type: ignore[valid-type]
    players: int | None = Field(default=None, ge=MIN_PLAYERS, le=CUSTOM_MAX_PLAYERS)
    seed: int | None = Field(default=None, ge=0, le=2**63 - 1)


class ScenarioRequest(_Body):
    """``POST /api/scenario/validate``: check a scene (a 422 names the problem)."""

    scenario: dict[str, Any]


class PlanRequest(_Body):
    """``POST /api/plan``."""

    scenario: dict[str, Any]
    dynamic: bool = True
    radii: int | None = Field(default=None, ge=0, le=PAPER.max_radii, description="default: the model's")
    angles: int | None = Field(default=None, ge=0, le=PAPER.max_angles, description="default: the model's")
    physics: PhysicsParam = Field(default=None, description=_PHYSICS_HELP)
    peers: bool = Field(
        default=False,
        description='also "peers": the rival policies\' choices (thunderbots, tigers) of the same candidates',
    )
    shots: StrictBool = Field(default=False, description='also rate a shot on goal (options carry "action")')
    chips: StrictBool = Field(
        default=False, description="also rate chip passes (realistic physics only; none under the paper's)"
    )


class PassRequest(_Body):
    """``POST /api/pass``: one pass (the Destination panel) and its rule viewer."""

    scenario: dict[str, Any]
    receiver: StrictInt
    pass_point: tuple[Coordinate, Coordinate] | None = None
    physics: PhysicsParam = Field(default=None, description=_PHYSICS_HELP)


class GradeMapRequest(_Body):
    """``POST /api/grade_map``."""

    scenario: dict[str, Any]
    nx: int = Field(default=120, ge=2, le=400)
    ny: int = Field(default=80, ge=2, le=300)
    physics: PhysicsParam = Field(default=None, description=_PHYSICS_HELP)


class SimulateRequest(_Body):
    """``POST /api/simulate``: send the ball: a pass (the default), a shot or a chip.

    A pass and a chip need ``receiver``; a shot has none, and its ``pass_point`` is its aim (the
    middle of the goal mouth when absent). ``kick_speed`` is a chip's alone (the planner's chip
    speed for the distance when absent), at most the chip model's ``v_max``. :meth:`check` says
    what does not go with the action.
    """

    scenario: dict[str, Any]
    action: Literal["pass", "shot", "chip"] = Field(default="pass", description="what is kicked")
    receiver: StrictInt | None = Field(default=None, description="a pass's or chip's receiver (a shot: none)")
    pass_point: tuple[Coordinate, Coordinate] | None = Field(default=None, description="a shot's: its aim")
    kick_speed: float | None = Field(
        default=None, gt=0.0, le=CHIP.v_max, description="a chip's speed, m/s (default: the planner's)"
    )
    seed: int | None = Field(default=None, ge=0, le=2**63 - 1)
    kick_sigma_deg: KickSigma | None = Field(default=None, description="default: the model's")
    physics: PhysicsParam = Field(default=None, description=_PHYSICS_HELP)

    def check(self, physics: Physics) -> None:
        """Refuse what does not go with the action under ``physics``, naming the field.

        Raises:
            ScenarioError: A pass or chip without a receiver, a shot with one, a kick speed
                for anything but a chip, a chip under the paper's physics.

        Example:
            >>> req = SimulateRequest(scenario={}, action="chip", receiver=2)
            >>> req.check(get_physics("paper"))
            Traceback (most recent call last):
            ...
            fuzzypass.world.ScenarioError: action: the paper's physics has no chip (only realistic physics)
        """
        if self.action == "shot" and self.receiver is not None:
            raise ScenarioError("receiver", "a shot has no receiver (it goes at the goal)")
        if self.action != "shot" and self.receiver is None:
            raise ScenarioError("receiver", f"a {self.action} needs its receiver")
        if self.action != "chip" and self.kick_speed is not None:
            own = f"a {self.action}'s is the physics' own"
            raise ScenarioError("kick_speed", f"only a chip takes a kick speed ({own})")
        if self.action == "chip" and not isinstance(physics, RealisticPhysics):
            no = f"the {physics.name}'s physics has no chip"
            raise ScenarioError("action", f"{no} (only realistic physics)")


class ChooseRequest(_Body):
    """``POST /api/system/choose``: a shipped system, type-1 or interval type-2 (``"paper-type2"``)."""

    name: Literal[tuple(PASS_SYSTEMS)]  # type: ignore[valid-type]


def physics_of(value: str | dict[str, Any] | None, scene: Scenario) -> Physics:
    """The physics a request plans with (the planner's rule, and its objects read with their checks).

    Args:
        value: The request's ``physics``: a name, the scene file's ``"physics"`` object, or ``None``.
        scene: The request's scene (its own physics, if any, for ``None`` and for its own name).

    Raises:
        ScenarioError: A bad physics object, naming the field (``physics.robot.a_max: ...``).

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.random_scenario(1)
        >>> physics_of(None, s).name, physics_of("realistic", s).robot.v_max
        ('paper', 2.0)
        >>> physics_of({"model": "realistic", "robot": {"v_max": 3}}, s).robot.v_max
        3.0
        >>> physics_of({"model": "realistic", "robot": {"a_max": 0}}, s)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: physics.robot.a_max: 0.0 must be positive
    """
    if isinstance(value, dict):
        return physics_from_dict(value, "physics")
    own = scene.physics
    if value is None or (own is not None and own.name == value):
        return get_physics(own)
    return get_physics(value)


def scenario_of(obj: dict[str, Any]) -> Scenario:
    """The scenario of a request, with ``scenario.`` before the path of any error."""
    try:
        return Scenario.from_dict(obj)
    except ScenarioError as exc:
        raise ScenarioError(f"scenario.{exc.path}" if exc.path else "scenario", exc.problem) from None


def plan_json(p: Plan) -> dict[str, Any]:
    """The plan of ``pass-model.md`` plus what the page draws: candidates, grades and disks.

    Each receiver's ``"candidates"`` are its rated ones ``[x, y, grade]``; its ``"refused"`` are
    the ones a rule of the game refused, ``[x, y, code]`` (the codes of
    :mod:`fuzzypass.pass_rules` above ``UNREACHABLE``, in words in ``GET /api/model``'s
    ``"refusals"``; the points to 0.1 mm; the candidates off the field or out of reach are in
    neither list).

    Under realistic physics also ``"physics"`` (its name) and each receiver's ``"region"``: the
    edge points of its reach region (the disk is then only a bound); the paper's answer is unchanged.
    """
    body = p.to_dict()
    body["dynamic"] = p.dynamic
    body["receivers"] = [
        {
            "receiver": int(rid),
            "disk": {"x": float(p.disks[i, 0]), "y": float(p.disks[i, 1]), "r": float(p.disks[i, 2])},
            "candidates": [
                [float(c[0]), float(c[1]), finite_or_none(g)]
                for c, g, ok in zip(p.candidates[i], p.candidate_grades[i], p.valid[i], strict=True)
                if ok
            ],
            "refused": _refused(p, i),
        }
        for i, rid in enumerate(p.receivers)
    ]
    if p.physics.name != "paper":
        body["physics"] = p.physics.name
        if p.regions is not None:
            for i, row in enumerate(body["receivers"]):
                row["region"] = np.round(p.regions[i], 6).tolist()
    return body


def _refused(p: Plan, i: int) -> list[list[float]]:
    """Receiver ``i``'s candidates a rule of the game refused: ``[x, y, code]`` each (none without codes).

    The points are rounded to 0.1 mm: the page only draws them (an 11 v 11 scene on an SSL
    field has a hundred or more).
    """
    if p.refused is None:
        return []
    codes = p.refused[i]
    keep = np.flatnonzero(codes > UNREACHABLE)
    points = np.round(p.candidates[i][keep], 4).tolist()
    return [[x, y, c] for (x, y), c in zip(points, codes[keep].tolist(), strict=True)]


#: The most rules an answer lists (the system panel and the Rule Viewer); the answer says how
#: many there are. A large uploaded system then costs a bounded answer, not megabytes.
MAX_RULES_SHOWN = 500


def shown_rules(firing: FloatArray | None, n: int, limit: int = MAX_RULES_SHOWN) -> IndexArray:
    """The indices of the rules an answer lists, in order.

    All of them, or the ``limit`` that fire most (ties: the lower index) when there are more.

    Example:
        >>> shown_rules(None, 3).tolist(), shown_rules(np.array([0.1, 0.9, 0.0, 0.5]), 4, 2).tolist()
        ([0, 1, 2], [1, 3])
    """
    if n <= limit:
        return np.arange(n)
    if firing is None:
        return np.arange(limit)
    strongest = np.argsort(-np.asarray(firing, dtype=float), kind="stable")[:limit]
    return np.sort(strongest)


def explanation_json(system: FuzzySystem, e: Explanation) -> dict[str, Any]:
    """What the Rule Viewer draws (the paper's Fig. 19).

    At most :data:`MAX_RULES_SHOWN` rules, the ones that fire most, with ``rules_total``.
    """
    rules = []
    for r in shown_rules(e.firing, len(system.rules)).tolist():
        rule = system.rules[r]
        rules.append(
            {
                "index": r + 1,
                "text": rule.describe(system),
                "antecedent": [float(v) for v in rule.antecedent],
                "consequent": [float(v) for v in rule.consequent],
                "degrees": rounded_or_none(e.antecedents[r]),
                "firing": float(e.firing[r]),
            }
        )
    return {
        "inputs": [float(v) for v in e.inputs],
        "degrees": [rounded_or_none(d) for d in e.degrees],
        "rules": rules,
        "rules_total": len(system.rules),
        "samples": [rounded_or_none(s) for s in e.samples],
        "aggregated": [rounded_or_none(a) for a in e.aggregated],
        "outputs": [finite_or_none(v) for v in e.outputs],
        "nothing_fired": [bool(v) for v in e.nothing_fired],
    }


def type2_explanation_json(system: AnySystem, e: Type2Explanation) -> dict[str, Any]:
    """What the Rule Viewer draws for a type-2 system: :func:`explanation_json`'s keys, and the intervals.

    ``"degrees"``, each rule's ``"degrees"`` and ``"firing"``, and ``"aggregated"`` are the upper
    ends (what a type-1 viewer draws); ``"lower_degrees"``, each rule's ``"lower_degrees"`` and
    ``"firing_interval"`` (``[lower, upper]``), ``"aggregated_lower"`` and ``"intervals"`` (each
    output's ``[y_l, y_r]``) the rest; ``"outputs"`` the crisp ``(y_l + y_r) / 2``; ``"type2"`` is
    ``true`` and ``"type_reduction"`` names the method.
    """
    rules = []
    for r in shown_rules(e.firing_upper, len(system.rules)).tolist():
        rule = system.rules[r]
        rules.append(
            {
                "index": r + 1,
                "text": rule.describe(upper_of(system)),
                "antecedent": [float(v) for v in rule.antecedent],
                "consequent": [float(v) for v in rule.consequent],
                "degrees": rounded_or_none(e.antecedents_upper[r]),
                "lower_degrees": rounded_or_none(e.antecedents_lower[r]),
                "firing": float(e.firing_upper[r]),
                "firing_interval": [float(e.firing_lower[r]), float(e.firing_upper[r])],
            }
        )
    return {
        "type2": True,
        "type_reduction": getattr(system, "type_reduction", None),
        "inputs": [float(v) for v in e.inputs],
        "degrees": [rounded_or_none(d) for d in e.degrees_upper],
        "lower_degrees": [rounded_or_none(d) for d in e.degrees_lower],
        "rules": rules,
        "rules_total": len(system.rules),
        "samples": [rounded_or_none(s) for s in e.samples],
        "aggregated": [rounded_or_none(a) for a in e.aggregated_upper],
        "aggregated_lower": [rounded_or_none(a) for a in e.aggregated_lower],
        "outputs": [finite_or_none(v) for v in e.outputs],
        "intervals": [[finite_or_none(a), finite_or_none(b)] for a, b in zip(e.y_l, e.y_r, strict=True)],
        "nothing_fired": [bool(v) for v in e.nothing_fired],
    }


def system_json(system: AnySystem, source: str, points: int = 121) -> dict[str, Any]:
    """The current fuzzy system: variables with sampled membership curves, rules in words.

    The rules are the first :data:`MAX_RULES_SHOWN`, with ``rules_total``. A type-2 system's
    body adds ``"type2": true`` and ``"type_reduction"``, and each of its type-2 sets a
    ``"lower"`` curve beside its ``"curve"`` (the upper one), on the same ``x``; a type-1
    system's body has neither (it is as it always was).

    Example:
        >>> from fuzzypass.fuzzy.type2_fis import EXAMPLE, loads
        >>> body = system_json(loads(EXAMPLE), "gate.fis", points=5)
        >>> body["type2"], body["inputs"][0]["terms"][0]["lower"]
        (True, [0.0, 0.2888, 0.8276, 0.0, 0.0])
        >>> "lower" in system_json(upper_of(loads(EXAMPLE)), "gate.fis")["inputs"][0]["terms"][0]
        False
    """
    from fuzzypass.fuzzy import MEMBERSHIP_KINDS

    def variables(vs: tuple[Any, ...], lowers: tuple[tuple[Any, ...], ...]) -> list[dict[str, Any]]:
        out = []
        for i, v in enumerate(vs):
            xs = np.linspace(v.range[0], v.range[1], points)
            terms = []
            for k, t in enumerate(v.terms):
                kind = MEMBERSHIP_KINDS[t.kind]  # a valid system's kinds are all known
                curve = np.zeros(0) if kind.sugeno else kind.function(xs, t.params)
                term = {
                    "name": t.name,
                    "kind": t.kind,
                    "params": list(t.params),
                    "curve": rounded_or_none(curve, 4),
                }
                if i < len(lowers) and not kind.sugeno:
                    term["lower"] = rounded_or_none(lower_curve(t, lowers[i][k], xs), 4)
                terms.append(term)
            out.append({"name": v.name, "range": list(v.range), "x": rounded_or_none(xs, 4), "terms": terms})
        return out

    upper = upper_of(system)
    body: dict[str, Any] = {
        "source": source,
        "name": upper.name,
        "type": upper.type,
        "methods": {
            "and": upper.and_method,
            "or": upper.or_method,
            "implication": upper.imp_method,
            "aggregation": upper.agg_method,
            "defuzzification": upper.defuzz_method,
        },
        "inputs": variables(upper.inputs, system.input_lowers if is_type2(system) else ()),
        "outputs": variables(upper.outputs, system.output_lowers if is_type2(system) else ()),
        "rules": [upper.rules[i].describe(upper) for i in shown_rules(None, len(upper.rules)).tolist()],
        "rules_total": len(upper.rules),
    }
    if is_type2(system):
        body["type2"] = True
        body["type_reduction"] = system.type_reduction
    return body
