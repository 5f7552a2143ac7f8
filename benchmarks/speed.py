"""The speed targets of fuzzypass, each beside its target and its ratio to a baseline commit.

``make bench`` runs this after ``make bench-baseline``, which installs commit
``55af331`` (the code before the compiled evaluation path) from the
repository's own history into ``build/baseline/55af331/venv``. Both
installations are measured in the same run, alternately (``--rounds``), in
separate processes with the same Python and numpy; each figure is the median
over the rounds of each round's median. Machines differ, so the ratio is the
figure that travels. Nothing here asserts a speed.

    python benchmarks/speed.py                     # this checkout, and the baseline if installed
    python benchmarks/speed.py --baseline-python PATH --rounds 3

The measuring code (``MEASURE``) uses only the public API that both commits
have, and runs in whichever interpreter is being measured.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE_REV = "55af331"
DEFAULT_BASELINE = ROOT / "build" / "baseline" / BASELINE_REV / "venv" / "bin" / "python"

MEASURE = r"""
import inspect, json, os, statistics, sys, time
import numpy as np
import fuzzypass
from fuzzypass.memory import keep_freed_memory
from fuzzypass.evaluation import evaluate_policies

keep_freed_memory()
S = fuzzypass.load_system("paper")
quick = sys.argv[1] == "quick"

def med(fn, n):
    times = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)

out = {}
x = np.random.default_rng(0).uniform(0, [18, 6, 6, 18], size=(200_000, 4))
for mode in ("matlab", "octave", "fuzzylite"):
    for rows in (200_000, 10_000):
        xr = x[:rows]
        fuzzypass.evaluate(S, xr[:1000], compat=mode)
        reps = (3 if quick else 7) if rows > 50_000 else (10 if quick else 40)
        out[f"engine {mode} {rows}"] = med(lambda: fuzzypass.evaluate(S, xr, compat=mode), reps) / rows * 1e6
for preset in ("ssl-a", "paper"):
    scenes = [fuzzypass.random_scenario(i, preset) for i in range(100 if quick else 500)]
    fuzzypass.plan(scenes[0], S)
    times = []
    for s in scenes:
        t = time.perf_counter()
        fuzzypass.plan(s, S)
        times.append(time.perf_counter() - t)
    out[f"plan {preset}"] = statistics.median(times) * 1e3
scene = fuzzypass.random_scenario(0)
fuzzypass.grade_map(scene, 120, 80, S)
out["grade_map"] = med(lambda: fuzzypass.grade_map(scene, 120, 80, S), 10 if quick else 30) * 1e3
n = 2000 if quick else 10_000
evaluate_policies(200, 0, policies=["fuzzy-dynamic"], calibration=False)
one = {"jobs": 1} if "jobs" in inspect.signature(evaluate_policies).parameters else {}
t = med(lambda: evaluate_policies(n, 1, policies=["fuzzy-dynamic"], calibration=False, **one), 3)
out["evaluate 1"] = n / t
if one:
    cores = os.cpu_count() or 1
    evaluate_policies(200, 0, policies=["fuzzy-dynamic"], calibration=False, jobs=cores)
    t = med(lambda: evaluate_policies(n, 1, policies=["fuzzy-dynamic"], calibration=False, jobs=cores), 3)
    out["evaluate all"] = n / t
else:
    out["evaluate all"] = out["evaluate 1"]  # one process is all this version has
