"""The search space of tuning: a real vector to a valid pass system around a starting one.

Every membership-function breakpoint of the inputs that lies inside its universe is a dimension
(points on or beyond the universe's ends are shoulders and stay), in tenths of the universe; each
set's points stay in order, and an edge GNU Octave needs to be of positive width (``trimf``
``a < b < c``, ``trapmf`` ``a < b <= c < d``) stays at least :data:`MIN_EDGE` of the universe wide
(or as wide as the starting system's, if that is narrower), so a tuned set never collapses to the
vertical edge or the point that Octave's ``evalfis`` refuses. With ``rules=True`` every rule's
consequent grade is one too, two grades per unit. The zero vector is the starting system.

Example:
    >>> import fuzzypass
    >>> space = SearchSpace(fuzzypass.load_system("paper"))
    >>> space.size, space.decode(space.x0) == fuzzypass.load_system("paper")
    (29, True)
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from fuzzypass.fuzzy import PassSystem, Rule
from fuzzypass.fuzzy.system import OCTAVE_STRICT_STEPS
from fuzzypass.fuzzy.type2 import Type2System
from fuzzypass.util import FloatArray

__all__ = ["MIN_EDGE", "SearchSpace"]

#: The narrowest edge a decoded set keeps, as a share of its universe.
MIN_EDGE = 0.01


def _keep_edges(
    points: list[float], free: list[bool], gaps: list[float], lo: float, hi: float
) -> tuple[float, ...]:
    """A set's points in order with each step at least its gap, moving only the free points.

    Args:
        points: The set's points, a free one inside ``[lo, hi]``, a fixed one (a shoulder) on or
            beyond an end of the universe.
        free: Whether each point is searched.
        gaps: The least width of each step (``len(points) - 1``; zero where any order will do).
        lo: The universe's low end.
        hi: The universe's high end.

    Returns:
        The points sorted (ties: a fixed point at the low end first, at the high end last), the
        free ones pushed up to keep the gaps, then down below ``hi`` again; a fixed point never moves.
    """
    order = sorted(range(len(points)), key=lambda i: (points[i], free[i] == (points[i] <= lo)))
    vals = [points[i] for i in order]
    moves = [free[i] for i in order]
    for i in range(1, len(vals)):
        if moves[i]:
            vals[i] = max(vals[i], vals[i - 1] + gaps[i - 1], lo)
    for i in range(len(vals) - 2, -1, -1):
        if moves[i]:
            vals[i] = min(vals[i], vals[i + 1] - gaps[i], hi)
    return tuple(vals)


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

    def __init__(self, base: PassSystem, *, rules: bool = False) -> None:
        self.base = base
        self.rules = rules
        # an interval type-2 system: its upper sets are searched, each keeping its lower MF
        self._upper = base.upper if isinstance(base, Type2System) else base
        upper = self._upper
        slots = []
        for vi, var in enumerate(upper.inputs):
            lo, hi = var.range
            for ti, t in enumerate(var.terms):
                if t.kind not in ("trimf", "trapmf"):
                    continue
                for pi, p in enumerate(t.params):
                    if lo < p < hi:
                        slots.append(_Slot(vi, ti, pi, (hi - lo) / 10.0))
        self._slots = tuple(slots)
        out = upper.outputs[0]
        self._n_out = len(out.terms)
        self._rule_slots = tuple(
            i
            for i, r in enumerate(upper.rules)
            if rules and float(r.consequent[0]).is_integer() and r.consequent[0] > 0
        )
        self._gaps = tuple(
            tuple(
                tuple(
                    min(MIN_EDGE * (var.range[1] - var.range[0]), max(b - a, 0.0)) if must else 0.0
                    for a, b, must in zip(t.params, t.params[1:], OCTAVE_STRICT_STEPS[t.kind], strict=False)
                )
                if t.kind in OCTAVE_STRICT_STEPS and len(t.params) == len(OCTAVE_STRICT_STEPS[t.kind]) + 1
                else (0.0,) * max(len(t.params) - 1, 0)
                for t in var.terms
            )
            for var in upper.inputs
        )
        self.size = len(self._slots) + len(self._rule_slots)
        self.x0 = np.zeros(self.size)

    def decode(self, x: FloatArray) -> PassSystem:
        """The system of vector ``x`` (breakpoints clipped to the universe, sorted, edges kept).

        A type-2 base gives a type-2 system: the searched upper sets, each with its lower MF.
        """
        x = np.asarray(x, dtype=float)
        base = self._upper
        params = [[list(t.params) for t in var.terms] for var in base.inputs]
        free = [[[False] * len(t.params) for t in var.terms] for var in base.inputs]
        for z, s in zip(x, self._slots, strict=False):
            lo, hi = base.inputs[s.var].range
            start = base.inputs[s.var].terms[s.term].params[s.param]
            params[s.var][s.term][s.param] = float(np.clip(start + z * s.scale, lo, hi))
            free[s.var][s.term][s.param] = True
        inputs = tuple(
            replace(
                var,
                terms=tuple(
                    replace(t, params=_keep_edges(p, f, list(g), *var.range))
                    for t, p, f, g in zip(var.terms, ps, fs, gs, strict=True)
                ),
            )
            for var, ps, fs, gs in zip(base.inputs, params, free, self._gaps, strict=True)
        )
        rules = list(base.rules)
        for z, ri in zip(x[len(self._slots) :], self._rule_slots, strict=True):
            r = rules[ri]
            grade = int(np.clip(round(r.consequent[0] + 2.0 * z), 1, self._n_out))
            rules[ri] = Rule(r.antecedent, (grade, *r.consequent[1:]), r.weight, r.connection)
        system = base.with_(inputs=inputs, rules=tuple(rules))
        return replace(self.base, upper=system) if isinstance(self.base, Type2System) else system
