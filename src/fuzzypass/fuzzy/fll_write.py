"""The ``.fll`` writer: fuzzylite's layout, numbers in ``repr`` precision.

``loads(dumps(s)) == s`` for every system FLL can express (see
:mod:`fuzzypass.fuzzy.fll`, which exports :func:`dumps` and :func:`dump`);
what it cannot express is a :class:`~fuzzypass.fuzzy.fis.FisFormatError`.

Example:
    >>> from fuzzypass.fuzzy import load_system
    >>> dumps(load_system("paper")).splitlines()[-1].split(" then ")[1]
    'pass_grade is g9'
"""

from __future__ import annotations

import math
import os

from fuzzypass.fuzzy.checks import FUZZYLITE_HEDGES, fuzzylite_hedge_problem, hedge_code
from fuzzypass.fuzzy.file_format import FisFormatError
from fuzzypass.fuzzy.fll_vocabulary import FLL_DEFUZZIFIERS, FLL_TERMS, KEYWORDS, NAME
from fuzzypass.fuzzy.norms import NORMS
from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
from fuzzypass.fuzzy.tsukamoto import FAR as _FAR
from fuzzypass.util import atomic_write

__all__ = ["FLL_NORM", "dump", "dumps", "fll_number", "term_text"]

_FIS_TERMS = {kind: (name, order) for name, (kind, order) in FLL_TERMS.items()}
_FIS_DEFUZZ = {v: k for k, v in FLL_DEFUZZIFIERS.items()}
#: ``.fis`` norm name -> fuzzylite name.
FLL_NORM = {n.name: n.fuzzylite for n in NORMS.values() if n.fuzzylite is not None}
FLL_NORM["algebraic_product"] = "AlgebraicProduct"
FLL_NORM["algebraic_sum"] = "AlgebraicSum"


def fll_number(v: float) -> str:
    """A number as FLL writes it: ``repr`` precision, ``nan``, ``inf`` and ``-inf``.

    Example:
        >>> fll_number(0.1), fll_number(float("-inf"))
        ('0.1', '-inf')
    """
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(float(v))


def _name(text: str, what: str) -> str:
    if NAME.fullmatch(text) is None or text in KEYWORDS:
        raise FisFormatError(f"{what} {text!r} cannot be written to an FLL file (letters, digits, '_', '.')")
    return text


def dumps(system: FuzzySystem | None, *, resolution: int = 100) -> str:
    r"""The FLL text of a system, in fuzzylite's layout.

    Args:
        system: The system (``None``, the ``system`` of an engine of rule blocks, is refused).
        resolution: The Mamdani defuzzifier's resolution (fuzzylite's default, 100,
            is what ``compat="fuzzylite"`` uses).

    Returns:
        The text, with ``\n`` line ends.

    Raises:
        SystemError_: The system is inconsistent.
        FisFormatError: Something FLL cannot express: a name with spaces, a hedge,
            a rule without antecedent or consequent, a norm fuzzylite lacks; or no
            system (an engine of rule blocks, which the writer does not write).

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> print(dumps(load_system("paper")).splitlines()[5])
          term: near Trapezoid -1.0 0.0 2.0 5.0
    """
    if system is None:
        raise FisFormatError("no system: an engine of rule blocks (FllEngine.network) is not written")
    system.validate(allow_hedges=True)
    out = [f"Engine: {_name(system.name, 'system name') if system.name else ''}".rstrip()]
    for role, variables in (("Input", system.inputs), ("Output", system.outputs)):
        for v in variables:
            out += _variable_lines(system, role, v, resolution)
    norms = []
    for key, method in (
        ("conjunction", system.and_method),
        ("disjunction", system.or_method),
        ("implication", system.imp_method),
    ):
        fll = FLL_NORM.get(method)
        if fll is None:
            raise FisFormatError(f"{key} {method!r} has no fuzzylite name")
        norms.append(f"  {key}: {fll}")
    out += ["RuleBlock: ", "  enabled: true", *norms, "  activation: General"]
    for k, r in enumerate(system.rules, start=1):
        out.append(f"  rule: {_rule_text(system, r, k)}")
    return "\n".join(out) + "\n"


