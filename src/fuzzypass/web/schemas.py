"""Request and response bodies of the simulator's JSON API: the only place JSON meets numpy.

Example:
    >>> PlanRequest.model_validate({"scenario": {"team": [], "opponents": [], "possessor": 1}}).radii
    4
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, StrictInt

from fuzzypass.fuzzy import Explanation, FuzzySystem
from fuzzypass.planner import Plan
from fuzzypass.world import Scenario, ScenarioError

__all__ = [
    "ChooseRequest",
    "GradeMapRequest",
    "PassRequest",
    "PlanRequest",
    "RandomRequest",
    "ScenarioRequest",
    "SimulateRequest",
    "explanation_json",
    "plan_json",
    "scenario_of",
    "system_json",
]


Coordinate = Annotated[float, Field(ge=-1000.0, le=1000.0)]


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid")


class RandomRequest(_Body):
    """``POST /api/random``: the paper's Random Positioning."""

    preset: Literal["paper", "ssl-a", "ssl-b"] = "paper"
    players: int | None = Field(default=None, ge=2, le=11)
    seed: int | None = Field(default=None, ge=0, le=2**63 - 1)


class ScenarioRequest(_Body):
    """``POST /api/scenario/validate``: check a scene (a 422 names the problem)."""

    scenario: dict[str, Any]


class PlanRequest(_Body):
    """``POST /api/plan``."""

    scenario: dict[str, Any]
    dynamic: bool = True
    radii: int = Field(default=4, ge=0, le=12)
    angles: int = Field(default=16, ge=0, le=64)


class PassRequest(_Body):
    """``POST /api/pass``: one pass (the Destination panel) and its rule viewer."""

    scenario: dict[str, Any]
    receiver: StrictInt
    pass_point: tuple[Coordinate, Coordinate] | None = None


class GradeMapRequest(_Body):
    """``POST /api/grade_map``."""

    scenario: dict[str, Any]
    nx: int = Field(default=120, ge=2, le=400)
    ny: int = Field(default=80, ge=2, le=300)


class SimulateRequest(_Body):
    """``POST /api/simulate``: send the ball."""

    scenario: dict[str, Any]
    receiver: StrictInt
    pass_point: tuple[Coordinate, Coordinate] | None = None
    seed: int | None = Field(default=None, ge=0, le=2**63 - 1)
    kick_sigma_deg: float = Field(default=2.0, ge=0.0, le=45.0)


class ChooseRequest(_Body):
    """``POST /api/system/choose``."""

    name: Literal["paper", "tuned"]


def scenario_of(obj: dict[str, Any]) -> Scenario:
    """The scenario of a request, with ``scenario.`` before the path of any error."""
    try:
        return Scenario.from_dict(obj)
    except ScenarioError as exc:
        raise ScenarioError(f"scenario.{exc.path}" if exc.path else "scenario", exc.problem) from None


def _num(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def plan_json(p: Plan) -> dict[str, Any]:
    """The plan of ``pass-model.md`` plus what the page draws: candidates, grades and disks."""
    body = p.to_dict()
    body["dynamic"] = p.dynamic
    body["receivers"] = [
        {
            "receiver": int(rid),
            "disk": {"x": float(p.disks[i, 0]), "y": float(p.disks[i, 1]), "r": float(p.disks[i, 2])},
            "candidates": [
                [float(c[0]), float(c[1]), _num(g)]
                for c, g, ok in zip(p.candidates[i], p.candidate_grades[i], p.valid[i], strict=True)
                if ok
            ],
        }
        for i, rid in enumerate(p.receivers)
    ]
    return body


def _round(a: np.ndarray, digits: int = 6) -> list[Any]:
    return [None if not math.isfinite(v) else round(float(v), digits) for v in np.ravel(a)]


def explanation_json(system: FuzzySystem, e: Explanation) -> dict[str, Any]:
    """What the Rule Viewer draws (the paper's Fig. 19)."""
    rules = []
    for r, rule in enumerate(system.rules):
        rules.append(
            {
                "index": r + 1,
                "text": rule.describe(system),
                "antecedent": [float(v) for v in rule.antecedent],
                "consequent": [float(v) for v in rule.consequent],
                "degrees": _round(e.antecedents[r]),
                "firing": float(e.firing[r]),
            }
        )
    return {
        "inputs": [float(v) for v in e.inputs],
        "degrees": [_round(d) for d in e.degrees],
        "rules": rules,
        "samples": [_round(s) for s in e.samples],
        "aggregated": [_round(a) for a in e.aggregated],
        "outputs": [_num(v) for v in e.outputs],
        "nothing_fired": [bool(v) for v in e.nothing_fired],
    }


def system_json(system: FuzzySystem, source: str, points: int = 121) -> dict[str, Any]:
    """The current fuzzy system: variables with sampled membership curves, rules in words."""
    from fuzzypass.fuzzy.membership import MEMBERSHIP

    def variables(vs: tuple[Any, ...]) -> list[dict[str, Any]]:
        out = []
        for v in vs:
            xs = np.linspace(v.range[0], v.range[1], points)
            terms = []
            for t in v.terms:
                curve = MEMBERSHIP[t.kind](xs, t.params) if t.kind in MEMBERSHIP else np.zeros(0)
                terms.append(
                    {"name": t.name, "kind": t.kind, "params": list(t.params), "curve": _round(curve, 4)}
                )
            out.append({"name": v.name, "range": list(v.range), "x": _round(xs, 4), "terms": terms})
        return out

    return {
        "source": source,
        "name": system.name,
        "type": system.type,
        "methods": {
            "and": system.and_method,
            "or": system.or_method,
            "implication": system.imp_method,
            "aggregation": system.agg_method,
            "defuzzification": system.defuzz_method,
        },
        "inputs": variables(system.inputs),
        "outputs": variables(system.outputs),
        "rules": [r.describe(system) for r in system.rules],
    }
