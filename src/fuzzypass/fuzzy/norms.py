"""T-norms and s-norms by their ``.fis`` names, pairwise and reduced along an axis.

MATLAB names (``min``, ``prod``, ``max``, ``probor``, ``sum``) and GNU Octave's
extra names (``algebraic_product``, ``algebraic_sum``, ``bounded_*``,
``drastic_*``, ``einstein_*``, ``hamacher_*``) are accepted.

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

__all__ = ["T_NORM_NAMES", "binary_norm", "identity", "reduce_norm"]

FloatArray = NDArray[np.float64]
Binary = Callable[[FloatArray, FloatArray], FloatArray]

T_NORM_NAMES = frozenset(
    {
        "min",
        "prod",
        "algebraic_product",
        "bounded_difference",
        "drastic_product",
        "einstein_product",
        "hamacher_product",
    }
)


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


def binary_norm(name: str, a: FloatArray, b: FloatArray) -> FloatArray:
    """Apply the norm ``name`` elementwise to broadcastable ``a`` and ``b``."""
    try:
        fn = _BINARY[name]
    except KeyError:
        raise ValueError(f"unknown norm {name!r}") from None
    return np.asarray(fn(a, b), dtype=float)


def reduce_norm(name: str, x: FloatArray, axis: int, *, octave_drastic: bool = False) -> FloatArray:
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

    Returns:
        ``x`` with ``axis`` removed.
    """
    if name == "min":
        return np.min(x, axis=axis, initial=1.0)
    if name == "max":
        return np.max(x, axis=axis, initial=0.0)
    if name in ("prod", "algebraic_product"):
        return np.prod(x, axis=axis)
    if name == "sum":
        return np.sum(x, axis=axis)
    if name in ("probor", "algebraic_sum"):
        return 1.0 - np.prod(1.0 - x, axis=axis)
    if name == "bounded_sum":
        return np.minimum(1.0, np.sum(x, axis=axis))
    if name == "bounded_difference":
        n = x.shape[axis]
        return np.maximum(0.0, np.sum(x, axis=axis) - (n - 1))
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
        acc = binary_norm(name, acc, sl)
    return acc
