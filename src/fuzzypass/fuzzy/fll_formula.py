r"""fuzzylite's ``Function`` terms: their formulas, parsed once and evaluated on whole arrays.

A formula is what follows ``Function`` on an FLL ``term:`` line
(``term: fx Function sin(inputX)/inputX``). fuzzypass reads the part of
fuzzylite 6's language that its CLI evaluates (each rule below was checked
against the CLI of Debian's ``fuzzylite`` package):

- numbers (``2``, ``.5``, ``1e3``; no sign in an exponent, which fuzzylite reads
  as an operator), ``inf`` and ``nan``;
- names: the engine's variables, which hold their values of the row, and ``x``,
  the term's argument (for a Takagi-Sugeno output, the rule's activation degree);
- ``~`` negation, binding tightest (``~2^2`` is 4; fuzzylite has no unary minus:
  ``-a`` is refused), then ``^`` (right to left: ``2^3^2`` is 512), then ``*``,
  ``/`` and ``%`` (C's ``fmod``), then ``+`` and ``-``, the last two levels left
  to right;
- the functions of one argument ``sin cos tan asin acos atan sinh cosh tanh
  asinh acosh atanh log log10 log1p exp sqrt abs fabs floor ceil round``
  (``round`` halves away from zero, as ``floor(x + 0.5)`` above zero and
  ``ceil(x - 0.5)`` below it), and of two ``pow atan2 fmod min max`` (``min``
  and ``max`` pass over a NaN) and the comparisons ``eq neq gt ge lt le`` (1 or
  0, equal within fuzzylite's tolerance of 1e-6).

fuzzylite's ``!``, ``and`` and ``or`` are refused (its CLI gives results no
reading of them explains, such as ``2 or 0`` being 0), as is anything else.

Example:
    >>> import numpy as np
    >>> f = parse("sin(inputX)/inputX")
    >>> f.names
    frozenset({'inputX'})
    >>> f.evaluate({"inputX": np.array([0.5, 2.0])}).round(6).tolist()
    [0.958851, 0.454649]
    >>> parse("2^3^2").evaluate({}).item(), parse("~2^2").evaluate({}).item()
    (512.0, 4.0)
    >>> parse("-a")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    fuzzypass.fuzzy.fll_formula.FormulaError: '-' at character 1 needs a value before it (fuzzylite ...
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzypass.fuzzy.compat import FL_EPS
from fuzzypass.util import BoolArray, FloatArray

__all__ = ["FUNCTIONS", "Formula", "FormulaError", "function_term", "parse"]

#: Longest formula read (characters).
MAX_FORMULA = 10_000
_NESTING = 100


class FormulaError(ValueError):
    """A formula fuzzypass does not read, and why."""


def _round(a: FloatArray) -> FloatArray:
    return np.where(a > 0, np.floor(a + 0.5), np.ceil(a - 0.5))


def _equal(a: FloatArray, b: FloatArray) -> BoolArray:
    """Equal as fuzzylite compares: within 1e-6, or both NaN."""
    same: BoolArray = (a == b) | (np.abs(a - b) < FL_EPS) | (np.isnan(a) & np.isnan(b))
    return same


def _truth(
    f: Callable[[FloatArray, FloatArray], BoolArray],
) -> Callable[[FloatArray, FloatArray], FloatArray]:
    return lambda a, b: np.asarray(f(a, b), dtype=float)


_UNARY: dict[str, Callable[[FloatArray], FloatArray]] = {
    **{n: getattr(np, n) for n in ("sin", "cos", "tan", "sinh", "cosh", "tanh", "log", "log10", "log1p")},
    **{n: getattr(np, n) for n in ("exp", "sqrt", "floor", "ceil")},
    **{n: getattr(np, "arc" + n[1:]) for n in ("asin", "acos", "atan", "asinh", "acosh", "atanh")},
    "abs": np.abs,
    "fabs": np.abs,
    "round": _round,
}
_BINARY: dict[str, Callable[[FloatArray, FloatArray], FloatArray]] = {
    "pow": np.power,
    "atan2": np.arctan2,
    "fmod": np.fmod,
    "min": np.fmin,
    "max": np.fmax,
    "eq": _truth(_equal),
    "neq": _truth(lambda a, b: ~_equal(a, b)),
    "gt": _truth(lambda a, b: ~_equal(a, b) & (a > b)),
    "ge": _truth(lambda a, b: _equal(a, b) | (a > b)),
    "lt": _truth(lambda a, b: ~_equal(a, b) & (a < b)),
    "le": _truth(lambda a, b: _equal(a, b) | (a < b)),
}
#: The functions a formula may call, with the number of arguments each takes.
FUNCTIONS: dict[str, int] = {**dict.fromkeys(_UNARY, 1), **dict.fromkeys(_BINARY, 2)}
_OPERATORS: dict[str, Callable[[FloatArray, FloatArray], FloatArray]] = {
    "+": np.add,
    "-": np.subtract,
    "*": np.multiply,
    "/": np.divide,
    "%": np.fmod,
    "^": np.power,
}
_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE]\d+)?(?![\w.]))|(?P<badnum>(?:\d|\.\d)[\w.]*(?:(?<=[eE])[-+]\d*)?)|(?P<name>[A-Za-z_][A-Za-z0-9_.]*)"
    r"|(?P<op>[-+*/%^~(),])|(?P<bad>\S))",
    re.ASCII,
)

# A node: ("num", value) | ("var", name) | ("neg", node) | ("op", symbol, left, right) | ("call", name, args)
Node = tuple[Any, ...]


@dataclass(frozen=True)
class Formula:
    """A parsed formula.

    Attributes:
        text: The formula as written.
        tree: Its expression tree (nested tuples).
        names: The names it reads (variables and ``x``).
    """

    text: str
    tree: Node
    names: frozenset[str]

    def evaluate(self, values: Mapping[str, FloatArray | float]) -> FloatArray:
        """The formula on arrays: ``values`` maps each name to an array (all of one shape) or a number.

        Example:
            >>> parse("fabs(a - b) % 3").evaluate({"a": np.array([1.0, 9.0]), "b": 2.0}).tolist()
            [1.0, 1.0]
        """
        with np.errstate(all="ignore"):
            return np.asarray(_value(self.tree, values), dtype=float)

    def reads_problem(self, inputs: list[str], outputs: list[str], own: int) -> str | None:
        """What is wrong with the names read by a formula of output ``own`` of an engine, if anything.

        It may read ``x``, the inputs and the outputs fuzzylite defuzzifies before
        its own (their values of this row); a later output would hold its value of
        the row before, which fuzzypass does not keep.

        Example:
            >>> parse("y1 + z").reads_problem(["z"], ["y1", "y2"], 1) is None
            True
            >>> print(parse("y2").reads_problem(["z"], ["y1", "y2"], 0))  # doctest: +ELLIPSIS
            the formula reads 'y2', an output fuzzylite defuzzifies after 'y1' (the formula would see ...
        """
        for used in sorted(self.names - {"x", *inputs, *outputs[:own]}):
            if used in outputs:
                return (
                    f"the formula reads {used!r}, an output fuzzylite defuzzifies after {outputs[own]!r} "
                    "(the formula would see its value of the row before): not supported"
                )
            return f"the formula reads {used!r}, which is no variable of the engine (nor x, its argument)"
        return None


def _value(node: Node, values: Mapping[str, FloatArray | float]) -> FloatArray | float:
    kind = node[0]
    if kind == "num":
        return float(node[1])
    if kind == "var":
        return values[node[1]]
    if kind == "neg":
        return -np.asarray(_value(node[1], values))
    if kind == "op":
        return _OPERATORS[node[1]](np.asarray(_value(node[2], values)), np.asarray(_value(node[3], values)))
    args = [np.asarray(_value(a, values), dtype=float) for a in node[2]]
    return _UNARY[node[1]](args[0]) if len(args) == 1 else _BINARY[node[1]](args[0], args[1])


def _tokens(text: str) -> list[tuple[str, str, int]]:
    out = []
    for m in _TOKEN.finditer(text):
        kind = m.lastgroup
        if kind is None:
            continue
        value = m.group(kind)
        if kind == "bad":
            what = "is not supported (only arithmetic)" if value in "!<>=&|" else "is not part of a formula"
            raise FormulaError(f"{value!r} at character {m.start(kind) + 1} {what}")
        if kind == "badnum":
            raise FormulaError(
                f"{value!r} at character {m.start(kind) + 1} is not a number fuzzylite reads "
                "(digits, one '.', and an exponent without a sign)"
            )
        out.append((kind, value, m.start(kind) + 1))
    return out


class _Parser:
    """Precedence climbing over the tokens: sum, product, power, negation, atom."""

    def __init__(self, text: str) -> None:
        self.toks = _tokens(text)
        self.i = 0
        self.depth = 0

    def peek(self) -> tuple[str, str, int]:
        return self.toks[self.i] if self.i < len(self.toks) else ("end", "", 0)

    def take(self, value: str) -> bool:
        if self.peek()[1] == value and self.peek()[0] == "op":
            self.i += 1
            return True
        return False

    def binary(self, level: tuple[str, ...], operand: Callable[[], Node]) -> Node:
        node = operand()
        while self.peek()[0] == "op" and self.peek()[1] in level:
            op = self.toks[self.i][1]
            self.i += 1
            node = ("op", op, node, operand())
        return node

    def nest(self, inner: Callable[[], Node]) -> Node:
        """``inner()`` one level deeper (parentheses, ``~`` and ``^`` nest), at most :data:`_NESTING`."""
        self.depth += 1
        if self.depth > _NESTING:
            raise FormulaError(f"the formula nests deeper than {_NESTING} levels")
        node = inner()
        self.depth -= 1
        return node

    def sum(self) -> Node:
        return self.nest(lambda: self.binary(("+", "-"), self.product))

    def product(self) -> Node:
        return self.binary(("*", "/", "%"), self.power)

    def power(self) -> Node:
        base = self.negation()
        if self.take("^"):
            return ("op", "^", base, self.nest(self.power))  # right to left, as fuzzylite
        return base

    def negation(self) -> Node:
        if self.take("~"):
            return ("neg", self.nest(self.negation))
        return self.atom()

    def atom(self) -> Node:
        kind, value, at = self.peek()
        self.i += 1
        if kind == "num":
            return ("num", float(value))
        if kind == "name":
            if value in ("and", "or"):
                raise FormulaError(f"{value!r} at character {at} is not supported (only arithmetic)")
            if self.take("("):
                return self.call(value, at)
            if value in ("inf", "nan"):
                return ("num", float(value))
            return ("var", value)
        if kind == "op" and value == "(":
            node = self.sum()
            if not self.take(")"):
                raise FormulaError(f"the '(' at character {at} is not closed")
            return node
        if kind == "end":
            raise FormulaError("the formula ends where a value is expected")
        if value in "-+*/%^":
            raise FormulaError(
                f"{value!r} at character {at} needs a value before it"
                + (" (fuzzylite negates with '~')" if value == "-" else "")
            )
        raise FormulaError(f"{value!r} at character {at} is not expected here")

    def call(self, name: str, at: int) -> Node:
        if name not in FUNCTIONS:
            raise FormulaError(f"unknown function {name!r} at character {at} (known: {', '.join(FUNCTIONS)})")
        args = [] if self.take(")") else [self.sum()]
        while args and not self.take(")"):
            if not self.take(","):
                raise FormulaError(f"expected ',' or ')' in the call of {name!r} at character {at}")
            args.append(self.sum())
        if len(args) != FUNCTIONS[name]:
            raise FormulaError(
                f"{name!r} takes {FUNCTIONS[name]} argument(s), got {len(args)} at character {at}"
            )
        return ("call", name, tuple(args))


def _names(node: Node) -> set[str]:
    if node[0] == "var":
        return {node[1]}
    if node[0] == "neg":
        return _names(node[1])
    if node[0] == "op":
        return _names(node[2]) | _names(node[3])
    if node[0] == "call":
        return set().union(*(_names(a) for a in node[2]))
    return set()


def function_term(value: str) -> Formula:
    """The formula of an FLL ``term:`` line's value ``name Function formula``.

    Example:
        >>> function_term("fx Function sin(inputX) / inputX").text
        'sin(inputX) / inputX'
    """
    parts = value.split(None, 2)
    return parse(parts[2] if len(parts) > 2 else "")


def parse(text: str) -> Formula:
    """The formula of a ``Function`` term.

    Raises:
        FormulaError: What in the text fuzzypass does not read, and where (characters from 1).

    Example:
        >>> parse("fabs(outputFx-trueFx)").names == {"outputFx", "trueFx"}
        True
    """
    if len(text) > MAX_FORMULA:
        raise FormulaError(f"a formula of {len(text)} characters is longer than {MAX_FORMULA}")
    if not text.strip():
        raise FormulaError("a Function term needs a formula")
    p = _Parser(text)
    tree = p.sum()
    kind, value, at = p.peek()
    if kind == "name" and value in ("and", "or"):
        raise FormulaError(f"{value!r} at character {at} is not supported (only arithmetic)")
    if kind != "end":
        raise FormulaError(f"{value!r} at character {at} is not expected after a complete formula")
    return Formula(text.strip(), tree, frozenset(_names(tree)))
