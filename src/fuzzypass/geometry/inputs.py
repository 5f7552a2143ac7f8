"""The inputs of passes over arrays: pass-line projections, danger ratios, goal distance and angle.

Everything here is a pure function over numpy arrays, following the formulas of
``docs/pass-model.md`` ("The four inputs of a pass"). Shapes:

- ``a``: the passer (ball holder) ``A``, shape ``(2,)``.
- ``c``: pass points ``C``, any shape ``(..., 2)``. A single pass is a batch of
  one: ``c`` of shape ``(2,)`` gives per-pass results of shape ``()``.
- ``o``: opponents ``O``, shape ``(m, 2)``; ``m`` may be 0.

Per-opponent results have shape ``(..., m)``, per-pass results ``(...,)``.
Nothing loops over pass points or opponents in Python.

A danger ratio whose denominator is 0 (an opponent exactly on the pass line, or
exactly on the pass point) is ``inf`` here; :func:`clip_inputs` turns it into
the universe's maximum before the fuzzy system sees it.

    >>> import numpy as np
    >>> a = np.array([0.0, 0.0])
    >>> c = np.array([[4.0, 0.0], [0.0, 3.0]])
    >>> o = np.array([[2.0, 0.5]])
    >>> pass_inputs(a, c, o, goal=(7.5, 0.0))
    array([[4.        , 4.        , 1.940285  , 3.5       ],
           [3.        , 0.25      , 0.93704257, 8.07774721]])
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.geometry.batch import CHUNK_PAIRS, PassBatch, as_opponents, as_point, as_points, checked_many
from fuzzypass.util import FloatArray

__all__ = [
    "clip_inputs",
    "goal_angle",
    "goal_distance",
    "input_columns",
    "inputs_by_pass",
    "line_danger",
    "pass_inputs",
    "pass_inputs_many",
    "project_on_lines",
    "receiver_danger",
]

#: Opponent-by-pass-point pairs per chunk of :func:`pass_inputs` (one scene, e.g. a grade map).
_ONE_SCENE_CHUNK = 1 << 17


def _danger_scale(k: float) -> float:
    """The factor ``3 / k`` that puts the crisp danger threshold at 3 for any ``k``."""
    kf = float(k)
    if not (math.isfinite(kf) and kf > 0.0):
        raise ValueError(f"k must be a positive finite number, got {k!r}")
    return 3.0 / kf


def project_on_lines(a: ArrayLike, c: ArrayLike, o: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Project every opponent on every pass line ``A -> C``.

    For each pass point ``C`` and opponent ``O``: ``t = ((O - A) . (C - A)) / |AC|^2``,
    the foot of the perpendicular ``M = A + t (C - A)``, ``AM = t |AC|`` and
    ``h = |O - M|``. When ``C == A`` there is no line: ``t = 0``, ``M = A`` and
    ``h = |AO|``.

    Args:
        a: Passer, shape ``(2,)``.
        c: Pass points, shape ``(..., 2)``.
        o: Opponents, shape ``(m, 2)``.

    Returns:
        ``(t, am, h)``, each of shape ``(..., m)``. ``am`` is signed (negative
        behind the passer); ``h >= 0``.

    Example:
        >>> t, am, h = project_on_lines([0, 0], [[4, 0], [0, 0]], [[2, 1], [-1, 0], [6, -2]])
        >>> t
        array([[ 0.5 , -0.25,  1.5 ],
               [ 0.  ,  0.  ,  0.  ]])
        >>> am
        array([[ 2., -1.,  6.],
               [ 0.,  0.,  0.]])
        >>> h
        array([[1.        , 0.        , 2.        ],
               [2.23606798, 1.        , 6.32455532]])
    """
    p = PassBatch(a, c, o)
    dot, cross = p.dot_cross()
    shape = (dot.shape[0], p.l2.size)  # (m, N)
    dot, cross, l2 = dot.reshape(shape), cross.reshape(shape), p.l2.reshape(-1)
    length = np.sqrt(l2)
    has_line = length > 0.0
    t = np.zeros_like(dot)
    h = np.broadcast_to(np.hypot(p.ao[0], p.ao[1]).reshape(shape[0], 1), shape).copy()
    np.abs(cross, out=cross)
    with np.errstate(over="ignore"):  # |AC| tiny but not 0
        np.divide(dot, l2, out=t, where=has_line)
        am = t * length
        np.divide(cross, length, out=h, where=has_line)
    out_shape = (*p.batch, dot.shape[0])
    return t.T.reshape(out_shape), am.T.reshape(out_shape), h.T.reshape(out_shape)


