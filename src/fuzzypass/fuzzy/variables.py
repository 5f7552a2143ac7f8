"""The variables of a fuzzy system and their sets: :class:`Variable` and :class:`Term`.

The parts of a description that a check can look at alone (the checks of
:mod:`fuzzypass.fuzzy.checks` take them); the whole system, with its rules, is
:class:`~fuzzypass.fuzzy.system.FuzzySystem`.

Example:
    >>> x = Variable("x", (0.0, 10.0), (Term("low", "trimf", (-10.0, 0.0, 10.0)),
    ...                                  Term("high", "trimf", (0.0, 10.0, 20.0))))
    >>> x.term_index("high"), x.terms[0].kind
    (2, 'trimf')
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Term", "Variable"]


@dataclass(frozen=True)
class Term:
    """A named membership function (a fuzzy set) of a variable.

    Attributes:
        name: The set's name, e.g. ``"near"``.
        kind: MATLAB membership-function name, e.g. ``"trapmf"``.
        params: The parameters in MATLAB order.
    """

    name: str
    kind: str
    params: tuple[float, ...]


@dataclass(frozen=True)
class Variable:
    """An input or output variable.

    Attributes:
        name: The variable's name.
        range: ``(low, high)`` universe of discourse.
        terms: Its fuzzy sets, in file order (rule indices are 1-based into this).
    """

    name: str
    range: tuple[float, float]
    terms: tuple[Term, ...]

    def term_index(self, name: str) -> int:
        """1-based index of the term called ``name`` (``KeyError`` if absent)."""
        for i, t in enumerate(self.terms, start=1):
            if t.name == name:
                return i
        raise KeyError(f"variable {self.name!r} has no term {name!r}")