def _variable_lines(system: FuzzySystem, role: str, v: Variable, resolution: int) -> list[str]:
    """The ``InputVariable`` or ``OutputVariable`` block of ``v`` (``role``: Input or Output)."""
    out = [
        f"{role}Variable: {_name(v.name, f'{role.lower()} name')}",
        "  enabled: true",
        f"  range: {fll_number(v.range[0])} {fll_number(v.range[1])}",
        "  lock-range: false",
    ]
    if role == "Output":
        weighted = {"sugeno": "TakagiSugeno", "tsukamoto": "Tsukamoto"}.get(system.type)
        agg = FLL_NORM.get(system.agg_method)
        if agg is None:
            raise FisFormatError(f"AggMethod {system.agg_method!r} has no fuzzylite name")
        defuzz = _FIS_DEFUZZ[system.defuzz_method]
        out += [
            f"  aggregation: {agg}",
            f"  defuzzifier: {defuzz} {weighted or resolution}",
            "  default: nan",
            "  lock-previous: false",
        ]
    return out + [f"  term: {term_text(t, v.name)}" for t in v.terms]


def term_text(t: Term, owner: str) -> str:
    """A ``term:`` line's value for set ``t`` of variable ``owner``: name, FLL kind, parameters.

    Example:
        >>> term_text(Term("near", "gaussmf", (2.0, 0.5)), "d")
        'near Gaussian 0.5 2.0'
    """
    name = _name(t.name, f"set name of {owner!r}")
    special = _as_ramp(t)
    if special is not None:
        return f"{name} {special}"
    kind, order = _FIS_TERMS[t.kind]
    params = list(t.params)
    if order is not None:
        inv = [0.0] * len(order)
        for fis_i, fll_i in enumerate(order):
            inv[fll_i] = params[fis_i]
        params = inv
    return f"{name} {kind} {' '.join(fll_number(p) for p in params)}"


def _as_ramp(t: Term) -> str | None:
    """The FLL text of a ``trapmf`` that is a Ramp or a Binary (:data:`FLL_AS_TRAPEZOID`), else ``None``."""
    if t.kind != "trapmf":
        return None
    a, b, c, d = t.params
    if c == d == _FAR:
        return f"Binary {fll_number(a)} inf" if a == b else f"Ramp {fll_number(a)} {fll_number(b)}"
    if a == b == -_FAR:
        return f"Binary {fll_number(d)} -inf" if c == d else f"Ramp {fll_number(d)} {fll_number(c)}"
    return None


def _rule_text(system: FuzzySystem, r: Rule, k: int) -> str:
    def clauses(variables: tuple[Variable, ...], idx: tuple[float, ...], role: str) -> list[str]:
        parts = []
        for v, i in zip(variables, idx, strict=True):
            if i == 0:
                continue
            problem = fuzzylite_hedge_problem(i, role, v)
            if problem is not None:
                raise FisFormatError(f"rule {k}: {problem}, so it cannot be written to an FLL file")
            neg = "not " if i < 0 else ""
            code = hedge_code(i)
            hedge = f"{FUZZYLITE_HEDGES[code]} " if code else ""
            parts.append(f"{v.name} is {neg}{hedge}{v.terms[abs(int(i)) - 1].name}")
        return parts

    ant = clauses(system.inputs, r.antecedent, "input")
    cons = clauses(system.outputs, r.consequent, "output")
    if not ant or not cons:
        raise FisFormatError(f"rule {k}: a rule without antecedent or consequent cannot be written to FLL")
    text = f"if {(' and ' if r.connection == 1 else ' or ').join(ant)} then {' and '.join(cons)}"
    return text if r.weight == 1.0 else f"{text} with {fll_number(r.weight)}"


def dump(system: FuzzySystem, path: str | os.PathLike[str], *, resolution: int = 100) -> None:
    """Write a system to an ``.fll`` file, atomically (see :func:`dumps`)."""
    atomic_write(path, dumps(system, resolution=resolution))
