"""T-norms and s-norms by their ``.fis`` names, pairwise and reduced along an axis.

MATLAB names (``min``, ``prod``, ``max``, ``probor``, ``sum``) and GNU Octave's
extra names (``algebraic_product``, ``algebraic_sum``, ``bounded_*``,
``drastic_*``, ``einstein_*``, ``hamacher_*``) are accepted.

What the tools do with these names (established by running them): Octave's
toolkit has every one of its names but no ``probor`` (``algebraic_sum`` is its
name for it) and evaluates the drastic norms over a whole vector at once (see
:func:`reduce_norm`). fuzzylite 6's ``.fis`` importer maps ``min``, ``prod``,
``max``, ``probor``, ``sum`` to its Minimum, AlgebraicProduct, Maximum,
AlgebraicSum and UnboundedSum, the ``bounded_*``, ``drastic_*``,
``einstein_*`` and ``hamacher_*`` names to its norms of those names (folded
pairwise, with its 1e-6 tolerance), and rejects ``algebraic_product`` and
``algebraic_sum``.

Example:
    >>> import numpy as np
    >>> a = np.array([[0.2, 0.5], [1.0, 0.4]])
    >>> reduce_norm("min", a, axis=1)
    array([0.2, 0.4])
    >>> reduce_norm("probor", a, axis=1)
    array([0.6, 1. ])
    >>> binary_norm("einstein_product", np.array([0.5]), np.array([0.5]))
    array([0.2])
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from fuzzypass.fuzzy.system import AND_METHODS

__all__ = ["T_NORM_NAMES", "binary_norm", "identity", "reduce_norm"]

FloatArray = NDArray[np.float64]
Binary = Callable[[FloatArray, FloatArray], FloatArray]

#: Names of the t-norms (``AndMethod`` / ``ImpMethod`` values); the rest are s-norms.
T_NORM_NAMES = frozenset(AND_METHODS)


def _hamacher_product(a: FloatArray, b: FloatArray) -> FloatArray:
    den = a + b - a * b
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den == 0.0, 0.0, a * b / den)


def _hamacher_sum(a: FloatArray, b: FloatArray) -> FloatArray:
    ab = a * b
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ab == 1.0, 1.0, (a + b - 2.0 * ab) / (1.0 - ab))


def _drastic_product(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.where(np.maximum(a, b) == 1.0, np.minimum(a, b), 0.0)


def _drastic_sum(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.where(np.minimum(a, b) == 0.0, np.maximum(a, b), 1.0)


# fuzzylite compares with a tolerance (Op::isEq: |a - b| < tol); established with its CLI
# for the drastic norms (a degree of 1 - 1.3e-8 counts as 1). Its Hamacher norms test
# a + b == 0 and a * b == 1 the same way.
def _tolerant(name: str, a: FloatArray, b: FloatArray, tol: float) -> FloatArray | None:
    if name == "drastic_product":
        return np.where(np.abs(np.maximum(a, b) - 1.0) < tol, np.minimum(a, b), 0.0)
    if name == "drastic_sum":
        return np.where(np.abs(np.minimum(a, b)) < tol, np.maximum(a, b), 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        if name == "hamacher_product":
            den = a + b - a * b
            return np.where(np.abs(a + b) < tol, 0.0, a * b / den)
        if name == "hamacher_sum":
            ab = a * b
            return np.where(np.abs(ab - 1.0) < tol, 1.0, (a + b - 2.0 * ab) / (1.0 - ab))
    return None


_BINARY: dict[str, Binary] = {
    "min": np.minimum,
    "prod": np.multiply,
    "algebraic_product": np.multiply,
    "bounded_difference": lambda a, b: np.maximum(0.0, a + b - 1.0),
    "drastic_product": _drastic_product,
    "einstein_product": lambda a, b: a * b / (2.0 - (a + b - a * b)),
    "hamacher_product": _hamacher_product,
    "max": np.maximum,
    "probor": lambda a, b: a + b - a * b,
    "algebraic_sum": lambda a, b: a + b - a * b,
    "bounded_sum": lambda a, b: np.minimum(1.0, a + b),
    "drastic_sum": _drastic_sum,
    "einstein_sum": lambda a, b: (a + b) / (1.0 + a * b),
    "hamacher_sum": _hamacher_sum,
    "sum": np.add,
}


def identity(name: str) -> float:
    """The neutral element: 1 for t-norms, 0 for s-norms and ``sum``."""
    return 1.0 if name in T_NORM_NAMES else 0.0


def binary_norm(name: str, a: FloatArray, b: FloatArray, *, tolerance: float = 0.0) -> FloatArray:
    """Apply the norm ``name`` elementwise to broadcastable ``a`` and ``b``.

    With a ``tolerance`` (fuzzylite's 1e-6), the drastic and Hamacher norms take
    values within it of 0 or 1 as 0 or 1, as fuzzylite does:

        >>> binary_norm("drastic_product", np.array([0.5]), np.array([1 - 1e-8]))
        array([0.])
        >>> binary_norm("drastic_product", np.array([0.5]), np.array([1 - 1e-8]), tolerance=1e-6)
        array([0.5])
    """
    try:
        fn = _BINARY[name]
    except KeyError:
        raise ValueError(f"unknown norm {name!r}") from None
    if tolerance > 0.0:
        out = _tolerant(name, a, b, tolerance)
        if out is not None:
            return np.asarray(out, dtype=float)
    return np.asarray(fn(a, b), dtype=float)


def reduce_norm(
    name: str, x: FloatArray, axis: int, *, octave_drastic: bool = False, tolerance: float = 0.0
) -> FloatArray:
    """Fold the norm ``name`` along ``axis`` (the n-ary operator).

    An empty axis gives the identity. ``octave_drastic`` uses GNU Octave's
    n-ary drastic norms (``drastic_product`` of a vector is its minimum when its
    maximum is 1, else 0), which differ from folding the binary norm; there a
    ``NaN`` entry is a missing operand.

    Args:
        name: Norm name.
        x: Degrees in ``[0, 1]``.
        axis: The axis to reduce.
        octave_drastic: See above.
        tolerance: Passed to :func:`binary_norm` when the norm is folded.

    Returns:
        ``x`` with ``axis`` removed.
    """
    if name == "min":
        return np.asarray(np.min(x, axis=axis, initial=1.0), dtype=np.float64)
    if name == "max":
        return np.asarray(np.max(x, axis=axis, initial=0.0), dtype=np.float64)
    if name in ("prod", "algebraic_product"):
        return np.asarray(np.prod(x, axis=axis), dtype=np.float64)
    if name == "sum":
        return np.asarray(np.sum(x, axis=axis), dtype=np.float64)
    if name in ("probor", "algebraic_sum"):
        return np.asarray(1.0 - np.prod(1.0 - x, axis=axis), dtype=np.float64)
    if name == "bounded_sum":
        return np.asarray(np.minimum(1.0, np.sum(x, axis=axis)), dtype=np.float64)
    if name == "bounded_difference":
        n = x.shape[axis]
        return np.asarray(np.maximum(0.0, np.sum(x, axis=axis) - (n - 1)), dtype=np.float64)
    if octave_drastic and name in ("drastic_product", "drastic_sum"):
        # NaN marks a missing operand (a don't-care antecedent) in Octave's vector forms.
        hi = np.fmax.reduce(x, axis=axis, initial=-np.inf)
        lo = np.fmin.reduce(x, axis=axis, initial=np.inf)
        empty = np.isinf(hi)
        if name == "drastic_product":
            return np.where(empty, 1.0, np.where(hi == 1.0, lo, 0.0))
        return np.where(empty, 0.0, np.where(lo == 0.0, hi, 1.0))
    moved = np.moveaxis(x, axis, 0)
    acc = np.full(moved.shape[1:], identity(name))
    for sl in moved:  # a short axis: inputs of a rule or rules at a point
        acc = binary_norm(name, acc, sl, tolerance=tolerance)
    return acc
