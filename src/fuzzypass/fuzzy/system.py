"""Immutable description of a fuzzy inference system.

A :class:`FuzzySystem` holds variables, terms and rules exactly as a MATLAB
``.fis`` file describes them. It carries no evaluation state: evaluation is a
pure function in :mod:`fuzzypass.fuzzy.engine`, so one system can serve many
threads or web requests at once.

Example:
    >>> from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
    >>> x = Variable("x", (0.0, 10.0), (Term("low", "trimf", (-10.0, 0.0, 10.0)),
    ...                                  Term("high", "trimf", (0.0, 10.0, 20.0))))
    >>> y = Variable("y", (0.0, 1.0), (Term("small", "trimf", (-1.0, 0.0, 1.0)),
    ...                                Term("big", "trimf", (0.0, 1.0, 2.0))))
    >>> s = FuzzySystem("demo", "mamdani", (x,), (y,), (Rule((1,), (1,)), Rule((2,), (2,))))
    >>> s.n_inputs, s.n_outputs, len(s.rules)
    (1, 1, 2)
    >>> s.rules[1].describe(s)
    'IF x IS high THEN y IS big (weight 1)'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from fuzzypass.fuzzy.norms import NORMS

__all__ = [
    "AGG_METHODS",
    "AND_METHODS",
    "DEFUZZ_METHODS",
    "IMP_METHODS",
    "MEMBERSHIP_PARAM_COUNTS",
    "OR_METHODS",
    "SUGENO_DEFUZZ",
    "FuzzySystem",
    "Rule",
    "SystemError_",
    "Term",
    "Variable",
]

#: Number of parameters of each MATLAB membership function (``None``: any count).
MEMBERSHIP_PARAM_COUNTS: dict[str, int | None] = {
    "trimf": 3,
    "trapmf": 4,
    "gaussmf": 2,
    "gauss2mf": 4,
    "gbellmf": 3,
    "sigmf": 2,
    "dsigmf": 4,
    "psigmf": 4,
    "smf": 2,
    "zmf": 2,
    "pimf": 4,
    "constant": 1,
    "linear": None,
}

#: Accepted ``AndMethod`` values (the t-norms of :data:`~fuzzypass.fuzzy.norms.NORMS`).
AND_METHODS: tuple[str, ...] = tuple(n.name for n in NORMS.values() if n.kind == "t")
#: Accepted ``OrMethod`` values (the s-norms).
OR_METHODS: tuple[str, ...] = tuple(n.name for n in NORMS.values() if n.kind == "s")
#: Accepted ``ImpMethod`` values (the t-norms).
IMP_METHODS: tuple[str, ...] = AND_METHODS
#: Accepted ``AggMethod`` values (the s-norms and ``sum``).
AGG_METHODS: tuple[str, ...] = tuple(n.name for n in NORMS.values() if n.kind in ("s", "sum"))
#: Mamdani defuzzification methods.
DEFUZZ_METHODS: tuple[str, ...] = ("centroid", "bisector", "mom", "som", "lom")
#: Sugeno defuzzification methods.
SUGENO_DEFUZZ: tuple[str, ...] = ("wtaver", "wtsum")


class SystemError_(ValueError):
    """A fuzzy system description is inconsistent (raised by :meth:`FuzzySystem.validate`)."""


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


@dataclass(frozen=True)
class Rule:
    """One rule, as a line of a ``.fis`` ``[Rules]`` section.

    Attributes:
        antecedent: One term index per input: 1-based, ``0`` = don't care,
            negative = NOT. A fractional part is an Octave hedge (only
            accepted in ``octave`` mode).
        consequent: One term index per output: ``0`` leaves the output
            untouched, negative = NOT.
        weight: Multiplies the firing strength, in ``[0, 1]``.
        connection: ``1`` = AND over the antecedents, ``2`` = OR.
    """

    antecedent: tuple[float, ...]
    consequent: tuple[float, ...]
    weight: float = 1.0
    connection: int = 1

    def describe(self, system: FuzzySystem) -> str:
        """The rule in words, e.g. ``IF distance IS medium AND ... THEN pass_grade IS g20``."""
        joiner = " AND " if self.connection == 1 else " OR "
        parts = [
            _clause(var, idx) for var, idx in zip(system.inputs, self.antecedent, strict=True) if idx != 0
        ]
        outs = [
            _clause(var, idx) for var, idx in zip(system.outputs, self.consequent, strict=True) if idx != 0
        ]
        weight = f"{self.weight:g}"
        return f"IF {joiner.join(parts) or 'TRUE'} THEN {', '.join(outs) or 'NOTHING'} (weight {weight})"


_HEDGE_WORDS = {2.0: "very ", 3.0: "extremely ", 0.5: "somewhat ", 4.0: "very very "}


def _clause(var: Variable, idx: float) -> str:
    whole = int(abs(idx))
    frac = round(abs(idx) - whole, 6)
    hedge = ""
    if frac:
        power = 0.5 if frac == 0.05 else frac * 10
        hedge = _HEDGE_WORDS.get(power, f"(^{power:g}) ")
    name = var.terms[whole - 1].name if 1 <= whole <= len(var.terms) else f"#{whole}"
    neg = "NOT " if idx < 0 else ""
    return f"{var.name} IS {neg}{hedge}{name}"


@dataclass(frozen=True)
class FuzzySystem:
    """A complete Mamdani or Sugeno fuzzy inference system.

    Attributes:
        name: System name.
        type: ``"mamdani"`` or ``"sugeno"``.
        inputs: Input variables, in order (columns of the evaluation input).
        outputs: Output variables, in order.
        rules: The rule base.
        and_method, or_method, imp_method, agg_method, defuzz_method: the
            operators, by their ``.fis`` names.
        version: The ``Version`` key of the file (``None`` when absent).
    """

    name: str
    type: str
    inputs: tuple[Variable, ...]
    outputs: tuple[Variable, ...]
    rules: tuple[Rule, ...]
    and_method: str = "min"
    or_method: str = "max"
    imp_method: str = "min"
    agg_method: str = "max"
    defuzz_method: str = "centroid"
    version: str | None = "2.0"
    _validated: bool = field(default=False, compare=False, repr=False)

    @property
    def n_inputs(self) -> int:
        """Number of input variables."""
        return len(self.inputs)

    @property
    def n_outputs(self) -> int:
        """Number of output variables."""
        return len(self.outputs)

    def with_(self, **changes: object) -> FuzzySystem:
        """A copy with some fields replaced (the description is immutable)."""
        return replace(self, **changes)  # type: ignore[arg-type]

    def validate(self, *, allow_hedges: bool = False) -> None:
        """Check the description is consistent.

        Args:
            allow_hedges: Accept fractional rule indices (Octave hedges).

        Raises:
            SystemError_: Naming the first problem found.
        """
        if self.type not in ("mamdani", "sugeno"):
            raise SystemError_(f"unknown system type {self.type!r}")
        if self.and_method not in AND_METHODS:
            raise SystemError_(f"unknown AndMethod {self.and_method!r}")
        if self.or_method not in OR_METHODS:
            raise SystemError_(f"unknown OrMethod {self.or_method!r}")
        if self.type == "mamdani":
            if self.imp_method not in IMP_METHODS:
                raise SystemError_(f"unknown ImpMethod {self.imp_method!r}")
            if self.agg_method not in AGG_METHODS:
                raise SystemError_(f"unknown AggMethod {self.agg_method!r}")
            if self.defuzz_method not in DEFUZZ_METHODS:
                raise SystemError_(f"unknown DefuzzMethod {self.defuzz_method!r} for mamdani")
        elif self.defuzz_method not in SUGENO_DEFUZZ:
            raise SystemError_(f"unknown DefuzzMethod {self.defuzz_method!r} for sugeno")
        if not self.inputs:
            raise SystemError_("a system needs at least one input")
        if not self.outputs:
            raise SystemError_("a system needs at least one output")
        for role, variables in (("input", self.inputs), ("output", self.outputs)):
            for v in variables:
                lo, hi = v.range
                if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                    raise SystemError_(f"{role} {v.name!r}: range [{lo} {hi}] is not increasing")
                for t in v.terms:
                    _check_term(self, role, v, t)
        for r_i, rule in enumerate(self.rules, start=1):
            _check_rule(self, r_i, rule, allow_hedges)

    def describe(self) -> str:
        """Variables, sets and rules in words (what ``fuzzypass fis show`` prints)."""
        lines = [f"System {self.name!r}: {self.type}, {len(self.rules)} rules"]
        lines.append(
            f"  AND={self.and_method} OR={self.or_method} implication={self.imp_method} "
            f"aggregation={self.agg_method} defuzzification={self.defuzz_method}"
        )
        for role, variables in (("Input", self.inputs), ("Output", self.outputs)):
            for i, v in enumerate(variables, start=1):
                lines.append(f"{role} {i}: {v.name} in [{v.range[0]:g}, {v.range[1]:g}]")
                for j, t in enumerate(v.terms, start=1):
                    params = " ".join(f"{p:g}" for p in t.params)
                    lines.append(f"  {j}. {t.name}: {t.kind} [{params}]")
        lines.append("Rules:")
        for i, rule in enumerate(self.rules, start=1):
            lines.append(f"  {i}. {rule.describe(self)}")
        return "\n".join(lines)


def _check_term(system: FuzzySystem, role: str, v: Variable, t: Term) -> None:
    kinds = MEMBERSHIP_PARAM_COUNTS
    if t.kind not in kinds:
        raise SystemError_(f"{role} {v.name!r}, set {t.name!r}: unknown membership function {t.kind!r}")
    sugeno_out = system.type == "sugeno" and role == "output"
    if sugeno_out != (t.kind in ("constant", "linear")):
        where = "a sugeno output" if sugeno_out else f"a {role} of a {system.type} system"
        raise SystemError_(f"{role} {v.name!r}, set {t.name!r}: {t.kind!r} is not allowed in {where}")
    want = kinds[t.kind]
    if t.kind == "linear":
        want = system.n_inputs + 1
    if want is not None and len(t.params) != want:
        raise SystemError_(
            f"{role} {v.name!r}, set {t.name!r}: {t.kind} takes {want} parameters, got {len(t.params)}"
        )
    if not all(math.isfinite(p) for p in t.params):
        raise SystemError_(f"{role} {v.name!r}, set {t.name!r}: parameters must be finite")


def _check_rule(system: FuzzySystem, r_i: int, rule: Rule, allow_hedges: bool) -> None:
    if len(rule.antecedent) != system.n_inputs:
        raise SystemError_(
            f"rule {r_i}: {len(rule.antecedent)} antecedent indices for {system.n_inputs} inputs"
        )
    if len(rule.consequent) != system.n_outputs:
        raise SystemError_(
            f"rule {r_i}: {len(rule.consequent)} consequent indices for {system.n_outputs} outputs"
        )
    if rule.connection not in (1, 2):
        raise SystemError_(f"rule {r_i}: connection must be 1 (AND) or 2 (OR), got {rule.connection}")
    if not (0.0 <= rule.weight <= 1.0):
        raise SystemError_(f"rule {r_i}: weight {rule.weight} is outside [0, 1]")
    for role, variables, idxs in (
        ("input", system.inputs, rule.antecedent),
        ("output", system.outputs, rule.consequent),
    ):
        for v, idx in zip(variables, idxs, strict=True):
            if not math.isfinite(idx):
                raise SystemError_(f"rule {r_i}: index {idx} for {role} {v.name!r} is not finite")
            whole = int(abs(idx))
            if whole != abs(idx) and not allow_hedges:
                raise SystemError_(
                    f"rule {r_i}: fractional index {idx:g} for {role} {v.name!r} "
                    "(hedges are only accepted in octave mode)"
                )
            if whole > len(v.terms) or (whole == 0 and idx != 0):
                raise SystemError_(
                    f"rule {r_i}: index {idx:g} for {role} {v.name!r} is out of range "
                    f"(it has {len(v.terms)} sets)"
                )