def line_danger(a: ArrayLike, c: ArrayLike, o: ArrayLike, k: float = 3.0) -> FloatArray:
    """Danger of interception on the pass line (paper 3.2), unclipped.

    For opponents that project inside the pass, ``0 < t <= 1``, the danger is
    ``(AM / h) * (3 / k)``; the result is the maximum over them, 0 when none
    counts (or there are no opponents). An opponent exactly on the line
    (``h == 0``, hence ``AM > 0``) gives ``inf``: the caller clips it to the
    universe's maximum (:func:`clip_inputs`). A pass point on the passer
    (``C == A``) has no line and danger 0.

    Args:
        a: Passer, shape ``(2,)``.
        c: Pass points, shape ``(..., 2)``.
        o: Opponents, shape ``(m, 2)``.
        k: Ball speed over robot speed (> 0); the crisp threshold is 3 for any ``k``.

    Returns:
        Dangers, shape ``(...,)``, in ``[0, inf]``.

    Example:
        >>> o = [[2.0, 0.5], [-1.0, 0.1], [5.0, 0.1]]  # on the pass, behind A, beyond C
        >>> line_danger([0, 0], [[4, 0], [4, 4]], o)
        array([4.        , 1.66666667])
        >>> line_danger([0, 0], [4, 0], [[2.0, 0.0]])  # exactly on the line
        array(inf)
        >>> line_danger([0, 0], [4, 0], np.empty((0, 2)))
        array(0.)
    """
    scale = _danger_scale(k)
    p = PassBatch(a, c, o)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return p.line_danger(scale).reshape(p.batch)


def receiver_danger(a: ArrayLike, c: ArrayLike, o: ArrayLike, k: float = 3.0) -> FloatArray:
    """Danger near the pass point (paper 3.3, the paper's ``d_AB / d_BC``), unclipped.

    The maximum over opponents of ``(|AC| / |CO|) * (3 / k)``; 0 with no
    opponents. An opponent exactly on the pass point (``|CO| == 0``) gives
    ``inf``, also when ``C == A`` (a ``0 / 0`` counts as infinitely dangerous).

    Args:
        a: Passer, shape ``(2,)``.
        c: Pass points, shape ``(..., 2)``.
        o: Opponents, shape ``(m, 2)``.
        k: Ball speed over robot speed (> 0); the crisp threshold is 3 for any ``k``.

    Returns:
        Dangers, shape ``(...,)``, in ``[0, inf]``.

    Example:
        >>> receiver_danger([0, 0], [[6, 0], [0, 3]], [[6, 1], [0, 1]])
        array([6. , 1.5])
        >>> receiver_danger([0, 0], [6, 0], [[6, 0]]), receiver_danger([0, 0], [6, 0], [])
        (array(inf), array(0.))
    """
    scale = _danger_scale(k)
    p = PassBatch(a, c, o)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return p.receiver_danger(np.sqrt(p.l2), scale).reshape(p.batch)


def goal_distance(c: ArrayLike, goal: ArrayLike) -> FloatArray:
    """Distance from each pass point to the goal centre, ``|C - G|`` (paper 3.4).

    Args:
        c: Pass points, shape ``(..., 2)``.
        goal: Goal centre ``G``, shape ``(2,)``.

    Returns:
        Distances, shape ``(...,)``.

    Example:
        >>> goal_distance([[7.5, 0.0], [4.5, 4.0]], (7.5, 0.0))
        array([0., 5.])
    """
    c_ = as_points(c, "c")
    g = as_point(goal, "goal")
    result: FloatArray = np.hypot(c_[..., 0] - g[0], c_[..., 1] - g[1])
    return result


