r"""fuzzylite's engines of several rule blocks, with chained outputs, ``lock-range`` and ``lock-previous``.

An FLL engine that no single :class:`~fuzzypass.fuzzy.system.FuzzySystem` says
(several ``RuleBlock`` sections, each with its own conjunction, disjunction and
implication; an output named in a rule's antecedent; outputs of different kinds,
defuzzifiers, resolutions or aggregations; ``lock-range``, ``lock-previous`` or a
``default`` value) is an :class:`FllNetwork`, which evaluates as fuzzylite 6 does
(established with its CLI on the Debian examples):

1. inputs with ``lock-range: true`` are clipped to their range;
2. the blocks fire in the order of the file, and in each block the rules in
   their order: a clause on an output reads that output's fuzzy set as built so
   far (its aggregated degree of the term over the rules triggered before, with
   the output's aggregation, a plain sum without one), so a rule sees only the
   rules above it;
3. then every output is defuzzified from all its triggered rules (each with its
   block's implication); an output no rule triggered takes its ``default``, or
   with ``lock-previous: true`` the last finite value it had, **in an earlier
   row**: the CLI keeps one engine for a whole table, so such an output makes
   a row's result depend on the rows before it (:attr:`FllNetwork.sequential`);
4. an output with ``lock-range: true`` is clipped to its range.

Rows are independent except for step 3's carry, which is a forward fill over
the batch (whole-array numpy; the rules, not the rows, are looped over), done
in chunks of :data:`CHUNK` rows carrying the last values from one to the next.

Example:
    >>> from fuzzypass.fuzzy import fll
    >>> engine = fll.read('''Engine: chained
    ... InputVariable: x
    ...   range: 0 1
    ...   term: low Triangle 0 0 1
    ...   term: high Triangle 0 1 1
    ... OutputVariable: y
    ...   range: 0 1
    ...   aggregation: Maximum
    ...   defuzzifier: Centroid 100
    ...   term: low Triangle 0 0 1
    ...   term: high Triangle 0 1 1
    ... OutputVariable: z
    ...   range: 0 10
    ...   lock-previous: true
    ...   defuzzifier: WeightedAverage TakagiSugeno
    ...   term: small Constant 2
    ...   term: big Constant 8
    ... RuleBlock: first
    ...   implication: Minimum
    ...   rule: if x is low then y is high
    ...   rule: if x is high then y is low
    ... RuleBlock: second
    ...   conjunction: Minimum
    ...   rule: if y is high and x is not very high then z is big
    ...   rule: if y is low then z is small
    ... ''')
    >>> engine.network.sequential, engine.system is None
    (True, True)
    >>> engine.evaluate([[0.25], [1.0], [2.0]]).round(4)  # as the fuzzylite CLI: no rule fires at 2.0
    array([[0.6146, 6.5   ],
           [0.3333, 2.    ],
           [   nan, 2.    ]])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.fuzzy.checks import FUZZYLITE_HEDGES
from fuzzypass.fuzzy.compat import COMPAT_MODES, FL_EPS, mf_function
from fuzzypass.fuzzy.compiler import compiled
from fuzzypass.fuzzy.defuzz import defuzz
from fuzzypass.fuzzy.fll_formula import Formula
from fuzzypass.fuzzy.general import aggregate_mamdani
from fuzzypass.fuzzy.hedges import fuzzylite_hedge
from fuzzypass.fuzzy.inference import infer
from fuzzypass.fuzzy.norms import binary_norm, reduce_norm
from fuzzypass.fuzzy.sugeno import sugeno
from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
from fuzzypass.util import BoolArray, FloatArray

__all__ = ["CHUNK", "FllBlock", "FllEngine", "FllNetwork", "FllOutput", "FllRule", "NetworkExplanation"]

#: Rows evaluated together (the carry of ``lock-previous`` goes from one chunk to the next).
CHUNK = 4096
_FL = COMPAT_MODES["fuzzylite"]


@dataclass(frozen=True)
class FllOutput:
    """What fuzzylite does with an output after its rules (and what it needs to defuzzify it).

    Attributes:
        kind: ``mamdani``, ``sugeno`` or ``tsukamoto``.
        defuzzifier: The ``.fis`` name of its defuzzifier.
        resolution: Its resolution (Mamdani), else ``None``.
        aggregation: The ``.fis`` name of its aggregation, ``None`` for ``none``.
        default: Its value where no rule triggered (NaN unless the file says).
        lock_previous: Where no rule triggered, keep the last finite value instead.
        lock_range: Clip the value to the range.
    """

    kind: str
    defuzzifier: str
    resolution: int | None
    aggregation: str | None
    default: float = float("nan")
    lock_previous: bool = False
    lock_range: bool = False


@dataclass(frozen=True)
class FllRule:
    """One rule of a block: its clauses as written (a variable may come twice), its consequent.

    Attributes:
        clauses: (variable, term) pairs: the variable counts the inputs, then
            the outputs (a chained clause); the term is in ``.fis`` index form
            (1-based, fuzzylite's hedge code in the hundredths, negative: NOT).
        consequent: One ``.fis`` index per output (0: not in the rule).
        weight: The rule's weight.
        connection: 1 AND, 2 OR.
    """

    clauses: tuple[tuple[int, float], ...]
    consequent: tuple[float, ...]
    weight: float = 1.0
    connection: int = 1


@dataclass(frozen=True)
class FllBlock:
    """One ``RuleBlock``: its norms (``.fis`` names) and rules.

    Attributes:
        name: The block's name (may be empty).
        conjunction: The AND norm.
        disjunction: The OR norm.
        implication: The implication, ``None`` for ``none`` (Sugeno blocks).
        rules: Its rules.
    """

    name: str
    conjunction: str
    disjunction: str
    implication: str | None
    rules: tuple[FllRule, ...]

    def norms(self) -> str:
        """``AND=min OR=max implication=none``: the block's norms by their ``.fis`` names."""
        return f"AND={self.conjunction} OR={self.disjunction} implication={self.implication or 'none'}"


@dataclass(frozen=True)
class FllEngine:
    """What :func:`read` makes of an FLL file: a fuzzy system, or an engine of rule blocks.

    Attributes:
        system: The fuzzy system, ``None`` when the engine needs ``network``.
        resolution: The defuzzifier's resolution (the ``points`` to evaluate
            ``system`` with in ``compat="fuzzylite"``), ``None`` for Takagi-Sugeno
            (with a network: the first output's).
        network: An engine no single system says (several rule blocks, chained
            outputs, ``lock-range``, ``lock-previous``, a ``default``, outputs of
            different kinds or defuzzifiers: :mod:`fuzzypass.fuzzy.fll_network`),
            else ``None``.
        why: With a network: the first thing that makes it one, and its line.
    """

    system: FuzzySystem | None
    resolution: int | None
    network: FllNetwork | None = None
    why: tuple[str, int | None] | None = None

    @property
    def sequential(self) -> bool:
        """A row's outputs depend on the rows before it (``lock-previous``): evaluate rows in order."""
        return self.network is not None and self.network.sequential

    def evaluate(self, x: ArrayLike) -> FloatArray:
        r"""Outputs (N, n_outputs) of input rows (N, n_inputs), as the fuzzylite CLI gives them for a table.

        Example:
            >>> from fuzzypass.fuzzy import fll
            >>> e = fll.read("InputVariable: x\n range: 0 1\n term: a Triangle 0 0 1\nOutputVariable: y\n"
            ...           " range: 0 1\n defuzzifier: WeightedAverage\n term: c Constant 0.5\n"
            ...           "RuleBlock:\n rule: if x is a then y is c")
            >>> e.evaluate([[0.5], [1.0]]).tolist()
            [[0.5], [nan]]
        """
        if self.network is not None:
            return self.network.evaluate(x)[0]
        if self.system is None:
            raise ValueError("an FllEngine needs a system or a network")
        return infer(self.system, x, compat="fuzzylite", points=self.resolution).outputs


def _words(v: Variable, idx: float) -> str:
    """A clause on ``v`` in words, with fuzzylite's hedge words (``v IS NOT very t``; 0: ``v IS any``)."""
    if idx == 0:
        return f"{v.name} IS any"
    t, code, neg = _split(idx)
    hedge = f"{FUZZYLITE_HEDGES[code]} " if code else ""
    return f"{v.name} IS {'NOT ' * neg}{hedge}{v.terms[t].name}"


def _split(idx: float) -> tuple[int, int, bool]:
    """(0-based term, fuzzylite hedge code, NOT) of a rule index."""
    a = abs(idx)
    whole = int(a)
    return whole - 1, round((a - whole) * 100), idx < 0


def _hedged(d: FloatArray, code: int, neg: bool) -> FloatArray:
    if code:
        d = fuzzylite_hedge(code, d)
    return 1.0 - d if neg else d


def _ffill_previous(base: FloatArray, fired: BoolArray, previous: float) -> tuple[FloatArray, float]:
    """``lock-previous``: rows where nothing fired take the last finite value before them."""
    n = base.size
    src = np.concatenate(([previous], np.where(fired & np.isfinite(base), base, np.nan)))
    idx = np.where(np.isfinite(src), np.arange(n + 1), 0)
    last = src[np.maximum.accumulate(idx)]  # last finite value up to each position (or src[0])
    carried = last[:-1]  # the one before each row
    out = np.where(~fired & np.isfinite(carried), carried, base)
    finite = np.flatnonzero(np.isfinite(out))
    return out, float(out[finite[-1]]) if finite.size else previous


@dataclass(frozen=True)
class NetworkExplanation:
    """What :meth:`FllNetwork.explain` tells of one row.

    Attributes:
        inputs: (n_inputs,) the inputs as read (``lock-range`` applied).
        degrees: Per input, (n_terms,) its sets' degrees.
        firing: Per (block, rule), the rule's degree (its weight applied).
        outputs: (n_outputs,) the outputs of the row alone.
    """

    inputs: FloatArray
    degrees: list[FloatArray]
    firing: dict[tuple[int, int], FloatArray]
    outputs: FloatArray


@dataclass(frozen=True)
class FllNetwork:
    """An engine of rule blocks, evaluated in fuzzylite's order (see the module).

    Attributes:
        name: The engine's name.
        inputs: Its input variables.
        outputs: Its output variables.
        blocks: Its rule blocks, in the order they fire.
        settings: One :class:`FllOutput` per output.
        input_locks: Per input: ``lock-range: true``.
        formulas: The ``Function`` terms of Takagi-Sugeno outputs as (output, term,
            formula); the term itself stands in as a ``constant``.
    """

    name: str
    inputs: tuple[Variable, ...]
    outputs: tuple[Variable, ...]
    blocks: tuple[FllBlock, ...]
    settings: tuple[FllOutput, ...]
    input_locks: tuple[bool, ...] = field(default=())
    formulas: tuple[tuple[int, int, Formula], ...] = field(default=())

    @property
    def sequential(self) -> bool:
        """A row's outputs can depend on the rows before it (some output has ``lock-previous``)."""
        return any(s.lock_previous for s in self.settings)

    def rule_words(self, rule: FllRule) -> str:
        """A rule in words: ``IF v IS NOT very t AND w IS any THEN y IS c (weight 1)``."""
        variables = (*self.inputs, *self.outputs)
        ant = (" AND " if rule.connection == 1 else " OR ").join(
            _words(variables[k], i) for k, i in rule.clauses
        )
        then = ", ".join(_words(v, i) for v, i in zip(self.outputs, rule.consequent, strict=True) if i)
        return f"IF {ant} THEN {then} (weight {rule.weight:g})"

    def describe(self) -> str:
        """Variables, sets, blocks and rules in words (what ``fuzzypass fis show`` prints).

        Example:
            >>> v = Variable("v", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.0, 0.5)),))
            >>> y = Variable("y", (0.0, 1.0), (Term("c", "constant", (0.75,)),))
            >>> block = FllBlock("b", "min", "max", None, (FllRule(((0, 1),), (1,)),))
            >>> setting = FllOutput("sugeno", "wtaver", None, None, default=0.0, lock_previous=True)
            >>> net = FllNetwork("n", (v,), (y,), (block,), (setting,))
            >>> print(net.describe())
            Engine 'n': 1 rule block, 1 outputs, in fuzzylite's order
            Input 1: v in [0, 1]
              1. a: trimf [0 0 0.5]
            Output 1: y in [0, 1]: sugeno, wtaver, default 0, lock-previous
              1. c: constant [0.75]
            Block 1 'b': AND=min OR=max implication=none
              1. IF v IS a THEN y IS c (weight 1)
        """
        blocks = f"{len(self.blocks)} rule block{'s' * (len(self.blocks) != 1)}"
        lines = [f"Engine {self.name!r}: {blocks}, {len(self.outputs)} outputs, in fuzzylite's order"]
        formulas = {(o, t): f.text for o, t, f in self.formulas}
        locks = self.input_locks or (False,) * len(self.inputs)
        for i, (v, lock) in enumerate(zip(self.inputs, locks, strict=True), start=1):
            lines.append(f"Input {i}: {v.name} in [{v.range[0]:g}, {v.range[1]:g}]" + ", lock-range" * lock)
            lines += [
                f"  {j}. {t.name}: {t.kind} [{' '.join(f'{p:g}' for p in t.params)}]"
                for j, t in enumerate(v.terms, 1)
            ]
        for o, (v, s) in enumerate(zip(self.outputs, self.settings, strict=True)):
            how = [s.kind, s.defuzzifier if s.resolution is None else f"{s.defuzzifier} {s.resolution}"]
            how += [f"aggregation {s.aggregation}"] * (s.aggregation is not None) + [f"default {s.default:g}"]
            how += ["lock-previous"] * s.lock_previous + ["lock-range"] * s.lock_range
            lines.append(f"Output {o + 1}: {v.name} in [{v.range[0]:g}, {v.range[1]:g}]: {', '.join(how)}")
            for j, t in enumerate(v.terms):
                kind = (
                    f"Function {formulas[(o, j)]}"
                    if (o, j) in formulas
                    else f"{t.kind} [{' '.join(f'{p:g}' for p in t.params)}]"
                )
                lines.append(f"  {j + 1}. {t.name}: {kind}")
        for b, block in enumerate(self.blocks, start=1):
            lines.append(f"Block {b} {block.name!r}: {block.norms()}")
            lines += [f"  {r}. {self.rule_words(rule)}" for r, rule in enumerate(block.rules, start=1)]
        return "\n".join(lines)

    @cached_property
    def _stages(self) -> tuple[tuple[tuple[FuzzySystem, tuple[tuple[int, int], ...]], ...], ...]:
        """Per output: (system, (block, rule) pairs) that defuzzify it, one per implication used."""
        stages = []
        for o, s in enumerate(self.settings):
            groups: dict[str | None, list[tuple[int, int]]] = {}
            for b, block in enumerate(self.blocks):
                for r, rule in enumerate(block.rules):
                    if rule.consequent[o] != 0:
                        imp = block.implication if s.kind == "mamdani" else None
                        groups.setdefault(imp, []).append((b, r))
            stages.append(tuple((self._stage(o, imp, refs), tuple(refs)) for imp, refs in groups.items()))
        return tuple(stages)

    def _stage(self, o: int, implication: str | None, refs: list[tuple[int, int]]) -> FuzzySystem:
        """A system with output ``o`` (the others stand-ins) whose rules are the ones given.

        The rules keep their whole consequents, so a hedge or NOT on an earlier
        output reaches this one as fuzzylite carries it; their firing is given.
        """
        out, s = self.outputs[o], self.settings[o]
        model = out.terms[0]
        outs = tuple(
            v
            if p == o
            else Variable(
                v.name, v.range, tuple(Term(f"t{k}", model.kind, model.params) for k in range(len(v.terms)))
            )
            for p, v in enumerate(self.outputs)
        )
        n_in = len(self.inputs)
        rules = tuple(Rule((0,) * n_in, self.blocks[b].rules[r].consequent, 1.0, 1) for b, r in refs)
        return FuzzySystem(
            f"{self.name}.{out.name}",
            s.kind,
            self.inputs,
            outs,
            rules,
            imp_method=implication or "min",
            agg_method=s.aggregation or "max",
            defuzz_method=s.defuzzifier,
            version=None,
        )

    def evaluate(self, x: ArrayLike, previous: FloatArray | None = None) -> tuple[FloatArray, FloatArray]:
        """Outputs (N, n_outputs) of rows ``x`` (N, n_inputs), and the values carried to the next rows.

        Args:
            x: Input rows, in the order fuzzylite would see them.
            previous: (n_outputs,) the last finite value of each output before
                these rows (NaN: none), as this returned for the rows before.

        Returns:
            The outputs and the (n_outputs,) values to pass on as ``previous``.

        Example:
            >>> import numpy as np
            >>> v = Variable("v", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.0, 0.5)),))
            >>> s = FllOutput("sugeno", "wtaver", None, None, default=0.0, lock_previous=True)
            >>> y = Variable("y", (0.0, 1.0), (Term("c", "constant", (0.75,)),))
            >>> net = FllNetwork("n", (v,), (y,), (FllBlock("", "min", "max", None,
            ...                                              (FllRule(((0, 1),), (1,)),)),), (s,))
            >>> out, last = net.evaluate(np.array([[0.9], [0.1], [0.9]]))
            >>> out[:, 0].tolist(), last.tolist()
            ([0.0, 0.75, 0.75], [0.75])
        """
        rows = np.asarray(x, dtype=float)
        if rows.ndim == 1:
            rows = rows[None, :] if len(self.inputs) > 1 else rows[:, None]
        if rows.ndim != 2 or rows.shape[1] != len(self.inputs):
            raise ValueError(
                f"inputs must have shape (N, {len(self.inputs)}) for engine {self.name!r}, got {np.shape(x)}"
            )
        prev = np.full(len(self.outputs), np.nan) if previous is None else np.array(previous, dtype=float)
        out = np.empty((rows.shape[0], len(self.outputs)))
        with np.errstate(all="ignore"):
            for start in range(0, rows.shape[0], CHUNK):
                out[start : start + CHUNK], prev = self._chunk(rows[start : start + CHUNK], prev)
        return out, prev

    def _locked(self, x: FloatArray) -> FloatArray:
        """The rows as fuzzylite reads them: an input with ``lock-range`` clipped to its range."""
        if any(self.input_locks):
            x = x.copy()
            for i, (v, lock) in enumerate(zip(self.inputs, self.input_locks, strict=True)):
                if lock:
                    x[:, i] = np.clip(x[:, i], *v.range)
        return x

    def explain(self, row: ArrayLike) -> NetworkExplanation:
        """One row's inputs as read, their sets' degrees, every rule's degree and the outputs.

        The outputs are those of the row alone (nothing carried from rows before it).

        Example:
            >>> v = Variable("v", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.0, 0.5)),))
            >>> y = Variable("y", (0.0, 1.0), (Term("c", "constant", (0.75,)),))
            >>> block = FllBlock("b", "min", "max", None, (FllRule(((0, 1),), (1,)),))
            >>> net = FllNetwork("n", (v,), (y,), (block,), (FllOutput("sugeno", "wtaver", None, None),))
            >>> e = net.explain([0.1])
            >>> e.degrees[0].round(3).tolist(), e.firing[(0, 0)].round(3).item(), e.outputs.tolist()
            ([0.8], 0.8, [0.75])
        """
        x = self._locked(np.asarray(row, dtype=float).reshape(1, len(self.inputs)))
        with np.errstate(all="ignore"):
            degrees = [d[:, 0] for d in self._memberships(x)]
            firing = {key: w[0] for key, w in self._fire(x).items()}
            outputs = self.evaluate(x)[0][0]
        return NetworkExplanation(x[0], degrees, firing, outputs)

    def _chunk(self, x: FloatArray, previous: FloatArray) -> tuple[FloatArray, FloatArray]:
        x = self._locked(x)  # fuzzylite clips such an input's value to its range
        firing = self._fire(x)
        out = np.empty((x.shape[0], len(self.outputs)))
        last = previous.copy()
        for o, s in enumerate(self.settings):
            if any(p == o for p, _, _ in self.formulas):
                value, fired = self._weighted(o, x, firing, out)
            else:
                value, fired = self._defuzzify(o, x, firing)
            base = np.where(fired, value, s.default)
            if s.lock_range:
                base = np.clip(base, *self.outputs[o].range)
            if s.lock_previous:
                base, last[o] = _ffill_previous(base, fired, float(previous[o]))
            else:
                finite = np.flatnonzero(np.isfinite(base))
                last[o] = base[finite[-1]] if finite.size else previous[o]
            out[:, o] = base
        return out, last

    def _memberships(self, x: FloatArray) -> list[FloatArray]:
        """Per input, the (T, n) degrees of its terms."""
        degrees = []
        for i, v in enumerate(self.inputs):
            xi = x[:, i][None, :]
            degrees.append(
                np.concatenate(
                    [mf_function(t.kind, _FL)(xi, tuple(np.array([[p]]) for p in t.params)) for t in v.terms]
                )
                if v.terms
                else np.empty((0, x.shape[0]))
            )
        return degrees

    def _fire(self, x: FloatArray) -> dict[tuple[int, int], FloatArray]:
        """Every rule's degree (n,), the blocks and rules in order, chained clauses as they stand."""
        n, n_in = x.shape[0], len(self.inputs)
        inputs = self._memberships(x)
        fuzzy = [np.zeros((len(v.terms), n)) for v in self.outputs]  # each output's degree per term
        firing: dict[tuple[int, int], FloatArray] = {}
        for b, block in enumerate(self.blocks):
            for r, rule in enumerate(block.rules):
                clauses = []
                for k, idx in rule.clauses:
                    if idx == 0:  # 'variable is any'
                        clauses.append(np.ones(n))
                        continue
                    t, code, neg = _split(idx)
                    d = inputs[k][t] if k < n_in else fuzzy[k - n_in][t]
                    clauses.append(_hedged(d, code, neg))
                norm = block.disjunction if rule.connection == 2 else block.conjunction
                w = reduce_norm(norm, np.stack(clauses), axis=0, tolerance=FL_EPS) * rule.weight
                firing[(b, r)] = w
                triggered = w >= FL_EPS
                d = w
                for o, idx in enumerate(rule.consequent):
                    if idx != 0:
                        t, code, neg = _split(idx)
                        d = _hedged(d, code, neg)  # carried on to the clauses after it, as fuzzylite does
                        add = np.where(triggered, d, 0.0)
                        agg = self.settings[o].aggregation
                        fuzzy[o][t] = (
                            fuzzy[o][t] + add
                            if agg is None
                            else binary_norm(agg, fuzzy[o][t], add, tolerance=FL_EPS)
                        )
        return firing

    def _defuzzify(
        self, o: int, x: FloatArray, firing: dict[tuple[int, int], FloatArray]
    ) -> tuple[FloatArray, BoolArray]:
        """Output ``o``'s crisp value (n,) (NaN where nothing triggered) and where a rule triggered."""
        s = self.settings[o]
        n = x.shape[0]
        fired = np.zeros(n, dtype=bool)
        curves = []
        value = np.full(n, np.nan)
        cp = None
        for system, refs in self._stages[o]:
            w = np.stack([firing[ref] for ref in refs])  # (R, n)
            fired |= (w >= FL_EPS).any(axis=0)
            cp = compiled(system, _FL, s.resolution)
            if s.kind == "mamdani":
                curves.append(aggregate_mamdani(cp, cp.mamdani[o], w))
            else:
                value = sugeno(cp, cp.sugeno[o], x, w.T)[0]
        if curves and cp is not None:
            agg = (
                curves[0]
                if len(curves) == 1
                else reduce_norm(s.aggregation or "max", np.stack(curves), axis=0, tolerance=FL_EPS)
            )
            value = defuzz(cp, cp.mamdani[o].y, agg)
        return np.where(fired, value, np.nan), fired

    def _weighted(
        self, o: int, x: FloatArray, firing: dict[tuple[int, int], FloatArray], done: FloatArray
    ) -> tuple[FloatArray, BoolArray]:
        """A Takagi-Sugeno output with ``Function`` terms: fuzzylite's weighted average (or sum).

        Each triggered rule adds its degree ``d`` (the consequent's hedges and NOT
        carried on as fuzzylite does) times its term's value at ``d``: a constant,
        a linear function of the inputs, or a formula of the inputs, of the
        outputs defuzzified before this one (``done``, this row's values) and of
        ``x = d``; the rules in the order of the blocks, as fuzzylite sums them.
        """
        n = x.shape[0]
        terms = self.outputs[o].terms
        formulas = {t: f for p, t, f in self.formulas if p == o}
        values: dict[str, FloatArray | float] = {v.name: x[:, i] for i, v in enumerate(self.inputs)}
        values.update({v.name: done[:, p] for p, v in enumerate(self.outputs[:o])})
        num, den, fired = np.zeros(n), np.zeros(n), np.zeros(n, dtype=bool)
        for b, block in enumerate(self.blocks):
            for r, rule in enumerate(block.rules):
                if rule.consequent[o] == 0:
                    continue
                w = firing[(b, r)]
                d = w
                for idx in rule.consequent[: o + 1]:
                    if idx != 0:
                        _, code, neg = _split(idx)
                        d = _hedged(d, code, neg)
                t = _split(rule.consequent[o])[0]
                if t in formulas:
                    z = formulas[t].evaluate({**values, "x": d})
                elif terms[t].kind == "constant":
                    z = np.full(n, terms[t].params[0])
                else:  # linear: a coefficient per input, then the constant
                    z = x @ np.asarray(terms[t].params[:-1]) + terms[t].params[-1]
                triggered = w >= FL_EPS
                num = num + np.where(triggered, d * z, 0.0)
                den = den + np.where(triggered, d, 0.0)
                fired |= triggered
        value = num / den if self.settings[o].defuzzifier == "wtaver" else num
        return np.where(fired, value, np.nan), fired
