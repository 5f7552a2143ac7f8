"""Read and write fuzzylite's FLL files (``.fll``), the format of fuzzylite and pyfuzzylite.

The reader takes what fuzzypass evaluates: rule blocks with Mamdani outputs
(``Centroid``, ``Bisector``, ``MeanOfMaximum``, ``SmallestOfMaximum``,
``LargestOfMaximum``), Takagi-Sugeno outputs (``WeightedAverage`` /
``WeightedSum`` over ``Constant`` and ``Linear`` terms) or Tsukamoto outputs
(the same defuzzifiers over Ramp, Sigmoid, SShape, ZShape and Concave terms:
a ``tsukamoto`` system, see :mod:`fuzzypass.fuzzy.tsukamoto`), the terms that
map onto a ``.fis`` kind (:data:`FLL_TERMS`; fuzzylite's own Concave, Cosine,
Spike, Discrete and SemiEllipse map onto the kinds only ``compat="fuzzylite"``
evaluates), rules in fuzzylite's text form (``if a is x and b is not very y
then z is w with 0.5``; the hedges ``seldom``, ``somewhat``, ``very``,
``extremely`` and ``very very`` become fuzzylite's ``.fis`` codes, see
:data:`~fuzzypass.fuzzy.checks.FUZZYLITE_HEDGES`), fuzzylite's norm names and
the defuzzifier's resolution. Everything else is a
:class:`~fuzzypass.fuzzy.fis.FisFormatError` that names the line and the
missing part (``any`` beside other words, a hedge before ``not``, ``Function``
terms outside Takagi-Sugeno outputs, a disabled variable or block, activations
other than ``General``, ...).

An engine with one rule block and outputs of one kind and defuzzifier is a
:class:`~fuzzypass.fuzzy.system.FuzzySystem` (``read(text).system``, and what
:func:`loads` gives), which evaluates as fuzzylite does in ``compat="fuzzylite"``
with the file's resolution as ``points`` (:func:`read` gives it). Any other
engine (several rule blocks, an output in an antecedent, outputs of different
kinds, defuzzifiers, resolutions or aggregations, ``lock-range``,
``lock-previous``, a ``default``) is fuzzylite's engine of rule blocks
(``read(text).network``, :mod:`fuzzypass.fuzzy.fll_network`), evaluated by
``read(text).evaluate(x)`` in fuzzylite's order; :func:`loads` refuses it,
naming what makes it one, since it is no single system.

The writer produces fuzzylite's layout, with numbers in ``repr`` precision,
so ``loads(dumps(s)) == s`` for every system FLL can express (``version`` is
``None`` after reading); :func:`dumps_engine` writes what :func:`read` gives,
an engine of rule blocks too, which reads back to the same bits
(:mod:`fuzzypass.fuzzy.fll_engine_write`).

This module is the format's public face: the reader is in
:mod:`fuzzypass.fuzzy.fll_read`, the writer (:func:`dumps`, :func:`dump`) in
:mod:`fuzzypass.fuzzy.fll_write`, and the names both use (:data:`FLL_TERMS`,
:data:`FLL_DEFUZZIFIERS`, ...) in :mod:`fuzzypass.fuzzy.fll_vocabulary`.

Example:
    >>> text = '''Engine: dimmer
    ... InputVariable: ambient
    ...   range: 0.0 1.0
    ...   term: dark Triangle 0.0 0.25 0.5
    ...   term: bright Triangle 0.5 0.75 1.0
    ... OutputVariable: power
    ...   range: 0.0 1.0
    ...   aggregation: Maximum
    ...   defuzzifier: Centroid 200
    ...   term: low Triangle 0.0 0.25 0.5
    ...   term: high Triangle 0.5 0.75 1.0
    ... RuleBlock:
    ...   conjunction: none
    ...   implication: Minimum
    ...   rule: if ambient is dark then power is high
    ...   rule: if ambient is not dark then power is low with 0.5
    ... '''
    >>> engine = read(text)
    >>> engine.resolution, engine.system.rules[1]
    (200, Rule(antecedent=(-1,), consequent=(1,), weight=0.5, connection=1))
    >>> loads(dumps(engine.system)) == engine.system
    True
    >>> loads(text.replace("Triangle 0.0 0.25 0.5", "Triangle 0.0 0.25"), source="d.fll")
    Traceback (most recent call last):
        ...
    fuzzypass.fuzzy.fis.FisFormatError: d.fll, line 4: expected 3 parameters for Triangle, got 2
"""

