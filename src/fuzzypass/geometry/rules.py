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
    "segments_blocked",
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

    Exact: the squared distance from a point moving along the segment to a rectangle is convex
    and piecewise quadratic in the segment's parameter, so it is least at an end, where the point
    crosses one of the rectangle's four side lines, or where it passes nearest a corner; the
    distance is the least over those ten points, for each area.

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
    a_ = np.broadcast_to(a_, (*shape, 2)).reshape(-1, 2)
    b_ = np.broadcast_to(b_, (*shape, 2)).reshape(-1, 2)
    k = a_.shape[0]
    flip = np.array([-1.0, 1.0])
    both = _box_gap2(
        np.concatenate([a_, a_ * flip]), np.concatenate([b_, b_ * flip]), half_length, area_width, area_depth
    )
    return np.asarray(np.sqrt(np.minimum(both[:k], both[k:])).reshape(shape), dtype=float)


def segment_near_defense_area(
    a: ArrayLike, b: ArrayLike, half_length: float, area_width: float, area_depth: float, margin: float
) -> BoolArray:
    """Whether each segment ``a -> b`` comes within ``margin`` of a defense area (exact).

    What ``segment_defense_gap(...) <= margin`` says, faster: only the segments whose bounding
    box meets an area grown by ``margin`` (on a field, the few that end near a goal) are
    measured exactly, each against the area or areas its box meets.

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
    a_ = np.broadcast_to(a_, (*shape, 2)).reshape(-1, 2)
    b_ = np.broadcast_to(b_, (*shape, 2)).reshape(-1, 2)
    x_lo, x_hi = np.minimum(a_[:, 0], b_[:, 0]), np.maximum(a_[:, 0], b_[:, 0])
    y_lo, y_hi = np.minimum(a_[:, 1], b_[:, 1]), np.maximum(a_[:, 1], b_[:, 1])
    inner, outer, hy = half_length - area_depth - margin, half_length + margin, 0.5 * area_width + margin
    band = (y_lo <= hy) & (y_hi >= -hy)
    ours = np.flatnonzero(band & (x_hi >= inner) & (x_lo <= outer))  # near the area at +x
    theirs = np.flatnonzero(band & (x_lo <= -inner) & (x_hi >= -outer))  # near the one at -x
    if ours.size + theirs.size:
        flip = np.array([-1.0, 1.0])
        gap2 = _box_gap2(
            np.concatenate([a_[ours], a_[theirs] * flip]),
            np.concatenate([b_[ours], b_[theirs] * flip]),
            half_length,
            area_width,
            area_depth,
        )
        near = gap2 <= margin * margin
        flat = out.reshape(-1)
        flat[ours] = near[: ours.size]
        flat[theirs] |= near[ours.size :]
    return out


def _box_gap2(
    a: FloatArray, b: FloatArray, half_length: float, area_width: float, area_depth: float
) -> FloatArray:
    """Squared distance from segments ``a -> b`` (k, 2) to the defense area at ``+x`` (k,).

    The least of the squared distance at the ten points of :func:`segment_defense_gap`'s
    docstring (parameters outside ``[0, 1]``, or undefined for a segment parallel to a side or of
    length zero, are clipped onto the segment: any point of it is a fair candidate).
    """
    x0, x1, hy = half_length - area_depth, half_length, 0.5 * area_width
    d = b - a
    ax, ay, dx, dy = a[:, 0:1], a[:, 1:2], d[:, 0:1], d[:, 1:2]
    corner_x = np.array([x0, x0, x1, x1])
    corner_y = np.array([-hy, hy, -hy, hy])
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t = np.concatenate(
            [
                np.zeros_like(ax),
                np.ones_like(ax),
                (np.array([x0, x1]) - ax) / dx,
                (np.array([-hy, hy]) - ay) / dy,
                ((corner_x - ax) * dx + (corner_y - ay) * dy) / (dx * dx + dy * dy),
            ],
            axis=1,
        )
    t = np.fmax(np.fmin(t, 1.0), 0.0)  # NaN (0 / 0) becomes an end
    x, y = ax + t * dx, ay + t * dy
    ex = np.maximum(np.maximum(x0 - x, x - x1), 0.0)
    ey = np.maximum(np.abs(y) - hy, 0.0)
    gap2: FloatArray = (ex * ex + ey * ey).min(axis=1)
    return gap2


def segments_blocked(
    a: ArrayLike, points: ArrayLike, robots: ArrayLike, reach: float, skip_own: bool = True
) -> BoolArray:
    """Whether a robot other than each receiver stands within ``reach`` of each pass line.

    The pass lines run from the passer ``a`` to every candidate point of every receiver; every
    robot of ``robots`` may stand in the way, except (with ``skip_own``) receiver ``i`` of its own
    passes. The squared distance to the line is found from dot products with the robots' offsets
    from the passer, shared by all of a receiver's candidates (what :func:`segment_gap` gives, in
    fewer steps).

    Args:
        a: Passers, shape ``(S, 2)``.
        points: Candidate points, shape ``(S, n, n_c, 2)``.
        robots: Robots, shape ``(S, n, 2)`` (NaN rows: absent, never in the way); with
            ``skip_own``, robot ``i`` is receiver ``i``.
        reach: The distance that counts as in the way (robot radius plus ball radius, say).
        skip_own: Leave robot ``i`` out of receiver ``i``'s lines.

    Returns:
        Booleans, shape ``(S, n, n_c)``.

    Example:
        >>> a = np.zeros((1, 2))
        >>> robots = np.array([[[3.0, 0.0], [1.5, 0.05]]])
        >>> pts = np.array([[[[3.0, 0.0], [5.0, 1.0]], [[1.5, 0.05], [0.0, 2.0]]]])
        >>> segments_blocked(a, pts, robots, 0.1).tolist()
        [[[True, False], [False, False]]]
    """
    a_ = np.asarray(a, dtype=float)
    d = np.asarray(points, dtype=float) - a_[:, None, None, :]  # (S, n, n_c, 2)
    w = np.asarray(robots, dtype=float) - a_[:, None, :]  # (S, m, 2)
    wx, wy = w[:, None, None, :, 0], w[:, None, None, :, 1]  # (S, 1, 1, m)
    dx, dy = d[..., 0:1], d[..., 1:2]  # (S, n, n_c, 1)
    dot = dx * wx + dy * wy  # (S, n, n_c, m)
    dd = dx * dx + dy * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dd > 0, np.clip(dot / dd, 0.0, 1.0), 0.0)
    gap2 = (wx * wx + wy * wy) - t * (2.0 * dot - t * dd)
    hit = gap2 <= reach * reach
    if skip_own:
        n = d.shape[1]
        hit &= ~np.eye(n, w.shape[1], dtype=bool)[None, :, None, :]
    result: BoolArray = hit.any(axis=-1)
    return result
