"""Pass geometry over arrays: pass-line projections, danger ratios, Apollonius disks.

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
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.util import BoolArray, FloatArray

__all__ = [
    "apollonius_disk",
    "candidate_points",
    "clip_inputs",
    "goal_distance",
    "inside_field",
    "line_danger",
    "pass_inputs",
    "pass_inputs_many",
    "project_on_lines",
    "receiver_danger",
]


def _points(x: ArrayLike, name: str) -> FloatArray:
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim < 1 or arr.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2), got {arr.shape}")
    return arr


def _point(x: ArrayLike, name: str) -> FloatArray:
    arr = np.asarray(x, dtype=np.float64)
    if arr.shape != (2,):
        raise ValueError(f"{name} must have shape (2,), got {arr.shape}")
    return arr


def _opponents(x: ArrayLike) -> FloatArray:
    arr = np.asarray(x, dtype=np.float64)
    if arr.size == 0:
        return arr.reshape(0, 2)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"o must have shape (m, 2), got {arr.shape}")
    return arr


class _Passes:
    """A pass batch: ``S`` scenes of ``P`` pass points each, against their ``m`` opponents.

    Coordinates are stacked on a leading axis of 2 (x, then y), so one numpy
    operation does both; per-opponent arrays are ``(m, S, P)`` and the
    kernels reduce over axis 0, which numpy does with contiguous inner loops
    (several times faster than reducing a short last axis). Every scene's
    opponents broadcast against its own points (no copies of them per point).
    One scene is ``S = 1``. Results come back flat, ``(N,)`` with ``N = S P``;
    public functions reshape them to ``(..., m)`` / ``(...,)``.

    Attributes:
        batch: The shape of the pass points without their last axis.
        c: (2, S, P) pass points ``C``.
        ac: (2, S, P) ``C - A``.
        l2: (S, P) ``|AC|^2``.
        o: (2, m, S, 1) opponents ``O``.
        ao: (2, m, S, 1) ``O - A``.
    """

    __slots__ = ("ac", "ao", "batch", "c", "l2", "o")

    def __init__(self, a: ArrayLike, c: ArrayLike, o: ArrayLike) -> None:
        a_ = _point(a, "a")
        c_ = _points(c, "c")
        self._fill(a_[None], c_.reshape(1, -1, 2), _opponents(o)[None], c_.shape[:-1])

    @classmethod
    def many(cls, a: ArrayLike, c: ArrayLike, o: ArrayLike) -> _Passes:
        """Passes of ``S`` scenes at once: passers (S, 2), points (S, ..., 2), opponents (S, m, 2)."""
        return cls._many(*_checked_many(a, c, o))

    @classmethod
    def _many(cls, a: FloatArray, c: FloatArray, o: FloatArray) -> _Passes:
        """:meth:`many` of arrays already checked: ``a`` (S, 2), ``c`` (S, ..., 2), ``o`` (S, m, 2)."""
        self = cls.__new__(cls)
        self._fill(a, c, o, c.shape[:-1])
        return self

    def _fill(self, a: FloatArray, c: FloatArray, o: FloatArray, batch: tuple[int, ...]) -> None:
        self.batch = batch
        # (2, S, P): a view when the points are stored coordinate-major (the planner's candidates),
        # else a copy: every kernel below reads x and y as contiguous runs.
        self.c = c.transpose((c.ndim - 1, *range(c.ndim - 1))).reshape(2, a.shape[0], -1)
        if not self.c[0].flags.c_contiguous:
            self.c = np.ascontiguousarray(self.c)
        # Small operands contiguous too, so that numpy keeps the points' axis innermost.
        at = np.ascontiguousarray(a.T)[:, :, None]  # (2, S, 1)
        self.ac = self.c - at
        sq = self.ac * self.ac
        self.l2 = np.add(sq[0], sq[1], out=sq[0])
        self.o = np.ascontiguousarray(o.transpose(2, 1, 0))[..., None]  # (2, m, S, 1)
        self.ao = self.o - at[:, None]

    def dot_cross(self) -> tuple[FloatArray, FloatArray]:
        """``AC . AO`` and ``AC x AO``, shape ``(m, S, P)``.

        Elementwise (not ``@``, which may fuse multiply-adds) so that ``O == C``
        gives ``dot == |AC|^2`` bit for bit: an opponent on the pass point has
        ``t == 1`` exactly.
        """
        by_x = self.ao * self.ac[0]  # AO_x AC_x, AO_y AC_x
        by_y = self.ao * self.ac[1]  # AO_x AC_y, AO_y AC_y
        dot = np.add(by_x[0], by_y[1], out=by_x[0])
        cross = np.subtract(by_x[1], by_y[0], out=by_y[0])
        return dot, cross

    def opponent_offsets(self) -> FloatArray:
        """(2, m, S, P) ``O - C``."""
        d: FloatArray = self.o - self.c[:, None]
        return d

    # One scene: the opponent-by-point products as matrix products, which numpy hands to BLAS
    # (two to three times faster than a broadcast elementwise product). A product of inner
    # dimension 1 is each ``a * b`` rounded once, and ``[o, -1] . [1, c]`` is ``o - c`` rounded
    # once, as elementwise: the same numbers, but for the sign of an exact zero (fused
    # multiply-adds start from +0). The dangers do not depend on it (line_danger makes a zero
    # danger +0, and |CO| is squared); dot_cross, which callers read, stays elementwise.

    def _by_blas(self) -> bool:
        """Whether to take the matrix products: one scene, and enough pairs to pay for the set-up."""
        return self.c.shape[1] == 1 and _BLAS_ABOVE <= self.o.shape[1] * self.l2.size <= _CHUNK

    def _dot_cross_one(self) -> tuple[FloatArray, FloatArray]:
        """:meth:`dot_cross` of one scene (S == 1) by BLAS, up to the sign of zeros."""
        m = self.o.shape[1]
        ao = self.ao.reshape(2 * m, 1)
        ac = self.ac.reshape(2, 1, -1)
        by_x = np.dot(ao, ac[0])  # AO_x AC_x (m rows), AO_y AC_x (m rows)
        by_y = np.dot(ao, ac[1])
        dot = np.add(by_x[:m], by_y[m:], out=by_x[:m])
        cross = np.subtract(by_x[m:], by_y[:m], out=by_y[:m])
        shape = (m, *self.l2.shape)
        return dot.reshape(shape), cross.reshape(shape)

    def _squared_distances(self) -> FloatArray:
        """(m, S, P) ``|O - C|^2``."""
        if self._by_blas():
            m, n = self.o.shape[1], self.l2.size
            om = np.empty((2, m, 2))
            om[:, :, 0] = self.o[:, :, 0, 0]
            om[:, :, 1] = -1.0
            oc = np.empty((2, 2, n))
            oc[:, 0] = 1.0
            oc[:, 1] = self.c.reshape(2, n)
            dx: FloatArray = np.dot(om[0], oc[0])
            dx *= dx
            dy = np.dot(om[1], oc[1])
            dy *= dy
            dx += dy
            return dx.reshape(m, *self.l2.shape)
        d = self.opponent_offsets()
        d *= d
        d2: FloatArray = np.add(d[0], d[1], out=d[0])
        return d2

    def line_danger(self, scale: float) -> FloatArray:
        """Unclipped line danger, shape ``(N,)`` (call under ``np.errstate(all="ignore")``)."""
        # With L = |AC| > 0: t = dot / L^2, AM = dot / L and h = |cross| / L, so
        # AM / h = dot / |cross|, and 0 < t <= 1 is 0 < dot <= L^2 (never true if L == 0).
        # Only dot <= L^2 is masked: where dot <= 0 the ratio is <= 0 or NaN (0 / 0), which the
        # maximum from 0 never takes (and the zero it may give is made +0 below).
        dot, ratio = self._dot_cross_one() if self._by_blas() else self.dot_cross()
        counts = dot <= self.l2
        np.abs(ratio, out=ratio)
        np.divide(dot, ratio, out=ratio)  # dot > 0, h == 0: inf
        ratio *= counts  # beyond C: 0, or NaN (inf * 0), which fmax skips
        result: FloatArray = np.fmax.reduce(ratio, axis=0, initial=0.0).reshape(-1)
        result *= scale
        # The vectorised maximum may keep a -0 over the initial +0, depending on where a value
        # sits in memory: + 0.0 makes every zero danger +0.
        result += 0.0
        return result

    def receiver_danger(self, length: FloatArray, scale: float) -> FloatArray:
        """Unclipped receiver danger for ``|AC| = length`` (N,), shape ``(N,)`` (under errstate)."""
        # The maximum over opponents of |AC| / |CO| is |AC| / min |CO|.
        d2 = self._squared_distances()
        # fmin: a NaN row (an absent opponent in a padded batch) never counts.
        nearest: FloatArray = np.sqrt(np.fmin.reduce(d2, axis=0, initial=np.inf).reshape(-1))
        ratio: FloatArray = np.where(nearest > 0.0, length / nearest, np.inf)
        ratio *= scale
        return ratio


def _danger_scale(k: float) -> float:
    """The factor ``3 / k`` that puts the crisp danger threshold at 3 for any ``k``."""
    kf = float(k)
    if not (math.isfinite(kf) and kf > 0.0):
        raise ValueError(f"k must be a positive finite number, got {k!r}")
    return 3.0 / kf


def _check_apollonius_k(k: float) -> float:
    kf = float(k)
    if not (math.isfinite(kf) and kf > 1.0):
        raise ValueError(
            f"k = ball speed / robot speed must be a finite number > 1, got {k!r} "
            "(the receiver could never beat the ball)"
        )
    return kf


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
    p = _Passes(a, c, o)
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
    p = _Passes(a, c, o)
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
    p = _Passes(a, c, o)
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
    c_ = _points(c, "c")
    g = _point(goal, "goal")
    result: FloatArray = np.hypot(c_[..., 0] - g[0], c_[..., 1] - g[1])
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
    g = _point(goal, "goal")
    a_, c_, o_ = _point(a, "a"), _points(c, "c"), _opponents(o)
    flat = c_.reshape(1, -1, 2)
    n = flat.shape[1]
    out = np.empty((4, n))
    step = max(256, _ONE_SCENE_CHUNK // max(1, o_.shape[0]))  # points per chunk: a grid may have millions
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for p0 in range(0, n, step):
            p1 = min(p0 + step, n)
            _inputs(_Passes._many(a_[None], flat[:, p0:p1], o_[None]), g, scale, out[:, p0:p1])
    return _by_pass(out, c_.shape[:-1])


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
    g = _point(goal, "goal")
    a_, c_, o_ = _checked_many(a, c, o)
    n_s = a_.shape[0]
    per = math.prod(c_.shape[1:-1])
    out = np.empty((4, n_s * per))
    # Scenes in chunks of about _CHUNK opponent-point pairs: the (m, N) temporaries stay in the
    # cache, and a large batch costs what its chunks cost (a loop over chunks, not over scenes).
    step = max(1, _CHUNK // max(1, o_.shape[1] * per))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for s0 in range(0, n_s, step):
            s1 = min(s0 + step, n_s)
            _inputs(_Passes._many(a_[s0:s1], c_[s0:s1], o_[s0:s1]), g, scale, out[:, s0 * per : s1 * per])
    return _by_pass(out, c_.shape[:-1])


#: One scene's products go through BLAS from this many opponent-by-point pairs up to _CHUNK (a
#: frame of a large team: measured faster there, and slower on grade maps' larger sets).
_BLAS_ABOVE = 3000

#: Opponent-by-pass-point pairs per chunk of :func:`pass_inputs_many` (batches of scenes).
_CHUNK = 1 << 14

#: Opponent-by-pass-point pairs per chunk of :func:`pass_inputs` (one scene, e.g. a grade map).
_ONE_SCENE_CHUNK = 1 << 17


def _checked_many(a: ArrayLike, c: ArrayLike, o: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Passers (S, 2), points (S, ..., 2) and opponents (S, m, 2) as float arrays, shapes checked."""
    a_ = np.asarray(a, dtype=np.float64)
    c_ = np.asarray(c, dtype=np.float64)
    o_ = np.asarray(o, dtype=np.float64)
    n_s = a_.shape[0] if a_.ndim else -1
    if a_.shape != (n_s, 2) or c_.shape[:1] != (n_s,) or c_.shape[-1] != 2:
        raise ValueError(f"a must be (S, 2) and c (S, ..., 2), got {a_.shape} and {c_.shape}")
    if o_.size == 0:
        o_ = o_.reshape(n_s, 0, 2)
    if o_.ndim != 3 or o_.shape[0] != n_s or o_.shape[2] != 2:
        raise ValueError(f"o must have shape (S, m, 2), got {o_.shape}")
    return a_, c_, o_


