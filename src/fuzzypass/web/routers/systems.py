"""The fuzzy system of a session: see it, choose a shipped one, upload or download a ``.fis`` or ``.fll``.

A session's system may be interval type-2 (a ``Version=3.0`` ``.fis``, MATLAB's
``mamfistype2``/``sugfistype2``): it is uploaded, chosen, planned with and
downloaded as a type-1 one is, and ``GET /api/system`` adds each set's lower
curve (:func:`~fuzzypass.web.schemas.system_json`). It has no ``.fll`` form.

Example:
    >>> sorted(r.path for r in router.routes)
    ['/api/system', '/api/system/choose', '/api/system/download', '/api/system/upload']
"""

from __future__ import annotations

import re
import unicodedata
from typing import Any
from urllib.parse import quote

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse, PlainTextResponse
from starlette.concurrency import run_in_threadpool

from fuzzypass.budget import parse_cost, system_bytes
from fuzzypass.fuzzy import FORMATS, PASS_SYSTEMS, FisFormatError, SystemError_, dumps
from fuzzypass.fuzzy.type2_fis import dumps as dumps_type2
from fuzzypass.model import ModelError, PassModel
from fuzzypass.web.jobs import model_ref, parse_job
from fuzzypass.web.routers.planning import run_budgeted
from fuzzypass.web.schemas import ChooseRequest, system_json
from fuzzypass.web.type2_view import AnySystem, builtin_system, is_type2
from fuzzypass.web.workers import unpack_system

__all__ = ["attachment", "router"]

router = APIRouter(prefix="/api/system")


def _available() -> list[str]:
    names = []
    for name in PASS_SYSTEMS:
        try:
            builtin_system(name)
        except (OSError, FisFormatError, SystemError_):
            continue
        names.append(name)
    return names


def _body(request: Request, system: AnySystem, source: str) -> dict[str, Any]:
    body = system_json(system, source)
    body["available"] = _available()
    model: PassModel = request.app.state.model
    body["warnings"] = model.warnings(system)
    return body


@router.get("")
def get_system(request: Request) -> dict[str, Any]:
    """This session's system: variables with sampled curves, rules in words."""
    source, system = request.app.state.sessions.get(request.state.sid)
    return _body(request, system, source)


@router.post("/choose")
def choose(body: ChooseRequest, request: Request) -> Any:
    """Plan with a shipped system in this session (a 400 if it does not fit the server's model)."""
    try:
        system = builtin_system(body.name)
    except OSError:
        return JSONResponse({"detail": f"name: the {body.name!r} system is not installed"}, status_code=404)
    model: PassModel = request.app.state.model
    try:
        model.check(system)
    except ModelError as exc:
        detail = f"name: the {body.name!r} system does not fit the {model.name!r} model: {exc}"
        return JSONResponse({"detail": detail}, status_code=400)
    request.app.state.sessions.set(request.state.sid, body.name, system)
    return _body(request, system, body.name)


@router.post("/upload")
async def upload(request: Request) -> Any:
    """Plan with an uploaded ``.fis`` or ``.fll`` (by ``name``) in this session (400 naming the broken line).

    The text is parsed off the event loop (in a thread, or in a worker process with the time
    limit when it is large). The answer is a summary (name, variables, rule count,
    warnings); ``GET /api/system`` has the whole system. A system too large for the upload
    memory budget gets a 413.
    """
    raw = await request.body()
    name = request.query_params.get("name", "upload.fis")[:200]
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    model: PassModel = request.app.state.model
    try:
        packed, warnings = await run_budgeted(
            request, "upload", parse_cost(len(raw)), parse_job, None, text, name, model_ref(model)
        )
    except (FisFormatError, SystemError_) as exc:
        return JSONResponse({"detail": str(exc), "line": getattr(exc, "line", None)}, status_code=400)
    except ModelError as exc:
        return JSONResponse({"detail": f"{name}: {exc}", "line": None}, status_code=400)
    system = await run_in_threadpool(unpack_system, packed)  # Python-level: the loop keeps running
    source = f"uploaded: {name}"
    size = system_bytes(system, len(raw))
    try:
        request.app.state.sessions.set(request.state.sid, source, system, size)
    except ValueError as exc:
        return JSONResponse({"detail": f"{name}: {exc}", "line": None}, status_code=413)
    return {
        "source": source,
        "name": system.name,
        "type": system.type,
        **({"type2": True, "type_reduction": system.type_reduction} if is_type2(system) else {}),
        "inputs": [v.name for v in system.inputs],
        "outputs": [v.name for v in system.outputs],
        "rules": len(system.rules),
        "memory": size,
        "warnings": warnings,
    }


@router.get("/download", response_model=None)
def download(request: Request, format: str = "fis") -> PlainTextResponse | JSONResponse:
    """This session's system as a ``.fis`` file (``?format=fll``: fuzzylite's ``.fll``), named after it.

    A system FLL cannot express (a name with a space, an Octave hedge, an interval type-2
    system, ...) gets a 400 that says why. A type-2 system's ``.fis`` is MATLAB's ``Version=3.0``
    form, as it was read.
    """
    if format not in FORMATS:
        return JSONResponse({"detail": f"format must be one of {', '.join(FORMATS)}"}, status_code=400)
    _, system = request.app.state.sessions.get(request.state.sid)
    if is_type2(system) and format != "fis":
        detail = f"cannot write a .{format} file: an interval type-2 system is written as a .fis only"
        return JSONResponse({"detail": detail}, status_code=400)
    try:
        text = dumps_type2(system) if is_type2(system) else dumps(system, format=format)
    except FisFormatError as exc:
        return JSONResponse({"detail": f"cannot write a .{format} file: {exc}"}, status_code=400)
    return PlainTextResponse(text, headers={"Content-Disposition": attachment(system.name, f".{format}")})


def attachment(name: str, suffix: str) -> str:
    r"""A ``Content-Disposition`` for a download called ``name + suffix`` (RFC 6266 with RFC 5987).

    ``filename`` is an ASCII fallback (accents dropped; quotes, backslashes,
    control characters and path separators replaced); ``filename*`` is the
    name in UTF-8, percent-encoded, with only control characters and path
    separators replaced.

    Example:
        >>> attachment("日本語système", ".fis")
        'attachment; filename="systeme.fis"; filename*=UTF-8\'\'%E6%97%A5%E6%9C%AC%E8%AA%9Esyst%C3%A8me.fis'
        >>> attachment('../a"b\\c', ".fis")
        'attachment; filename="a_b_c.fis"; filename*=UTF-8\'\'.._a%22b_c.fis'
    """
    full = "".join("_" if ch in "/\\" or unicodedata.category(ch)[0] == "C" else ch for ch in name)
    full = full.strip() or "system"
    ascii_ = "".join(
        ch if ch.isascii() and (ch.isalnum() or ch in "-_.") else "_"
        for ch in unicodedata.normalize("NFKD", full)
        if not unicodedata.combining(ch)
    )
    ascii_ = re.sub(r"_+", "_", ascii_).strip("._") or "system"
    return f"attachment; filename=\"{ascii_}{suffix}\"; filename*=UTF-8''{quote(full + suffix, safe='')}"
