"""How the work budget's estimate of a Sugeno system compares with its measured time (issue 15).

For grid-partition Sugeno systems (MATLAB's ``genfis`` layout: ``n_sets ** n_inputs`` rules, one
constant output each, up to 4 x 7 = 2,401) and the paper's Mamdani system, in every compat mode:
the measured time of ``infer`` per row (best of 3), the budget's estimate
(``budget.row_cost x NS_PER_UNIT``) and their ratio. An estimate should be above the measured time
(cautious) by a small factor, whatever the size.

    python benchmarks/budget_sugeno.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from fuzzypass.budget import NS_PER_UNIT, row_cost
from fuzzypass.fuzzy import FuzzySystem, fis, infer, load_system
from fuzzypass.memory import keep_freed_memory

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_fis_gaps import _grid_sugeno  # the tests' generator of grid systems

keep_freed_memory()


def measure(system: FuzzySystem, compat: str, rows: int) -> None:
    rng = np.random.default_rng(0)
    lo = np.array([v.range[0] for v in system.inputs])
    hi = np.array([v.range[1] for v in system.inputs])
    x = lo + rng.random((rows, system.n_inputs)) * (hi - lo)
    infer(system, x[:10], compat=compat)  # compiled once, as a server does
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        infer(system, x, compat=compat)
        best = min(best, time.perf_counter() - start)
    us = best / rows * 1e6
    estimate = row_cost(system, compat) * NS_PER_UNIT / 1000
    print(
        f"{system.name:10s} {system.type:8s} {compat:9s} {len(system.rules):5d} rules: measured {us:9.2f} us/row, "
        f"estimate {estimate:9.2f} us/row, estimate / measured {estimate / us:5.2f}"
    )


def main() -> int:
    paper = load_system("paper")
    for compat in ("matlab", "octave", "fuzzylite"):
        measure(paper, compat, 20_000)
    for n_in, n_sets in ((2, 3), (2, 7), (3, 5), (4, 7)):
        grid = fis.loads(_grid_sugeno(n_in, n_sets)).with_(name=f"grid{n_in}x{n_sets}")
        for compat in ("matlab", "octave", "fuzzylite"):
            rows = 2_000 if len(grid.rules) > 1000 else 20_000
            if compat == "octave" and len(grid.rules) > 200:
                rows = 200  # Octave's merge compares every pair of rules: 2,401^2 a row
            measure(grid, compat, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
