"""Detections as arrays for the world model: robots cleaned and merged over cameras, the ball chosen.

:class:`fuzzypass.world.live.WorldModel` keeps each camera's robots of one colour as a
:class:`RobotSet` (ids, positions, orientations, confidences, row by row); this module
holds what is done to such sets, all of it vectorised: leaving out detections that are
unsure or impossible (:func:`clean_detections`, :func:`valid_detections`), merging the
cameras' sets by id (:func:`merge_sets`: confidence-weighted means, circular for the
orientation), turning the field by 180 degrees (:func:`turn_half`, :func:`turned`), and
choosing the ball among the cameras' candidates (:func:`pick_ball`). The rules are
written out in the module docstring of :mod:`fuzzypass.world.live`.

Example:
    >>> a = RobotSet(np.array([1, 2]), np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([0.0, np.nan]),
    ...              np.array([0.9, 0.5]))
    >>> b = RobotSet(np.array([1]), np.array([[0.2, 0.0]]), np.array([np.nan]), np.array([0.9]))
    >>> m = merge_sets([a, b])
    >>> m.ids.tolist(), m.xy.round(3).tolist(), m.ori.tolist(), m.conf.tolist()
    ([1, 2], [[0.1, 0.0], [1.0, 1.0]], [0.0, nan], [0.9, 0.5])
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.util import BoolArray, FloatArray, IntArray
from fuzzypass.validation import MAX_ID, MAX_MAGNITUDE
from fuzzypass.world.sources.ssl_frames import RobotDetections

__all__ = [
    "EMPTY_SET",
    "RobotSet",
    "clean_detections",
    "frozen_detections",
    "merge_sets",
    "pick_ball",
    "turn_half",
    "turned",
    "valid_detections",
    "wrap_angle",
]


class RobotSet(NamedTuple):
    """Robots of one colour: ids ``(k,)``, xy ``(k, 2)`` m, orientation ``(k,)`` rad, confidence ``(k,)``."""

    ids: IntArray
    xy: FloatArray
    ori: FloatArray
    conf: FloatArray

    def where(self, keep: BoolArray) -> RobotSet:
        """The rows where ``keep`` ``(k,)`` is true.

        Example:
            >>> s = RobotSet(np.array([4, 5]), np.zeros((2, 2)), np.zeros(2), np.ones(2))
            >>> s.where(np.array([False, True])).ids.tolist()
            [5]
        """
        return RobotSet(self.ids[keep], self.xy[keep], self.ori[keep], self.conf[keep])


#: No robots.
EMPTY_SET = RobotSet(np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros(0), np.zeros(0))


def wrap_angle(angle: FloatArray) -> FloatArray:
    """Angles into ``[-pi, pi)`` (any shape).

    Example:
        >>> wrap_angle(np.array([math.pi, -math.pi, 7.0])).round(4).tolist()
        [-3.1416, -3.1416, 0.7168]
    """
    out: FloatArray = np.mod(angle + math.pi, 2.0 * math.pi) - math.pi
    return out


def turn_half(xy: ArrayLike, orientation: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The 180 degree turn of the field: ``(x, y) -> (-x, -y)``, orientation ``+ pi``.

    Args:
        xy: Positions, ``(..., 2)``.
        orientation: Headings, rad, any shape (NaN stays NaN).

    Returns:
        The turned positions (same shape) and headings wrapped into ``[-pi, pi)``.

    Example:
        >>> xy, o = turn_half([[1.0, 2.0]], [0.5])
        >>> xy.tolist(), round(float(o[0]), 4)
        ([[-1.0, -2.0]], -2.6416)
    """
    return -np.asarray(xy, dtype=np.float64), wrap_angle(np.asarray(orientation, dtype=np.float64) + math.pi)


def turned(s: RobotSet) -> RobotSet:
    """A set turned by 180 degrees (:func:`turn_half`), ids and confidences as they are.

    Example:
        >>> turned(RobotSet(np.array([1]), np.array([[1.0, -2.0]]), np.array([0.0]), np.ones(1))).xy.tolist()
        [[-1.0, 2.0]]
    """
    xy, ori = turn_half(s.xy, s.ori)
    return RobotSet(s.ids, xy, ori, s.conf)


def valid_detections(ids: IntArray, xy: FloatArray) -> BoolArray:
    """Detections with an id in ``[0, 2^31 - 1]`` and a finite, not huge position: ``(k,)`` booleans.

    Args:
        ids: ``(k,)`` robot ids.
        xy: ``(k, 2)`` positions, m.

    Example:
        >>> valid_detections(np.array([1, -1, 2]), np.array([[0.0, 0.0], [0.0, 0.0], [np.inf, 0.0]])).tolist()
        [True, False, False]
    """
    inside = np.isfinite(xy).all(axis=1) & (np.abs(xy) <= MAX_MAGNITUDE).all(axis=1)
    ok: BoolArray = inside & (ids >= 0) & (ids <= MAX_ID)
    return ok


