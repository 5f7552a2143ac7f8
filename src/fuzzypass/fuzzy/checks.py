"""The checks of a fuzzy system's description, each rule of what it may say written once.

Each check is a function that returns the problem in words (or ``None``),
without saying where: :meth:`FuzzySystem.validate
<fuzzypass.fuzzy.system.FuzzySystem.validate>` adds the variable, set or rule,
the ``.fis`` and ``.fll`` readers add the line. The accepted operator names and
fuzzylite's hedge codes are here too, as the checks read them.

Example:
    >>> range_problem(0.0, 1.0) is None, weight_problem(2.0)
    (True, 'weight 2 is outside [0, 1]')
"""

from __future__ import annotations

import math

from fuzzypass.fuzzy.membership import MEMBERSHIP_KINDS
from fuzzypass.fuzzy.norms import NORMS
from fuzzypass.fuzzy.text import number_text, show_text
from fuzzypass.fuzzy.variables import Variable

__all__ = [
    "AGG_METHODS",
    "AND_METHODS",
    "DEFUZZ_METHODS",
    "FUZZYLITE_HEDGES",
    "IMP_METHODS",
    "OR_METHODS",
    "SUGENO_DEFUZZ",
    "SYSTEM_TYPES",
    "connection_problem",
    "fuzzylite_hedge_problem",
    "hedge_code",
    "index_count_problem",
    "index_problem",
    "kind_problem",
    "method_problem",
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
        >>> from fuzzypass.fuzzy.variables import Term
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
        >>> from fuzzypass.fuzzy.variables import Term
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
