"""MATLAB-named membership functions (and fuzzylite's own) over numpy arrays, and the registry of the kinds.

Every function takes ``x`` of any shape and a parameter sequence in MATLAB's
order, and returns degrees of the same shape. ``NaN`` in gives ``NaN`` out.
Shoulders (``a == b`` in ``trimf`` / ``trapmf``) are accepted: the flat side
is 1 from the shared point on.

:data:`MEMBERSHIP_KINDS` holds one :class:`MembershipKind` record per ``.fis``
set type (the 11 MATLAB membership functions, the Sugeno output types
``constant`` and ``linear``, and fuzzylite's ``concavemf``, ``cosinemf``,
``spikemf``, ``discretemf`` and ``semiellipsemf``, which only
``compat="fuzzylite"`` evaluates): its parameter count, the function as MATLAB
and as GNU Octave compute it, and where it is allowed. The parser, the system
checks and the engine all read it.

    >>> import numpy as np
    >>> MEMBERSHIP_KINDS["trimf"].function(np.array([0.0, 2.5, 5.0, 7.5, 10.0]), (0, 5, 10))
    array([0. , 0.5, 1. , 0.5, 0. ])
    >>> MEMBERSHIP_KINDS["trapmf"].params, MEMBERSHIP_KINDS["linear"].param_count(n_inputs=4)
    (4, 5)
    >>> MEMBERSHIP["trapmf"](np.array([-1.0, 0.0, 1.0, 4.0, np.nan]), (0, 0, 1, 3))
    array([ 0.,  1.,  1.,  0., nan])
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from fuzzypass.fuzzy.tsukamoto import FAR, ramp_trapezoid
from fuzzypass.util import FloatArray

__all__ = [
    "MEMBERSHIP",
    "MEMBERSHIP_KINDS",
    "MembershipFunction",
    "MembershipKind",
    "concave",
    "constant",
    "cosine",
    "discrete",
    "dsigmf",
    "dsigmf_clipped",
    "evaluate_term",
    "fuzzylite_trapezoid",
    "gauss2mf",
    "gaussmf",
    "gbellmf",
    "linear",
    "pimf",
    "psigmf",
    "semi_ellipse",
    "sigmf",
    "smf",
    "spike",
    "trapmf",
    "trimf",
    "zmf",
]

Params = Sequence[float | FloatArray]
#: A membership function: ``f(x, params)``, degrees of the points ``x``.
MembershipFunction = Callable[[FloatArray, Params], FloatArray]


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


def constant(x: FloatArray, p: Params) -> FloatArray:
    """Sugeno output ``[c]``: ``c`` wherever ``x`` is (it ignores the values).

    Example:
        >>> constant(np.array([1.0, 5.0]), (7.5,))
        array([7.5, 7.5])
    """
    return np.full(_f(x).shape, float(p[0]))


def linear(x: FloatArray, p: Params) -> FloatArray:
    """Sugeno output ``[a1 .. an c]`` of input rows ``x`` of shape (..., n): ``a1 x1 + .. + an xn + c``.

    Example:
        >>> linear(np.array([[1.0, 1.0], [0.0, 2.0]]), (1, 2, 3))
        array([6., 7.])
    """
    coef = np.asarray(p, dtype=float)
    return np.asarray(_f(x) @ coef[:-1] + coef[-1], dtype=float)


@dataclass(frozen=True)
class MembershipKind:
    """Everything about one kind of ``.fis`` set (the text after the set name in ``MF1='near':'trapmf',...``).

    Attributes:
        name: The MATLAB name, as ``.fis`` files write it.
        params: How many parameters it takes; ``None``: one per input and a
            constant (``linear``), see :meth:`param_count`.
        function: The function as MATLAB (and fuzzylite) compute it.
        octave_function: The function as GNU Octave's fuzzy-logic-toolkit 0.4.6
            computes it (``octave`` mode); the same as ``function`` except for
            ``dsigmf`` (see :func:`dsigmf_clipped`). Its ``smf``, ``zmf``,
            ``pimf`` (piecewise, for ``a < b <= c < d``) and ``gauss2mf``
            formulas were checked to be the ones here.
        description: The shape and its parameters, in words.
        sugeno: A Sugeno output kind: allowed in the outputs of a Sugeno system,
            and the only kinds allowed there. Its function gives the output
            value instead of a degree.
        fuzzylite: For fuzzylite's own kinds (``concavemf``, ``cosinemf``,
            ``spikemf``, ``discretemf``, ``semiellipsemf``), its FLL name: they are
            evaluated only in ``compat="fuzzylite"``; ``None`` for MATLAB's kinds.
        pairs: It takes any number of ``x y`` pairs (``params`` is the least
            number of values, one pair): ``discretemf``.

    Example:
        >>> k = MEMBERSHIP_KINDS["gaussmf"]
        >>> k.params, k.sugeno, k.description
        (2, False, 'Gaussian [sigma c]')
    """

    name: str
    params: int | None
    function: MembershipFunction
    octave_function: MembershipFunction
    description: str
    sugeno: bool = False
    fuzzylite: str | None = None
    pairs: bool = False

    @property
    def on_rows(self) -> bool:
        """Its function reads whole input rows (shape (..., n_inputs)), not points (``linear``).

        Example:
            >>> MEMBERSHIP_KINDS["linear"].on_rows, MEMBERSHIP_KINDS["constant"].on_rows
            (True, False)
        """
        return self.params is None

    def param_count(self, n_inputs: int) -> int:
        """The number of parameters in a system with ``n_inputs`` inputs.

        Example:
            >>> MEMBERSHIP_KINDS["trimf"].param_count(4), MEMBERSHIP_KINDS["linear"].param_count(2)
            (3, 3)
        """
        return n_inputs + 1 if self.params is None else self.params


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

    Raises:
        ValueError: ``kind`` is not in :data:`MEMBERSHIP_KINDS`.

    Example:
        >>> evaluate_term("linear", (1, 2, 3), np.array([[1.0, 1.0]]))
        array([6.])
    """
    try:
        spec = MEMBERSHIP_KINDS[kind]
    except KeyError:
        raise ValueError(f"unknown membership function {kind!r}") from None
    return spec.function(np.asarray(x, dtype=float), params)


