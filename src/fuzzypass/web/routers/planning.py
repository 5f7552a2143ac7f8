"""Planning routes: the model, random scenes, plans, single passes, grade maps and simulated kicks.

Example:
    >>> sorted(r.path for r in router.routes)[:3]
    ['/api/grade_map', '/api/health', '/api/model']
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse

from fuzzypass.fuzzy import FuzzySystem, explain
from fuzzypass.model import PassModel
from fuzzypass.planner import evaluate_pass, grade_map, plan
from fuzzypass.simulate import simulate_pass
from fuzzypass.util import finite_or_none, fresh_seed
from fuzzypass.web.schemas import (
    GradeMapRequest,
    PassRequest,
    PlanRequest,
    RandomRequest,
    ScenarioRequest,
    SimulateRequest,
    explanation_json,
    plan_json,
    scenario_of,
)
from fuzzypass.world import random_scenario

__all__ = ["router"]

router = APIRouter(prefix="/api")


def _model(request: Request) -> PassModel:
    model: PassModel = request.app.state.model
    return model


def _system(request: Request) -> tuple[str, FuzzySystem]:
    current: tuple[str, FuzzySystem] = request.app.state.sessions.get(request.state.sid)
    return current


@router.get("/health")
def health() -> dict[str, str]:
    """Whether the server answers."""
    return {"status": "ok"}


@router.get("/model")
def model_route(request: Request) -> dict[str, Any]:
    """The pass model: inputs, grade (range of this session's system), candidates, defaults, presets."""
    model = _model(request)
    _, system = _system(request)
    return model.to_dict(model.check(system))


@router.post("/random")
def random(body: RandomRequest, request: Request) -> dict[str, Any]:
    """The paper's Random Positioning (a fresh seed, returned, when none is given)."""
    seed = body.seed if body.seed is not None else fresh_seed()
    scene = random_scenario(seed, body.preset, body.players, speeds=_model(request).speeds)
    return {"scenario": scene.to_dict(), "seed": seed}


def _timed_json(body: dict[str, Any], name: str, start: float) -> JSONResponse:
    """Answer ``body`` as JSON, saying in a ``Server-Timing`` header how long the server computed.

    The body holds only JSON types already, so it is encoded directly (no second walk through
    FastAPI's encoder: a 11 v 11 plan is about 700 numbers, and that walk cost more than the plan).
    """
    ms = (time.perf_counter() - start) * 1e3
    return JSONResponse(body, headers={"Server-Timing": f"{name};dur={ms:.3f}"})


@router.post("/plan", response_class=JSONResponse)
def plan_route(body: PlanRequest, request: Request) -> JSONResponse:
    """The plan of a scene with this session's system (``Server-Timing: plan;dur=<ms>``)."""
    start = time.perf_counter()
    scene = scenario_of(body.scenario)
    source, system = _system(request)
    result = plan(
        scene, system, dynamic=body.dynamic, radii=body.radii, angles=body.angles, model=_model(request)
    )
    out = plan_json(result)
    out["system"] = source
    return _timed_json(out, "plan", start)


@router.post("/pass")
def pass_route(body: PassRequest, request: Request) -> dict[str, Any]:
    """One pass (the Destination panel) and its rule viewer."""
    scene = scenario_of(body.scenario)
    _, system = _system(request)
    e = evaluate_pass(scene, body.receiver, body.pass_point, system, model=_model(request))
    x = np.array([e.clipped[k] for k in e.clipped])
    return {
        "receiver": e.receiver,
        "pass_point": list(e.pass_point),
        "grade": e.grade,
        "inputs": {k: finite_or_none(v) for k, v in e.inputs.items()},
        "clipped": e.clipped,
        "move": e.move,
        "reachable": e.reachable,
        "explain": explanation_json(system, explain(system, x)),
    }


@router.post("/grade_map", response_class=JSONResponse)
def grade_map_route(body: GradeMapRequest, request: Request) -> JSONResponse:
    """The grade of a pass to every cell of a grid (``Server-Timing: grade_map;dur=<ms>``)."""
    start = time.perf_counter()
    scene = scenario_of(body.scenario)
    _, system = _system(request)
    m = grade_map(scene, body.nx, body.ny, system, model=_model(request))
    out = {
        "x": m.x.round(6).tolist(),
        "y": m.y.round(6).tolist(),
        "grades": np.round(m.grades, 3).tolist(),
    }
    return _timed_json(out, "grade_map", start)


@router.post("/simulate")
def simulate_route(body: SimulateRequest, request: Request) -> dict[str, Any]:
    """Send the ball: one kick (a fresh seed, returned, when none is given)."""
    scene = scenario_of(body.scenario)
    seed = body.seed if body.seed is not None else fresh_seed()
    result = simulate_pass(
        scene,
        body.receiver,
        body.pass_point,
        seed,
        kick_sigma_deg=body.kick_sigma_deg,
        model=_model(request),
    )
    out = result.to_dict()
    out["speeds"] = {"ball": scene.speeds.ball, "robot": scene.speeds.robot}
    return out


@router.post("/scenario/validate")
def validate(body: ScenarioRequest) -> dict[str, Any]:
    """Check a scene (a 422 names the problem)."""
    scene = scenario_of(body.scenario)
    return {"ok": True, "scenario": scene.to_dict()}