def _inputs(p: _Passes, g: FloatArray, scale: float, out: FloatArray) -> None:
    """The four inputs of the passes ``p`` into the rows of ``out`` (4, N) (under errstate)."""
    length = np.sqrt(p.l2.reshape(-1), out=out[0])
    out[1] = p.line_danger(scale)
    out[2] = p.receiver_danger(length, scale)
    to_goal = p.c - g[:, None, None]
    np.hypot(to_goal[0].reshape(-1), to_goal[1].reshape(-1), out=out[3])


def _by_pass(columns: FloatArray, batch: tuple[int, ...]) -> FloatArray:
    """Inputs (n, N), one row per input, as ``(*batch, n)``: a view, inputs the slowest axis in memory.

    The fuzzy engine and :func:`clip_inputs` read inputs column by column, so this layout
    saves them a transpose; the values are those of any other layout.
    """
    view: FloatArray = columns.T.reshape((*batch, columns.shape[0]))
    return view


def _input_columns(inputs: FloatArray) -> FloatArray:
    """Inputs ``(..., n)`` as ``(n, N)`` rows, one per input: a view where the layout allows, else a copy.

    Example:
        >>> x = pass_inputs_many(np.zeros((1, 2)), np.ones((1, 3, 2)), np.zeros((1, 0, 2)), (7.5, 0))
        >>> cols = _input_columns(x)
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
    kf = _check_apollonius_k(k)
    a_ = _points(a, "a")  # (2,) or one passer per receiver, broadcasting against b
    b_ = _points(b, "b")
    ab = b_ - a_
    inv = 1.0 / (kf * kf - 1.0)
    centre: FloatArray = b_ + ab * inv
    radius: FloatArray = np.hypot(ab[..., 0], ab[..., 1]) * (kf * inv)
    return centre, radius


@lru_cache(maxsize=16)
def _ring_offsets(radii: int, angles: int) -> FloatArray:
    """Unit-disk offsets ``(r / n_r)(cos a, sin a)``, radius-major, shape ``(n_r * n_a, 2)``."""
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
    c2 = _disk_candidates(_points(a, "a"), _points(b, "b"), _check_apollonius_k(k), int(radii), int(angles))[
        0
    ]
    return np.ascontiguousarray(_coordinates_last(c2))


def _coordinates_last(c2: FloatArray) -> FloatArray:
    """Coordinate-major points (2, ...) as a view of shape (..., 2)."""
    view: FloatArray = c2.transpose((*range(1, c2.ndim), 0))
    return view


def _disk_candidates(
    a: FloatArray, b: FloatArray, k: float, radii: int, angles: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`candidate_points` of checked arguments, coordinate-major, and the disks.

    Returns:
        ``(candidates (2, ..., 2 + radii * angles), centre (..., 2), radius (...,))``: x of
        every candidate, then y, each contiguous (what the planner's kernels read).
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
    """:func:`_ring_offsets` transposed: ``(2, n_r * n_a)``, x then y."""
    offsets: FloatArray = np.ascontiguousarray(_ring_offsets(radii, angles).T)
    offsets.flags.writeable = False
    return offsets


def _inside(c2: FloatArray, length: float, width: float) -> BoolArray:
    """:func:`inside_field` (no margin) of coordinate-major points (2, ...)."""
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
    p = _points(points, "points")
    hx = 0.5 * float(length) - float(margin)
    hy = 0.5 * float(width) - float(margin)
    result: BoolArray = (np.abs(p[..., 0]) <= hx) & (np.abs(p[..., 1]) <= hy)
    return result
