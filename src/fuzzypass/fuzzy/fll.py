"""Read and write fuzzylite's FLL files (``.fll``), the format of fuzzylite and pyfuzzylite.

The reader takes what fuzzypass evaluates: one rule block, Mamdani outputs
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
missing part (``any``, a hedge before ``not``, ``Function`` terms,
hybrid engines, chained rules with an output in an antecedent, outputs with
different resolutions, ``lock-range``, a ``default`` other than ``nan``, ...).
The system it returns evaluates as fuzzylite does in ``compat="fuzzylite"``,
with the file's resolution as ``points`` (:func:`read` gives it).

The writer produces fuzzylite's layout, with numbers in ``repr`` precision,
so ``loads(dumps(s)) == s`` for every system FLL can express (``version`` is
``None`` after reading).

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

import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from fuzzypass.fuzzy.checks import FUZZYLITE_HEDGES, fuzzylite_hedge_problem, hedge_code, params_problem
from fuzzypass.fuzzy.fis import COMPAT_MODES, MAX_BYTES, FisFormatError
from fuzzypass.fuzzy.membership import fuzzylite_trapezoid
from fuzzypass.fuzzy.norms import NORMS
from fuzzypass.fuzzy.system import FuzzySystem, Rule, SystemError_, Term, Variable
from fuzzypass.fuzzy.tsukamoto import FAR as _FAR
from fuzzypass.fuzzy.tsukamoto import term_problem as tsukamoto_term_problem
from fuzzypass.util import atomic_write

__all__ = [
    "FLL_AS_TRAPEZOID",
    "FLL_DEFUZZIFIERS",
    "FLL_TERMS",
    "FllEngine",
    "dump",
    "dumps",
    "load",
    "load_text",
    "loads",
    "read",
]

#: fuzzylite term name -> (``.fis`` kind, order: for each ``.fis`` parameter, the
#: index of the FLL parameter it is; ``None``: as many as the system needs, same order).
FLL_TERMS: dict[str, tuple[str, tuple[int, ...] | None]] = {
    "Triangle": ("trimf", (0, 1, 2)),
    "Trapezoid": ("trapmf", (0, 1, 2, 3)),
    "Gaussian": ("gaussmf", (1, 0)),  # mean sd -> [sigma c]
    "GaussianProduct": ("gauss2mf", (1, 0, 3, 2)),  # meanA sdA meanB sdB -> [s1 c1 s2 c2]
    "Bell": ("gbellmf", (1, 2, 0)),  # center width slope -> [a b c]
    "Sigmoid": ("sigmf", (1, 0)),  # inflection slope -> [a c]
    "SigmoidDifference": ("dsigmf", (1, 0, 2, 3)),  # left rising falling right -> [a1 c1 a2 c2]
    "SigmoidProduct": ("psigmf", (1, 0, 2, 3)),
    "SShape": ("smf", (0, 1)),
    "ZShape": ("zmf", (0, 1)),
    "PiShape": ("pimf", (0, 1, 2, 3)),
    "Constant": ("constant", (0,)),
    "Linear": ("linear", None),
    # fuzzylite's own kinds, evaluated in compat="fuzzylite" only
    "Concave": ("concavemf", (0, 1)),  # inflection end
    "Cosine": ("cosinemf", (0, 1)),  # center width
    "Spike": ("spikemf", (0, 1)),  # center width
    "Discrete": ("discretemf", None),  # x1 y1 x2 y2 ...
    "SemiEllipse": ("semiellipsemf", (0, 1)),  # start end (fuzzylite 7)
}
_FIS_TERMS = {kind: (name, order) for name, (kind, order) in FLL_TERMS.items()}

#: fuzzylite terms read as an exact ``trapmf`` (for every finite input): Ramp, Rectangle, Binary.
FLL_AS_TRAPEZOID: tuple[str, ...] = ("Ramp", "Rectangle", "Binary")

#: fuzzylite defuzzifier name -> ``.fis`` ``DefuzzMethod``.
FLL_DEFUZZIFIERS: dict[str, str] = {
    "Centroid": "centroid",
    "Bisector": "bisector",
    "MeanOfMaximum": "mom",
    "SmallestOfMaximum": "som",
    "LargestOfMaximum": "lom",
    "WeightedAverage": "wtaver",
    "WeightedSum": "wtsum",
}
_FIS_DEFUZZ = {v: k for k, v in FLL_DEFUZZIFIERS.items()}

# fuzzylite norm name -> .fis name (AlgebraicSum is MATLAB's probor).
_NORM_NAMES = {n.fuzzylite: n.name for n in NORMS.values() if n.fuzzylite is not None}
_FLL_NORM = {n.name: n.fuzzylite for n in NORMS.values() if n.fuzzylite is not None}
_FLL_NORM["algebraic_product"] = "AlgebraicProduct"
_FLL_NORM["algebraic_sum"] = "AlgebraicSum"

_HEDGES = ("any", "very", "somewhat", "extremely", "seldom")
# The hedge words fuzzypass reads -> their .fis code (the hundredths of a rule index).
_HEDGE_CODES = {word: code for code, word in FUZZYLITE_HEDGES.items()}
_KEYWORDS = {"if", "is", "and", "or", "then", "with", "not", *_HEDGES}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*", re.ASCII)
_TOLERATED = {"description", "enabled", "lock-range", "lock-previous", "default", "activation"}


@dataclass(frozen=True)
class FllEngine:
    """What :func:`read` makes of an FLL file.

    Attributes:
        system: The fuzzy system.
        resolution: The defuzzifier's resolution (the ``points`` to evaluate
            it with in ``compat="fuzzylite"``), ``None`` for Takagi-Sugeno.
    """

    system: FuzzySystem
    resolution: int | None


@dataclass
class _Var:
    name: str
    line: int
    output: bool
    range: tuple[float, float] | None = None
    terms: list[Term] = field(default_factory=list)
    defuzz: tuple[str, int | None, int] | None = None  # (.fis name, resolution, line)
    weighted: str = "Automatic"  # a weighted defuzzifier's type: Automatic, TakagiSugeno or Tsukamoto
    aggregation: tuple[str | None, int] | None = None


def _number(text: str, line: int, source: str | None, what: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise FisFormatError(f"{what}: {text!r} is not a number", line, source) from None


class _Reader:
    def __init__(self, text: str, source: str | None) -> None:
        self.text = text
        self.source = source
        self.name = ""
        self.vars: list[_Var] = []
        self.blocks = 0
        self.norms: dict[str, tuple[str | None, int]] = {}
        self.rules: list[tuple[int, str]] = []
        self.deferred: FisFormatError | None = None

    def fail(self, message: str, line: int | None) -> FisFormatError:
        return FisFormatError(message, line, self.source)

    def scan(self) -> None:
        section: str | None = None
        var: _Var | None = None
        for n, raw in enumerate(self.text.replace("\r\n", "\n").replace("\r", "\n").split("\n"), 1):
            body = raw.split("#", 1)[0].strip()
            if not body:
                continue
            key, sep, value = body.partition(":")
            key, value = key.strip(), value.strip()
            if not sep:
                raise self.fail(f"expected 'key: value', got {body[:60]!r}", n)
            if key == "Engine":
                section, self.name = "engine", value
            elif key in ("InputVariable", "OutputVariable"):
                if _NAME.fullmatch(value) is None:
                    raise self.fail(f"{key} needs a name (letters, digits, '_' or '.'), got {value!r}", n)
                var = _Var(value, n, key == "OutputVariable")
                self.vars.append(var)
                section = "var"
            elif key == "RuleBlock":
                self.blocks += 1
                if self.blocks > 1:
                    raise self.fail(
                        "a second RuleBlock: engines with several rule blocks (fuzzylite's hybrid engines) "
                        "are not supported",
                        n,
                    )
                section = "rules"
            elif section is None:
                raise self.fail(f"{key!r} before any Engine, InputVariable, OutputVariable or RuleBlock", n)
            else:
                self.entry(section, var, key, value, n)

    def entry(self, section: str, var: _Var | None, key: str, value: str, n: int) -> None:
        if key in _TOLERATED:
            try:
                self.tolerated(key, value, n, var if section == "var" else None)
            except FisFormatError as exc:  # reported after the engine-level refusals, as a term kind
                self.deferred = self.deferred or exc
        elif section == "var" and var is not None:
            if key == "range":
                parts = value.split()
                if len(parts) != 2:
                    raise self.fail(f"range needs 2 numbers, got {len(parts)}", n)
                var.range = (
                    _number(parts[0], n, self.source, "range"),
                    _number(parts[1], n, self.source, "range"),
                )
            elif key == "term":
                try:
                    var.terms.append(self.term(value, n))
                except FisFormatError as exc:
                    # A kind fuzzypass lacks: reported after the engine-level refusals (hybrid, Tsukamoto).
                    if "terms are not supported" not in exc.message:
                        raise
                    self.deferred = self.deferred or exc
            elif key == "aggregation" and var.output:
                var.aggregation = (self.norm(value, n, "aggregation", ("s", "sum")), n)
            elif key == "defuzzifier" and var.output:
                var.defuzz = self.defuzzifier(value, n)
                parts = value.split()
                var.weighted = parts[1] if var.defuzz[1] is None and len(parts) > 1 else "Automatic"
            else:
                raise self.fail(f"unknown key {key!r} in {'Output' if var.output else 'Input'}Variable", n)
        elif section == "rules":
            if key == "rule":
                self.rules.append((n, value))
            elif key in ("conjunction", "implication"):
                self.norms[key] = (self.norm(value, n, key, ("t",)), n)
            elif key == "disjunction":
                self.norms[key] = (self.norm(value, n, key, ("s",)), n)
            else:
                raise self.fail(f"unknown key {key!r} in RuleBlock", n)
        else:
            raise self.fail(f"unknown key {key!r} in Engine", n)

    def tolerated(self, key: str, value: str, n: int, var: _Var | None) -> None:
        low = value.lower()
        if key == "enabled" and low != "true":
            raise self.fail("enabled: false (a disabled variable or rule block) is not supported", n)
        if key == "lock-range" and low != "false":
            raise self.fail(
                "lock-range: true is not supported (fuzzylite clips values to the range; fuzzypass does not)",
                n,
            )
        if key == "lock-previous" and low != "false":
            raise self.fail("lock-previous: true is not supported (fuzzypass keeps no previous output)", n)
        if key == "default" and low != "nan":
            raise self.fail(
                f"default: {value} is not supported (an output no rule triggered is NaN in fuzzylite mode)", n
            )
        if key == "activation" and value not in ("General", "none", ""):
            raise self.fail(f"activation: {value} is not supported (only General)", n)

    def norm(self, value: str, n: int, what: str, kinds: tuple[str, ...]) -> str | None:
        if value in ("none", ""):
            return None
        name = _NORM_NAMES.get(value)
        expected = sorted(k for k, v in _NORM_NAMES.items() if NORMS[v].kind in kinds)
        if name is None or NORMS[name].kind not in kinds:
            raise self.fail(f"unknown {what} {value!r} (expected one of {', '.join(expected)} or none)", n)
        return name

    def defuzzifier(self, value: str, n: int) -> tuple[str, int | None, int]:
        parts = value.split()
        if not parts or parts[0] not in FLL_DEFUZZIFIERS:
            raise self.fail(
                f"unknown defuzzifier {value!r} (expected one of {', '.join(FLL_DEFUZZIFIERS)})", n
            )
        name = FLL_DEFUZZIFIERS[parts[0]]
        if name in ("wtaver", "wtsum"):
            kind = parts[1] if len(parts) > 1 else "Automatic"
            if kind not in ("Automatic", "TakagiSugeno", "Tsukamoto") or len(parts) > 2:
                raise self.fail(f"unknown {parts[0]} type {' '.join(parts[1:])!r}", n)
            return name, None, n
        if len(parts) > 2:
            raise self.fail(f"{parts[0]} takes one resolution, got {' '.join(parts[1:])!r}", n)
        resolution = 100
        if len(parts) == 2:
            r = _number(parts[1], n, self.source, "resolution")
            if not (r.is_integer() and 2 <= r <= 100_000):
                raise self.fail(f"resolution must be a whole number in 2..100000, got {parts[1]}", n)
            resolution = int(r)
        return name, resolution, n

    def term(self, value: str, n: int) -> Term:
        parts = value.split()
        if len(parts) < 2:
            raise self.fail("a term needs a name and a kind ('term: name Triangle a b c')", n)
        name, kind, args = parts[0], parts[1], parts[2:]
        if _NAME.fullmatch(name) is None or name in _KEYWORDS:
            raise self.fail(f"term name {name!r} is not a name fuzzylite rules can use", n)
        if kind == "Function":
            raise self.fail(
                f"term {name!r}: Function terms are not supported (they need a formula parser)", n
            )
        if kind in FLL_AS_TRAPEZOID:
            return Term(name, "trapmf", self.trapezoid(name, kind, args, n))
        if kind not in FLL_TERMS:
            known = ", ".join([*FLL_TERMS, *FLL_AS_TRAPEZOID])
            raise self.fail(f"term {name!r}: unknown term kind {kind!r} (supported: {known})", n)
        fis_kind, order = FLL_TERMS[kind]
        values = [_number(a, n, self.source, f"{kind} parameter") for a in args]
        if kind == "Discrete" and len(values) % 2:  # an odd count ends with the height
            if values[-1] != 1.0:
                raise self.fail(f"term {name!r}: a height other than 1 is not supported", n)
            values.pop()
        if order is None:
            if kind == "Discrete":
                problem = params_problem(fis_kind, tuple(values), 0)
                if problem is not None:
                    raise self.fail(f"term {name!r}: {problem}", n)
            return Term(name, fis_kind, tuple(values))
        if len(values) == len(order) + 1:
            if values[-1] != 1.0:
                raise self.fail(f"term {name!r}: a height other than 1 is not supported", n)
            values.pop()
        if len(values) != len(order):
            raise self.fail(f"expected {len(order)} parameters for {kind}, got {len(values)}", n)
        return Term(name, fis_kind, tuple(values[i] for i in order))

    def trapezoid(self, name: str, kind: str, args: list[str], n: int) -> tuple[float, float, float, float]:
        values = [_number(a, n, self.source, f"{kind} parameter") for a in args]
        try:
            return fuzzylite_trapezoid(kind, values)
        except ValueError as exc:
            message = str(exc)
            if not message.startswith("expected"):
                message = f"term {name!r}: {message}"
            raise self.fail(message, n) from None

    def build(self) -> FllEngine:
        inputs = [v for v in self.vars if not v.output]
        outputs = [v for v in self.vars if v.output]
        if not outputs:
            raise self.deferred or self.fail("no OutputVariable", None)
        for v in self.vars:
            if v.range is None:
                raise self.fail(f"variable {v.name!r} has no range", v.line)
        names = [v.name for v in self.vars]
        for v in self.vars:
            if names.count(v.name) > 1:
                raise self.fail(f"two variables are called {v.name!r}", v.line)
        defuzz = [o.defuzz or ("centroid", 100, o.line) for o in outputs]
        types = [self.output_type(o, d) for o, d in zip(outputs, defuzz, strict=True)]
        sugeno = [t != "mamdani" for t in types]
        if len(set(types)) > 1:
            raise self.fail(
                f"hybrid engines ({' and '.join(sorted(set(types)))} outputs in one engine) "
                "are not supported",
                defuzz[0][2],
            )
        if self.deferred is not None:
            raise self.deferred
        self.chained(outputs)
        for d in defuzz[1:]:
            if d[:2] != defuzz[0][:2]:
                raise self.fail(
                    "outputs with different defuzzifiers or resolutions are not supported "
                    "(fuzzypass uses one per system)",
                    d[2],
                )
        aggs = [o.aggregation for o in outputs if o.aggregation is not None and o.aggregation[0] is not None]
        for a in aggs[1:]:
            if a[0] != aggs[0][0]:
                raise self.fail("every output must use the same aggregation in fuzzypass", a[1])
        if not all(sugeno) and len(aggs) < len(outputs):
            raise self.fail("a Mamdani output needs an aggregation (e.g. Maximum)", outputs[0].line)
        implication = self.norms.get("implication", (None, 0))[0]
        if not any(sugeno) and implication is None:
            raise self.fail("a Mamdani rule block needs an implication (e.g. Minimum)", None)
        ins = tuple(Variable(v.name, v.range or (0.0, 0.0), tuple(v.terms)) for v in inputs)
        outs = tuple(Variable(v.name, v.range or (0.0, 0.0), tuple(v.terms)) for v in outputs)
        rules = tuple(self.rule(text, n, inputs, outputs) for n, text in self.rules)
        system = FuzzySystem(
            self.name,
            types[0],
            ins,
            outs,
            rules,
            and_method=self.norms.get("conjunction", (None, 0))[0] or "min",
            or_method=self.norms.get("disjunction", (None, 0))[0] or "max",
            imp_method=implication or "min",
            agg_method=aggs[0][0] if aggs and aggs[0][0] else "max",
            defuzz_method=defuzz[0][0],
            version=None,
        )
        try:
            system.validate(allow_hedges=True)
        except SystemError_ as exc:
            raise self.fail(str(exc), None) from None
        return FllEngine(system, defuzz[0][1])

    def output_type(self, o: _Var, d: tuple[str, int | None, int]) -> str:
        """``mamdani``, ``sugeno`` or ``tsukamoto``: what an output's defuzzifier and terms make it."""
        kinds = {t.kind for t in o.terms}
        if d[0] not in ("wtaver", "wtsum"):
            if kinds & {"constant", "linear"}:
                raise self.fail(f"output {o.name!r}: Constant and Linear terms need WeightedAverage", d[2])
            return "mamdani"
        if kinds <= {"constant", "linear"} and o.weighted != "Tsukamoto":
            return "sugeno"
        odd = [t for t in o.terms if tsukamoto_term_problem(t.kind, t.params) is not None]
        if not odd and o.weighted != "TakagiSugeno":
            return "tsukamoto"
        what = (
            "Takagi-Sugeno takes Constant and Linear terms"
            if o.weighted == "TakagiSugeno"
            else ("Tsukamoto inference takes monotonic terms (Ramp, Sigmoid, SShape, ZShape, Concave)")
        )
        bad = odd[0].name if odd else next(t.name for t in o.terms if t.kind not in ("constant", "linear"))
        raise self.fail(
            f"output {o.name!r}: a weighted defuzzifier over term {bad!r} is not supported ({what})", d[2]
        )

    def chained(self, outputs: list[_Var]) -> None:
        """Refuse a rule whose antecedent names an output (fuzzylite's chained rules)."""
        names = {o.name for o in outputs} - {v.name for v in self.vars if not v.output}
        for n, text in self.rules:
            words = text.split()
            then = words.index("then") if "then" in words else len(words)
            for k, w in enumerate(words[1:then], start=1):
                if w in names and k + 1 < then and words[k + 1] == "is":
                    raise self.fail(
                        f"output {w!r} in an antecedent: chained rules (one output's sets feeding "
                        "another's rules) are not supported",
                        n,
                    )

    def rule(self, text: str, n: int, inputs: list[_Var], outputs: list[_Var]) -> Rule:
        words = text.split()
        if "(" in text or ")" in text:
            raise self.fail("rules with parentheses are not supported (only all-and or all-or rules)", n)
        if not words or words[0] != "if" or "then" not in words:
            raise self.fail(f"expected 'if ... then ...', got {text[:60]!r}", n)
        then = words.index("then")
        ant_words, cons_words = words[1:then], words[then + 1 :]
        weight = 1.0
        if "with" in cons_words:
            w = cons_words.index("with")
            if w != len(cons_words) - 2:
                raise self.fail("'with' must be followed by the weight and end the rule", n)
            weight = _number(cons_words[-1], n, self.source, "rule weight")
            if not 0.0 <= weight <= 1.0:
                raise self.fail(f"rule weight must be in [0, 1], got {cons_words[-1]}", n)
            cons_words = cons_words[:w]
        clauses, joiner = self.clauses(ant_words, n, "antecedent", ("and", "or"))
        if len(joiners := set(joiner)) > 1:
            raise self.fail("rules mixing 'and' and 'or' are not supported", n)

        antecedent = self.indices(clauses, inputs, n, "input")
        cons_clauses, _ = self.clauses(cons_words, n, "consequent", ("and",))
        consequent = self.indices(cons_clauses, outputs, n, "output")
        self.carry_order(cons_clauses, outputs, n)
        connection = 2 if joiners == {"or"} else 1
        return Rule(antecedent, consequent, weight, connection)

    def carry_order(self, clauses: list[tuple[str, bool, str, int]], outputs: list[_Var], n: int) -> None:
        """Refuse consequents whose 'not' or hedge fuzzylite carries differently than their index form.

        fuzzylite applies a consequent's NOT and hedges to the rule's degree in the order
        the clauses are written, and the changed degree goes on to the clauses after it;
        a rule's index form keeps only the order of the outputs.
        """
        position = {v.name: k for k, v in enumerate(outputs)}
        written = [(position[var], (code, negated)) for var, negated, _, code in clauses]
        in_order = sorted(written)
        for k, (o, _) in enumerate(written):
            fuzzylite = [step for _, step in written[: k + 1] if step != (0, False)]
            ours = [step for p, step in in_order if p <= o and step != (0, False)]
            if fuzzylite != ours:
                names = ", ".join(v.name for v in outputs)
                raise self.fail(
                    f"the consequent's 'not' or hedge reaches output {outputs[o].name!r} in another "
                    "order than fuzzypass keeps: fuzzylite carries them on to the clauses after "
                    f"them, so write the clauses in the order of the outputs ({names})",
                    n,
                )

    def clauses(
        self, words: list[str], n: int, part: str, joiners: tuple[str, ...]
    ) -> tuple[list[tuple[str, bool, str, int]], list[str]]:
        out: list[tuple[str, bool, str, int]] = []
        joins: list[str] = []
        i = 0
        while True:
            if len(words) - i < 3:
                raise self.fail(f"incomplete {part}: expected 'variable is term'", n)
            var, is_ = words[i], words[i + 1]
            if is_ != "is":
                raise self.fail(f"expected 'is' after {var!r} in the {part}, got {is_!r}", n)
            j = i + 2
            negated = False
            if words[j] == "not":
                negated, j = True, j + 1
            k = j
            while j < len(words) and words[j] in _HEDGES:
                j += 1
            code = self.hedge(words[k:j], words[j] if j < len(words) else "", n)
            if j >= len(words):
                raise self.fail(f"incomplete {part}: expected a term after {var!r} is", n)
            out.append((var, negated, words[j], code))
            i = j + 1
            if i == len(words):
                return out, joins
            if words[i] not in joiners:
                raise self.fail(
                    f"expected {' or '.join(repr(w) for w in joiners)} in the {part}, got {words[i]!r}", n
                )
            joins.append(words[i])
            i += 1

    def hedge(self, hedges: list[str], after: str, n: int) -> int:
        """The ``.fis`` hedge code of the hedge words of a clause (0: none)."""
        text = " ".join(hedges)
        if "any" in hedges:
            raise self.fail("'is any' (fuzzylite's Any hedge: always true) is not supported", n)
        if after == "not":
            raise self.fail(
                f"'{text} not' (a hedge before 'not') is not supported: a clause is "
                "'[not] [hedge] term' with one of the hedges " + ", ".join(_HEDGE_CODES),
                n,
            )
        if hedges and text not in _HEDGE_CODES:
            raise self.fail(f"hedges {text!r} are not supported (one of {', '.join(_HEDGE_CODES)})", n)
        return _HEDGE_CODES.get(text, 0)

    def indices(
        self, clauses: list[tuple[str, bool, str, int]], variables: list[_Var], n: int, role: str
    ) -> tuple[float, ...]:
        idx: list[float] = [0] * len(variables)
        by_name = {v.name: k for k, v in enumerate(variables)}
        for var, negated, term, code in clauses:
            k = by_name.get(var)
            if k is None:
                raise self.fail(f"unknown {role} variable {var!r}", n)
            if idx[k] != 0:
                raise self.fail(f"{role} {var!r} appears twice in the rule", n)
            names = [t.name for t in variables[k].terms]
            if term not in names:
                raise self.fail(f"{role} {var!r} has no term {term!r}", n)
            whole = names.index(term) + 1
            idx[k] = (whole + code / 100 if code else whole) * (-1 if negated else 1)
        return tuple(idx)


