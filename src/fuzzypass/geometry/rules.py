"""The rules of the game as geometry: the defense areas, and robots in a flat pass's way.

Each half of the field has a defense area at its goal, a rectangle ``area_width`` wide
(along ``y``, centred on the goal) and ``area_depth`` deep (from the goal line into the
field). Only the goalkeeper may be in either one, and a robot counts as in it as soon as
any part of it is, so a field player's centre must keep a robot radius from both:
:func:`in_defense_area` with ``margin`` the robot radius. A flat ball stops at any robot it
meets, teammate or opponent: :func:`segment_gap` is how close each robot stands to each
pass line.

The distances are exact (the rectangles' corners are rounded by the margin, as a round
robot's body is). Everything is over arrays; a field without defense areas has
``area_width`` or ``area_depth`` 0, and then every distance to an area is ``inf``.

Example:
    >>> import numpy as np
    >>> pts = np.array([[5.5, 0.0], [3.9, 0.0], [-6.0, 1.9], [0.0, 0.0]])
    >>> defense_area_gap(pts, 6.0, 3.6, 1.8).round(3).tolist()
    [0.0, 0.3, 0.1, 4.2]
    >>> in_defense_area(pts, 6.0, 3.6, 1.8, margin=0.09).tolist()
    [True, False, False, False]
    >>> segment_defense_gap([0.0, 0.0], [5.0, 3.0], 6.0, 3.6, 1.8).round(3).tolist()
    0.617
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.util import BoolArray, FloatArray

__all__ = [
    "defense_area_gap",
    "in_defense_area",
    "segment_defense_gap",
    "segment_gap",
    "segment_near_defense_area",
]


def defense_area_gap(
    points: ArrayLike, half_length: float, area_width: float, area_depth: float
) -> FloatArray:
    """Distance from points to the nearer of the two defense areas (0 inside or on the line).

    Args:
        points: Points, shape ``(..., 2)``.
        half_length: Half the field's length: the goal lines are at ``x = +-half_length``.
        area_width: The areas' extent along ``y`` (centred on ``y = 0``); 0: no areas.
        area_depth: Their extent along ``x`` from each goal line into the field; 0: no areas.

    Returns:
        Distances, shape ``(...,)`` (``inf`` without areas; NaN points give NaN).

    Example:
        >>> defense_area_gap([[4.0, 2.0], [-5.0, 0.0], [-7.0, 0.0]], 6.0, 3.6, 1.8).round(4).tolist()
        [0.2828, 0.0, 1.0]
    """
    p = np.asarray(points, dtype=float)
    if not (area_width > 0 and area_depth > 0):
        return np.where(np.isnan(p[..., 0] + p[..., 1]), np.nan, np.inf)
    ax, ay = np.abs(p[..., 0]), np.abs(p[..., 1])
    inner = half_length - area_depth
    dx = np.maximum(inner - ax, 0.0)  # beyond the goal line the area's outer side is the line itself
    dx = np.maximum(dx, ax - half_length)
    dy = np.maximum(ay - 0.5 * area_width, 0.0)
    return np.asarray(np.hypot(dx, dy), dtype=float)


def in_defense_area(
    points: ArrayLike, half_length: float, area_width: float, area_depth: float, margin: float = 0.0
) -> BoolArray:
    """Whether points are within ``margin`` of either defense area (a round robot touching it).

    Args:
        points: Points, shape ``(..., 2)``.
        half_length: Half the field's length.
        area_width: The areas' width (0: no areas).
        area_depth: Their depth (0: no areas).
        margin: The distance that counts as in (a robot's radius for its centre).

    Returns:
        Booleans, shape ``(...,)`` (NaN points are not in).

    Example:
        >>> in_defense_area([[4.11, 0.0], [4.05, 0.0]], 6.0, 3.6, 1.8, margin=0.09).tolist()
        [True, False]
    """
    gap = defense_area_gap(points, half_length, area_width, area_depth)
    result: BoolArray = gap <= margin
    return result


def segment_gap(a: ArrayLike, b: ArrayLike, points: ArrayLike) -> FloatArray:
    """Distance from each of ``m`` points to each segment ``a -> b``.

    Args:
        a: Segment starts, shape ``(..., 2)``.
        b: Segment ends, shape ``(..., 2)``.
        points: Points, shape ``(..., m, 2)`` (NaN rows: absent, at distance NaN).

    Returns:
        Distances, shape ``(..., m)``.

    Example:
        >>> segment_gap([0.0, 0.0], [4.0, 0.0], [[2.0, 0.1], [5.0, 0.0], [-1.0, 1.0]]).round(4).tolist()
        [0.1, 1.0, 1.4142]
    """
    a_ = np.asarray(a, dtype=float)[..., None, :]
    d = np.asarray(b, dtype=float)[..., None, :] - a_
    w = np.asarray(points, dtype=float) - a_
    dd = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        t = np.clip((w[..., 0] * d[..., 0] + w[..., 1] * d[..., 1]) / dd, 0.0, 1.0)
    t = np.where(dd > 0, t, 0.0)
    return np.asarray(np.hypot(w[..., 0] - t * d[..., 0], w[..., 1] - t * d[..., 1]), dtype=float)


def segment_defense_gap(
    a: ArrayLike, b: ArrayLike, half_length: float, area_width: float, area_depth: float
) -> FloatArray:
    """Distance from each segment ``a -> b`` to the nearer defense area (0 where it enters one).

    Exact: a segment that misses a rectangle is nearest it at one of its own ends or at one
    of the rectangle's corners.

    Args:
        a: Segment starts, shape ``(..., 2)``.
        b: Segment ends, shape ``(..., 2)``.
        half_length: Half the field's length.
        area_width: The areas' width (0: no areas).
        area_depth: Their depth (0: no areas).

    Returns:
        Distances, shape ``(...,)`` (``inf`` without areas).

    Example:
        >>> a, b = [[0.0, 0.0], [4.0, -3.0]], [[0.0, 3.0], [4.0, 3.0]]
        >>> segment_defense_gap(a, b, 6.0, 3.6, 1.8).round(3).tolist()
        [4.2, 0.2]
    """
    a_ = np.asarray(a, dtype=float)
    b_ = np.asarray(b, dtype=float)
    shape = np.broadcast_shapes(a_.shape, b_.shape)[:-1]
    if not (area_width > 0 and area_depth > 0):
        return np.full(shape, np.inf)
    a_, b_ = np.broadcast_to(a_, (*shape, 2)), np.broadcast_to(b_, (*shape, 2))
    ends = np.minimum(
        defense_area_gap(a_, half_length, area_width, area_depth),
        defense_area_gap(b_, half_length, area_width, area_depth),
    )
    x0, x1, hy = half_length - area_depth, half_length, 0.5 * area_width
    corners = np.array([[x0, -hy], [x0, hy], [x1, -hy], [x1, hy]])
    corners = np.concatenate([corners, corners * [-1.0, 1.0]])  # both areas: (8, 2)
    to_corners = segment_gap(a_, b_, np.broadcast_to(corners, (*shape, 8, 2))).min(axis=-1)
    crosses = _crosses_box(a_, b_, x0, x1, hy) | _crosses_box(a_ * [-1.0, 1.0], b_ * [-1.0, 1.0], x0, x1, hy)
    return np.asarray(np.where(crosses, 0.0, np.minimum(ends, to_corners)), dtype=float)


def segment_near_defense_area(
    a: ArrayLike, b: ArrayLike, half_length: float, area_width: float, area_depth: float, margin: float
) -> BoolArray:
    """Whether each segment ``a -> b`` comes within ``margin`` of a defense area (exact).

    What ``segment_defense_gap(...) <= margin`` says, faster: only the segments whose bounding
    box meets an area grown by ``margin`` (on a field, the few that end near a goal) are
    measured exactly.

    Args:
        a: Segment starts, shape ``(..., 2)``.
        b: Segment ends, shape ``(..., 2)``.
        half_length: Half the field's length.
        area_width: The areas' width (0: no areas).
        area_depth: Their depth (0: no areas).
        margin: The distance that counts as near (a robot's radius, say).

    Returns:
        Booleans, shape ``(...,)``.

    Example:
        >>> a, b = [[0.0, 0.0], [4.0, -3.0], [3.9, 0.0]], [[0.0, 3.0], [4.0, 3.0], [3.9, 0.5]]
        >>> segment_near_defense_area(a, b, 6.0, 3.6, 1.8, 0.25).tolist()
        [False, True, False]
    """
    a_ = np.asarray(a, dtype=float)
    b_ = np.asarray(b, dtype=float)
    shape = np.broadcast_shapes(a_.shape, b_.shape)[:-1]
    out = np.zeros(shape, dtype=bool)
    if not (area_width > 0 and area_depth > 0):
        return out
    a_, b_ = np.broadcast_to(a_, (*shape, 2)), np.broadcast_to(b_, (*shape, 2))
    x_lo, x_hi = np.minimum(a_[..., 0], b_[..., 0]), np.maximum(a_[..., 0], b_[..., 0])
    y_lo, y_hi = np.minimum(a_[..., 1], b_[..., 1]), np.maximum(a_[..., 1], b_[..., 1])
    inner, outer, hy = half_length - area_depth - margin, half_length + margin, 0.5 * area_width + margin
    boxes = (
        (y_lo <= hy)
        & (y_hi >= -hy)
        & (((x_hi >= inner) & (x_lo <= outer)) | ((x_lo <= -inner) & (x_hi >= -outer)))
    )
    at = np.flatnonzero(boxes)
    if at.size:
        gap = segment_defense_gap(
            a_.reshape(-1, 2)[at], b_.reshape(-1, 2)[at], half_length, area_width, area_depth
        )
        out.reshape(-1)[at] = gap <= margin
    return out


def _crosses_box(a: FloatArray, b: FloatArray, x0: float, x1: float, hy: float) -> BoolArray:
    """Whether segments ``a -> b`` (..., 2) meet the box ``[x0, x1] x [-hy, hy]`` (slab clipping)."""
    d = b - a
    lo = np.zeros(a.shape[:-1])
    hi = np.ones(a.shape[:-1])
    for axis, (low, high) in enumerate(((x0, x1), (-hy, hy))):  # two axes, not a loop over data
        p, q = d[..., axis], a[..., axis]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t1, t2 = (low - q) / p, (high - q) / p
        flat = p == 0
        inside = (q >= low) & (q <= high)
        t_in = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2))
        t_out = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2))
        lo, hi = np.maximum(lo, t_in), np.minimum(hi, t_out)
    result: BoolArray = lo <= hi
    return result
