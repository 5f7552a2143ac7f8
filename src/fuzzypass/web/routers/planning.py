"""Planning routes: the model, random scenes, plans, single passes, grade maps and simulated kicks.

Plans, passes and grade maps are estimated first (:mod:`fuzzypass.budget`) and run by
:func:`run_budgeted`: in a thread when cheap, in a worker process with the time limit when
not, refused with a 422 when over the maximum cost.

Example:
    >>> sorted(r.path for r in router.routes)[:3]
    ['/api/grade_map', '/api/health', '/api/model']
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse

from fuzzypass.budget import BudgetError, Limits, grade_map_cost, pass_cost, plan_cost, simulate_cost
from fuzzypass.fuzzy import FuzzySystem
from fuzzypass.model import PassModel
from fuzzypass.simulate import simulate_pass
from fuzzypass.util import fresh_seed
from fuzzypass.web.jobs import grade_map_job, model_ref, pass_job, plan_job
from fuzzypass.web.scheduler import Scheduler
from fuzzypass.web.schemas import (
    GradeMapRequest,
    PassRequest,
    PlanRequest,
    RandomRequest,
    ScenarioRequest,
    SimulateRequest,
    scenario_of,
)
from fuzzypass.web.workers import WorkerPool
from fuzzypass.world import random_scenario

__all__ = ["router", "run_budgeted"]

router = APIRouter(prefix="/api")


def _model(request: Request) -> PassModel:
    model: PassModel = request.app.state.model
    return model


def _limits(request: Request) -> Limits:
    limits: Limits = request.app.state.limits
    return limits


async def run_budgeted(
    request: Request, what: str, cost: int, job: Callable[..., Any], system: FuzzySystem | None, *args: Any
) -> Any:
    """Run ``job(system, *args)`` within the app's :class:`~fuzzypass.budget.Limits`.

    Over ``max_cost``: refused (:class:`~fuzzypass.budget.BudgetError`, a 422) before any work.
    Up to ``in_process``: in a thread of this process, as many at a time as there are cores
    (:class:`~fuzzypass.web.scheduler.Scheduler`, cheapest first with ageing). Between: in a
    worker process with the time limit (a 503 past it, and the worker is killed).
    """
    limits = _limits(request)
    where = limits.where(cost)
    if where == "refused":
        raise BudgetError(what, cost, limits.max_cost)
    if where == "in-process":
        scheduler: Scheduler = request.app.state.scheduler
        return await scheduler.run(cost, job, system, *args)
    pool: WorkerPool = request.app.state.workers
    return await pool.run(job, system, *args, disconnected=request.is_disconnected)


def _system(request: Request) -> tuple[str, FuzzySystem]:
    current: tuple[str, FuzzySystem] = request.app.state.sessions.get(request.state.sid)
    return current


@router.get("/health")
async def health() -> dict[str, str]:
    """Whether the server answers (on the event loop: it answers while every worker is busy)."""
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
async def plan_route(body: PlanRequest, request: Request) -> JSONResponse:
    """The plan of a scene with this session's system (``Server-Timing: plan;dur=<ms>``)."""
    start = time.perf_counter()
    scene = scenario_of(body.scenario)
    source, system = _system(request)
    model = _model(request)
    cost = plan_cost(scene, system, body.dynamic, body.radii, body.angles, model, body.physics)
    args = (scene, body.dynamic, body.radii, body.angles, model_ref(model), body.physics)
    out = await run_budgeted(request, "plan", cost, plan_job, system, *args)
    out["system"] = source
    return _timed_json(out, "plan", start)


@router.post("/pass")
async def pass_route(body: PassRequest, request: Request) -> dict[str, Any]:
    """One pass (the Destination panel) and its rule viewer."""
    scene = scenario_of(body.scenario)
    _, system = _system(request)
    model = _model(request)
    cost = pass_cost(scene, system, model, body.physics)
    args = (scene, body.receiver, body.pass_point, model_ref(model), body.physics)
    out: dict[str, Any] = await run_budgeted(request, "pass", cost, pass_job, system, *args)
    return out


@router.post("/grade_map", response_class=JSONResponse)
async def grade_map_route(body: GradeMapRequest, request: Request) -> JSONResponse:
    """The grade of a pass to every cell of a grid (``Server-Timing: grade_map;dur=<ms>``)."""
    start = time.perf_counter()
    scene = scenario_of(body.scenario)
    _, system = _system(request)
    model = _model(request)
    cost = grade_map_cost(scene, body.nx, body.ny, system, model, body.physics)
    args = (scene, body.nx, body.ny, model_ref(model), body.physics)
    out = await run_budgeted(request, "grade_map", cost, grade_map_job, system, *args)
    return _timed_json(out, "grade_map", start)


def _simulate(body: SimulateRequest, scene: Any, seed: int, model: PassModel) -> dict[str, Any]:
    result = simulate_pass(
        scene, body.receiver, body.pass_point, seed, kick_sigma_deg=body.kick_sigma_deg, model=model
    )
    out = result.to_dict()
    out["speeds"] = {"ball": scene.speeds.ball, "robot": scene.speeds.robot}
    return out


@router.post("/simulate")
async def simulate_route(body: SimulateRequest, request: Request) -> dict[str, Any]:
    """Send the ball: one kick (a fresh seed, returned, when none is given; no fuzzy system: cheap)."""
    scene = scenario_of(body.scenario)
    cost = simulate_cost(scene)
    _limits(request).check("simulate", cost)
    seed = body.seed if body.seed is not None else fresh_seed()
    scheduler: Scheduler = request.app.state.scheduler
    out: dict[str, Any] = await scheduler.run(cost, _simulate, body, scene, seed, _model(request))
    return out


@router.post("/scenario/validate")
def validate(body: ScenarioRequest) -> dict[str, Any]:
    """Check a scene (a 422 names the problem)."""
    scene = scenario_of(body.scenario)
    return {"ok": True, "scenario": scene.to_dict()}
