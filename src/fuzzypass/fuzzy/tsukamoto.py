"""fuzzylite's Tsukamoto inference: a rule's output value is the inverse of its term at the rule's degree.

A ``tsukamoto`` system (only evaluated in ``compat="fuzzylite"``) has
``wtaver`` or ``wtsum`` outputs over monotonic sets: fuzzylite's Ramp (a
``trapmf`` whose flat side reaches the largest float, see
:mod:`fuzzypass.fuzzy.fll`), Sigmoid (``sigmf``), SShape (``smf``), ZShape
(``zmf``) and Concave (``concavemf``). Each triggered rule with degree ``w``
gives ``z = term.tsukamoto(w)``, and the output is ``sum(w z) / sum(w)``
(``wtaver``) or ``sum(w z)`` (``wtsum``).

:func:`inverse` computes fuzzylite 6.0's ``Term::tsukamoto(w, minimum,
maximum)`` with its formulas and their quirks, as the fuzzylite 6.0 CLI
computes them (``tests/test_tsukamoto.py`` checks them live):

- Ramp ``[start end]``: ``(end - start) * w + start``.
- Sigmoid ``[slope inflection]``: ``inflection + log(1 / w - 1) / -slope``;
  for ``w`` within 1e-6 of 1 the output range's maximum (minimum for a
  negative slope), for ``w`` within 1e-6 of 0 its minimum (maximum).
- SShape ``[start end]``: of ``start + sqrt(w d^2 / 2)`` and
  ``end + sqrt((1 - w) d^2 / 2)`` (``d = end - start``), the one whose
  membership is nearer ``w`` (the first on a tie is not taken: the second is).
- ZShape ``[start end]``: the same with ``start + sqrt((1 - w) d^2 / 2)`` and
  ``end + sqrt(w d^2 / 2)``.
- Concave ``[inflection end]``: ``(inflection - end) / mu(w) + 2 end - inflection``,
  where ``mu(w)`` is the Concave's own membership at ``w`` (fuzzylite 6.0's formula).

Memberships inside these formulas use fuzzylite's comparisons with its
tolerance of 1e-6. Everything works on arrays of degrees at once.

Example:
    >>> import numpy as np
    >>> inverse("sigmf", (10.0, 0.5), np.array([0.5, 1.0, 0.0]), 0.0, 1.0).tolist()
    [0.5, 1.0, 0.0]
    >>> inverse("trapmf", ramp_trapezoid(0.2, 0.6), np.array([0.0, 0.5, 1.0]), 0.0, 1.0).tolist()
    [0.2, 0.4, 0.6]
"""

from __future__ import annotations

import sys

import numpy as np

from fuzzypass.util import BoolArray, FloatArray

__all__ = ["FAR", "TSUKAMOTO_KINDS", "inverse", "ramp_ends", "ramp_trapezoid", "term_problem"]

#: The far end of the flat side of a ramp written as a ``trapmf``: with ``c == d`` a trapezoid
#: is 1 up to ``d``, and the largest float is beyond every finite input.
FAR = sys.float_info.max

#: The ``.fis`` kinds a Tsukamoto output takes (``trapmf`` only as a ramp, see :func:`ramp_ends`).
TSUKAMOTO_KINDS: tuple[str, ...] = ("trapmf", "sigmf", "smf", "zmf", "concavemf")

_EPS = 1e-6  # fuzzylite's comparison tolerance


def ramp_trapezoid(start: float, end: float) -> tuple[float, float, float, float]:
    """The exact ``trapmf`` of fuzzylite's Ramp ``[start end]`` (``start != end``).

    Example:
        >>> ramp_trapezoid(0.7, 0.2)[2:]
        (0.2, 0.7)
    """
    return (start, end, FAR, FAR) if start < end else (-FAR, -FAR, end, start)


def ramp_ends(params: tuple[float, ...]) -> tuple[float, float] | None:
    """``(start, end)`` of a ``trapmf`` that is a Ramp (:func:`ramp_trapezoid`), else ``None``.

    Example:
        >>> ramp_ends(ramp_trapezoid(0.7, 0.2)), ramp_ends((0.0, 1.0, 2.0, 3.0))
        ((0.7, 0.2), None)
    """
    a, b, c, d = params
    if c == d == FAR and a != b:
        return (a, b)
    if a == b == -FAR and c != d:
        return (d, c)
    return None


