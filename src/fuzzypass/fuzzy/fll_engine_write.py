r"""fuzzylite's engines of rule blocks written back as FLL (:func:`dumps_engine`).

What :func:`fuzzypass.fuzzy.fll.read` gives (an :class:`~fuzzypass.fuzzy.fll_network.FllEngine`)
is written in fuzzylite's layout: a single system through
:func:`fuzzypass.fuzzy.fll_write.dumps` with the engine's resolution, an engine of rule blocks
with every input's ``lock-range``, every output's aggregation (``none`` where it has none),
defuzzifier and resolution, ``default``, ``lock-previous`` and ``lock-range``, its ``Function``
terms' formulas as read, and each block with its norms and its rules in their order (chained
clauses, ``variable is any``, hedges, ``not`` and weights as the rules say them). Reading the
text back gives an engine that evaluates to the same bits (``tests/test_fll_engine_write.py``
checks every Debian example, and the fuzzylite CLI on the written files).

A block the file gave no conjunction or disjunction is written with the minimum and the
maximum, the norms fuzzypass used for it (fuzzylite itself refuses such a rule without one).

Example:
    >>> from fuzzypass.fuzzy import fll
    >>> text = '''Engine: chained
    ... InputVariable: x
    ...   range: 0 1
    ...   term: low Triangle 0 0 1
    ... OutputVariable: y
    ...   range: 0 1
    ...   lock-previous: true
    ...   defuzzifier: WeightedAverage TakagiSugeno
    ...   term: f Function x * 2
    ... RuleBlock: only
    ...   rule: if x is any then y is f
    ... '''
    >>> written = dumps_engine(fll.read(text))
    >>> print(written.splitlines()[-1])
      rule: if x is any then y is f
    >>> fll.read(written).evaluate([[0.3]]).tolist() == fll.read(text).evaluate([[0.3]]).tolist()
    True
"""

from __future__ import annotations

import os

from fuzzypass.fuzzy.checks import FUZZYLITE_HEDGES, hedge_code
from fuzzypass.fuzzy.file_format import FisFormatError
from fuzzypass.fuzzy.fll_network import FllBlock, FllEngine, FllNetwork, FllRule
from fuzzypass.fuzzy.fll_vocabulary import FLL_DEFUZZIFIERS, KEYWORDS, NAME
from fuzzypass.fuzzy.fll_write import FLL_NORM, dumps, fll_number, term_text
from fuzzypass.fuzzy.system import Variable
from fuzzypass.util import atomic_write

__all__ = ["dump_engine", "dumps_engine"]

_FIS_DEFUZZ = {v: k for k, v in FLL_DEFUZZIFIERS.items()}
_WEIGHTED = {"sugeno": "TakagiSugeno", "tsukamoto": "Tsukamoto"}


def _name(text: str, what: str) -> str:
    if NAME.fullmatch(text) is None or text in KEYWORDS:
        raise FisFormatError(f"{what} {text!r} cannot be written to an FLL file (letters, digits, '_', '.')")
    return text


def _norm(key: str, method: str | None) -> str:
    if method is None:
        return f"  {key}: none"
    fll = FLL_NORM.get(method)
    if fll is None:
        raise FisFormatError(f"{key} {method!r} has no fuzzylite name")
    return f"  {key}: {fll}"


def dumps_engine(engine: FllEngine) -> str:
    r"""The FLL text of an engine (a single system, or an engine of rule blocks), with ``\n`` line ends.

    Raises:
        FisFormatError: Something FLL cannot express (a name with spaces, a norm fuzzylite lacks).
    """
    if engine.network is None:
        if engine.system is None:
            raise FisFormatError("an FllEngine needs a system or a network")
        return dumps(engine.system, resolution=engine.resolution or 100)
    net = engine.network
    out = [f"Engine: {_name(net.name, 'engine name') if net.name else ''}".rstrip()]
    locks = net.input_locks or (False,) * len(net.inputs)
    for v, lock in zip(net.inputs, locks, strict=True):
        out += [f"InputVariable: {_name(v.name, 'input name')}", "  enabled: true"]
        out += [
            f"  range: {fll_number(v.range[0])} {fll_number(v.range[1])}",
            f"  lock-range: {str(lock).lower()}",
        ]
        out += [f"  term: {term_text(t, v.name)}" for t in v.terms]
    for o, v in enumerate(net.outputs):
        out += _output_lines(net, o, v)
    for block in net.blocks:
        out += _block_lines(net, block)
    return "\n".join(out) + "\n"


def _output_lines(net: FllNetwork, o: int, v: Variable) -> list[str]:
    """The ``OutputVariable`` block of output ``o``: its settings, then its terms (formulas as read)."""
    s = net.settings[o]
    formulas = {t: f.text for p, t, f in net.formulas if p == o}
    aggregation = "none" if s.aggregation is None else FLL_NORM.get(s.aggregation)
    if aggregation is None:
        raise FisFormatError(f"output {v.name!r}: aggregation {s.aggregation!r} has no fuzzylite name")
    weighted = _WEIGHTED.get(s.kind, s.resolution)
    out = [
        f"OutputVariable: {_name(v.name, 'output name')}",
        "  enabled: true",
        f"  range: {fll_number(v.range[0])} {fll_number(v.range[1])}",
        f"  lock-range: {str(s.lock_range).lower()}",
        f"  aggregation: {aggregation}",
        f"  defuzzifier: {_FIS_DEFUZZ[s.defuzzifier]} {weighted}",
        f"  default: {fll_number(s.default)}",
        f"  lock-previous: {str(s.lock_previous).lower()}",
    ]
    for t, term in enumerate(v.terms):
        text = (
            f"{_name(term.name, f'set name of {v.name!r}')} Function {formulas[t]}" if t in formulas else None
        )
        out.append(f"  term: {text or term_text(term, v.name)}")
    return out


def _block_lines(net: FllNetwork, block: FllBlock) -> list[str]:
    """A ``RuleBlock``: its name, norms and rules."""
    head = f"RuleBlock: {_name(block.name, 'rule block name') if block.name else ''}".rstrip()
    out = [head, "  enabled: true", _norm("conjunction", block.conjunction)]
    out += [_norm("disjunction", block.disjunction), _norm("implication", block.implication)]
    out.append("  activation: General")
    return out + [f"  rule: {_rule_text(net, rule)}" for rule in block.rules]


def _clause(v: Variable, idx: float) -> str:
    """``variable is [not] [hedge] term`` of a rule index (0: ``variable is any``)."""
    if idx == 0:
        return f"{v.name} is any"
    code = hedge_code(idx)
    hedge = f"{FUZZYLITE_HEDGES[code]} " if code else ""
    return f"{v.name} is {'not ' if idx < 0 else ''}{hedge}{v.terms[abs(int(idx)) - 1].name}"


def _rule_text(net: FllNetwork, rule: FllRule) -> str:
    variables = (*net.inputs, *net.outputs)
    ant = [_clause(variables[k], idx) for k, idx in rule.clauses]
    cons = [_clause(v, idx) for v, idx in zip(net.outputs, rule.consequent, strict=True) if idx != 0]
    text = f"if {(' and ' if rule.connection == 1 else ' or ').join(ant)} then {' and '.join(cons)}"
    return text if rule.weight == 1.0 else f"{text} with {fll_number(rule.weight)}"


def dump_engine(engine: FllEngine, path: str | os.PathLike[str]) -> None:
    """Write an engine to an ``.fll`` file, atomically (see :func:`dumps_engine`)."""
    atomic_write(path, dumps_engine(engine))