# ----------------------------------------------------------------------------- fuzzylite's other terms


def concave(x: FloatArray, p: Params) -> FloatArray:
    """Fuzzylite's Concave ``[inflection end]``: 0.5 at the inflection, 1 from ``end`` on (towards ``end``).

    Rising when ``inflection <= end``: ``(end - i) / (2 end - i - x)`` below ``end``; falling otherwise.

    Example:
        >>> concave(np.array([0.0, 0.5, 1.0, 2.0]), (0.5, 1.0))
        array([0.33333333, 0.5       , 1.        , 1.        ])
    """
    i, e = _f(p[0]), _f(p[1])
    x = _f(x)
    with np.errstate(all="ignore"):
        rising = np.where(x < e, (e - i) / (2.0 * e - i - x), 1.0)
        falling = np.where(x > e, (i - e) / (-2.0 * e + i + x), 1.0)
    return _nan_through(x, np.where(i <= e, rising, falling))


def cosine(x: FloatArray, p: Params) -> FloatArray:
    """Fuzzylite's Cosine ``[center width]``: ``(1 + cos(2 pi (x - center) / width)) / 2`` within the width.

    Example:
        >>> cosine(np.array([0.0, 0.25, 0.5, 2.0]), (0.5, 1.0))
        array([0. , 0.5, 1. , 0. ])
    """
    c, w = _f(p[0]), _f(p[1])
    x = _f(x)
    with np.errstate(all="ignore"):
        y = 0.5 * (1.0 + np.cos(2.0 / w * np.pi * (x - c)))
    return _nan_through(x, np.where((x < c - w / 2.0) | (x > c + w / 2.0), 0.0, y))


