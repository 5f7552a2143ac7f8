"""Immutable description of a fuzzy inference system.

A :class:`FuzzySystem` holds variables, terms and rules exactly as a MATLAB
``.fis`` file describes them. It carries no evaluation state: evaluation is a
pure function in :mod:`fuzzypass.fuzzy.engine`, so one system can serve many
threads or web requests at once. Its parts (:class:`Term`, :class:`Variable`)
are defined in :mod:`fuzzypass.fuzzy.variables` and the checks that
:meth:`FuzzySystem.validate` applies in :mod:`fuzzypass.fuzzy.checks`; both are
imported here by their names.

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

from collections.abc import Iterator
from dataclasses import dataclass, field, replace

from fuzzypass.fuzzy.checks import (
    AGG_METHODS,
    AND_METHODS,
    DEFUZZ_METHODS,
    IMP_METHODS,
    OR_METHODS,
    SUGENO_DEFUZZ,
    SYSTEM_TYPES,
    connection_problem,
    fuzzylite_hedge_problem,
    index_count_problem,
    index_problem,
    kind_problem,
    method_problem,
    params_problem,
    range_problem,
    type_problem,
    variables_problem,
    weight_problem,
)
from fuzzypass.fuzzy.tsukamoto import term_problem as tsukamoto_term_problem
from fuzzypass.fuzzy.variables import Term, Variable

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
    "octave_warnings",
    "order_warnings",
    "params_problem",
    "range_problem",
    "type_problem",
    "variables_problem",
    "weight_problem",
]


class SystemError_(ValueError):
    """A fuzzy system description is inconsistent (raised by :meth:`FuzzySystem.validate`)."""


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


#: Kinds whose parameters MATLAB documents as ordered (``a <= b <= c [<= d]``).
_ORDERED_KINDS = frozenset({"trimf", "trapmf"})


#: The steps GNU Octave's fuzzy-logic-toolkit requires to be strictly positive (``b - a`` is
#: step 0): ``trimf`` ``a < b < c``, ``trapmf`` ``a < b <= c < d`` (its ``are_mf_params``).
OCTAVE_STRICT_STEPS: dict[str, tuple[bool, ...]] = {
    "trimf": (True, True),
    "trapmf": (True, False, True),
}


def octave_warnings(system: FuzzySystem) -> list[str]:
    """Sets that GNU Octave's toolkit refuses: an edge of width zero (``evalfis`` errors out).

    MATLAB and fuzzylite read a triangle or trapezoid with a vertical edge (``trapmf [-1 0 0 0]``),
    but Octave's fuzzy-logic-toolkit 0.4.6 asks for ``trimf`` ``a < b < c`` and ``trapmf``
    ``a < b <= c < d`` (:data:`OCTAVE_STRICT_STEPS`).

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> paper = load_system("paper")
        >>> octave_warnings(paper)
        []
        >>> v = paper.inputs[0]
        >>> point = Term("near", "trapmf", (-1.0, 0.0, 0.0, 0.0))
        >>> collapsed = paper.with_(inputs=(Variable(v.name, v.range, (point,)), *paper.inputs[1:]))
        >>> (w,) = octave_warnings(collapsed)
        >>> w.split(": ")[1]
        'trapmf [-1 0 0 0] has an edge of width zero, which GNU Octave refuses (a < b <= c < d)'
    """
    out = []
    for role, variables in (("input", system.inputs), ("output", system.outputs)):
        for v in variables:
            for t in v.terms:
                strict = OCTAVE_STRICT_STEPS.get(t.kind)
                if strict is None or len(t.params) != len(strict) + 1:
                    continue
                steps = zip(t.params, t.params[1:], strict, strict=False)
                if any(must and not y > x for x, y, must in steps):
                    names = "abcd"[: len(t.params)]
                    order = names[0] + "".join(
                        (" < " if must else " <= ") + n for n, must in zip(names[1:], strict, strict=True)
                    )
                    params = " ".join(f"{x:g}" for x in t.params)
                    where = f"{role} {v.name!r}, set {t.name!r}"
                    problem = f"{t.kind} [{params}] has an edge of width zero, which GNU Octave refuses"
                    out.append(f"{where}: {problem} ({order})")
    return out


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
