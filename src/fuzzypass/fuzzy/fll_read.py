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

import math
import re
from dataclasses import dataclass, field, replace

from fuzzypass.fuzzy.checks import FUZZYLITE_HEDGES, params_problem
from fuzzypass.fuzzy.file_format import FisFormatError
from fuzzypass.fuzzy.fll_formula import Formula, FormulaError, function_term
from fuzzypass.fuzzy.fll_network import FllBlock, FllEngine, FllNetwork, FllOutput, FllRule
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
_ANY = -1  # the hedge code of a clause 'variable is any' (always true)


@dataclass
class _Block:
    name: str
    line: int
    norms: dict[str, tuple[str | None, int]] = field(default_factory=dict)
    rules: list[tuple[int, str]] = field(default_factory=list)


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
    lock_range: bool = False
    lock_previous: bool = False
    default: float = math.nan
    settings: list[tuple[str, int]] = field(default_factory=list)  # (key: value, line) that need a network
    formulas: dict[str, tuple[Formula, int]] = field(default_factory=dict)  # Function terms: (formula, line)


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
        self.blocks: list[_Block] = []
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
                self.blocks.append(_Block(value, n))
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
                    var.terms.append(self.term(value, n, var))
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
            block = self.blocks[-1]
            if key == "rule":
                block.rules.append((n, value))
            elif key in ("conjunction", "implication"):
                block.norms[key] = (self.norm(value, n, key, ("t",)), n)
            elif key == "disjunction":
                block.norms[key] = (self.norm(value, n, key, ("s",)), n)
            else:
                raise self.fail(f"unknown key {key!r} in RuleBlock", n)
        else:
            raise self.fail(f"unknown key {key!r} in Engine", n)

    def tolerated(self, key: str, value: str, n: int, var: _Var | None) -> None:
        low = value.lower()
        if key == "enabled" and low != "true":
            raise self.fail("enabled: false (a disabled variable or rule block) is not supported", n)
        if key in ("lock-range", "lock-previous") and low not in ("true", "false"):
            raise self.fail(f"{key}: expected true or false, got {value!r}", n)
        if key == "lock-range" and var is not None:
            var.lock_range = low == "true"
        if key == "lock-previous" and var is not None and var.output:
            var.lock_previous = low == "true"
        if key == "default" and var is not None and var.output:
            var.default = _number(value, n, self.source, "default")
        if var is not None and ((key != "enabled" and low == "true") or (key == "default" and low != "nan")):
            var.settings.append((f"{key}: {value}", n))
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

    def term(self, value: str, n: int, var: _Var | None = None) -> Term:
        parts = value.split()
        if len(parts) < 2:
            raise self.fail("a term needs a name and a kind ('term: name Triangle a b c')", n)
        name, kind, args = parts[0], parts[1], parts[2:]
        if NAME.fullmatch(name) is None or name in KEYWORDS:
            raise self.fail(f"term name {name!r} is not a name fuzzylite rules can use", n)
        if kind == "Function":
            if var is None or not var.output:
                raise self.fail(f"term {name!r}: Function terms are not supported in inputs", n)
            try:
                var.formulas[name] = (function_term(value), n)
            except FormulaError as exc:
                raise self.fail(f"term {name!r}: {exc}", n) from None
            return Term(name, "constant", (0.0,))  # its value comes from the formula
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
        if self.deferred is not None:
            raise self.deferred
        for o, t in zip(outputs, types, strict=True):
            if t == "mamdani" and (o.aggregation is None or o.aggregation[0] is None):
                kinds = sorted(set(types))
                hybrid = f"hybrid engines ({' and '.join(kinds)} outputs in one engine) are read, but " * (
                    len(kinds) > 1
                )
                raise self.fail(
                    f"{hybrid}Mamdani output {o.name!r} needs an aggregation (e.g. Maximum)", o.line
                )
        aggs = {o.aggregation[0] for o in outputs if o.aggregation and o.aggregation[0] is not None}
        why = self.why_network(outputs, defuzz, types)
        if why is not None:
            return replace(self.network(inputs, outputs, defuzz, types), why=why)
        block = self.blocks[0] if self.blocks else _Block("", 0)
        implication = block.norms.get("implication", (None, 0))[0]
        if types[0] == "mamdani" and implication is None:
            raise self.fail("a Mamdani rule block needs an implication (e.g. Minimum)", block.line or None)
        ins = tuple(Variable(v.name, v.range or (0.0, 0.0), tuple(v.terms)) for v in inputs)
        outs = tuple(Variable(v.name, v.range or (0.0, 0.0), tuple(v.terms)) for v in outputs)
        rules = tuple(self.rule(text, n, inputs, outputs) for n, text in block.rules)
        system = FuzzySystem(
            self.name,
            types[0],
            ins,
            outs,
            rules,
            and_method=block.norms.get("conjunction", (None, 0))[0] or "min",
            or_method=block.norms.get("disjunction", (None, 0))[0] or "max",
            imp_method=implication or "min",
            agg_method=aggs.pop() if aggs else "max",
            defuzz_method=defuzz[0][0],
            version=None,
        )
        self.validate(system)
        return FllEngine(system, defuzz[0][1])

    def why_network(
        self, outputs: list[_Var], defuzz: list[tuple[str, int | None, int]], types: list[str]
    ) -> tuple[str, int | None] | None:
        """What makes the engine more than one fuzzy system (and its line), ``None`` if nothing."""
        if len(self.blocks) > 1:
            return "a second RuleBlock (an engine of several rule blocks)", self.blocks[1].line
        chained = self.chained(outputs)
        if chained is not None:
            return "an output in an antecedent (chained rules)", chained
        functions = sorted(line for o in outputs for _, line in o.formulas.values())
        anys = [n for b in self.blocks for n, text in b.rules if re.search(r"\bis any\b", text)]
        for what, lines in (("a Function term", functions), ("a clause 'is any'", anys)):
            if lines:
                return what, lines[0]
        for o, t, d in zip(outputs, types, defuzz, strict=True):
            if t != types[0]:
                return f"hybrid engines ({' and '.join(sorted({t, types[0]}))} outputs in one engine)", d[2]
            if d[:2] != defuzz[0][:2]:
                return "outputs with different defuzzifiers or resolutions", d[2]
            first = (outputs[0].aggregation or ("",))[0]
            if o.aggregation and o.aggregation[0] and o.aggregation[0] != first:
                return "outputs with different aggregations", o.aggregation[1]
        settings = sorted((line, what) for v in self.vars for what, line in v.settings)
        return (settings[0][1], settings[0][0]) if settings else None

    def validate(self, system: FuzzySystem) -> None:
        try:
            system.validate(allow_hedges=True)
        except SystemError_ as exc:
            raise self.fail(str(exc), None) from None

    def network(
        self,
        inputs: list[_Var],
        outputs: list[_Var],
        defuzz: list[tuple[str, int | None, int]],
        types: list[str],
    ) -> FllEngine:
        """The engine of rule blocks (:mod:`fuzzypass.fuzzy.fll_network`), each output checked on its own."""
        ins = tuple(Variable(v.name, v.range or (0.0, 0.0), tuple(v.terms)) for v in inputs)
        outs = tuple(Variable(v.name, v.range or (0.0, 0.0), tuple(v.terms)) for v in outputs)
        for o, var in enumerate(outs):
            agg = outputs[o].aggregation
            self.validate(
                FuzzySystem(
                    self.name,
                    types[o],
                    ins,
                    (var,),
                    (),
                    agg_method=(agg and agg[0]) or "max",
                    defuzz_method=defuzz[o][0],
                    version=None,
                )
            )
        blocks = []
        for block in self.blocks:
            rules = tuple(self.chained_rule(text, n, [*inputs, *outputs], outputs) for n, text in block.rules)
            implication = block.norms.get("implication", (None, 0))[0]
            mamdani = [o for o, t in enumerate(types) if t == "mamdani"]
            if implication is None and any(r.consequent[o] != 0 for r in rules for o in mamdani):
                raise self.fail(
                    "a rule block with rules on a Mamdani output needs an implication (e.g. Minimum)",
                    block.line,
                )
            blocks.append(
                FllBlock(
                    block.name,
                    block.norms.get("conjunction", (None, 0))[0] or "min",
                    block.norms.get("disjunction", (None, 0))[0] or "max",
                    implication,
                    rules,
                )
            )
        settings = tuple(
            FllOutput(
                t,
                d[0],
                d[1],
                o.aggregation[0] if o.aggregation else None,
                o.default,
                o.lock_previous,
                o.lock_range,
            )
            for o, d, t in zip(outputs, defuzz, types, strict=True)
        )
        locks = tuple(v.lock_range for v in inputs)
        formulas = self.formulas(inputs, outputs)
        network = FllNetwork(self.name, ins, outs, tuple(blocks), settings, locks, formulas)
        return FllEngine(None, defuzz[0][1], network)

    def formulas(self, inputs: list[_Var], outputs: list[_Var]) -> tuple[tuple[int, int, Formula], ...]:
        """Each Function term as (output, term, formula), checked for the names it reads."""
        out, names = [], ([v.name for v in inputs], [v.name for v in outputs])
        for o, var in enumerate(outputs):
            for name, (formula, line) in var.formulas.items():
                if (problem := formula.reads_problem(*names, o)) is not None:
                    raise self.fail(f"term {name!r}: {problem}", line)
                out.append((o, [t.name for t in var.terms].index(name), formula))
        return tuple(out)

    def output_type(self, o: _Var, d: tuple[str, int | None, int]) -> str:
        """``mamdani``, ``sugeno`` or ``tsukamoto``: what an output's defuzzifier and terms make it."""
        kinds = {t.kind for t in o.terms}
        if o.formulas and (d[0] not in ("wtaver", "wtsum") or o.weighted == "Tsukamoto"):
            name, (_, line) = next(iter(o.formulas.items()))
            raise self.fail(f"term {name!r}: Function terms are read in Takagi-Sugeno outputs only", line)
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

    def chained(self, outputs: list[_Var]) -> int | None:
        """The line of the first rule whose antecedent names an output (fuzzylite's chained rules), if any."""
        names = {o.name for o in outputs}
        for block in self.blocks:
            for n, text in block.rules:
                words = text.split()
                then = words.index("then") if "then" in words else len(words)
                for k, w in enumerate(words[1:then], start=1):
                    if w in names and k + 1 < then and words[k + 1] == "is":
                        return n
        return None

    def rule(self, text: str, n: int, inputs: list[_Var], outputs: list[_Var]) -> Rule:
        """A rule in index form (each input once at most)."""
        clauses, consequent, weight, connection = self.rule_parts(text, n, outputs)
        return Rule(self.indices(clauses, inputs, n, "input"), consequent, weight, connection)

    def chained_rule(self, text: str, n: int, variables: list[_Var], outputs: list[_Var]) -> FllRule:
        """A rule of an engine of blocks: its antecedent may name outputs, and a variable twice."""
        clauses, consequent, weight, connection = self.rule_parts(text, n, outputs)
        by_name = {v.name: k for k, v in enumerate(variables)}
        pairs = []
        for clause in clauses:
            k = by_name.get(clause[0])
            if k is None:
                raise self.fail(f"unknown variable {clause[0]!r}", n)
            pairs.append((k, self.indices([clause], [variables[k]], n, "variable")[0]))
        return FllRule(tuple(pairs), consequent, weight, connection)

    def rule_parts(
        self, text: str, n: int, outputs: list[_Var]
    ) -> tuple[list[tuple[str, bool, str, int]], tuple[float, ...], float, int]:
        """A rule's antecedent clauses, its consequent in index form, its weight and connection."""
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
        cons_clauses, _ = self.clauses(cons_words, n, "consequent", ("and",))
        consequent = self.indices(cons_clauses, outputs, n, "output")
        self.carry_order(cons_clauses, outputs, n)
        return clauses, consequent, weight, 2 if joiners == {"or"} else 1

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
            alone = words[j + 1 : j + 2] in ([], *([w] for w in joiners))
            if words[j] == "any" and not negated and part == "antecedent" and alone:
                out.append((var, False, "", _ANY))  # fuzzylite's Any hedge alone: always true
            else:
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
            raise self.fail("'any' (fuzzylite's Any hedge) is read alone only ('variable is any')", n)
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
            if code == _ANY:  # index 0: always true in an engine of blocks (which every 'is any' makes)
                continue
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
