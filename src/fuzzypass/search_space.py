"""The search space of tuning: a real vector to a valid pass system around a starting one.

Every membership-function breakpoint of the inputs that lies inside its universe is a dimension
(points on or beyond the universe's ends are shoulders and stay), in tenths of the universe; each
set's points stay in order. With ``rules=True`` every rule's consequent grade is one too, two grades
per unit. The zero vector is the starting system.

Example:
    >>> import fuzzypass
    >>> space = SearchSpace(fuzzypass.load_system("paper"))
    >>> space.size, space.decode(space.x0) == fuzzypass.load_system("paper")
    (29, True)
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from fuzzypass.fuzzy import FuzzySystem, Rule
from fuzzypass.util import FloatArray

__all__ = ["SearchSpace"]


@dataclass(frozen=True)
class _Slot:
    """One searched breakpoint: input ``var``'s term ``term``, its parameter ``param``, a unit's size."""

    var: int
    term: int
    param: int
    scale: float


class SearchSpace:
    """Maps a real vector to a valid pass system around a starting one.

    Attributes:
        base: The starting system.
        rules: Whether rule consequents are searched too.
        x0: The starting vector (all zeros: the base system).
        size: Number of dimensions.
    """

    def __init__(self, base: FuzzySystem, *, rules: bool = False) -> None:
        self.base = base
        self.rules = rules
        slots = []
        for vi, var in enumerate(base.inputs):
            lo, hi = var.range
            for ti, t in enumerate(var.terms):
                if t.kind not in ("trimf", "trapmf"):
                    continue
                for pi, p in enumerate(t.params):
                    if lo < p < hi:
                        slots.append(_Slot(vi, ti, pi, (hi - lo) / 10.0))
        self._slots = tuple(slots)
        out = base.outputs[0]
        self._n_out = len(out.terms)
        self._rule_slots = tuple(
            i
            for i, r in enumerate(base.rules)
            if rules and float(r.consequent[0]).is_integer() and r.consequent[0] > 0
        )
        self.size = len(self._slots) + len(self._rule_slots)
        self.x0 = np.zeros(self.size)

    def decode(self, x: FloatArray) -> FuzzySystem:
        """The system of vector ``x`` (breakpoints clipped to the universe, each set sorted)."""
        x = np.asarray(x, dtype=float)
        params = [[list(t.params) for t in var.terms] for var in self.base.inputs]
        for z, s in zip(x, self._slots, strict=False):
            lo, hi = self.base.inputs[s.var].range
            start = self.base.inputs[s.var].terms[s.term].params[s.param]
            params[s.var][s.term][s.param] = float(np.clip(start + z * s.scale, lo, hi))
        inputs = tuple(
            replace(
                var,
                terms=tuple(replace(t, params=tuple(sorted(p))) for t, p in zip(var.terms, ps, strict=True)),
            )
            for var, ps in zip(self.base.inputs, params, strict=True)
        )
        rules = list(self.base.rules)
        for z, ri in zip(x[len(self._slots) :], self._rule_slots, strict=True):
            r = rules[ri]
            grade = int(np.clip(round(r.consequent[0] + 2.0 * z), 1, self._n_out))
            rules[ri] = Rule(r.antecedent, (grade, *r.consequent[1:]), r.weight, r.connection)
        return self.base.with_(inputs=inputs, rules=tuple(rules))
