"""Hedges of rule indices as the modes read them: Octave's powers and fuzzylite's hedges.

A rule index's fraction is a hedge: Octave raises a set to a power
(:func:`split_index`), fuzzylite applies one of its named hedges to a degree
(:func:`fuzzylite_hedge`, by its ``.fis`` code of
:data:`~fuzzypass.fuzzy.checks.FUZZYLITE_HEDGES`).

Example:
    >>> split_index(-2.3)
    (2, 3.0, True)
    >>> fuzzylite_hedge(20, np.array([0.5]))  # very
    array([0.25])
"""

from __future__ import annotations

import numpy as np

from fuzzypass.fuzzy.checks import FUZZYLITE_HEDGES
from fuzzypass.fuzzy.compat import FL_EPS
from fuzzypass.util import BoolArray, FloatArray

__all__ = ["fuzzylite_hedge", "split_index"]


def _fl_is_low(x: FloatArray) -> BoolArray:
    """Where ``x`` is low by fuzzylite's ``Op::isLE(x, 0.5)``: below 0.5 or within 1e-6 of it."""
    return np.asarray(x < 0.5 + FL_EPS, dtype=bool)


def fuzzylite_hedge(code: int, x: FloatArray) -> FloatArray:
    """The fuzzylite hedge with ``.fis`` code ``code`` applied to ``x`` (any shape).

    The codes are those of :data:`~fuzzypass.fuzzy.checks.FUZZYLITE_HEDGES`.

    Established with its CLI (a hedged clause into a ``WeightedSum`` output): the
    S-shaped ones switch branch at 0.5 with fuzzylite's 1e-6 tolerance.

    Example:
        >>> fuzzylite_hedge(30, np.array([0.1, 0.5, 0.75]))  # extremely
        array([0.02 , 0.5  , 0.875])
    """
    with np.errstate(invalid="ignore"):
        if code == 1:  # seldom
            return np.where(_fl_is_low(x), np.sqrt(0.5 * x), 1.0 - np.sqrt(0.5 * (1.0 - x)))
        if code == 5:  # somewhat
            return np.sqrt(x)
        if code == 20:  # very
            return x * x
        if code == 30:  # extremely
            return np.where(_fl_is_low(x), 2.0 * x * x, 1.0 - 2.0 * (1.0 - x) * (1.0 - x))
        if code == 40:  # very very
            v = x * x
            return v * v
    raise ValueError(f"no fuzzylite hedge with code {code} (expected one of {sorted(FUZZYLITE_HEDGES)})")


def split_index(idx: float) -> tuple[int, float, bool]:
    """(1-based set index or 0, hedge power or 0, NOT) of a rule index, as Octave reads it.

    Octave's hedge power is round(100 * fraction) / 10 (2.3 -> 3, 1.05 -> 0.5); a set
    is raised to it before NOT, a Sugeno height to its inverse (established with
    tests/systems/hedges_*.fis and the toolkit's investment_portfolio.fis).

    Example:
        >>> split_index(1.05), split_index(0)
        ((1, 0.5, False), (0, 0.0, False))
    """
    neg = idx < 0
    a = abs(idx)
    whole = int(a)
    hedge = round(100 * (a - whole)) / 10 if whole else 0.0
    return whole, hedge, neg
