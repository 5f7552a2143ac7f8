"""Regenerate the committed GNU Octave outputs of the test systems.

For every system of ``tests/systems/*.fis`` (and the paper's ``pass.fis``) that
GNU Octave's fuzzy-logic-toolkit can read (its ``% Tools:`` header line names
Octave), this evaluates a fixed, seeded set of input rows with
``evalfis(x, fis, 101)`` in ``octave-cli`` (one call per system with the whole
matrix; numbers printed with ``%.17g``) and writes
``tests/data/octave/<system>.npz`` with the arrays ``x`` (inputs), ``y``
(outputs), ``failed`` (rows where ``evalfis`` stopped with an error), the
number of output ``points`` and the ``octave`` version string.

Facts about the toolkit (0.4.6, on Octave 7.3) this relies on, found by
running it:

* ``evalfis`` rejects any input outside the input ranges (``is_input_matrix``).
  The ranges are used for nothing else, so the loaded struct's ranges are
  widened to cover the rows before the call: rows a bit outside the ranges
  are evaluated as given, as MATLAB and fuzzylite do.
* For a Sugeno system, ``evalfis`` stops with an error when no rule is left for
  an output (every height 0). Then the rows are evaluated one at a time and
  the failing ones are recorded in ``failed`` (with NaN outputs).
* ``readfis`` wants the ``[System]`` keys in MATLAB's order, a ``Version`` line,
  and names without spaces; it rejects shoulders (``trimf`` needs ``a < b < c``,
  ``trapmf`` / ``pimf`` ``a < b <= c < d``, ``smf`` / ``zmf`` ``a < b``) and a
  ``gbellmf`` whose ``b`` is not an integer. The test systems are written so.

Usage (takes a few minutes; Octave runs each row through interpreted code)::

    .venv/bin/python scripts/octave_expected.py            # every Octave system
    .venv/bin/python scripts/octave_expected.py shapes     # only some

The test suite (``tests/test_interop.py``) compares the engine's ``octave``
mode with these files always, and reruns Octave on a subset of the rows when
``octave-cli`` is on PATH. It imports :func:`octave_systems`,
:func:`input_rows` and :func:`run_octave` from here.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
import time
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS_DIR = ROOT / "tests" / "systems"
DATA_DIR = ROOT / "tests" / "data" / "octave"
PAPER = ROOT / "src" / "fuzzypass" / "data" / "pass.fis"
TUNED = ROOT / "src" / "fuzzypass" / "data" / "pass_tuned.fis"

#: Output samples passed to evalfis.
POINTS = 101
#: Random rows per system (plus rows on the sets' breakpoints, see input_rows).
RANDOM_ROWS = 1000
#: How far outside each input range rows may fall, as a fraction of its width.
MARGIN = 0.1

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SystemFile:
    """A test system file and the tools that can evaluate it."""

    name: str
    path: Path
    tools: frozenset[str]

    @property
    def compat_for_loading(self) -> str:
        """The parser mode: Octave-only systems (hedges) are read as Octave's."""
        return "matlab" if self.tools - {"octave"} else "octave"


TOOLS = frozenset({"matlab", "octave", "fuzzylite"})


def _tools(path: Path) -> frozenset[str]:
    """The tools named on the file's ``% Tools: ...`` comment line (all three if there is none)."""
    for line in path.read_text().splitlines():
        m = re.fullmatch(r"\s*[%#]\s*Tools:\s*(.*?)\s*", line)
        if m:
            words = frozenset(m.group(1).split())
            if not words or not words <= TOOLS:
                raise ValueError(f"{path}: the Tools line must name some of {sorted(TOOLS)}: {line!r}")
            return words
    return TOOLS


def all_systems() -> list[SystemFile]:
    """Every test system: ``tests/systems/*.fis`` and the shipped ``pass.fis`` and ``pass_tuned.fis``."""
    paths = [*sorted(SYSTEMS_DIR.glob("*.fis")), PAPER, TUNED]
    return [SystemFile(p.stem, p, _tools(p)) for p in paths]


def octave_systems() -> list[SystemFile]:
    """The test systems Octave's toolkit reads and evaluates."""
    return [s for s in all_systems() if "octave" in s.tools]


def input_rows(system: object, n_random: int = RANDOM_ROWS, *, seed: int | None = None) -> FloatArray:
    """A fixed set of input rows for ``system`` (a :class:`~fuzzypass.fuzzy.system.FuzzySystem`).

    ``n_random`` rows uniform over each input range widened by :data:`MARGIN`
    on both sides, then ``n_random // 5`` rows whose values are the inputs'
    set parameters (the breakpoints where formulas switch), mixed at random.
    The seed defaults to a hash of the system's name, so adding a system
    changes no other system's rows.
    """
    from fuzzypass.fuzzy.system import FuzzySystem

    assert isinstance(system, FuzzySystem)
    rng = np.random.default_rng(zlib.crc32(system.name.encode()) if seed is None else seed)
    lo = np.array([v.range[0] for v in system.inputs])
    hi = np.array([v.range[1] for v in system.inputs])
    width = hi - lo
    x = rng.uniform(lo - MARGIN * width, hi + MARGIN * width, size=(n_random, system.n_inputs))
    n_edges = n_random // 5
    edges = np.empty((n_edges, system.n_inputs))
    for i, var in enumerate(system.inputs):
        pts = sorted({p for t in var.terms for p in t.params} | set(var.range))
        pts = [p for p in pts if lo[i] - MARGIN * width[i] <= p <= hi[i] + MARGIN * width[i]]
        edges[:, i] = rng.choice(np.array(pts, dtype=float), size=n_edges)
    return np.concatenate([x, edges])


