"""The simulation page's server: FastAPI routes over the library (extra ``web``).

Routes translate JSON to library calls and back (:mod:`fuzzypass.web.schemas`
holds the bodies). Every static file ships in the package: the page works with
no network. A browser session (a cookie) may upload its own ``.fis``; that
replaces the system for that session only.

Example:
    >>> from fastapi.testclient import TestClient
    >>> client = TestClient(create_app())
    >>> client.post("/api/random", json={"seed": 1}).json()["scenario"]["possessor"] in range(1, 6)
    True
"""

from __future__ import annotations

import secrets
import threading
from collections import OrderedDict
from collections.abc import Awaitable, Callable, MutableMapping
from importlib import resources
from typing import Any

import numpy as np
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import HTMLResponse, JSONResponse, PlainTextResponse
from fastapi.staticfiles import StaticFiles
from swagger_ui_bundle import swagger_ui_path

from fuzzypass.fuzzy import (
    BUILTIN_SYSTEMS,
    FisFormatError,
    FuzzySystem,
    SystemError_,
    dumps,
    explain,
    load_system,
    loads,
)
from fuzzypass.planner import evaluate_pass, grade_map, plan
from fuzzypass.simulate import simulate_pass
from fuzzypass.web.schemas import (
    ChooseRequest,
    GradeMapRequest,
    PassRequest,
    PlanRequest,
    RandomRequest,
    ScenarioRequest,
    SimulateRequest,
    explanation_json,
    plan_json,
    scenario_of,
    system_json,
)
from fuzzypass.world import ScenarioError, random_scenario

__all__ = ["MAX_BODY", "create_app"]

#: Largest request body accepted (bytes); larger ones get 413.
MAX_BODY = 1 << 20
COOKIE = "fuzzypass_session"
MAX_SESSIONS = 2000

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


class BodyLimit:
    """ASGI middleware: refuse request bodies over ``limit`` bytes with 413, streamed or not."""

    def __init__(self, app: ASGIApp, limit: int = MAX_BODY) -> None:
        self.app = app
        self.limit = limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        for name, value in scope.get("headers", []):
            if name == b"content-length":
                try:
                    too_big = int(value) > self.limit
                except ValueError:
                    too_big = True
                if too_big:
                    await self._refuse(scope, receive, send)
                    return
        seen = 0

        async def limited() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.limit:
                    raise _TooLarge
            return message

        try:
            await self.app(scope, limited, send)
        except _TooLarge:
            await self._refuse(scope, receive, send)

    async def _refuse(self, scope: Scope, receive: Receive, send: Send) -> None:
        resp = JSONResponse({"detail": f"request body is larger than {self.limit} bytes"}, status_code=413)
        await resp(scope, receive, send)


class _TooLarge(Exception):
    pass


