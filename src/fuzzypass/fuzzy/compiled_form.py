"""The compiled form of a fuzzy system: everything its evaluation needs that depends on the system only.

:func:`fuzzypass.fuzzy.compiler.compiled` builds a :class:`Compiled` once per
system, compatibility mode and number of output samples, and caches it; the
general path (:mod:`fuzzypass.fuzzy.general`, :mod:`~fuzzypass.fuzzy.defuzz`,
:mod:`~fuzzypass.fuzzy.sugeno`) reads it, and where a Mamdani system has the
structure the fast form covers, its :attr:`Compiled.fast` holds that form
(:mod:`fuzzypass.fuzzy.kernels`). The records are read-only once built, so
threads share them.

Example:
    >>> import fuzzypass
    >>> from fuzzypass.fuzzy.compiler import compiled
    >>> cp = compiled(fuzzypass.load_system("paper"), "matlab", None)
    >>> cp.points, cp.n_cols, cp.mamdani[0].members.shape, cp.fast is not None
    (101, 15, (16, 6), True)
"""

from __future__ import annotations

from dataclasses import dataclass

from fuzzypass.fuzzy.compat import Compat
from fuzzypass.fuzzy.kernels import FastPlan
from fuzzypass.fuzzy.membership import MembershipFunction
from fuzzypass.fuzzy.system import FuzzySystem
from fuzzypass.util import BoolArray, FloatArray, IndexArray

__all__ = ["Chain", "Compiled", "MamdaniOut", "SugenoOut", "TermGroup"]


@dataclass(frozen=True)
class TermGroup:
    """Input sets of one kind (and parameter count), evaluated by one call of the kind's function.

    Attributes:
        function: The kind's membership function, in the compat mode.
        cols: (T,) rows of the membership matrix these sets fill.
        inputs: (T,) input column of each set.
        params: One (T, 1) array per parameter.
    """

    function: MembershipFunction
    cols: IndexArray
    inputs: IndexArray
    params: tuple[FloatArray, ...]


#: (rules, steps): the rules whose degree, on its way to an output, goes through the
#: same steps, each a fuzzylite hedge code (0: none) and then a NOT (True) or not.
Chain = tuple[IndexArray, tuple[tuple[int, bool], ...]]


@dataclass(frozen=True)
class MamdaniOut:
    """One Mamdani output: its samples and its rules' consequent curves.

    With max aggregation (``grouped``) rules with the same consequent are merged
    into groups and each sample reads only the groups positive there; with other
    aggregations every rule keeps its own curve.

    Attributes:
        y: (P,) output samples.
        grouped: Max aggregation: the group fields are used, else ``rule_curves``.
        members: (G, L) rules of each group, padded by repeating a member.
        chains: fuzzylite: what reaches each rule's degree
            (:func:`~fuzzypass.fuzzy.compiler.degree_chains`); empty otherwise.
        sparse_idx: (P, K) groups positive at each sample (pads have curve 0).
        sparse_curve: (P, K) their curves there.
        rule_curves: (R, P) one curve per rule (not grouped), zero rows where the consequent is 0.
        active: (R,) the rule's consequent for this output is not 0.
    """

    y: FloatArray
    grouped: bool
    members: IndexArray
    chains: tuple[Chain, ...]
    sparse_idx: IndexArray
    sparse_curve: FloatArray
    rule_curves: FloatArray
    active: BoolArray


@dataclass(frozen=True)
class SugenoOut:
    """One Sugeno (or Tsukamoto) output: its sets and each rule's consequent.

    Attributes:
        term_kinds: The kind of each output set.
        term_params: The parameters of each output set.
        idx: (R,) 0-based set of each rule (0 where inactive).
        active: (R,) the rule's consequent for this output is not 0.
        neg: (R,) NOT consequent.
        hedge: (R,) Octave's hedge power (0: none).
        chains: fuzzylite: what reaches each rule's degree
            (:func:`~fuzzypass.fuzzy.compiler.degree_chains`); empty otherwise.
        range: The output's range (fuzzylite's Tsukamoto clips Sigmoids to it).
    """

    term_kinds: tuple[str, ...]
    term_params: tuple[tuple[float, ...], ...]
    idx: IndexArray
    active: BoolArray
    neg: BoolArray
    hedge: FloatArray
    chains: tuple[Chain, ...]
    range: tuple[float, float]


@dataclass(frozen=True)
class Compiled:
    """A system compiled for one compat mode and number of output samples.

    Attributes:
        system: The system.
        compat: The mode.
        points: Output samples (Mamdani).
        groups: The input sets by kind (:class:`TermGroup`).
        n_cols: Rows of the membership matrix: every input set, then the constants 1, 0, NaN.
        ante_idx: (R, n_in) membership row of each clause; don't care -> a constant row.
        ante_neg: (R, n_in) NOT clauses.
        ante_pow: (R, n_in) Octave's hedge powers, ``None`` if there are none.
        and_rules: Indices of the AND rules.
        or_rules: Indices of the OR rules.
        weights: (R,) rule weights (fuzzylite: 0 for rules without antecedent, which never fire).
        mamdani: One :class:`MamdaniOut` per output of a Mamdani system.
        sugeno: One :class:`SugenoOut` per output of a Sugeno or Tsukamoto system.
        per_row: Elements of the largest temporary per row (sets the chunk size).
        fast: The fast form (:mod:`fuzzypass.fuzzy.kernels`), where it applies.
        ante_hedge: fuzzylite's antecedent hedges: (code, (R, n_in) mask) pairs.
    """

    system: FuzzySystem
    compat: Compat
    points: int
    groups: tuple[TermGroup, ...]
    n_cols: int
    ante_idx: IndexArray
    ante_neg: BoolArray
    ante_pow: FloatArray | None
    and_rules: IndexArray
    or_rules: IndexArray
    weights: FloatArray
    mamdani: tuple[MamdaniOut, ...]
    sugeno: tuple[SugenoOut, ...]
    per_row: int
    fast: FastPlan | None = None
    ante_hedge: tuple[tuple[int, BoolArray], ...] = ()
