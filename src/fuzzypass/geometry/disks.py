"""The paper's reach region and the candidate pass points in it: Apollonius disks, rings, field tests.

Under the paper's physics (a ball ``k`` times faster than the robots, both at
full speed at once) the points a receiver ``B`` reaches no later than the ball
from ``A`` form a disk (:func:`apollonius_disk`); the dynamic analysis rates
``B``, the disk's centre and rings of points inside it
(:func:`candidate_points`), and keeps those on the field (:func:`inside_field`).
:mod:`fuzzypass.timing` finds the region of the realistic physics along the same
rays (:func:`ring_offsets`).

Example:
    >>> centre, radius = apollonius_disk([0, 0], [8, 0], k=3)
    >>> centre.tolist(), float(radius), candidate_points([0, 0], [8, 0], 3, 4, 16).shape
    ([9.0, 0.0], 3.0, (66, 2))
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.geometry.batch import as_points
from fuzzypass.util import BoolArray, FloatArray

__all__ = [
    "apollonius_disk",
    "candidate_points",
    "check_apollonius_k",
    "disk_candidates",
    "inside_by_axis",
    "inside_field",
    "ring_offsets",
]


def check_apollonius_k(k: float) -> float:
    """``k`` as a float if the receiver can beat the ball (a finite ``k > 1``), else a ``ValueError``.

    Example:
        >>> check_apollonius_k(3)
        3.0
    """
    kf = float(k)
    if not (math.isfinite(kf) and kf > 1.0):
        raise ValueError(
            f"k = ball speed / robot speed must be a finite number > 1, got {k!r} "
            "(the receiver could never beat the ball)"
        )
    return kf


def apollonius_disk(a: ArrayLike, b: ArrayLike, k: float) -> tuple[FloatArray, FloatArray]:
    """The points a receiver at ``B`` reaches no later than a ball from ``A``.

    With the ball ``k`` times faster than the robot, these are the ``C`` with
    ``|AC| >= k |BC|``: a disk with centre ``Q = B + (B - A) / (k^2 - 1)`` and
    radius ``rho = k |AB| / (k^2 - 1)`` (paper 3.5; for ``k = 3``, ``Q`` is
    ``|AB| / 8`` beyond ``B`` and ``rho = 3 |AB| / 8``).

    Args:
        a: Passer, shape ``(2,)``, or passers ``(..., 2)`` broadcasting against ``b``.
        b: Receivers, shape ``(..., 2)``.
        k: Ball speed over robot speed, ``> 1``.

    Returns:
        ``(centre, radius)`` of shapes ``(..., 2)`` and ``(...,)``.

    Raises:
        ValueError: If ``k <= 1`` (the receiver could never beat the ball).

    Example:
        >>> apollonius_disk([0, 0], [[8, 0], [0, -4]], k=3)
        (array([[ 9. ,  0. ],
               [ 0. , -4.5]]), array([3. , 1.5]))
    """
    kf = check_apollonius_k(k)
    a_ = as_points(a, "a")  # (2,) or one passer per receiver, broadcasting against b
    b_ = as_points(b, "b")
    ab = b_ - a_
    inv = 1.0 / (kf * kf - 1.0)
    centre: FloatArray = b_ + ab * inv
    radius: FloatArray = np.hypot(ab[..., 0], ab[..., 1]) * (kf * inv)
    return centre, radius


@lru_cache(maxsize=16)
def ring_offsets(radii: int, angles: int) -> FloatArray:
    """Unit-disk offsets ``(r / n_r)(cos a, sin a)``, radius-major, shape ``(n_r * n_a, 2)`` (read-only).

    ``ring_offsets(1, n)`` is the ``n`` unit vectors at angles ``2 pi j / n``.

    Example:
        >>> ring_offsets(1, 4).round(12) + 0.0
        array([[ 1.,  0.],
               [ 0.,  1.],
               [-1.,  0.],
               [ 0., -1.]])
    """
    r = np.arange(1, radii + 1, dtype=np.float64) / radii if radii else np.empty(0)
    theta = 2.0 * np.pi * np.arange(angles, dtype=np.float64) / max(angles, 1)
    unit = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    offsets: FloatArray = (r[:, None, None] * unit[None, :, :]).reshape(radii * angles, 2)
    offsets.flags.writeable = False
    return offsets


def candidate_points(a: ArrayLike, b: ArrayLike, k: float, radii: int, angles: int) -> FloatArray:
    """Candidate pass points of the dynamic analysis, all inside the Apollonius disk.

    For each receiver: ``B`` itself, the disk centre ``Q``, then
    ``Q + r (cos a, sin a)`` for ``r = rho / n_r, 2 rho / n_r, ..., rho``
    (outer loop) and ``a = 0, 2 pi / n_a, ...`` (inner loop): ``2 + n_r n_a``
    points (66 with the paper model's 4 x 16). Points outside the field are kept; drop them
    with :func:`inside_field`.

    Args:
        a: Passer, shape ``(2,)``, or passers ``(..., 2)`` broadcasting against ``b``.
        b: Receivers, shape ``(..., 2)``.
        k: Ball speed over robot speed, ``> 1``.
        radii: Number of rings ``n_r >= 0``.
        angles: Number of angles per ring ``n_a >= 0``.

    Returns:
        Candidates, shape ``(..., 2 + radii * angles, 2)``.

    Raises:
        ValueError: If ``k <= 1`` or a count is negative.

    Example:
        >>> candidate_points([0, 0], [8, 0], k=3, radii=1, angles=4).round(12) + 0.0
        array([[ 8.,  0.],
               [ 9.,  0.],
               [12.,  0.],
               [ 9.,  3.],
               [ 6.,  0.],
               [ 9., -3.]])
        >>> candidate_points([0, 0], np.zeros((10, 2)) + 1, k=3, radii=4, angles=16).shape
        (10, 66, 2)
    """
    if isinstance(radii, bool) or isinstance(angles, bool) or radii < 0 or angles < 0:
        raise ValueError(f"radii and angles must be non-negative integers, got {radii}, {angles}")
    c2 = disk_candidates(
        as_points(a, "a"), as_points(b, "b"), check_apollonius_k(k), int(radii), int(angles)
    )[0]
    return np.ascontiguousarray(_coordinates_last(c2))


def _coordinates_last(c2: FloatArray) -> FloatArray:
    """Coordinate-major points (2, ...) as a view of shape (..., 2)."""
    view: FloatArray = c2.transpose((*range(1, c2.ndim), 0))
    return view


def disk_candidates(
    a: FloatArray, b: FloatArray, k: float, radii: int, angles: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`candidate_points` of checked arguments, coordinate-major, and the disks.

    Args:
        a: Passers, float ``(..., 2)`` broadcasting against ``b``.
        b: Receivers, float ``(..., 2)``.
        k: Ball speed over robot speed, already checked (:func:`check_apollonius_k`).
        radii: Rings ``n_r >= 0``.
        angles: Angles per ring ``n_a >= 0``.

    Returns:
        ``(candidates (2, ..., 2 + radii * angles), centre (..., 2), radius (...,))``: x of
        every candidate, then y, each contiguous (what the feature kernels read without a copy).

    Example:
        >>> c2, centre, radius = disk_candidates(np.zeros(2), np.array([[8.0, 0.0]]), 3.0, 1, 4)
        >>> c2.shape, centre.tolist(), radius.tolist(), c2[0, 0].round(12).tolist()
        ((2, 1, 6), [[9.0, 0.0]], [3.0], [8.0, 9.0, 12.0, 9.0, 6.0, 9.0])
    """
    ab = b - a
    inv = 1.0 / (k * k - 1.0)
    centre: FloatArray = b + ab * inv  # apollonius_disk, written out once for both
    radius: FloatArray = np.hypot(ab[..., 0], ab[..., 1]) * (k * inv)
    offsets = _ring_offsets_by_axis(radii, angles)  # (2, R)
    batch = centre.shape[:-1]
    out = np.empty((2, *batch, 2 + offsets.shape[1]))
    first = (centre.ndim - 1, *range(centre.ndim - 1))
    out[..., 0] = (b if b.shape == centre.shape else np.broadcast_to(b, centre.shape)).transpose(first)
    q = centre.transpose(first)
    out[..., 1] = q
    rings = out[..., 2:]
    np.multiply(radius[..., None], offsets.reshape(2, *([1] * len(batch)), -1), out=rings)
    rings += q[..., None]
    return out, centre, radius


@lru_cache(maxsize=16)
def _ring_offsets_by_axis(radii: int, angles: int) -> FloatArray:
    """:func:`ring_offsets` transposed: ``(2, n_r * n_a)``, x then y."""
    offsets: FloatArray = np.ascontiguousarray(ring_offsets(radii, angles).T)
    offsets.flags.writeable = False
    return offsets


def inside_by_axis(c2: FloatArray, length: float, width: float) -> BoolArray:
    """:func:`inside_field` (no margin) of coordinate-major points ``(2, ...)``: booleans ``(...)``.

    Example:
        >>> inside_by_axis(np.array([[7.5, 7.6], [0.0, 0.0]]), 15, 10).tolist()
        [True, False]
    """
    hx = 0.5 * float(length) - 0.0
    hy = 0.5 * float(width) - 0.0
    off = np.abs(c2)
    result: BoolArray = off[0] <= hx
    result &= off[1] <= hy
    return result


def inside_field(points: ArrayLike, length: float, width: float, margin: float = 0.0) -> BoolArray:
    """Whether points lie inside a ``length x width`` field centred at the origin.

    A point is inside when ``|x| <= length / 2 - margin`` and
    ``|y| <= width / 2 - margin``: the boundary is inside. ``nan`` is outside.

    Args:
        points: Points, shape ``(..., 2)``.
        length: Field length along ``x``.
        width: Field width along ``y``.
        margin: Distance to keep from the lines (e.g. a robot radius).

    Returns:
        Booleans, shape ``(...,)``.

    Example:
        >>> inside_field([[7.5, 5.0], [7.6, 0.0], [0.0, -4.95]], 15, 10, margin=0.09)
        array([False, False, False])
        >>> inside_field([[7.5, 5.0], [7.6, 0.0], [0.0, -4.95]], 15, 10)
        array([ True, False,  True])
    """
    p = as_points(points, "points")
    hx = 0.5 * float(length) - float(margin)
    hy = 0.5 * float(width) - float(margin)
    result: BoolArray = (np.abs(p[..., 0]) <= hx) & (np.abs(p[..., 1]) <= hy)
    return result