def spike(x: FloatArray, p: Params) -> FloatArray:
    """Fuzzylite's Spike ``[center width]``: ``exp(-|10 (x - center) / width|)``.

    Example:
        >>> spike(np.array([0.5, 0.6]), (0.5, 1.0)).round(6)
        array([1.      , 0.367879])
    """
    c, w = _f(p[0]), _f(p[1])
    x = _f(x)
    with np.errstate(all="ignore"):
        return np.asarray(np.exp(-np.abs(10.0 / w * (x - c))), dtype=float)


def discrete(x: FloatArray, p: Params) -> FloatArray:
    """Fuzzylite's Discrete ``[x1 y1 x2 y2 ...]``: linear between the points, the end values beyond them.

    The ``x`` values must increase, as fuzzylite requires. Parameters may be arrays
    broadcasting against ``x`` (one set per column, all with the same number of
    points); the loop is over the segments, each step works on every point.

    Example:
        >>> discrete(np.array([-1.0, 0.25, 0.75, 2.0]), (0, 0, 0.5, 1, 1, 0))
        array([0. , 0.5, 0.5, 0. ])
    """
    xs, ys = [_f(v) for v in p[0::2]], [_f(v) for v in p[1::2]]
    x = _f(x)
    y = np.where(x <= xs[0], ys[0], ys[-1])
    with np.errstate(all="ignore"):
        for k in range(len(xs) - 1):
            # fuzzylite: the segment whose left end is the last x_k <= x, then Op::scale.
            inside = (x >= xs[k]) & (x < xs[k + 1]) & (x > xs[0])
            seg = (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]) * (x - xs[k]) + ys[k]
            y = np.where(inside, seg, y)
    return _nan_through(x, np.asarray(y, dtype=float))


def fuzzylite_trapezoid(kind: str, params: Sequence[float]) -> tuple[float, float, float, float]:
    """The ``trapmf`` of fuzzylite's ``Ramp``, ``Rectangle`` or ``Binary`` ``[a b]``, exact for finite inputs.

    A ramp or a step is a trapezoid whose flat side reaches the largest float
    (:data:`fuzzypass.fuzzy.tsukamoto.FAR`). A third parameter is fuzzylite's
    height, which must be 1.

    Raises:
        ValueError: Naming what is wrong.

    Example:
        >>> fuzzylite_trapezoid("Rectangle", (0.6, 0.2))
        (0.2, 0.2, 0.6, 0.6)
        >>> fuzzylite_trapezoid("Ramp", (0.5, 0.5))
        Traceback (most recent call last):
            ...
        ValueError: a Ramp whose start is its end is 0 everywhere
    """
    values = [float(v) for v in params]
    if len(values) == 3:
        if values[-1] != 1.0:
            raise ValueError("a height other than 1 is not supported")
        values.pop()
    if len(values) != 2:
        raise ValueError(f"expected 2 parameters for {kind}, got {len(values)}")
    a, b = values
    if not (math.isfinite(a) and (math.isfinite(b) or kind == "Binary")):
        raise ValueError(f"{kind} parameters must be finite")
    if kind == "Rectangle":
        return (a, a, b, b) if a <= b else (b, b, a, a)
    if kind == "Binary":  # start, direction: 1 from start on towards the direction
        if b == a or math.isnan(b):
            raise ValueError("Binary needs a direction other than its start")
        return (a, a, FAR, FAR) if b > a else (-FAR, -FAR, a, a)
    if a == b:
        raise ValueError("a Ramp whose start is its end is 0 everywhere")
    return ramp_trapezoid(a, b)


