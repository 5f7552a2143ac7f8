"""Planning routes: the model, random scenes, plans, single passes, grade maps and simulated kicks.

Plans, passes and grade maps are estimated first (:mod:`fuzzypass.budget`) and run by
:func:`run_budgeted`: in a thread when cheap, in a worker process with the time limit when
not, refused with a 422 when over the maximum cost.

Example:
    >>> sorted(r.path for r in router.routes)[:3]
    ['/api/grade_map', '/api/health', '/api/model']
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import orjson
from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse, Response

from fuzzypass.action_sim import ActionResult, simulate_chip, simulate_shot
from fuzzypass.budget import BudgetError, Limits, grade_map_cost, pass_cost, plan_cost, simulate_cost
from fuzzypass.fuzzy import FuzzySystem
from fuzzypass.model import PassModel
from fuzzypass.pass_rules import REFUSAL_KEYS, REFUSALS
from fuzzypass.physics import Physics
from fuzzypass.simulate import PassResult, simulate_pass
from fuzzypass.util import fresh_seed
from fuzzypass.web.jobs import grade_map_job, model_ref, pass_job, physics_ref, plan_job
from fuzzypass.web.parameters import physics_json
from fuzzypass.web.scheduler import Scheduler
from fuzzypass.web.schemas import (
    GradeMapRequest,
    PassRequest,
    PlanRequest,
    RandomRequest,
    ScenarioRequest,
    SimulateRequest,
    physics_of,
    scenario_of,
)
from fuzzypass.web.type2_view import AnySystem, cost_system
from fuzzypass.web.workers import WorkerPool
from fuzzypass.world import Scenario, random_scenario

__all__ = ["router", "run_budgeted", "simulation_motion"]

router = APIRouter(prefix="/api")


def _model(request: Request) -> PassModel:
    model: PassModel = request.app.state.model
    return model


def _limits(request: Request) -> Limits:
    limits: Limits = request.app.state.limits
    return limits


async def run_budgeted(
    request: Request, what: str, cost: int, job: Callable[..., Any], system: AnySystem | None, *args: Any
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


def _system(request: Request) -> tuple[str, AnySystem]:
    current: tuple[str, AnySystem] = request.app.state.sessions.get(request.state.sid)
    return current


def _costed(request: Request) -> tuple[str, AnySystem, FuzzySystem, int]:
    """The session's source and system, the type-1 system its cost is estimated on, and the factor."""
    source, system = _system(request)
    costed, factor = cost_system(system)
    return source, system, costed, factor


@router.get("/health")
async def health() -> dict[str, str]:
    """Whether the server answers (on the event loop: it answers while every worker is busy)."""
    return {"status": "ok"}


@router.get("/model")
def model_route(request: Request) -> dict[str, Any]:
    """The pass model: inputs, grade (range of this session's system), candidates, defaults, presets.

    Also ``"refusals"``: why a candidate is not rated, by code (the codes of a plan's
    ``receivers[].refused``), each ``{"key", "text"}``: the rule's key in an option's
    ``"refused"`` counts and in ``POST /api/pass``'s ``"refused"`` (``null`` for a code that is
    no rule: rated, off the field or out of reach), and its words.
    """
    model = _model(request)
    _, system = _system(request)
    body = model.to_dict(model.check(system))
    body["refusals"] = [{"key": REFUSAL_KEYS.get(code), "text": text} for code, text in enumerate(REFUSALS)]
    return body


@router.get("/physics")
def physics_route() -> dict[str, Any]:
    """The pass physics: each model's default ``physics`` object and the page's parameter panel."""
    return physics_json()


@router.post("/random")
def random(body: RandomRequest, request: Request) -> dict[str, Any]:
    """The paper's Random Positioning (a fresh seed, returned, when none is given)."""
    seed = body.seed if body.seed is not None else fresh_seed()
    scene = random_scenario(seed, body.preset, body.players, speeds=_model(request).speeds)
    return {"scenario": scene.to_dict(), "seed": seed}