def term_problem(kind: str, params: tuple[float, ...]) -> str | None:
    """What is wrong with a set of a Tsukamoto output (it must be monotonic).

    Example:
        >>> term_problem("smf", (0.0, 1.0)) is None
        True
        >>> term_problem("trimf", (0.0, 0.5, 1.0))
        "a tsukamoto output takes monotonic sets (ramps, sigmf, smf, zmf, concavemf), got 'trimf'"
    """
    if kind in TSUKAMOTO_KINDS and (kind != "trapmf" or ramp_ends(params) is not None):
        return None
    what = "a trapmf that is not a ramp" if kind == "trapmf" else repr(kind)
    return f"a tsukamoto output takes monotonic sets (ramps, sigmf, smf, zmf, concavemf), got {what}"


def _eq(a: FloatArray | float, b: FloatArray | float) -> BoolArray:
    return np.asarray(np.equal(a, b) | (np.abs(np.subtract(a, b)) < _EPS), dtype=bool)


def _le(a: FloatArray | float, b: FloatArray | float) -> BoolArray:
    return np.asarray(np.less(a, b) | _eq(a, b), dtype=bool)


def _lt(a: FloatArray | float, b: FloatArray | float) -> BoolArray:
    return np.asarray(np.less(a, b) & ~_eq(a, b), dtype=bool)


def _gt(a: FloatArray | float, b: FloatArray | float) -> BoolArray:
    return np.asarray(np.greater(a, b) & ~_eq(a, b), dtype=bool)


def _spline(x: FloatArray, s: float, e: float, rising: bool) -> FloatArray:
    """Fuzzylite's SShape (``rising``) or ZShape ``[s e]`` membership, with its comparisons."""
    left = 2.0 * ((x - s) / (e - s)) ** 2
    right = 2.0 * ((x - e) / (e - s)) ** 2
    lo, hi = (0.0, 1.0) if rising else (1.0, 0.0)
    mid = 0.5 * (s + e)
    y = np.where(_lt(x, e), (1.0 - right) if rising else right, hi)
    y = np.where(_le(x, mid), left if rising else 1.0 - left, y)
    return np.asarray(np.where(_le(x, s), lo, y), dtype=float)


def _concave(x: FloatArray, i: float, e: float) -> FloatArray:
    """Fuzzylite's Concave ``[i e]`` membership, with its comparisons."""
    if _le(i, e):
        return np.asarray(np.where(_lt(x, e), (e - i) / (2.0 * e - i - x), 1.0), dtype=float)
    return np.asarray(np.where(_gt(x, e), (i - e) / (i - 2.0 * e + x), 1.0), dtype=float)


def inverse(kind: str, params: tuple[float, ...], w: FloatArray, lo: float, hi: float) -> FloatArray:
    """Fuzzylite's ``tsukamoto(w, lo, hi)`` of a monotonic set for degrees ``w`` (any shape).

    Args:
        kind: One of :data:`TSUKAMOTO_KINDS`.
        params: The set's parameters in ``.fis`` order.
        w: Activation degrees.
        lo: The output range's minimum.
        hi: Its maximum.

    Returns:
        The output values, the shape of ``w``.

    Example:
        >>> inverse("concavemf", (0.5, 0.4), np.array([0.5]), 0.0, 1.0).round(6).tolist()
        [0.5]
    """
    w = np.asarray(w, dtype=float)
    with np.errstate(all="ignore"):
        if kind == "trapmf":
            ends = ramp_ends(params)
            if ends is None:
                raise ValueError(f"a trapmf that is not a ramp has no inverse: {params}")
            s, e = ends
            return np.asarray((e - s) / (1.0 - 0.0) * (w - 0.0) + s, dtype=float)
        if kind == "sigmf":
            a, b = params
            rising = bool(a > 0.0 or _eq(a, 0.0))
            z = b + np.log(1.0 / w - 1.0) / -a
            z = np.where(_eq(w, 0.0), lo if rising else hi, z)
            return np.asarray(np.where(_eq(w, 1.0), hi if rising else lo, z), dtype=float)
        if kind in ("smf", "zmf"):
            s, e = params
            d = e - s
            up, down = 0.5 * w * d * d, -0.5 * (w - 1.0) * d * d
            rising = kind == "smf"
            first = s + np.sqrt(up if rising else down)
            second = e + np.sqrt(down if rising else up)
            near = np.abs(w - _spline(first, s, e, rising)) < np.abs(w - _spline(second, s, e, rising))
            return np.asarray(np.where(near, first, second), dtype=float)
        if kind == "concavemf":
            i, e = params
            return np.asarray((i - e) / _concave(w, i, e) + 2 * e - i, dtype=float)
    raise ValueError(f"{kind!r} has no Tsukamoto inverse (expected one of {', '.join(TSUKAMOTO_KINDS)})")