def goal_angle(c: ArrayLike, goal: ArrayLike, goal_width: float) -> FloatArray:
    """The angle the goal mouth subtends at each pass point, radians in ``[0, pi]``.

    The goal's posts are at ``G +- (0, goal_width / 2)``; the angle at ``C``
    between the rays to them is ``atan2(|u x v|, u . v)`` with ``u`` and ``v``
    the vectors from ``C`` to the posts: ``pi`` on the goal line between the
    posts, 0 on a post, and small far away or at a sharp angle. It is the whole
    mouth: opponents do not shade it (they are the dangers' business).

    Args:
        c: Pass points, shape ``(..., 2)``.
        goal: Goal centre ``G``, shape ``(2,)``.
        goal_width: Width of the goal mouth, ``> 0``.

    Returns:
        Angles, shape ``(...,)``.

    Example:
        >>> goal_angle([[6.6, 0.0], [7.5, 0.0], [0.0, 0.0]], (7.5, 0.0), 1.8).round(4)
        array([1.5708, 3.1416, 0.2389])
    """
    c_ = as_points(c, "c")
    g = as_point(goal, "goal")
    half = 0.5 * float(goal_width)
    ux, dy = g[0] - c_[..., 0], g[1] - c_[..., 1]  # to the goal centre; the posts are +-half in y
    lo, hi = dy - half, dy + half
    cross = np.abs(ux * (hi - lo))  # u x v with u = (ux, lo), v = (ux, hi)
    dot = ux * ux + lo * hi
    result: FloatArray = np.arctan2(cross, dot)
    return result