from __future__ import annotations

import os
from pathlib import Path

from fuzzypass.fuzzy import fll_read
from fuzzypass.fuzzy.file_format import MAX_BYTES, FisFormatError, check_compat
from fuzzypass.fuzzy.fll_engine_write import dump_engine, dumps_engine
from fuzzypass.fuzzy.fll_read import FllEngine
from fuzzypass.fuzzy.fll_vocabulary import FLL_AS_TRAPEZOID, FLL_DEFUZZIFIERS, FLL_TERMS
from fuzzypass.fuzzy.fll_write import dump, dumps
from fuzzypass.fuzzy.system import FuzzySystem

__all__ = [
    "FLL_AS_TRAPEZOID",
    "FLL_DEFUZZIFIERS",
    "FLL_TERMS",
    "FllEngine",
    "dump",
    "dump_engine",
    "dumps",
    "dumps_engine",
    "load",
    "load_text",
    "loads",
    "read",
]


def read(text: str, *, source: str | None = None) -> FllEngine:
    r"""Read an FLL text: the system and the resolution fuzzylite evaluates it with.

    Args:
        text: The file's text.
        source: The file name for error messages.

    Returns:
        The engine (its system is validated).

    Raises:
        FisFormatError: Naming the line and what is wrong or not supported.

    Example:
        >>> read("InputVariable: x\n range: 0 1\n term: a Function x*x")
        Traceback (most recent call last):
            ...
        fuzzypass.fuzzy.fis.FisFormatError: line 3: term 'a': Function terms are not supported in inputs
    """
    if len(text) > MAX_BYTES:
        raise FisFormatError(f"text is larger than {MAX_BYTES} characters", None, source)
    return fll_read.parse(text, source)


def loads(text: str, *, compat: str = "fuzzylite", source: str | None = None) -> FuzzySystem:
    r"""Read a fuzzy system from an FLL text (see :func:`read`).

    ``compat`` is checked as :func:`fuzzypass.fuzzy.fis.loads` checks it; the
    system is the same in every mode (evaluate it in ``compat="fuzzylite"`` to
    get fuzzylite's results).

    Example:
        >>> loads("Engine: e\nInputVariable: x\n range: 0 1\n term: a Triangle 0 0.5 1\n"
        ...       "OutputVariable: y\n range: 0 1\n term: c Constant 0.5\n"
        ...       "  defuzzifier: WeightedAverage TakagiSugeno\n"
        ...       "RuleBlock:\n rule: if x is a then y is c").type
        'sugeno'
    """
    check_compat(compat)
    return _system(read(text, source=source), source)


def load_text(path: str | os.PathLike[str]) -> str:
    """The text of a file (refused beyond :data:`~fuzzypass.fuzzy.fis.MAX_BYTES`; UTF-8 or Latin-1)."""
    p = Path(path)
    with p.open("rb") as f:
        data = f.read(MAX_BYTES + 1)
    if len(data) > MAX_BYTES:
        raise FisFormatError(f"file is larger than {MAX_BYTES} bytes", None, p.name)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def load(path: str | os.PathLike[str], *, compat: str = "fuzzylite") -> FuzzySystem:
    """Read a fuzzy system from an ``.fll`` file (errors name the file and the line)."""
    check_compat(compat)
    return _system(read(load_text(path), source=Path(path).name), Path(path).name)


def _system(engine: FllEngine, source: str | None) -> FuzzySystem:
    """The engine's fuzzy system, refused for an engine of rule blocks (it is no single system)."""
    if engine.system is None:
        what, line = engine.why or ("an engine of rule blocks", None)
        raise FisFormatError(
            f"{what}: this engine is no single fuzzy system; fuzzypass evaluates it as fuzzylite does "
            "with fuzzypass.fuzzy.fll.read(...).evaluate or fuzzypass fis eval, and nothing else takes it",
            line,
            source,
        )
    return engine.system
