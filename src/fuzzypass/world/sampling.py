"""Random scenes (the paper's "Random positioning"): one sampler for one scene or many.

Both teams stand at uniformly random spots: inside the field with a robot
radius to spare, every pair at least two robot radii apart. Whole layouts are
drawn in batches and those with an overlapping pair rejected (vectorised over
the batch and the pairs), so every scene is exactly uniform over the valid
layouts. :func:`random_scenario` is :func:`random_scenes` with one scene: the
same seed gives the same first scene.

Example:
    >>> b = random_scenes(3, 4, "ssl-b")
    >>> random_scenario(3, "ssl-b") == b.scenario(0)
    True
"""

from __future__ import annotations

import math

import numpy as np

from fuzzypass.util import BoolArray, FloatArray, generator
from fuzzypass.validation import ScenarioError
from fuzzypass.world.fields import (
    CUSTOM_MAX_PLAYERS,
    DEFAULT_PRESET,
    FIELD_PRESETS,
    MIN_PLAYERS,
    ROBOT_RADIUS,
    Field,
    Speeds,
    get_preset,
)
from fuzzypass.world.scenario import Scenario, SceneBatch

__all__ = ["random_layouts", "random_scenario", "random_scenes"]

_MIN_DRAW = 16
_MAX_BATCHES = 10_000
#: Densest packing of equal disks in the plane (hexagonal): pi / (2 sqrt 3).
_PACKING = 0.9069


def _overlap_free(scenes: FloatArray, radius: float) -> BoolArray:
    """(B,) whether every pair of the (B, count, 2) layouts is at least ``2 radius`` apart."""
    i, j = np.triu_indices(scenes.shape[1], 1)
    gap = scenes[:, i] - scenes[:, j]
    ok: BoolArray = (np.einsum("bpk,bpk->bp", gap, gap) >= (2.0 * radius) ** 2).all(axis=1)
    return ok


def random_layouts(
    rng: np.random.Generator, fld: Field, scenes: int, robots: int, radius: float = ROBOT_RADIUS
) -> FloatArray:
    """``scenes`` layouts of ``robots`` points, ``radius`` from the lines and ``2 radius`` apart.

    Draws whole layouts in batches (at least 16, then about 1.3 times the
    number still missing) and keeps those without an overlapping pair, in
    the order drawn.

    Args:
        rng: The randomness.
        fld: The field.
        scenes: How many layouts (>= 0).
        robots: Points per layout.
        radius: Robot radius.

    Returns:
        (scenes, robots, 2) positions.

    Raises:
        ScenarioError: If the robots cannot fit (a field smaller than a robot,
            more robot area than the densest packing allows, or no valid layout
            found in 10,000 batches).

    Example:
        >>> xy = random_layouts(np.random.default_rng(0), Field(9, 6, 1), 3, 12)
        >>> xy.shape, bool((np.abs(xy[..., 0]) <= 4.5 - ROBOT_RADIUS).all())
        ((3, 12, 2), True)
    """
    if scenes < 0:
        raise ValueError(f"count must be >= 0, got {scenes}")
    hx, hy = fld.half_length - radius, fld.half_width - radius
    if hx < 0.0 or hy < 0.0:
        raise ScenarioError("field", f"{fld} is too small for robots of radius {radius}")
    if robots * math.pi * radius**2 > _PACKING * fld.length * fld.width:
        raise ScenarioError("players", f"{robots} robots cannot fit on {fld} without overlaps")
    high = np.array([hx, hy])
    kept: list[FloatArray] = []
    have = 0
    for _ in range(_MAX_BATCHES):
        if have >= scenes:
            break
        want = max(_MIN_DRAW, int((scenes - have) * 1.3))
        drawn = rng.uniform(-high, high, size=(want, robots, 2))
        ok = _overlap_free(drawn, radius)
        kept.append(drawn[ok])
        have += int(ok.sum())
    else:
        raise ScenarioError(
            "players", f"could not place {robots} robots on {fld} without overlaps; use fewer"
        )
    xy: FloatArray = np.concatenate(kept)[:scenes] if kept else np.zeros((0, robots, 2))
    return xy


def random_scenes(
    seed_or_rng: int | np.random.Generator,
    count: int,
    preset: str | Field = DEFAULT_PRESET,
    players: int | None = None,
    *,
    speeds: Speeds | None = None,
) -> SceneBatch:
    """``count`` random scenes drawn together, as a :class:`SceneBatch`.

    Each side gets ``players`` robots with ids ``1..players``; each scene's
    possessor is drawn uniformly from our team.

    Args:
        seed_or_rng: An int seed or a :class:`numpy.random.Generator`. The same
            seed gives the same scenes.
        count: Number of scenes (>= 0).
        preset: A preset name, or a custom :class:`Field` (default 5, at most
            :data:`CUSTOM_MAX_PLAYERS` players per side).
        players: Robots per side, from :data:`MIN_PLAYERS` to the preset's
            maximum; the preset's default when ``None``.
        speeds: Ball and robot speeds (default :class:`Speeds`).

    Returns:
        The scenes.

    Raises:
        ScenarioError: For an unknown preset, a bad ``players``, or a field too
            small to hold the robots.

    Example:
        >>> b = random_scenes(1, 100, "ssl-a")
        >>> b.team_xy.shape, b.opponent_xy.shape, len(b)
        ((100, 11, 2), (100, 11, 2), 100)
        >>> bool((random_scenes(1, 100, "ssl-a").team_xy == b.team_xy).all())
        True
    """
    rng = generator(seed_or_rng)
    name: str | None
    if isinstance(preset, Field):
        name, fld = None, preset
        default, limit = FIELD_PRESETS[DEFAULT_PRESET].default_players, CUSTOM_MAX_PLAYERS
    else:
        p = get_preset(preset, "preset")
        name, fld, default, limit = p.name, p.field, p.default_players, p.max_players
    n = default if players is None else players
    if isinstance(n, bool) or not isinstance(n, int | np.integer):
        raise ScenarioError("players", f"expected an integer, got {n!r}")
    if not MIN_PLAYERS <= n <= limit:
        raise ScenarioError("players", f"{n} is not in [{MIN_PLAYERS}, {limit}] for this field")
    n = int(n)
    xy = random_layouts(rng, fld, count, 2 * n)
    ids = np.broadcast_to(np.arange(1, n + 1, dtype=np.int64), (count, n))
    return SceneBatch(
        field=fld,
        speeds=Speeds() if speeds is None else speeds,
        preset=name,
        team_ids=ids,
        team_xy=xy[:, :n].copy(),
        opponent_ids=ids,
        opponent_xy=xy[:, n:].copy(),
        possessor=rng.integers(0, n, size=count) + 1,
    )


def random_scenario(
    seed_or_rng: int | np.random.Generator,
    preset: str | Field = DEFAULT_PRESET,
    players: int | None = None,
    *,
    speeds: Speeds | None = None,
) -> Scenario:
    """One random scene: :func:`random_scenes` with ``count=1``, as a :class:`Scenario`.

    Example:
        >>> s = random_scenario(7)
        >>> s.team_ids, s.opponent_ids.shape, s.possessor in s.team_ids
        (array([1, 2, 3, 4, 5]), (5,), True)
        >>> random_scenario(7) == s, random_scenario(8) == s
        (True, False)
    """
    if not isinstance(seed_or_rng, np.random.Generator | int | np.integer) or isinstance(seed_or_rng, bool):
        raise TypeError(f"seed_or_rng must be an int or a numpy Generator, got {seed_or_rng!r}")
    return random_scenes(seed_or_rng, 1, preset, players, speeds=speeds).scenario(0)
