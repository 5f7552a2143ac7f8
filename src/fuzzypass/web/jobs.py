"""The work behind the expensive routes, as plain functions ``job(system, *args) -> JSON body``.

A route runs a job in a thread when it is cheap and in a worker process
(:mod:`fuzzypass.web.workers`) when it is not; the answer is the same.

Example:
    >>> import fuzzypass
    >>> scene = fuzzypass.random_scenario(3)
    >>> body = plan_job(fuzzypass.load_system("paper"), scene, True, None, None, "paper")
    >>> body["best"]["receiver"] == fuzzypass.plan(scene).best.receiver
    True
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fuzzypass.fuzzy import explain, format_of, loads
from fuzzypass.fuzzy.system import SystemError_, compat_problem
from fuzzypass.fuzzy.type2 import Type2System
from fuzzypass.fuzzy.type2_fis import is_type2 as is_type2_text
from fuzzypass.fuzzy.type2_fis import loads as loads_type2
from fuzzypass.model import PASS_MODELS, PassModel, get_model
from fuzzypass.physics import PHYSICS, Physics
from fuzzypass.planner import evaluate_pass, grade_map, plan
from fuzzypass.util import FloatArray, finite_or_none
from fuzzypass.web.rivals import rival_choices
from fuzzypass.web.schemas import explanation_json, plan_json, type2_explanation_json
from fuzzypass.web.type2_view import AnySystem, explain_type2, upper_of
from fuzzypass.web.workers import Packed, no_gc, pack_system
from fuzzypass.world import Scenario

__all__ = ["explain_json", "grade_map_job", "model_ref", "parse_job", "pass_job", "physics_ref", "plan_job"]


def model_ref(model: PassModel) -> PassModel | str:
    """What to send a worker for ``model``: its name when it is registered, else the model itself.

    Example:
        >>> from fuzzypass.model import PAPER
        >>> model_ref(PAPER)
        'paper'
    """
    return model.name if PASS_MODELS.get(model.name) is model else model


def physics_ref(physics: Physics) -> Physics | str:
    """What to send a worker for ``physics``: its name when it has the default parameters, else itself.

    Example:
        >>> from fuzzypass.physics import PHYSICS, RealisticPhysics, RobotModel
        >>> physics_ref(PHYSICS["realistic"]), physics_ref(RealisticPhysics(robot=RobotModel(v_max=3.0))).name
        ('realistic', 'realistic')
    """
    return physics.name if PHYSICS.get(physics.name) == physics else physics


def plan_job(
    system: AnySystem,
    scene: Scenario,
    dynamic: bool,
    radii: int | None,
    angles: int | None,
    model: PassModel | str,
    physics: Physics | str | None = None,
    peers: bool = False,
    shots: bool = False,
    chips: bool = False,
) -> dict[str, Any]:
    """The body of ``POST /api/plan`` (without its ``system`` name).

    ``physics``, ``shots`` and ``chips`` as in :func:`plan`.

    With ``peers`` also ``"peers"``: the rival policies' choices
    (:func:`~fuzzypass.web.rivals.rival_choices`).
    """
    result = plan(
        scene,
        system,
        dynamic=dynamic,
        radii=radii,
        angles=angles,
        model=get_model(model),
        physics=physics,
        shots=shots,
        chips=chips,
    )
    body = plan_json(result)
    if peers:
        body["peers"] = rival_choices(scene, result, system, radii, angles)
    return body


def grade_map_job(
    system: AnySystem,
    scene: Scenario,
    nx: int,
    ny: int,
    model: PassModel | str,
    physics: Physics | str | None = None,
) -> dict[str, Any]:
    """The body of ``POST /api/grade_map``.

    Example:
        >>> import fuzzypass
        >>> b = grade_map_job(fuzzypass.load_system("paper"), fuzzypass.random_scenario(1), 3, 2, "paper")
        >>> len(b["x"]), len(b["grades"])
        (3, 2)
    """
    m = grade_map(scene, nx, ny, system, model=get_model(model), physics=physics)
    return {"x": m.x.round(6).tolist(), "y": m.y.round(6).tolist(), "grades": np.round(m.grades, 3).tolist()}


def pass_job(
    system: AnySystem,
    scene: Scenario,
    receiver: int,
    pass_point: tuple[float, float] | None,
    model: PassModel | str,
    physics: Physics | str | None = None,
) -> dict[str, Any]:
    """The body of ``POST /api/pass``: one pass and its rule viewer (the kick under realistic physics)."""
    e = evaluate_pass(scene, receiver, pass_point, system, model=get_model(model), physics=physics)
    x = np.array([e.clipped[k] for k in e.clipped])
    kick = (
        {
            "physics": e.physics,
            "kick_speed": finite_or_none(e.kick_speed),
            "ball_time": finite_or_none(e.ball_time),
            "receive_speed": finite_or_none(e.receive_speed),
        }
        if e.physics != "paper"
        else {}
    )
    return {
        "receiver": e.receiver,
        "pass_point": list(e.pass_point),
        "grade": e.grade,
        "inputs": {k: finite_or_none(v) for k, v in e.inputs.items()},
        "clipped": e.clipped,
        "move": e.move,
        "reachable": e.reachable,
        "refused": e.refused,
        "explain": explain_json(system, x),
        **kick,
    }


def explain_json(system: AnySystem, x: FloatArray) -> dict[str, Any]:
    """The Rule Viewer's JSON of one input row (n_inputs,): type-1's, or type-2's with its intervals.

    Example:
        >>> import fuzzypass
        >>> body = explain_json(fuzzypass.load_system("paper"), np.array([11.0, 3, 2, 3]))
        >>> round(body["outputs"][0], 4), "intervals" in body
        (14.6374, False)
    """
    if isinstance(system, Type2System):
        return type2_explanation_json(system, explain_type2(system, x))
    return explanation_json(system, explain(system, x))


def parse_job(
    system: AnySystem | None, text: str, name: str, model: PassModel | str
) -> tuple[Packed, list[str]]:
    """Parse an uploaded ``.fis`` or ``.fll`` and check it against the model: the system (packed), warnings.

    A ``.fis`` text of an interval type-2 system (MATLAB's ``Version=3.0`` form,
    :func:`~fuzzypass.fuzzy.type2_fis.is_type2`) is read as one.

    The system comes packed (:func:`~fuzzypass.web.workers.pack_system`): it may travel
    back from a worker process.

    Raises:
        FisFormatError: The text is malformed (naming the line).
        SystemError_: The system uses fuzzylite's own kinds or Tsukamoto inference, which the
            page's MATLAB mode does not evaluate.
        ModelError: The system does not fit the model.

    Example:
        >>> from fuzzypass.fuzzy import builtin_path
        >>> from fuzzypass.web.workers import unpack_system
        >>> from pathlib import Path
        >>> packed, warnings = parse_job(None, Path(builtin_path("paper")).read_text(), "p.fis", "paper")
        >>> unpack_system(packed).name, warnings
        ('pass', [])
    """
    del system
    m = get_model(model)
    type2 = format_of(name) == "fis" and is_type2_text(text)
    parsed: AnySystem
    with no_gc():  # in a thread of the server, full collections would stall its event loop
        parsed = loads_type2(text, source=name) if type2 else loads(text, source=name)
    problem = compat_problem(upper_of(parsed), "matlab")
    if problem is not None:  # fuzzylite's own kinds and Tsukamoto: the page plans in MATLAB's mode
        raise SystemError_(f"{name}: {problem}; the page plans with compat='matlab'")
    m.check(parsed)
    return pack_system(parsed), m.warnings(parsed)
