r"""The ``.fll`` reader: fuzzylite's language, line by line, into a system and its resolution.

:func:`parse` reads what fuzzypass evaluates and refuses the rest, naming the
line (see :mod:`fuzzypass.fuzzy.fll`, whose :func:`~fuzzypass.fuzzy.fll.read`
calls it); :class:`FllEngine` is what it gives.

Example:
    >>> engine = parse("Engine: e\nInputVariable: x\n range: 0 1\n term: a Triangle 0 0.5 1\n"
    ...                "OutputVariable: y\n range: 0 1\n aggregation: Maximum\n defuzzifier: Centroid 50\n"
    ...                " term: c Triangle 0 0.5 1\nRuleBlock:\n implication: Minimum\n"
    ...                " rule: if x is a then y is c", None)
    >>> engine.resolution, engine.system.type
    (50, 'mamdani')
"""

from __future__ import annotations

from dataclasses import dataclass, field

from fuzzypass.fuzzy.checks import FUZZYLITE_HEDGES, params_problem
from fuzzypass.fuzzy.file_format import FisFormatError
from fuzzypass.fuzzy.fll_vocabulary import (
    FLL_AS_TRAPEZOID,
    FLL_DEFUZZIFIERS,
    FLL_TERMS,
    HEDGE_WORDS,
    KEYWORDS,
    NAME,
)
from fuzzypass.fuzzy.membership import fuzzylite_trapezoid
from fuzzypass.fuzzy.norms import NORMS
from fuzzypass.fuzzy.system import FuzzySystem, Rule, SystemError_, Term, Variable
from fuzzypass.fuzzy.tsukamoto import term_problem as tsukamoto_term_problem

__all__ = ["FllEngine", "parse"]

# fuzzylite norm name -> .fis name (AlgebraicSum is MATLAB's probor).
_NORM_NAMES = {n.fuzzylite: n.name for n in NORMS.values() if n.fuzzylite is not None}
# The hedge words fuzzypass reads -> their .fis code (the hundredths of a rule index).
_HEDGE_CODES = {word: code for code, word in FUZZYLITE_HEDGES.items()}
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
                if NAME.fullmatch(value) is None:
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
        if NAME.fullmatch(name) is None or name in KEYWORDS:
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
            while j < len(words) and words[j] in HEDGE_WORDS:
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


def parse(text: str, source: str | None) -> FllEngine:
    """The engine an FLL text describes (its size already checked; a byte-order mark is skipped).

    Raises:
        FisFormatError: Naming the line and what is wrong or not supported.
    """
    reader = _Reader(text.removeprefix("\ufeff"), source)
    reader.scan()
    return reader.build()