print(json.dumps(out))
"""


@dataclass(frozen=True)
class Row:
    """One line of the table: a figure, its unit, its target and which way is better."""

    key: str
    label: str
    unit: str
    target: float | None
    higher_is_better: bool = False


ROWS = (
    Row("engine matlab 200000", "engine, paper's system, 200k rows, MATLAB mode", "us/row", 0.35),
    Row("engine matlab 10000", "engine, 10k rows, MATLAB mode", "us/row", 0.45),
    Row("engine octave 200000", "engine, 200k rows, Octave mode", "us/row", None),
    Row("engine fuzzylite 200000", "engine, 200k rows, fuzzylite mode", "us/row", None),
    Row("plan ssl-a", "plan() 11 v 11 dynamic, median", "ms", 0.35),
    Row("plan paper", "plan() 5 v 5 dynamic, median", "ms", 0.2),
    Row("grade_map", "grade_map 120 x 80, median", "ms", 3.0),
    Row("evaluate 1", "evaluate fuzzy-dynamic 5v5 20 kicks, one process", "scenes/s", None, True),
    Row("evaluate all", "evaluate fuzzy-dynamic 5v5 20 kicks, all cores", "scenes/s", 10_000.0, True),
)


def measure(python: str, quick: bool) -> dict[str, float]:
    """One round of ``MEASURE`` in ``python`` (outside the repository, so it imports its own install)."""
    done = subprocess.run(
        [python, "-c", MEASURE, "quick" if quick else "full"],
        capture_output=True,
        text=True,
        check=False,
        cwd=tempfile.gettempdir(),
        env=_PROCESS_ENV,
    )
    if done.returncode != 0:
        raise RuntimeError(f"{python}: the measurement failed:\n{done.stderr[-2000:]}")
    result: dict[str, float] = json.loads(done.stdout.splitlines()[-1])
    return result


# Whole processes run as a user's shell runs them: with Python's bytecode cache (an environment that
# sets PYTHONDONTWRITEBYTECODE would make every start compile the sources again), after one warm-up run.
_PROCESS_ENV = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONDONTWRITEBYTECODE")}


def whole_process(cmd: list[str], stdin_path: Path, repeat: int) -> float:
    """Median wall time (s) of a command reading ``stdin_path``, output discarded, after a warm-up run."""
    times = []
    for i in range(repeat + 1):
        with stdin_path.open("rb") as f:
            t = time.perf_counter()
            subprocess.run(
                cmd,
                stdin=f,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                check=True,
                env=_PROCESS_ENV,
            )
            if i:
                times.append(time.perf_counter() - t)
    return statistics.median(times)


def fis_eval_figures(ours: Path, base: Path | None, repeat: int) -> list[str]:
    """``fis eval`` on 200k rows as a whole process: this, the baseline and the fuzzylite CLI."""
    import numpy as np

    lines = []
    with tempfile.TemporaryDirectory(prefix="fuzzypass-bench-") as tmp:
        rows = Path(tmp) / "rows.txt"
        x = np.random.default_rng(0).uniform(0, [18, 6, 6, 18], size=(200_000, 4))
        np.savetxt(rows, x, fmt="%.6f")
        fis = Path(tmp) / "paper.fis"
        subprocess.run([str(ours), "fis", "show", "paper"], check=True, capture_output=True)
        shutil.copy(ROOT / "src" / "fuzzypass" / "data" / "pass.fis", fis)
        t_ours = whole_process([str(ours), "fis", "eval", str(fis), "-"], rows, repeat)
        line = f"fis eval 200k rows, whole process: this {t_ours:.3f} s"
        if base is not None:
            t_base = whole_process([str(base), "fis", "eval", str(fis), "-"], rows, repeat)
            line += f", {BASELINE_REV} {t_base:.3f} s (speed-up {t_base / t_ours:.2f}x)"
        lines.append(line)
        fl = shutil.which("fuzzylite")
        if fl is None:
            lines.append("fuzzylite CLI not installed (Debian package fuzzylite): comparison skipped")
            return lines
        fld = Path(tmp) / "rows.fld"
        head = "distance line_danger receiver_danger goal_distance\n"
        fld.write_text(head + rows.read_text())
        out = Path(tmp) / "out.fld"
        cmd = [fl, "-i", str(fis), "-if", "fis", "-of", "fld", "-d", str(fld), "-o", str(out)]
        t_fl = whole_process(cmd, rows, repeat)
        ratio = t_fl / t_ours
        lines.append(
            f"fuzzylite CLI on the same rows: {t_fl:.3f} s -> fuzzypass is {ratio:.1f}x faster "
            f"(target >= 6x: {'met' if ratio >= 6 else 'NOT met'})"
        )
    return lines


def fis_eval_memory(python: str, rows: int) -> str:
    """Peak memory of ``fis eval paper -`` reading ``rows`` rows on standard input.

    The parent's own high-water mark (VmHWM) and the largest of its worker processes'
    (``RUSAGE_CHILDREN``), and their sum with one such peak per worker: an upper bound of
    what the command held at once.
    """
    code = (
        "import resource, sys; from fuzzypass.cli import main; from fuzzypass.parallel import cpu_count; "
        "code = main(['fis', 'eval', 'paper', '-']); "
        "hwm = [ln for ln in open('/proc/self/status') if ln.startswith('VmHWM:')][0].split()[1]; "
        "kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss; "
        "print(hwm, kids, cpu_count(), file=sys.stderr); sys.exit(code)"
    )
    block = b"11.123456 3.123456 2.123456 3.123456\n" * 10_000
    p = subprocess.Popen(
        [python, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    assert p.stdin is not None and p.stderr is not None
    for _ in range(rows // 10_000):
        p.stdin.write(block)
    p.stdin.close()
    parent_kb, child_kb, cores = (int(v) for v in p.stderr.read().split()[-3:])
    p.wait()
    total = (parent_kb + (child_kb * cores if child_kb else 0)) / 1024
    return (
        f"fis eval, {rows:,} rows on stdin: peak RSS {parent_kb / 1024:.0f} MB in the parent, "
        f"{child_kb / 1024:.0f} MB in the largest of {cores} workers, at most {total:.0f} MB in all "
        f"(target <= 300 MB: {'met' if total <= 300 else 'NOT met'})"
    )


def fmt(v: float) -> str:
    return f"{v:,.0f}" if v >= 100 else f"{v:.3f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline-python", default=str(DEFAULT_BASELINE), help="interpreter of the baseline")
    ap.add_argument("--rounds", type=int, default=3, help="alternations of this and the baseline")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (a smoke run)")
    args = ap.parse_args()
    ours = sys.executable
    # absolute (the measurements run in another folder), not resolved (a venv's python is a symlink)
    base_path = os.path.abspath(args.baseline_python)
    base: str | None = base_path if Path(base_path).exists() else None
    if base is None:
        print(f"baseline {BASELINE_REV} not installed (make bench-baseline): ratios skipped")
    runs: dict[str, list[dict[str, float]]] = {"this": [], "base": []}
    for _ in range(max(1, args.rounds)):
        runs["this"].append(measure(ours, args.quick))
        if base is not None:
            runs["base"].append(measure(base, args.quick))
    fig = {side: {k: statistics.median(r[k] for r in rs) for k in rs[0]} for side, rs in runs.items() if rs}
    print(
        f"issue-14 speed table: medians over {max(1, args.rounds)} interleaved rounds "
        f"(speed-up = how many times faster than {BASELINE_REV})"
    )
    print(f"| what | this | target | met | {BASELINE_REV} | speed-up |")
    print("|---|---|---|---|---|---|")
    for row in ROWS:
        v = fig["this"][row.key]
        if row.target is None:
            target, met = "", ""
        else:
            ok = v >= row.target if row.higher_is_better else v <= row.target
            target, met = f"{'>=' if row.higher_is_better else '<='} {fmt(row.target)}", "yes" if ok else "NO"
        b = fig.get("base", {}).get(row.key)
        speed = "" if b is None else f"{(v / b if row.higher_is_better else b / v):.2f}x"
        print(
            f"| {row.label} | {fmt(v)} {row.unit} | {target} | {met} | "
            f"{'' if b is None else fmt(b) + ' ' + row.unit} | {speed} |"
        )
    bin_ours = Path(ours).parent / "fuzzypass"
    bin_base = None if base is None else Path(base).parent / "fuzzypass"
    for line in fis_eval_figures(bin_ours, bin_base, 3 if args.quick else 5):
        print(line)
    print(fis_eval_memory(ours, 100_000 if args.quick else 1_000_000))
    return 0


if __name__ == "__main__":
    sys.exit(main())