def _timed_json(body: dict[str, Any], name: str, start: float) -> Response:
    """Answer ``body`` as JSON, saying in a ``Server-Timing`` header how long the server computed.

    The body holds only JSON types already, so it is encoded directly (no second walk through
    FastAPI's encoder: a 11 v 11 plan is about 700 numbers, and that walk cost more than the plan),
    and by orjson: the encoding runs on the event loop, where ``json`` took 0.6 ms for an 11 v 11
    dynamic plan and 1.5 ms for a 120 x 80 grade map (orjson: 0.03 and 0.18 ms). Floats are written
    as ``json`` writes them (the shortest text that reads back the same number).
    """
    ms = (time.perf_counter() - start) * 1e3
    return Response(
        orjson.dumps(body), media_type="application/json", headers={"Server-Timing": f"{name};dur={ms:.3f}"}
    )


@router.post("/plan", response_class=JSONResponse)
async def plan_route(body: PlanRequest, request: Request) -> Response:
    """The plan of a scene with this session's system (``Server-Timing: plan;dur=<ms>``).

    Each receiver also lists the candidates a rule of the game refused (``refused``: ``[x, y,
    code]``, the codes' words in ``GET /api/model``'s ``refusals``); with ``"peers": true`` the
    answer adds ``peers``, the rival policies' choices (:mod:`fuzzypass.web.rivals`); with
    ``"shots"``/``"chips"`` the plan rates a shot and chips too (every option then has ``"action"``).
    """
    start = time.perf_counter()
    scene = scenario_of(body.scenario)
    source, system, costed, factor = _costed(request)
    model = _model(request)
    physics = physics_of(body.physics, scene)
    cost = plan_cost(scene, costed, body.dynamic, body.radii, body.angles, model, physics)
    if body.peers:  # the rivals rate the dynamic candidates: about one and a half plans (web.rivals)
        cost += 2 * plan_cost(scene, costed, True, body.radii, body.angles, model, physics)
    if body.shots or body.chips:  # a shot is one row more; the chips two per receiver
        extra = plan_cost(scene, costed, False, body.radii, body.angles, model, physics)
        cost += extra * (1 + 2 * body.chips)
    cost *= factor
    args = (
        scene,
        body.dynamic,
        body.radii,
        body.angles,
        model_ref(model),
        physics_ref(physics),
        body.peers,
        body.shots,
        body.chips,
    )
    out = await run_budgeted(request, "plan", cost, plan_job, system, *args)
    out["system"] = source
    return _timed_json(out, "plan", start)


@router.post("/pass")
async def pass_route(body: PassRequest, request: Request) -> dict[str, Any]:
    """One pass (the Destination panel) and its rule viewer."""
    scene = scenario_of(body.scenario)
    _, system, costed, factor = _costed(request)
    model = _model(request)
    physics = physics_of(body.physics, scene)
    cost = pass_cost(scene, costed, model, physics) * factor
    args = (scene, body.receiver, body.pass_point, model_ref(model), physics_ref(physics))
    out: dict[str, Any] = await run_budgeted(request, "pass", cost, pass_job, system, *args)
    return out


@router.post("/grade_map", response_class=JSONResponse)
async def grade_map_route(body: GradeMapRequest, request: Request) -> Response:
    """The grade of a pass to every cell of a grid (``Server-Timing: grade_map;dur=<ms>``)."""
    start = time.perf_counter()
    scene = scenario_of(body.scenario)
    _, system, costed, factor = _costed(request)
    model = _model(request)
    physics = physics_of(body.physics, scene)
    cost = grade_map_cost(scene, body.nx, body.ny, costed, model, physics) * factor
    args = (scene, body.nx, body.ny, model_ref(model), physics_ref(physics))
    out = await run_budgeted(request, "grade_map", cost, grade_map_job, system, *args)
    return _timed_json(out, "grade_map", start)


