"""Type-2 evaluation's cost per row beside type-1's for the same rules (target: under 5x).

The paper's pass system (4 inputs, its rules, 101 output samples) evaluated as
type-1 (``fuzzypass.fuzzy.evaluate``) and as interval type-2 with every set
given a lower MF (scale 0.9, lag 0.1), for each type reduction, on the same
seeded rows: through the fast form (``fuzzypass.fuzzy.type2_fast``, what
``evaluate`` uses) and the general path (``fast=False``). The runs are
interleaved and each figure is the fastest of its runs, so that a machine shared
with other work slows every figure alike. Prints microseconds per row, the ratio
to type-1 and the target. Then the same rules as a Sugeno system (each grade set's
peak as a constant consequent, MATLAB's ``sugfistype2`` with type-1 outputs),
type-1 against type-2 (Karnik-Mendel).

Run: ``.venv/bin/python benchmarks/type2.py [--rows N] [--repeats R]``
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from fuzzypass.fuzzy import FuzzySystem, evaluate, load_system
from fuzzypass.fuzzy.system import Term, Variable
from fuzzypass.fuzzy.type2 import LowerMF, Type2System
from fuzzypass.fuzzy.type2 import evaluate as evaluate_type2
from fuzzypass.fuzzy.type_reduction import TYPE_REDUCTIONS

TARGET = 5.0


def interleaved(runs: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """The fastest of ``repeats`` rounds of every run (each round runs each once), in seconds."""
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(repeats):
        for name, run in runs.items():
            start = time.perf_counter()
            run()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def sugeno_of(system: FuzzySystem) -> FuzzySystem:
    """The system's rules with each output set's peak (a triangle's middle) as a constant consequent."""
    out = system.outputs[0]
    terms = tuple(Term(t.name, "constant", (float(t.params[1]),)) for t in out.terms)
    return system.with_(
        type="sugeno", outputs=(Variable(out.name, out.range, terms),), defuzz_method="wtaver",
        imp_method="prod", agg_method="sum",
    )  # fmt: skip


def report(label: str, t: float, t1: float, rows: int) -> None:
    """One line: the cost per row, its ratio to type-1's and the target."""
    ratio = t / t1
    verdict = "ok" if ratio < TARGET else "over"
    print(
        f"type-2 {label:<20}: {t / rows * 1e6:8.2f} us/row  ratio {ratio:6.2f}x (target < {TARGET:g}x: {verdict})"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    system = load_system("paper")
    low = LowerMF(0.9, (0.1, 0.1))
    t2 = Type2System(
        system,
        tuple(tuple(low for _ in v.terms) for v in system.inputs),
        tuple(tuple(low for _ in v.terms) for v in system.outputs),
    )
    rng = np.random.default_rng(0)
    x = np.column_stack([rng.uniform(v.range[0], v.range[1], args.rows) for v in system.inputs])
    sugeno = sugeno_of(system)
    t2_sugeno = Type2System(sugeno, t2.input_lowers, ())
    runs: dict[str, Callable[[], object]] = {"type-1": lambda: evaluate(system, x)}
    for method in TYPE_REDUCTIONS:
        s = t2.with_(type_reduction=method)
        runs[method] = lambda s=s: evaluate_type2(s, x)
        runs[f"{method} general"] = lambda s=s: evaluate_type2(s, x, fast=False)
    runs["sugeno type-1"] = lambda: evaluate(sugeno, x)
    runs["sugeno"] = lambda: evaluate_type2(t2_sugeno, x)
    best = interleaved(runs, args.repeats)
    t1, s1, s2 = best.pop("type-1"), best.pop("sugeno type-1"), best.pop("sugeno")
    print(f"rows {args.rows}, {len(system.rules)} rules, 101 output samples, fastest of {args.repeats}")
    print(f"type-1 (fuzzypass.fuzzy.evaluate): {t1 / args.rows * 1e6:8.2f} us/row")
    for name, t in best.items():
        report(name if name.endswith("general") else f"{name} fast", t, t1, args.rows)
    print(f"Sugeno, the same rules: type-1 {s1 / args.rows * 1e6:8.2f} us/row")
    report("sugeno karnikmendel", s2, s1, args.rows)


if __name__ == "__main__":
    main()
