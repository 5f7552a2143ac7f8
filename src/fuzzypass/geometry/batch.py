"""The pass batch: passes of many scenes as coordinate-major arrays, and the checks of their shapes.

:class:`PassBatch` holds ``S`` scenes of ``P`` pass points each against their
opponents, with the products every danger kernel reads (``AC``, ``|AC|^2``,
``AO``); :mod:`fuzzypass.geometry.inputs` and :mod:`fuzzypass.timing` compute
the inputs from it. The ``as_*`` functions turn array-likes into float arrays
of the shapes the kernels take, naming the argument when one is wrong.

Example:
    >>> p = PassBatch([0.0, 0.0], [[3.0, 4.0]], [[1.5, 2.0]])
    >>> p.l2.tolist(), [x.tolist() for x in p.dot_cross()]
    ([[25.0]], [[[[12.5]]], [[[0.0]]]])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.util import FloatArray

__all__ = ["CHUNK_PAIRS", "PassBatch", "as_opponents", "as_point", "as_points", "checked_many"]

#: Opponent-by-pass-point pairs per chunk of :func:`~fuzzypass.geometry.pass_inputs_many` (batches of
#: scenes): the temporaries of a chunk stay in the cache.
CHUNK_PAIRS = 1 << 14


#: One scene's products go through BLAS from this many opponent-by-point pairs up to CHUNK_PAIRS (a
#: frame of a large team: measured faster there, and slower on grade maps' larger sets).
_BLAS_ABOVE = 3000


def as_points(x: ArrayLike, name: str) -> FloatArray:
    """``x`` as float points of shape ``(..., 2)``; a ``ValueError`` naming ``name`` otherwise.

    Example:
        >>> as_points([[1, 2], [3, 4]], "c").shape
        (2, 2)
    """
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim < 1 or arr.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2), got {arr.shape}")
    return arr


def as_point(x: ArrayLike, name: str) -> FloatArray:
    """``x`` as one float point of shape ``(2,)``; a ``ValueError`` naming ``name`` otherwise.

    Example:
        >>> as_point((7.5, 0), "goal")
        array([7.5, 0. ])
    """
    arr = np.asarray(x, dtype=np.float64)
    if arr.shape != (2,):
        raise ValueError(f"{name} must have shape (2,), got {arr.shape}")
    return arr


def as_opponents(x: ArrayLike) -> FloatArray:
    """``x`` as opponents of shape ``(m, 2)`` (``m`` may be 0: any empty input).

    Example:
        >>> as_opponents([]).shape
        (0, 2)
    """
    arr = np.asarray(x, dtype=np.float64)
    if arr.size == 0:
        return arr.reshape(0, 2)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"o must have shape (m, 2), got {arr.shape}")
    return arr


def checked_many(a: ArrayLike, c: ArrayLike, o: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Passers (S, 2), points (S, ..., 2) and opponents (S, m, 2) as float arrays, shapes checked.

    Example:
        >>> [x.shape for x in checked_many([[0, 0]], [[[1, 1], [2, 2]]], [])]
        [(1, 2), (1, 2, 2), (1, 0, 2)]
    """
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


class PassBatch:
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
        a_ = as_point(a, "a")
        c_ = as_points(c, "c")
        self._fill(a_[None], c_.reshape(1, -1, 2), as_opponents(o)[None], c_.shape[:-1])

    @classmethod
    def many(cls, a: ArrayLike, c: ArrayLike, o: ArrayLike) -> PassBatch:
        """Passes of ``S`` scenes at once: passers (S, 2), points (S, ..., 2), opponents (S, m, 2)."""
        return cls.of_checked(*checked_many(a, c, o))

    @classmethod
    def of_checked(cls, a: FloatArray, c: FloatArray, o: FloatArray) -> PassBatch:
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
        return self.c.shape[1] == 1 and _BLAS_ABOVE <= self.o.shape[1] * self.l2.size <= CHUNK_PAIRS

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