_OCTAVE_FUNCTION = r"""
1;
function evaluate_job (fis_path, in_path, out_path, points)
  fis = readfis (fis_path);
  x = load (in_path);
  ## evalfis rejects inputs outside the ranges, which it uses for nothing else.
  for j = 1:columns (fis.input)
    r = fis.input(j).range;
    fis.input(j).range = [min([x(:, j); r(1)]), max([x(:, j); r(2)])];
  endfor
  n_out = columns (fis.output);
  failed = zeros (rows (x), 1);
  try
    y = evalfis (x, fis, points);
  catch
    ## A Sugeno output where no rule is left stops evalfis: redo the rows one by one.
    y = nan (rows (x), n_out);
    for i = 1:rows (x)
      try
        y(i, :) = evalfis (x(i, :), fis, points);
      catch
        failed(i) = 1;
      end_try_catch
    endfor
  end_try_catch
  fid = fopen (out_path, "w");
  fprintf (fid, [repmat("%.17g ", 1, n_out) "%d\n"], [y, failed]');
  fclose (fid);
endfunction
pkg load fuzzy-logic-toolkit
printf ("%s\n", OCTAVE_VERSION);
"""


def octave_available() -> bool:
    """``octave-cli`` is on PATH."""
    return shutil.which("octave-cli") is not None


def run_octave(
    jobs: list[tuple[Path, FloatArray]], *, points: int = POINTS, timeout: float | None = None
) -> tuple[list[tuple[FloatArray, NDArray[np.bool_]]], str]:
    """Evaluate each ``(fis path, rows)`` job with Octave's ``evalfis``, all in one ``octave-cli`` run.

    Returns:
        Per job ``(y, failed)`` in order, and Octave's version string.

    Raises:
        RuntimeError: Octave failed (its stderr is in the message).
    """
    with tempfile.TemporaryDirectory(prefix="fuzzypass-octave-") as tmp:
        d = Path(tmp)
        lines = [_OCTAVE_FUNCTION]
        outs = []
        for k, (fis_path, x) in enumerate(jobs):
            inp, out = d / f"in{k}.txt", d / f"out{k}.txt"
            np.savetxt(inp, np.atleast_2d(x), fmt="%.17g")
            lines.append(f'evaluate_job ("{fis_path}", "{inp}", "{out}", {points});')
            outs.append(out)
        script = d / "jobs.m"
        script.write_text("\n".join(lines) + "\n")
        r = subprocess.run(
            ["octave-cli", "--quiet", "--norc", "--no-history", str(script)],
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
        results = []
        for (_, x), out in zip(jobs, outs, strict=True):
            if not out.exists():
                raise RuntimeError(f"octave-cli failed (exit {r.returncode}):\n{r.stderr}")
            table = np.loadtxt(out, ndmin=2)
            if table.shape[0] != len(x):
                raise RuntimeError(f"octave-cli returned {table.shape[0]} rows for {len(x)}:\n{r.stderr}")
            results.append((table[:, :-1].copy(), table[:, -1] != 0))
        version = r.stdout.split()[0] if r.stdout.split() else "unknown"
    return results, version


def main(argv: list[str] | None = None) -> int:
    sys.path.insert(0, str(ROOT / "src"))
    from fuzzypass.fuzzy.fis import load

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("systems", nargs="*", help="system names (default: every Octave system)")
    args = p.parse_args(argv)
    if not octave_available():
        print("octave-cli is not on PATH", file=sys.stderr)
        return 1
    chosen = [s for s in octave_systems() if not args.systems or s.name in args.systems]
    unknown = set(args.systems) - {s.name for s in chosen}
    if unknown:
        print(f"not Octave test systems: {', '.join(sorted(unknown))}", file=sys.stderr)
        return 1
    DATA_DIR.mkdir(parents=True, exist_ok=True)
    for s in chosen:
        system = load(s.path, compat=s.compat_for_loading)
        x = input_rows(system)
        t0 = time.perf_counter()
        [(y, failed)], version = run_octave([(s.path, x)])
        np.savez_compressed(
            DATA_DIR / f"{s.name}.npz",
            x=x,
            y=y,
            failed=failed,
            points=np.array(POINTS),
            octave=np.array(f"GNU Octave {version}, fuzzy-logic-toolkit 0.4.6"),
        )
        print(
            f"{s.name}: {len(x)} rows, {int(failed.sum())} failed, "
            f"{np.isnan(y).any(axis=1).sum()} with NaN, {time.perf_counter() - t0:.1f} s"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