def clean_detections(d: RobotDetections, min_confidence: float) -> tuple[RobotSet, int, int]:
    """The usable detections of one frame, and how many were too unsure and how many invalid.

    Example:
        >>> xy = [[0.0, 0.0], [1.0, 0.0], [np.nan, 0.0]]
        >>> d = RobotDetections.of([1, 2, 3], xy, confidence=[0.9, 0.05, 0.9])
        >>> s, low, bad = clean_detections(d, 0.1)
        >>> s.ids.tolist(), low, bad
        ([1], 1, 1)
    """
    ok = valid_detections(d.ids, d.xy) & ~np.isnan(d.confidence)
    sure = d.confidence >= min_confidence
    keep = ok & sure
    low = int(np.count_nonzero(ok & ~sure))
    bad = int(ok.shape[0] - np.count_nonzero(ok))
    if keep.all():
        return RobotSet(d.ids, d.xy, d.orientation, d.confidence), low, bad
    return RobotSet(d.ids[keep], d.xy[keep], d.orientation[keep], d.confidence[keep]), low, bad


def merge_sets(parts: list[RobotSet]) -> RobotSet:
    """Detections of one colour over cameras merged by id (weighted by confidence), sorted by id.

    The position is the confidence-weighted mean, the orientation the weighted circular mean
    (NaN when no camera gave one), the confidence the largest.

    Args:
        parts: One set per camera.

    Returns:
        One row per id.
    """
    parts = [p for p in parts if p.ids.size]
    if not parts:
        return EMPTY_SET
    if len(parts) == 1:
        p = parts[0]
        ids, xy, ori, conf = p.ids, p.xy, p.ori, p.conf
    else:
        ids = np.concatenate([p.ids for p in parts])
        xy = np.concatenate([p.xy for p in parts])
        ori = np.concatenate([p.ori for p in parts])
        conf = np.concatenate([p.conf for p in parts])
    uniq, inv = np.unique(ids, return_inverse=True)
    n = uniq.shape[0]
    if n == ids.shape[0]:  # no duplicates: the detections as they are, in id order
        order = np.argsort(ids, kind="stable")
        return RobotSet(ids[order], xy[order], ori[order], conf[order])
    w = np.maximum(conf, 1e-12)
    total = np.bincount(inv, w, n)
    sums: FloatArray = np.stack([np.bincount(inv, w * xy[:, 0], n), np.bincount(inv, w * xy[:, 1], n)], 1)
    mean: FloatArray = sums / total[:, None]
    has = ~np.isnan(ori)
    wo = np.where(has, w, 0.0)
    o = np.where(has, ori, 0.0)
    s = np.bincount(inv, wo * np.sin(o), n)
    c = np.bincount(inv, wo * np.cos(o), n)
    angle = np.where(np.bincount(inv, wo, n) > 0, np.arctan2(s, c), np.nan)
    best = np.zeros(n)
    np.maximum.at(best, inv, conf)
    return RobotSet(uniq.astype(np.int64), mean, angle, best)


def frozen_detections(s: RobotSet) -> RobotDetections:
    """A set as read-only :class:`~fuzzypass.world.sources.ssl_frames.RobotDetections` (its arrays frozen).

    Example:
        >>> d = frozen_detections(RobotSet(np.array([1]), np.zeros((1, 2)), np.zeros(1), np.ones(1)))
        >>> d.ids.tolist(), d.xy.flags.writeable
        ([1], False)
    """
    for a in s:
        a.flags.writeable = False
    return RobotDetections(ids=s.ids, xy=s.xy, orientation=s.ori, confidence=s.conf)


def pick_ball(
    xy: FloatArray,
    conf: FloatArray,
    last: FloatArray | None,
    *,
    jump: float,
    jump_confidence: float,
    merge: float,
) -> FloatArray | None:
    """The ball among the candidates, by the rule of :mod:`fuzzypass.world.live`.

    Without a recent ball (``last``) the most confident candidate wins; otherwise the most
    confident within ``jump`` of it (the closest on a tie), replaced by a farther one only
    when that is more confident by ``jump_confidence``. The winner is averaged, weighted by
    confidence, with the candidates within ``merge`` of it.

    Args:
        xy: ``(k, 2)`` candidates, m.
        conf: ``(k,)`` their confidences.
        last: The last ball ``(2,)``, or ``None`` when it is not remembered.
        jump: The distance from the last ball beyond which a candidate is a jump, m.
        jump_confidence: How much more confident a jump must be.
        merge: Candidates this close to the winner are the same ball, m.

    Returns:
        The ball ``(2,)``, or ``None`` without candidates.

    Example:
        >>> xy, conf = np.array([[0.0, 0.0], [0.05, 0.0], [3.0, 0.0]]), np.array([0.6, 0.6, 0.7])
        >>> pick_ball(xy, conf, np.array([0.0, 0.0]), jump=1.0, jump_confidence=0.2, merge=0.1).tolist()
        [0.025, 0.0]
        >>> pick_ball(xy, conf, None, jump=1.0, jump_confidence=0.2, merge=0.1).tolist()
        [3.0, 0.0]
    """
    if xy.shape[0] == 0:
        return None
    if last is None:
        i = int(np.argmax(conf))
    else:
        d = np.hypot(xy[:, 0] - last[0], xy[:, 1] - last[1])
        near = d <= jump
        if near.any():
            key = np.where(near, conf, -np.inf)
            best = np.flatnonzero(key == key.max())
            i = int(best[np.argmin(d[best])])
            if not near.all():
                far = np.where(near, -np.inf, conf)
                j = int(np.argmax(far))
                if conf[j] >= conf[i] + jump_confidence:
                    i = j
        else:
            i = int(np.argmax(conf))
    same = np.hypot(xy[:, 0] - xy[i, 0], xy[:, 1] - xy[i, 1]) <= merge
    w = np.maximum(conf[same], 1e-12)
    ball: FloatArray = (w @ xy[same]) / w.sum()
    return ball
