"""What the rival policies would pass to in the page's scene, beside fuzzypass's best pass.

``POST /api/plan`` with ``"peers": true`` adds ``"peers"``: for each rival policy of
:mod:`fuzzypass.peers` (``thunderbots``, ``tigers``) the receiver it chooses and its pass point,
``{"receiver": id, "pass_point": [x, y]}``. As in an evaluation, both choose among the **dynamic**
planner's valid candidates (on the field, in reach, allowed by the rules) of the same scene,
physics and candidate counts as the plan. A static plan has only the receivers' spots, so for
it the dynamic candidates are made again (their points and rules only: nothing is rated by the
fuzzy system), and the rivals choose the same passes whether the page's "dynamic analysis" is on
or off. A scene without any valid candidate gets no choice: ``{}``.

The rivals cost about one and a half plans of an 11 v 11 scene (TIGERs' interception rating of
every candidate is most of it), so the page asks for them only while its "rivals" box is on.

Example:
    >>> import fuzzypass
    >>> s = fuzzypass.random_scenario(3, "ssl-a")
    >>> choices = rival_choices(s, fuzzypass.plan(s), fuzzypass.load_system("paper"), None, None)
    >>> sorted(choices), choices["tigers"]["receiver"] in s.receivers[0].tolist()
    (['thunderbots', 'tigers'], True)
"""

from __future__ import annotations

from typing import Any

from fuzzypass.peers.choices import PEERS
from fuzzypass.plans import Plan
from fuzzypass.util import BoolArray, FloatArray
from fuzzypass.web.type2_view import AnySystem
from fuzzypass.world import Scenario, SceneBatch

__all__ = ["RIVALS", "rival_choices"]

#: The rival policies by the name the answer gives them, in the order the page lists them.
RIVALS = PEERS


def dynamic_candidates(
    scene: Scenario, p: Plan, system: AnySystem, radii: int | None, angles: int | None
) -> tuple[FloatArray, BoolArray]:
    """The dynamic planner's candidates of the scene ``(1, n, n_c, 2)`` and which are valid ``(1, n, n_c)``.

    The plan's own when it is dynamic; else made with the plan's model and physics (not rated).
    """
    if p.dynamic:
        return p.candidates[None], p.valid[None]
    batch = SceneBatch.one(scene)
    settings = p.model.settings(system, dynamic=True, radii=radii, angles=angles, physics=p.physics)
    cands = p.model.candidates(batch.possessor_xy, batch.receiver_xy(), batch.field, batch.speeds, settings)
    return cands.points, cands.valid


def rival_choices(
    scene: Scenario, p: Plan, system: AnySystem, radii: int | None, angles: int | None
) -> dict[str, dict[str, Any]]:
    """Each rival's choice in ``scene``: ``{name: {"receiver": id, "pass_point": [x, y]}}``.

    What :func:`fuzzypass.peers.choices.peer_choices` gives, on the plan's own candidates
    when it has them (one planner run, not two).

    Args:
        scene: The scene planned.
        p: Its plan (the candidates when dynamic; the model and the physics either way).
        system: The fuzzy system planned with (only checked by the settings of a static plan).
        radii: The plan's candidate rings (``None``: the model's).
        angles: The plan's candidates per ring (``None``: the model's).

    Returns:
        The choices in :data:`RIVALS` order; ``{}`` when no candidate of the scene is valid.
    """
    points, valid = dynamic_candidates(scene, p, system, radii, angles)
    if not valid.any():
        return {}
    batch = SceneBatch.one(scene)
    ids = p.receivers.tolist()
    out = {}
    for name, choose in RIVALS.items():
        r, point = choose(batch, points, valid)
        out[name] = {"receiver": ids[int(r[0])], "pass_point": [float(point[0, 0]), float(point[0, 1])]}
    return out
