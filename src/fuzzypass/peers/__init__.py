"""Rival pass policies: other teams' published pass ratings, re-implemented here.

- :mod:`~fuzzypass.peers.thunderbots`: UBC Thunderbots' product of sigmoids.
- :mod:`~fuzzypass.peers.tigers`: TIGERs Mannheim's interception along the ball path,
  passability, pressure and goal rating, chosen in phases.

Both are our re-implementations from the teams' published formulas and constants (each
module's docstring names the source files and says where we had to choose a reading);
no code of theirs is copied. Both rate the **same candidate points** fuzzypass's dynamic
planner rates (:attr:`fuzzypass.plans.Decision.candidates`, only where
:attr:`~fuzzypass.plans.Decision.valid`), so the policies compete on the choice of receiver
and point alone. Each chooses a kick speed from its own two-phase ball model for its own
ball times, but the judge (fuzzypass's simulator) kicks every policy's pass with the judging
physics' own kick rule, the same for all policies.

This package holds what both share: the open angle to the goal
(:func:`open_goal_angle`), the choice of the best valid candidate with its fallback
(:func:`best_valid`) and the blocks of scenes that bound the temporaries
(:func:`scene_blocks`). It imports neither peer (they import it).

Example:
    >>> import numpy as np
    >>> angle = open_goal_angle(np.array([[0.0, 0.0]]), np.empty((0, 2)), (6.0, 0.0), 1.8, 0.09)
    >>> round(float(np.degrees(angle[0])), 3)
    17.062
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.util import BoolArray, FloatArray, IndexArray
from fuzzypass.world import Field, SceneBatch

__all__ = ["BLOCK_VALUES", "best_valid", "choose_in_blocks", "open_goal_angle", "scene_blocks"]

#: A peer's scores of one block of scenes: ``(a, points, receivers, opponents, field, valid) -> (s, R, n_c)``.
BlockScore = Callable[[FloatArray, FloatArray, FloatArray, FloatArray, Field, BoolArray], FloatArray]

BLOCK_VALUES = 2_000_000
"""Values per scene block of the widest temporary (candidates x robots): about 16 MB each."""


def scene_blocks(n_scenes: int, per_scene: int, budget: int = BLOCK_VALUES) -> Iterator[slice]:
    """Consecutive slices of ``n_scenes`` scenes, each holding at most ``budget`` values (at least 1 scene).

    The peers rate every candidate of every scene of a block at once; the blocks only bound
    the memory of the (scenes, receivers, candidates, robots) temporaries.

    Example:
        >>> [(s.start, s.stop) for s in scene_blocks(5, 10, budget=20)]
        [(0, 2), (2, 4), (4, 5)]
    """
    step = max(1, budget // max(1, per_scene))
    for start in range(0, n_scenes, step):
        yield slice(start, min(n_scenes, start + step))


def choose_in_blocks(
    scenes: SceneBatch, candidates: FloatArray, valid: BoolArray, per_scene: int, score: BlockScore
) -> tuple[IndexArray, FloatArray]:
    """Each scene's valid candidate of the highest ``score``, the scenes rated in blocks of bounded memory.

    Invalid candidates are rated at the receiver's spot (any finite point) and never chosen
    (:func:`best_valid`); ``per_scene`` is the size of a scene's widest temporary.

    Args:
        scenes: The scenes.
        candidates: (S, R, n_c, 2) the candidate points.
        valid: (S, R, n_c) the ones allowed.
        per_scene: Values of one scene's widest temporary (for :func:`scene_blocks`).
        score: The peer's scores of one block (higher is better).

    Returns:
        (S,) receiver indices and (S, 2) pass points.
    """
    a, receivers, opponents = scenes.possessor_xy, scenes.receiver_xy(), scenes.opponent_xy
    points = np.where(valid[..., None], candidates, receivers[:, :, None, :])
    scores = np.empty(valid.shape)
    for block in scene_blocks(valid.shape[0], per_scene):  # blocks bound the memory; each is one batch
        scores[block] = score(
            a[block], points[block], receivers[block], opponents[block], scenes.field, valid[block]
        )
    return best_valid(scores, valid, candidates, receivers)


def open_goal_angle(
    points: ArrayLike, opponents: ArrayLike, goal: ArrayLike, goal_width: float, radius: float
) -> FloatArray:
    """The largest open window of the goal mouth seen from each point, radians.

    The mouth spans the angles between the rays to the posts ``goal +- (0, goal_width / 2)``.
    Each opponent (a disk of ``radius``) shadows the angles within ``asin(radius / distance)``
    of its direction (all of a half-plane when the point is inside its disk). The result is
    the widest angular interval of the mouth that no shadow covers: the best shot's window.
    Vectorised over points and opponents (a sort along the opponents' axis; no loop).

    Args:
        points: Points, shape ``(..., 2)``, on the field side of the goal line.
        opponents: Opponents, shape broadcastable to ``(..., m, 2)`` (NaN rows: absent).
        goal: The goal's centre, shape ``(2,)``.
        goal_width: The mouth's width, m.
        radius: The opponents' radius, m.

    Returns:
        Angles, shape ``(...,)``, in ``[0, pi]``.

    Example:
        >>> pts = np.array([[4.0, 0.0], [4.0, 0.0]])
        >>> opp = np.array([[[np.nan, np.nan]], [[5.0, 0.0]]])
        >>> np.degrees(open_goal_angle(pts, opp, (6.0, 0.0), 1.8, 0.09)).round(3).tolist()
        [48.455, 19.064]
    """
    p = np.asarray(points, dtype=float)
    o = np.asarray(opponents, dtype=float)
    g = np.asarray(goal, dtype=float)
    half = 0.5 * float(goal_width)
    gx, cx, cy = g[0] - p[..., 0], p[..., 0], p[..., 1]
    lo = np.arctan2(g[1] - half - cy, gx)
    hi = np.arctan2(g[1] + half - cy, gx)
    dx, dy = o[..., 0] - cx[..., None], o[..., 1] - cy[..., None]
    dist = np.hypot(dx, dy)
    with np.errstate(divide="ignore", invalid="ignore"):
        spread = np.arcsin(np.minimum(1.0, radius / dist))
    present = ~np.isnan(dist)
    centre = np.arctan2(dy, dx)
    lo_, hi_ = lo[..., None], hi[..., None]
    start = np.where(present, np.clip(centre - spread, lo_, hi_), hi_)
    end = np.where(present, np.clip(centre + spread, lo_, hi_), hi_)
    order = np.argsort(start, axis=-1)
    start = np.take_along_axis(start, order, axis=-1)
    end = np.maximum.accumulate(np.take_along_axis(end, order, axis=-1), axis=-1)
    covered_to = np.concatenate([np.broadcast_to(lo_, (*start.shape[:-1], 1)), end], axis=-1)  # (..., m + 1)
    gaps = np.concatenate([start - covered_to[..., :-1], hi_ - covered_to[..., -1:]], axis=-1)
    result: FloatArray = np.maximum(gaps.max(axis=-1), 0.0)
    return result


def best_valid(
    score: FloatArray, valid: BoolArray, candidates: FloatArray, receiver_xy: FloatArray
) -> tuple[IndexArray, FloatArray]:
    """Each scene's valid candidate of the highest score (ties: the first), never an invalid one.

    A scene without any valid candidate falls back to receiver 0 at its spot.

    Args:
        score: (S, R, n_c) scores (any value where not valid).
        valid: (S, R, n_c) the candidates allowed.
        candidates: (S, R, n_c, 2) the candidate points.
        receiver_xy: (S, R, 2) the receivers.

    Returns:
        (S,) receiver indices and (S, 2) pass points.

    Example:
        >>> c = np.arange(8.0).reshape(1, 2, 2, 2)
        >>> r, p = best_valid(np.array([[[3.0, 1.0], [2.0, 0.0]]]), np.array([[[False, True], [True, True]]]),
        ...                   c, c[:, :, 0])
        >>> r.tolist(), p.tolist()
        ([1], [[4.0, 5.0]])
    """
    n_s, _, n_c = score.shape
    low = -np.finfo(np.float64).max  # every valid score above every invalid one, NaN and -inf too
    rated = np.nan_to_num(score, nan=low, neginf=low)
    flat = np.where(valid, rated, -np.inf).reshape(n_s, -1)
    pick = np.argmax(flat, axis=1)
    none: BoolArray = np.logical_not(valid.reshape(n_s, -1).any(axis=1))
    r, j = np.divmod(np.where(none, 0, pick), n_c)
    rows = np.arange(n_s)
    points = np.where(none[:, None], receiver_xy[rows, 0], candidates[rows, r, j])
    return r.astype(np.intp), points
