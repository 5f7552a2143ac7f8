"""T-norms and s-norms by their ``.fis`` names: the registry, pairwise and reduced along an axis.

:data:`NORMS` holds one :class:`Norm` record per name: its kind, pairwise and
n-ary forms, identity element, and what GNU Octave and fuzzylite do with it.

MATLAB names (``min``, ``prod``, ``max``, ``probor``, ``sum``) and GNU Octave's
extra names (``algebraic_product``, ``algebraic_sum``, ``bounded_*``,
``drastic_*``, ``einstein_*``, ``hamacher_*``) are accepted.

What the tools do with these names (established by running them, recorded in
each :class:`Norm`): Octave's toolkit has every one of its names but no
``probor`` (``algebraic_sum`` is its name for it) and evaluates the drastic
norms over a whole vector at once (see :func:`reduce_norm`). fuzzylite 6's
``.fis`` importer maps ``min``, ``prod``, ``max``, ``probor``, ``sum`` to its
Minimum, AlgebraicProduct, Maximum, AlgebraicSum and UnboundedSum, the
``bounded_*``, ``drastic_*``, ``einstein_*`` and ``hamacher_*`` names to its
norms of those names (folded pairwise, with its 1e-6 tolerance), and rejects
``algebraic_product`` and ``algebraic_sum``.

Example:
    >>> import numpy as np
    >>> a = np.array([[0.2, 0.5], [1.0, 0.4]])
    >>> reduce_norm("min", a, axis=1)
    array([0.2, 0.4])
    >>> reduce_norm("probor", a, axis=1)
    array([0.6, 1. ])
    >>> binary_norm("einstein_product", np.array([0.5]), np.array([0.5]))
    array([0.2])
    >>> NORMS["probor"].kind, NORMS["probor"].identity, NORMS["probor"].fuzzylite
    ('s', 0.0, 'AlgebraicSum')
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

import numpy as np

from fuzzypass.util import FloatArray

__all__ = ["NORMS", "T_NORM_NAMES", "Norm", "binary_norm", "identity", "reduce_norm"]

#: ``f(a, b)``: the norm elementwise on two broadcastable arrays.
Binary = Callable[[FloatArray, FloatArray], FloatArray]
#: ``f(a, b, tolerance)``: the same, comparing with fuzzylite's tolerance.
Tolerant = Callable[[FloatArray, FloatArray, float], FloatArray]
#: ``f(x, axis)``: the n-ary norm along one axis.
Reduction = Callable[[FloatArray, int], FloatArray]


# -- pairwise forms


def _bounded_difference(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.maximum(0.0, a + b - 1.0)


def _einstein_product(a: FloatArray, b: FloatArray) -> FloatArray:
    return a * b / (2.0 - (a + b - a * b))


def _hamacher_product(a: FloatArray, b: FloatArray) -> FloatArray:
    den = a + b - a * b
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den == 0.0, 0.0, a * b / den)


def _drastic_product(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.where(np.maximum(a, b) == 1.0, np.minimum(a, b), 0.0)


def _probor(a: FloatArray, b: FloatArray) -> FloatArray:
    return a + b - a * b


def _bounded_sum(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.minimum(1.0, a + b)


def _einstein_sum(a: FloatArray, b: FloatArray) -> FloatArray:
    return (a + b) / (1.0 + a * b)


def _hamacher_sum(a: FloatArray, b: FloatArray) -> FloatArray:
    ab = a * b
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ab == 1.0, 1.0, (a + b - 2.0 * ab) / (1.0 - ab))


def _drastic_sum(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.where(np.minimum(a, b) == 0.0, np.maximum(a, b), 1.0)


# -- fuzzylite's tolerant forms. It compares with a tolerance (Op::isEq: |a - b| < tol);
# established with its CLI for the drastic norms (a degree of 1 - 1.3e-8 counts as 1).
# Its Hamacher norms test a + b == 0 and a * b == 1 the same way.


def _drastic_product_tolerant(a: FloatArray, b: FloatArray, tol: float) -> FloatArray:
    return np.where(np.abs(np.maximum(a, b) - 1.0) < tol, np.minimum(a, b), 0.0)


def _drastic_sum_tolerant(a: FloatArray, b: FloatArray, tol: float) -> FloatArray:
    return np.where(np.abs(np.minimum(a, b)) < tol, np.maximum(a, b), 1.0)


def _hamacher_product_tolerant(a: FloatArray, b: FloatArray, tol: float) -> FloatArray:
    with np.errstate(divide="ignore", invalid="ignore"):
        den = a + b - a * b
        return np.where(np.abs(a + b) < tol, 0.0, a * b / den)


def _hamacher_sum_tolerant(a: FloatArray, b: FloatArray, tol: float) -> FloatArray:
    with np.errstate(divide="ignore", invalid="ignore"):
        ab = a * b
        return np.where(np.abs(ab - 1.0) < tol, 1.0, (a + b - 2.0 * ab) / (1.0 - ab))


# -- n-ary forms: numpy reductions equal (in exact arithmetic) to folding the pairwise form


def _min(x: FloatArray, axis: int) -> FloatArray:
    return np.asarray(np.min(x, axis=axis, initial=1.0), dtype=np.float64)


def _max(x: FloatArray, axis: int) -> FloatArray:
    return np.asarray(np.max(x, axis=axis, initial=0.0), dtype=np.float64)


def _prod(x: FloatArray, axis: int) -> FloatArray:
    return np.asarray(np.prod(x, axis=axis), dtype=np.float64)


def _sum(x: FloatArray, axis: int) -> FloatArray:
    return np.asarray(np.sum(x, axis=axis), dtype=np.float64)


def _probor_n(x: FloatArray, axis: int) -> FloatArray:
    return np.asarray(1.0 - np.prod(1.0 - x, axis=axis), dtype=np.float64)


def _bounded_sum_n(x: FloatArray, axis: int) -> FloatArray:
    return np.asarray(np.minimum(1.0, np.sum(x, axis=axis)), dtype=np.float64)


def _bounded_difference_n(x: FloatArray, axis: int) -> FloatArray:
    n = x.shape[axis]
    return np.asarray(np.maximum(0.0, np.sum(x, axis=axis) - (n - 1)), dtype=np.float64)


# -- GNU Octave's n-ary drastic norms: not a fold (drastic_product of a vector is its
# minimum when its maximum is 1, else 0). NaN marks a missing operand (a don't-care
# antecedent) in Octave's vector forms.


def _extremes(x: FloatArray, axis: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    hi = np.fmax.reduce(x, axis=axis, initial=-np.inf)
    lo = np.fmin.reduce(x, axis=axis, initial=np.inf)
    return hi, lo, np.isinf(hi)


def _octave_drastic_product(x: FloatArray, axis: int) -> FloatArray:
    hi, lo, empty = _extremes(x, axis)
    return np.where(empty, 1.0, np.where(hi == 1.0, lo, 0.0))


def _octave_drastic_sum(x: FloatArray, axis: int) -> FloatArray:
    hi, lo, empty = _extremes(x, axis)
    return np.where(empty, 0.0, np.where(lo == 0.0, hi, 1.0))


@dataclass(frozen=True)
class Norm:
    """Everything about one norm name of ``AndMethod``, ``OrMethod``, ``ImpMethod`` or ``AggMethod``.

    Attributes:
        name: The ``.fis`` name.
        kind: ``"t"`` (a t-norm: ``AndMethod``, ``ImpMethod``), ``"s"`` (an
            s-norm: ``OrMethod``, ``AggMethod``) or ``"sum"`` (the unbounded
            sum: ``AggMethod`` only).
        pairwise: The norm of two broadcastable arrays, elementwise.
        description: The formula, for two degrees ``a`` and ``b``.
        fuzzylite: The norm that fuzzylite 6's ``.fis`` importer maps the name
            to; ``None``: it rejects the name.
        reduction: The n-ary norm along an axis, a numpy reduction equal (in
            exact arithmetic) to folding ``pairwise`` from :attr:`identity`;
            ``None``: :func:`reduce_norm` folds ``pairwise``.
        tolerant: fuzzylite's pairwise form, which compares with its tolerance
            (``f(a, b, tolerance)``); ``None`` where it compares nothing.
        octave_reduction: GNU Octave's n-ary form where it is not a fold (the
            drastic norms; NaN marks a missing operand); ``None`` otherwise.
        matlab: One of MATLAB's own names (``min``, ``prod``, ``max``,
            ``probor``, ``sum``); the others are GNU Octave's.
        octave: GNU Octave's fuzzy-logic-toolkit accepts the name.

    Example:
        >>> n = NORMS["einstein_sum"]
        >>> n.kind, n.identity, n.reduction is None, n.fuzzylite
        ('s', 0.0, True, 'EinsteinSum')
    """

    name: str
    kind: Literal["t", "s", "sum"]
    pairwise: Binary
    description: str
    fuzzylite: str | None
    reduction: Reduction | None = None
    tolerant: Tolerant | None = None
    octave_reduction: Reduction | None = None
    matlab: bool = False
    octave: bool = True

    @property
    def identity(self) -> float:
        """The neutral element: 1 for t-norms, 0 for s-norms and the sum."""
        return 1.0 if self.kind == "t" else 0.0


#: Every norm name, by name, in the order messages list them (t-norms, s-norms, ``sum``).
NORMS: Mapping[str, Norm] = MappingProxyType(
    {
        n.name: n
        for n in (
            Norm("min", "t", np.minimum, "min(a, b)", "Minimum", reduction=_min, matlab=True),
            Norm("prod", "t", np.multiply, "a * b", "AlgebraicProduct", reduction=_prod, matlab=True),
            Norm("algebraic_product", "t", np.multiply, "a * b", None, reduction=_prod),
            Norm(
                "bounded_difference", "t", _bounded_difference, "max(0, a + b - 1)", "BoundedDifference",
                reduction=_bounded_difference_n,
            ),
            Norm(
                "drastic_product", "t", _drastic_product, "min(a, b) where max(a, b) == 1, else 0",
                "DrasticProduct", tolerant=_drastic_product_tolerant,
                octave_reduction=_octave_drastic_product,
            ),
            Norm("einstein_product", "t", _einstein_product, "a b / (2 - (a + b - a b))", "EinsteinProduct"),
            Norm(
                "hamacher_product", "t", _hamacher_product, "a b / (a + b - a b), 0 where a + b == 0",
                "HamacherProduct", tolerant=_hamacher_product_tolerant,
            ),
            Norm("max", "s", np.maximum, "max(a, b)", "Maximum", reduction=_max, matlab=True),
            Norm(
                "probor", "s", _probor, "a + b - a b", "AlgebraicSum", reduction=_probor_n, matlab=True,
                octave=False,
            ),
            Norm("algebraic_sum", "s", _probor, "a + b - a b", None, reduction=_probor_n),
            Norm("bounded_sum", "s", _bounded_sum, "min(1, a + b)", "BoundedSum", reduction=_bounded_sum_n),
            Norm(
                "drastic_sum", "s", _drastic_sum, "max(a, b) where min(a, b) == 0, else 1", "DrasticSum",
                tolerant=_drastic_sum_tolerant, octave_reduction=_octave_drastic_sum,
            ),
            Norm("einstein_sum", "s", _einstein_sum, "(a + b) / (1 + a b)", "EinsteinSum"),
            Norm(
                "hamacher_sum", "s", _hamacher_sum, "(a + b - 2 a b) / (1 - a b), 1 where a b == 1",
                "HamacherSum", tolerant=_hamacher_sum_tolerant,
            ),
            Norm("sum", "sum", np.add, "a + b", "UnboundedSum", reduction=_sum, matlab=True),
        )
    }
)  # fmt: skip

#: Names of the t-norms (``AndMethod`` / ``ImpMethod`` values); the rest are s-norms and ``sum``.
T_NORM_NAMES = frozenset(n.name for n in NORMS.values() if n.kind == "t")


def _norm(name: str) -> Norm:
    try:
        return NORMS[name]
    except KeyError:
        raise ValueError(f"unknown norm {name!r}") from None


def identity(name: str) -> float:
    """The neutral element: 1 for t-norms, 0 for s-norms and ``sum``.

    Raises:
        ValueError: ``name`` is not in :data:`NORMS`.

    Example:
        >>> identity("prod"), identity("sum")
        (1.0, 0.0)
    """
    return _norm(name).identity


def binary_norm(name: str, a: FloatArray, b: FloatArray, *, tolerance: float = 0.0) -> FloatArray:
    """Apply the norm ``name`` elementwise to broadcastable ``a`` and ``b``.

    With a ``tolerance`` (fuzzylite's 1e-6), the drastic and Hamacher norms take
    values within it of 0 or 1 as 0 or 1, as fuzzylite does:

        >>> binary_norm("drastic_product", np.array([0.5]), np.array([1 - 1e-8]))
        array([0.])
        >>> binary_norm("drastic_product", np.array([0.5]), np.array([1 - 1e-8]), tolerance=1e-6)
        array([0.5])
    """
    norm = _norm(name)
    if tolerance > 0.0 and norm.tolerant is not None:
        return np.asarray(norm.tolerant(a, b, tolerance), dtype=float)
    return np.asarray(norm.pairwise(a, b), dtype=float)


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

    Example:
        >>> x = np.array([[0.5, 1.0, 0.5]])
        >>> reduce_norm("drastic_product", x, 1), reduce_norm("drastic_product", x, 1, octave_drastic=True)
        (array([0.]), array([0.5]))
    """
    norm = _norm(name)
    if octave_drastic and norm.octave_reduction is not None:
        return norm.octave_reduction(x, axis)
    if norm.reduction is not None:
        return norm.reduction(x, axis)
    moved = np.moveaxis(x, axis, 0)
    acc = np.full(moved.shape[1:], norm.identity)
    for sl in moved:  # a short axis: inputs of a rule or rules at a point
        acc = binary_norm(name, acc, sl, tolerance=tolerance)
    return acc
