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
from collections.abc import Iterator
from dataclasses import dataclass, field, replace

from fuzzypass.fuzzy.membership import MEMBERSHIP_KINDS
from fuzzypass.fuzzy.norms import NORMS
from fuzzypass.fuzzy.text import number_text, show_text
from fuzzypass.fuzzy.tsukamoto import term_problem as tsukamoto_term_problem

__all__ = [
    "AGG_METHODS",
    "AND_METHODS",
    "DEFUZZ_METHODS",
    "IMP_METHODS",
    "OR_METHODS",
    "SUGENO_DEFUZZ",
    "SYSTEM_TYPES",
    "FuzzySystem",
    "FuzzyliteNameWarning",
    "Rule",
    "SystemError_",
    "Term",
    "Variable",
    "compat_problem",
    "connection_problem",
    "fuzzylite_name",
    "fuzzylite_name_warnings",
    "index_count_problem",
    "index_problem",
    "kind_problem",
    "method_problem",
    "order_warnings",
    "params_problem",
    "range_problem",
    "type_problem",
    "variables_problem",
    "weight_problem",
]

#: The system types (``tsukamoto``: fuzzylite's Tsukamoto inference, only evaluated in ``compat="fuzzylite"``,
#: see :mod:`fuzzypass.fuzzy.tsukamoto`).
SYSTEM_TYPES: tuple[str, ...] = ("mamdani", "sugeno", "tsukamoto")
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

        Each check is one of the ``*_problem`` functions of this module, which
        the ``.fis`` parser applies too (naming the line instead).

        Args:
            allow_hedges: Accept fractional rule indices (Octave hedges).

        Raises:
            SystemError_: Naming the first problem found.

        Example:
            >>> from fuzzypass.fuzzy import load_system
            >>> load_system("paper").with_(or_method="maximum").validate()  # doctest: +ELLIPSIS
            Traceback (most recent call last):
                ...
            fuzzypass.fuzzy.system.SystemError_: unknown OrMethod 'maximum' (expected one of max, ...)
        """
        problem = next(self._problems(allow_hedges), None)
        if problem is not None:
            raise SystemError_(problem)

    def _problems(self, allow_hedges: bool) -> Iterator[str]:
        """Every problem of the description in words, in the order :meth:`validate` reports them."""
        problem = type_problem(self.type)
        if problem is not None:
            yield problem
            return
        for key, value in (
            ("AndMethod", self.and_method),
            ("OrMethod", self.or_method),
            ("ImpMethod", self.imp_method),
            ("AggMethod", self.agg_method),
            ("DefuzzMethod", self.defuzz_method),
        ):
            problem = method_problem(key, value, self.type)
            if problem is not None:
                yield problem
        for role, variables in (("input", self.inputs), ("output", self.outputs)):
            problem = variables_problem(role, len(variables))
            if problem is not None:
                yield problem
        for role, variables in (("input", self.inputs), ("output", self.outputs)):
            for v in variables:
                problem = range_problem(*v.range)
                if problem is not None:
                    yield f"{role} {v.name!r}: range {problem}"
                for t in v.terms:
                    problem = kind_problem(t.kind, role, self.type) or params_problem(
                        t.kind, t.params, self.n_inputs
                    )
                    if problem is None and role == "output" and self.type == "tsukamoto":
                        problem = tsukamoto_term_problem(t.kind, t.params)
                    if problem is not None:
                        yield f"{role} {v.name!r}, set {t.name!r}: {problem}"
        for r_i, rule in enumerate(self.rules, start=1):
            problem = _rule_problem(self, rule, allow_hedges)
            if problem is not None:
                yield f"rule {r_i}: {problem}"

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


def _rule_problem(system: FuzzySystem, rule: Rule, allow_hedges: bool) -> str | None:
    problem = index_count_problem("input", len(rule.antecedent), system.n_inputs) or index_count_problem(
        "output", len(rule.consequent), system.n_outputs
    )
    if problem is not None:
        return problem
    problem = weight_problem(rule.weight) or connection_problem(rule.connection)
    if problem is not None:
        return problem
    for v, idx in zip(system.inputs, rule.antecedent, strict=True):
        problem = index_problem(idx, "input", v, allow_hedges)
        if problem is not None:
            return problem
    for v, idx in zip(system.outputs, rule.consequent, strict=True):
        problem = index_problem(idx, "output", v, allow_hedges)
        if problem is not None:
            return problem
    return None


# ----------------------------------------------------------------------------- the checks
#
# Each rule of what a description may say is written once, here: a function that returns
# the problem in words (or None), without saying where. FuzzySystem.validate adds the
# variable, set or rule; the .fis parser adds the line.


def type_problem(sys_type: str, compat: str | None = None) -> str | None:
    """What is wrong with a system type (in the mode ``compat``; ``None``: any mode).

    Example:
        >>> type_problem("mamdani") is None, type_problem("tsk")
        (True, "unknown Type 'tsk' (expected 'mamdani', 'sugeno' or 'tsukamoto')")
        >>> type_problem("tsukamoto", "matlab")
        "Type 'tsukamoto' is fuzzylite's Tsukamoto inference: it is only read and evaluated with compat='fuzzylite'"
    """  # noqa: E501
    if sys_type == "tsukamoto" and compat not in (None, "fuzzylite"):
        return (
            "Type 'tsukamoto' is fuzzylite's Tsukamoto inference: "
            "it is only read and evaluated with compat='fuzzylite'"
        )
    if sys_type in SYSTEM_TYPES:
        return None
    names = [repr(t) for t in SYSTEM_TYPES]
    return f"unknown Type {show_text(sys_type)} (expected {', '.join(names[:-1])} or {names[-1]})"


def _allowed_methods(key: str, sys_type: str) -> tuple[str, ...]:
    if key == "DefuzzMethod":
        return DEFUZZ_METHODS if sys_type == "mamdani" else SUGENO_DEFUZZ  # tsukamoto: wtaver, wtsum
    return {
        "AndMethod": AND_METHODS,
        "OrMethod": OR_METHODS,
        "ImpMethod": IMP_METHODS,
        "AggMethod": AGG_METHODS,
    }[key]


def method_problem(key: str, value: str, sys_type: str) -> str | None:
    """What is wrong with the operator ``value`` of ``key`` in a system of type ``sys_type``.

    Args:
        key: ``"AndMethod"``, ``"OrMethod"``, ``"ImpMethod"``, ``"AggMethod"``
            or ``"DefuzzMethod"``.
        value: The operator's name.
        sys_type: ``"mamdani"`` or ``"sugeno"`` (the defuzzifiers differ).

    Returns:
        The problem, or ``None``.

    Example:
        >>> method_problem("AggMethod", "sum", "mamdani") is None
        True
        >>> method_problem("DefuzzMethod", "centroid", "sugeno")
        "unknown DefuzzMethod 'centroid' for a sugeno system (expected one of wtaver, wtsum)"
    """
    allowed = _allowed_methods(key, sys_type)
    if value in allowed:
        return None
    for_type = f" for a {sys_type} system" if key == "DefuzzMethod" else ""
    return f"unknown {key} {show_text(value)}{for_type} (expected one of {', '.join(allowed)})"


def variables_problem(role: str, count: int) -> str | None:
    """What is wrong with having ``count`` variables of ``role`` (``"input"`` or ``"output"``).

    Example:
        >>> variables_problem("output", 0)
        'a system needs at least one output'
    """
    return f"a system needs at least one {role}" if count == 0 else None


def range_problem(lo: float, hi: float) -> str | None:
    """What is wrong with the range ``[lo hi]`` of a variable.

    Example:
        >>> range_problem(0.0, 10.0) is None, range_problem(10.0, 0.0)
        (True, '[10 0] is not increasing')
    """
    if math.isfinite(lo) and math.isfinite(hi) and lo < hi:
        return None
    return f"[{number_text(lo)} {number_text(hi)}] is not increasing"


def kind_problem(kind: str, role: str, sys_type: str, compat: str | None = None) -> str | None:
    """What is wrong with a set of kind ``kind`` in a variable of ``role`` in a ``sys_type`` system.

    The kind must be in :data:`~fuzzypass.fuzzy.membership.MEMBERSHIP_KINDS`;
    a Sugeno output takes the Sugeno kinds (``constant``, ``linear``) and
    nothing else does. fuzzylite's own kinds are refused in a ``compat`` mode
    other than ``fuzzylite`` (``None``: any mode).

    Example:
        >>> kind_problem("trimf", "input", "sugeno") is None
        True
        >>> kind_problem("trimf", "output", "sugeno")
        "a sugeno output takes 'constant' or 'linear' sets, got 'trimf'"
        >>> kind_problem("linear", "output", "mamdani")
        "'linear' is not allowed in an output of a mamdani system"
        >>> kind_problem("cosinemf", "input", "mamdani", "octave")
        "'cosinemf' is fuzzylite's Cosine term: it is only read and evaluated with compat='fuzzylite'"
    """
    spec = MEMBERSHIP_KINDS.get(kind)
    if spec is None:
        return (
            f"unknown membership function {show_text(kind)} (expected one of {', '.join(MEMBERSHIP_KINDS)})"
        )
    if spec.fuzzylite is not None and compat not in (None, "fuzzylite"):
        return (
            f"{show_text(kind)} is fuzzylite's {spec.fuzzylite} term: "
            "it is only read and evaluated with compat='fuzzylite'"
        )
    sugeno_out = sys_type == "sugeno" and role == "output"
    if sugeno_out and not spec.sugeno:
        sugeno_kinds = " or ".join(repr(k.name) for k in MEMBERSHIP_KINDS.values() if k.sugeno)
        return f"a sugeno output takes {sugeno_kinds} sets, got {show_text(kind)}"
    if spec.sugeno and not sugeno_out:
        where = "an input" if role == "input" else f"an output of a {sys_type} system"
        return f"{show_text(kind)} is not allowed in {where}"
    return None


def params_problem(kind: str, params: tuple[float, ...], n_inputs: int) -> str | None:
    """What is wrong with the parameters of a set of the known kind ``kind``.

    Example:
        >>> params_problem("trimf", (0.0, 1.0), 4)
        'expected 3 parameters for trimf, got 2'
        >>> params_problem("linear", (1.0, 2.0, 0.5), 2) is None
        True
        >>> params_problem("discretemf", (0.0, 0.0, 1.0, 1.0, 0.5, 0.0), 1)
        'the x values of discretemf must increase, got [0 1 0.5]'
    """
    spec = MEMBERSHIP_KINDS[kind]
    want = spec.param_count(n_inputs)
    if spec.pairs:
        if len(params) < want or len(params) % 2:
            return f"expected x y pairs for {kind}, got {len(params)} parameters"
    elif len(params) != want:
        return f"expected {want} parameters for {kind}, got {len(params)}"
    if not all(math.isfinite(p) for p in params):
        return "parameters must be finite"
    if spec.pairs and any(a >= b for a, b in zip(params[0:-2:2], params[2::2], strict=True)):
        xs = " ".join(number_text(p) for p in params[0::2])
        return f"the x values of {kind} must increase, got [{xs}]"
    return None


def compat_problem(system: FuzzySystem, compat: str) -> str | None:
    """What keeps a valid system from being evaluated in the mode ``compat``.

    fuzzylite's own kinds and types outside ``compat="fuzzylite"``, hedges in
    ``compat="matlab"``, and hedge codes fuzzylite does not know in its mode.

    Example:
        >>> v = Variable("x", (0.0, 1.0), (Term("a", "cosinemf", (0.5, 1.0)),))
        >>> s = FuzzySystem("s", "mamdani", (v,), (v,), (Rule((1,), (1,)),))
        >>> compat_problem(s, "fuzzylite") is None
        True
        >>> compat_problem(s, "matlab")
        "input 'x', set 'a': 'cosinemf' is fuzzylite's Cosine term: it is only read and evaluated with compat='fuzzylite'"
    """  # noqa: E501
    problem = type_problem(system.type, compat)
    if problem is not None:
        return problem
    for role, variables in (("input", system.inputs), ("output", system.outputs)):
        for v in variables:
            for t in v.terms:
                problem = kind_problem(t.kind, role, system.type, compat)
                if problem is not None:
                    return f"{role} {v.name!r}, set {t.name!r}: {problem}"
    for r_i, rule in enumerate(system.rules, start=1):  # hedges: Octave's any, fuzzylite's its own
        for role, variables, indices in (
            ("input", system.inputs, rule.antecedent),
            ("output", system.outputs, rule.consequent),
        ):
            for v, idx in zip(variables, indices, strict=True):
                problem = index_problem(idx, role, v, allow_hedges=compat != "matlab")
                if problem is None and compat == "fuzzylite":
                    problem = fuzzylite_hedge_problem(idx, role, v)
                if problem is not None:
                    return f"rule {r_i}: {problem}"
    return None


def index_count_problem(role: str, got: int, want: int) -> str | None:
    """What is wrong with a rule that has ``got`` indices for ``want`` variables of ``role``.

    Example:
        >>> index_count_problem("input", 3, 4)
        'expected 4 antecedent indices (one per input), got 3'
    """
    if got == want:
        return None
    part = "antecedent" if role == "input" else "consequent"
    return f"expected {want} {part} indices (one per {role}), got {got}"


def weight_problem(weight: float) -> str | None:
    """What is wrong with a rule weight.

    Example:
        >>> weight_problem(1.5)
        'weight 1.5 is outside [0, 1]'
    """
    return None if 0.0 <= weight <= 1.0 else f"weight {number_text(weight)} is outside [0, 1]"


def connection_problem(connection: float) -> str | None:
    """What is wrong with a rule connection.

    Example:
        >>> connection_problem(2) is None, connection_problem(3)
        (True, 'connection must be 1 (AND) or 2 (OR), got 3')
    """
    if connection in (1, 2):
        return None
    return f"connection must be 1 (AND) or 2 (OR), got {number_text(connection)}"


def index_problem(idx: float, role: str, variable: Variable, allow_hedges: bool) -> str | None:
    """What is wrong with the rule index ``idx`` for ``variable`` (of ``role``).

    An index is 0 (don't care), or a set's 1-based number, negative for NOT;
    a fractional part is an Octave hedge, accepted only with ``allow_hedges``.

    Example:
        >>> v = Variable("x", (0.0, 1.0), (Term("low", "trimf", (0.0, 0.0, 1.0)),))
        >>> index_problem(-1, "input", v, False) is None, index_problem(1.2, "input", v, True) is None
        (True, True)
        >>> index_problem(2, "input", v, False)
        "index 2 for input 'x' is out of range (it has 1 sets)"
        >>> index_problem(1.2, "input", v, False)
        "fractional index 1.2 for input 'x' (hedges are only accepted with compat='octave' or 'fuzzylite')"
    """
    if not math.isfinite(idx):
        return f"index {number_text(idx)} for {role} {variable.name!r} is not finite"
    magnitude = abs(idx)
    whole = int(magnitude)
    if whole != magnitude and not allow_hedges:
        return (
            f"fractional index {number_text(idx)} for {role} {variable.name!r} "
            "(hedges are only accepted with compat='octave' or 'fuzzylite')"
        )
    if whole > len(variable.terms) or (whole == 0 and idx != 0):
        return (
            f"index {number_text(idx)} for {role} {variable.name!r} is out of range "
            f"(it has {len(variable.terms)} sets)"
        )
    return None


#: fuzzylite's hedges by their ``.fis`` code, the hundredths of a rule index's fraction, as
#: its FIS importer reads them (``1.3`` is "extremely" the first set). Its sixth, ``.99``
#: (``any``, a clause that is always true), is not read.
FUZZYLITE_HEDGES: dict[int, str] = {1: "seldom", 5: "somewhat", 20: "very", 30: "extremely", 40: "very very"}


def hedge_code(idx: float) -> int:
    """The hedge code of a rule index: its fraction in hundredths, 0 for none.

    Example:
        >>> hedge_code(-2.3), hedge_code(1.05), hedge_code(3)
        (30, 5, 0)
    """
    a = abs(idx)
    return round(100 * (a - int(a)))


def fuzzylite_hedge_problem(idx: float, role: str, variable: Variable) -> str | None:
    """What fuzzylite cannot read in the hedge of the rule index ``idx`` (None: nothing).

    Example:
        >>> v = Variable("x", (0.0, 1.0), (Term("low", "trimf", (0.0, 0.0, 1.0)),))
        >>> fuzzylite_hedge_problem(-1.3, "input", v) is None
        True
        >>> fuzzylite_hedge_problem(1.25, "input", v)  # doctest: +ELLIPSIS
        "index 1.25 for input 'x': fuzzylite has no hedge .25 (it reads .01 seldom, .05 somewhat, ..."
    """
    if not math.isfinite(idx):
        return None
    a = abs(idx)
    frac = a - int(a)
    if frac == 0.0:
        return None
    code = hedge_code(idx)
    if code in FUZZYLITE_HEDGES and abs(100 * frac - code) < 1e-4:
        return None
    known = ", ".join(f".{c:02d} {w}" for c, w in FUZZYLITE_HEDGES.items())
    digits = number_text(a).partition(".")[2]
    shown = f".{digits}" if digits and "e" not in digits else number_text(frac)
    what = (
        "the Any hedge (a clause that is always true) is not supported"
        if code == 99
        else f"fuzzylite has no hedge {shown} (it reads {known})"
    )
    return f"index {number_text(idx)} for {role} {variable.name!r}: {what}"


#: Kinds whose parameters MATLAB documents as ordered (``a <= b <= c [<= d]``).
_ORDERED_KINDS = frozenset({"trimf", "trapmf"})


def order_warnings(system: FuzzySystem) -> list[str]:
    """Sets whose parameters are out of order: valid to every tool, but almost always a typo.

    MATLAB documents ``trimf [a b c]`` and ``trapmf [a b c d]`` with ``a <= b <= c
    (<= d)``; out of order, the shape is not the triangle or trapezoid the numbers
    suggest (``trapmf [9 2 1 0]`` is a spike at 9 and 0 everywhere else).

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> paper = load_system("paper")
        >>> order_warnings(paper)
        []
        >>> v = paper.inputs[0]
        >>> bad = Term("far", "trapmf", (9.0, 2.0, 1.0, 0.0))
        >>> order_warnings(paper.with_(inputs=(Variable(v.name, v.range, (bad,)), *paper.inputs[1:])))
        ["input 'distance', set 'far': trapmf parameters [9 2 1 0] are not in order (a <= b <= c <= d)"]
    """
    out = []
    for role, variables in (("input", system.inputs), ("output", system.outputs)):
        for v in variables:
            for t in v.terms:
                if t.kind in _ORDERED_KINDS and any(
                    x > y for x, y in zip(t.params, t.params[1:], strict=False)
                ):
                    order = " <= ".join("abcd"[: len(t.params)])
                    params = " ".join(f"{x:g}" for x in t.params)
                    where = f"{role} {v.name!r}, set {t.name!r}"
                    out.append(f"{where}: {t.kind} parameters [{params}] are not in order ({order})")
    return out


class FuzzyliteNameWarning(UserWarning):
    """Names of a system that fuzzylite would read as one (see :func:`fuzzylite_name_warnings`)."""


def fuzzylite_name(name: str) -> str:
    """The name fuzzylite 6.0's ``.fis`` importer gives a variable or a set.

    It keeps the ASCII letters, digits, ``_`` and ``.`` and drops every other
    character; a name with nothing left becomes ``unnamed`` (established with
    the fuzzylite CLI, exporting ``.fis`` files to FLL). The system's own
    ``Name`` is kept as written.

    Example:
        >>> [fuzzylite_name(n) for n in ("!A1", "pass grade", "x.y_z-w", "é")]
        ['A1', 'passgrade', 'x.y_zw', 'unnamed']
    """
    kept = "".join(ch for ch in name if (ch.isascii() and ch.isalnum()) or ch in "_.")
    return kept or "unnamed"


def fuzzylite_name_warnings(system: FuzzySystem) -> list[str]:
    """Names that collide once fuzzylite's importer has cleaned them (:func:`fuzzylite_name`).

    Two sets of one variable, or two inputs, or two outputs, that become the
    same name are one to fuzzylite: every rule on the second goes to the
    first. (An input and an output may share a name: fuzzylite looks inputs
    up in a rule's antecedent and outputs in its consequent.) Valid here and
    in MATLAB and Octave, so a warning, not an error.

    Example:
        >>> a = Variable("x", (0.0, 1.0), (Term("A1", "trimf", (0, 0, 1)), Term("!A1", "trimf", (0, 1, 1))))
        >>> b = Variable("x!", (0.0, 1.0), (Term("A1", "trimf", (0, 0, 1)),))
        >>> s = FuzzySystem("s", "mamdani", (a, b), (b,), (Rule((1, 1), (1,)),))
        >>> for w in fuzzylite_name_warnings(s):
        ...     print(w)
        inputs 'x' and 'x!' are both 'x' to fuzzylite (it keeps only letters, digits, _ and . of a name): its rules on the second use the first
        input 'x': sets 'A1' and '!A1' are both 'A1' to fuzzylite (it keeps only letters, digits, _ and . of a name): its rules on the second use the first
    """  # noqa: E501
    why = "to fuzzylite (it keeps only letters, digits, _ and . of a name): "
    why += "its rules on the second use the first"
    out: list[str] = []
    roles = [("input", v) for v in system.inputs] + [("output", v) for v in system.outputs]
    for role, variables in (("inputs", system.inputs), ("outputs", system.outputs)):
        seen: dict[str, str] = {}
        for v in variables:
            clean = fuzzylite_name(v.name)
            if clean in seen:
                out.append(f"{role} {seen[clean]!r} and {v.name!r} are both {clean!r} {why}")
            else:
                seen[clean] = v.name
    for role, v in roles:
        names: dict[str, str] = {}
        for t in v.terms:
            clean = fuzzylite_name(t.name)
            if clean in names:
                pair = f"sets {names[clean]!r} and {t.name!r}"
                out.append(f"{role} {v.name!r}: {pair} are both {clean!r} {why}")
            else:
                names[clean] = t.name
    return out