def _kick(
    body: SimulateRequest, scene: Scenario, seed: int, model: PassModel, physics: Physics
) -> PassResult:
    """The request's action kicked once: a pass, a shot or a chip."""
    how: dict[str, Any] = {"kick_sigma_deg": body.kick_sigma_deg, "model": model, "physics": physics}
    if body.action == "shot":
        return simulate_shot(scene, body.pass_point, seed, **how)
    assert body.receiver is not None  # SimulateRequest.check
    if body.action == "chip":
        return simulate_chip(scene, body.receiver, body.pass_point, body.kick_speed, seed, **how)
    return simulate_pass(scene, body.receiver, body.pass_point, seed, **how)


def _simulate(
    body: SimulateRequest, scene: Scenario, seed: int, model: PassModel, physics: Physics
) -> dict[str, Any]:
    result = _kick(body, scene, seed, model, physics)
    out = result.to_dict()
    out["speeds"] = {"ball": scene.speeds.ball, "robot": scene.speeds.robot}
    out.update(simulation_motion(result))
    return out


def simulation_motion(result: PassResult) -> dict[str, Any]:
    """What the page needs to play back a slowing ball and accelerating robots (realistic physics only).

    The page moves the ball ``BallModel.distance(kick_speed, t)`` along ``velocity`` (the closed
    form, over ``physics.ball`` of the answer) and each runner ``RobotModel.distance(t, delay)``
    toward its target (``physics.robot`` for ours, ``physics.opponent`` for the opponents when the
    answer's physics has it, else ``physics.robot``; ``delays[side]``); ``stop_time`` is when the
    ball stops.
    Under the paper's physics: nothing (a constant-speed ball, robots at the scene's speed).

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 0, "y": 0},
        ...   {"id": 2, "x": 4, "y": 0}], "opponents": [], "possessor": 1}''')
        >>> m = simulation_motion(simulate_pass(s, 2, (4, 0), 0, physics="realistic"))
        >>> round(m["kick_speed"], 2), round(m["stop_time"], 2), m["delays"]
        (4.56, 8.43, {'team': 0.05, 'opponents': 0.2})
        >>> simulation_motion(simulate_pass(s, 2, (4, 0), 0))
        {}
    """
    phys = result.physics
    if phys is None:
        return {}
    v0 = math.hypot(*result.velocity)
    stop = None
    if isinstance(result, ActionResult) and result.kick_speed is not None:  # a shot's, a chip's own
        v0, stop = result.kick_speed, result.stop_time
    if stop is None:
        stop = float(phys.ball.stop_time(v0))
    return {
        "kick_speed": v0,
        "stop_time": stop,
        "delays": {"team": phys.delay_receiver, "opponents": phys.delay_opponent},
    }


@router.post("/simulate")
async def simulate_route(body: SimulateRequest, request: Request) -> dict[str, Any]:
    """Send the ball: one kick of a pass, a shot or a chip (a fresh seed, returned, when none is given).

    No fuzzy system: cheap. ``"action"`` (default ``"pass"``: the answer as it always was) names
    what is kicked; a shot's and a chip's answers add ``"action"``, ``"kick_speed"``, a shot's
    ``"aim"`` (``"receiver"`` null, outcome ``"goal"`` among the others) and a chip's ``"path"``,
    its flight as ``[t, x, y, z]`` samples (:mod:`fuzzypass.action_sim`).
    """
    scene = scenario_of(body.scenario)
    cost = simulate_cost(scene)
    _limits(request).check("simulate", cost)
    physics = physics_of(body.physics, scene)
    body.check(physics)
    seed = body.seed if body.seed is not None else fresh_seed()
    scheduler: Scheduler = request.app.state.scheduler
    out: dict[str, Any] = await scheduler.run(cost, _simulate, body, scene, seed, _model(request), physics)
    return out


@router.post("/scenario/validate")
def validate(body: ScenarioRequest) -> dict[str, Any]:
    """Check a scene (a 422 names the problem)."""
    scene = scenario_of(body.scenario)
    return {"ok": True, "scenario": scene.to_dict()}