def semi_ellipse(x: FloatArray, p: Params) -> FloatArray:
    """Fuzzylite 7's SemiEllipse ``[start end]``: the upper half of an ellipse over ``[start, end]``.

    ``sqrt(r^2 - (x - c)^2) / r`` with centre ``c`` and radius ``r`` of the
    interval, 0 outside it (the formula of fuzzylite's documentation; the
    fuzzylite 6.0 CLI does not have this term). With ``start == end`` it is 1
    at that point only.

    Example:
        >>> semi_ellipse(np.array([-1.0, 0.0, 0.5, 1.0, 2.0]), (0.0, 1.0))
        array([0., 0., 1., 0., 0.])
    """
    a, b = _f(p[0]), _f(p[1])
    x = _f(x)
    s, e = np.minimum(a, b), np.maximum(a, b)
    r = (e - s) / 2.0
    c = s + r
    with np.errstate(all="ignore"):
        # The radicand is clipped at 0: at the ends it may round below 0, which would give NaN.
        y = np.sqrt(np.maximum(r**2 - (x - c) ** 2, 0.0)) / r
    y = np.where(r == 0.0, 1.0, y)  # start == end: 1 at that point (the formula's 0 / 0)
    return _nan_through(x, np.where((x >= s) & (x <= e), y, 0.0))


#: Every kind of set a ``.fis`` file may name, by MATLAB name (fuzzylite's name for its own
#: kinds, as its ``.fis`` exporter writes them), in the order messages list them.
MEMBERSHIP_KINDS: Mapping[str, MembershipKind] = MappingProxyType(
    {
        k.name: k
        for k in (
            MembershipKind("trimf", 3, trimf, trimf, "triangle [a b c]"),
            MembershipKind("trapmf", 4, trapmf, trapmf, "trapezoid [a b c d]"),
            MembershipKind("gaussmf", 2, gaussmf, gaussmf, "Gaussian [sigma c]"),
            MembershipKind("gauss2mf", 4, gauss2mf, gauss2mf, "two-sided Gaussian [s1 c1 s2 c2]"),
            MembershipKind("gbellmf", 3, gbellmf, gbellmf, "generalised bell [a b c]"),
            MembershipKind("sigmf", 2, sigmf, sigmf, "sigmoid [a c]"),
            MembershipKind("dsigmf", 4, dsigmf, dsigmf_clipped, "difference of two sigmoids [a1 c1 a2 c2]"),
            MembershipKind("psigmf", 4, psigmf, psigmf, "product of two sigmoids [a1 c1 a2 c2]"),
            MembershipKind("smf", 2, smf, smf, "S-shaped spline [a b]"),
            MembershipKind("zmf", 2, zmf, zmf, "Z-shaped spline [a b]"),
            MembershipKind("pimf", 4, pimf, pimf, "pi-shaped [a b c d]"),
            MembershipKind("constant", 1, constant, constant, "Sugeno output [c]", sugeno=True),
            MembershipKind("linear", None, linear, linear, "Sugeno output [a1 .. an c]", sugeno=True),
            MembershipKind("concavemf", 2, concave, concave, "concave [inflection end]", fuzzylite="Concave"),
            MembershipKind("cosinemf", 2, cosine, cosine, "cosine [center width]", fuzzylite="Cosine"),
            MembershipKind("spikemf", 2, spike, spike, "spike [center width]", fuzzylite="Spike"),
            MembershipKind(
                "discretemf", 2, discrete, discrete, "points [x1 y1 ...]", fuzzylite="Discrete", pairs=True
            ),
            MembershipKind(
                "semiellipsemf", 2, semi_ellipse, semi_ellipse, "semi-ellipse [s e]", fuzzylite="SemiEllipse"
            ),
        )
    }
)

#: The membership functions of input and Mamdani output sets, by MATLAB name
#: (a read-only view of :data:`MEMBERSHIP_KINDS`).
MEMBERSHIP: Mapping[str, MembershipFunction] = MappingProxyType(
    {k.name: k.function for k in MEMBERSHIP_KINDS.values() if not k.sugeno}
)
