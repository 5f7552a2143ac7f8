"""MATLAB-named membership functions over numpy arrays.

Every function takes ``x`` of any shape and a parameter sequence in MATLAB's
order, and returns degrees of the same shape. ``NaN`` in gives ``NaN`` out.
Shoulders (``a == b`` in ``trimf`` / ``trapmf``) are accepted: the flat side
is 1 from the shared point on.

Look a function up by its ``.fis`` name with :data:`MEMBERSHIP`:

    >>> import numpy as np
    >>> MEMBERSHIP["trimf"](np.array([0.0, 2.5, 5.0, 7.5, 10.0]), (0, 5, 10))
    array([0. , 0.5, 1. , 0.5, 0. ])
    >>> MEMBERSHIP["trapmf"](np.array([-1.0, 0.0, 1.0, 4.0, np.nan]), (0, 0, 1, 3))
    array([ 0.,  1.,  1.,  0., nan])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "MEMBERSHIP",
    "MEMBERSHIP_OCTAVE",
    "dsigmf",
    "dsigmf_clipped",
    "evaluate_term",
    "gauss2mf",
    "gaussmf",
    "gbellmf",
    "pimf",
    "psigmf",
    "sigmf",
    "smf",
    "trapmf",
    "trimf",
    "zmf",
]

FloatArray = NDArray[np.float64]
Params = Sequence[float | FloatArray]


def _nan_through(x: FloatArray, y: FloatArray) -> FloatArray:
    return np.where(np.isnan(x), np.nan, y)


def _f(v: float | FloatArray) -> FloatArray:
    return np.asarray(v, dtype=float)


def _rising(x: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """0 left of ``a``, linear to 1 at ``b``, 1 from ``b`` on (a step at ``a`` if ``a == b``)."""
    with np.errstate(all="ignore"):
        ramp = np.clip((x - a) / (b - a), 0.0, 1.0)
    return np.where(a == b, np.where(x >= a, 1.0, 0.0), ramp)


def _falling(x: FloatArray, c: FloatArray, d: FloatArray) -> FloatArray:
    """1 up to ``c``, linear to 0 at ``d``, 0 after ``d`` (a step at ``d`` if ``c == d``)."""
    with np.errstate(all="ignore"):
        ramp = np.clip((d - x) / (d - c), 0.0, 1.0)
    return np.where(c == d, np.where(x <= d, 1.0, 0.0), ramp)


def trimf(x: FloatArray, p: Params) -> FloatArray:
    """Triangle ``[a b c]``: 0 at ``a``, 1 at ``b``, 0 at ``c``.

    Parameters may be arrays broadcasting against ``x`` (one set per column),
    which is how the engine evaluates all sets of a kind at once.

    Args:
        x: Points, any shape.
        p: ``(a, b, c)`` with ``a <= b <= c``.

    Returns:
        Degrees, ``x`` broadcast with the parameters.

    Example:
        >>> trimf(np.array([1.0, 2.0]), (0, 2, 2))
        array([0.5, 1. ])
    """
    a, b, c = _f(p[0]), _f(p[1]), _f(p[2])
    x = _f(x)
    y = np.minimum(_rising(x, a, b), _falling(x, b, c))
    y = np.where((x < a) | (x > c), 0.0, y)
    return _nan_through(x, y)


def trapmf(x: FloatArray, p: Params) -> FloatArray:
    """Trapezoid ``[a b c d]``: rises on ``[a, b]``, 1 on ``[b, c]``, falls on ``[c, d]``.

    Example:
        >>> trapmf(np.array([0.5, 2.0, 4.0]), (0, 1, 3, 5))
        array([0.5, 1. , 0.5])
    """
    a, b, c, d = _f(p[0]), _f(p[1]), _f(p[2]), _f(p[3])
    x = _f(x)
    return _nan_through(x, np.minimum(_rising(x, a, b), _falling(x, c, d)))


def gaussmf(x: FloatArray, p: Params) -> FloatArray:
    """Gaussian ``[sigma c]``: ``exp(-(x - c)^2 / (2 sigma^2))``.

    Example:
        >>> gaussmf(np.array([0.0, 1.0]), (1, 0)).round(6)
        array([1.      , 0.606531])
    """
    sigma, c = _f(p[0]), _f(p[1])
    x = _f(x)
    with np.errstate(all="ignore"):
        # The tools' formula; where its quotient is 0/0 or inf/inf (extreme sigma or
        # distance), the same value computed as exp(-z^2 / 2) with z = (x - c) / sigma.
        y = np.exp(-((x - c) ** 2) / (2.0 * sigma**2))
        lost = np.isnan(y) & ~np.isnan(x)
        if np.any(lost):
            z = (x - c) / sigma
            y = np.where(lost, np.exp(-(z * z) / 2.0), y)
        # x == c is 1 even for a vanishing sigma.
        return np.where(x == c, 1.0, y)


def gauss2mf(x: FloatArray, p: Params) -> FloatArray:
    """Two-sided Gaussian ``[s1 c1 s2 c2]``: left half of one, 1 between, right half of the other.

    Example:
        >>> gauss2mf(np.array([0.0, 1.5, 3.0]), (1, 1, 1, 2)).round(6)
        array([0.606531, 1.      , 0.606531])
    """
    s1, c1, s2, c2 = _f(p[0]), _f(p[1]), _f(p[2]), _f(p[3])
    x = _f(x)
    left = np.where(x <= c1, gaussmf(x, (s1, c1)), 1.0)
    right = np.where(x >= c2, gaussmf(x, (s2, c2)), 1.0)
    return _nan_through(x, left * right)


def gbellmf(x: FloatArray, p: Params) -> FloatArray:
    """Generalised bell ``[a b c]``: ``1 / (1 + |(x - c) / a|^(2b))``.

    Example:
        >>> gbellmf(np.array([0.0, 1.0, 2.0]), (1, 2, 0))
        array([1.        , 0.5       , 0.05882353])
    """
    a, b, c = _f(p[0]), _f(p[1]), _f(p[2])
    x = _f(x)
    with np.errstate(all="ignore"):
        return np.asarray(1.0 / (1.0 + np.abs((x - c) / a) ** (2.0 * b)), dtype=float)


def sigmf(x: FloatArray, p: Params) -> FloatArray:
    """Sigmoid ``[a c]``: ``1 / (1 + exp(-a (x - c)))``.

    Example:
        >>> sigmf(np.array([0.0, 1.0]), (2, 0)).round(6)
        array([0.5     , 0.880797])
    """
    a, c = _f(p[0]), _f(p[1])
    x = _f(x)
    with np.errstate(all="ignore"):
        return np.asarray(1.0 / (1.0 + np.exp(-a * (x - c))), dtype=float)


def dsigmf(x: FloatArray, p: Params) -> FloatArray:
    """Difference of two sigmoids ``[a1 c1 a2 c2]``: ``|sigmf(a1, c1) - sigmf(a2, c2)|``.

    Example:
        >>> dsigmf(np.array([5.0]), (5, 2, 5, 7)).round(6)
        array([0.99995])
    """
    return np.abs(sigmf(x, (p[0], p[1])) - sigmf(x, (p[2], p[3])))


def dsigmf_clipped(x: FloatArray, p: Params) -> FloatArray:
    """GNU Octave's ``dsigmf``: ``sigmf(a1, c1) - sigmf(a2, c2)`` clipped to ``[0, 1]``.

    Octave's fuzzy-logic-toolkit 0.4.6 computes ``max(0, min(1, s1 - s2))`` where
    MATLAB and fuzzylite take ``|s1 - s2|``; they differ where ``s2 > s1`` (e.g.
    ``c1 > c2``). Used in ``octave`` mode.

    Example:
        >>> dsigmf_clipped(np.array([5.0]), (5, 2, 5, 7)).round(6)
        array([0.99995])
        >>> x, p = np.array([2.0]), (2, 2, 1, -2)
        >>> float(dsigmf_clipped(x, p)[0]), round(float(dsigmf(x, p)[0]), 6)
        (0.0, 0.482014)
    """
    return np.clip(sigmf(x, (p[0], p[1])) - sigmf(x, (p[2], p[3])), 0.0, 1.0)


def psigmf(x: FloatArray, p: Params) -> FloatArray:
    """Product of two sigmoids ``[a1 c1 a2 c2]``.

    Example:
        >>> psigmf(np.array([5.0]), (2, 3, -5, 8)).round(6)
        array([0.982013])
    """
    return sigmf(x, (p[0], p[1])) * sigmf(x, (p[2], p[3]))


def _spline(x: FloatArray, p: Params, rising: bool) -> FloatArray:
    """The S-shaped (``rising``) or Z-shaped spline ``[a b]`` of :func:`smf` and :func:`zmf`."""
    a, b = _f(p[0]), _f(p[1])
    x = _f(x)
    mid = (a + b) / 2.0
    with np.errstate(all="ignore"):
        left = 2.0 * ((x - a) / (b - a)) ** 2
        right = 2.0 * ((x - b) / (b - a)) ** 2
    if rising:
        y = np.where(x <= mid, left, 1.0 - right)
        y = np.where(x <= a, 0.0, np.where(x >= b, 1.0, y))
        y = np.where(a >= b, np.where(x >= mid, 1.0, 0.0), y)
    else:
        y = np.where(x <= mid, 1.0 - left, right)
        y = np.where(x <= a, 1.0, np.where(x >= b, 0.0, y))
        y = np.where(a >= b, np.where(x <= mid, 1.0, 0.0), y)
    return _nan_through(x, y)


def smf(x: FloatArray, p: Params) -> FloatArray:
    """S-shaped spline ``[a b]``: 0 up to ``a``, 1 from ``b`` on (a step at the midpoint if ``a >= b``).

    Example:
        >>> smf(np.array([0.0, 0.25, 0.5, 0.75, 1.0]), (0, 1))
        array([0.   , 0.125, 0.5  , 0.875, 1.   ])
    """
    return _spline(x, p, rising=True)


def zmf(x: FloatArray, p: Params) -> FloatArray:
    """Z-shaped spline ``[a b]``: 1 up to ``a``, 0 from ``b`` on.

    Example:
        >>> zmf(np.array([0.0, 0.25, 0.5, 0.75, 1.0]), (0, 1))
        array([1.   , 0.875, 0.5  , 0.125, 0.   ])
    """
    return _spline(x, p, rising=False)


def pimf(x: FloatArray, p: Params) -> FloatArray:
    """Pi-shaped ``[a b c d]``: ``smf(a, b) * zmf(c, d)``.

    Example:
        >>> pimf(np.array([0.5, 2.0, 3.5]), (0, 1, 3, 4))
        array([0.5, 1. , 0.5])
    """
    return smf(x, (p[0], p[1])) * zmf(x, (p[2], p[3]))


#: Membership functions of input and Mamdani output sets, by MATLAB name.
MEMBERSHIP: dict[str, Callable[[FloatArray, Params], FloatArray]] = {
    "trimf": trimf,
    "trapmf": trapmf,
    "gaussmf": gaussmf,
    "gauss2mf": gauss2mf,
    "gbellmf": gbellmf,
    "sigmf": sigmf,
    "dsigmf": dsigmf,
    "psigmf": psigmf,
    "smf": smf,
    "zmf": zmf,
    "pimf": pimf,
}

#: The membership functions as GNU Octave's fuzzy-logic-toolkit 0.4.6 computes them:
#: the same as :data:`MEMBERSHIP` except ``dsigmf`` (see :func:`dsigmf_clipped`).
#: Its ``smf``, ``zmf``, ``pimf`` (piecewise, for ``a < b <= c < d``) and ``gauss2mf``
#: formulas were checked to be the ones above.
MEMBERSHIP_OCTAVE: dict[str, Callable[[FloatArray, Params], FloatArray]] = {
    **MEMBERSHIP,
    "dsigmf": dsigmf_clipped,
}


def evaluate_term(kind: str, params: Params, x: FloatArray) -> FloatArray:
    """Degree of membership of ``x`` in the set ``kind(params)``.

    Sugeno output kinds are evaluated on the inputs instead: ``constant``
    ignores ``x``; ``linear [a1 .. an c]`` takes ``x`` of shape (..., n).

    Args:
        kind: MATLAB name.
        params: Parameters in MATLAB order.
        x: Points (for ``linear``: input rows, shape (..., n)).

    Returns:
        Degrees (or Sugeno output values), shape of ``x`` (``linear``: ``x.shape[:-1]``).

    Example:
        >>> evaluate_term("linear", (1, 2, 3), np.array([[1.0, 1.0]]))
        array([6.])
    """
    x = np.asarray(x, dtype=float)
    if kind == "constant":
        return np.full(x.shape, float(params[0]))
    if kind == "linear":
        coef = np.asarray(params, dtype=float)
        return np.asarray(x @ coef[:-1] + coef[-1], dtype=float)
    try:
        fn = MEMBERSHIP[kind]
    except KeyError:
        raise ValueError(f"unknown membership function {kind!r}") from None
    return fn(x, params)