class SessionCookie:
    """ASGI middleware: give every browser a random session id in a cookie (``request.state.sid``)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        sid = None
        for name, value in scope.get("headers", []):
            if name == b"cookie":
                for part in value.decode("latin-1").split(";"):
                    key, _, val = part.strip().partition("=")
                    if key == COOKIE and 0 < len(val) <= 64 and val.isalnum():
                        sid = val
        fresh = sid is None
        if sid is None:
            sid = secrets.token_hex(16)
        scope.setdefault("state", {})["sid"] = sid

        async def send_with_cookie(message: Message) -> None:
            if fresh and message["type"] == "http.response.start":
                cookie = f"{COOKIE}={sid}; Path=/; Max-Age=2592000; HttpOnly; SameSite=Lax"
                message["headers"] = [*message.get("headers", []), (b"set-cookie", cookie.encode())]
            await send(message)

        await self.app(scope, receive, send_with_cookie)


class Sessions:
    """Per-browser systems (uploaded or chosen), a bounded LRU; the default is shared."""

    def __init__(self, limit: int = MAX_SESSIONS) -> None:
        self._items: OrderedDict[str, tuple[str, FuzzySystem]] = OrderedDict()
        self._lock = threading.Lock()
        self.limit = limit

    def get(self, sid: str | None) -> tuple[str, FuzzySystem]:
        with self._lock:
            if sid is not None and sid in self._items:
                self._items.move_to_end(sid)
                return self._items[sid]
        return "paper", load_system("paper")

    def set(self, sid: str, source: str, system: FuzzySystem) -> None:
        with self._lock:
            self._items[sid] = (source, system)
            self._items.move_to_end(sid)
            while len(self._items) > self.limit:
                self._items.popitem(last=False)


def _static_dir() -> str:
    return str(resources.files("fuzzypass").joinpath("web", "static"))


def create_app() -> FastAPI:
    """Build the application (one per server; sessions live in it)."""
    app = FastAPI(
        title="fuzzypass simulator",
        description="Plan, grade and simulate passes with the paper's fuzzy system.",
        version="0.1.0",
        docs_url=None,  # served below from packaged assets: FastAPI's default pulls them from a CDN
        redoc_url=None,
    )
    sessions = Sessions()
    app.state.sessions = sessions

    @app.exception_handler(RequestValidationError)
    async def bad_request(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = exc.errors()
        first = errors[0] if errors else {"loc": (), "msg": "invalid request"}
        where = ".".join(str(p) for p in first.get("loc", ()) if p != "body") or "body"
        return JSONResponse(
            {"detail": f"{where}: {first.get('msg', 'invalid')}", "field": where, "errors": _plain(errors)},
            status_code=422,
        )

    @app.exception_handler(ScenarioError)
    async def bad_scene(request: Request, exc: ScenarioError) -> JSONResponse:
        return JSONResponse({"detail": str(exc), "field": exc.path}, status_code=422)

    @app.exception_handler(ValueError)
    async def bad_value(request: Request, exc: ValueError) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=422)

    def current(request: Request) -> tuple[str, FuzzySystem]:
        return sessions.get(request.state.sid)

    def available() -> list[str]:
        names = []
        for name in BUILTIN_SYSTEMS:
            try:
                load_system(name)
            except OSError:
                continue
            names.append(name)
        return names

    def system_body(system: FuzzySystem, source: str) -> dict[str, Any]:
        body = system_json(system, source)
        body["available"] = available()
        return body

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    def index() -> HTMLResponse:
        html = resources.files("fuzzypass").joinpath("web", "static", "index.html").read_text("utf-8")
        return HTMLResponse(html)

    @app.get("/docs", include_in_schema=False)
    def docs() -> HTMLResponse:
        return get_swagger_ui_html(
            openapi_url="/openapi.json",
            title="fuzzypass simulator API",
            swagger_js_url="/docs-assets/swagger-ui-bundle.js",
            swagger_css_url="/docs-assets/swagger-ui.css",
            swagger_favicon_url="/static/favicon.svg",
        )

    @app.get("/api/health")
    def health() -> dict[str, str]:
        return {"status": "ok"}

    @app.get("/api/model")
    def model_route() -> dict[str, Any]:
        from fuzzypass.world import BALL_RADIUS, CUSTOM_MAX_PLAYERS, FIELD_PRESETS, MIN_PLAYERS, ROBOT_RADIUS

        return {
            "name": "paper",
            "description": "The paper's four inputs, a constant-speed ball and robots at full speed at once.",
            "inputs": [
                {
                    "name": "distance",
                    "label": "distance",
                    "short": "dist",
                    "unit": "m",
                    "universe": [0.0, 18.0],
                    "description": "pass distance |AC| (m)",
                },
                {
                    "name": "line_danger",
                    "label": "line danger",
                    "short": "line",
                    "unit": "",
                    "universe": [0.0, 6.0],
                    "description": "danger of an opponent on the pass line",
                },
                {
                    "name": "receiver_danger",
                    "label": "receiver danger",
                    "short": "recv",
                    "unit": "",
                    "universe": [0.0, 6.0],
                    "description": "danger of an opponent near the pass point",
                },
                {
                    "name": "goal_distance",
                    "label": "goal distance",
                    "short": "goal",
                    "unit": "m",
                    "universe": [0.0, 18.0],
                    "description": "distance from the pass point to the goal centre (m)",
                },
            ],
            "grade": {
                "label": "grade",
                "output": 0,
                "range": [0.0, 20.0],
                "ramp": [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]],
            },
            "candidates": {"radii": 4, "angles": 16, "count": 66, "max_radii": 12, "max_angles": 64},
            "speeds": {"ball": 6.0, "robot": 2.0},
            "kick_sigma_deg": 2.0,
            "robot_radius": ROBOT_RADIUS,
            "ball_radius": BALL_RADIUS,
            "min_players": MIN_PLAYERS,
            "custom_max_players": CUSTOM_MAX_PLAYERS,
            "default_preset": "paper",
            "presets": {
                n: {
                    "length": p.field.length,
                    "width": p.field.width,
                    "goal_width": p.field.goal_width,
                    "default_players": p.default_players,
                    "max_players": p.max_players,
                }
                for n, p in FIELD_PRESETS.items()
            },
        }

    @app.post("/api/random")
    def random(body: RandomRequest) -> dict[str, Any]:
        seed = body.seed if body.seed is not None else int(np.random.SeedSequence().generate_state(1)[0])
        scene = random_scenario(seed, body.preset, body.players)
        return {"scenario": scene.to_dict(), "seed": seed}

    @app.post("/api/plan")
    def plan_route(body: PlanRequest, request: Request) -> dict[str, Any]:
        scene = scenario_of(body.scenario)
        source, system = current(request)
        result = plan(scene, system, dynamic=body.dynamic, radii=body.radii, angles=body.angles)
        out = plan_json(result)
        out["system"] = source
        return out

    @app.post("/api/pass")
    def pass_route(body: PassRequest, request: Request) -> dict[str, Any]:
        scene = scenario_of(body.scenario)
        _, system = current(request)
        e = evaluate_pass(scene, body.receiver, body.pass_point, system)
        x = np.array([e.clipped[k] for k in e.clipped])
        return {
            "receiver": e.receiver,
            "pass_point": list(e.pass_point),
            "grade": e.grade,
            "inputs": {k: (v if np.isfinite(v) else None) for k, v in e.inputs.items()},
            "clipped": e.clipped,
            "move": e.move,
            "reachable": e.reachable,
            "explain": explanation_json(system, explain(system, x)),
        }

    @app.post("/api/grade_map")
    def grade_map_route(body: GradeMapRequest, request: Request) -> dict[str, Any]:
        scene = scenario_of(body.scenario)
        _, system = current(request)
        m = grade_map(scene, body.nx, body.ny, system)
        return {
            "x": m.x.round(6).tolist(),
            "y": m.y.round(6).tolist(),
            "grades": np.round(m.grades, 3).tolist(),
        }

    @app.post("/api/simulate")
    def simulate_route(body: SimulateRequest) -> dict[str, Any]:
        scene = scenario_of(body.scenario)
        seed = body.seed if body.seed is not None else int(np.random.SeedSequence().generate_state(1)[0])
        result = simulate_pass(
            scene, body.receiver, body.pass_point, seed, kick_sigma_deg=body.kick_sigma_deg
        )
        out = result.to_dict()
        out["speeds"] = {"ball": scene.speeds.ball, "robot": scene.speeds.robot}
        return out

    @app.post("/api/scenario/validate")
    def validate(body: ScenarioRequest) -> dict[str, Any]:
        scene = scenario_of(body.scenario)
        return {"ok": True, "scenario": scene.to_dict()}

    @app.get("/api/system")
    def get_system(request: Request) -> dict[str, Any]:
        source, system = current(request)
        return system_body(system, source)

    @app.post("/api/system/choose")
    def choose(body: ChooseRequest, request: Request) -> dict[str, Any]:
        try:
            system = load_system(body.name)
        except OSError:
            return JSONResponse(  # type: ignore[return-value]
                {"detail": f"name: the {body.name!r} system is not installed"}, status_code=404
            )
        sessions.set(request.state.sid, body.name, system)
        return system_body(system, body.name)

    @app.post("/api/system/upload")
    async def upload(request: Request) -> Any:
        raw = await request.body()
        name = request.query_params.get("name", "upload.fis")[:200]
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError:
            text = raw.decode("latin-1")
        try:
            system = loads(text, source=name)
            if system.n_inputs != 4 or system.n_outputs < 1:
                raise SystemError_(
                    f"a pass system needs 4 inputs (distance, line_danger, receiver_danger, "
                    f"goal_distance) and an output; this one has {system.n_inputs} inputs"
                )
        except (FisFormatError, SystemError_) as exc:
            return JSONResponse({"detail": str(exc), "line": getattr(exc, "line", None)}, status_code=400)
        sessions.set(request.state.sid, f"uploaded: {name}", system)
        return system_body(system, f"uploaded: {name}")

    @app.get("/api/system/download")
    def download(request: Request) -> PlainTextResponse:
        _, system = current(request)
        safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in system.name) or "system"
        return PlainTextResponse(
            dumps(system),
            headers={"Content-Disposition": f'attachment; filename="{safe}.fis"'},
        )

    app.mount("/static", StaticFiles(directory=_static_dir()), name="static")
    app.mount("/docs-assets", StaticFiles(directory=str(swagger_ui_path)), name="docs-assets")
    app.add_middleware(SessionCookie)
    app.add_middleware(BodyLimit)  # outermost of ours
    return app


def _plain(errors: Any) -> Any:
    """Validation errors without non-JSON values (pydantic may include exceptions in ``ctx``)."""
    out = []
    for e in errors:
        item = {k: v for k, v in e.items() if k in ("loc", "msg", "type")}
        item["loc"] = [str(p) for p in item.get("loc", ())]
        out.append(item)
    return out


def serve(host: str = "127.0.0.1", port: int = 8000) -> None:  # pragma: no cover - runs forever
    """Run the server (blocking)."""
    import uvicorn

    uvicorn.run(create_app(), host=host, port=port, log_level="warning")
