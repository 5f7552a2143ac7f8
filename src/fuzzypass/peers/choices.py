"""What the rival policies would choose in one scene: their receiver and pass point, by name.

Both peers rate the dynamic planner's candidates (its reach regions under the physics
given, the game's rules applied), as they do in ``evaluate``. This is what ``replay
--summary`` shows beside fuzzypass's best pass at the same moments.

Example:
    >>> import fuzzypass
    >>> s = fuzzypass.random_scenario(4, "ssl-b")
    >>> c = peer_choices(s)
    >>> sorted(c), c["tigers"]["receiver"] in s.team_ids.tolist()
    (['thunderbots', 'tigers'], True)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from fuzzypass.fuzzy import PassSystem
from fuzzypass.model import PassModel
from fuzzypass.peers import thunderbots, tigers
from fuzzypass.physics import Physics
from fuzzypass.planner import decide
from fuzzypass.util import BoolArray, FloatArray, IndexArray
from fuzzypass.world import Scenario, SceneBatch

__all__ = ["PEERS", "peer_choices"]

#: The rival policies by name: ``choose(scenes, candidates, valid) -> (receiver index, pass point)``.
PEERS: dict[str, Callable[[SceneBatch, FloatArray, BoolArray], tuple[IndexArray, FloatArray]]] = {
    "thunderbots": thunderbots.choose,
    "tigers": tigers.choose,
}


def peer_choices(
    scene: Scenario,
    system: PassSystem | None = None,
    *,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
) -> dict[str, dict[str, Any]]:
    """Each peer's choice in ``scene``: ``{name: {"receiver": id, "pass_point": [x, y]}}``.

    Args:
        scene: The scene.
        system: The fuzzy system whose planner gives the candidates (the model's when ``None``;
            the candidates do not depend on it, only on the analysis).
        model: The pass model.
        physics: The physics of the candidates (``None``: the scene's own, else the paper's).

    Returns:
        The choices, by peer name.
    """
    batch = SceneBatch.one(scene)
    d = decide(batch, system, model=model, physics=physics)
    out: dict[str, dict[str, Any]] = {}
    for name, choose in PEERS.items():  # two peers, not a loop over data
        r, point = choose(batch, d.candidates, d.valid)
        out[name] = {
            "receiver": int(d.receivers[0, int(r[0])]),
            "pass_point": [float(v) for v in np.asarray(point[0])],
        }
    return out