def pass_inputs(a: ArrayLike, c: ArrayLike, o: ArrayLike, goal: ArrayLike, k: float = 3.0) -> FloatArray:
    """The four unclipped fuzzy inputs of every pass ``A -> C``.

    One pass over the arrays computes, in the order of :data:`fuzzypass.model.PAPER`'s inputs:
    ``distance`` ``|AC|``, :func:`line_danger`, :func:`receiver_danger` and
    :func:`goal_distance`. Dangers may be ``inf``; clip with :func:`clip_inputs`.

    Args:
        a: Passer, shape ``(2,)``.
        c: Pass points, shape ``(..., 2)``.
        o: Opponents, shape ``(m, 2)``.
        goal: Goal centre, shape ``(2,)``.
        k: Ball speed over robot speed (> 0).

    Returns:
        Inputs, shape ``(..., 4)``.

    Example:
        >>> pass_inputs([0, 0], [3, 4], [[1.5, 2.0]], goal=(7.5, 0))  # opponent on the line
        array([5.        ,        inf, 2.        , 6.02079729])
    """
    scale = _danger_scale(k)
    g = as_point(goal, "goal")
    a_, c_, o_ = as_point(a, "a"), as_points(c, "c"), as_opponents(o)
    flat = c_.reshape(1, -1, 2)
    n = flat.shape[1]
    out = np.empty((4, n))
    step = max(256, _ONE_SCENE_CHUNK // max(1, o_.shape[0]))  # points per chunk: a grid may have millions
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for p0 in range(0, n, step):
            p1 = min(p0 + step, n)
            _inputs(PassBatch.of_checked(a_[None], flat[:, p0:p1], o_[None]), g, scale, out[:, p0:p1])
    return inputs_by_pass(out, c_.shape[:-1])


def pass_inputs_many(a: ArrayLike, c: ArrayLike, o: ArrayLike, goal: ArrayLike, k: float = 3.0) -> FloatArray:
    """:func:`pass_inputs` for many scenes at once (the same formulas, one batch).

    Args:
        a: Passers, shape ``(S, 2)``, one per scene.
        c: Pass points, shape ``(S, ..., 2)``.
        o: Opponents, shape ``(S, m, 2)``; rows of NaN are absent opponents
            (scenes with fewer opponents are padded so).
        goal: Goal centre, shape ``(2,)``.
        k: Ball speed over robot speed (> 0), the same for all scenes.

    Returns:
        Inputs, shape ``(S, ..., 4)``; row ``s`` equals ``pass_inputs(a[s], c[s], o[s])``.

    Example:
        >>> a = np.array([[0.0, 0.0], [1.0, 1.0]])
        >>> c = np.array([[[3.0, 4.0]], [[4.0, 5.0]]])
        >>> o = np.array([[[1.5, 2.0]], [[np.nan, np.nan]]])
        >>> pass_inputs_many(a, c, o, goal=(7.5, 0))
        array([[[5.        ,        inf, 2.        , 6.02079729]],
        <BLANKLINE>
               [[5.        , 0.        , 0.        , 6.10327781]]])
    """
    scale = _danger_scale(k)
    g = as_point(goal, "goal")
    a_, c_, o_ = checked_many(a, c, o)
    n_s = a_.shape[0]
    per = math.prod(c_.shape[1:-1])
    out = np.empty((4, n_s * per))
    # Scenes in chunks of about CHUNK_PAIRS opponent-point pairs: the (m, N) temporaries stay in the
    # cache, and a large batch costs what its chunks cost (a loop over chunks, not over scenes).
    step = max(1, CHUNK_PAIRS // max(1, o_.shape[1] * per))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for s0 in range(0, n_s, step):
            s1 = min(s0 + step, n_s)
            _inputs(
                PassBatch.of_checked(a_[s0:s1], c_[s0:s1], o_[s0:s1]), g, scale, out[:, s0 * per : s1 * per]
            )
    return inputs_by_pass(out, c_.shape[:-1])


def _inputs(p: PassBatch, g: FloatArray, scale: float, out: FloatArray) -> None:
    """The four inputs of the passes ``p`` into the rows of ``out`` (4, N) (under errstate)."""
    length = np.sqrt(p.l2.reshape(-1), out=out[0])
    out[1] = p.line_danger(scale)
    out[2] = p.receiver_danger(length, scale)
    to_goal = p.c - g[:, None, None]
    np.hypot(to_goal[0].reshape(-1), to_goal[1].reshape(-1), out=out[3])


def inputs_by_pass(columns: FloatArray, batch: tuple[int, ...]) -> FloatArray:
    """Inputs (n, N), one row per input, as ``(*batch, n)``: a view, inputs the slowest axis in memory.

    The fuzzy engine and :func:`clip_inputs` read inputs column by column, so this layout
    saves them a transpose; the values are those of any other layout.
    :func:`input_columns` is its inverse.

    Example:
        >>> x = inputs_by_pass(np.arange(6.0).reshape(2, 3), (3,))
        >>> x.tolist(), np.shares_memory(input_columns(x), x)
        ([[0.0, 3.0], [1.0, 4.0], [2.0, 5.0]], True)
    """
    view: FloatArray = columns.T.reshape((*batch, columns.shape[0]))
    return view


def input_columns(inputs: FloatArray) -> FloatArray:
    """Inputs ``(..., n)`` as ``(n, N)`` rows, one per input: a view where the layout allows, else a copy.

    Example:
        >>> x = pass_inputs_many(np.zeros((1, 2)), np.ones((1, 3, 2)), np.zeros((1, 0, 2)), (7.5, 0))
        >>> cols = input_columns(x)
        >>> cols.shape, np.shares_memory(cols, x), cols[0].round(4).tolist()
        ((4, 3), True, [1.4142, 1.4142, 1.4142])
    """
    n = inputs.shape[-1]
    cols = inputs.transpose((inputs.ndim - 1, *range(inputs.ndim - 1)))
    if cols.flags.c_contiguous:
        flat: FloatArray = cols.reshape(n, -1)
        return flat
    return np.ascontiguousarray(cols.reshape(n, -1))


def clip_inputs(inputs: ArrayLike, ranges: ArrayLike) -> FloatArray:
    """Clip every input to its universe (``inf`` becomes the universe's maximum).

    Args:
        inputs: Inputs, shape ``(..., n)``, e.g. from :func:`pass_inputs`.
        ranges: ``(n, 2)`` universes ``(min, max)``, one per column (a pass
            model's :attr:`~fuzzypass.model.PassModel.universes`, or a system's
            input ranges).

    Returns:
        Clipped copy, shape ``(..., n)``. ``nan`` stays ``nan``.

    Example:
        >>> clip_inputs([[20.0, np.inf, 2.0, 3.0]], [(0, 18), (0, 6), (0, 6), (0, 18)])
        array([[18.,  6.,  2.,  3.]])
    """
    x = np.asarray(inputs, dtype=np.float64)
    r = np.asarray(ranges, dtype=np.float64)
    if r.ndim != 2 or r.shape[1] != 2 or x.ndim < 1 or x.shape[-1] != r.shape[0]:
        raise ValueError(f"ranges must have shape ({x.shape[-1:]}, 2), got {r.shape}")
    cols = x.transpose((x.ndim - 1, *range(x.ndim - 1)))
    if x.ndim > 1 and cols.flags.c_contiguous:
        # Inputs the slowest axis (pass_inputs' layout): one contiguous row per input, with
        # scalar bounds, several times faster than bounds broadcast along a short last axis.
        bounds = r.reshape(r.shape[0], *([1] * (x.ndim - 1)), 2)
        clipped: FloatArray = cols.clip(bounds[..., 0], bounds[..., 1]).transpose((*range(1, x.ndim), 0))
        return clipped
    result: FloatArray = np.clip(x, r[:, 0], r[:, 1])
    return result