def _check_compat(compat: str) -> None:
    if compat not in COMPAT_MODES:
        raise ValueError(f"compat must be one of {COMPAT_MODES}, got {compat!r}")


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
        >>> read("InputVariable: x\n range: 0 1\n term: a Function x*x")  # doctest: +ELLIPSIS
        Traceback (most recent call last):
            ...
        fuzzypass.fuzzy.fis.FisFormatError: line 3: term 'a': Function terms are not supported (...)
    """
    if len(text) > MAX_BYTES:
        raise FisFormatError(f"text is larger than {MAX_BYTES} characters", None, source)
    reader = _Reader(text.removeprefix("\ufeff"), source)
    reader.scan()
    return reader.build()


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
    _check_compat(compat)
    return read(text, source=source).system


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
    _check_compat(compat)
    return read(load_text(path), source=Path(path).name).system


def _num(v: float) -> str:
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(float(v))


def _name(text: str, what: str) -> str:
    if _NAME.fullmatch(text) is None or text in _KEYWORDS:
        raise FisFormatError(f"{what} {text!r} cannot be written to an FLL file (letters, digits, '_', '.')")
    return text


def dumps(system: FuzzySystem, *, resolution: int = 100) -> str:
    r"""The FLL text of a system, in fuzzylite's layout.

    Args:
        system: The system.
        resolution: The Mamdani defuzzifier's resolution (fuzzylite's default, 100,
            is what ``compat="fuzzylite"`` uses).

    Returns:
        The text, with ``\n`` line ends.

    Raises:
        SystemError_: The system is inconsistent.
        FisFormatError: Something FLL cannot express: a name with spaces, a hedge,
            a rule without antecedent or consequent, a norm fuzzylite lacks.

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> print(dumps(load_system("paper")).splitlines()[5])
          term: near Trapezoid -1.0 0.0 2.0 5.0
    """
    system.validate(allow_hedges=True)
    out = [f"Engine: {_name(system.name, 'system name') if system.name else ''}".rstrip()]
    weighted = {"sugeno": "TakagiSugeno", "tsukamoto": "Tsukamoto"}.get(system.type)
    for role, variables in (("Input", system.inputs), ("Output", system.outputs)):
        for v in variables:
            out += [
                f"{role}Variable: {_name(v.name, f'{role.lower()} name')}",
                "  enabled: true",
                f"  range: {_num(v.range[0])} {_num(v.range[1])}",
                "  lock-range: false",
            ]
            if role == "Output":
                agg = _FLL_NORM.get(system.agg_method)
                if agg is None:
                    raise FisFormatError(f"AggMethod {system.agg_method!r} has no fuzzylite name")
                defuzz = _FIS_DEFUZZ[system.defuzz_method]
                out += [
                    f"  aggregation: {agg}",
                    f"  defuzzifier: {defuzz} {weighted or resolution}",
                    "  default: nan",
                    "  lock-previous: false",
                ]
            for t in v.terms:
                special = _as_ramp(t)
                if special is not None:
                    out.append(f"  term: {_name(t.name, f'set name of {v.name!r}')} {special}")
                    continue
                kind, order = _FIS_TERMS[t.kind]
                params = list(t.params)
                if order is not None:
                    inv = [0.0] * len(order)
                    for fis_i, fll_i in enumerate(order):
                        inv[fll_i] = params[fis_i]
                    params = inv
                values = " ".join(_num(p) for p in params)
                out.append(f"  term: {_name(t.name, f'set name of {v.name!r}')} {kind} {values}")
    norms = []
    for key, method in (
        ("conjunction", system.and_method),
        ("disjunction", system.or_method),
        ("implication", system.imp_method),
    ):
        fll = _FLL_NORM.get(method)
        if fll is None:
            raise FisFormatError(f"{key} {method!r} has no fuzzylite name")
        norms.append(f"  {key}: {fll}")
    out += ["RuleBlock: ", "  enabled: true", *norms, "  activation: General"]
    for k, r in enumerate(system.rules, start=1):
        out.append(f"  rule: {_rule_text(system, r, k)}")
    return "\n".join(out) + "\n"


def _as_ramp(t: Term) -> str | None:
    """The FLL text of a ``trapmf`` that is a Ramp or a Binary (:data:`FLL_AS_TRAPEZOID`), else ``None``."""
    if t.kind != "trapmf":
        return None
    a, b, c, d = t.params
    if c == d == _FAR:
        return f"Binary {_num(a)} inf" if a == b else f"Ramp {_num(a)} {_num(b)}"
    if a == b == -_FAR:
        return f"Binary {_num(d)} -inf" if c == d else f"Ramp {_num(d)} {_num(c)}"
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
    return text if r.weight == 1.0 else f"{text} with {_num(r.weight)}"


def dump(system: FuzzySystem, path: str | os.PathLike[str], *, resolution: int = 100) -> None:
    """Write a system to an ``.fll`` file, atomically (see :func:`dumps`)."""
    atomic_write(path, dumps(system, resolution=resolution))
